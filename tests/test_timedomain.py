"""Full (Exudyn) model in the time domain against its linear model and the spectral ride values.

One short honest case (250 km/h, 6 s start-up + a 10 s record at validation.timedomain.STEP);
the three-speed study with 25 s records is ``python -m validation.timedomain``.

Track: a spectral-representation realisation whose period is the record (carriage.track):
over exactly one period a linear response's mean square is the same for every seed, so the
comparison with the spectral value is deterministic (a 10 s record of a random process
would carry a standard error of ~1/√(πζf T) ≈ 0.55 on the mean square of the body's bounce,
ζ = 0.09 at 1.15 Hz, and 0.75 on the bars' bounce, ζ = 0.0025 at 22.5 Hz). What separates the
one-period value from the spectral integral is computed from the linear model (budget terms
below); the tolerances are a few times what this case measures (seed 0), so that a wrong
step in the time pipeline (e.g. the Wb filter restarted after the discard: +0.54 % on the
body centre's comfort index) fails.
"""

import numpy as np
import pytest

from carriage.parameters import paper_vehicle
from validation.timedomain import POINTS, run_case


# Measured on this case (Exudyn at STEP = 2⁻¹⁰ s, default mesh), per point:
#               rms_rel   comfort_rel  quadrature  transient  step      time-vs-linear  N_time/N_trap−1
# body-centre   +1.1e-3   +7.6e-4      −1.5e-3     +2.4e-3    +1.4e-4   4.0e-4          −3.0e-5
# bogie1        +7.1e-4   +5.0e-4      −1.2e-5     +7.1e-4    +3.1e-5   1.7e-4          −0.9e-5
# bogie2        −2.4e-4   −1.7e-4      −4.6e-4     +2.2e-4    +1.5e-5   1.3e-4          −1.4e-5
# bar-centre    +1.1e-3   +7.7e-4      +4.6e-6     −9.4e-4    +1.9e-3   1.8e-3          +2.2e-4
# rms_rel = (1 + quadrature)(1 + transient)(1 + step)(1 + e) − 1, |e| ≤ time-vs-linear
# (Minkowski): the budget terms make it ("step": the linear model's trapezoidal-rule record
# against its exact one, the step's frequency warp, largest at the bars' lightly damped bounce).
# Likewise for the Wb-weighted signals: comfort_rel = (N_time/N_trap)(N_trap/N_spectral) − 1
# with Exudyn and the trapezoidal linear record both weighted from t = 0 (last column).
BUDGET_TOL = 5e-3  # quadrature, transient and step, max 2.4e-3 (body centre's transient)
RMS_TOL = 3e-3  # max 1.1e-3 (body and bar centre)
COMFORT_TOL = {"body-centre": 1.5e-3, "bogie1": 1.5e-3, "bogie2": 1.5e-3,  # max 7.6e-4
               "bar-centre": 5e-3}  # 7.7e-4; the bars' start-up transient and the step's warp
# Exudyn history through time_ride vs the trapezoidal linear history weighted directly, same
# record: max 3.0e-5 on the body and bogies, 2.2e-4 at the bar centre (generalized-α's damping
# at ρ∞ = 0.9 on the bars' bounce; without the fast integration's Jacobian refresh 1.6e-5 and
# 2.9e-4: the Newton tolerance's share moves these single statistics either way); restarting the Wb filter after the discard gives
# +5.0e-3 / +2.0e-3 / +1.0e-3 / +4.0e-3
TIME_VS_TRAP_COMFORT_TOL = {"body-centre": 2e-4, "bogie1": 2e-4, "bogie2": 2e-4, "bar-centre": 1e-3}


@pytest.fixture(scope="module")
def case():
    return run_case(paper_vehicle("abb").like_for_like(), 250.0, record_s=10.0, discard_s=6.0, seed=0)


@pytest.mark.slow
def test_time_vs_linear(case):
    """Exudyn history vs the linear model (models.build_linear) integrated from rest by the
    trapezoidal rule on the same steps, same faded input, within 1 %.

    Measured ≤ 0.05 % on the body, 0.2 % at the bar centre (generalized-α's numerical damping at
    ρ∞ = 0.9 on the bars' bounce, ζ = 0.0025); the exact lsim differs by 11 % there (the step's
    frequency warp (ωh)²/12 at 22.5 Hz over ζ): the trapezoidal reference is what separates
    the time integration of the nonlinear model from the step's known warp.
    """
    assert set(case["points"]) == set(POINTS)
    for p, r in case["points"].items():
        assert r["time_vs_linear_rel_rms_error"] < 0.01, p
        assert r["time_vs_linear_rel_rms_error_from_fade"] < 0.01, p  # the transient too


@pytest.mark.slow
def test_time_vs_spectral(case):
    for p, r in case["points"].items():
        # deterministic budget of the design, from the linear model: one-period sum vs the
        # integral (Δf = 0.1 Hz against the bars' half-width 0.056 Hz) and the start-up
        # transient left after 6 s (measured values above the fixture)
        assert abs(r["budget_quadrature"]) < BUDGET_TOL, p
        assert abs(r["budget_transient"]) < BUDGET_TOL, p
        assert abs(r["budget_step"]) < BUDGET_TOL, p
        assert abs(r["rms_rel_error"]) < RMS_TOL, p
        # 6 × Wb-weighted r.m.s. over the record against spectral N = 6 aw (digital Wb within
        # the analogue's within the step's budget at 1024 Hz)
        assert abs(r["comfort_rel_error"]) < COMFORT_TOL[p], p
        n_trap = r["comfort_linear_lsim"] * (1 + r["budget_step_comfort"])
        assert abs(r["comfort_rms_time"] / n_trap - 1) < TIME_VS_TRAP_COMFORT_TOL[p], p
        # EN 12299's 6·a95 over the two whole 5-s windows is a different statistic: reported
        assert np.isfinite(r["comfort_en12299_time"]) and r["comfort_en12299_time"] > 0


def test_interval_of_the_mean():
    """Student-t interval of the mean typed out: values 1, 2, 3, 4 → mean 2.5, s = √(5/3),
    t(0.975, 3) = 3.182446; the spectral value inside after the deterministic budget only."""
    from validation.timedomain import interval

    iv = interval([1.0, 2.0, 3.0, 4.0], spectral=2.0)
    half = 3.182446305284263 * np.sqrt(5.0 / 3.0) / 2.0
    assert iv["mean"] == 2.5 and iv["n"] == 4
    assert iv["low"] == pytest.approx(2.5 - half, rel=1e-12) and iv["high"] == pytest.approx(2.5 + half, rel=1e-12)
    assert iv["width_rel"] == pytest.approx(half, rel=1e-12) and iv["spectral_inside"]
    # a narrow interval: 10.0 ± 0.0127 (t(0.975, 1) = 12.706 · 0.001): 10.02 outside, inside once
    # the interval is divided by 1 + a budget of −0.2 %
    tight = interval([9.999, 10.001], spectral=10.02)
    assert not tight["spectral_inside"] and not tight["spectral_inside_raw"]
    assert interval([9.999, 10.001], spectral=10.02, quadrature=-0.002)["spectral_inside"]
    one = interval([3.0], spectral=3.0)
    assert one["low"] is None and one["spectral_inside"] is None


def test_the_table_says_how_far_outside():
    """The CLI's verdict per quantity: "inside", or the spectral value's distance from the
    budget-corrected interval relative to it. 10.0 ± 0.0127 against 10.02: 10.0127 is 0.0073
    below, 0.0364 %; above the interval (spectral 9.98) likewise; with a +0.1 % budget the
    interval ends move to 10.0127 / 1.001."""
    from validation.timedomain import _inside, interval

    half = 12.706204736174698 * 0.001  # t(0.975, 1) · s/√2, s = 0.001·√2
    assert _inside(interval([9.999, 10.001], spectral=10.02)) == f"outside by {100 * (10.02 - 10 - half) / 10.02:.4f} %"
    assert _inside(interval([9.999, 10.001], spectral=9.98)) == f"outside by {100 * (10 - half - 9.98) / 9.98:.4f} %"
    assert _inside(interval([9.999, 10.001], spectral=10.02, quadrature=1e-3)) == \
        f"outside by {100 * (10.02 - (10 + half) / 1.001) / 10.02:.4f} %"
    assert _inside(interval([9.999, 10.001], spectral=10.0)) == "inside"
    assert _inside(interval([10.0], spectral=10.0)) == "no interval (one realisation)"


def test_realisations_are_independent_seeds_on_the_engine(monkeypatch):
    """N realisations: seeds seed … seed+N−1 through the sweep's serial engine, each a different
    track (different histories), summarised per point; a failing realisation stops the run (the
    serial engine lets its exception through; on Dask its error row becomes a RuntimeError)."""
    import validation.sweep.engine as engine
    from validation import timedomain as vtd

    calls = []
    real_run = engine.run
    monkeypatch.setattr(engine, "run", lambda tasks, *a, **k: calls.append(len(tasks)) or real_run(tasks, *a, **k))
    v = paper_vehicle("none").like_for_like()
    res = vtd.realisations(v, 200.0, 2, seed=7, record_s=5.0, discard_s=1.0, step=1e-3, points=["body-centre"])
    assert calls == [2] and res["seeds"] == [7, 8] and [c["seed"] for c in res["cases"]] == [7, 8]
    a, b = (c["points"]["body-centre"]["rms_time"] for c in res["cases"])
    assert a != b  # other phases, other start-up transients
    iv = res["summary"]["body-centre"]["rms"]
    assert iv["n"] == 2 and iv["low"] <= iv["mean"] <= iv["high"]
    monkeypatch.setattr(vtd, "run_case", lambda *a, **k: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        vtd.realisations(v, 200.0, 1, seed=7, record_s=5.0, discard_s=1.0, step=1e-3)
