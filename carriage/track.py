"""Random vertical track irregularity: the ORE B176 spectrum and seeded realisations.

PSD conventions (docs/model.md §5.2): S(Ω) is one-sided in the spatial angular frequency
Ω [rad/m], in m²/(rad/m), so var z = ∫₀^∞ S dΩ. At speed V [m/s] a wheel sees ω = VΩ and
the one-sided PSD in time G(ω) = S(ω/V)/V [m²/(rad/s)], with G dω = S dΩ.

Realisations use the spectral representation with deterministic amplitudes and uniform
random phases (Shinozuka–Deodatis):

    z(ξ) = Σ_k a_k cos(Ω_k ξ + φ_k),   Ω_k = k ΔΩ,  a_k = √(2 S(Ω_k) ΔΩ),  ΔΩ = 2π/L
    (the two edge harmonics of the band with the part of their cell inside it),

a track of period L [m]. Its mean square over one period is exactly Σ S(Ω_k) ΔΩ for every
seed, and so is that of any linear response in steady state (Σ |H(VΩ_k)|² S(Ω_k) ΔΩ): a
record spanning one period reproduces the spectral value up to the quadrature error of the
grid ΔΩ, with no statistical error. Being periodic, the track is defined for every ξ, so all
four axles (ξ_j = V t + s_j, |s_j| ≤ 10.78 m) can be fed from it at any time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np
from scipy.fft import irfft, next_fast_len

from .limits import MAX_FREQUENCY_HZ
from .reference import ORE_B176
from .validate import array, integer, parse_float, positive, read_text

LEVELS = tuple(ORE_B176["A"])
MAX_GRID_POINTS = 2**24  # cap of the interpolation grid (memory: 4 arrays of 8 B each)


def _level_constant(level: str) -> float:
    if level not in ORE_B176["A"]:
        raise ValueError(f"track level = {level!r} must be one of {LEVELS}")
    return ORE_B176["A"][level]


def track_psd(wavenumber, level: str = "low") -> np.ndarray:
    """ORE B176 one-sided PSD S(Ω) [m²/(rad/m)] at Ω [rad/m] (≥ 0).

    S(Ω) = A Ωc² / ((Ω² + Ωr²)(Ω² + Ωc²)).
    """
    A = _level_constant(level)
    w = np.asarray(wavenumber, dtype=float)
    if np.any(~np.isfinite(w)) or np.any(w < 0):
        raise ValueError("wavenumber Ω must be finite and >= 0 rad/m")
    wc, wr = ORE_B176["Omega_c"], ORE_B176["Omega_r"]
    return A * wc**2 / ((w**2 + wr**2) * (w**2 + wc**2))


@runtime_checkable
class TrackSpectrum(Protocol):
    """A one-sided vertical track irregularity PSD S(Ω) [m²/(rad/m)], Ω [rad/m] (docs/model.md §5)."""

    name: str

    def psd(self, wavenumber) -> np.ndarray: ...

    @property
    def band(self) -> tuple[float, float]:
        """[Ω_lo, Ω_hi] rad/m where the spectrum is defined."""


@dataclass(frozen=True)
class OREB176:
    """ORE B176's spectrum at ``level`` "low" or "high"."""

    level: str = "low"

    def __post_init__(self):
        _level_constant(self.level)

    @property
    def name(self) -> str:
        return f"ore-b176-{self.level}"

    @property
    def band(self) -> tuple[float, float]:
        return (0.0, math.inf)

    def psd(self, wavenumber) -> np.ndarray:
        return track_psd(wavenumber, self.level)


@dataclass(frozen=True, eq=False)
class TabulatedSpectrum:
    """A tabulated one-sided PSD, interpolated linearly in log Ω – log S; asked outside its band,
    it raises ValueError naming the band."""

    name: str
    wavenumber: np.ndarray  # (k,) rad/m, positive, increasing
    values: np.ndarray  # (k,) m²/(rad/m), positive

    def __post_init__(self):
        w, v = np.asarray(self.wavenumber, dtype=float), np.asarray(self.values, dtype=float)
        where = f"track spectrum {self.name!r}"
        if w.ndim != 1 or w.shape != v.shape or w.size < 2:
            raise ValueError(f"{where}: wavenumber and PSD must be two columns of at least 2 rows")
        if not (np.all(np.isfinite(w)) and np.all(w > 0) and np.all(np.diff(w) > 0)):
            k = int(np.argmax(~(np.isfinite(w) & (w > 0)) | np.r_[False, np.diff(w) <= 0]))
            raise ValueError(f"{where}: wavenumber must be finite, > 0 and strictly increasing; row {k + 1} "
                             f"has {float(w[k])!r} rad/m")
        if not (np.all(np.isfinite(v)) and np.all(v > 0)):
            k = int(np.argmax(~(np.isfinite(v) & (v > 0))))
            raise ValueError(f"{where}: PSD must be finite and > 0 (log–log interpolation); row {k + 1} has "
                             f"{float(v[k])!r} m²/(rad/m)")
        object.__setattr__(self, "wavenumber", w)
        object.__setattr__(self, "values", v)

    @property
    def band(self) -> tuple[float, float]:
        return (float(self.wavenumber[0]), float(self.wavenumber[-1]))

    def psd(self, wavenumber) -> np.ndarray:
        w = np.asarray(wavenumber, dtype=float)
        lo, hi = self.band
        if np.any(~np.isfinite(w)) or np.any(w < lo * (1 - 1e-12)) or np.any(w > hi * (1 + 1e-12)):
            raise ValueError(f"track spectrum {self.name!r} is tabulated for {lo:.6g} to {hi:.6g} rad/m, not "
                             f"{float(np.nanmin(w)):.6g} to {float(np.nanmax(w)):.6g} rad/m: widen the table, or "
                             "narrow the frequency band or the speeds")
        x = np.log(np.clip(w, lo, hi))
        return np.exp(np.interp(x, np.log(self.wavenumber), np.log(self.values)))

    @classmethod
    def from_csv(cls, path) -> "TabulatedSpectrum":
        """Two columns, wavenumber Ω [rad/m] and one-sided PSD S [m²/(rad/m)], separated by a comma,
        semicolon or tab; lines starting with # skipped; the first row may be a header (see
        :meth:`from_text`). UTF-8 (a byte-order mark dropped), or UTF-16/UTF-32 with their
        byte-order mark, read as such; any other encoding is refused naming the file
        (carriage.validate.read_text)."""
        path = Path(path)
        return cls.from_text(read_text(path, f"track file {str(path)!r}"), str(path))

    @classmethod
    def from_text(cls, text: str, name: str) -> "TabulatedSpectrum":
        """The same from the CSV's text; ``name`` names it in messages (a file's path). Numbers as
        carriage.validate.parse_float reads them ('−', U+2212, is a minus sign). The first row is
        a header only when no cell of it is a number or looks like one (starts with a digit, a
        sign or a point: "1.O" is a mistyped number, refused naming the line and the cell)."""
        rows, first = [], True
        for i, line in enumerate(text.lstrip("\ufeff").splitlines(), 1):
            t = line.strip()
            if not t or t.startswith("#"):
                continue
            cells = [c.strip() for c in t.replace(";", ",").replace("\t", ",").split(",")]
            numbers, bad = [], None
            for j, c in enumerate(cells, 1):
                try:
                    numbers.append(parse_float(c))
                except ValueError as e:
                    bad = bad or (j, c, str(e))
            if first and bad is not None and len(cells) == 2 and all(_header_cell(c) for c in cells):
                first = False  # a header: names, no numbers
                continue
            first = False
            if bad is not None:
                j, c, why = bad
                raise ValueError(f"{name}: line {i}, column {j}: {c!r} {why} (a row is two numbers: "
                                 "wavenumber [rad/m], PSD [m²/(rad/m)]; only a first row of two names is a header)")
            if len(cells) != 2:
                raise ValueError(f"{name}: line {i} {line!r} must be two numbers: wavenumber [rad/m], "
                                 "PSD [m²/(rad/m)]")
            rows.append(numbers)
        if not rows:
            raise ValueError(f"{name}: no rows of wavenumber [rad/m], PSD [m²/(rad/m)]")
        a = np.array(rows)
        return cls(name, a[:, 0], a[:, 1])


def _header_cell(cell: str) -> bool:
    """A plausible column name: not empty, not starting like a number (a digit, sign or point)."""
    return bool(cell) and not (cell[0] in "+-−." or cell[0].isdigit())


SPECTRA = {"ore-b176-low": OREB176("low"), "ore-b176-high": OREB176("high")}
"""Named spectra; any other name is read as a CSV file (:meth:`TabulatedSpectrum.from_csv`)."""


def track_spectrum(track) -> TrackSpectrum:
    """The spectrum of ``track``: a :class:`TrackSpectrum`, a name of :data:`SPECTRA` ("low" and
    "high" stand for ORE B176's), or the path of a CSV file."""
    if isinstance(track, TrackSpectrum):
        return track
    if isinstance(track, str) and track in ("low", "high"):
        return SPECTRA[f"ore-b176-{track}"]
    if isinstance(track, str) and track in SPECTRA:
        return SPECTRA[track]
    if isinstance(track, (str, Path)) and Path(track).suffix.lower() in (".csv", ".txt"):
        return TabulatedSpectrum.from_csv(track)
    raise ValueError(f"track = {track!r} must be one of {', '.join(SPECTRA)} or a CSV file of "
                     "wavenumber [rad/m], PSD [m²/(rad/m)]")


def check_level(level: str) -> str:
    """``level`` if it is an ORE B176 level (:data:`LEVELS`), else ValueError naming it."""
    _level_constant(level)
    return level


def track_psd_time(omega, speed_kmh, track="ore-b176-low") -> np.ndarray:
    """One-sided PSD in time G(ω) = S(ω/V)/V [m²/(rad/s)] seen at speed V > 0 (``speed_kmh``).

    speed_kmh: one speed (result shaped like ω), or a 1-D array (nv,) of them (result (nv, *ω.shape)).
    """
    spectrum = track_spectrum(track)
    v = np.asarray(speed_kmh, dtype=float)
    if v.ndim > 1:
        raise ValueError(f"speed_kmh must be one speed or a 1-D array, not of shape {v.shape}")
    v = array("speed_kmh", v if v.ndim else v[None], "km/h", low_inclusive=False).reshape(v.shape) / 3.6
    w = np.asarray(omega, dtype=float)
    if v.ndim == 0:
        return spectrum.psd(w / float(v)) / float(v)
    vb = v.reshape((-1,) + (1,) * w.ndim)
    return spectrum.psd(w[None, ...] / vb) / vb


def wavenumber_band(band_hz=(0.5, 100.0), speed_kmh=(50.0, 250.0)) -> tuple[float, float]:
    """Spatial band [rad/m] that holds the time band ``band_hz`` at every speed in ``speed_kmh``.

    speed_kmh: one speed or (lowest, highest) [km/h], > 0.  Ω from 2π f_lo / V_max to
    2π f_hi / V_min.
    """
    f_lo, f_hi = check_band(band_hz)
    v = np.atleast_1d(np.asarray(speed_kmh, dtype=float)) / 3.6
    if v.ndim != 1 or v.size not in (1, 2) or np.any(~np.isfinite(v)) or np.any(v <= 0):
        raise ValueError(f"speed_kmh = {speed_kmh!r} must be one speed or (lowest, highest), > 0 km/h")
    return 2 * np.pi * f_lo / v.max(), 2 * np.pi * f_hi / v.min()


def check_band(band_hz) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in band_hz)
    except (TypeError, ValueError):
        raise ValueError(f"band_hz = {band_hz!r} must be a pair (low, high) in Hz") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi <= MAX_FREQUENCY_HZ):
        raise ValueError(f"band_hz = {band_hz!r} must satisfy 0 < low < high <= {MAX_FREQUENCY_HZ:g} Hz "
                         "(carriage.limits.MAX_FREQUENCY_HZ)")
    return lo, hi


@dataclass(frozen=True, eq=False)
class TrackRealisation:
    """A periodic random track z(ξ) = Σ a_k cos(Ω_k ξ + φ_k), period L [m].

    wavenumber (N,) Ω_k = k ΔΩ [rad/m] with harmonic numbers ``harmonic`` (N,) k;
    amplitude (N,) a_k [m]; phase (N,) φ_k [rad].
    :meth:`elevation` and :meth:`slope` (the simulator's ``profile`` protocol) are vectorised
    and evaluate cubic Hermite interpolants of exact grid values (value and derivative from
    an inverse FFT); the grid has ``points_per_wavelength`` points per shortest wavelength, so
    the relative error of a component is ≤ (Ω dx)⁴/384 (3.9e-6 for 32 points).
    :meth:`exact_elevation` / :meth:`exact_slope` sum the series directly (slow; for checks).
    """

    period: float
    harmonic: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    track: str  # the spectrum's name
    seed: int | None
    points_per_wavelength: int = 32
    _grid: tuple = field(init=False, repr=False)

    def __post_init__(self):
        n = int(self.harmonic.max()) if self.harmonic.size else 0
        ng = next_fast_len(max(n * int(self.points_per_wavelength), 16))
        if ng > MAX_GRID_POINTS:
            raise ValueError(
                f"track needs {ng} grid points (> {MAX_GRID_POINTS}): shorten the period "
                f"L = {self.period!r} m or raise the lowest speed"
            )
        c = self.amplitude * np.exp(1j * self.phase)
        dx = self.period / ng

        def grid(coef):
            X = np.zeros(ng // 2 + 1, dtype=complex)
            X[self.harmonic] = coef * (ng / 2.0)
            y = irfft(X, n=ng)
            return np.append(y, y[0])  # wrap point

        w = self.wavenumber
        z, dz, ddz = grid(c), grid(1j * w * c), grid(-(w**2) * c)
        object.__setattr__(self, "_grid", (dx, ng, z, dz, ddz))

    @property
    def wavenumber(self) -> np.ndarray:
        return self.harmonic * (2 * np.pi / self.period)

    @property
    def d_wavenumber(self) -> float:
        """Spacing ΔΩ = 2π/L [rad/m]."""
        return 2 * np.pi / self.period

    @property
    def variance(self) -> float:
        """Mean square over one period, Σ a_k²/2 [m²] (the same for every seed)."""
        return float(0.5 * np.sum(self.amplitude**2))

    @property
    def coefficients(self) -> np.ndarray:
        """Complex amplitudes c_k = a_k e^{iφ_k}: z(ξ) = Re Σ c_k e^{iΩ_k ξ}."""
        return self.amplitude * np.exp(1j * self.phase)

    def _hermite(self, xi, y, dy):
        dx, ng = self._grid[0], self._grid[1]
        u = np.mod(np.asarray(xi, dtype=float), self.period) / dx
        i = np.minimum(np.floor(u).astype(np.int64), ng - 1)
        t = u - i
        t2, t3 = t * t, t * t * t
        return (
            (2 * t3 - 3 * t2 + 1) * y[i]
            + (t3 - 2 * t2 + t) * dx * dy[i]
            + (-2 * t3 + 3 * t2) * y[i + 1]
            + (t3 - t2) * dx * dy[i + 1]
        )

    def elevation(self, xi) -> np.ndarray:
        """Vertical irregularity z(ξ) [m] at distances ξ [m] (any shape)."""
        _, _, z, dz, _ = self._grid
        return self._hermite(xi, z, dz)

    def slope(self, xi) -> np.ndarray:
        """dz/dξ [m/m] at ξ [m]; a wheel at speed V moves vertically at V·slope."""
        _, _, _, dz, ddz = self._grid
        return self._hermite(xi, dz, ddz)

    def exact_elevation(self, xi, chunk: int = 4096) -> np.ndarray:
        return self._direct(xi, self.coefficients, chunk)

    def exact_slope(self, xi, chunk: int = 4096) -> np.ndarray:
        return self._direct(xi, 1j * self.wavenumber * self.coefficients, chunk)

    def _direct(self, xi, coef, chunk):
        x = np.asarray(xi, dtype=float)
        flat = x.ravel()
        out = np.empty(flat.size)
        w = self.wavenumber
        for a in range(0, flat.size, chunk):
            out[a : a + chunk] = np.real(np.exp(1j * np.outer(flat[a : a + chunk], w)) @ coef)
        return out.reshape(x.shape)


def random_track(
    period: float,
    *,
    speed_kmh=(50.0, 250.0),
    band_hz=(0.5, 100.0),
    track="ore-b176-low",
    seed: int | None = 0,
    points_per_wavelength: int = 32,
) -> TrackRealisation:
    """A seeded realisation of period L = ``period`` [m] of the spectrum ``track`` (see
    :func:`track_spectrum`; ORE B176 low by default).

    It holds the harmonics Ω_k = 2πk/L of :func:`wavenumber_band` (band_hz, speed_kmh), the
    edge ones weighted by the part of their cell ΔΩ inside the band: the time band ``band_hz``
    at every speed of ``speed_kmh`` (one speed, or (lowest, highest)
    [km/h]; the default covers 0.5–100 Hz from 50 to 250 km/h). The same seed gives the same
    track bit for bit. For a record of duration T at speed V to be non-repeating, take
    L ≥ V T + (axle spread, 21.56 m for the paper's vehicle).
    """
    L = positive("track period L", period, "m")
    spectrum = track_spectrum(track)
    integer("points_per_wavelength", points_per_wavelength, 4)
    w_lo, w_hi = wavenumber_band(band_hz, speed_kmh)
    dw = 2 * np.pi / L
    # harmonics whose cell [Ω_k − ΔΩ/2, Ω_k + ΔΩ/2] meets the band; each carries the part of
    # its cell inside the band, so Σ a_k²/2 is the midpoint rule for ∫ S dΩ over exactly the band
    k = np.arange(max(1, math.ceil(w_lo / dw - 0.5)), math.floor(w_hi / dw + 0.5) + 1)
    if k.size == 0 or (k.size == 1 and w_hi - w_lo < 0.5 * dw):
        raise ValueError(
            f"track period L = {L!r} m is too short: no harmonic 2πk/L in [{w_lo:.4g}, {w_hi:.4g}] rad/m"
        )
    cell = np.clip(np.minimum((k + 0.5) * dw, w_hi) - np.maximum((k - 0.5) * dw, w_lo), 0.0, None)
    mid = np.clip(k * dw, w_lo + 0.5 * cell, w_hi - 0.5 * cell)  # midpoint of the part inside
    amp = np.sqrt(2.0 * spectrum.psd(mid) * cell)
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2 * np.pi, k.size)
    return TrackRealisation(L, k, amp, phase, spectrum.name, seed, int(points_per_wavelength))
