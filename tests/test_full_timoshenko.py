"""The full model with a shear-deformable (Timoshenko) body: the body alone against the closed-form
frequency equation, its Euler–Bernoulli limit, the whole carriage against the Euler–Bernoulli full
model, the rows over [x, y, ψ], the fastenings (K = ∞ and finite), the time domain, and refusals.

Vehicle: the paper's (like-for-like) with s = EcIc/(κGA lc²) = 5e-3 and ρI = ρ·(1.2 m)², the radius
of gyration the shear specification names for the paper's body.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sla

import models
import models.builder as builder
from carriage.frf import track_frf
from carriage.limits import MAX_TIMOSHENKO_BODY_ELEMENTS
from carriage.modes import undamped_modes
from carriage.pairing import pair_modes
from carriage.parameters import paper_vehicle
from models.builder import build_free_body, build_system
from models.linearise import ASYMMETRY_BOUND
from models.mesh import DEFAULT_TIMOSHENKO_BODY_ELEMENTS, body_nodes
from models.shape import timoshenko_rows
from models.timedomain import HarmonicProfile, simulate
from timoshenko_closed_form import free_free_frequencies_hz

S, RADIUS = 5e-3, 1.2  # shear parameter, radius of gyration of the section [m]


def shear(v, s=S, radius=RADIUS):
    """``v`` with integrated modal values (the table holds for the Euler–Bernoulli body only) and a
    shear-deformable body: κGA = EcIc/(s lc²), ρI = ρ radius²."""
    v = replace(v, modal_values="integrated")
    c = v.carriage
    return replace(v, carriage=replace(c, shear_stiffness=c.EcIc / (s * c.lc**2), rotary_inertia=c.rho_c * radius**2))


def free_bending(v, n):
    """Bending 1–3 [Hz] of the free–free body alone on the model's mesh of n elements."""
    _, mbs, _, _ = build_free_body(v, n)
    M, K, _ = mbs.ComputeLinearizedSystem()
    return np.sqrt(np.abs(sla.eigh(K, M, eigvals_only=True)[3:6])) / (2 * np.pi)  # after x, y, pitch


@pytest.fixture(scope="module")
def closed_form():
    c = shear(paper_vehicle("none")).carriage
    return np.array(free_free_frequencies_hz(c.lc, c.rho_c, c.EcIc, c.shear_stiffness, c.rotary_inertia, 3), float)


@pytest.fixture(scope="module")
def none_models():
    """(Timoshenko, Euler–Bernoulli) full models of the variant without bars, default meshes."""
    v = shear(paper_vehicle("none").like_for_like())
    return models.build_linear(v), models.build_linear(v.euler_bernoulli())


# --- the body alone ----------------------------------------------------------------------------

ORDER = 2.0  # the linear (Reissner) element: frequency error ∝ h²


def test_free_body_against_closed_form_and_its_order(closed_form):
    """Bending 1–3 of the free body on 288 elements within 0.05 % of the closed form (measured
    1.7e-5 / 5.8e-5 / 1.1e-4: 4.5× below), and the error falls at the declared order 2 from 144 to
    288 elements (measured 2.04 / 2.03 / 2.02 on the graded mesh; ±0.25 allows the grading). A body
    without its rotary inertia, or with κGA doubled, is off by ~4 % / ~3 % and fails."""
    v = shear(paper_vehicle("none"))
    e144 = free_bending(v, 144) / closed_form - 1
    e288 = free_bending(v, 288) / closed_form - 1
    assert np.all(np.abs(e288) < 5e-4), e288
    assert np.all(e288 > 0) and np.all(e144 > e288)  # converging from above (consistent mass, stiff mesh)
    order = np.log(e144 / e288) / np.log(2.0)
    assert np.all(np.abs(order - ORDER) < 0.25), order


def test_small_shear_approaches_the_ancf_body():
    """s = 1e-5 and ρI = ρ·(0.1 m)² (smaller s or ρI are refused by the vehicle's numerical range:
    the damped modes' round-off on the default mesh, measured 1.2e-5 at s = 1e-5, ρI = ρ·(0.01 m)²):
    the Timoshenko body equals the Euler–Bernoulli ANCF body (48 elements, within 2e-6 of its
    closed form) times the closed-form shift of the section (−4.2e-4 / −1.0e-3 / −1.8e-3) up to
    its own mesh error, which falls at the element's second order (measured on 288 elements
    1.8e-5 / 6.8e-5 / 1.5e-4, orders 2.00–2.03 from 144): no shear locking, which would stiffen
    the body as 1/(s n²), by orders of magnitude at this s."""
    v = paper_vehicle("none")
    ancf = free_bending(v, 48)
    vs = shear(v, 1e-5, 0.1)
    c = vs.carriage
    shift = (np.array(free_free_frequencies_hz(c.lc, c.rho_c, c.EcIc, c.shear_stiffness, c.rotary_inertia, 3), float)
             / np.array(free_free_frequencies_hz(c.lc, c.rho_c, c.EcIc, c.EcIc * 1e12 / c.lc**2, 0.0, 3), float))
    assert np.all(np.abs(shift - 1) < 2.5e-3)  # the limit approached: the section's own shift (4e-4 … 1.8e-3)
    e144, e288 = free_bending(vs, 144) / (ancf * shift) - 1, free_bending(vs, 288) / (ancf * shift) - 1
    assert np.all(e288 > 0) and np.all(e288 < 2e-4), e288
    assert np.all(np.abs(np.log(e144 / e288) / np.log(2.0) - ORDER) < 0.25), (e144, e288)


def test_body_damping_is_eta_times_bending_and_shear_stiffness():
    """Kelvin–Voigt: bendingDamping = η EI and shearDamping = η κGA, no axial damping, so the
    damping matrix is η K on the y and ψ coordinates (c_n = η k_n on every bending mode) and zero on
    x. Shear damping left at 0 would leave D ≠ η K on the shear terms and fail."""
    v = shear(paper_vehicle("none"))
    eta = builder.damping_factors(v)[0]
    _, mbs, _, nodes = build_free_body(v, 24)
    M, K, D = mbs.ComputeLinearizedSystem()
    x = np.arange(0, M.shape[0], 3)
    yp = np.setdiff1d(np.arange(M.shape[0]), x)
    bending = K[np.ix_(yp, yp)]
    # round-off of the axial terms (EA/h ~ 1e13 N/m) reaches the y–ψ entries of K at ~1e-5 N/m
    # (measured 5e-6); 1e-14 max|K| allows it, the shear terms η κGA/h are ~1e4 N s/m
    np.testing.assert_allclose(D[np.ix_(yp, yp)], eta * bending, rtol=1e-12, atol=1e-14 * eta * np.abs(K).max())
    assert np.abs(D[np.ix_(x, x)]).max() == 0.0


# --- the whole carriage ------------------------------------------------------------------------

def test_carriage_builds_symmetric_and_says_timoshenko(none_models):
    t, eb = none_models
    n = DEFAULT_TIMOSHENKO_BODY_ELEMENTS
    assert t.name == f"full (none, {n}+0 Timoshenko/ANCF elements)" and t.info["body_beam"] == "timoshenko"
    assert eb.info["body_beam"] == "euler-bernoulli" and "Timoshenko" not in eb.name
    assert max(t.info["asymmetry"].values()) < ASYMMETRY_BOUND
    for A in (t.M, t.K, t.C):
        assert np.array_equal(A, A.T)
    # everything else the LinearModel promises, as the Euler–Bernoulli model's
    assert set(t.components) == set(eb.components) and t.bogie_rows.shape == (2, 2, t.n)
    for i in range(2):  # bogie i's bounce and pitch rows: one coordinate each, the same as EB's
        for k in range(2):
            assert t.dof_labels[int(np.argmax(t.bogie_rows[i, k]))] == eb.dof_labels[int(np.argmax(eb.bogie_rows[i, k]))]
    assert t.line_density == eb.line_density and t.geometry == eb.geometry
    assert np.array_equal(t.axle_offsets, eb.axle_offsets) and t.P.shape == (t.n, 4)
    assert t.body_rows(0.5 * t.geometry["lc"], 2).shape == (1, t.n)


def test_carriage_modes_pair_with_euler_bernoulli_and_shift_as_the_closed_form(none_models, closed_form):
    """Every mode below 25 Hz pairs by MAC (≥ 0.99) with the Euler–Bernoulli model's; body bending 1
    and 2 are lower by the free body's closed-form shift within 1 percentage point (measured
    −6.81 % against −7.09 %, −16.36 % against −16.36 %: the suspension's share); body pitch by
    √(Jc/(Jc + ρI lc)) within 0.1 point (measured −1.232 % against −1.217 %: the sections' rotary
    inertia in the pitch inertia)."""
    t, eb = none_models
    c = paper_vehicle("none").carriage
    eb_free = np.array(free_free_frequencies_hz(c.lc, c.rho_c, c.EcIc, c.EcIc * 1e12 / c.lc**2, 0.0, 2), float)
    shift = closed_form[:2] / eb_free - 1
    mt, me = undamped_modes(t, below_hz=40.0), undamped_modes(eb, below_hz=25.0)
    pairs = pair_modes(t, mt, eb, me, below_hz=25.0, min_mac=0.99)
    assert len(pairs) == me.frequency_hz.size
    by = {p.label: p for p in pairs}
    for k, lab in enumerate(("carriage body bending 1", "carriage body bending 2")):
        assert abs(by[lab].rel_error - shift[k]) < 0.01, (lab, by[lab].rel_error, shift[k])
    jc = c.mc * c.lc**2 / 12
    pitch = math.sqrt(jc / (jc + c.rho_c * RADIUS**2 * c.lc)) - 1
    assert abs(by["carriage body pitch"].rel_error - pitch) < 1e-3


def test_traction_rods_act_on_the_section_rotation():
    """The rod from hc below the body axis to hb above the bogie centre, x only: its extension is
    (x_b − hb θ_b) − (x + hc ψ) to first order (a point at height a above a section at rotation φ
    moves by −a φ in x), so 2kxc couples the body's section rotation ψ at lc1 with the bogie's
    pitch by +2kxc·hc·hb (hand-typed). A rod end on the axis (not following ψ) would give 0, one
    following the displacement's slope instead of ψ would put it on the y coordinates."""
    v = shear(paper_vehicle("none").like_for_like())
    fs = build_system(v)
    _, K, _ = fs.mbs.ComputeLinearizedSystem()
    c = v.carriage
    k = int(np.argmin(np.abs(fs.body_x - c.lc1)))
    psi, theta_b = int(fs.body_q[k, 2]), int(fs.bogie_q[0, 2])
    assert K[psi, theta_b] == pytest.approx(2 * c.kxc * c.hc * c.hb, rel=1e-12)
    assert K[theta_b, psi] == pytest.approx(2 * c.kxc * c.hc * c.hb, rel=1e-12)


@pytest.mark.parametrize("K", [math.inf, 5.0])
def test_abb_builds_with_the_fastenings(K):
    """New ABB model: K = ∞ eliminates the bar ends' x through x_bar = x_body + h ψ_body (the
    reduction's T holds 1 and h at the support node's x and ψ); finite K keeps them. Both
    symmetric; body bending 1 stiffened by the bars as in the Euler–Bernoulli model (EB: 8.149 →
    9.999 Hz, Timoshenko 7.594 → 9.126 Hz at K = ∞)."""
    v = shear(paper_vehicle("abb", K=K).like_for_like())
    m = models.build_linear(v)
    assert m.name.startswith("full (abb, 144+8 Timoshenko/ANCF") and max(m.info["asymmetry"].values()) < ASYMMETRY_BOUND
    fs = build_system(v)
    if math.isinf(K):
        assert len(fs.slaves) == 2
        for masters in fs.slaves.values():
            (ix, f1), (ipsi, fh) = sorted(masters.items())
            assert (f1, fh) == (1.0, v.bars.h) and ipsi == ix + 2  # [x, y, ψ]: ψ two after x
    else:
        assert fs.slaves == {}
    f = undamped_modes(m, below_hz=30.0)
    f1 = f.frequency_hz[f.find("carriage body bending 1")]
    assert 8.9 < f1 < 9.3 if math.isinf(K) else 8.6 < f1 < 9.3


def test_gravity_weighs_the_timoshenko_body_like_the_euler_bernoulli_one():
    """With gravity (new ABB model, K = ∞): the static equilibrium converges, the bogies sink as
    far as in the Euler–Bernoulli model (the same weight on the same suspensions, to 1e-12 m: the
    massless carriers of the off-axis points weigh nothing), the body centre a little more (shear
    deformation: measured 0.198 against 0.197 m); linearised about it, symmetric, and the modes
    move as the Euler–Bernoulli model's do (§3.8: below 12 Hz by < 0.06 %, measured ≤ 0.033 %;
    the bars' bounce +1.0 %, the string stiffening of the body's sag)."""
    from models.linearise import static_equilibrium

    v = shear(paper_vehicle("abb").like_for_like())
    sag = {}
    for name, vv in (("timoshenko", v), ("euler-bernoulli", v.euler_bernoulli())):
        fs = build_system(vv, gravity=True)
        static_equilibrium(fs)
        q = np.asarray(fs.mbs.systemData.GetODE2Coordinates())
        k = int(np.argmin(np.abs(fs.body_x - 0.5 * vv.carriage.lc)))
        sag[name] = (q[fs.bogie_q[0, 1]], q[fs.body_q[k, 1]])
    assert sag["timoshenko"][0] == pytest.approx(sag["euler-bernoulli"][0], abs=1e-12)
    assert 0 < sag["euler-bernoulli"][1] - sag["timoshenko"][1] < 0.005
    g, a = models.build_linear(v, gravity=True), models.build_linear(v)
    assert max(g.info["asymmetry"].values()) < ASYMMETRY_BOUND
    mg, ma = undamped_modes(g, below_hz=30.0), undamped_modes(a, below_hz=30.0)
    for p in pair_modes(g, mg, a, ma, below_hz=30.0, min_mac=0.9):
        if p.freq_b < 12.0:
            assert abs(p.rel_error) < 6e-4, p
        elif p.label == "bars bounce":
            assert 0.005 < p.rel_error < 0.015, p


def test_rows_interpolate_y_and_psi_linearly():
    """Displacement and ψ linear between nodes, curvature (ψ_j − ψ_i)/L, on a synthetic field."""
    xn = np.array([0.0, 1.0, 3.0])
    q = np.arange(9).reshape(3, 3)  # [x, y, ψ] indices
    y, psi = np.array([0.0, 2.0, 6.0]), np.array([1.0, -1.0, 3.0])
    state = np.zeros(9)
    state[q[:, 1]], state[q[:, 2]] = y, psi
    x = np.array([0.25, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(timoshenko_rows(xn, q, 9, x) @ state, [0.5, 2.0, 4.0, 6.0])
    np.testing.assert_allclose(timoshenko_rows(xn, q, 9, x, order=1) @ state, [0.5, -1.0, 1.0, 3.0])
    np.testing.assert_allclose(timoshenko_rows(xn, q, 9, x, order=2) @ state, [-2.0, 2.0, 2.0, 2.0])
    with pytest.raises(ValueError, match="position"):
        timoshenko_rows(xn, q, 9, [3.5])


# --- time domain -------------------------------------------------------------------------------

KMH, Z = 200.0, 1e-3


@pytest.mark.parametrize("K,f,bars", [(5.0, 7.5, "ancf"), (math.inf, 18.0, "ancf"), (math.inf, 22.0, "timoshenko")])
def test_time_domain_rms_agrees_with_the_frf(K, f, bars):
    """Exudyn's run with the Timoshenko body, started on the linear steady state, over four
    periods: the r.m.s. acceleration over the last two at the four points equals |H| Z/√2 of the
    same mesh's LinearModel within 1e-3, the tolerance of the Euler–Bernoulli model's harmonic test
    (the step's frequency warp; measured ≤ 2.4e-4 at 7.5 Hz, near body bending 1). Sensors at the
    body's nodes (the element has no acceleration output); with Timoshenko bars also at the bar
    centre (95 bar elements: the centre between two nodes, read with the element's linear weights),
    at 22 Hz near the bars' bounce."""
    v = shear(paper_vehicle("abb", K=K).like_for_like())
    n_bar = None
    if bars == "timoshenko":
        v, n_bar = shear_bars(v), 95
    lin = models.build_linear(v, None, n_bar)
    sim = simulate(v, HarmonicProfile(Z, KMH / 3.6 / f, phase=0.3), speed_kmh=KMH, duration_s=4.0 / f,
                   initial="steady-state", bar_elements=n_bar)
    assert list(sim.acceleration) == ["body-centre", "bogie1", "bogie2", "bar-centre"]
    pts = list(sim.acceleration)
    H = track_frf(lin, [f], pts, speed_kmh=KMH, acceleration=True).response[0]
    sel = sim.t >= sim.t[-1] - 2.0 / f - 1e-9
    for i, p in enumerate(pts):
        rms = np.sqrt(np.mean(sim.acceleration[p][sel][:-1] ** 2))  # two whole periods
        assert abs(rms / (abs(H[i]) * Z / math.sqrt(2)) - 1) < 1e-3, (p, rms)


# --- refusals ----------------------------------------------------------------------------------

def test_shear_without_rotary_inertia_is_refused_before_any_exudyn_item(monkeypatch):
    v = replace(paper_vehicle("none"), modal_values="integrated")
    v = replace(v, carriage=replace(v.carriage, shear_stiffness=1e9))

    def no_exudyn():
        raise AssertionError("an Exudyn system was created")

    monkeypatch.setattr(builder.exu, "SystemContainer", no_exudyn)
    for build in (build_system, build_free_body, models.build_linear):
        with pytest.raises(ValueError, match=r"\[body\] rotary_inertia"):
            build(v)


def test_too_fine_timoshenko_meshes_and_bars_without_rotary_inertia_are_refused():
    v = paper_vehicle("abb")
    b = v.bars
    with pytest.raises(ValueError, match=r"\[bars\] rotary_inertia"):
        build_system(replace(v, modal_values="integrated", bars=replace(b, shear_stiffness=1e9)))
    vs = shear(v)
    with pytest.raises(ValueError, match="MAX_TIMOSHENKO_BODY_ELEMENTS"):
        build_system(vs, MAX_TIMOSHENKO_BODY_ELEMENTS + 1)
    with pytest.raises(ValueError, match="MAX_BAR_ELEMENTS"):  # ANCF bars keep their limit
        build_system(vs, None, 65)
    assert body_nodes(vs).size == DEFAULT_TIMOSHENKO_BODY_ELEMENTS + 1
    assert body_nodes(v).size == 25  # the Euler–Bernoulli default unchanged


# --- shear-deformable bars ---------------------------------------------------------------------

def shear_bars(v, kappa=0.9, poisson=0.3):
    """Solid round bars made shear-deformable: κGA = κ E/(2(1 + ν)) π d²/4, ρI = ρ d²/16 (s = 1.9e-4);
    integrated modal values (the table holds for Euler–Bernoulli bars only)."""
    v = replace(v, modal_values="integrated")
    b = v.bars
    kga = kappa * b.E / (2 * (1 + poisson)) * math.pi * b.d**2 / 4
    return replace(v, bars=replace(b, shear_stiffness=kga, rotary_inertia=b.rho * b.d**2 / 16))


def test_timoshenko_bars_alone_against_the_closed_form():
    """The bar pair's Timoshenko elements (2ρ, 2EI, 2EA, 2κGA, 2ρI) on the default bar mesh, free:
    bending 1 within 0.05 % and bending 2 (77 Hz, above the harness's 30 Hz band) within 0.1 % of
    one bar's closed form (the pair's ratios are one bar's; measured +1.7e-4 / +6.2e-4), converging
    at second order from 48 to 96 elements (measured 2.00 / 2.00)."""
    import exudyn as exu

    from models.mesh import DEFAULT_TIMOSHENKO_BAR_ELEMENTS, bar_nodes

    v = shear_bars(paper_vehicle("abb"))
    b = v.bars
    exact = np.array(free_free_frequencies_hz(b.l, b.rho, b.EI, b.shear_stiffness, b.rotary_inertia, 2), float)
    errors = []
    for n in (DEFAULT_TIMOSHENKO_BAR_ELEMENTS // 2, DEFAULT_TIMOSHENKO_BAR_ELEMENTS):
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        builder.add_timoshenko_beam(mbs, 0.0, 0.0, bar_nodes(v, n), 2 * b.rho, 2 * b.rotary_inertia, 2 * b.EI,
                                    2 * b.EA, 2 * b.shear_stiffness, 0.0)
        mbs.Assemble()
        M, K, _ = mbs.ComputeLinearizedSystem()
        f = np.sqrt(np.abs(sla.eigh(K, M, eigvals_only=True)[3:5])) / (2 * np.pi)
        errors.append(f / exact - 1)
    assert abs(errors[1][0]) < 5e-4 and abs(errors[1][1]) < 1e-3, errors
    assert np.all(np.abs(np.log(errors[0] / errors[1]) / np.log(2.0) - ORDER) < 0.25), errors


@pytest.mark.parametrize("K", [math.inf, 5.0])
def test_carriage_with_timoshenko_bars(K):
    """Body and bars with shear (new ABB model): builds on 144 + 96 elements, symmetric, named
    "Timoshenko"; the fastenings act on the bar end's section rotation (node marker) and, for
    K = ∞, eliminate its x. The bars' bounce (their first bending between the fastenings) is
    lower than with Euler–Bernoulli bars (same K) by about the bar's free–free closed-form shift
    (−0.274 %): measured −0.281 % (K = ∞) and −0.280 % (K = 5); within 0.1 point (the two bar
    meshes' errors, 2e-4 and 5e-5). A fastening that missed the bar end's section fails it."""
    v = shear_bars(shear(paper_vehicle("abb", K=K).like_for_like()))
    m = models.build_linear(v)
    assert m.name == "full (abb, 144+96 Timoshenko elements)" and m.info["bar_beam"] == "timoshenko"
    assert max(m.info["asymmetry"].values()) < ASYMMETRY_BOUND
    fs = build_system(v)
    assert fs.timoshenko_bars and fs.bar_q.shape == (97, 3)
    assert len(fs.slaves) == (2 if math.isinf(K) else 0)
    eb_bars = models.build_linear(shear(paper_vehicle("abb", K=K).like_for_like()))
    b = v.bars
    shift = (free_free_frequencies_hz(b.l, b.rho, b.EI, b.shear_stiffness, b.rotary_inertia, 1)[0]
             / free_free_frequencies_hz(b.l, b.rho, b.EI, b.EI * 1e12 / b.l**2, 0.0, 1)[0] - 1)
    f_t = undamped_modes(m, below_hz=30.0)
    f_e = undamped_modes(eb_bars, below_hz=30.0)
    got = f_t.frequency_hz[f_t.find("bars bounce")] / f_e.frequency_hz[f_e.find("bars bounce")] - 1
    assert abs(got - shift) < 1e-3, (got, shift)


# --- numerical range of the section values -----------------------------------------------------

@pytest.mark.parametrize("part,key,value", [
    ("body", "shear_stiffness", 1e300), ("body", "shear_stiffness", 1e-300), ("body", "rotary_inertia", 1e300),
    ("body", "rotary_inertia", 1e-300), ("body", "shear_stiffness", 1e13), ("bars", "shear_stiffness", 1e300),
    ("bars", "shear_stiffness", 1e-300), ("bars", "rotary_inertia", 1e300), ("bars", "rotary_inertia", 1e-300)])
def test_hostile_section_values_are_refused_with_a_range(tmp_path, capsys, part, key, value):
    """κGA or ρI of the body or the bars at 1e±300 (and the body's κGA = 1e13 N, s = 5e-8: damped
    round-off ~1e-3 measured) in a vehicle file with shear-deformable body and bars:
    `validation.vehicle check` refuses it naming the key and the range the Timoshenko elements
    resolve (the paper's sections inside it: body s = 5e-3, ρI = ρ·1.44 m²; solid bars κ = 0.9,
    ν = 0.3), exit 2, no traceback. Without the Timoshenko elements' terms in carriage.limits
    (12 EI/(ρI s²) + 12 κGA/(ρ s²) + κGA/ρI, the estimate of bending 1 with shear, the shear
    damping) the body's were accepted."""
    from validation import vehicle as vehicle_cli
    from carriage.cli import run
    from carriage.vehicle_file import PAPER_FILE

    v = shear_bars(shear(paper_vehicle("abb")))
    c, b = v.carriage, v.bars
    paper = {"body": {"shear_stiffness": c.shear_stiffness, "rotary_inertia": c.rotary_inertia},
             "bars": {"shear_stiffness": b.shear_stiffness, "rotary_inertia": b.rotary_inertia}}
    values = {p: dict(d) for p, d in paper.items()}
    values[part][key] = value
    text = PAPER_FILE.read_text(encoding="utf-8")
    for p, d in values.items():
        i = text.index("\n", text.index(f"[{p}]")) + 1
        text = text[:i] + "".join(f"{k} = {x!r}\n" for k, x in d.items()) + text[i:]
    text += '\n[modelling]\nmodal_values = "integrated"  # the tables hold for Euler–Bernoulli beams only\n'
    path = tmp_path / "hostile.toml"
    path.write_text(text, encoding="utf-8")
    assert run(vehicle_cli.main, ["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and f"[{part}] {key} = " in err and "must be in [" in err, err
    lo, hi = (float(x) for x in err.split("must be in [")[1].split("]")[0].split(","))
    assert lo < paper[part][key] < hi and not lo <= value <= hi


@pytest.mark.parametrize("s,radius", [(S, RADIUS), (1e-6, 0.01)])
def test_the_ranges_assume_the_default_timoshenko_mesh_and_bound_its_eigenvalues(s, radius):
    """carriage.limits takes the Timoshenko body's ranges on its default mesh, and its element
    bound 12 EI/(ρI s²) + 12 κGA/(ρ s²) + κGA/ρI bounds the free body's largest bending/shear
    eigenvalue (axial stiffness 0 here, so that it is not masked; each part alone is exact for one
    element, the bound is on the mesh's shortest element): measured 0.670 of it for the paper's
    section (the first two terms lead) and 0.765 at s = 1e-6, ρI = ρ·(0.01 m)² (κGA/ρI leads: a
    section the vehicle check refuses, built here directly), on 144 elements. A bound that forgot a term or had a constant off by 2 fails."""
    import exudyn as exu

    from carriage.limits import RANGE_MESH_TIMOSHENKO, range_mesh, spectrum, vehicle_numbers
    from models.mesh import DEFAULT_BAR_ELEMENTS, DEFAULT_TIMOSHENKO_BAR_ELEMENTS

    assert RANGE_MESH_TIMOSHENKO == (DEFAULT_TIMOSHENKO_BODY_ELEMENTS, DEFAULT_TIMOSHENKO_BAR_ELEMENTS)
    v = paper_vehicle("none")
    c = v.carriage
    kga, rho_i = c.EcIc / (s * c.lc**2), c.rho_c * radius**2
    p = {**vehicle_numbers(v), "shear_stiffness": kga, "rotary_inertia": rho_i}
    assert range_mesh(p) == (DEFAULT_TIMOSHENKO_BODY_ELEMENTS, DEFAULT_BAR_ELEMENTS)  # Euler–Bernoulli bars
    assert range_mesh(vehicle_numbers(shear_bars(shear(v)))) == RANGE_MESH_TIMOSHENKO
    term = next(t for t in spectrum(p)[0] if t.name == "body Timoshenko elements")
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    builder.add_timoshenko_beam(mbs, 0.0, 0.0, body_nodes(v, DEFAULT_TIMOSHENKO_BODY_ELEMENTS), c.rho_c, rho_i,
                                c.EcIc, 0.0, kga, 0.0)
    mbs.Assemble()
    M, K, _ = mbs.ComputeLinearizedSystem()
    lam = sla.eigh(K, M, eigvals_only=True)[-1]
    assert 0.6 * term.value < lam <= term.value, lam / term.value


def test_the_mesh_study_refines_about_the_vehicles_own_default():
    """The harness's mesh study halves, doubles and quadruples each vehicle's own default mesh: the
    Timoshenko body's 144 (finest 576, within MAX_TIMOSHENKO_BODY_ELEMENTS), the Euler–Bernoulli
    body's 24 as before; the default mesh is the plain full model's spec."""
    from validation.registry import FULL
    from validation.studies.mesh import default_mesh, full_mesh, meshes

    d = default_mesh(shear(paper_vehicle("abb")))
    assert meshes(False, d) == ((72, 4), (144, 8), (288, 16), (576, 32))
    assert meshes(False, d)[-1][0] <= MAX_TIMOSHENKO_BODY_ELEMENTS
    assert full_mesh(*d, d) is FULL and full_mesh(144, 8) is not FULL
    assert meshes(False, default_mesh(paper_vehicle("abb"))) == ((12, 4), (24, 8), (48, 16), (96, 32))
    assert default_mesh(shear_bars(shear(paper_vehicle("abb")))) == (144, 96)


@pytest.mark.parametrize("values", ["shear_stiffness = 1e-300\nrotary_inertia = 1854.5\n",
                                    "shear_stiffness = 906221303.9\nrotary_inertia = 1e300\n"])
def test_hostile_section_values_with_the_files_tables_are_refused_with_a_range(tmp_path, capsys, values):
    """The paper's file as it is (tabulated first modes, modal_values table by default) plus a hostile
    body section: the range check comes before the table's agreement, which computes the
    Timoshenko beam's modes (with κGA = 1e-300 that failed with a singular matrix and a traceback,
    exit 1; with ρI = 1e300 it reported a −100 % table difference instead of the range)."""
    from validation import vehicle as vehicle_cli
    from carriage.cli import run
    from carriage.vehicle_file import PAPER_FILE

    text = PAPER_FILE.read_text(encoding="utf-8")
    i = text.index("\n", text.index("[body]")) + 1
    path = tmp_path / "hostile.toml"
    path.write_text(text[:i] + values + text[i:], encoding="utf-8")
    assert run(vehicle_cli.main, ["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "must be in [" in err and "[body] " in err, err
