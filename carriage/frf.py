"""Frequency response of any :class:`~carriage.linear.LinearModel` to the track.

Conventions: ω [rad/s]; z_j(t) = Re(z̄_j e^{iωt}); a harmonic track z(ξ) = Z cos(2πξ/Λ) at
speed V gives z̄_j = Z e^{iω s_j/V} with s_j the axle's offset ahead of the body centre
(xc = lc/2: LinearModel.axle_offsets).
Speeds in the API are km/h (keyword ``speed_kmh``), as on the command line. Displacement FRFs are per metre of track amplitude (m/m); acceleration FRFs are
−ω² times the displacement ones ((m/s²)/m).

The track-independent part, the receptance of outputs to each wheelset, is computed once
per frequency (:func:`wheelset_response`); a speed only enters as the phases
(:func:`track_phases`), so speed sweeps cost one solve per frequency.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .atomic import write_csv
from .limits import MAX_FREQUENCIES, MAX_FREQUENCY_HZ, MAX_SPEED_KMH
from .linear import LinearModel
from .validate import array, number

CHUNK_BYTES = 64 * 2**20  # memory cap of one batched solve
DIRECT_MAX_DOF = 20
"""method="auto" solves directly up to this many coordinates and sums modes above, where the
modal sum is the cheaper (benchmarks/bench_full.py and bench_reduced.py measure both)."""
METHODS = ("auto", "direct", "modal")


def as_omega(freq_hz) -> np.ndarray:
    """Angular frequencies [rad/s] of frequencies [Hz]; rejects non-finite or negative ones, those
    above :data:`carriage.limits.MAX_FREQUENCY_HZ` and more than
    :data:`~carriage.limits.MAX_FREQUENCIES` of them."""
    if np.size(freq_hz) > MAX_FREQUENCIES:
        raise ValueError(f"frequencies freq_hz: {np.size(freq_hz)} points exceed the limit of {MAX_FREQUENCIES} "
                         "(carriage.limits.MAX_FREQUENCIES: memory and time)")
    return 2 * np.pi * array("frequencies freq_hz", freq_hz, "Hz", high=MAX_FREQUENCY_HZ)


def choose_method(model: LinearModel, method: str = "auto") -> str:
    """"direct" or "modal" for ``method`` ("auto": by :data:`DIRECT_MAX_DOF`)."""
    if method not in METHODS:
        raise ValueError(f"method = {method!r} must be one of {METHODS}")
    if method == "auto":
        return "direct" if model.n <= DIRECT_MAX_DOF else "modal"
    return method


def wheelset_response(model: LinearModel, omega, rows=None, method: str = "auto") -> np.ndarray:
    """Transfer from each wheelset's displacement to the outputs, (nf, p, 4) complex.

    rows: (p, n) output rows; None gives all n coordinates.
    method: "direct" solves (−ω²M + iωC + K) X = iωP + R at every ω, batched; "modal" sums
    the state-space modes (one eigen-decomposition, then O(p·n) per ω); "auto" picks by size.
    """
    omega = np.asarray(omega, dtype=float)
    n = model.n
    rows = np.eye(n) if rows is None else np.asarray(rows, dtype=float)
    if rows.ndim != 2:
        raise ValueError(f"rows of shape {rows.shape} must be (p, n) = (p >= 1, {n}) output rows over the "
                         f"model's {n} coordinates")
    rows = model.output_rows(rows)[0]
    if choose_method(model, method) == "modal":
        return _modal_response(model, omega, rows)
    out = np.empty((omega.size, rows.shape[0], 4), dtype=complex)
    chunk = max(1, int(CHUNK_BYTES // (16 * n * (n + 4))))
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
    lam, V = model.eig()
    n = model.n
    G = np.linalg.solve(V, model.state_space().B)  # modal inputs, (2n, 8): [z, ż]
    Cv = rows @ V[:n]  # modal outputs, (p, 2n)
    s = 1j * omega[:, None]
    poles = 1.0 / (s - lam[None, :])  # (nf, 2n)
    # x̂ = V diag(1/(s−λ)) V⁻¹ B [1; s] ẑ
    GR, GP = G[:, :4], G[:, 4:]
    # optimize=True contracts pairwise through BLAS (10× faster for 2n ~ 300 modes)
    t0 = np.einsum("pk,fk,kj->fpj", Cv, poles, GR, optimize=True)
    t1 = np.einsum("pk,fk,kj->fpj", Cv, poles * s, GP, optimize=True)
    return t0 + t1


def track_phases(model: LinearModel, omega, speed_kmh) -> np.ndarray:
    """e^{iω s_j/V} for each wheelset: (nf, 4), or (nv, nf, 4) for a 1-D array of speeds [km/h].

    V = 0 is allowed (all phases 1; the track is then a single wavelength-free input).
    """
    omega = np.asarray(omega, dtype=float)
    scalar = np.ndim(speed_kmh) == 0
    v = array("speed_kmh", speed_kmh, "km/h", high=MAX_SPEED_KMH)
    v = (v[0] if scalar else v) / 3.6
    with np.errstate(divide="ignore", invalid="ignore"):
        delay = np.where(v[..., None] > 0, model.axle_offsets / np.where(v > 0, v, 1.0)[..., None], 0.0)
    angle = omega[..., :, None] * delay[..., None, :] if v.ndim else np.outer(omega, delay)
    out = np.empty(angle.shape, dtype=complex)  # e^{i angle}, without a complex exponential
    out.real, out.imag = np.cos(angle), np.sin(angle)
    return out


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """FRF of output points to a harmonic track of unit amplitude at one speed.

    freq_hz (nf,) [Hz]; response (nf, p) complex, per metre of track amplitude: [m/m] for
    "displacement", [(m/s²)/m] for "acceleration"; points (p,) labels; speed_kmh [km/h];
    model: the model's name. Phase convention e^{+iωt}, relative to the track under the
    body centre (xc = lc/2). ``H["body-centre"]`` is one point's column.
    """

    freq_hz: np.ndarray
    response: np.ndarray
    points: tuple[str, ...]
    quantity: str
    speed_kmh: float
    model: str = ""

    @property
    def unit(self) -> str:
        return "(m/s2)/m" if self.quantity == "acceleration" else "m/m"

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.response)

    @property
    def phase_deg(self) -> np.ndarray:
        return np.degrees(np.angle(self.response + 0.0))  # + 0.0: no phase of −0

    def __getitem__(self, point) -> np.ndarray:
        """The (nf,) column of a point, by label or index."""
        if isinstance(point, str):
            if point not in self.points:
                raise KeyError(f"point {point!r} is not among {self.points}")
            point = self.points.index(point)
        return self.response[:, point]

    def table(self) -> tuple[list[str], list[list[str]]]:
        """(header, rows): frequency, then magnitude and phase [deg] per point, as text."""
        header = ["frequency_hz"]
        for p in self.points:
            header += [f"{p}_abs [{self.unit}]", f"{p}_phase_deg"]
        mag, ph = self.magnitude, self.phase_deg
        rows = [[f"{f:.10g}"] + [x for k in range(len(self.points)) for x in (f"{mag[i, k]:.8e}", f"{ph[i, k]:.4f}")]
                for i, f in enumerate(self.freq_hz)]
        return header, rows

    def to_csv(self, path) -> None:
        """Write :meth:`table` as CSV, atomically."""
        write_csv(path, *self.table())


def track_frf(model: LinearModel, freq_hz, points="body-centre", *, speed_kmh, acceleration=False,
              method="auto") -> FrequencyResponse:
    """FRF of the outputs to a harmonic track of unit amplitude at ``speed_kmh`` (> 0).

    points: see :meth:`LinearModel.output_rows`; acceleration=True gives (m/s²)/m.
    """
    V = number("speed_kmh", speed_kmh, "km/h") if np.ndim(speed_kmh) == 0 else None
    if V is not None and V > MAX_SPEED_KMH:
        raise ValueError(f"speed_kmh = {speed_kmh!r} km/h must be at most {MAX_SPEED_KMH:g} km/h "
                         "(carriage.limits.MAX_SPEED_KMH)")
    if V is None:
        raise ValueError(f"speed_kmh = {speed_kmh!r} km/h must be a single number > 0 for a harmonic track "
                         "(for several speeds use wheelset_response and track_phases)")
    omega = as_omega(freq_hz)
    rows, labels = model.output_rows(points)
    H = wheelset_response(model, omega, rows, method=method)
    out = np.einsum("fpj,fj->fp", H, track_phases(model, omega, V))
    if acceleration:
        out = -(omega[:, None] ** 2) * out
    return FrequencyResponse(omega / (2 * np.pi), out, labels, "acceleration" if acceleration else "displacement",
                             V, model.name)
