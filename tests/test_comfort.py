"""Wb weighting (analogue and digital) and the EN 12299 window procedure (carriage/comfort.py)."""

import math

import numpy as np
import pytest
from scipy import signal

from carriage.comfort import en12299_comfort, wb_filter, wb_filter_error, wb_magnitude, wb_weight
from carriage.reference import WB_QUOTED_MAGNITUDE

# The standards' parameters (docs/model.md §6.2), typed here independently of carriage/reference.py:
# (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K)
SETS = {
    "EN12299": (0.4, 100.0, 16.0, 16.0, 0.63, 2.5, 0.8, 4.0, 0.8, 0.4),
    "ISO2631": (0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 0.4),
}
FREQS = [0.5, 1.0, 2.0, 2.5, 4.0, 6.3, 10.0, 16.0, 31.5, 63.0, 80.0, 100.0]


def wb_independent(f, std):
    """|Wb| from real arithmetic on each factor's squared magnitude (no polynomials)."""
    f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K = SETS[std]
    q1 = 1 / math.sqrt(2)

    def second(f, fc, Q):  # |1 + s/(Q ωc) + s²/ωc²|² at s = i 2πf
        r = f / fc
        return (1 - r * r) ** 2 + (r / Q) ** 2

    hp2 = (f / f1) ** 4 / second(f, f1, q1)
    lp2 = 1 / second(f, f2, q1)
    tr2 = K**2 * (1 + (f / f3) ** 2) / second(f, f4, Q4)
    st2 = second(f, f5, Q5) / second(f, f6, Q6)
    return math.sqrt(hp2 * lp2 * tr2 * st2)


@pytest.mark.parametrize("std", list(SETS))
def test_wb_magnitude_against_the_standards_formula(std):
    expected = [wb_independent(f, std) for f in FREQS]
    np.testing.assert_allclose(wb_magnitude(FREQS, std), expected, rtol=1e-12)


@pytest.mark.parametrize("std", list(SETS))
def test_wb_close_to_the_quoted_values(std):
    # the quoted |Wb| values carry 2–3 significant figures: agree to 0.01 (a unit in the 2nd digit)
    for f, quoted in WB_QUOTED_MAGNITUDE[std].items():
        assert abs(wb_magnitude(f, std) - quoted) <= 0.01, (f, quoted)


def test_the_two_sets_differ_and_default_is_en12299():
    assert wb_magnitude(10.0) == wb_magnitude(10.0, "EN12299")
    assert abs(wb_magnitude(10.0, "ISO2631") - wb_magnitude(10.0, "EN12299")) > 0.05
    with pytest.raises(ValueError, match="standard"):
        wb_magnitude(1.0, "ISO9999")


@pytest.mark.parametrize("std", list(SETS))
@pytest.mark.parametrize("fs", [1000.0, 2000.0, 4000.0])
def test_digital_filter_follows_analogue(std, fs):
    # The bilinear map (pre-warped at each section's corner) bends the frequency axis by a
    # relative O((f/fs)²), so the magnitude error up to 80 Hz scales as (2000/fs)². Measured
    # (largest at 80 Hz): 0.0137 / 0.0034 / 0.00085 at 1/2/4 kHz for EN 12299, 0.0132 /
    # 0.0033 / 0.00082 for ISO 2631, i.e. 0.00343 (2000/fs)²: bound 0.004 (2000/fs)², a 17 %
    # margin; wb_filter's own 2 % check does not imply it
    bound = 0.004 * (2000.0 / fs) ** 2
    sos = wb_filter(fs, std)
    f = np.geomspace(0.1, 80.0, 300)
    _, h = signal.sosfreqz(sos, worN=f, fs=fs)
    assert np.max(np.abs(np.abs(h) / wb_magnitude(f, std) - 1)) < bound
    err = wb_filter_error(sos, fs, std)
    assert err < bound
    # second order: not much below the (f/fs)² law either (80 Hz is inside the range checked)
    assert err > 0.5 * bound


@pytest.mark.parametrize("f0", [1.0, 6.0, 40.0, 80.0])
def test_filtered_sine_has_the_analogue_gain(f0):
    """Time domain, causal: a sine's steady-state amplitude is |Wb| (filtfilt would give |Wb|²)."""
    fs = 2000.0
    t = np.arange(0, 40.0, 1 / fs)
    y = wb_weight(np.sin(2 * np.pi * f0 * t), fs)
    tail = y[t >= 20.0]  # the 0.4 Hz high-pass has decayed by e^{-20/0.56}
    n = int(round(fs / f0)) * int(f0 * 10)  # whole periods
    gain = math.sqrt(2 * np.mean(tail[:n] ** 2))
    assert gain == pytest.approx(wb_independent(f0, "EN12299"), rel=0.02)


def test_filter_refuses_low_sample_rates():
    with pytest.raises(ValueError, match="sample rate"):
        wb_filter(150.0)
    with pytest.raises(ValueError, match="too low"):
        wb_filter(500.0)  # bilinear map's error at 80 Hz ≈ 5.6 %


def test_en12299_windows_and_percentile():
    fs, win = 100.0, 5.0
    m = int(fs * win)
    levels = np.arange(1.0, 21.0)  # 20 windows of constant-r.m.s. ±level square waves
    sig = np.concatenate([lv * np.where(np.arange(m) % 2, 1.0, -1.0) for lv in levels])
    sig = np.append(sig, np.full(m // 2, 100.0))  # partial trailing window: dropped
    c = en12299_comfort(sig, fs, win)
    np.testing.assert_allclose(c.window_rms, levels)
    # 95th percentile of 1..20 with linear interpolation: 1 + 0.95·19 = 19.05
    assert c.a95 == pytest.approx(19.05)
    assert c.comfort_index == pytest.approx(6 * 19.05)
    assert c.weighted_rms == pytest.approx(math.sqrt(np.mean(levels**2)))
    with pytest.raises(ValueError, match="shorter than one window"):
        en12299_comfort(sig[: m - 1], fs, win)
