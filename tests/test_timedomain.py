"""Full (Exudyn) model in the time domain against its linear model and the spectral ride values.

One short honest case (250 km/h, 6 s start-up + a 10 s record at 0.122 ms steps);
the three-speed study with 25 s records is ``python -m validation.timedomain``.

Track: a spectral-representation realisation whose period is the record (carriage.track):
over exactly one period a linear response's mean square is the same for every seed, so the
comparison with the spectral value is deterministic (a 10 s record of a random process
would carry a standard error of ~1/√(πζf T) ≈ 0.55 on the mean square of the body's bounce,
ζ = 0.09 at 1.15 Hz, and 0.75 on the bars' bounce, ζ = 0.0025 at 22.5 Hz). What separates the
one-period value from the spectral integral is computed from the linear model and must stay
well inside the 3 % (budget terms below).
"""

import numpy as np
import pytest

from carriage.parameters import paper_vehicle
from validation.timedomain import POINTS, run_case


@pytest.fixture(scope="module")
def case():
    return run_case(paper_vehicle("abb").like_for_like(), 250.0, record_s=10.0, discard_s=6.0, seed=0)


def test_time_vs_linear(case):
    """Exudyn history vs lsim of models.build_linear from rest, same faded input, within 1 %.

    At the models' default step 0.25 ms: ≤ 0.07 % on the body; 0.8 % at the bar centre,
    the generalized-α period error (ωh)²/12 at the bars' bounce (22.5 Hz) amplified by its
    resonance (1/2ζ = 200): 2.9 / 0.8 / 0.2 % at h = 0.5 / 0.25 / 0.125 ms (second order).
    run_case uses validation.timedomain.STEP = 2⁻¹³ s, where this error is ~4× below 1 %.
    """
    assert set(case["points"]) == set(POINTS)
    for p, r in case["points"].items():
        assert r["time_vs_linear_rel_rms_error"] < 0.01, p
        assert r["time_vs_linear_rel_rms_error_from_fade"] < 0.01, p  # the transient too


def test_time_vs_spectral(case):
    for p, r in case["points"].items():
        # deterministic budget of the design, from the linear model: one-period sum vs the
        # integral (Δf = 0.1 Hz against the bars' half-width 0.056 Hz) and the start-up
        # transient left after 6 s; with the 1 % time-vs-linear bound, the triangle inequality
        # |rms(a) − rms(s)| ≤ rms(a − l) + |rms(l) − rms(s)| keeps the total within the 3 %
        assert abs(r["budget_quadrature"]) < 0.01, p
        assert abs(r["budget_transient"]) < 0.01, p
        assert abs(r["rms_rel_error"]) < 0.03, p
        # 6 × Wb-weighted r.m.s. over the record against spectral N = 6 aw (digital Wb within
        # 0.1 % of the analogue at 8192 Hz)
        assert abs(r["comfort_rel_error"]) < 0.03, p
        # EN 12299's 6·a95 over the two whole 5-s windows is a different statistic: reported
        assert np.isfinite(r["comfort_en12299_time"]) and r["comfort_en12299_time"] > 0
