"""carriage.ride.time_ride on synthetic histories whose ride values are known in closed form.

A sinusoid of amplitude A [m/s²] at f [Hz] has r.m.s. A/√2 and, once the Wb filter's
start-up has died, Wb-weighted r.m.s. |Wb(f)|·A/√2; a sum of sinusoids adds mean squares
when every frequency, and every sum and difference of two, fits a whole number of cycles in
the averaging time. |Wb| is typed below from the standards' transfer function with complex
arithmetic (its parameters written out here, not read from carriage).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from carriage.ride import time_ride

FS = 2048.0  # [Hz]
# The slowest pole of Wb is the band limit's high-pass (0.4 Hz, Q = 1/√2), decaying as
# e^{−ω1 t/(2Q)} = e^{−1.78 t}: 2e-8 of the start-up left after 10 s. Restarting the filter
# at the end of the discard instead puts that start-up into the record: −0.60 % on a 1 Hz
# sinusoid's weighted r.m.s., −0.024 % at 16 Hz.
DISCARD_S = 10.0
RECORD_S = 10.0  # two EN 12299 windows of 5 s
# Frequencies are multiples of 0.2 Hz: sin² (2f) and every cross term (f ± f') complete whole
# cycles in each 5 s window, so every window's mean square is the sum of A²|Wb|²/2.
#
# The digital Wb is the bilinear transform of each section pre-warped at its corner: its
# magnitude error grows as (f/fs)², measured at 2048 Hz ≤ 1.3e-5 (10 Hz), 8e-6 (16 Hz),
# 3e-7 at 1 and 4 Hz for EN 12299 (the same order for ISO 2631): tolerance 1e-4.
WB_TOL = 1e-4

# (Q4, Q5, Q6) of the two parameter sets; both have f1 = 0.4, f2 = 100, f3 = f4 = 16,
# f5 = 2.5, f6 = 4 Hz, Q1 = 1/√2 for the band limit and gain 0.4
SETS = {"EN12299": (0.63, 0.8, 0.8), "ISO2631": (0.55, 0.9, 0.95)}


def _time_ride(a, standard="EN12299"):
    return time_ride(a, FS, standard=standard, discard_s=DISCARD_S)


def wb_abs(f, standard="EN12299"):
    """|Wb(i 2π f)| = |band limit × acceleration–velocity transition × upward step|."""
    q4, q5, q6 = SETS[standard]
    s = 2j * math.pi * np.asarray(f, dtype=float)
    w1, w2, w3, w4, w5, w6 = (2 * math.pi * fc for fc in (0.4, 100.0, 16.0, 16.0, 2.5, 4.0))
    q1 = 1 / math.sqrt(2)
    highpass = s**2 / (s**2 + s * w1 / q1 + w1**2)
    lowpass = w2**2 / (s**2 + s * w2 / q1 + w2**2)
    transition = 0.4 * (1 + s / w3) / (1 + s / (q4 * w4) + (s / w4) ** 2)
    step = (1 + s / (q5 * w5) + (s / w5) ** 2) / (1 + s / (q6 * w6) + (s / w6) ** 2)
    return np.abs(highpass * lowpass * transition * step)


def _history(freqs, amps, phases):
    t = np.arange(int(round((DISCARD_S + RECORD_S) * FS))) / FS
    return t, sum(a * np.sin(2 * math.pi * f * t + p) for f, a, p in zip(freqs, amps, phases))


def test_typed_wb_reproduces_the_published_values():
    """The expected-value function against the values the standards' curves are quoted at
    (2–3 significant figures; within half a unit of the second decimal)."""
    quoted = {"EN12299": {1.0: 0.39, 4.0: 0.82, 10.0: 1.05, 16.0: 0.92}, "ISO2631": {1.0: 0.385, 10.0: 0.975}}
    for std, pts in quoted.items():
        for f, q in pts.items():
            assert abs(wb_abs(f, std) - q) < 0.005, (std, f, float(wb_abs(f, std)), q)


@pytest.mark.parametrize("f", [0.6, 1.0, 2.4, 4.0, 10.0, 16.0])
def test_sinusoid(f):
    """A = 0.8 m/s² at f: r.m.s. A/√2, weighted r.m.s. |Wb(f)| A/√2, every window the same,
    so EN 12299's N = 6 a95 equals 6 × the weighted r.m.s."""
    A = 0.8
    _, a = _history([f], [A], [0.7])
    r = _time_ride(a)
    aw = wb_abs(f) * A / math.sqrt(2)
    assert r.rms_acceleration == pytest.approx(A / math.sqrt(2), rel=1e-12)
    assert r.weighted_rms == pytest.approx(aw, rel=WB_TOL)
    assert r.comfort_index_rms == pytest.approx(6 * aw, rel=WB_TOL)
    assert r.comfort.window_rms.size == 2
    np.testing.assert_allclose(r.comfort.window_rms, aw, rtol=WB_TOL)
    assert r.comfort_index == pytest.approx(6 * aw, rel=WB_TOL)


@pytest.mark.parametrize("standard", list(SETS))
def test_sum_of_sinusoids_after_a_discarded_start_up(standard):
    """Five sinusoids (0.6–16 Hz) plus a 2 Hz burst of 3 m/s² in the first 4 s, a start-up
    that the discard must remove from every quantity (its filtered tail is e^{−1.78·6} =
    2e-5 of it by t = 10 s): r.m.s. √(Σ A²/2), weighted √(Σ |Wb|² A²/2)."""
    freqs, amps, phases = [0.6, 1.0, 4.0, 10.0, 16.0], [0.5, 0.4, 0.3, 0.2, 0.1], [0.3, 1.1, 2.0, 4.0, 5.5]
    t, a = _history(freqs, amps, phases)
    burst = t < 4.0
    a[burst] += 3.0 * np.sin(np.pi * t[burst] / 4.0) ** 2 * np.sin(2 * math.pi * 2.0 * t[burst])
    r = _time_ride(a, standard)
    amps = np.asarray(amps)
    assert r.rms_acceleration == pytest.approx(math.sqrt(np.sum(amps**2) / 2), rel=1e-12)
    aw = math.sqrt(np.sum((wb_abs(freqs, standard) * amps) ** 2) / 2)
    assert r.weighted_rms == pytest.approx(aw, rel=WB_TOL)
    np.testing.assert_allclose(r.comfort.window_rms, aw, rtol=WB_TOL)
    assert r.comfort_index == pytest.approx(6 * aw, rel=WB_TOL)


# At the time domain's sampling rate 1/STEP (1024 Hz, validation.timedomain.STEP) the digital Wb's
# error grows as (f/fs)²: measured 1.3e-6 / 1.4e-6 / 5.2e-5 / 3.0e-5 at 1 / 4 / 10 / 16 Hz, then
# −3.0e-3 at 40 Hz and −1.3e-2 at 80 Hz, where |Wb| is 0.39 and 0.16 of its peak: the
# comfort index, carried by 1–16 Hz, moves by less (docs/model.md §3.10, the step study).
TIME_DOMAIN_WB_TOL = {1.0: 1e-4, 4.0: 1e-4, 10.0: 1.5e-4, 16.0: 1e-4, 40.0: 6e-3, 80.0: 2.5e-2}


@pytest.mark.parametrize("f", list(TIME_DOMAIN_WB_TOL))
def test_sinusoid_at_the_time_domain_rate(f):
    from validation.timedomain import STEP

    fs = 1.0 / STEP
    t = np.arange(int(round((DISCARD_S + RECORD_S) * fs))) / fs
    A = 0.8
    r = time_ride(A * np.sin(2 * math.pi * f * t + 0.7), fs, discard_s=DISCARD_S)
    assert r.weighted_rms == pytest.approx(wb_abs(f) * A / math.sqrt(2), rel=TIME_DOMAIN_WB_TOL[f])
