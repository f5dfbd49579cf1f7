"""Which model of a sweep a swept key enters: a key no model uses is refused before any work,
with the reason; a key some models ignore is said.

A key enters a model when changing it changes the model: the first point's vehicle is built with
the key at its value and at (1 ± 1e-3) times it, and each model's matrices (M, C, K, P, R) are
compared bit for bit (validation.registry builds the models, each with its own modelling
choices). The reasons of the usual cases are named.
"""

from __future__ import annotations

import math

import numpy as np

from .. import registry
from .spec import VehicleBuilder

STEP = 1e-3
TIME_MODEL = "full-time"


def reason(key: str, vehicle) -> str:
    """Why a key enters no model of the sweep (the usual cases; else the measured fact)."""
    if key == "body.pitch_inertia":
        return ("the like-for-like models take the uniform beam's Jc = mc lc²/12; only 'paper' keeps the file's "
                "modelling choices")
    if key.endswith("tabulated_first_mode.modal_mass"):
        return ("a point that edits the vehicle file uses integrated modal values: the tabulated modal mass enters "
                "no model (the tabulated stiffness and damping still give the damping ratio)")
    if key.startswith(("bars.", "fastening.")) or key in ("bar_length", "bar_diameter", "kz", "K"):
        if vehicle.variant.value == "none":
            return "the vehicle's variant is 'none': it has no bars"
        if vehicle.variant.value == "spring" and (key.startswith("fastening.") or key in ("kz", "K")):
            return "the ABBs–spring variant has no fastening: the bars are an axial spring"
    return f"changing it by {STEP:g} (relative) leaves every model's matrices bit for bit the same"


def _matrices(model) -> tuple[np.ndarray, ...]:
    return model.M, model.C, model.K, model.P, model.R


def _perturbed(builder: VehicleBuilder, point: dict, key: str):
    """The vehicle of ``point`` with ``key`` moved by ±STEP (None: neither is a valid vehicle, or
    the key is infinite)."""
    value = point[key]
    if not math.isfinite(value):
        return None
    for factor in (1 + STEP, 1 - STEP):
        try:
            return builder.vehicle({**point, key: value * factor if value else STEP * factor})
        except ValueError:
            continue
    return None


def ignoring(vehicle_text: str, point: dict, key: str, models, source: str = "vehicle file") -> tuple[str, ...]:
    """The models (names; "full-time" as "full") that ``key`` does not enter at ``point``."""
    builder = VehicleBuilder(vehicle_text, source)
    v0, v1 = builder.vehicle(point), _perturbed(builder, point, key)
    if v1 is None:
        return ()
    out = []
    for name in models:
        spec = registry.parse("full" if name == TIME_MODEL else name)
        a, b = registry.build(spec, v0), registry.build(spec, v1)
        if all(np.array_equal(x, y) for x, y in zip(_matrices(a), _matrices(b))):
            out.append(name)
    return tuple(out)


def check_keys(vehicle_text: str, point: dict, models, source: str = "vehicle file") -> list[str]:
    """ValueError for a swept key no model uses (naming it and why); the notes of keys some models
    ignore. ``point``: the sweep's first point (every key swept)."""
    notes = []
    vehicle = VehicleBuilder(vehicle_text, source).vehicle(point)
    for key in point:
        ignored = ignoring(vehicle_text, point, key, models, source)
        if ignored and len(ignored) == len(models):
            raise ValueError(f"parameter {key}: no model of the sweep ({', '.join(models)}) depends on it — "
                             f"{reason(key, vehicle)}")
        if ignored:
            notes.append(f"parameter {key} does not enter {', '.join(ignored)} ({reason(key, vehicle)})")
    return notes

