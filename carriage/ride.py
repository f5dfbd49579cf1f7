"""Ride values on the random track: r.m.s. acceleration and comfort index, for any linear model.

Spectral (docs/model.md §6.1, §6.4): at speed V the acceleration PSD of an output point is
Ga(ω) = ω⁴ |Σ_j H_j(ω) e^{iω s_j/V}|² G(ω), G(ω) = S(ω/V)/V (one-sided, ω in rad/s), with
H_j the receptance to wheelset j; then a = √∫Ga dω and aw = √∫|Wb|² Ga dω over the band,
N = 6 aw. The wheelset receptances are solved once per frequency; each speed only changes
the phases, so a whole sweep costs one solve per frequency (:func:`spectral_ride`).

Time domain: :func:`time_ride` applies plain r.m.s. and EN 12299's procedure to a history;
:func:`steady_state_response` is the exact steady-state response of a linear model to a
periodic :class:`~carriage.track.TrackRealisation` (harmonic superposition), and
:func:`lsim_response` its response from rest to sampled wheelset inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import integrate, signal

from .atomic import write_csv
from .comfort import ComfortIndex, check_standard, en12299_comfort, wb_magnitude, wb_weight
from .frf import CHUNK_BYTES, track_phases, wheelset_response
from .limits import MAX_SPEED_KMH, MAX_SPEEDS
from .linear import LinearModel
from .track import check_band, track_psd_time, track_spectrum
from .validate import array, integer, positive

MAX_GRID = 2_000_000  # frequency points of one sweep


# --- frequency grid ----------------------------------------------------------------------------
def damped_peaks(model: LinearModel, band_hz) -> list[tuple[float, float]]:
    """(frequency [Hz], damping ratio) of the resonant modes (ζ < 0.5) within a factor 2 of
    the band; ValueError if one of them is undamped or unstable (ζ ≤ 1e-9), since its
    response to a random track is unbounded. The eigenvalues are :meth:`LinearModel.eig`'s:
    the model's one eigen-decomposition, shared with the modal FRF and the damped modes.
    """
    f_lo, f_hi = band_hz
    lam = model.eig()[0]
    lam = lam[lam.imag > 0]
    out = []
    for f, z in zip(np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)):
        if not (0.5 * f_lo < f < 2 * f_hi) or z >= 0.5:
            continue
        if not z > 1e-9:
            raise ValueError(
                f"{model.name} has an undamped or unstable mode at {f:.4g} Hz (damping ratio "
                f"{z:.3g}): its r.m.s. response to a random track is unbounded; use a damped model"
            )
        out.append((float(f), float(z)))
    return out


GRIDS = {
    "default": dict(points_per_width=48, points_per_period=24, max_step_hz=0.02, paired=False),
    "fast": dict(points_per_width=12, points_per_period=12, max_step_hz=0.04, paired=True),
}
"""Named integration grids of :func:`spectral_ride` (keyword arguments of :func:`frequency_grid`).
"default": what the harness and its gate use. "fast": for design-space sweeps, the wheelbase
filter's period at the lowest speed in 12 steps (not 24) and a peak's half-power width in 6
(not 24), laid out piecewise uniform (:func:`_paired_grid`): about half the points. Their
accuracy is measured in docs/model.md §6.1 (tests/test_ride_fast.py keeps it true)."""


def lowest_speed_kmh(axle_spread_m: float, band_hz=(0.5, 100.0), grid: str = "default") -> float:
    """The lowest positive speed [km/h] whose integration grid fits MAX_GRID points: the base
    step V/(Δs · points_per_period) of :func:`frequency_grid` (Δs: the axles' spread [m]) must
    cover the band in fewer points (the peaks' refinement comes on top)."""
    f_lo, f_hi = check_band(band_hz)
    g = GRIDS[grid]
    return 3.6 * (f_hi - f_lo) / (MAX_GRID - 1) * axle_spread_m * g["points_per_period"]


def check_speeds(speeds_kmh, axle_spread_m: float, option: str = "--speeds", band_hz=(0.5, 100.0),
                 grid: str = "default") -> None:
    """ValueError, before any model is built, for a positive speed too low for the integration
    grid of the band (:func:`lowest_speed_kmh`)."""
    v = np.asarray(speeds_kmh, dtype=float)
    low = lowest_speed_kmh(axle_spread_m, band_hz, grid)
    bad = v[(v > 0) & (v < low)]
    if bad.size:
        raise ValueError(f"{option}: {float(bad.min()):g} km/h is too slow for the ride integral over "
                         f"{band_hz[0]:g}–{band_hz[1]:g} Hz: the wheelbase filter's period at that speed would need more "
                         f"than {MAX_GRID} frequency points; a positive speed must be at least {low:.3g} km/h (or 0)")


def frequency_grid(model: LinearModel, band_hz, speeds_kmh, *, points_per_width: int = 48,
                   points_per_period: int = 24, max_step_hz: float = 0.02,
                   paired: bool = False) -> np.ndarray:
    """Integration grid [Hz] over the band that resolves every feature of the integrand.

    Base: uniform, ``points_per_period`` points per period V_min/Δs of the wheelbase filter
    |Σ_j e^{iωs_j/V}|² at the lowest positive speed (Δs: axle spread), and at most
    ``max_step_hz`` [Hz]. ``paired``: the
    piecewise-uniform layout of :func:`_paired_grid` instead of the graded one below.
    Peaks: around each damped mode near the band, ``points_per_width`` points per half-power
    width 2ζf at the peak, spacing growing as cosh until it meets the base spacing, which
    takes over; Simpson's rule on it (its accuracy: docs/model.md §6.1). Raises ValueError for
    an undamped or unstable mode near the band (:func:`damped_peaks`).
    """
    f_lo, f_hi = band_hz
    v = array("speeds_kmh", speeds_kmh, "km/h", high=MAX_SPEED_KMH) / 3.6
    vpos = v[v > 0]
    points_per_width = integer("points_per_width", points_per_width, 2, 10_000)
    points_per_period = integer("points_per_period", points_per_period, 2, 10_000)
    max_step_hz = positive("max_step_hz", max_step_hz, "Hz")
    spread = float(np.ptp(model.axle_offsets))
    df = max_step_hz
    if vpos.size and spread > 0:
        df = min(df, vpos.min() / spread / points_per_period)
    if paired:
        return _paired_grid(model, (f_lo, f_hi), df, 2.0 / points_per_width)
    n_base = math.ceil((f_hi - f_lo) / df) + 1  # float division: finite for any band (≤ MAX_FREQUENCY_HZ)
    if n_base > MAX_GRID:  # before allocating it
        raise ValueError(
            f"the frequency grid needs {n_base:.3g} points (> {MAX_GRID}): the band {band_hz} Hz is too "
            f"wide for the lowest positive speed {vpos.min() * 3.6 if vpos.size else 0:g} km/h")
    base = np.linspace(f_lo, f_hi, n_base)
    df = base[1] - base[0]
    keep = np.ones(base.size, dtype=bool)
    parts = []
    for f, z in damped_peaks(model, (f_lo, f_hi)):
        # f + b sinh(s), b = ζf the half-width, uniform s with step ds: spacing b ds cosh(s),
        # width/ppw at the peak, growing smoothly until it meets the base spacing
        b, ds = z * f, 2.0 / points_per_width
        if b * ds >= df:
            continue
        s_max = math.acosh(df / (b * ds))
        n = int(math.ceil(s_max / ds))
        s = ds * np.arange(-n, n + 1)
        parts.append(f + b * np.sinh(s))
        keep &= np.abs(base - f) > b * math.sinh(n * ds)
    keep[[0, -1]] = True  # the band's edges, even where a peak's refinement reaches across them
    parts.append(base[keep])
    g = np.unique(np.concatenate(parts))
    g = g[(g >= f_lo) & (g <= f_hi)]
    if g.size > MAX_GRID:
        raise ValueError(
            f"the frequency grid needs {g.size} points (> {MAX_GRID}): the lowest positive speed "
            f"{vpos.min() * 3.6:g} km/h is too low for the band {band_hz} Hz"
        )
    return g


def _paired_grid(model: LinearModel, band_hz, df: float, ds: float) -> np.ndarray:
    """Piecewise-uniform grid [Hz]: the band cut into pairs of base steps (≤ df [Hz]); a pair
    near a peak is split into an even number of equal steps no larger than the graded grid's
    local spacing ds·√(b² + (f − f_p)²) (b = ζ f_p). Simpson's rule pairs consecutive steps
    from the first, so no pair of its straddles a change of step and it stays fourth-order
    everywhere (the graded grid's smoothly growing steps make it third-order there)."""
    f_lo, f_hi = band_hz
    n_pairs = max(1, math.ceil((f_hi - f_lo) / (2 * df)))
    if 2 * n_pairs + 1 > MAX_GRID:
        raise ValueError(f"the frequency grid needs {2 * n_pairs + 1:.3g} points (> {MAX_GRID}): the band "
                         f"{band_hz} Hz is too wide for a step of {df:.3g} Hz")
    step = (f_hi - f_lo) / (2 * n_pairs)
    start = f_lo + 2 * step * np.arange(n_pairs)
    halves = np.ones(n_pairs, dtype=np.int64)  # steps per pair / 2
    for fp, z in damped_peaks(model, band_hz):
        dist = np.maximum(0.0, np.abs(fp - (start + step)) - step)  # from the peak to the pair
        h = ds * np.sqrt((z * fp) ** 2 + dist**2)
        halves = np.maximum(halves, np.ceil(step / h).astype(np.int64))
    m = 2 * halves
    total = int(m.sum()) + 1
    if total > MAX_GRID:
        raise ValueError(f"the frequency grid needs {total} points (> {MAX_GRID}): a peak of {model.name} "
                         f"is too narrow for the band {band_hz} Hz")
    first = np.repeat(np.cumsum(m) - m, m)
    k = np.arange(total - 1) - first
    g = np.repeat(start, m) + np.repeat(2 * step / m, m) * k
    return np.append(g, f_hi)


# --- spectral ride values ----------------------------------------------------------------------
@dataclass(frozen=True)
class RideValues:
    """Ride values vs speed. Accelerations in m/s², the comfort index N = 6 aw dimensionless.

    speed_kmh (nv,); rms_acceleration, weighted_rms, comfort_index (nv, p) for ``points``.
    """

    speed_kmh: np.ndarray
    rms_acceleration: np.ndarray
    weighted_rms: np.ndarray
    comfort_index: np.ndarray
    points: tuple[str, ...]
    band_hz: tuple[float, float]
    track: str  # the spectrum's name
    standard: str
    freq_hz: np.ndarray

    UNITS = {"speed_kmh": "km/h", "rms_acceleration": "m/s2", "weighted_rms": "m/s2", "comfort_index": "-"}

    def _column(self, point) -> int:
        if isinstance(point, str):
            if point not in self.points:
                raise KeyError(f"point {point!r} is not among {self.points}")
            return self.points.index(point)
        return int(point)

    def as_records(self, point=0) -> list[dict]:
        """[{"speed_kmh", "rms_acceleration", "comfort_index"}, …] of one point (label or index)."""
        k = self._column(point)
        return [
            {"speed_kmh": float(v), "rms_acceleration": float(a), "comfort_index": float(n)}
            for v, a, n in zip(self.speed_kmh, self.rms_acceleration[:, k], self.comfort_index[:, k])
        ]

    def table(self) -> tuple[list[str], list[list[str]]]:
        """(header, rows) as text: one row per (speed, point), units in the header."""
        header = ["point"] + [f"{k} [{u}]" for k, u in self.UNITS.items()]
        rows = [[p, f"{v:g}", f"{self.rms_acceleration[i, k]:.8e}", f"{self.weighted_rms[i, k]:.8e}",
                 f"{self.comfort_index[i, k]:.6f}"]
                for k, p in enumerate(self.points) for i, v in enumerate(self.speed_kmh)]
        return header, rows

    def to_csv(self, path) -> None:
        """Write :meth:`table` as CSV, atomically."""
        write_csv(path, *self.table())


def spectral_ride(
    model: LinearModel,
    points="body-centre",
    speeds_kmh=np.arange(0.0, 251.0, 10.0),
    *,
    band_hz=(0.5, 100.0),
    track="ore-b176-low",
    standard: str = "EN12299",
    n_freq: int | None = None,
    method: str = "auto",
    grid: str = "default",
) -> RideValues:
    """Spectral r.m.s. acceleration and comfort index N = 6 aw for each speed and point.

    points: see :meth:`LinearModel.output_rows`; speeds_kmh (nv,) ≥ 0 (V = 0 gives exact zeros);
    band_hz: integration band [Hz]; track: a spectrum, its name or a CSV file
    (:func:`carriage.track.track_spectrum`; it must cover the wavenumbers 2π f/V of the band at
    every positive speed); standard: Wb set;
    n_freq: None for the adaptive grid of :func:`frequency_grid`, or the number of points of
    a uniform grid over the band; method: of :func:`carriage.frf.wheelset_response`;
    grid: the adaptive grid's settings, a name of :data:`GRIDS` ("default"; "fast" for sweeps).
    Simpson's rule in ω on the grid.
    """
    f_lo, f_hi = check_band(band_hz)
    v_kmh = array("speeds_kmh", speeds_kmh, "km/h", high=MAX_SPEED_KMH)
    if v_kmh.size > MAX_SPEEDS:
        raise ValueError(f"speeds_kmh: {v_kmh.size} speeds exceed the limit of {MAX_SPEEDS} "
                         "(carriage.limits.MAX_SPEEDS: time)")
    rows, labels = model.output_rows(points)
    spectrum = track_spectrum(track)
    check_standard(standard)
    if not isinstance(grid, str) or grid not in GRIDS:
        raise ValueError(f"grid = {grid!r} must be one of {', '.join(GRIDS)}")
    if n_freq is not None and grid != "default":
        raise ValueError(f"grid = {grid!r} names an adaptive grid; it cannot be combined with n_freq = {n_freq!r}")
    v = v_kmh / 3.6
    if np.any(v > 0):  # the spectrum must cover the band at every speed, checked before any work
        spectrum.psd(np.array([2 * np.pi * f_lo / v.max(), 2 * np.pi * f_hi / v[v > 0].min()]))
    if n_freq is None:
        f = frequency_grid(model, (f_lo, f_hi), v_kmh, **GRIDS[grid])
    else:
        n = integer("n_freq", n_freq, 2, MAX_GRID)  # MAX_GRID: memory and time
        damped_peaks(model, (f_lo, f_hi))  # the undamped-mode check of the adaptive grid
        f = np.linspace(f_lo, f_hi, n)
    w = 2 * np.pi * f
    H = wheelset_response(model, w, rows, method=method)  # (nf, p, 4), once
    wb2 = wb_magnitude(f, standard) ** 2
    ms = np.zeros((v.size, rows.shape[0]))
    msw = np.zeros_like(ms)
    pos = np.flatnonzero(v > 0)
    chunk = max(1, int(CHUNK_BYTES // (16 * f.size * 4)))
    for a in range(0, pos.size, chunk):
        idx = pos[a : a + chunk]
        vv = v_kmh[idx]
        ph = track_phases(model, w, vv)  # (nvc, nf, 4)
        Hv = np.einsum("fpj,vfj->vfp", H, ph)
        G = track_psd_time(w, vv, spectrum)  # (nvc, nf)
        Ga = (w**4)[None, :, None] * np.abs(Hv) ** 2 * G[:, :, None]
        ms[idx] = integrate.simpson(Ga, x=w, axis=1)
        msw[idx] = integrate.simpson(Ga * wb2[None, :, None], x=w, axis=1)
    aw = np.sqrt(msw)
    return RideValues(v_kmh, np.sqrt(ms), aw, 6.0 * aw, labels, (f_lo, f_hi), spectrum.name, standard, f)


# --- time domain -------------------------------------------------------------------------------
@dataclass(frozen=True)
class TimeRide:
    """Ride values of one history [m/s²]: plain r.m.s. and Wb-weighted r.m.s. over the record,
    and EN 12299's window procedure on the weighted signal (``comfort``)."""

    rms_acceleration: float
    weighted_rms: float
    comfort: ComfortIndex

    @property
    def comfort_index(self) -> float:
        """EN 12299: N = 6·a95 of the window r.m.s. values."""
        return self.comfort.comfort_index

    @property
    def comfort_index_rms(self) -> float:
        """6 × r.m.s. of the weighted signal over the whole record (what spectral 6 aw estimates)."""
        return 6.0 * self.weighted_rms


def time_ride(acceleration, fs: float, *, standard: str = "EN12299", window_s: float = 5.0,
              discard_s: float = 0.0) -> TimeRide:
    """Ride values of an acceleration history [m/s²] sampled at fs [Hz].

    The Wb filter runs over the whole history from rest; the first ``discard_s`` [s]
    (start-up transient of vehicle and filter) are then dropped from every quantity. The
    r.m.s. values use the whole remaining record; EN 12299's windows only whole windows.
    """
    fs = positive("sample rate fs", fs, "Hz")
    a = np.asarray(acceleration, dtype=float)
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        raise ValueError("acceleration must be a 1-D array of finite values")
    if not (math.isfinite(discard_s) and 0 <= discard_s * fs < a.size):
        raise ValueError(f"discard_s = {discard_s!r} s must be >= 0 and shorter than the record")
    i0 = int(round(discard_s * fs))
    weighted = wb_weight(a, fs, standard)[i0:]
    rms = float(np.sqrt(np.mean(a[i0:] ** 2)))
    return TimeRide(rms, float(np.sqrt(np.mean(weighted**2))), en12299_comfort(weighted, fs, window_s))


def _harmonic_sum(coef: np.ndarray, harmonic: np.ndarray, d_omega: float, t: np.ndarray) -> np.ndarray:
    """Re Σ_k coef[k, :] e^{i k Δω t} at times t: (nt, p). Chirp-z for uniform t, else direct."""
    t = np.asarray(t, dtype=float)
    k0 = int(harmonic.min())
    dense = np.zeros((int(harmonic.max()) - k0 + 1, coef.shape[1]), dtype=complex)
    dense[harmonic - k0] = coef
    h = np.diff(t)
    if t.size > 2 and np.allclose(h, h[0], rtol=1e-9, atol=0.0):
        # y_n = e^{i k0 Δω t_n} Σ_m (c_{k0+m} e^{i m Δω t0}) e^{i m θ n}, θ = Δω h: a chirp-z
        # transform with a = 1, w = e^{iθ} (X_n = Σ_m x_m (a w^{-n})^{-m})
        m = np.arange(dense.shape[0])
        x = dense * np.exp(1j * d_omega * t[0] * m)[:, None]
        y = signal.czt(x, m=t.size, w=np.exp(1j * d_omega * h[0]), a=1.0, axis=0)
        return np.real(y * np.exp(1j * d_omega * k0 * t)[:, None])
    out = np.empty((t.size, coef.shape[1]))
    k = np.arange(k0, k0 + dense.shape[0])
    for a in range(0, t.size, 2048):
        out[a : a + 2048] = np.real(np.exp(1j * d_omega * np.outer(t[a : a + 2048], k)) @ dense)
    return out


def steady_state_response(model: LinearModel, track, t, points="body-centre", *, speed_kmh: float,
                          quantity: str = "acceleration", method: str = "auto", warp_step=None) -> np.ndarray:
    """Exact steady-state response (nt, p) of the model on a periodic track at times t [s].

    track: a :class:`~carriage.track.TrackRealisation` (period L); axle j is at
    ξ_j = V t + s_j, V = ``speed_kmh``/3.6. quantity: "acceleration" [m/s²] or "displacement" [m].
    warp_step: a time step h [s]: the steady state a trapezoidal-type integrator with step h
    reproduces, each harmonic ω answered at the warped ω̃ = (2/h) tan(ωh/2) (FRF H(ω̃),
    acceleration −ω̃² H(ω̃)); None: the exact one.
    """
    V = positive("speed_kmh", speed_kmh, "km/h") / 3.6
    if quantity not in ("acceleration", "displacement"):
        raise ValueError(f"quantity = {quantity!r} must be 'acceleration' or 'displacement'")
    rows, _ = model.output_rows(points)
    w = V * track.wavenumber
    wr = w if warp_step is None else 2.0 / positive("warp_step", warp_step, "s") * np.tan(0.5 * w * warp_step)
    H = wheelset_response(model, wr, rows, method=method)
    Ht = np.einsum("fpj,fj->fp", H, track_phases(model, w, 3.6 * V))
    if quantity == "acceleration":
        Ht = -(wr**2)[:, None] * Ht
    coef = track.coefficients[:, None] * Ht
    return _harmonic_sum(coef, track.harmonic, V * track.d_wavenumber, t)


def wheelset_inputs(model: LinearModel, track, t, *, speed_kmh: float):
    """Wheelset displacements z (nt, 4) [m] and velocities ż = V·slope (nt, 4) [m/s] at times t [s]."""
    V = positive("speed_kmh", speed_kmh, "km/h") / 3.6
    xi = V * np.asarray(t, dtype=float)[:, None] + np.asarray(model.axle_offsets)[None, :]
    return track.elevation(xi), V * track.slope(xi)


def lsim_response(model: LinearModel, t, z, zdot, points="body-centre") -> np.ndarray:
    """Acceleration (nt, p) [m/s²] from rest (q = q̇ = 0 at t[0]) for sampled inputs z, ż (nt, 4).

    State space of :meth:`LinearModel.state_space`, inputs [z, ż] interpolated linearly between
    samples (scipy lsim).
    """
    rows, _ = model.output_rows(points)
    ss = model.state_space()
    Cq, D = ss.outputs(rows, "acceleration")
    u = np.hstack([np.asarray(z, float), np.asarray(zdot, float)])
    _, y, _ = signal.lsim((ss.A, ss.B, Cq, D), u, np.asarray(t, float) - t[0])
    return np.asarray(y).reshape(len(t), -1)
