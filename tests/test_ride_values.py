"""The harness's ride values (r.m.s. acceleration [m/s²], comfort index N = 6 aw [-]) against an
independent route: hand-typed ORE B176 spectrum and EN 12299 Wb, an own harmonic solve of
M q̈ + C q̇ + K q = P ż + R z, and composite Simpson on a dense uniform grid over 0.5–100 Hz.
Also the ride study's CI-gate check without ABBs."""

from __future__ import annotations

import math

import numpy as np
import pytest

import reduced
from carriage.linear import LinearModel
from carriage.parameters import paper_vehicle
from validation.catalogue import RIDE_POINTS
from validation.checks import load_thresholds
from validation.evaluation import HEADLINE_SPEEDS_KMH, Case, Comparison, model_result
from validation.registry import FULL, PAPER, build, modal
from validation.studies import ride as ride_study
from validation.study import Context


# --- the harness, called in one place ----------------------------------------------------------
def _paper_model(variant: str) -> LinearModel:
    return reduced.build(paper_vehicle(variant), 1, 1)


def _harness_ride(model, speeds_kmh, points=RIDE_POINTS):
    """The ride values every study, command and sweep reports (validation.evaluation)."""
    case = Case(paper_vehicle(), (), reference=None, speeds_kmh=tuple(speeds_kmh), ride_points=tuple(points))
    return model_result(case, PAPER, model).ride


def _ride_study():
    return ride_study.compute_reference(Context(quick=True, thresholds=load_thresholds()))


def _gate(data, thresholds=None):
    return ride_study.checks(data, thresholds or load_thresholds())


# --- the independent route ---------------------------------------------------------------------
BETA_L = 4.730040744862704  # first root of cos x cosh x = 1
LC, LC1, LC2 = 26.4, 22.7, 3.7  # body length, secondary suspensions from the rear end [m]
AXLES = (10.78, 8.22, -8.22, -10.78)  # ac ± ab ahead of the vehicle centre [m]


def _free_free_mode(x: float, length: float = LC) -> float:
    """Y(x) = sin αx + sinh αx + D (cos αx + cosh αx), the paper's normalisation."""
    a = BETA_L / length
    d = (math.sin(BETA_L) - math.sinh(BETA_L)) / (math.cosh(BETA_L) - math.cos(BETA_L))
    return math.sin(a * x) + math.sinh(a * x) + d * (math.cos(a * x) + math.cosh(a * x))


def _ore_b176_low(omega_spatial):
    """S(Ω) [m²/(rad/m)], Ω [rad/m]: A Ωc² / ((Ω² + Ωr²)(Ω² + Ωc²)), low level."""
    A, wc, wr = 4.032e-7, 0.8246, 0.0206
    return A * wc**2 / ((omega_spatial**2 + wr**2) * (omega_spatial**2 + wc**2))


def _wb_en12299(f_hz):
    """Complex Wb(i 2π f) with EN 12299's parameters, each section written out."""
    s = 2j * np.pi * np.asarray(f_hz)
    w1, w2, w4, w5, w6 = (2 * np.pi * f for f in (0.4, 100.0, 16.0, 2.5, 4.0))
    w3, q1 = w4, 1 / math.sqrt(2)
    high_pass = s**2 / (s**2 + w1 * s / q1 + w1**2)
    low_pass = 1 / (1 + s / (q1 * w2) + (s / w2) ** 2)
    transition = 0.4 * (1 + s / w3) / (1 + s / (0.63 * w4) + (s / w4) ** 2)
    step = (1 + s / (0.8 * w5) + (s / w5) ** 2) / (1 + s / (0.8 * w6) + (s / w6) ** 2)
    return high_pass * low_pass * transition * step


def _simpson(y, h):
    """Composite Simpson on uniform spacing h along the last axis (odd number of points)."""
    assert y.shape[-1] % 2 == 1
    return h / 3 * (y[..., 0] + y[..., -1] + 4 * y[..., 1:-1:2].sum(-1) + 2 * y[..., 2:-1:2].sum(-1))


def _independent_ride(model: LinearModel, rows, speeds_kmh, n: int = 40_001):
    """(rms acceleration, comfort index), each (nv, p), for output rows (p, n_dof).

    Default grid: 0.0025 Hz, ~100 points per half-power width of the narrowest peak (body
    bending, 2ζf ≈ 0.24 Hz); 20 001 points already agree with 400 001 to 8e-11."""
    f = np.linspace(0.5, 100.0, n)
    w = 2 * np.pi * f
    x = np.empty((n, model.n, 4), dtype=complex)
    for a in range(0, n, 4096):
        ww = w[a : a + 4096, None, None]
        x[a : a + 4096] = np.linalg.solve(-(ww**2) * model.M + 1j * ww * model.C + model.K,
                                          1j * ww * model.P + model.R)
    h = np.einsum("pn,fnj->fpj", np.asarray(rows, dtype=float), x)  # (nf, p, 4) per wheelset
    wb2 = np.abs(_wb_en12299(f)) ** 2
    rms, comfort = [], []
    for vk in speeds_kmh:
        v = vk / 3.6
        ht = np.einsum("fpj,fj->fp", h, np.exp(1j * np.outer(w, model.axle_offsets) / v))
        ga = w[:, None] ** 4 * np.abs(ht) ** 2 * (_ore_b176_low(w / v) / v)[:, None]
        rms.append(np.sqrt(_simpson(ga.T, w[1] - w[0])))
        comfort.append(6.0 * np.sqrt(_simpson((ga * wb2[:, None]).T, w[1] - w[0])))
    return np.array(rms), np.array(comfort)


def _body_rows(model: LinearModel):
    """Rows of body centre, above bogie 1, above bogie 2: zc + (xc − lc/2) θc + Yc(xc) Tc."""
    rows = np.zeros((3, model.n))
    iz, it, ib = (model.dof_labels.index(s) for s in ("zc", "θc", "Tc1"))
    for k, xc in enumerate((LC / 2, LC1, LC2)):
        rows[k, iz], rows[k, it], rows[k, ib] = 1.0, xc - LC / 2, _free_free_mode(xc)
    return rows


def _sdof(f0: float, zeta: float, m: float = 1000.0) -> LinearModel:
    """Mass on a spring-damper whose base is the leading wheelset; every named point is the mass."""
    k = m * (2 * np.pi * f0) ** 2
    c = 2 * zeta * math.sqrt(k * m)
    P, R = np.zeros((1, 4)), np.zeros((1, 4))
    P[0, 0], R[0, 0] = c, k
    return LinearModel(M=np.array([[m]]), C=np.array([[c]]), K=np.array([[k]]), P=P, R=R, dof_labels=("x",),
                       axle_offsets=np.array(AXLES), body_rows=lambda x: np.ones((len(x), 1)), bar_rows=None,
                       components={"body": np.array([0])}, bogie_rows=np.zeros((2, 2, 1)),
                       geometry={"lc": 1.0, "lc1": 1.0, "lc2": 0.0}, line_density={"body": m}, name="sdof")


# The harness integrates on an adaptive grid; against the uniform grid above it is within 4.3e-7
# (measured, both variants, all points, 50–250 km/h; its documented accuracy is ~1e-5).
RTOL = 2e-6


def test_hand_typed_wb_has_the_quoted_magnitudes():
    """|Wb| of the route's own filter at 1, 4, 10, 16 Hz: 0.39, 0.82, 1.05, 0.92 (quoted to 2 digits)."""
    got = np.abs(_wb_en12299([1.0, 4.0, 10.0, 16.0]))
    np.testing.assert_allclose(got, [0.39, 0.82, 1.05, 0.92], atol=0.005)


SPEEDS = (50.0, 100.0, 150.0, 178.0, 200.0, 250.0)


@pytest.mark.parametrize("variant", ["none", "spring"])
def test_harness_ride_values_by_an_independent_route(variant):
    """validation.cases.ride on the paper-faithful model, body centre and above both bogies."""
    m = _paper_model(variant)
    np.testing.assert_allclose(m.axle_offsets, AXLES, rtol=0, atol=1e-12)
    rv = _harness_ride(m, SPEEDS)
    assert rv.points == RIDE_POINTS
    rms, comfort = _independent_ride(m, _body_rows(m), SPEEDS)
    np.testing.assert_allclose(rv.rms_acceleration, rms, rtol=RTOL)
    np.testing.assert_allclose(rv.comfort_index, comfort, rtol=RTOL)


EDGE_BUG = ("the adaptive grid drops the band's lower edge when a peak's refinement reaches across it "
            "(first point 0.500036 Hz for this oscillator: 1.9e-4 low)")


@pytest.mark.parametrize("f0, zeta", [(90.0, 0.05), (0.2, 0.1), (0.45, 0.1)])
def test_harness_ride_band_is_0p5_to_100_hz(f0, zeta):
    """An oscillator near an edge of the band (90 Hz; 0.2 Hz and 0.45 Hz, below it) makes the
    integral depend on that edge (the paper's vehicle has almost nothing above 80 Hz: 6e-7 of
    its r.m.s.)."""
    m = _sdof(f0, zeta)
    sp = (50.0, 178.0, 250.0)
    rv = _harness_ride(m, sp, ("body-centre",))
    rms, comfort = _independent_ride(m, np.ones((1, 1)), sp)
    # measured 5e-12 (90 Hz), 3.7e-7 (0.2 Hz); a band edge of 80 Hz or 0.4 Hz moves them by > 2 %
    np.testing.assert_allclose(rv.rms_acceleration, rms, rtol=RTOL)
    np.testing.assert_allclose(rv.comfort_index, comfort, rtol=RTOL)


@pytest.fixture(scope="module")
def study():
    return _ride_study()


@pytest.mark.slow
def test_ride_study_stores_independent_values(study):
    """The headline comfort indices (178, 250 km/h, body centre) and the Fig. 9 curves
    (0–250 km/h, three points) of the paper-faithful model, without ABBs and ABBs–spring."""
    mine = {}  # vehicle: {speed [km/h]: (rms (3,), comfort (3,))}
    for variant, name in (("none", "without ABBs"), ("spring", "ABBs–spring")):
        m = _paper_model(variant)
        rms, comfort = _independent_ride(m, _body_rows(m), SPEEDS)
        mine[name] = {s: (rms[k], comfort[k]) for k, s in enumerate(SPEEDS)}
    heads = {r.variant: r for r in study.comfort}
    for name, by_speed in mine.items():
        r = heads[name]
        assert r.speeds_kmh == (178.0, 250.0)
        np.testing.assert_allclose(r.paper, [by_speed[s][1][0] for s in r.speeds_kmh], rtol=RTOL)
    seen = set()
    fig9 = study.figures[0]
    sp = list(fig9.speeds_kmh)
    assert sp == [0.0, 50.0, 100.0, 150.0, 200.0, 250.0]
    for c in (c for panel in fig9.panels for c in panel.curves if c.vehicle in mine):
        by_speed, p = mine[c.vehicle], RIDE_POINTS.index(c.point)
        assert c.reduced_rms[0] == 0.0 and c.reduced_comfort[0] == 0.0  # no track input at rest
        np.testing.assert_allclose(c.reduced_rms[1:], [by_speed[s][0][p] for s in sp[1:]], rtol=RTOL)
        np.testing.assert_allclose(c.reduced_comfort[1:], [by_speed[s][1][p] for s in sp[1:]], rtol=RTOL)
        seen.add((c.vehicle, c.point))
    assert seen == {(v, p) for v in mine for p in RIDE_POINTS}


@pytest.mark.slow
def test_ride_gate_without_abbs(study):
    """Two checks, r.m.s. and comfort index: the largest |converged/full − 1| over 178 and
    250 km/h and the three body points, against the limit in thresholds.toml."""
    gate = _gate(study)
    assert len(gate) == 2 and all(c.kind == "max" for c in gate)
    v, sp = paper_vehicle("none"), HEADLINE_SPEEDS_KMH
    nconv = load_thresholds()["converged"]["body_modes"]
    rc = _harness_ride(build(modal(nconv), v), sp)
    rf = _harness_ride(build(FULL, v), sp)
    lim = load_thresholds()["ride"]["none_converged_vs_full_rel"]
    for c, (q, what) in zip(gate, (("rms_acceleration", "r.m.s. acceleration"), ("comfort_index", "comfort index"))):
        assert what in c.name
        worst = float(np.max(np.abs(getattr(rc, q) / getattr(rf, q) - 1.0)))
        assert c.value == pytest.approx(worst, rel=1e-12)
        assert c.limit == lim and c.passed


@pytest.mark.slow
def test_ride_gate_fails_above_its_limit(study):
    """The same data against a limit below the measured difference (~4e-6) must fail."""
    th = load_thresholds()
    th["ride"] = {"none_converged_vs_full_rel": 1e-9}
    gate = _gate(study, th)
    assert len(gate) == 2 and not any(c.passed for c in gate)
    assert [c.value for c in gate] == [c.value for c in _gate(study)]


def test_ride_gate_takes_the_worst_speed_and_point():
    """Synthetic errors, the largest |converged/full − 1| at the middle speed and point (and of
    opposite sign): the check's value is exactly that entry, and where it is."""
    sp = (100.0, 178.0, 250.0)
    rel_rms = np.array([[1e-4, -2e-4, 3e-4], [2e-4, -9e-4, 1e-4], [-3e-4, 1e-4, 4e-4]])  # worst -9e-4
    rel_n = np.array([[-1e-4, 2e-4, 1e-4], [3e-4, 7e-4, -2e-4], [2e-4, -1e-4, 3e-4]])  # worst 7e-4
    c = Comparison((), None, None, np.zeros((0, 1)), np.zeros((0, 1)), rel_n, rel_rms)
    data = ride_study.RideData((), (), ride_study.agreements(c, sp), 80)
    rms, comfort = _gate(data)
    assert rms.value == pytest.approx(9e-4, rel=1e-9) and "bogie1, 178 km/h" in rms.detail
    assert comfort.value == pytest.approx(7e-4, rel=1e-9) and "bogie1, 178 km/h" in comfort.detail
    assert rms.passed and comfort.passed  # both below the 0.3 % limit
