"""The models the studies compare, built once per process and cached.

paper(v): the paper-faithful reduced model (table values, Jc as printed, one mode each);
reduced(v, n): the like-for-like reduced model with n body and n bar bending modes;
full(v, ...): the full flexible model (models.build_linear), like-for-like parameters.
Vehicles are frozen dataclasses, so they are cache keys.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache

import numpy as np

import models
import reduced as _reduced
from carriage.frf import track_frf
from carriage.ride import spectral_ride
from carriage.linear import LinearModel
from carriage.modes import Modes, undamped_modes
from carriage.parameters import Variant, Vehicle, paper_vehicle

KZ_VALUES = (1e7, 1e8, 1e9, 1e10)  # fastening vertical stiffness [N/m] (docs/model.md §7.2)
K_VALUES = (0.5, 1.0, 2.0, 5.0, math.inf)  # kx/k
BAR_LENGTHS = (5.28, 6.08, 6.88, 7.68, 8.48)  # [m]
PAPER_SPEED_KMH = 200.0  # the paper's FRF speed


def abb(kz: float, K: float = math.inf, length: float | None = None) -> Vehicle:
    """The new ABB model with fastening (kz, K); integrated modal values for l ≠ 5.28 m."""
    v = paper_vehicle(Variant.ABB, kz=kz, K=K)
    if length is not None and not math.isclose(length, 5.28):
        v = replace(v, modal_values="integrated").with_bar_length(length)
    return v


def describe(v: Vehicle) -> str:
    """Short text of a vehicle: 'without ABBs', 'ABBs–spring', 'ABB kz=1e+09 K=∞ l=5.28'."""
    if v.variant is Variant.NONE:
        return "without ABBs"
    if v.variant is Variant.SPRING:
        return "ABBs–spring"
    K = "∞" if math.isinf(v.fastening.K) else f"{v.fastening.K:g}"
    return f"ABB kz={v.fastening.kz:.0e} K={K} l={v.bars.l:.2f}"


@lru_cache(maxsize=None)
def paper(v: Vehicle) -> LinearModel:
    """Paper-faithful: one mode each, table values (integrated where tables do not apply)."""
    return _reduced.build(v, 1, 1)


@lru_cache(maxsize=None)
def reduced(v: Vehicle, n: int, n_bar: int | None = None) -> LinearModel:
    """Like-for-like reduced model with n body (n_bar, default n, bar) bending modes."""
    return _reduced.build(v.like_for_like(), n, n if n_bar is None else n_bar)


@lru_cache(maxsize=None)
def full(v: Vehicle, body_elements: int | None = None, bar_elements: int | None = None) -> LinearModel:
    """The full model with like-for-like parameters."""
    return models.build_linear(v.like_for_like(), body_elements=body_elements, bar_elements=bar_elements)


@lru_cache(maxsize=None)
def modes(model: LinearModel) -> Modes:
    return undamped_modes(model)


def undamped(model: LinearModel) -> LinearModel:
    """The same model without damping (C = 0, P = 0: LinearModel.undamped)."""
    return model.undamped()


def frf(model: LinearModel, f_hz, points, *, speed_kmh=PAPER_SPEED_KMH, damped=True, acceleration=False):
    """Track FRF response (nf, p) at ``speed_kmh``."""
    m = model if damped else undamped(model)
    return track_frf(m, f_hz, points, speed_kmh=speed_kmh, acceleration=acceleration).response


RIDE_POINTS = ("body-centre", "bogie1", "bogie2")


def truncation_speeds(quick: bool) -> np.ndarray:
    """Speeds [km/h] of the ride errors of the truncation study: 20–250 km/h."""
    return np.arange(50.0, 251.0, 50.0) if quick else np.arange(20.0, 251.0, 10.0)


def ride_speeds(quick: bool) -> np.ndarray:
    """Speeds [km/h] of the ride studies: 0–250 km/h."""
    return np.arange(0.0, 251.0, 50.0 if quick else 10.0)


def ride(model: LinearModel, speeds_kmh, points=RIDE_POINTS):
    """Spectral ride values, cached per model, speeds and points (see :func:`_ride`)."""
    return _ride(model, tuple(float(s) for s in np.atleast_1d(speeds_kmh)), tuple(points))


@lru_cache(maxsize=None)
def _ride(model: LinearModel, speeds_kmh: tuple, points: tuple):
    """Spectral ride values (carriage.ride.spectral_ride) over 0.5–100 Hz, ORE B176 low, EN 12299."""
    return spectral_ride(model, list(points), np.array(speeds_kmh), band_hz=(0.5, 100.0), track="ore-b176-low",
                         standard="EN12299")


def plot_grid(quick: bool) -> np.ndarray:
    """Frequencies [Hz] for FRF figures: 0.5–100 Hz, log-spaced."""
    return np.geomspace(0.5, 100.0, 500 if quick else 1500)


def metric_grid() -> np.ndarray:
    """Frequencies [Hz] for FRF error metrics: 0.5–30 Hz every 0.01 Hz (a tenth of the body
    bending mode's half-power width 2ζf ≈ 0.3 Hz; peaks are refined by a parabola)."""
    return np.linspace(0.5, 30.0, 2951)
