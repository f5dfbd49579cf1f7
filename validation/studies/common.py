"""Helpers shared by the studies."""

from __future__ import annotations

import math

import numpy as np



def peak(f_hz, H, band=(3.0, 30.0)):
    """(frequency [Hz], |H|) of the largest |H| within ``band`` (refined by a parabola in log|H|)."""
    f = np.asarray(f_hz)
    a = np.abs(np.asarray(H))
    sel = np.flatnonzero((f >= band[0]) & (f <= band[1]))
    k = sel[np.argmax(a[sel])]
    if 0 < k < f.size - 1 and a[k - 1] > 0 and a[k + 1] > 0:
        y0, y1, y2 = np.log(a[k - 1 : k + 2])
        den = y0 - 2 * y1 + y2
        if den < 0 and np.isclose(f[k + 1] - f[k], f[k] - f[k - 1]):
            d = 0.5 * (y0 - y2) / den
            return float(f[k] + d * (f[k + 1] - f[k])), float(np.exp(y1 - 0.25 * (y0 - y2) * d))
    return float(f[k]), float(a[k])


def fmt_k(K: float) -> str:
    return "∞" if math.isinf(K) else f"{K:g}"


def rel(a, b) -> float:
    return float(a) / float(b) - 1.0


RICHARDSON_ORDERS = (0.5, 4.0)  # observed orders accepted as asymptotic (theory: ~1 for point moments)


def richardson(f20, f40, f80):
    """(f∞ estimate, observed order p) from N = 20, 40, 80; (f80, p) — no extrapolation — when p
    is outside RICHARDSON_ORDERS, (f80, nan) when the differences do not shrink monotonically."""
    d1, d2 = f20 - f40, f40 - f80
    if d1 == 0 or d2 == 0 or d1 * d2 < 0:
        return f80, math.nan
    p = math.log2(d1 / d2)
    if not RICHARDSON_ORDERS[0] <= p <= RICHARDSON_ORDERS[1]:
        return f80, p
    return f80 - d2 / (2**p - 1), p
