"""The sweep's full-time model against Parseval's theorem on the same track realisation.

The realisation (carriage.track.random_track, seed 0) is a sum of harmonics with period
L = V·T_record, so over the record (exactly one period, in steady state) the body-centre
acceleration has the mean square Σ_k ½ |ω_k² H(ω_k) a_k|², H the full linear model's track FRF,
and its Wb-weighted mean square the same sum with |Wb(f_k)|². That route uses no time
integration, no digital filter and no spectral quadrature.
"""

import math

import numpy as np
import pytest

import models
from carriage.comfort import wb_magnitude
from carriage.frf import track_frf
from carriage.track import random_track
from validation.sweep.point import FULL_TIME_RECORD_S, evaluate, make_tasks
from validation.sweep.spec import build_vehicle, default_vehicle_text

SPEED_KMH = 200.0  # the higher speed: more content where the integrator's warp grows (f²)
POINT = {"bar_length": 6.88, "kz": 1e9, "K": 5.0}


@pytest.mark.slow
def test_full_time_rows_equal_parseval_on_the_realisation():
    text = default_vehicle_text()
    task = make_tasks([POINT], text, "ore-b176-low", ("full", "full-time"), (SPEED_KMH,))[0]
    full, timed = evaluate(task)
    assert timed["model"] == "full-time" and timed["error"] is None

    lin = models.build_linear(build_vehicle(text, POINT))
    V = SPEED_KMH / 3.6
    track = random_track(V * FULL_TIME_RECORD_S, speed_kmh=SPEED_KMH, band_hz=(0.5, 100.0), seed=0)
    f = track.wavenumber * V / (2 * np.pi)
    A = track_frf(lin, f, "body-centre", speed_kmh=SPEED_KMH, acceleration=True)["body-centre"] * track.amplitude
    rms = math.sqrt(0.5 * np.sum(np.abs(A) ** 2))
    comfort = 6.0 * math.sqrt(0.5 * np.sum(np.abs(A * wb_magnitude(f)) ** 2))

    # Measured 2.0e-4 (r.m.s.) and 5.5e-4 (comfort) at validation.timedomain.STEP = 2⁻¹⁰ s: the
    # generalized-α step's frequency warp, second order in h (at 0.25 ms the same were 3.4e-5 and
    # 1.3e-4: ×16 for ×3.9 in h; the step study gives the body centre's comfort change 0.04–0.06 %
    # at this step), the fade-in transient's remainder after 15 s (3e-5) and, for the comfort
    # index, the digital Wb filter's own warp. Tolerances ~3×; a 5 s start-up (the transient's
    # 0.9 %) fails them (3.6e-3).
    assert abs(timed["rms_acceleration"] / rms - 1) < 6e-4, (timed["rms_acceleration"], rms)
    assert abs(timed["comfort_index"] / comfort - 1) < 1.6e-3, (timed["comfort_index"], comfort)

    # the full model's modes and its spectral comfort index are the reference of the row
    assert timed["body_bending_hz"] == full["body_bending_hz"]
    assert math.isclose(timed["comfort_rel_error"], timed["comfort_index"] / full["comfort_index"] - 1,
                        rel_tol=1e-12)
    # a 10 s record's harmonics are 0.1 Hz apart; their sum against the spectral integral, with the
    # step's share: measured 1.5e-4 here (1.3e-3 at 120 km/h)
    assert abs(timed["comfort_rel_error"]) < 1e-3
    assert timed["frf_norm_rel_error"] is None
    # its note names its null columns and why: compared on the ride values only, no estimate
    assert timed["note"] == ("body_bending_rel_error: full-time is compared with the full model on the comfort index "
                             "only; frf_norm_rel_error: full-time is compared with the full model on the comfort index "
                             "only; body_bending_error_estimate: the time-domain run carries no error estimate; "
                             "comfort_error_estimate: the time-domain run carries no error estimate; "
                             "frf_norm_error_estimate: the time-domain run carries no error estimate")
