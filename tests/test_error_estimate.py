"""The reduced models' a-posteriori error estimates (carriage.error_estimate, reduced.estimator,
validation.evaluation.Estimate; docs/model.md §2.10), on systems whose exact error is known.

Each test was checked to fail with the estimate divided by 10 (combine() returning a tenth) and
with the bars' longitudinal inertia left out of the reference (bar_axial_mass returning zeros).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg as sla

from carriage import error_estimate as ee
from carriage.beam import FreeFreeModes
from carriage.linear import LinearModel
from carriage.modes import undamped_modes
from carriage.parameters import paper_vehicle
from reduced.estimator import bar_axial_mass, reference_model
from reduced.febeam import assemble as fe_assemble, mesh
from validation import registry
from validation.evaluation import Case, evaluate

L, RHO, EI = 20.0, 1000.0, 2e9  # a uniform free beam [m, kg/m, N m²]


class _Rows:
    """Output rows of the rigid modes and n free-free modes of the beam (a picklable RowMap)."""

    def __init__(self, n):
        self.ff = FreeFreeModes(L, n) if n else None

    def __call__(self, x, order=0):
        x = np.atleast_1d(np.asarray(x, float))
        one, zero = np.ones_like(x), np.zeros_like(x)
        cols = [(one, zero, zero)[order], (x - L / 2, one, zero)[order]]
        out = np.column_stack(cols)
        if self.ff is not None:
            out = np.hstack([out, (self.ff.shape, self.ff.slope, self.ff.curvature)[order](x)])
        return out


def beam_on_springs(n_modes: int, springs) -> LinearModel:
    """The beam on rigid modes + n_modes free-free modes, point springs (x [m], k [N/m]) to ground."""
    rows = _Rows(n_modes)
    m = [RHO * L, RHO * L**3 / 12]
    k = [0.0, 0.0]
    if n_modes:
        m += list(rows.ff.modal_mass(RHO))
        k += list(rows.ff.modal_stiffness(EI))
    M, K = np.diag(m), np.diag(k)
    for x, ks in springs:
        d = rows(np.array([x]))[0]
        K = K + ks * np.outer(d, d)
    n = M.shape[0]
    return LinearModel(M=M, C=1e-4 * K, K=K, P=np.zeros((n, 4)), R=np.zeros((n, 4)),
                       dof_labels=tuple(f"q{i}" for i in range(n)), axle_offsets=np.array([6.0, 4.0, -4.0, -6.0]),
                       body_rows=rows, bar_rows=None, components={"body": np.arange(n)},
                       bogie_rows=np.zeros((2, 2, n)), geometry={"lc": L, "lc1": 15.0, "lc2": 5.0},
                       line_density={"body": RHO}, name=f"beam, {n_modes} modes", row_order=2)


def exact_fe_frequencies(springs, elements: int = 200) -> np.ndarray:
    """The same beam and springs by Hermite FE (an independent route; 200 elements: 1e-9 on the
    first modes), frequencies [Hz]."""
    nodes = mesh(L, [x for x, _ in springs], L / elements)
    M, K = fe_assemble(nodes, RHO, EI)
    for x, ks in springs:
        i = 2 * int(np.argmin(np.abs(nodes - x)))
        K[i, i] += ks
    return np.sqrt(np.clip(sla.eigh(K, M, eigvals_only=True), 0, None))[:6] / (2 * np.pi)


SPRINGS = [(5.0, 1e6), (15.0, 1e6), (10.0, 5e7)]  # two suspensions and a stiff point spring mid-span


def test_two_mode_system_exact_error():
    """Rigid modes only (2 DOF) against the beam with one bending mode (3 DOF): the hierarchical
    part of the estimate is the exact error of the Ritz value, to round-off, and the estimate is
    it plus the documented floor, so it holds and its effectivity is 1 + floor/error."""
    coarse, fine = beam_on_springs(0, SPRINGS), beam_on_springs(1, SPRINGS)
    mc, mf = undamped_modes(coarse), undamped_modes(fine)
    est = ee.mode_estimates(coarse, mc, fine, mf, below_hz=30.0)
    # closed form: the 3 × 3 system's eigenvalues, the 2 × 2 Ritz values
    lam = np.sqrt(sla.eigh(fine.K, fine.M, eigvals_only=True)) / (2 * np.pi)
    theta = np.sqrt(sla.eigh(coarse.K, coarse.M, eigvals_only=True)) / (2 * np.pi)
    floor = ee.FLOORS["frequency"][0]
    assert len(est) == 2
    for e in est:
        assert e.mac is not None and e.mac > 0.8
        exact = abs(theta[e.index] / lam[e.index] - 1)
        assert e.estimate >= exact
        assert e.estimate == pytest.approx(exact + (1 + exact) * floor, rel=1e-9)
    # the stiff mid-span spring couples bending into bounce (pitch, antisymmetric, stays exact)
    assert max(abs(theta[:2] / lam[:2] - 1)) > 1e-2


def test_beam_with_a_point_spring_against_the_exact_frequencies():
    """One bending mode against a converged 12-mode reference, both checked against the exact
    (independent FE) frequencies: the estimate holds, within 5 % of error + floor (the
    reference's own error is < 1e-4 of the frequency here, below the floor)."""
    coarse, ref = beam_on_springs(1, SPRINGS), beam_on_springs(12, SPRINGS)
    exact = exact_fe_frequencies(SPRINGS)
    mc, mr = undamped_modes(coarse), undamped_modes(ref)
    assert np.max(np.abs(mr.frequency_hz[:3] / exact[:3] - 1)) < 1e-4
    est = ee.mode_estimates(coarse, mc, ref, mr, below_hz=30.0)
    for e in est:
        actual = abs(e.hz / exact[e.index] - 1)
        assert e.estimate >= actual
        assert e.estimate <= 1.05 * (actual + ee.FLOORS["frequency"][0]) + 1e-6
    assert max(abs(e.hz / exact[e.index] - 1) for e in est) > 5e-3  # a real error is estimated


def test_bar_axial_mass_hand_formula():
    """ΔM in pure pitch (both support sections turn by 1 rad) is 2 m h² (the bars translate by h);
    in antisymmetric section rotations ±1 rad with K = ∞ it is (2m/3) h² (the rod stretched from
    −h to +h, kinetic energy ½ ∫ρ u² = ½ (2m/3) h²); with K = 1 the stretch is a third of that."""
    v = paper_vehicle().like_for_like()
    model = reference_model(v)
    b = v.bars
    s = model.beam_rows("body", np.array([b.l1, b.l2]), order=1)
    pitch = np.linalg.lstsq(s, np.array([1.0, 1.0]), rcond=None)[0]
    anti = np.linalg.lstsq(s, np.array([1.0, -1.0]), rcond=None)[0]
    dM = bar_axial_mass(v, model)
    assert pitch @ dM @ pitch == pytest.approx(2 * b.m * b.h**2, rel=1e-12)
    assert anti @ dM @ anti == pytest.approx(2 * b.m / 3 * b.h**2, rel=1e-12)
    v1 = v.with_fastening(K=1.0)
    assert anti @ bar_axial_mass(v1, model) @ anti == pytest.approx(2 * b.m / 3 * b.h**2 / 9, rel=1e-12)


def test_reference_holds_the_bars_longitudinal_inertia():
    """Against the full model, body pitch of the reference is within 1e-4 (the bars' inertia
    2m h² is in it); without the term it is 7e-4 high (docs/model.md §3.11)."""
    v = paper_vehicle().like_for_like()
    ref, full = reference_model(v), registry.build(registry.FULL, v)
    f_ref = undamped_modes(ref, 30.0)
    f_full = undamped_modes(full, 30.0)
    pitch = "carriage body pitch"
    with_term = f_ref.frequency_hz[f_ref.find(pitch)] / f_full.frequency_hz[f_full.find(pitch)] - 1
    bare = LinearModel(**{**{k: getattr(ref, k) for k in ("C", "K", "P", "R", "dof_labels", "axle_offsets",
                                                            "body_rows", "bar_rows", "components", "bogie_rows",
                                                            "geometry", "line_density", "row_order")},
                          "M": ref.M - ref.info["axial_mass"]})
    fb = undamped_modes(bare, 30.0)
    without = fb.frequency_hz[fb.find(pitch)] / f_full.frequency_hz[f_full.find(pitch)] - 1
    assert abs(with_term) < 1e-4
    assert without > 5e-4


CASES = {
    "ABBs-spring": lambda: paper_vehicle("spring").like_for_like(),
    "new ABB, 8.48 m bars": lambda: paper_vehicle().like_for_like().with_bar_length(8.48).with_fastening(kz=1e9, K=5),
}


@pytest.mark.parametrize("name", list(CASES))
def test_estimate_holds_against_the_full_model(name):
    """modal-1 and enriched on two vehicles against the full model: body bending and comfort
    estimates ≥ the actual |error|, effectivity ≤ 3 where the actual error is ≥ 0.1 %
    (the one-mode model's body bending error here is 20–37 %: an estimate a tenth as large fails)."""
    v = CASES[name]()
    speeds = (100.0, 250.0)
    case = Case(v, (registry.modal(1), registry.ENRICHED), speeds_kmh=speeds, frf_speeds_kmh=speeds,
                estimates=True)
    r = evaluate(case)
    big = 0
    for m in ("modal-1", "enriched"):
        c, e = r.comparisons[m], r.estimates[m]
        pairs = [(abs(c.body_bending_error), e.body_bending)] + list(zip(np.abs(c.comfort_error[:, 0]),
                                                                          e.comfort_error[:, 0]))
        for actual, est in pairs:
            assert est >= actual, (m, actual, est)
            if actual >= 1e-3:
                assert est / actual <= 3.0
                big += 1
    assert big >= 2
    assert r.comparisons["modal-1"].body_bending_error > 0.1


def test_estimates_without_the_full_model_and_in_json():
    """No reference model: the estimates are there (relative, positive), and in as_dict."""
    v = paper_vehicle().like_for_like()
    case = Case(v, (registry.ENRICHED,), reference=None, speeds_kmh=(0.0, 200.0), frf_speeds_kmh=(200.0,),
                estimates=True)
    r = evaluate(case)
    e = r.estimates["enriched"]
    assert e.body_bending > 0 and np.all(e.frf_error > 0)
    assert math.isnan(e.comfort_error[0, 0]) and e.comfort_error[1, 0] > 0
    d = r.as_dict()["models"]["enriched"]["error_estimate"]
    assert d["body_bending_error_estimate"] == e.body_bending
    assert all(m["error_estimate"] is None or m["error_estimate"] > 0 for m in d["modes"])


def test_a_failed_estimate_leaves_the_models_answers(monkeypatch):
    """The reference cannot be built (here: made to fail): the model's results stand, the estimate
    is missing with its reason (CaseResult.estimate_failed), and a sweep row keeps its values."""
    import reduced.estimator as est
    from validation.sweep.point import evaluate as point_evaluate, make_tasks
    from validation.sweep.spec import default_vehicle_text

    def broken(*a, **k):
        raise ValueError("no reference here")

    monkeypatch.setattr(est, "reference_model", broken)
    case = Case(paper_vehicle().like_for_like(), (registry.ENRICHED,), reference=None, speeds_kmh=(200.0,),
                estimates=True)
    r = evaluate(case, failures=(ValueError,))
    assert "enriched" in r.results and not r.failed and not r.estimates
    assert "no reference here" in r.estimate_failed["enriched"]
    rows = point_evaluate(make_tasks([{"bar_length": 6.88}], default_vehicle_text(), "ore-b176-low", ("enriched",),
                                     (200.0,))[0])
    assert rows[0]["error"] is None and rows[0]["comfort_index"] > 0 and rows[0]["comfort_error_estimate"] is None


def test_a_reference_with_80_modes_is_the_same_vehicle():
    """The estimates' reference takes at least the spec's modes: with 80 its mass matrix is
    positive definite and its modes below 30 Hz are those of the 20-mode reference to 1e-5 (the
    same physics; the series has converged far below that in the band). Before, one Gauss panel
    per interval did not resolve the modes: body pitch came out at 0.64 Hz instead of 1.52 Hz."""
    v = paper_vehicle().like_for_like()
    f = {}
    for n in (20, 80):
        m = reference_model(v, n, n)
        assert np.linalg.eigvalsh(m.M).min() > 0
        w2 = sla.eigh(m.K, m.M, eigvals_only=True)
        f[n] = np.sqrt(np.abs(w2[w2 < (2 * np.pi * 30) ** 2])) / (2 * np.pi)
    assert f[80].shape == f[20].shape
    assert np.allclose(f[80], f[20], rtol=1e-5)


def test_a_reference_it_cannot_resolve_is_refused_and_the_model_stands(capsys):
    """With 200 modes the leftover correction shapes are round-off (a mass matrix not positive
    definite): the reference is refused naming the sizes, and ``reduced modes --json`` reports
    the modes with "no error estimate" and the reason (it failed with LinAlgError before)."""
    import json

    import reduced.cli as rcli

    with pytest.raises(ValueError, match=r"body_modes = 200.*not resolved"):
        reference_model(paper_vehicle().like_for_like(), 200, 200)
    assert rcli.cli(["modes", "--body-modes", "200", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["error_estimate"] is None and "not resolved" in doc["note"] and len(doc["modes"]) > 200
