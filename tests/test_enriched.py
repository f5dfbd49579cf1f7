"""Enriched basis (docs/model.md §2.9): closed-form shapes, FE reference, and accuracy against it."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

import reduced
from carriage.beam import FreeFreeModes, free_free_roots
from carriage.modes import undamped_modes
from carriage.parameters import Variant, paper_vehicle
from reduced.enriched import RawShapes, body_loads, clamped_modes, enriched_bases, static_shape
from reduced.febeam import FEBasis, assemble, mesh
from validation.checks import load_thresholds
from validation.convergence import error_case, errors
from validation.evaluation import evaluate
from validation.registry import ENRICHED, FE, ModelSpec, build, modal

L, RHO, EI = 26.4, 34000 / 26.4, 3.158e9
GATE = load_thresholds()["enriched"]  # the accuracy targets of docs/model.md §7.5


def _errors(v, spec, comfort=False, reference=FE):
    """The model ``spec`` of vehicle ``v`` against the truncation-free FE basis (or ``reference``)."""
    return errors(evaluate(error_case(v, (spec,), reference=reference, comfort=comfort)), spec.name)


def _fe_static(kind, a, nodes):
    """Inertia-relief static deflection of the FE free beam, mass-orthogonal to rigid modes."""
    M, K = assemble(nodes, RHO, EI)
    R = np.zeros((2 * nodes.size, 2))
    R[0::2, 0], R[0::2, 1], R[1::2, 1] = 1.0, nodes - L / 2, 1.0
    f = np.zeros(2 * nodes.size)
    f[2 * int(np.argmin(abs(nodes - a))) + (kind == "moment")] = 1.0
    f -= M @ R @ np.linalg.solve(R.T @ M @ R, R.T @ f)  # inertia relief
    u = np.linalg.solve(K + M @ R @ R.T @ M, f)
    return u - R @ np.linalg.solve(R.T @ M @ R, R.T @ M @ u), M, R


@pytest.mark.parametrize("kind,a", [("force", 15.84), ("force", 3.7), ("moment", 10.56), ("moment", 22.7)])
def test_static_shape_matches_fe(kind, a):
    # Hermite cubics are nodally exact for point loads; the inertia-relief load is linear,
    # for which 0.1 m elements leave errors O(h⁴) ~ 1e-8 relative.
    nodes = mesh(L, [a], 0.1)
    u, M, R = _fe_static(kind, a, nodes)
    w = np.zeros_like(u)
    w[0::2], w[1::2] = static_shape(L, kind, a, nodes, 0) / EI, static_shape(L, kind, a, nodes, 1) / EI
    w -= R @ np.linalg.solve(R.T @ M @ R, R.T @ M @ w)
    assert np.max(abs(w - u)) < 1e-7 * np.max(abs(u))


def test_static_shape_derivatives_and_free_ends():
    x, h = np.array([0.0, 2.0, 9.0, 20.0, L]), 1e-4
    for kind in ("force", "moment"):
        for o in (0, 1):
            num = (static_shape(L, kind, 12.0, x[1:-1] + h, o) - static_shape(L, kind, 12.0, x[1:-1] - h, o)) / (2 * h)
            assert np.allclose(num, static_shape(L, kind, 12.0, x[1:-1], o + 1), rtol=1e-6, atol=1e-9)
        # free end x = L: no bending moment and no shear force, which holds only if the load
        # and its inertia relief are self-equilibrated (w(0) = w'(0) = 0 fix x = 0 by
        # construction, so x = 0 tells nothing). Shear by a one-sided difference of EI w'':
        # its error h/2 |EI w''''| <= 1e-4/2 * 0.05 ~ 2.5e-6 (measured 1.4e-6), against the
        # unit shear a force without inertia relief would leave
        assert abs(static_shape(L, kind, 12.0, [L], 2)[0]) < 1e-12
        curv = static_shape(L, kind, 12.0, [L - h, L], 2)
        assert abs((curv[1] - curv[0]) / h) < 1e-5


def test_clamped_modes_boundary_values_and_rayleigh_quotient():
    l, n = 5.28, 4
    assert np.allclose(clamped_modes(l, n, [0.0, l], 0), 0.0, atol=1e-10)
    assert np.allclose(clamped_modes(l, n, [0.0, l], 1), 0.0, atol=1e-9)
    xg, wg = np.polynomial.legendre.leggauss(200)
    x, w = 0.5 * l * (xg + 1), 0.5 * l * wg
    rq = (w @ clamped_modes(l, n, x, 2) ** 2) / (w @ clamped_modes(l, n, x, 0) ** 2) * l**4
    assert np.allclose(rq, free_free_roots(n) ** 4, rtol=1e-10)  # same roots as free-free


def test_fe_basis_converges_to_closed_form_free_free_frequencies():
    exact = FreeFreeModes(L, 6).frequencies(RHO, EI) / (2 * np.pi)
    err = [np.abs(FEBasis(L, RHO, EI, max_element=h).frequencies_hz()[:6] / exact - 1) for h in (1.0, 0.5)]
    # 0.5 m elements: ≥ 8 per half-wave of mode 6, O((αh)⁴) errors of order 1e-5
    assert np.all(err[1] < 5e-5)
    # Hermite cubics: frequency error O(h⁴), so halving h divides it by about 16
    assert np.all((err[0] / err[1])[1:] > 12) and np.all((err[0] / err[1])[1:] < 20)


def test_fe_basis_interpolates_the_mode_shapes():
    b = FEBasis(L, RHO, EI, breakpoints=[L / 2], max_element=0.25)
    x = np.linspace(0, L, 13)
    ff = FreeFreeModes(L, 2)
    for k in range(2):
        for fe, ex in ((b.shape(x)[:, 2 + k], ff.shape(x)[:, k]), (b.slope(x)[:, 2 + k], ff.slope(x)[:, k])):
            c = (fe @ ex) / (ex @ ex)  # FE modes have their own scale and sign
            # cubic interpolation on 0.25 m elements: O(h⁴) displacement, O(h³) slope errors
            assert np.max(abs(fe - c * ex)) < 1e-5 * np.max(abs(ex))


def test_enriched_body_basis_structure():
    v = paper_vehicle(Variant.ABB, kz=1e9).like_for_like()
    body, bars = enriched_bases(v)
    x = np.linspace(0, L, 9)
    assert body.kinds[:4] == ("bounce", "pitch", "bending 1", "bending 2")
    assert body.kinds[4:] == ("correction 1", "correction 2")
    assert np.allclose(body.shape(x)[:, :2], np.column_stack([np.ones_like(x), x - L / 2]))
    # matrices against an independent trapezoidal integration of the shapes, split at the
    # load points (curvature jumps under a point moment): O(h²) ~ 1e-8 relative error
    Mq, Kq = np.zeros((body.size,) * 2), np.zeros((body.size,) * 2)
    knots = np.unique([0.0, L] + [a for _, a in body_loads(v)])
    for a, b in zip(knots[:-1], knots[1:]):
        xf = np.linspace(a, b, 4001)[1:-1]
        xf = np.concatenate([[a + 1e-12], xf, [b - 1e-12]])
        Phi, Phi2 = body.shape(xf), body.curvature(xf)
        Mq += RHO * np.trapezoid(Phi[:, :, None] * Phi[:, None, :], xf, axis=0)
        Kq += EI * np.trapezoid(Phi2[:, :, None] * Phi2[:, None, :], xf, axis=0)
    M, K = body.mass_matrix(), body.stiffness_matrix()
    assert M[1, 1] == v.Jc
    Mq[1, 1] = v.Jc
    assert np.allclose(M, Mq, rtol=1e-6, atol=1e-6 * M.max())  # diagonal: mass-orthogonal
    assert np.allclose(K, Kq, rtol=1e-5, atol=1e-6 * K.max())
    assert np.count_nonzero(M - np.diag(np.diag(M))) == 0
    assert np.linalg.cond(M / np.diag(M)[:, None] ** 0.5 / np.diag(M)[None, :] ** 0.5) < 1 + 1e-9
    assert np.allclose(body.damping_matrix(), v.carriage.cmc / v.carriage.kmc * K)
    # … which puts the stated ratio 0.015 on bending 1, growing as the frequency, (β2/β1)², on
    # bending 2; table cmc/kmc against the integrated stiffness: measured 5.2e-5 relative
    zeta = np.diag(body.damping_matrix())[2:4] / (2 * np.sqrt(np.diag(K)[2:4] * np.diag(M)[2:4]))
    np.testing.assert_allclose(zeta, 0.015 * np.array([1.0, (7.853205 / 4.730041) ** 2]), rtol=2e-4)
    # the bars' Craig–Bampton basis spans the cubics and the clamped modes
    assert bars.kinds == ("bounce", "pitch", "clamped 1", "clamped 2", "correction 1", "correction 2")
    xb = np.linspace(0, v.bars.l, 50)
    target = np.column_stack([(xb / v.bars.l) ** 3, clamped_modes(v.bars.l, 2, xb)])
    coef = np.linalg.lstsq(bars.shape(xb), target, rcond=None)[0]
    assert np.allclose(bars.shape(xb) @ coef, target, atol=1e-9)


def test_table_values_kept_on_the_first_mode():
    v = paper_vehicle(Variant.SPRING)
    body, _ = enriched_bases(v)
    c = v.carriage
    # the enriched shapes have their own scale (modal mass ρl): compare in the paper's one
    ff = FreeFreeModes(c.lc, 1)
    x = np.linspace(0, c.lc, 7)
    s = (body.shape(x)[:, 2] @ ff.shape(x)[:, 0]) / (ff.shape(x)[:, 0] @ ff.shape(x)[:, 0])
    assert np.allclose(body.shape(x)[:, 2], s * ff.shape(x)[:, 0], atol=1e-9)
    assert math.isclose(body.mass_matrix()[2, 2] / s**2, c.mmc, rel_tol=1e-9)
    assert math.isclose(body.stiffness_matrix()[2, 2] / s**2, c.kmc, rel_tol=1e-9)
    assert body.mass_matrix()[1, 1] == c.Jc
    # with the correction dropped, the enriched model is the paper's 7-DOF model
    model = reduced.build(v, 1, basis="enriched", corrections=0)
    assert np.allclose(undamped_modes(model).frequency_hz, undamped_modes(reduced.build(v)).frequency_hz, rtol=1e-9)


def test_bad_input_is_rejected():
    v = paper_vehicle(Variant.ABB)
    with pytest.raises(ValueError, match="corrections"):
        reduced.build(v, basis="enriched", corrections=-1)
    with pytest.raises(ValueError, match="corrections"):
        reduced.build(v, basis="enriched", corrections=99)
    with pytest.raises(ValueError, match="corrections"):
        reduced.build(v, corrections=1)  # modal basis has none
    with pytest.raises(ValueError, match="body_modes"):
        reduced.build(v, 0, basis="enriched")
    with pytest.raises(ValueError, match="band_hz"):
        enriched_bases(v, band_hz=-1.0)
    with pytest.raises(ValueError, match="positions"):
        enriched_bases(v)[0].shape([30.0])
    with pytest.raises(ValueError, match="load"):
        RawShapes(5.0, loads=[("torque", 1.0)])
    with pytest.raises(ValueError, match="max_element"):
        FEBasis(L, RHO, EI, max_element=0.0)


# --- accuracy against the converged FE reference (representative subset of docs/model.md §7.2) -----
SUBSET = [
    ("without ABBs", paper_vehicle(Variant.NONE).like_for_like(), 9),
    ("ABBs-spring", paper_vehicle(Variant.SPRING).like_for_like(), 9),
    ("ABB kz=1e10 K=inf", paper_vehicle(Variant.ABB, kz=1e10).like_for_like(), 16),
    ("ABB kz=1e7 K=5 l=8.48", paper_vehicle(Variant.ABB, kz=1e7, K=5).like_for_like().with_bar_length(8.48), 16),
    ("ABB kz=1e10 K=5 l=8.48", paper_vehicle(Variant.ABB, kz=1e10, K=5).like_for_like().with_bar_length(8.48), 16),
]


@pytest.mark.parametrize("name,v,budget", SUBSET, ids=[s[0] for s in SUBSET])
def test_enriched_meets_accuracy_targets(name, v, budget):
    assert build(ENRICHED, v).n <= budget
    e = _errors(v, ENRICHED, comfort=name in ("ABBs-spring", "ABB kz=1e10 K=inf"))
    assert e.unpaired == 0
    assert e.frequency <= GATE["frequency_rel"], e.pairs
    assert e.frf <= GATE["frf_rel"]
    if not math.isnan(e.comfort):
        assert e.comfort <= GATE["comfort_rel"]


def test_plain_modal_basis_fails_on_body_bending():
    # the paper's model with the ABB spring: free-free modes put the bending mode ≥ 30 % high
    v = paper_vehicle(Variant.SPRING).like_for_like()
    e = _errors(v, modal(1))
    assert e.frequency > 0.3 and e.frf > 0.1


def test_reference_mesh_converged():
    """The FE basis's default 0.5 m elements against 0.25 m: modes and FRF converged to 1e-4."""
    v = paper_vehicle(Variant.ABB, kz=1e10).like_for_like()
    e = _errors(v, FE, reference=FE.with_options(max_element=0.25))
    assert e.unpaired == 0 and e.frequency < 1e-4
    assert e.frf < 1e-4


def test_without_abbs_enriched_no_worse_than_plain():
    v = paper_vehicle(Variant.NONE).like_for_like()
    plain, enr = _errors(v, modal(1)), _errors(v, ENRICHED)
    assert plain.unpaired == 1  # the paper's model has no second bending mode (22.5 Hz)
    assert enr.frf <= plain.frf and enr.unpaired == 0


def test_asymmetric_vehicle():
    # supports off-centre, secondary suspensions unequal: nothing may assume symmetry
    v = paper_vehicle(Variant.ABB, kz=1e9, K=2).like_for_like()
    v = replace(v, carriage=replace(v.carriage, lc1=21.9, lc2=4.1),
                bars=replace(v.bars, l1=17.0, l2=11.2, length=None))
    e = _errors(v, ENRICHED)
    assert e.unpaired == 0 and e.frequency <= GATE["frequency_rel"] and e.frf <= GATE["frf_rel"]


def test_cli_runs_with_enriched_basis():
    """The CLI's enriched ABBs–spring model (9 DOF: 2 rigid + 2 bending + 1 correction + 4
    bogie) against the FE reference of the same vehicle, every mode below 30 Hz."""
    out = subprocess.run([sys.executable, "-m", "reduced", "modes", "--variant", "spring", "--basis", "enriched"],
                         capture_output=True, text=True, check=True).stdout
    lines = out.strip().splitlines()
    assert len(lines) == 1 + 9
    printed = {" ".join(ln.split()[3:]): float(ln.split()[1]) for ln in lines[1:]}
    fe_own_choices = ModelSpec("fe", modal_values=None, jc=None)  # the CLI's: table values, Jc as printed
    ref = undamped_modes(build(fe_own_choices, paper_vehicle(Variant.SPRING)), below_hz=30.0)
    assert len(ref) == 8 and set(ref.labels) <= set(printed)
    err = {lab: printed[lab] / f - 1 for f, lab in zip(ref.frequency_hz, ref.labels)}
    # truncation of the 9-DOF basis, its table mmc, kmc (1e-4) and 4 printed decimals:
    # measured ≤ 3.1e-4 (body bounce; body bending 1: 1e-5)
    assert max(abs(e) for e in err.values()) < 1.5e-3, err
