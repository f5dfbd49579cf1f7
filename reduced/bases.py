"""The named bases of the reduced model, and the one function that makes them.

Each entry of :data:`BASES` turns a vehicle and its sizes into (body basis, bar basis or None)
for :func:`reduced.assemble`. A new basis is a module with such a factory and a line here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from carriage.limits import MAX_MODES
from carriage.parameters import Vehicle
from carriage.validate import integer

from . import enriched, febeam, modal
from .basis import Basis


@dataclass(frozen=True)
class BasisKind:
    """name: as on the command line; make(vehicle, body_modes, bar_modes, **options) -> (body,
    bars or None), every argument checked before any work; options: the keyword options it takes."""

    name: str
    description: str
    make: Callable[..., tuple[Basis, Basis | None]]
    options: tuple[str, ...] = ()


def _modal(vehicle: Vehicle, body_modes=None, bar_modes=None):
    nb = integer("body_modes", 1 if body_modes is None else body_modes, 1)
    nr = integer("bar_modes", 1 if bar_modes is None else bar_modes, 1)
    bars = modal.bar_basis(vehicle, nr) if vehicle.variant.has_bar_dofs else None
    return modal.body_basis(vehicle, nb), bars


def _enriched(vehicle: Vehicle, body_modes=None, bar_modes=None, corrections=None):
    return enriched.enriched_bases(vehicle, body_modes, bar_modes, corrections)


def _fe(vehicle: Vehicle, body_modes=None, bar_modes=None, max_element=febeam.DEFAULT_MAX_ELEMENT):
    bars = febeam.bar_fe(vehicle, max_element, bar_modes) if vehicle.variant.has_bar_dofs else None
    return febeam.body_fe(vehicle, max_element, body_modes), bars


BASES: dict[str, BasisKind] = {k.name: k for k in (
    BasisKind("modal", "the paper's: rigid modes and N free-free bending modes per beam (default 1)", _modal),
    BasisKind("enriched", "free-free modes plus static correction shapes of the attachment loads; "
                          "Craig–Bampton bars (default 2 modes, 1–2 corrections: 9 / 16 DOF)", _enriched,
              ("corrections",)),
    BasisKind("fe", "Hermite finite elements, all modes kept (default): the truncation-free reference",
              _fe, ("max_element",)),
)}


def make_bases(vehicle: Vehicle, basis: str = "modal", body_modes=None, bar_modes=None, **options):
    """(body, bars or None) of the named basis; bad names, sizes and options raise ValueError."""
    if basis not in BASES:
        raise ValueError(f"basis = {basis!r} must be one of {tuple(BASES)}")
    kind = BASES[basis]
    for name, n in (("body_modes", body_modes), ("bar_modes", bar_modes)):
        if not isinstance(n, bool) and isinstance(n, (int, float)) and math.isfinite(n) and n > MAX_MODES:
            # the size limit (work and memory); the bases check the rest
            raise ValueError(f"{name} = {n!r} must be an integer in [1, {MAX_MODES}] (the limit of work and "
                             "memory, carriage.limits.MAX_MODES)")
    for key in options:
        if key not in kind.options:
            allowed = ", ".join(kind.options) or "none"
            raise ValueError(f"option {key} = {options[key]!r} does not apply to basis {basis!r} "
                             f"(its options: {allowed})")
    return kind.make(vehicle, body_modes, bar_modes, **options)
