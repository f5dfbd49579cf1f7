"""Wb frequency weighting (EN 12299 / ISO 2631-4) and the EN 12299 comfort procedure.

Wb(s) = band limit × acceleration–velocity transition × upward step (docs/model.md §6.2):

    Hh = s²/(s² + ω1 s/Q1 + ω1²),  Hl = 1/(1 + s/(Q1 ω2) + s²/ω2²),  Q1 = 1/√2,
    Ht = K (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²),
    Hs = (1 + s/(Q5 ω5) + s²/ω5²)/(1 + s/(Q6 ω6) + s²/ω6²),

parameters from :data:`carriage.reference.WB_PARAMETERS` ("EN12299" by default, "ISO2631").

The digital filter for sampled histories is the bilinear transform of each section,
pre-warped at the section's own corner frequency, run causally (``sosfilt``: its magnitude is
|Wb|, where ``filtfilt`` would give |Wb|²). :func:`wb_filter` checks on a dense grid that
its magnitude follows the analogue one within ``tolerance`` (2 %) up to ``f_check``
(80 Hz) and refuses sample rates that cannot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from .reference import WB_PARAMETERS
from .validate import array, number, positive

STANDARDS = tuple(WB_PARAMETERS)
_Q1 = 1.0 / math.sqrt(2.0)


def _params(standard: str):
    if standard not in WB_PARAMETERS:
        raise ValueError(f"standard = {standard!r} must be one of {STANDARDS}")
    return WB_PARAMETERS[standard]


def check_standard(standard: str) -> str:
    """``standard`` if it is a Wb parameter set (:data:`STANDARDS`), else ValueError naming it."""
    _params(standard)
    return standard


def wb_sections(standard: str = "EN12299"):
    """Analogue sections [(b, a, f_corner [Hz]), …]: polynomials in s, highest power first."""
    p = _params(standard)
    w = {k: 2 * np.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6")}
    return [
        (np.array([1.0, 0.0, 0.0]), np.array([1.0, w["f1"] / _Q1, w["f1"] ** 2]), p["f1"]),
        (np.array([w["f2"] ** 2]), np.array([1.0, w["f2"] / _Q1, w["f2"] ** 2]), p["f2"]),
        (
            p["K"] * np.array([1.0 / w["f3"], 1.0]),
            np.array([1.0 / w["f4"] ** 2, 1.0 / (p["Q4"] * w["f4"]), 1.0]),
            p["f4"],
        ),
        (
            np.array([1.0 / w["f5"] ** 2, 1.0 / (p["Q5"] * w["f5"]), 1.0]),
            np.array([1.0 / w["f6"] ** 2, 1.0 / (p["Q6"] * w["f6"]), 1.0]),
            math.sqrt(p["f5"] * p["f6"]),
        ),
    ]


def wb_response(freq_hz, standard: str = "EN12299") -> np.ndarray:
    """Complex analogue Wb(i 2π f) at frequencies f [Hz] (dimensionless)."""
    f = np.asarray(freq_hz, dtype=float)
    array("frequencies freq_hz", f.ravel(), "Hz", nonempty=False)
    s = 2j * np.pi * f
    out = np.ones_like(s)
    for b, a, _ in wb_sections(standard):
        out = out * np.polyval(b, s) / np.polyval(a, s)
    return out


def wb_magnitude(freq_hz, standard: str = "EN12299") -> np.ndarray:
    """|Wb| at frequencies f [Hz]."""
    return np.abs(wb_response(freq_hz, standard))


def _digital_sos(fs: float, standard: str) -> np.ndarray:
    rows = []
    for b, a, fc in wb_sections(standard):
        wc = 2 * np.pi * fc
        fs_warp = wc / (2.0 * math.tan(wc / (2.0 * fs)))  # s = wc/tan(wc T/2) (z−1)/(z+1)
        bz, az = signal.bilinear(b, a, fs=fs_warp)
        rows.append(signal.tf2sos(bz, az))
    return np.vstack(rows)


def wb_filter_error(sos: np.ndarray, fs: float, standard: str = "EN12299", f_max: float = 80.0) -> float:
    """max over 0.05 Hz ≤ f ≤ f_max of | |Wb_digital| / |Wb| − 1 |."""
    f = np.geomspace(0.05, f_max, 4000)
    _, hd = signal.sosfreqz(sos, worN=f, fs=fs)
    return float(np.max(np.abs(np.abs(hd) / wb_magnitude(f, standard) - 1.0)))


def wb_filter(fs: float, standard: str = "EN12299", *, tolerance: float = 0.02, f_check: float = 80.0) -> np.ndarray:
    """Second-order sections of the digital Wb at sample rate fs [Hz], for ``sosfilt``.

    Raises ValueError when the magnitude departs from the analogue one by more than
    ``tolerance`` anywhere up to ``f_check`` [Hz] (the bilinear map's error grows as (f/fs)²:
    docs/model.md §6.5).
    """
    _params(standard)
    fs = number("sample rate fs (twice f_check at least)", fs, "Hz", low=2.0 * f_check)
    p = _params(standard)
    if not fs > 2.0 * p["f2"]:
        raise ValueError(f"sample rate fs = {fs!r} Hz must exceed twice the band limit f2 = {p['f2']:g} Hz")
    sos = _digital_sos(fs, standard)
    err = wb_filter_error(sos, fs, standard, f_check)
    if err > tolerance:
        raise ValueError(
            f"sample rate fs = {fs!r} Hz is too low: the digital Wb departs from the analogue one by "
            f"{100 * err:.2f} % (> {100 * tolerance:g} %) below {f_check:g} Hz"
        )
    return sos


def wb_weight(acceleration, fs: float, standard: str = "EN12299", axis: int = -1) -> np.ndarray:
    """Wb-weighted history (causal filter from rest) of accelerations sampled at fs [Hz]."""
    return signal.sosfilt(wb_filter(fs, standard), np.asarray(acceleration, dtype=float), axis=axis)


@dataclass(frozen=True)
class ComfortIndex:
    """EN 12299 vertical comfort from a Wb-weighted history (all accelerations in m/s²).

    window_rms (nw,): r.m.s. over consecutive windows; a95: their 95th percentile;
    comfort_index: N = 6·a95; weighted_rms: √(mean of window mean squares), the r.m.s. of
    the weighted signal over the whole windows, and 6·weighted_rms, the quantity the spectral
    N = 6 aw estimates.
    """

    window_rms: np.ndarray
    a95: float
    comfort_index: float
    weighted_rms: float
    window_s: float

    @property
    def comfort_index_rms(self) -> float:
        return 6.0 * self.weighted_rms


def en12299_comfort(weighted, fs: float, window_s: float = 5.0) -> ComfortIndex:
    """EN 12299's procedure on an already Wb-weighted history sampled at fs [Hz].

    Consecutive, non-overlapping windows of ``window_s`` [s] (a trailing partial window is
    dropped); the 95th percentile is numpy's linear interpolation between order statistics.
    """
    a = np.asarray(weighted, dtype=float)
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        raise ValueError("weighted acceleration must be a 1-D array of finite values")
    fs = positive("sample rate fs", fs, "Hz")
    window_s = positive("window_s", window_s, "s")
    m = int(round(window_s * fs))
    nw = a.size // m if m > 0 else 0
    if nw < 1:
        raise ValueError(f"record of {a.size / fs:.4g} s is shorter than one window of {window_s:g} s")
    ms = np.mean(a[: nw * m].reshape(nw, m) ** 2, axis=1)
    rms = np.sqrt(ms)
    a95 = float(np.percentile(rms, 95.0))
    return ComfortIndex(rms, a95, 6.0 * a95, float(np.sqrt(ms.mean())), float(window_s))
