"""The full (Exudyn) model: ANCF beam against closed form, offsets, linearisation, and the
reduced model where both must agree (without ABBs); mesh, axial stiffness and gravity."""

from __future__ import annotations

import io
import json
import math
from contextlib import redirect_stdout

import numpy as np
import pytest
import scipy.linalg as sla
import exudyn as exu
import exudyn.itemInterface as ei

import models
import reduced
from carriage.modes import undamped_modes
from carriage.parameters import paper_vehicle
from models.builder import build_free_body, build_system
from models.linearise import ASYMMETRY_BOUND, asymmetry, linearise, reduction
from models.mesh import DEFAULT_BAR_ELEMENTS, DEFAULT_BODY_ELEMENTS, body_breakpoints, body_nodes
from validation.full_defaults import free_free_body, low_modes, tracked_frequencies

VARIANTS = ("none", "spring", "abb")


@pytest.fixture(scope="module")
def linear():
    """Default-mesh linear models of the three variants (like-for-like parameters)."""
    return {var: models.build_linear(paper_vehicle(var).like_for_like()) for var in VARIANTS}


# --- the ANCF body beam ------------------------------------------------------------------

def test_free_free_body_against_closed_form():
    f, exact = free_free_body(paper_vehicle("none"))
    rigid, bending = np.sort(f)[:3], np.sort(f)[3:]
    # cubic Hermite elements converge as h⁴: at 24 elements the third mode is 3e-5 off
    # (0.0003 % measured); the target is 0.01 % at the default mesh (docs/model.md §7.5)
    np.testing.assert_allclose(bending, exact, rtol=1e-4)
    # three rigid-body modes (x, y, pitch): zero up to round-off, eps·λmax with λmax of the
    # axial terms (EA = 1e13 N) ~ 1e-16·(2π·1e5)² gives frequencies ~ 1e-3 Hz
    assert np.all(rigid < 1e-2)
    assert bending[0] > 7.9


def test_structural_damping_is_stiffness_proportional():
    """bendingDamping = η EI: c_n = η k_n on every bending mode, ζ_n = η ω_n / 2, the reduced
    model's convention — the table ratio 0.015 on mode 1, growing ∝ frequency above."""
    v = paper_vehicle("none")
    _, mbs, _, _ = build_free_body(v)
    M, K, D = mbs.ComputeLinearizedSystem()
    eta = v.carriage.cmc / v.carriage.kmc
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-sla.solve(M, K), -sla.solve(M, D)]])
    lam = sla.eigvals(A)
    lam = lam[(lam.imag > 1.0)]
    lam = lam[np.argsort(np.abs(lam))][:3]  # bending 1–3 (rigid modes have |λ| ≈ 0)
    w = np.abs(lam)
    zeta = -lam.real / w
    np.testing.assert_allclose(zeta, eta * w / 2, rtol=1e-6)
    # ζ1 is the table's 0.015: cmc/(2√(kmc mmc)) with the table's values (0.01 % apart, the
    # integrated modal values agree with the table to 0.01 %)
    c = v.carriage
    assert zeta[0] == pytest.approx(c.cmc / (2 * math.sqrt(c.kmc * c.mmc)), rel=2e-4)


def test_body_mesh_has_nodes_at_attachment_points():
    v = paper_vehicle("abb")
    x = body_nodes(v)
    c, b = v.carriage, v.bars
    for p in (0.0, c.lc2, b.l2, 0.5 * c.lc, b.l1, c.lc1, c.lc):
        assert np.min(np.abs(x - p)) < 1e-12
    assert x.size == DEFAULT_BODY_ELEMENTS + 1


def test_body_mesh_keeps_every_attachment_point():
    """Short segments (ideal share < 1 element) get one each; the overshoot is taken only
    from segments with elements to spare, for any count from the number of segments up."""
    base = paper_vehicle("abb").like_for_like()
    for l in (2.0, 5.28, 9.0, 13.2, 17.0, 18.3):
        v = base.with_bar_length(l)
        pts = body_breakpoints(v)
        nseg = pts.size - 1
        for n in range(nseg, nseg + 25):
            x = body_nodes(v, n)
            assert x.size == n + 1 and np.all(np.diff(x) > 0), (l, n)
            assert np.all(np.min(np.abs(x[:, None] - pts[None, :]), axis=0) < 1e-12), (l, n)
        with pytest.raises(ValueError, match=f"body_elements = {nseg - 1} must be an integer >= {nseg}"):
            body_nodes(v, nseg - 1)
    for l in (19.0, 20.0, 26.0):  # supports at or beyond the secondary suspensions: refused
        with pytest.raises(ValueError, match=r"bar supports .* must lie on the body between the secondary suspensions"):
            base.with_bar_length(l)
    # the reported case had lc1 − l1 = l2 − lc2 = 0.1 m (l = 18.8 m), now beyond the bar length's numerical
    # range (docs/model.md §3.13); at 0.35 m (l = 18.3 m): 7 elements on 6 segments
    with pytest.raises(ValueError, match=r"^bar length l = 18\.8\d* m must be in \["):
        base.with_bar_length(18.8)
    m = models.build_linear(base.with_bar_length(18.3), body_elements=7)
    assert m.info["body_elements"] == 7


# --- offset points follow the section rotation -----------------------------------------

def _position(mbs, elem, local):
    return np.array(mbs.GetObjectOutputBody(elem, exu.OutputVariableType.Position, localPosition=local,
                                            configuration=exu.ConfigurationType.Current))[:2]


def test_offset_point_follows_small_rigid_rotation():
    v = paper_vehicle("abb")
    h = v.bars.h
    SC, mbs, xb, nodes = build_free_body(v, 12)
    theta = 1e-4
    Rm = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    q = np.zeros(4 * xb.size)
    for i, x in enumerate(xb):  # rigid rotation about the rear end: r = R x, r' = R e_x
        r = Rm @ [x, 0.0]
        t = Rm @ [1.0, 0.0]
        q[4 * i: 4 * i + 4] = [r[0] - x, r[1], t[0] - 1.0, t[1]]
    mbs.systemData.SetODE2Coordinates(q.tolist(), configuration=exu.ConfigurationType.Current)
    for e, s in ((0, 0.3), (4, 1.0), (11, 0.0)):
        L = xb[e + 1] - xb[e]
        x = xb[e] + s * L
        p = _position(mbs, e, [s * L, -h, 0.0])
        np.testing.assert_allclose(p, Rm @ [x, -h], rtol=0, atol=1e-12)
        # the horizontal displacement is +h·θ for a point h below the axis (y up)
        assert p[0] - x == pytest.approx(h * math.sin(theta) + x * (math.cos(theta) - 1), abs=1e-13)


def test_offset_point_follows_static_bending():
    """Cantilever (clamped at xc = 0) with a tip force P: the point h below the axis moves
    horizontally by h·w'(x), w' = −P(Lx − x²/2)/EI (cubic: exact in Hermite elements)."""
    v = paper_vehicle("abb")
    c, h = v.carriage, v.bars.h
    # EA = 1e10 N keeps the residual's round-off floor far below the 1e3 N load; the offset
    # kinematics do not depend on it
    SC, mbs, xb, nodes = build_free_body(v, 12, body_axial_stiffness=1e10)
    ground = mbs.AddNode(ei.NodePointGround())
    mg = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    for k in (0, 1, 3):
        mk = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=k))
        mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[mg, mk]))
    P, L, EI = 1e3, c.lc, c.EcIc  # tip slope P L²/(2EI) = 1.1e-4: geometric nonlinearity ~1e-8
    mtip = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=nodes[-1]))
    mbs.AddLoad(ei.LoadForceVector(markerNumber=mtip, loadVector=[0.0, -P, 0.0]))
    mbs.Assemble()
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.staticSolver.newton.relativeTolerance = 1e-10
    s.staticSolver.newton.absoluteTolerance = 1e-4
    s.staticSolver.newton.useModifiedNewton = False
    s.staticSolver.verboseMode = 0
    assert mbs.SolveStatic(s)
    for e in range(0, 12, 3):
        Le = xb[e + 1] - xb[e]
        for frac in (0.0, 0.5):
            x = xb[e] + frac * Le
            p = _position(mbs, e, [frac * Le, -h, 0.0])
            axis = _position(mbs, e, [frac * Le, 0.0, 0.0])
            slope = -P * (L * x - x * x / 2) / EI
            w = -P * x * x * (3 * L - x) / (6 * EI)
            # relative to the axis point (whose own horizontal motion is the second-order
            # shortening ∫w'²/2 ~ 1e-7 m): (h sin θ, h(1 − cos θ)) with θ = w'; sin θ − θ and
            # the nonlinearity are ~ θ² ~ 1e-8 of the value
            assert p[0] - axis[0] == pytest.approx(h * slope, rel=1e-6, abs=1e-15)
            assert p[1] - axis[1] == pytest.approx(-h, rel=1e-7)
            assert axis[1] == pytest.approx(w, rel=1e-6, abs=1e-15)


def test_abb_spring_acts_between_the_supports_lower_ends(linear):
    """K(spring) − K(none) = 2k d dᵀ with d = x(l1) + h y'(l1) − x(l2) − h y'(l2): the spring
    joins the points h below the axis that follow the section rotation."""
    out = {}
    for var in ("none", "spring"):
        fs = build_system(paper_vehicle(var).like_for_like())
        out[var] = (fs, fs.mbs.ComputeLinearizedSystem()[1])
    fs, Ks = out["spring"]
    _, Kn = out["none"]
    v = fs.vehicle
    d = np.zeros(fs.n_ode2)
    for xs, sign in ((v.bars.l1, 1.0), (v.bars.l2, -1.0)):
        i = int(np.argmin(np.abs(fs.body_x - xs)))
        d[fs.body_q[i, 0]] += sign
        d[fs.body_q[i, 3]] += sign * v.bars.h
    expected = 2 * v.bars.k * np.outer(d, d)
    np.testing.assert_allclose(Ks - Kn, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


# --- linearisation ------------------------------------------------------------------------

@pytest.mark.parametrize("var,K", [("none", math.inf), ("spring", math.inf), ("abb", math.inf), ("abb", 5.0)])
def test_exudyn_eigen_solver_agrees_with_linear_model(var, K):
    v = paper_vehicle(var, K=K).like_for_like() if var == "abb" else paper_vehicle(var).like_for_like()
    fs = build_system(v)
    lin = linearise(fs)
    ev, _ = fs.mbs.ComputeODE2Eigenvalues()  # projects into the constraints' null space
    ev = np.sort(np.abs(ev))
    mine = np.sort(sla.eigh(lin.K, lin.M, eigvals_only=True))
    assert ev.size == mine.size == lin.n
    low = mine < (2 * np.pi * 200.0) ** 2  # below 200 Hz; the kHz axial ones carry round-off
    assert low.sum() >= 12
    np.testing.assert_allclose(ev[low], mine[low], rtol=1e-6)


def _constraint_jacobian(fs):
    """The constraint Jacobian G (n, constraints) without the all-zero columns: Exudyn's
    prismatic joint with its rotation free (the K = ∞ fastening) keeps its rotation equation
    as λ = 0, a column of zeros that constrains nothing."""
    _, _, _, G = fs.mbs.ComputeLinearizedSystem(returnConstraintJacobian=True)
    return G[:, np.abs(G).max(axis=0) > 0]


@pytest.mark.parametrize("var,K", [("none", math.inf), ("abb", math.inf), ("abb", 2.0)])
def test_reduction_spans_the_constraints_null_space(var, K):
    """q_all = T q (held coordinates zero, K = ∞ bar ends eliminated) satisfies every
    constraint of the Exudyn system except the prescribed wheelset y, which are the inputs:
    Gᵀ T = 0 for the constraint Jacobian G, and T has n − (constraints) columns."""
    from models.linearise import reduction

    v = paper_vehicle(var, K=K).like_for_like() if var == "abb" else paper_vehicle(var).like_for_like()
    fs = build_system(v)
    G = _constraint_jacobian(fs)
    _, T = reduction(fs)
    assert T.shape[1] == fs.n_ode2 - G.shape[1]
    assert np.abs(G.T @ T).max() < 1e-12
    ws = np.zeros(fs.n_ode2)
    ws[fs.wheelset_y] = 1.0
    assert np.count_nonzero(np.abs(G.T @ ws) > 0) == 4  # the four wheelset constraints


@pytest.mark.parametrize("joint", ["coordinate-vector", "x-joint"])
def test_k_infinity_joints_constrain_what_the_reduction_eliminates(joint):
    """Each way of building the K = ∞ fastening (models.builder.K_INFINITY_JOINTS; the time
    domain uses "x-joint" for speed, "coordinate-vector" for its reference) constrains exactly
    the bar ends' x that the reduction eliminates, x_bar = x_body + h·y'_body: Gᵀ T = 0 with
    as many constraints as the default (prismatic) build, and the linear model is the same bit
    for bit. An x-joint on the wrong axis (y) fails Gᵀ T = 0 (checked)."""
    from models.linearise import reduction

    v = paper_vehicle("abb").like_for_like()
    default = build_system(v)
    fs = build_system(v, k_infinity_joint=joint)
    G = _constraint_jacobian(fs)
    _, T = reduction(fs)
    assert G.shape[1] == _constraint_jacobian(default).shape[1]
    assert np.abs(G.T @ T).max() < 1e-12
    a, b = linearise(default), linearise(fs)
    for name in ("M", "C", "K", "P", "R"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def _shear_deformable(v, body: bool, bars: bool):
    """``v`` with a Timoshenko body and/or bars (s = 5e-3, radius of gyration 1.2 m; solid round
    bars, κ = 0.9, ν = 0.3), integrated modal values."""
    from dataclasses import replace

    v = replace(v, modal_values="integrated")
    c, b = v.carriage, v.bars
    if body:
        v = replace(v, carriage=replace(c, shear_stiffness=c.EcIc / (5e-3 * c.lc**2), rotary_inertia=c.rho_c * 1.2**2))
    if bars:
        kga = 0.9 * b.E / 2.6 * math.pi * b.d**2 / 4
        v = replace(v, bars=replace(b, shear_stiffness=kga, rotary_inertia=b.rho * b.d**2 / 16))
    return v


@pytest.mark.parametrize("K,body,bars", [(math.inf, False, False), (2.0, False, False), (math.inf, True, False),
                                         (2.0, False, True)])
def test_coordinate_rotation_springs_linearise_as_the_torsional_ones(K, body, bars):
    """The fastenings' rotational springs on the nodes' rotation coordinates (rotation_spring
    "coordinate", the fast time integration's) against the torsional springs on the sections'
    angles: an ANCF node's slope y' has ∂θ/∂y' = x'/|r'|² = 1 and ∂θ/∂x' = −y'/|r'|² = 0 at the
    straight reference, and a Timoshenko node's ψ is its section's rotation, so M, C, K, P, R
    are the same. Measured: M, C, P, R equal bit for bit, K to 3e-21 of its largest entry (the
    order of summation); 1e-12 allows round-off only. The body's spring on x' (coordinate 2 of
    an ANCF node) instead of y' fails by the whole entry (checked)."""
    v = paper_vehicle("abb", K=K).like_for_like()
    if body or bars:
        v = _shear_deformable(v, body, bars)
    a = linearise(build_system(v))
    b = linearise(build_system(v, rotation_spring="coordinate"))
    for name in ("M", "C", "K", "P", "R"):
        np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=0,
                                   atol=1e-12 * np.abs(getattr(a, name)).max(), err_msg=name)
    with pytest.raises(ValueError, match="rotation_spring = 'angle' must be one of"):
        build_system(v, rotation_spring="angle")


def test_rigid_fastening_at_the_body_centre():
    """A support at the body centre (l2 = lc/2), whose x is held: with K = ∞ the bar end's x
    is h·y' there alone; the reduction still satisfies every constraint (Gᵀ T = 0)."""
    from dataclasses import replace

    v = paper_vehicle("abb").like_for_like()
    v = replace(v, bars=replace(v.bars, l1=20.0, l2=0.5 * v.carriage.lc))
    fs = build_system(v)
    G = _constraint_jacobian(fs)
    free, T = reduction(fs)
    assert T.shape[1] == fs.n_ode2 - G.shape[1]
    assert np.abs(G.T @ T).max() < 1e-12
    ic = int(np.argmin(np.abs(fs.body_x - v.bars.l2)))
    rear_x = int(fs.bar_q[0, 0])
    assert int(fs.body_q[ic, 0]) in fs.held
    np.testing.assert_array_equal(np.nonzero(T[rear_x])[0], [list(free).index(int(fs.body_q[ic, 3]))])
    assert T[rear_x].sum() == v.bars.h
    lin = linearise(fs)
    assert "bars bounce" in undamped_modes(lin, below_hz=40.0).labels


def test_traction_rod_coupling_entries(linear):
    """The traction rod joins hc below the body axis to hb above the bogie centre along x:
    its extension is −hb θb − hc y'(lc1) (+ x terms), so K[θb1, y'(lc1)] = +2kxc hc hb,
    K[θb1, θb1] = 4kzb ab² + 2kxc hb², C[θb1, y'(lc1)] = +2cxc hc hb (the frequencies see
    only the square of the coupling; the sign is the geometry's)."""
    m = linear["none"]
    c = paper_vehicle("none").carriage
    lab = list(m.dof_labels)
    tb, yp = lab.index("θb1"), lab.index(f"body y'({c.lc1:.4g})")
    assert m.K[tb, yp] == pytest.approx(2 * c.kxc * c.hc * c.hb, rel=1e-9)
    assert m.K[yp, tb] == m.K[tb, yp]
    assert m.K[tb, tb] == pytest.approx(4 * c.kzb * c.ab**2 + 2 * c.kxc * c.hb**2, rel=1e-9)
    assert m.C[tb, yp] == pytest.approx(2 * c.cxc * c.hc * c.hb, rel=1e-9)


def test_input_matrices_rigid_lift(linear):
    """A unit static lift of all four wheelsets lifts everything rigidly (K⁻¹R1 = lift), and
    the same lift at unit velocity costs no damping force (C·lift = P1)."""
    for var, m in linear.items():
        q = m.static_input_response()
        np.testing.assert_allclose(m.body_rows(np.linspace(0, m.geometry["lc"], 7)) @ q, 1.0, atol=1e-8)
        np.testing.assert_allclose(m.bogie_rows[:, 0] @ q, 1.0, atol=1e-8)
        np.testing.assert_allclose(m.bogie_rows[:, 1] @ q, 0.0, atol=1e-8)
        if m.has_bars:
            np.testing.assert_allclose(m.bar_rows(np.linspace(0, m.geometry["l"], 5)) @ q, 1.0, atol=1e-8)
        np.testing.assert_allclose(m.C @ q, m.P @ np.ones(4), atol=1e-6 * np.abs(m.P).max())


def test_output_rows_follow_exudyn_shape_functions():
    v = paper_vehicle("abb", K=2.0).like_for_like()
    fs = build_system(v)
    lin = linearise(fs)
    rng = np.random.default_rng(1)
    q = 1e-4 * rng.standard_normal(lin.n)
    qa = lin.info["T"] @ q
    fs.mbs.systemData.SetODE2Coordinates(qa.tolist(), configuration=exu.ConfigurationType.Current)
    for xs, elems, rows in ((fs.body_x, fs.body_elements, lin.body_rows), (fs.bar_x, fs.bar_elements, lin.bar_rows)):
        for e in (0, len(elems) // 2, len(elems) - 1):
            Le = xs[e + 1] - xs[e]
            for frac in (0.0, 0.37, 1.0):
                u = fs.mbs.GetObjectOutputBody(elems[e], exu.OutputVariableType.Displacement,
                                               localPosition=[frac * Le, 0.0, 0.0],
                                               configuration=exu.ConfigurationType.Current)[1]
                x = xs[e] + frac * Le - xs[0]
                assert rows(np.array([x]))[0] @ q == pytest.approx(u, rel=1e-9, abs=1e-15)


def test_linear_model_interface(linear):
    for var, m in linear.items():
        r = reduced.build(paper_vehicle(var).like_for_like())
        np.testing.assert_array_equal(m.axle_offsets, r.axle_offsets)
        assert set(m.components) == set(r.components)
        assert set(m.geometry) == set(r.geometry)
        assert m.geometry == pytest.approx(r.geometry)
        assert m.line_density == pytest.approx(r.line_density)
        assert m.bogie_rows.shape == (2, 2, m.n)
        assert len(m.dof_labels) == m.n
        # asymmetry before the round-off symmetrisation, pair-scaled (measured ~2e-16)
        assert set(m.info["asymmetry"]) == {"M", "K", "C"}
        assert max(m.info["asymmetry"].values()) < ASYMMETRY_BOUND
        labels = undamped_modes(m).labels
        assert "carriage body axial" in labels  # the kHz axial modes are named as such
        if var == "abb":
            assert "bars axial" in labels


def test_asymmetry_measure_sees_a_soft_pair():
    """A 1e-3 N/m follower term between two 1e6 N/m coordinates is 1e-9 of their scale, far
    above the bound, though 1e-16 of the 1e13 N/m axial entries."""
    A = np.diag([1e13, 1e6, 1e6])
    assert asymmetry(A) == 0.0
    A[1, 2] += 1e-3
    assert asymmetry(A) == pytest.approx(1e-9)
    assert np.abs(A - A.T).max() / np.abs(A).max() < ASYMMETRY_BOUND  # max|A| would hide it


def test_bad_input():
    v = paper_vehicle("abb")
    with pytest.raises(ValueError, match="body_elements"):
        models.build_linear(v, body_elements=5)
    with pytest.raises(ValueError, match="bar_elements"):
        models.build_linear(v, bar_elements=0)
    with pytest.raises(ValueError, match="vehicle"):
        models.build_linear("abb")
    m = models.build_linear(v, 12, 2)
    with pytest.raises(ValueError, match="xc"):
        m.body_rows(np.array([27.0]))


# --- against the reduced model, and the modelling choices -----------------------------

def test_without_abbs_full_and_reduced_agree(linear):
    """Without ABBs the one-mode reduced model is nearly exact: like-for-like (integrated
    modal values, Jc = mc lc²/12) every mode below 12 Hz within 0.5 % (docs/model.md §7.5;
    requirement). The secondary suspensions are concentrated loads on the body, but soft
    (2kzc = 1.2 MN/m against the bending mode's modal stiffness ~ 5e8 N/m), so the static
    correction the higher modes would add is small: measured 0.03 % at most; checked to
    0.1 % as well."""
    full = undamped_modes(linear["none"])
    red = undamped_modes(reduced.build(paper_vehicle("none").like_for_like(), 1))
    low = red.frequency_hz < 12.0
    assert low.sum() == 7
    for f, lab in zip(red.frequency_hz[low], np.array(red.labels)[low]):
        ff = full.frequency_hz[full.find(lab)]
        assert ff == pytest.approx(f, rel=5e-3), lab  # the requirement
        assert ff == pytest.approx(f, rel=1e-3), lab  # what the truncation allows


def test_bars_break_the_one_mode_model(linear):
    """With the bars' concentrated moments at the supports the one-mode model (the paper's
    14.10 Hz for the ABBs–spring model) is far off: the converged full model's body bending
    is 10.30 Hz (spring) / 10.00 Hz (abb). The reduced model with many modes converges to it
    from above, slowly (≈ 1/N: +0.9 % with 30 modes); the full model is not tuned to either."""
    from carriage.reference import PAPER_FREQUENCIES_HZ

    paper = PAPER_FREQUENCIES_HZ["spring"]["carriage body bending 1"]
    for var in ("spring", "abb"):
        v = paper_vehicle(var).like_for_like()
        full = tracked_frequencies(linear[var])["carriage body bending 1"]
        r1 = tracked_frequencies(reduced.build(v, 1))["carriage body bending 1"]
        r30 = tracked_frequencies(reduced.build(v, 30, 10))["carriage body bending 1"]
        if var == "spring":
            assert r1 == pytest.approx(paper, abs=0.02)
        assert full < r30 < r1
        assert r1 / full - 1 > 0.3  # the one-mode model overestimates by more than 30 %
        assert r30 / full - 1 < 0.01


@pytest.mark.parametrize("kz,K,labels", [
    (1e6, 1.0, ("bars bounce", "bars pitch", "bars bending 1")),
    (1e7, 0.2, ("carriage body bending 1", "bars bounce")),
])
def test_soft_fastening_full_and_reduced_agree(kz, K, labels):
    """Soft fastenings pass little of the concentrated support loads to the body, so the
    reduced model with 30 body + 10 bar modes (like-for-like) is close: within 0.1 %. The
    difference is body-mode truncation, from above and ∝ 1/N (measured for body bending 1 at
    kz = 1e7, K = 0.2: +0.19 / +0.098 / +0.066 / +0.034 % with 10 / 20 / 30 / 60 modes;
    bars bounce at kz = 1e6, K = 1: +0.10 / +0.057 / +0.039 / +0.022 %); 30 modes: ≤ 0.07 %
    measured. Bars pitch and bending 1 agree to 0.01 % (bar truncation and the full model's
    bar mesh, 1e-4)."""
    v = paper_vehicle("abb", kz=kz, K=K).like_for_like()
    full = tracked_frequencies(models.build_linear(v), labels)
    r30 = tracked_frequencies(reduced.build(v, 30, 10), labels)
    assert set(full) == set(r30) == set(labels)
    for lab in labels:
        assert r30[lab] == pytest.approx(full[lab], rel=1e-3), lab
    lead = labels[0] if kz == 1e7 else "bars bounce"  # truncation-dominated: from above, ∝ 1/N
    r60 = tracked_frequencies(reduced.build(v, 60, 10), (lead,))[lead]
    e30, e60 = r30[lead] / full[lead] - 1, r60 / full[lead] - 1
    assert 0 < e60 < e30
    assert 0.4 < e60 / e30 < 0.65


def test_bars_longitudinal_inertia_lowers_the_body_pitch(linear):
    """The full model's bars have longitudinal inertia, the reduced model's none: in body
    pitch the bars (2m) move by h·θ, adding 2m h² to Jc, so the full model is lower by
    ½·2m h²/Jc = 0.069 % (reduced with 30 modes: truncation on pitch < 1e-5)."""
    v = paper_vehicle("abb").like_for_like()
    lab = "carriage body pitch"
    full = tracked_frequencies(linear["abb"], (lab,))[lab]
    r30 = tracked_frequencies(reduced.build(v, 30, 10), (lab,))[lab]
    predicted = -0.5 * 2 * v.bars.m * v.bars.h**2 / v.Jc
    assert full / r30 - 1 == pytest.approx(predicted, rel=0.02)


def test_mesh_convergence_with_bars(capsys):
    """Tracked frequencies at the default mesh within 0.05 % of a 4× finer mesh."""
    rows = []
    for var in ("spring", "abb"):
        v = paper_vehicle(var).like_for_like()
        meshes = [(6, 2), (12, 4), (DEFAULT_BODY_ELEMENTS, DEFAULT_BAR_ELEMENTS),
                  (4 * DEFAULT_BODY_ELEMENTS, 4 * DEFAULT_BAR_ELEMENTS)]
        res = [tracked_frequencies(models.build_linear(v, nb, nr)) for nb, nr in meshes]
        fine, default = res[-1], res[2]
        for lab in fine:
            if lab in default:
                assert default[lab] == pytest.approx(fine[lab], rel=5e-4), (var, lab)
        assert "carriage body bending 1" in default
        for (nb, nr), r in zip(meshes, res):
            rows.append(f"{var:7s} {nb:4d} {nr:4d} " + "  ".join(f"{k}: {x:.5f}" for k, x in r.items()))
    with capsys.disabled():
        print("\nmesh convergence (variant, body elements, bar elements, Hz):\n" + "\n".join(rows))


def test_body_axial_stiffness_influence():
    """The axially 'rigid' body: EA = 1e13 N against 1e15 N moves the spring variant's body
    bending by 0.005 % (the bars' 2k l/EA ≈ 1e-3 of the bar stiffness acts on ~5 % of the
    bending stiffness); a real body's EA ~ 1e11 N would lower it by 0.5 %."""
    v = paper_vehicle("spring").like_for_like()
    f13 = tracked_frequencies(models.build_linear(v))["carriage body bending 1"]
    f15 = tracked_frequencies(models.build_linear(v, body_axial_stiffness=1e15))["carriage body bending 1"]
    f11 = tracked_frequencies(models.build_linear(v, body_axial_stiffness=1e11))["carriage body bending 1"]
    assert abs(f13 / f15 - 1) < 1e-4
    assert f11 < f13 < f15


@pytest.mark.parametrize("var", VARIANTS)
def test_gravity_choice_does_not_move_the_vehicle_modes(var):
    """Gravity is left out; linearising about the static equilibrium under gravity instead
    (all parts stress-free in the undeformed state) moves every mode below 12 Hz by less
    than 0.1 % (measured: body pitch 0.05 % at most). Connectors are Cartesian (global frame)
    and the ABB spring acts along its line: no preload follower stiffness."""
    v = paper_vehicle(var).like_for_like()
    lin_g = models.build_linear(v, gravity=True)
    # the preloads give no follower stiffness: asymmetry at round-off (measured ≤ 4e-16)
    assert max(lin_g.info["asymmetry"].values()) < ASYMMETRY_BOUND
    a = low_modes(models.build_linear(v), 20.0)
    b = low_modes(lin_g, 20.0)
    low = a.frequency_hz < 12.0
    assert low.sum() == 7
    assert a.labels[: low.sum()] == b.labels[: low.sum()]
    np.testing.assert_allclose(b.frequency_hz[low], a.frequency_hz[low], rtol=1e-3)


def test_cli_modes_json_matches_reduced_format():
    from models.cli import cli as full_cli
    from reduced.cli import cli as reduced_cli

    out_f, out_r = io.StringIO(), io.StringIO()
    with redirect_stdout(out_f):
        assert full_cli(["modes", "--variant", "none", "--json", "--damped", "--body-elements", "12"]) == 0
    with redirect_stdout(out_r):
        assert reduced_cli(["modes", "--variant", "none", "--json", "--damped"]) == 0
    f, r = json.loads(out_f.getvalue()), json.loads(out_r.getvalue())
    assert set(f) == {"modes"} and set(r) == {"modes", "error_estimate"}  # the reduced model's estimate
    estimate = {"error_estimate", "reference_hz", "reference_mac"}
    assert set(f["modes"][0]) == set(r["modes"][0]) - estimate == {"frequency_hz", "damping_ratio", "label"}
    assert f["modes"][0]["label"] == r["modes"][0]["label"] == "carriage body bounce"
    with pytest.raises(SystemExit):  # argparse rejects it
        full_cli(["modes", "--bar-elements", "0"])
    assert full_cli(["modes", "--body-elements", "3"]) == 2  # fewer than the mesh's segments
