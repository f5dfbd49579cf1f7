"""One point of a sweep: one case evaluation (validation.evaluation), projected onto the rows of
the tidy table.

:class:`Task` is what a worker needs (picklable, small); :func:`evaluate` turns it into rows,
one per (model, speed), with the columns of :data:`COLUMNS` (docs/sweep.md). The models are
those of validation.registry plus "full-time" (the full model in the time domain,
validation.timedomain); every reduced model is compared with "full" when it is swept too. A
model that fails (ValueError, RuntimeError, numpy LinAlgError, ArithmeticError) gives rows
carrying its message in ``error``; it never ends the sweep.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass

import numpy as np

from carriage import design_rule

from .. import registry
from ..evaluation import ESTIMATED, Case, CaseResult, evaluate as evaluate_case
from .spec import build_vehicle, point_key

TIME_MODEL = "full-time"
FAILURES = (ValueError, RuntimeError, np.linalg.LinAlgError, ArithmeticError)
MODES_BELOW_HZ = 1000.0
"""Modes are computed (and labelled) below this frequency [Hz]: the lowest bar mode of a bar
design lies there (the paper's bars bend at ~120–250 Hz between their supports)."""
FULL_TIME_RECORD_S = 10.0
"""full-time: the record [s] — one period of the track realisation, whose harmonics are 1/10 s
apart — after FULL_TIME_DISCARD_S of start-up, at models.DEFAULT_STEP (docs/sweep.md gives the
measured errors of these choices)."""
FULL_TIME_DISCARD_S = 15.0
"""The start-up left out [s]: the fade-in transient decays with the modes' time constants."""
_BAR_MODE = re.compile(r"^bars ")

COLUMNS = {  # name -> unit (after the parameters' own columns)
    "point_key": "", "model": "", "speed_kmh": "km/h", "body_bending_hz": "Hz", "bar_bending_hz": "Hz", "bar_mode_hz": "Hz",
    "rms_acceleration": "m/s2", "comfort_index": "-", "bar_mass_kg": "kg", "body_bending_rel_error": "-",
    "comfort_rel_error": "-", "frf_norm_rel_error": "-", "body_bending_error_estimate": "-",
    "comfort_error_estimate": "-", "frf_norm_error_estimate": "-", "seconds": "s", "error": "",
}
STRING_COLUMNS = ("point_key", "model", "error")


def check_models(text) -> tuple[str, ...]:
    """'modal-1,enriched,full' -> canonical names (validation.registry, and "full-time"); ValueError
    naming a bad one or one named twice (``modal-01,modal-1``)."""
    return registry.parse_list(text, "--models", extra=(TIME_MODEL,))


@dataclass(frozen=True)
class Task:
    """One point to evaluate: its key, parameter values, the vehicle file's text (and its name for
    messages), the track (a spectrum's name, or a CSV file's text with ``track_csv``), the models,
    the speeds [km/h] and the spectral ride's grid."""

    key: str
    params: dict
    vehicle_text: str
    track: str
    models: tuple[str, ...]
    speeds: tuple[float, ...]
    track_csv: bool = False
    vehicle_source: str = "vehicle file"
    grid: str = "default"


def make_tasks(points, vehicle_text, track, models, speeds, *, track_csv=False,
               vehicle_source="vehicle file", grid="default") -> list[Task]:
    """A :class:`Task` per point (dict name -> value), keyed by :func:`point_key`; ``grid``: the
    spectral ride's integration grid (carriage.ride.GRIDS)."""
    from carriage.ride import GRIDS

    if grid not in GRIDS:
        raise ValueError(f"--grid = {grid!r} must be one of {', '.join(GRIDS)}")
    models, speeds = check_models(models), tuple(float(s) for s in speeds)
    return [Task(point_key(p, vehicle_text, track, models, speeds, grid=grid), dict(p), vehicle_text, track,
                 models, speeds, track_csv, vehicle_source, grid) for p in points]


def spectrum(task: Task):
    from carriage.track import TabulatedSpectrum, track_spectrum

    if not task.track_csv:
        return track_spectrum(task.track)
    return TabulatedSpectrum.from_text(task.track, "track CSV")


def case_of(task: Task, vehicle, track) -> Case:
    """The case of a point: its linear models against "full" when it is swept, and each reduced
    model's error estimate (validation.evaluation.Estimate); the metric-grid FRFs at every speed
    where a reduced model is swept (its FRF norm error and estimate need them)."""
    specs = [registry.parse(m) for m in task.models if m != TIME_MODEL]
    full = registry.FULL if (registry.FULL in specs or TIME_MODEL in task.models) else None
    compared = tuple(s for s in specs if s != registry.FULL)
    with_frf = bool(compared)
    return Case(vehicle, compared, reference=full, track=track, speeds_kmh=task.speeds,
                frf_speeds_kmh=task.speeds if with_frf else (), modes_below_hz=MODES_BELOW_HZ, grid=task.grid,
                estimates=any(s.kind in ESTIMATED for s in compared))


def _bar_mode_hz(modes) -> float | None:
    return next((float(f) for f, lab in zip(modes.frequency_hz, modes.labels) if _BAR_MODE.match(lab)), None)


def _none(x):
    return None if x is None or not np.isfinite(x) else float(x)


def _linear_rows(r: CaseResult, name: str, speeds) -> list[dict]:
    """Per speed: the model's values, its error estimates and, compared with the full model, its errors."""
    if name not in r.results:
        return [{"error": r.failed.get(name) or r.failed.get("full", "not computed")} for _ in speeds]
    m, c, est = r.results[name], r.comparisons.get(name), r.estimates.get(name)
    out = []
    for i in range(len(speeds)):
        row = {"body_bending_hz": _none(r.body_bending_hz(name)), "bar_mode_hz": _bar_mode_hz(m.modes),
               "rms_acceleration": float(m.ride.rms_acceleration[i, 0]),
               "comfort_index": float(m.ride.comfort_index[i, 0]), "error": None}
        if c is not None:
            row.update(body_bending_rel_error=_none(c.body_bending_error), comfort_rel_error=_none(c.comfort_error[i, 0]),
                       frf_norm_rel_error=_none(c.frf_error[i, 0]) if c.frf_error.size else None)
        if est is not None:
            row.update(body_bending_error_estimate=_none(est.body_bending),
                       comfort_error_estimate=_none(est.comfort_error[i, 0]),
                       frf_norm_error_estimate=_none(est.frf_error[i, 0]) if est.frf_error.size else None)
        out.append(row)
    return out


def _time_rows(task: Task, vehicle, track, r: CaseResult) -> list[dict]:
    """full-time: the full model's modes, and the time-domain ride values at each speed against
    the spectral ones of the full linear model."""
    from models import DEFAULT_STEP
    from validation.timedomain import run_case

    if "full" not in r.results:
        return [{"error": r.failed.get("full", "not computed")} for _ in task.speeds]
    full = r.results["full"]
    out = []
    for i, v in enumerate(task.speeds):
        row = {"body_bending_hz": _none(full.labelled_bending_hz), "bar_mode_hz": _bar_mode_hz(full.modes), "error": None}
        try:
            p = run_case(vehicle, v, record_s=FULL_TIME_RECORD_S, discard_s=FULL_TIME_DISCARD_S, step=DEFAULT_STEP,
                         points=["body-centre"], lin=full.model, track=track)["points"]["body-centre"]
            n_ref = float(full.ride.comfort_index[i, 0])
            row.update(rms_acceleration=p["rms_time"], comfort_index=p["comfort_rms_time"],
                       comfort_rel_error=p["comfort_rms_time"] / n_ref - 1.0 if n_ref > 0 else None)
        except FAILURES as e:
            row.update(error=f"{type(e).__name__}: {e}")
        out.append(row)
    return out


def evaluate(task: Task) -> list[dict]:
    """The rows of one point: one per (model, speed) in the order of ``task.models``, ``task.speeds``."""
    t0 = time.perf_counter()
    bar_mass = bar_bending = None
    try:
        vehicle = build_vehicle(task.vehicle_text, task.params, task.vehicle_source)
        track = spectrum(task)
        if vehicle.bars is not None and vehicle.variant.value != "none":
            bar_mass, bar_bending = 2.0 * vehicle.bars.m, design_rule.bar_bending_hz(vehicle)
        r = evaluate_case(case_of(task, vehicle, track), failures=FAILURES)
        per_model = {m: (_time_rows(task, vehicle, track, r) if m == TIME_MODEL else _linear_rows(r, m, task.speeds))
                     for m in task.models}
    except FAILURES as e:
        per_model = {m: [{"error": f"{type(e).__name__}: {e}"} for _ in task.speeds] for m in task.models}
    seconds = time.perf_counter() - t0
    base = {k: None for k in COLUMNS}
    rows = []
    for name in task.models:
        for v, values in zip(task.speeds, per_model[name]):
            rows.append({**base, **{k: float(x) for k, x in task.params.items()}, **values, "point_key": task.key,
                         "model": name, "speed_kmh": float(v), "bar_bending_hz": bar_bending, "bar_mass_kg": bar_mass,
                         "seconds": seconds})
    return rows
