"""Frequency response of any :class:`~carriage.linear.LinearModel` to the track.

Conventions: ω [rad/s]; z_j(t) = Re(z̄_j e^{iωt}); a harmonic track z(ξ) = Z cos(2πξ/Λ) at
speed V [m/s] gives z̄_j = Z e^{iω s_j/V} with s_j the axle's offset ahead of the vehicle
centre. Displacement FRFs are per metre of track amplitude (m/m); acceleration FRFs are
−ω² times the displacement ones ((m/s²)/m).

The track-independent part, the receptance of outputs to each wheelset, is computed once
per frequency (:func:`wheelset_response`); a speed only enters as the phases
(:func:`track_phases`), so speed sweeps cost one solve per frequency.
"""

from __future__ import annotations

import math

import numpy as np

from .linear import LinearModel
from .modes import state_space_eig

_CHUNK_BYTES = 64 * 2**20  # memory cap of one batched solve


def as_omega(freq_hz) -> np.ndarray:
    """Angular frequencies [rad/s] of frequencies [Hz]; rejects non-finite or negative ones."""
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("frequencies must be a 1-D array of finite values >= 0 Hz")
    return 2 * np.pi * f


def output_rows(model: LinearModel, points) -> np.ndarray:
    """(p, n) rows for a list of named points (see :meth:`LinearModel.point_rows`) or rows."""
    if isinstance(points, np.ndarray) and points.ndim == 2:
        return points
    if isinstance(points, (str, float, int)):
        points = [points]
    return np.array([model.point_rows(p) for p in points])


def wheelset_response(model: LinearModel, omega, rows=None, method: str = "direct") -> np.ndarray:
    """Transfer from each wheelset's displacement to the outputs, (nf, p, 4) complex.

    rows: (p, n) output rows; None gives all n coordinates.
    method: "direct" solves (−ω²M + iωC + K) X = iωP + R at every ω, batched;
    "modal" sums the state-space modes (one eigen-decomposition, then O(p·n) per ω).
    """
    omega = np.asarray(omega, dtype=float)
    n = model.n
    rows = np.eye(n) if rows is None else np.asarray(rows, dtype=float)
    if rows.ndim != 2 or rows.shape[1] != n or rows.shape[0] == 0:
        raise ValueError(f"rows of shape {rows.shape} must be (p, n) = (p >= 1, {n}) output rows "
                         f"over the model's {n} coordinates")
    if method == "modal":
        return _modal_response(model, omega, rows)
    if method != "direct":
        raise ValueError(f"method = {method!r} must be 'direct' or 'modal'")
    out = np.empty((omega.size, rows.shape[0], 4), dtype=complex)
    chunk = max(1, int(_CHUNK_BYTES // (16 * n * (n + 4))))
    M, C, K, P, R = model.M, model.C, model.K, model.P, model.R
    for a in range(0, omega.size, chunk):
        w = omega[a : a + chunk, None, None]
        # −ω²M + iωC + K and iωP + R, real and imaginary parts filled in place
        D = np.empty((w.shape[0], n, n), dtype=complex)
        D.real, D.imag = K - w**2 * M, w * C
        B = np.empty((w.shape[0], n, 4), dtype=complex)
        B.real, B.imag = R, w * P
        out[a : a + chunk] = rows @ np.linalg.solve(D, B)
    return out


def _modal_response(model: LinearModel, omega, rows) -> np.ndarray:
    lam, V = state_space_eig(model)
    n = model.n
    Minv_in = np.linalg.solve(model.M, np.hstack([model.R, model.P]))
    B = np.vstack([np.zeros((n, 8)), Minv_in])
    G = np.linalg.solve(V, B)  # modal inputs, (2n, 8)
    Cv = rows @ V[:n]  # modal outputs, (p, 2n)
    s = 1j * omega[:, None]
    poles = 1.0 / (s - lam[None, :])  # (nf, 2n)
    # x̂ = V diag(1/(s−λ)) V⁻¹ [0; M⁻¹(R + sP)] ẑ
    GR, GP = G[:, :4], G[:, 4:]
    # optimize=True contracts pairwise through BLAS (10× faster for 2n ~ 300 modes)
    t0 = np.einsum("pk,fk,kj->fpj", Cv, poles, GR, optimize=True)
    t1 = np.einsum("pk,fk,kj->fpj", Cv, poles * s, GP, optimize=True)
    return t0 + t1


def track_phases(model: LinearModel, omega, speed) -> np.ndarray:
    """e^{iω s_j/V} for each wheelset: (nf, 4), or (nv, nf, 4) for an array of speeds [m/s].

    V = 0 is allowed (all phases 1; the track is then a single wavelength-free input).
    """
    omega = np.asarray(omega, dtype=float)
    v = np.asarray(speed, dtype=float)
    if np.any(~np.isfinite(v)) or np.any(v < 0):
        raise ValueError(f"speed V = {speed!r} m/s must be finite and >= 0")
    with np.errstate(divide="ignore", invalid="ignore"):
        delay = np.where(v[..., None] > 0, model.axle_offsets / np.where(v > 0, v, 1.0)[..., None], 0.0)
    angle = omega[..., :, None] * delay[..., None, :] if v.ndim else np.outer(omega, delay)
    out = np.empty(angle.shape, dtype=complex)  # e^{i angle}, without a complex exponential
    out.real, out.imag = np.cos(angle), np.sin(angle)
    return out


def track_frf(model: LinearModel, freq_hz, speed, points, *, acceleration=False, method="direct"):
    """FRF of the outputs to a harmonic track of unit amplitude at speed V [m/s], (nf, p).

    points: named points or (p, n) rows; acceleration=True gives (m/s²)/m.
    """
    try:
        V = float(speed) if np.ndim(speed) == 0 else math.nan
    except (TypeError, ValueError):
        V = math.nan
    if not (math.isfinite(V) and V > 0):
        raise ValueError(f"speed V = {speed!r} m/s must be finite and > 0, a single number, for a harmonic "
                         "track (for several speeds use wheelset_response and track_phases)")
    omega = as_omega(freq_hz)
    H = wheelset_response(model, omega, output_rows(model, points), method=method)
    out = np.einsum("fpj,fj->fp", H, track_phases(model, omega, V))
    return -(omega[:, None] ** 2) * out if acceleration else out
