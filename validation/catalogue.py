"""The cases of one run: a vehicle (as its file gives it), a track, and the vehicles each study
takes from them. Every study is given the catalogue (validation.study.Context); nothing here is
module-level state.

The parameter grids are the paper's (docs/model.md §7.2): fastening kz, K = kx/k, bar lengths;
for another vehicle the same grids are taken around its own bars and fastening.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from carriage.parameters import Variant, Vehicle, paper_vehicle
from carriage.track import OREB176, TabulatedSpectrum, TrackSpectrum, track_spectrum
from carriage.validate import read_text
from carriage.vehicle_file import PAPER_FILE, load_vehicle, vehicle_text

KZ_VALUES = (1e7, 1e8, 1e9, 1e10)  # fastening vertical stiffness [N/m]
K_VALUES = (0.5, 1.0, 2.0, 5.0, math.inf)  # kx/k
BAR_LENGTHS = (5.28, 6.08, 6.88, 7.68, 8.48)  # [m]
SHORT_BAR_LENGTHS = (5.28, 6.88, 8.48)  # [m], the K = 0.5 family
RIDE_POINTS = ("body-centre", "bogie1", "bogie2")


def describe(v: Vehicle) -> str:
    """Short text of a vehicle: 'without ABBs', 'ABBs–spring', 'ABB kz=1e+09 K=∞ l=5.28'."""
    if v.variant is Variant.NONE:
        return "without ABBs"
    if v.variant is Variant.SPRING:
        return "ABBs–spring"
    K = "∞" if math.isinf(v.fastening.K) else f"{v.fastening.K:g}"
    return f"ABB kz={v.fastening.kz:.0e} K={K} l={v.bars.l:.2f}"


def tag(name: str) -> str:
    """A file-name form of a :func:`describe` text (figures/…_<tag>.png)."""
    return name.replace(" ", "_").replace("=", "").replace("–", "-").replace("∞", "inf")


def truncation_speeds(quick: bool) -> np.ndarray:
    """Speeds [km/h] of the ride errors of the truncation study: 20–250 km/h."""
    return np.arange(50.0, 251.0, 50.0) if quick else np.arange(20.0, 251.0, 10.0)


def ride_speeds(quick: bool) -> np.ndarray:
    """Speeds [km/h] of the ride studies: 0–250 km/h."""
    return np.arange(0.0, 251.0, 50.0 if quick else 10.0)


CONVERGENCE_SPEEDS_KMH = tuple(np.arange(10.0, 251.0, 10.0))
"""Speeds [km/h] of the comfort error of the enriched basis's gate: 10–250 km/h."""


def plot_grid(quick: bool) -> np.ndarray:
    """Frequencies [Hz] for FRF figures: 0.5–100 Hz, log-spaced."""
    return np.geomspace(0.5, 100.0, 500 if quick else 1500)


@dataclass(frozen=True, eq=False)
class Catalogue:
    """A vehicle (variant, fastening and modelling choices as its file gives them), a track
    spectrum, whether it is the paper's vehicle (the paper's figures and reported values apply
    only to it), and the file texts for the report."""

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
        track_text = read_text(track, f"track file {str(track)!r}") if isinstance(spectrum, TabulatedSpectrum) else ""
        return cls(v, spectrum, meta["name"], v == paper_vehicle(), str(path), vehicle_text(path),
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

    @property
    def soft_K(self) -> float:
        """A second K of the studies: 5 where the file's fastening is rigid, else ∞."""
        return 5.0 if math.isinf(self.vehicle.fastening.K) else math.inf

    def reference(self) -> list[Vehicle]:
        """Without ABBs and, with bars, the ABBs–spring model."""
        return [self.variant("none")] + ([self.variant("spring")] if self.has_bars else [])

    def kz_family(self, quick: bool) -> list[Vehicle]:
        """The new ABB model at each kz of KZ_VALUES (K: the file's), or only the design point."""
        if not self.has_bars:
            return []
        return [self.design] if quick else [self.abb(kz) for kz in KZ_VALUES]

    def headline(self, quick: bool) -> list[Vehicle]:
        """The variants of the report's headline: both references and the kz family."""
        return self.reference() + self.kz_family(quick)

    def vehicles(self, study: str, quick: bool) -> list[Vehicle]:
        """The vehicles a study runs on, for this catalogue (empty: the study does not apply)."""
        none, bars = self.variant("none"), self.has_bars
        if study == "truncation-ref":
            return [none] + ([] if quick or not bars else [self.variant("spring")])
        if study == "truncation-abb":
            return self.kz_family(quick)
        if study == "attribution":
            return self.headline(quick)
        if study == "shapes":
            return self.reference() + ([self.design] if bars else [])
        if study == "mesh":
            if quick:
                return [self.design] if bars else [none]
            return self.reference() + ([self.design, self.abb(K=self.soft_K), self.abb(kz=1e7)] if bars else [])
        if study == "enriched":
            if not bars:
                return [none]
            return [self.design] if quick else [self.variant("spring"), self.design, self.abb(1e7, 0.5)]
        if study == "beam-theory":
            chosen = ([self.design] if bars else [none]) if quick else [none] + ([self.design] if bars else [])
            return [v.like_for_like() for v in chosen]
        if study == "time":
            return [(self.design if bars else none).like_for_like()]
        raise ValueError(f"study = {study!r} has no vehicle list")

    def enriched_cases(self, quick: bool) -> list[Vehicle]:
        """The like-for-like vehicles of the enriched basis's gate: both references and the new ABB
        model on the kz × K grid at the file's bar length; for the paper's vehicle also the bar
        lengths at K = 5 and K = 0.5 (docs/model.md §7.2). Quick: the references and the design."""
        if quick:
            grid = [self.design] if self.has_bars else []
        elif not self.has_bars:
            grid = []
        else:
            triples = [(kz, K, None) for kz in KZ_VALUES for K in K_VALUES]
            if self.paper:
                triples += [(kz, 5.0, l) for l in BAR_LENGTHS for kz in KZ_VALUES]
                triples += [(kz, 0.5, l) for l in SHORT_BAR_LENGTHS for kz in KZ_VALUES]
            grid = [self.abb(kz, K, l) for kz, K, l in triples]
        out, seen = [], set()
        for v in self.reference() + grid:
            name = describe(v)
            if name not in seen:
                seen.add(name)
                out.append(v.like_for_like())
        return out
