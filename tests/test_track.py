"""ORE B176 track spectrum and its seeded realisations (carriage/track.py)."""

import math

import numpy as np
import pytest
from scipy import integrate, signal, stats

from carriage.track import random_track, track_psd, track_psd_time, wavenumber_band

# ORE B176 (docs/model.md §5.1), typed here independently of carriage/reference.py
OMEGA_C, OMEGA_R = 0.8246, 0.0206
A_LOW, A_HIGH = 4.032e-7, 1.080e-6


@pytest.mark.parametrize(
    "omega, level, expected",
    [
        # S = A Ωc² / ((Ω² + Ωr²)(Ω² + Ωc²)), evaluated by hand (4 significant figures)
        (0.1, "low", 4.032e-7 * 0.67996516 / (0.01042436 * 0.68996516)),  # 3.812e-5
        (1.0, "low", 4.032e-7 * 0.67996516 / (1.00042436 * 1.67996516)),  # 1.631e-7
        (2 * math.pi / 10, "high", 1.080e-6 * 0.67996516 / (0.39520854 * 1.07474934)),  # 1.729e-6
        (10.0, "high", 1.080e-6 * 0.67996516 / (100.00042436 * 100.67996516)),  # 7.294e-11
    ],
)
def test_psd_at_reference_wavenumbers(omega, level, expected):
    assert track_psd(omega, level) == pytest.approx(expected, rel=1e-6)


def test_psd_limits_and_levels_not_swapped():
    assert track_psd(0.0, "low") == pytest.approx(A_LOW / OMEGA_R**2, rel=1e-12)
    big = 1e3  # S → A Ωc²/Ω⁴
    assert track_psd(big, "high") == pytest.approx(A_HIGH * OMEGA_C**2 / big**4, rel=1e-5)
    w = np.geomspace(1e-3, 50, 20)
    ratio = track_psd(w, "high") / track_psd(w, "low")
    np.testing.assert_allclose(ratio, A_HIGH / A_LOW, rtol=1e-12)  # high level is the rougher one
    assert np.all(ratio > 2.6)


def test_time_psd_conserves_variance():
    V = 160 / 3.6
    lo, hi = 0.1, 5.0  # rad/m
    s_int = integrate.quad(track_psd, lo, hi, args=("low",), limit=200)[0]
    g_int = integrate.quad(lambda w: track_psd_time(w, 3.6 * V, "low"), V * lo, V * hi, limit=200)[0]
    assert g_int == pytest.approx(s_int, rel=1e-9)


def test_bad_inputs():
    with pytest.raises(ValueError, match="level"):
        track_psd(1.0, "medium")
    with pytest.raises(ValueError, match="wavenumber"):
        track_psd(-1.0)
    with pytest.raises(ValueError, match="speed"):
        track_psd_time(1.0, 0.0)
    with pytest.raises(ValueError, match="period"):
        random_track(-5.0)
    with pytest.raises(ValueError, match="too short"):
        random_track(1.0, speed_kmh=250, band_hz=(0.5, 1.0))
    with pytest.raises(ValueError, match="band_hz"):
        random_track(100.0, band_hz=(10.0, 1.0))


def test_band_covers_the_speed_range():
    lo, hi = wavenumber_band((0.5, 100.0), (50.0, 250.0))
    assert lo == pytest.approx(2 * math.pi * 0.5 / (250 / 3.6))
    assert hi == pytest.approx(2 * math.pi * 100.0 / (50 / 3.6))
    tr = random_track(1500.0, seed=1)
    half = 0.5 * tr.d_wavenumber  # the edge harmonics' cells straddle the band's ends
    assert tr.wavenumber.min() - half <= lo < tr.wavenumber.min() + half
    assert tr.wavenumber.max() - half < hi <= tr.wavenumber.max() + half


def test_same_seed_same_track_bit_for_bit():
    x = np.linspace(-30.0, 2500.0, 20001)
    a = random_track(2000.0, seed=42)
    b = random_track(2000.0, seed=42)
    assert np.array_equal(a.elevation(x), b.elevation(x))
    assert np.array_equal(a.slope(x), b.slope(x))
    c = random_track(2000.0, seed=43)
    assert not np.allclose(a.elevation(x), c.elevation(x))


def test_periodic_interpolation_matches_series():
    tr = random_track(500.0, speed_kmh=(50, 250), seed=7)
    x = np.random.default_rng(0).uniform(-100.0, 1100.0, 600)
    z, s = tr.exact_elevation(x), tr.exact_slope(x)
    # cubic Hermite on a grid of 32 points per shortest wavelength: each component's error
    # ≤ (Ω dx)⁴/384 = 3.9e-6 of its amplitude; the sum's error is far below 1e-5 of the r.m.s.
    assert np.max(np.abs(tr.elevation(x) - z)) < 1e-5 * z.std()
    assert np.max(np.abs(tr.slope(x) - s)) < 1e-5 * s.std()
    np.testing.assert_allclose(tr.elevation(x + tr.period), tr.elevation(x), atol=1e-12 * z.std())
    # the slope is the derivative of the elevation
    h = 1e-4
    fd = (tr.exact_elevation(x + h) - tr.exact_elevation(x - h)) / (2 * h)
    assert np.max(np.abs(fd - s)) < 1e-4 * s.std()


def test_variance_is_the_psd_integral():
    tr = random_track(4000.0, speed_kmh=200.0, seed=3)
    lo, hi = wavenumber_band((0.5, 100.0), 200.0)
    exact = integrate.quad(track_psd, lo, hi, limit=400, points=[OMEGA_R, OMEGA_C])[0]
    # midpoint rule with cells ΔΩ = 1.6e-3 rad/m: error ≈ ΔΩ²/24 ∫S'' dΩ = ΔΩ²/24 (S'(hi) − S'(lo))
    dw, h = tr.d_wavenumber, 1e-6
    dS = lambda w: (track_psd(w + h) - track_psd(w - h)) / (2 * h)
    bound = dw**2 / 24 * abs(dS(hi) - dS(lo))
    assert abs(tr.variance - exact) < 2 * bound + 1e-9 * exact
    assert bound < 2e-4 * exact
    x = np.arange(0.0, tr.period, 0.02)
    assert np.mean(tr.elevation(x) ** 2) == pytest.approx(tr.variance, rel=1e-6)  # one full period


def test_welch_psd_within_its_statistical_band():
    L, dx = 20000.0, 0.25  # [m]
    tr = random_track(L, speed_kmh=100.0, band_hz=(0.5, 20.0), seed=11)
    x = np.arange(0.0, L, dx)
    seg = 400  # 100 m segments, Hann, 50 % overlap
    f, P = signal.welch(tr.elevation(x), fs=1 / dx, nperseg=seg, noverlap=seg // 2)
    w, S_est = 2 * np.pi * f, P / (2 * np.pi)  # per cycle/m → per rad/m
    lo, hi = tr.wavenumber.min(), tr.wavenumber.max()
    res = 2 * np.pi / (seg * dx)
    inner = (w > lo + 3 * res) & (w < hi - 3 * res)  # away from the band edges' leakage
    ratio = S_est[inner] / track_psd(w[inner])
    # Welch with K segments (Hann, 50 % overlap): ν ≈ 2K/1.056 degrees of freedom
    K = (x.size - seg) // (seg // 2) + 1
    nu = 2 * K / 1.056
    lo_q, hi_q = stats.chi2.ppf([0.5e-4, 1 - 0.5e-4], nu) / nu
    assert inner.sum() > 50
    assert np.all((ratio > lo_q) & (ratio < hi_q)), (ratio.min(), ratio.max(), lo_q, hi_q)
    # mean over the bins: standard error √(2/ν/M); 5σ
    assert abs(ratio.mean() - 1) < 5 * math.sqrt(2 / nu / ratio.size)
