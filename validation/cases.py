"""The models the studies compare, built once per process and cached.

paper(v): the paper-faithful reduced model (table values, Jc as printed, one mode each);
reduced(v, n): the like-for-like reduced model with n body and n bar bending modes;
full(v, ...): the full flexible model (models.build_linear), like-for-like parameters.
Vehicles are frozen dataclasses, so they are cache keys.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from functools import lru_cache

import numpy as np

import models
import reduced as _reduced
from carriage.frf import track_frf
from carriage.ride import spectral_ride
from carriage.linear import LinearModel
from carriage.modes import Modes, undamped_modes
from carriage.parameters import Variant, Vehicle, paper_vehicle
from carriage.track import OREB176, TabulatedSpectrum, TrackSpectrum, track_spectrum
from carriage.vehicle_file import PAPER_FILE, load_vehicle

KZ_VALUES = (1e7, 1e8, 1e9, 1e10)  # fastening vertical stiffness [N/m] (docs/model.md §7.2)
K_VALUES = (0.5, 1.0, 2.0, 5.0, math.inf)  # kx/k
BAR_LENGTHS = (5.28, 6.08, 6.88, 7.68, 8.48)  # [m]
PAPER_SPEED_KMH = 200.0  # the paper's FRF speed


@dataclass(frozen=True, eq=False)
class Catalogue:
    """The cases of one run: a vehicle (as its file gives it: variant, fastening, modelling
    choices), a track spectrum, and whether it is the paper's vehicle (the paper's figures and
    reported values apply only to it). ``file_text`` is the vehicle file, for the report."""

    vehicle: Vehicle
    track: TrackSpectrum = OREB176("low")
    name: str = "paper"
    paper: bool = True
    file: str = ""
    file_text: str = ""
    track_text: str = ""

    @classmethod
    def from_files(cls, vehicle_file=None, track="ore-b176-low") -> "Catalogue":
        """The catalogue of a vehicle file (None: vehicles/paper.toml) and a track name or file."""
        path = Path(vehicle_file) if vehicle_file is not None else PAPER_FILE
        v, meta = load_vehicle(path)
        spectrum = track_spectrum(track)
        track_text = Path(track).read_text(encoding="utf-8") if isinstance(spectrum, TabulatedSpectrum) else ""
        return cls(v, spectrum, meta["name"], v == paper_vehicle(), str(path), path.read_text(encoding="utf-8"),
                   track_text)

    @property
    def has_bars(self) -> bool:
        return self.vehicle.bars is not None

    def variant(self, variant) -> Vehicle:
        return replace(self.vehicle, variant=Variant(variant))

    def abb(self, kz: float | None = None, K: float | None = None, length: float | None = None) -> Vehicle:
        """The new ABB model with fastening (kz, K) (None: the file's); integrated modal values
        for a bar length other than the file's."""
        v = self.variant(Variant.ABB).with_fastening(kz=kz, K=K)
        if length is not None and not math.isclose(length, v.bars.l):
            v = replace(v, modal_values="integrated").with_bar_length(length)
        return v

    @property
    def design(self) -> Vehicle:
        """The new ABB model at the file's own fastening (the paper's: kz = 1 GN/m, K = ∞)."""
        return self.abb()

    def reference(self) -> list[Vehicle]:
        """Without ABBs and, with bars, the ABBs–spring model."""
        return [self.variant("none")] + ([self.variant("spring")] if self.has_bars else [])

    def kz_family(self, quick: bool) -> list[Vehicle]:
        """The new ABB model at each kz of KZ_VALUES (K: the file's), or only the design point."""
        if not self.has_bars:
            return []
        return [self.design] if quick else [self.abb(kz) for kz in KZ_VALUES]

    def vehicles(self, study: str, quick: bool) -> list[Vehicle]:
        """The vehicles a study runs on, for this catalogue (empty: the study does not apply)."""
        none, bars = self.variant("none"), self.has_bars
        soft_K = 5.0 if math.isinf(self.vehicle.fastening.K) else math.inf
        if study == "truncation-ref":
            return [none] + ([] if quick or not bars else [self.variant("spring")])
        if study == "truncation-abb":
            return self.kz_family(quick)
        if study == "attribution":
            return self.reference() + self.kz_family(quick)
        if study == "mesh":
            if quick:
                return [self.design] if bars else [none]
            return self.reference() + ([self.design, self.abb(K=soft_K), self.abb(kz=1e7)] if bars else [])
        if study == "enriched":
            if not bars:
                return [none]
            return [self.design] if quick else [self.variant("spring"), self.design, self.abb(1e7, 0.5)]
        if study == "time":
            return [(self.design if bars else none).like_for_like()]
        raise ValueError(f"study = {study!r} has no vehicle list")

    def enriched_cases(self, quick: bool) -> list[tuple[str, Vehicle]]:
        """(name, like-for-like vehicle) of the enriched basis's gate: for the paper's vehicle every
        case of docs/model.md §7.2; for another, the reference cases and the kz × K grid at the
        file's bar length."""
        from reduced.convergence import CASES

        if self.paper:
            return [(n, v) for n, v in CASES if not quick or n in QUICK_ENRICHED]
        out = [(describe(v), v.like_for_like()) for v in self.reference()]
        if self.has_bars:
            grid = [self.design] if quick else [self.abb(kz, K) for kz in KZ_VALUES for K in K_VALUES]
            out += [(describe(v), v.like_for_like()) for v in grid]
        return out


QUICK_ENRICHED = ("without ABBs", "ABBs-spring", "ABB kz=1e+09 K=inf l=5.28")

_CATALOGUE = Catalogue(paper_vehicle())


def configure(catalogue: Catalogue) -> None:
    """Make ``catalogue`` the one the studies of this process take their cases from."""
    global _CATALOGUE
    _CATALOGUE = catalogue


def catalogue() -> Catalogue:
    return _CATALOGUE


def abb(kz: float | None = None, K: float = math.inf, length: float | None = None) -> Vehicle:
    """The configured vehicle as the new ABB model with fastening (kz, K) (paper's figures)."""
    return _CATALOGUE.abb(kz, K, length)


def variant(name) -> Vehicle:
    """The configured vehicle as another variant ("none", "spring", "abb")."""
    return _CATALOGUE.variant(name)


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
    """Spectral ride values on the configured track, cached per model, speeds, points and track."""
    return _ride(model, tuple(float(s) for s in np.atleast_1d(speeds_kmh)), tuple(points), _CATALOGUE.track)


@lru_cache(maxsize=None)
def _ride(model: LinearModel, speeds_kmh: tuple, points: tuple, track):
    """Spectral ride values (carriage.ride.spectral_ride) over 0.5–100 Hz, EN 12299 Wb."""
    return spectral_ride(model, list(points), np.array(speeds_kmh), band_hz=(0.5, 100.0), track=track,
                         standard="EN12299")


def plot_grid(quick: bool) -> np.ndarray:
    """Frequencies [Hz] for FRF figures: 0.5–100 Hz, log-spaced."""
    return np.geomspace(0.5, 100.0, 500 if quick else 1500)


def metric_grid() -> np.ndarray:
    """Frequencies [Hz] for FRF error metrics: 0.5–30 Hz every 0.01 Hz (a tenth of the body
    bending mode's half-power width 2ζf ≈ 0.3 Hz; peaks are refined by a parabola)."""
    return np.linspace(0.5, 30.0, 2951)
