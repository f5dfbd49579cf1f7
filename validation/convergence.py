"""Reduced models against a reference as they grow: each size one case evaluation
(validation.evaluation), summarised by :class:`Errors`.

:func:`dof_error_curve` gives the error against the number of DOF of the modal basis (N
free-free modes per beam) and of the enriched basis (2 body modes, 2 clamped bar modes and r
static corrections); :func:`accuracy_table` the errors of some bases over a list of vehicles.
The reference is the full model by default, or the truncation-free FE basis (``fe``).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

from carriage.parameters import Vehicle
from carriage.track import OREB176, TrackSpectrum

from .catalogue import CONVERGENCE_SPEEDS_KMH, describe
from .evaluation import FRF_SPEED_KMH, Case, CaseResult, ModePair, evaluate
from .registry import ENRICHED, FULL, ModelCache, ModelSpec, modal


@dataclass(frozen=True)
class Errors:
    """One model against the reference: ``frequency`` the worst |relative error| over the
    reference's modes below 30 Hz (inf: one has no MAC partner), ``frf`` and
    ``frf_acceleration`` the relative norms of the body-centre displacement and acceleration
    FRFs at the paper's speed, ``comfort`` the largest |N/N_ref − 1| at the body centre over the
    speeds (NaN: not computed), ``unpaired`` the count of reference modes without a partner."""

    model: str
    size: int
    n_dof: int
    frequency: float
    frf: float
    frf_acceleration: float
    comfort: float
    unpaired: int
    pairs: tuple[ModePair, ...] = ()


def error_case(vehicle: Vehicle, models, *, reference: ModelSpec = FULL, track: TrackSpectrum = OREB176("low"),
               comfort: bool = True, min_mac: float | None = None) -> Case:
    """The case every error of this module is measured on: FRFs at the paper's speed at the body
    centre, the comfort index over 10–250 km/h (``comfort``)."""
    kw = {} if min_mac is None else {"min_mac": min_mac}
    return Case(vehicle, tuple(models), reference=reference, track=track,
                speeds_kmh=CONVERGENCE_SPEEDS_KMH if comfort else (), frf_speeds_kmh=(FRF_SPEED_KMH,),
                name=describe(vehicle), **kw)


def errors(result: CaseResult, name: str, size: int = 0) -> Errors:
    """The :class:`Errors` of model ``name`` of a case evaluation."""
    c = result.comparisons[name]
    comfort = c.worst_comfort_error() if result.case.speeds_kmh else math.nan
    return Errors(name, size, result.results[name].n_dof, c.frequency_error, float(c.frf_error[0, 0]),
                  float(c.frf_error_acceleration[0, 0]), comfort, len(c.unpaired), c.pairs)


def dof_error_curve(vehicle: Vehicle, modal_sizes=(1, 2, 3, 5, 10, 20), corrections=(0, 1, 2, 3), *,
                    comfort: bool = True, reference: ModelSpec = FULL, track: TrackSpectrum = OREB176("low"),
                    min_mac: float | None = None, models: ModelCache | None = None) -> dict:
    """{"modal": [Errors…], "enriched": [Errors…]} sorted by DOF: the modal basis with n modes per
    beam for n in ``modal_sizes``, the enriched basis with r corrections for r in ``corrections``
    (``size`` = n or r)."""
    specs = {("modal", n): modal(n) for n in modal_sizes}
    specs.update({("enriched", r): ENRICHED.with_options(corrections=r) for r in corrections})
    case = error_case(vehicle, tuple(specs.values()), reference=reference, track=track, comfort=comfort,
                      min_mac=min_mac)
    result = evaluate(case, models)
    out = {"modal": [], "enriched": []}
    for (kind, size), spec in specs.items():
        out[kind].append(errors(result, spec.name, size))
    return {k: sorted(v, key=lambda e: e.n_dof) for k, v in out.items()}


def accuracy_table(vehicles, bases=(modal(1), ENRICHED), *, comfort: bool = True, reference: ModelSpec = FULL,
                   track: TrackSpectrum = OREB176("low"), progress: bool = True) -> list[Errors]:
    """:class:`Errors` of each base for every vehicle (like-for-like vehicles: the case's choices
    are the specs'), in order; progress to stderr."""
    rows = []
    for k, v in enumerate(vehicles):
        if progress:
            print(f"[{k + 1}/{len(vehicles)}] {describe(v)}", file=sys.stderr, flush=True)
        result = evaluate(error_case(v, bases, reference=reference, track=track, comfort=comfort))
        rows += [errors(result, b.name) for b in bases]
    return rows
