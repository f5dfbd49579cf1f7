"""Accuracy of reduced models against a converged, truncation-free reference.

The reference is the same vehicle assembled by :func:`reduced.build` on the Hermite-FE
bases of :mod:`reduced.febeam` (all FE modes kept): the axially rigid limit of the full
model, with the same modelling choices as the reduced model it is compared with. Three
measures (the targets of docs/model.md §7.5):

- modes below ``band_hz`` (30 Hz): each reference mode paired with a model mode by MAC on
  shared physical outputs, relative frequency error (inf when no mode pairs with it);
- body-centre FRF: ||H − H_ref||₂ / ||H_ref||₂ of the damped displacement FRF on a uniform
  grid over 0.5–30 Hz at 200 km/h;
- comfort index N = 6 aw at the body centre, max relative error over 10–250 km/h
  (:func:`carriage.ride.spectral_ride`; V = 0 gives zero for every model).

:data:`CASES` lists the cases of docs/model.md §7.2; :func:`accuracy_table` evaluates them all,
:func:`dof_error_curve` gives error against number of DOF for both bases.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from carriage.frf import track_frf
from carriage.linear import LinearModel
from carriage.modes import undamped_modes
from carriage.pairing import pair_modes
from carriage.parameters import Variant, Vehicle, paper_vehicle

from . import build
from .assembly import assemble
from .febeam import DEFAULT_MAX_ELEMENT, bar_fe, body_fe

TOLERANCE = {"frequency": 0.005, "frf": 0.02, "comfort": 0.01}  # docs/model.md §7.5
KZ = (1e7, 1e8, 1e9, 1e10)
K_RATIOS = (0.5, 1.0, 2.0, 5.0, math.inf)
FRF_BAND_HZ = (0.5, 30.0)
FRF_POINTS = 2951  # 0.01 Hz: ≥ 10 points per half-power width of the bars' modes (ζ = 0.0025)
SPEEDS_KMH = np.arange(10.0, 251.0, 10.0)
TRACK = "ore-b176-low"
REFERENCE_ELEMENT = DEFAULT_MAX_ELEMENT  # [m]


def _abb(kz, K, length=5.28) -> Vehicle:
    v = paper_vehicle(Variant.ABB, kz=kz, K=K).like_for_like()
    return v if math.isclose(length, 5.28) else v.with_bar_length(length)


def _cases() -> tuple[tuple[str, Vehicle], ...]:
    out = [("without ABBs", paper_vehicle(Variant.NONE).like_for_like()),
           ("ABBs-spring", paper_vehicle(Variant.SPRING).like_for_like())]
    seen = set()
    grid = [(kz, K, 5.28) for kz in KZ for K in K_RATIOS]
    grid += [(kz, 5.0, l) for l in (5.28, 6.08, 6.88, 7.68, 8.48) for kz in KZ]
    grid += [(kz, 0.5, l) for l in (5.28, 6.88, 8.48) for kz in KZ]
    for kz, K, l in grid:
        if (kz, K, l) in seen:
            continue
        seen.add((kz, K, l))
        Ks = "inf" if math.isinf(K) else f"{K:g}"
        out.append((f"ABB kz={kz:.0e} K={Ks} l={l:.2f}", _abb(kz, K, l)))
    return tuple(out)


CASES = _cases()
"""(name, vehicle) of every case of docs/model.md §7.2, like-for-like choices (integrated modal
values, Jc = mc lc²/12): both references, kz × K at l = 5.28 m, the bar lengths at K = 5
and K = 0.5 for every kz (44 ABB cases)."""


@lru_cache(maxsize=64)
def reference(vehicle: Vehicle, max_element: float = REFERENCE_ELEMENT) -> LinearModel:
    """The FE-basis reference of ``vehicle`` (no modal truncation)."""
    bars = bar_fe(vehicle, max_element) if vehicle.variant.has_bar_dofs else None
    return assemble(vehicle, body_fe(vehicle, max_element), bars)


@dataclass(frozen=True)
class ModeError:
    label: str  # the reference mode's label
    f_ref: float  # [Hz]
    f_model: float  # [Hz], inf when unpaired
    mac: float

    @property
    def error(self) -> float:
        return abs(self.f_model / self.f_ref - 1.0) if math.isfinite(self.f_model) else math.inf


def mode_errors(model: LinearModel, ref: LinearModel, band_hz: float = 30.0, min_mac: float = 0.5):
    """Each reference mode below ``band_hz`` paired with a model mode (MAC assignment over
    model modes below 3 × band); pairs with MAC < min_mac count as unpaired."""
    a, b = undamped_modes(ref), undamped_modes(model)
    got = {p.j: p for p in pair_modes(model, b, ref, a, below_hz=band_hz, min_mac=min_mac, margin=3.0)}
    return [ModeError(a.labels[j], float(a.frequency_hz[j]),
                      got[j].freq_a if j in got else math.inf, got[j].mac if j in got else 0.0)
            for j in np.flatnonzero(a.frequency_hz < band_hz)]


def frf_error(model: LinearModel, ref: LinearModel, speed_kmh: float = 200.0,
              band_hz=FRF_BAND_HZ, n: int = FRF_POINTS, point="body-centre", acceleration=False) -> float:
    """||H − H_ref||₂ / ||H_ref||₂ of the damped displacement FRF at ``point`` (the paper's
    FRF; its norm is dominated by the rigid-body range below 2 Hz) or, with
    ``acceleration``, of the acceleration FRF (ω² weights the bending range)."""
    f = np.linspace(band_hz[0], band_hz[1], n)
    h0 = track_frf(ref, f, point, speed_kmh=speed_kmh, method="modal", acceleration=acceleration)[point]
    h1 = track_frf(model, f, point, speed_kmh=speed_kmh, method="modal", acceleration=acceleration)[point]
    return float(np.linalg.norm(h1 - h0) / np.linalg.norm(h0))


def comfort_index(model: LinearModel, speeds_kmh=SPEEDS_KMH, point="body-centre", track=TRACK) -> np.ndarray:
    """Comfort index N at ``point`` for each speed (EN 12299 Wb, the track spectrum ``track``)."""
    from carriage.ride import spectral_ride

    return spectral_ride(model, point, speeds_kmh, method="modal", track=track).comfort_index[:, 0]


def comfort_error(model: LinearModel, ref: LinearModel, speeds_kmh=SPEEDS_KMH, track=TRACK) -> float:
    """max over speeds of |N/N_ref − 1| at the body centre."""
    return float(np.max(np.abs(comfort_index(model, speeds_kmh, track=track)
                               / _ref_comfort(ref, tuple(speeds_kmh), track) - 1.0)))


@lru_cache(maxsize=64)
def _ref_comfort(ref: LinearModel, speeds: tuple, track=TRACK) -> np.ndarray:
    return comfort_index(ref, np.array(speeds), track=track)


def errors(model: LinearModel, ref: LinearModel, comfort: bool = True, min_mac: float = 0.5,
           track=None) -> dict:
    """{"n_dof", "frequency" (worst), "frf" (displacement), "frf_acceleration", "comfort",
    "unpaired", "modes"} of ``model``."""
    modes = mode_errors(model, ref, min_mac=min_mac)
    return {
        "n_dof": model.n,
        "frequency": max(m.error for m in modes),
        "frf": frf_error(model, ref),
        "frf_acceleration": frf_error(model, ref, acceleration=True),
        "comfort": comfort_error(model, ref, track=TRACK if track is None else track) if comfort else math.nan,
        "unpaired": sum(not math.isfinite(m.f_model) for m in modes),
        "modes": modes,
    }


def passes(e: dict) -> bool:
    """All three tolerances met (docs/model.md §7.5)."""
    return all(e[k] <= TOLERANCE[k] for k in TOLERANCE if not math.isnan(e[k]))


def accuracy_table(cases=CASES, bases=("modal", "enriched"), comfort: bool = True, progress=True):
    """Errors of each basis (default sizes: the paper's for modal) for every case.

    Returns a list of dicts: case, basis, and the keys of :func:`errors` (without "modes").
    Progress to stderr. About 3 s per case.
    """
    rows = []
    for k, (name, v) in enumerate(cases):
        if progress:
            print(f"[{k + 1}/{len(cases)}] {name}", file=sys.stderr, flush=True)
        ref = reference(v)
        for basis in bases:
            e = errors(build(v, basis=basis), ref, comfort)
            e.pop("modes")
            rows.append({"case": name, "basis": basis, **e, "pass": passes(e)})
    return rows


def dof_error_curve(vehicle: Vehicle, modal_sizes=(1, 2, 3, 5, 10, 20), corrections=(0, 1, 2, 3),
                    comfort: bool = True, progress=True, ref: LinearModel | None = None, track=None):
    """Error against number of DOF for both bases, for one vehicle.

    modal: n body (and, with bars, n bar) free-free modes for n in ``modal_sizes``;
    enriched: 2 body modes (2 clamped bar modes) plus r corrections for r in ``corrections``.
    Returns {"modal": [errors…], "enriched": [errors…]} sorted by n_dof (dicts of
    :func:`errors` with "size" = n or r; frequency error inf when a mode below 30 Hz is missing).
    ref: the model to measure against (default: :func:`reference`, the FE model).
    """
    ref = reference(vehicle) if ref is None else ref
    out = {"modal": [], "enriched": []}
    for n in modal_sizes:
        if progress:
            print(f"modal {n}", file=sys.stderr, flush=True)
        out["modal"].append({"size": n, **errors(build(vehicle, n, n), ref, comfort, track=track)})
    for r in corrections:
        if progress:
            print(f"enriched +{r}", file=sys.stderr, flush=True)
        out["enriched"].append({"size": r, **errors(build(vehicle, basis="enriched", corrections=r), ref, comfort,
                                                    track=track)})
    for k in out:
        out[k].sort(key=lambda e: e["n_dof"])
    return out


def plot_dof_error(curves: dict, title: str, against: str = "FE reference"):
    """Frequency, FRF and comfort error [%] against DOF for both bases in one matplotlib
    figure (returned); the tolerances as dashed lines, missing modes as crosses at top."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(13, 4))
    axes = fig.subplots(1, 3, sharex=True)
    for ax, key, name in zip(axes, ("frequency", "frf", "comfort"),
                             ("worst mode < 30 Hz", "body-centre displacement FRF 0.5–30 Hz", "comfort index 10–250 km/h")):
        for basis, marker in (("modal", "o"), ("enriched", "s")):
            pts = curves.get(basis, [])
            n = np.array([e["n_dof"] for e in pts], float)
            y = np.array([100 * e[key] for e in pts], float)
            fin = np.isfinite(y)
            ax.semilogy(n[fin], y[fin], marker=marker, label=f"{basis} basis")
            if np.any(~fin):
                ax.semilogy(n[~fin], np.full((~fin).sum(), 100.0), "x", color=ax.lines[-1].get_color(),
                            label=f"{basis}: a mode < 30 Hz missing")
        ax.axhline(100 * TOLERANCE[key], ls="--", color="k", label=f"tolerance {100 * TOLERANCE[key]:g} %")
        ax.set_xlabel("number of DOF [-]")
        ax.set_ylabel("relative error [%]")
        ax.set_title(name)
        ax.legend(fontsize=7)
    fig.suptitle(f"{title}: reduced model vs {against}, error against size")
    fig.tight_layout()
    return fig
