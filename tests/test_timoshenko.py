"""The reduced model's Timoshenko body (docs/model.md §2.11): the exact element, the free–free
modes, the FE basis, the vehicle's modal values and bases with shear."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from carriage import timoshenko as T
from carriage.beam import FreeFreeModes
from carriage.parameters import Carriage, Vehicle
from reduced import febeam
from timoshenko_closed_form import free_free_frequencies_hz

L, RHO, EI = 26.4, 34000 / 26.4, 3.158e9
R2 = (1.2 / 26.4) ** 2  # the paper's body with a radius of gyration 1.2 m


def _kga(s, length=L, ei=EI):
    return ei / (s * length**2)


# --- the element ------------------------------------------------------------------------------
def _hermite(xi, h):
    """Hand-typed Hermite cubics (w) and their derivatives (θ = w', θ')."""
    w = [1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3, h * (xi**3 - xi**2)]
    t = [(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2, (6 * xi - 6 * xi**2) / h, 3 * xi**2 - 2 * xi]
    k = [(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h, (6 - 12 * xi) / h**2, (6 * xi - 2) / h]
    return [np.column_stack(f) for f in (w, t, k)]


def test_element_reduces_to_hermite():
    # φ = 0, ρI = 0: the Hermite Euler–Bernoulli element of reduced/febeam.py, to round-off
    h, rho, ei = 0.7, 3.0, 5.0
    m, k = febeam.element_matrices(h, rho, ei)
    assert np.allclose(T.element_mass(h, rho), m, rtol=0, atol=1e-14 * np.abs(m).max())
    assert np.array_equal(T.element_stiffness(h, ei), k)
    xi = np.linspace(0, 1, 7)
    for field, ref in zip(("w", "psi", "dpsi"), _hermite(xi, h)):
        assert np.allclose(T.shape_functions(xi, h, 0.0, field), ref, rtol=0, atol=1e-14)
    assert np.array_equal(T.shape_functions(xi, h, 0.0, "gamma"), np.zeros((7, 4)))


@pytest.mark.parametrize("phi", [0.3, 7.0, 2e4])
def test_element_is_the_static_solution(phi):
    # nodal values; shear strain w' − ψ constant; EI ψ'' + κGA (w' − ψ) = 0 (moment equilibrium);
    # the closed-form stiffness is the quadrature of ∫EI ψ'² + κGA (w' − ψ)², the mass that of
    # ∫ρ w² + ρI ψ² (6-point Gauss: exact for these polynomials)
    h, ei = 0.9, 2.0
    kga = 12 * ei / (phi * h**2)
    N = {f: T.shape_functions(np.array([0.0, 1.0]), h, phi, f) for f in ("w", "psi")}
    assert np.allclose(N["w"], [[1, 0, 0, 0], [0, 0, 1, 0]], atol=1e-12)
    assert np.allclose(N["psi"], [[0, 1, 0, 0], [0, 0, 0, 1]], atol=1e-12)
    xg, wg = np.polynomial.legendre.leggauss(6)
    xi, wq = 0.5 * (xg + 1), 0.5 * wg * h
    g = T.shape_functions(xi, h, phi, "dw") - T.shape_functions(xi, h, phi, "psi")
    assert np.allclose(g, T.shape_functions(xi, h, phi, "gamma"), atol=1e-12)
    assert np.allclose(g, g[:1], atol=1e-12)
    dp = T.shape_functions(np.array([0.0, 1.0]), h, phi, "dpsi")
    assert np.allclose(ei * (dp[1] - dp[0]) / h + kga * g[0], 0, atol=1e-9 * kga * np.abs(g).max())
    Kq = ei * np.einsum("q,qi,qj->ij", wq, *(2 * [T.shape_functions(xi, h, phi, "dpsi")])) \
        + kga * np.einsum("q,qi,qj->ij", wq, g, g)
    assert np.allclose(T.element_stiffness(h, ei, phi), Kq, rtol=0, atol=1e-12 * np.abs(Kq).max())
    Nw, Np = T.shape_functions(xi, h, phi, "w"), T.shape_functions(xi, h, phi, "psi")
    Mq = 3.0 * np.einsum("q,qi,qj->ij", wq, Nw, Nw) + 0.2 * np.einsum("q,qi,qj->ij", wq, Np, Np)
    assert np.allclose(T.element_mass(h, 3.0, 0.2, phi), Mq, rtol=0, atol=1e-13 * np.abs(Mq).max())


def test_cantilever_tip_deflection_is_exact():
    # one element clamped at node 1, unit force at node 2: PL³/(3EI) + PL/κGA, rotation PL²/(2EI)
    h, ei, kga = 2.5, 4.0, 30.0
    k = T.element_stiffness(h, ei, T.element_phi(h, ei, kga))
    u = np.linalg.solve(k[2:, 2:], [1.0, 0.0])
    assert np.allclose(u, [h**3 / (3 * ei) + h / kga, h**2 / (2 * ei)], rtol=1e-12)


def test_stiffness_gram_is_vkv():
    rng = np.random.default_rng(1)
    nodes = np.concatenate([[0.0], np.sort(rng.uniform(0.5, 9.5, 10)), [10.0]])
    V = rng.normal(size=(2 * nodes.size, 5))
    for kga in (None, 40.0):
        M, K = T.assemble(nodes, 1.3, 2.0, kga, 0.4 if kga else 0.0)
        G = V.T @ K @ V
        assert np.allclose(T.stiffness_gram(nodes, V, 2.0, kga), G, rtol=0, atol=1e-12 * np.abs(G).max())


# --- the free–free modes ----------------------------------------------------------------------
@pytest.mark.parametrize("s,tol", [(0.0, (1e-9, 3e-9, 2e-7)), (1e-9, (2e-7, 1e-7, 3e-7))])
def test_euler_bernoulli_limit(s, tol):
    # κGA → ∞, no ρI: the closed-form Euler–Bernoulli modes in their normalisation (∫w², sign).
    # Measured at s = 0 (the mesh alone, 512 elements): frequencies 1.5e-10, w 3e-10, ψ 5.5e-8,
    # ψ' 5.1e-5 (the element's ψ' is linear: O(h²) between nodes); at s = 1e-9 the physical shift
    # of the frequencies, ~(βL)² s, is 5e-8, w 2.4e-8, ψ 9e-8.
    n, (tf, tw, tp) = 3, tol
    tm, ff = T.TimoshenkoModes(L, n, s, 0.0), FreeFreeModes(L, n)
    assert np.allclose(tm.frequencies(RHO, EI), ff.frequencies(RHO, EI), rtol=tf, atol=0)
    assert np.allclose(tm.modal_mass(RHO), ff.modal_mass(RHO), rtol=1e-12, atol=0)
    assert np.allclose(tm.modal_stiffness(EI), ff.modal_stiffness(EI), rtol=2 * tf, atol=0)
    x = np.linspace(0, L, 37)
    for got, ref, t in ((tm.shape(x), ff.shape(x), tw), (tm.slope(x), ff.slope(x), tp),
                        (tm.curvature(x), ff.curvature(x), 1.5e-4)):
        assert np.abs(got - ref).max() < t * np.abs(ref).max()


def test_modes_interface_and_refusals():
    tm = T.TimoshenkoModes(L, 4, 5e-3, R2)
    x = [0.0, 3.7, L]
    assert tm.n == 4 and tm.length == L
    assert tm.shape(x).shape == tm.slope(x).shape == tm.curvature(x).shape == (3, 4)
    assert T.TimoshenkoModes(L, 4, 5e-3, R2)._unit is tm._unit  # cached
    with pytest.raises(ValueError, match="shear parameter"):
        T.TimoshenkoModes(L, 4, -1e-3)
    with pytest.raises(ValueError, match="number of modes n"):
        T.TimoshenkoModes(L, 0, 1e-3)
    with pytest.raises(ValueError, match="on the beam"):
        tm.shape([L + 1.0])


def _quadrature(nodes, per=4):
    xg, wg = np.polynomial.legendre.leggauss(per)
    h = np.diff(nodes)[:, None] / 2
    return ((nodes[:-1, None] + h) + h * xg).ravel(), (h * wg).ravel()


def test_modes_orthogonal_to_rigid_modes_and_each_other():
    # in ∫ρ w w + ρI ψ ψ (the mass the modal basis puts on its diagonal), quadrature on the
    # modes' own mesh (exact); rigid bounce (1, 0), pitch (x − L/2, 1); and the modal mass and
    # stiffness are these integrals
    n, s = 12, 5e-3
    tm = T.TimoshenkoModes(L, n, s, R2)
    x, w = _quadrature(np.linspace(0, L, T.mesh_elements(n) + 1))
    W = np.column_stack([np.ones_like(x), x - L / 2, tm.shape(x)])
    P = np.column_stack([np.zeros_like(x), np.ones_like(x), tm.slope(x)])
    rhoI = R2 * RHO * L**2
    M = RHO * (W.T * w) @ W + rhoI * (P.T * w) @ P
    assert np.abs(M - np.diag(np.diag(M))).max() < 1e-10 * np.diag(M).min()
    assert np.isclose(M[1, 1], RHO * L**3 / 12 + rhoI * L, rtol=1e-12)
    assert np.allclose(np.diag(M)[2:], tm.modal_mass(RHO), rtol=1e-10)
    kga = _kga(s)
    C, G = tm.curvature(x), tm.shear_strain(x)
    K = EI * (C.T * w) @ C + kga * (G.T * w) @ G
    assert np.abs(K - np.diag(np.diag(K))).max() < 1e-8 * np.diag(K).max()
    assert np.allclose(np.diag(K), tm.modal_stiffness(EI), rtol=1e-8)
    assert np.allclose((tm.shape(x) ** 2).T @ w, FreeFreeModes(L, n).modal_mass(1.0), rtol=1e-10)  # ∫w² as EB


def test_sign_convention_is_the_euler_bernoulli_one():
    for s, r2 in ((1e-3, 0.0), (1e-2, R2)):
        tm, ff = T.TimoshenkoModes(L, 5, s, r2), FreeFreeModes(L, 5)
        assert np.array_equal(np.sign(tm.shape([0.0, L])), np.sign(ff.shape([0.0, L])))


def test_many_modes_keep_the_first_ones_accurate():
    # 160 modes mesh 5152 elements: K's 1/h³ entries alone would limit the first frequency to
    # ~ε (L/h)⁴ ≈ 1e-4 relative; the Rayleigh–Ritz refinement with the cancellation-free energy
    # keeps it near the mesh's own accuracy (measured 3e-11, 6e-10, 2e-11 for modes 1–3, 6e-8 at
    # most over the 160)
    tm, ff = T.TimoshenkoModes(L, 160, 0.0, 0.0), FreeFreeModes(L, 160)
    err = np.abs(tm.frequencies(RHO, EI) / ff.frequencies(RHO, EI) - 1)
    assert err[:3].max() < 3e-9 and err.max() < 3e-7


# --- the vehicle's modes and the FE basis -----------------------------------------------------
def _carriage(s, r2=0.0, **kw):
    return replace(Carriage(), shear_stiffness=_kga(s), rotary_inertia=(r2 * RHO * L**2) or None, **kw)


def _vehicle(s, r2=0.0, **kw):
    """The paper's carriage without bars, like for like with the full model (integrated, jc uniform)."""
    return Vehicle(variant="none", carriage=_carriage(s, r2), bars=None, modal_values="integrated",
                   jc="uniform", **kw)


def test_vehicle_modes_follow_the_section():
    v = _vehicle(5e-3, R2)
    m = v.body_modes(3)
    assert isinstance(m, T.TimoshenkoModes)
    assert (m.shear_parameter, m.rotary_parameter) == pytest.approx((5e-3, R2), rel=1e-12)
    assert isinstance(v.euler_bernoulli().body_modes(3), FreeFreeModes)
    mass, stiff, damp = v.body_modal(3)
    assert np.allclose(mass, m.modal_mass(RHO)) and np.allclose(stiff, m.modal_stiffness(EI))
    assert v.Jc == pytest.approx(34000 * L**2 / 12 + R2 * RHO * L**3, rel=1e-12)


def test_tabulated_euler_bernoulli_values_are_refused_for_a_shearing_body():
    # the table holds for the Euler–Bernoulli beam; s = 5e-3 lowers k1 by ~6 %: refused, and the
    # message says what to do. A tiny shear (s = 1e-5, k1 −0.01 %) keeps the table.
    with pytest.raises(ValueError, match=r"tabulated modal stiffness 8.8998e\+07 differs from the beam's own 8.3\d+e\+07 \(the Timoshenko "
                       r"beam of the body's shear_stiffness.*by \+6.\d\d %.*use modal_values = 'integrated'"):
        Vehicle(variant="none", carriage=_carriage(5e-3), bars=None)
    v = Vehicle(variant="none", carriage=_carriage(1e-5), bars=None)
    assert v.body_modal(1)[1][0] == 88.998e6


def test_bar_sections():
    # the pair: 2κGA, 2ρI (same s, r²); the bars' pitch inertia m l²/12 + ρI l; a new diameter
    # keeps the damping ratio on the bar's own (Timoshenko) first mode
    from carriage.parameters import Bars
    b = replace(Bars(), shear_stiffness=2e8, rotary_inertia=0.5)
    v = Vehicle(bars=b, modal_values="integrated")
    assert v.bars.J == pytest.approx(b.m * b.l**2 / 12 + 0.5 * b.l, rel=1e-14)
    fe = febeam.bar_fe(v)
    assert (fe.shear_stiffness, fe.rotary_inertia) == (4e8, 1.0)
    m = v.bar_modes(1)
    assert isinstance(m, T.TimoshenkoModes) and m.shear_parameter == pytest.approx(b.EI / (2e8 * b.l**2))
    zeta = 0.5 * v.bar_eta * np.sqrt(m.modal_stiffness(b.EI)[0] / m.modal_mass(b.rho)[0])
    w = v.with_bar_diameter(0.2)
    m2 = w.bar_modes(1)
    assert 0.5 * w.bar_eta * np.sqrt(m2.modal_stiffness(w.bars.EI)[0] / m2.modal_mass(w.bars.rho)[0]) == \
        pytest.approx(zeta, rel=1e-12)


def test_fe_basis_with_shear():
    # nodal (w, ψ); rigid bounce (1, 0) and pitch (x − L/2, 1) with slope rows ψ; pitch mass
    # ρL³/12 + ρI L; frequencies near the fine-mesh modes (0.25 m: measured 7e-6, 5e-5, 1.6e-4
    # for bending 1–3 at s = 5e-3 with ρI: the element converges as h² once φ ≫ 1)
    s, rhoI = 5e-3, R2 * RHO * L**2
    b = febeam.FEBasis(L, RHO, EI, shear_stiffness=_kga(s), rotary_inertia=rhoI, max_element=0.25)
    x = np.array([0.0, 3.7, 13.2, L])
    assert np.allclose(b.shape(x)[:, :2], np.column_stack([np.ones(4), x - L / 2]))
    assert np.allclose(b.slope(x)[:, :2], [[0, 1]] * 4) and np.allclose(b.curvature(x)[:, :2], 0)
    assert b.mass_matrix()[1, 1] == pytest.approx(RHO * L**3 / 12 + rhoI * L, rel=1e-12)
    ref = T.TimoshenkoModes(L, 3, s, R2).frequencies(RHO, EI) / (2 * np.pi)
    assert np.allclose(b.frequencies_hz()[:3], ref, rtol=3e-4, atol=0)
    M = b.mass_matrix()
    assert np.allclose(M, np.diag(np.diag(M)))
    # slope rows are the nodal section rotations ψ (not w', which differs by the shear strain)
    assert np.allclose(b.slope(b.nodes[1:-1]), b.vectors[3:-2:2], rtol=1e-12, atol=1e-12)


def _vehicle_frequencies(v, body, below_hz=15.0):
    import scipy.linalg as sla

    import reduced
    m = reduced.assemble(v, body, None)
    f = np.sqrt(np.clip(sla.eigh(m.K, m.M, eigvals_only=True), 0, None)) / (2 * np.pi)
    return f[f < below_hz]


def test_modal_basis_converges_to_the_fe_basis():
    # the paper's carriage, like for like, s = 5e-3 and ρI = ρ 1.2²: the vehicle's modes below
    # 15 Hz (rigid body on its suspensions, bogies, bending 1) of the modal basis with N modes
    # approach the fe basis (0.25 m) as ~1/N — the point loads' shear deflection, which the
    # free–free modes hold slowly (measured max 7.8e-4, 2.5e-4, 7.5e-5 at N = 2, 8, 32)
    from reduced import modal
    v = _vehicle(5e-3, R2)
    ref = _vehicle_frequencies(v, febeam.body_fe(v, 0.25))
    err = [np.abs(_vehicle_frequencies(v, modal.body_basis(v, n)) / ref - 1).max() for n in (2, 8, 32)]
    assert err[0] > err[1] > err[2] and err[1] / err[2] > 2.5 and err[2] < 1e-4


# --- against the closed-form frequency equation -----------------------------------------------
CASES = [(s, r2) for s in (1e-3, 5e-3, 1e-2) for r2 in (0.0, R2)]


@pytest.mark.parametrize("s,r2", CASES)
def test_first_three_frequencies_against_the_closed_form(s, r2):
    # measured (relative, bending 1–3): the modes (512 elements) at most 1.2e-5 (s = 1e-2,
    # bending 3); the fe basis at 0.25 m at most 2.7e-4 (its h² error, same case)
    ref = np.array(free_free_frequencies_hz(L, RHO, EI, _kga(s), r2 * RHO * L**2, 3))
    tm = T.TimoshenkoModes(L, 3, s, r2).frequencies(RHO, EI) / (2 * np.pi)
    assert np.allclose(tm, ref, rtol=3e-5, atol=0)
    fe = febeam.FEBasis(L, RHO, EI, shear_stiffness=_kga(s), rotary_inertia=(r2 * RHO * L**2) or None,
                        max_element=0.25).frequencies_hz()[:3]
    assert np.allclose(fe, ref, rtol=5e-4, atol=0)


@pytest.mark.parametrize("s,order", [(5e-3, 2.0), (1e-7, 4.0)])
def test_fe_convergence_order(s, order):
    # the element's frequencies converge as h² once its elements are shorter than the shear
    # length (φ = 12 s (L/h)² ≫ 1: 3.8…250 here), as h⁴ in the Euler–Bernoulli regime (φ ≪ 1);
    # fitted on h = L/8 … L/64 against the closed form: measured 2.00, 1.99, 1.98 and 3.97,
    # 3.94, 3.92 for bending 1–3
    ref = np.array(free_free_frequencies_hz(L, RHO, EI, _kga(s), 0.0, 3))
    hs = L / np.array([8, 16, 32, 64])
    err = np.array([np.abs(febeam.FEBasis(L, RHO, EI, shear_stiffness=_kga(s), max_element=h).frequencies_hz()[:3]
                           / ref - 1) for h in hs])
    fitted = [np.polyfit(np.log(hs), np.log(err[:, i]), 1)[0] for i in range(3)]
    assert np.allclose(fitted, order, atol=0.1)


# --- the enriched bases ------------------------------------------------------------------------
def _frequencies(v, bases, below_hz=30.0):
    import scipy.linalg as sla

    import reduced
    m = reduced.assemble(v, *bases)
    f = np.sqrt(np.clip(sla.eigh(m.K, m.M, eigvals_only=True), 0, None)) / (2 * np.pi)
    return f[f < below_hz]


def test_enriched_basis_with_a_shearing_body():
    # the paper's carriage without bars, s = 5e-3, ρI = ρ 1.2², vehicle modes below 30 Hz:
    # the default enriched basis (2 modes, 1 correction: 9 DOF) within 1e-3 of the fe basis
    # at 0.25 m (measured 5.7e-4, the Euler–Bernoulli body's is 2.1e-4); with 3 modes and every
    # correction it spans the fe basis at 0.125 m on the same nodes: measured 1.2e-8 from it
    from reduced import enriched
    from reduced.bases import make_bases
    v = _vehicle(5e-3, R2)
    body, bars = make_bases(v, "enriched")
    assert bars is None and body.size == 5 and body.kinds[2:4] == ("bending 1", "bending 2")
    x = np.array([0.0, 3.7, 13.2, L])
    assert np.allclose(body.shape(x)[:, :2], np.column_stack([np.ones(4), x - L / 2]))
    assert np.allclose(body.slope(x)[:, :2], [[0, 1]] * 4)
    ref = _frequencies(v, make_bases(v, "fe", max_element=0.25))
    assert np.abs(_frequencies(v, (body, None)) / ref - 1).max() < 1e-3
    ref = _frequencies(v, make_bases(v, "fe", max_element=0.125))
    full = make_bases(v, "enriched", body_modes=3, corrections=len(enriched.body_loads(v)))
    assert np.abs(_frequencies(v, full) / ref - 1).max() < 1e-7


def test_enriched_bases_with_shearing_bars():
    # new ABB model, body and bars shear (one bar: κGA 1.65e8 N, ρI = ρ (d/4)²): Craig–Bampton
    # bars from clamped Timoshenko modes and the end shapes; default sizes (16 DOF) within 1e-3
    # of the fe basis at 0.25 m (measured 5.7e-4); with 4 body modes, every correction and 4
    # clamped modes within 1e-4 of the fe basis at 0.125 m (measured 2.4e-5: the bars' meshes differ)
    from carriage.parameters import Bars
    from reduced import enriched
    from reduced.bases import make_bases
    b = Bars()
    b = replace(b, shear_stiffness=1.65e8, rotary_inertia=b.rho * (b.d / 4) ** 2)
    v = Vehicle(variant="abb", carriage=_carriage(5e-3, R2), bars=b, modal_values="integrated", jc="uniform")
    body, bars = make_bases(v, "enriched")
    assert body.size + bars.size == 12 and bars.kinds == ("bounce", "pitch", "clamped 1", "clamped 2",
                                                            "correction 1", "correction 2")
    assert bars.mass_matrix()[1, 1] == pytest.approx(2 * b.J)
    ends = [0.0, b.l]
    for order in (0, 1):  # the raw clamped modes hold the ends: w = ψ = 0
        assert np.abs(bars.raw(ends, order) @ bars.raw.columns("clamped")).max() < 1e-12
    ref = _frequencies(v, make_bases(v, "fe", max_element=0.25))
    assert np.abs(_frequencies(v, (body, bars)) / ref - 1).max() < 1e-3
    ref = _frequencies(v, make_bases(v, "fe", max_element=0.125))
    full = make_bases(v, "enriched", body_modes=4, bar_modes=4, corrections=len(enriched.body_loads(v)))
    assert np.abs(_frequencies(v, full) / ref - 1).max() < 1e-4


def test_damping_ratio_holds_on_the_timoshenko_bending_1():
    # ζ given (no tabulated cmc): η = 2ζ/p1 with p1 the shearing body's own first frequency
    c = replace(_carriage(5e-3, R2), cmc=None, zeta=0.02, mmc=None, kmc=None)
    v = Vehicle(variant="none", carriage=c, bars=None, modal_values="integrated", jc="uniform")
    p1 = T.TimoshenkoModes(L, 1, 5e-3, R2).frequencies(RHO, EI)[0]
    assert v.body_eta == pytest.approx(2 * 0.02 / p1, rel=1e-12)


def test_fe_basis_refuses_a_mesh_too_fine_without_rotary_inertia():
    # without ρI the short elements' shear motion is nearly massless: at 0.125 m (s = 5e-3) the
    # mesh spans 2.9e13 in ω², and the vehicle's low modes move by 6e-5 from round-off (2 % at
    # 0.0625 m); refused, naming max_element. With ρI the same mesh spans 6e5 and is accepted.
    v = _vehicle(5e-3)
    with pytest.raises(ValueError, match=r"max_element = 0.125 m is too fine .* 2.9e\+13 × its bending 1"):
        febeam.body_fe(v, 0.125)
    assert febeam.body_fe(v, 0.25).size > 100 and febeam.body_fe(_vehicle(5e-3, R2), 0.125).size > 200


@pytest.mark.parametrize("a", [15.84, 3.7])
def test_static_force_shape_holds_the_shear_deflection(a):
    # inertia-relief static deflection of the free Timoshenko beam (ρI = 0: the same relief and
    # bending moment as the Euler–Bernoulli beam): ψ = w_EB', w = w_EB − (EI/κGA) w_EB'' (γ =
    # Q/κGA, Q = −EI ψ''), up to rigid modes — typed from the beam equations, with the
    # closed-form EB shape. Measured 1e-5 (w), 3e-6 (ψ); without the shear term 4–5 %.
    from reduced.enriched import static_shape
    from reduced.feshapes import FEShapes
    kga = _kga(5e-3)
    raw = FEShapes(L, RHO, EI, kga, 0.0, loads=[("force", a)])
    x = np.linspace(0, L, 301)
    col = raw.columns("loads")[:, 0]
    w, psi = raw(x, 0) @ col, raw(x, 1) @ col
    A = np.column_stack([static_shape(L, "force", a, x, 0) / EI - static_shape(L, "force", a, x, 2) / kga,
                         np.ones_like(x), x - L / 2])
    c = np.linalg.lstsq(A, w, rcond=None)[0]
    assert np.abs(A @ c - w).max() < 3e-5 * np.abs(w).max()
    assert np.abs(c[0] * static_shape(L, "force", a, x, 1) / EI + c[2] - psi).max() < 1e-5 * np.abs(psi).max()
