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
from carriage import error_estimate as ee

from .. import registry
from ..evaluation import BENDING, ESTIMATED, Case, CaseResult, evaluate as evaluate_case
from .spec import build_vehicle, point_key

TIME_MODEL = "full-time"
FAILURES = (ValueError, RuntimeError, np.linalg.LinAlgError, ArithmeticError)
MODES_BELOW_HZ = 1000.0
"""Modes are computed (and labelled) below this frequency [Hz]: the lowest bar mode of a bar
design lies there (the paper's bars bend at ~120–250 Hz between their supports)."""
FULL_TIME_RECORD_S = 10.0
"""full-time: the record [s] — one period of the track realisation, whose harmonics are 1/10 s
apart — after FULL_TIME_DISCARD_S of start-up, at validation.timedomain.STEP, the step of the ride
comparisons chosen by their convergence study (docs/sweep.md gives the measured errors of these
choices)."""
FULL_TIME_DISCARD_S = 15.0
"""The start-up left out [s]: the fade-in transient decays with the modes' time constants."""
_BAR_MODE = re.compile(r"^bars ")

COLUMNS = {  # name -> unit (after the parameters' own columns)
    "point_key": "", "model": "", "speed_kmh": "km/h", "body_bending_hz": "Hz", "bar_bending_hz": "Hz", "bar_mode_hz": "Hz",
    "rms_acceleration": "m/s2", "comfort_index": "-", "bar_mass_kg": "kg", "body_bending_rel_error": "-",
    "comfort_rel_error": "-", "frf_norm_rel_error": "-", "body_bending_error_estimate": "-",
    "comfort_error_estimate": "-", "frf_norm_error_estimate": "-", "seconds": "s", "error": "", "note": "",
}
STRING_COLUMNS = ("point_key", "model", "error", "note")
NOTE_SEPARATOR = "; "
"""``note``: ``"column: reason; column: reason"`` for the columns that are null in a row that did
not fail, in :data:`COLUMNS`' order (:func:`note_text`); null when nothing is missing."""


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
    """Per speed: the model's values, its error estimates and, compared with the full model, its
    errors; ``note``: {column: why it is null} (:func:`_linear_notes`)."""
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
        why = _linear_notes(r, name, i, float(speeds[i]))
        row["note"] = {k: v for k, v in why.items() if row.get(k) is None}
        out.append(row)
    return out


# --- why a value is null: the row's note ----------------------------------------------------------
def note_text(why: dict) -> str | None:
    """{column: reason} -> ``"column: reason; column: reason"`` in :data:`COLUMNS`' order (None: empty)."""
    return NOTE_SEPARATOR.join(f"{k}: {why[k]}" for k in COLUMNS if why.get(k)) or None


def has_bars(vehicle) -> bool:
    return vehicle.bars is not None and vehicle.variant.value != "none"


def _no_bar_mode(vehicle) -> str:
    return ("this design has no bars" if not has_bars(vehicle)
            else f"no mode of this model below {MODES_BELOW_HZ:g} Hz is a bar mode")


def _bending_note(r: CaseResult, name: str) -> str:
    """Why model ``name`` has no body bending 1 (its ``body_bending_hz`` null)."""
    c, band = r.comparisons.get(name), r.case.band_hz
    if c is None:
        return f"no mode of this model below {MODES_BELOW_HZ:g} Hz is labelled {BENDING}"
    if c.reference_bending_hz is None:
        return f"the full model has no mode labelled {BENDING} below {band:g} Hz"
    hz, mac = c.body_bending_best
    best = "" if mac is None else f" (the closest shape, at {hz:.4g} Hz, has MAC {mac:.2f} < {r.case.min_mac:g})"
    return f"no MAC partner of the full model's {BENDING} ({c.reference_bending_hz:.4g} Hz) in this model{best}"


def _uncompared_note(r: CaseResult, name: str) -> str:
    """Why model ``name`` has no comparison with the full model."""
    ref = r.case.reference
    if ref is not None and name == ref.name:
        return "this is the full model, the reference of every error"
    if ref is None:
        return "no full model in this sweep to compare with"
    return "the full model failed at this point: nothing to compare with"


def _ratio_note(n_ref: float, v: float, who: str) -> str | None:
    """Why a comfort ratio N / N_ref − 1 is null: N_ref = 0 (at rest)."""
    if not n_ref > 0:
        return f"{who} comfort index is 0{' at 0 km/h' if v == 0 else ''}: no ratio"
    return None


def _estimate_notes(r: CaseResult, name: str, i: int, v: float) -> dict:
    """Why the error estimates of model ``name`` at speed index ``i`` (``v`` km/h) are null."""
    cols = ("body_bending_error_estimate", "comfort_error_estimate", "frf_norm_error_estimate")
    est = r.estimates.get(name)
    if est is None:
        spec = r.results[name].spec
        why = (f"no error estimate: {r.estimate_failed[name]}" if name in r.estimate_failed
               else "the full model is the reference: it carries no error estimate" if spec.kind == "full"
               else "this basis carries no error estimate" if spec.kind not in ESTIMATED else None)
        return dict.fromkeys(cols, why)
    c = r.comparisons.get(name)
    index = None if c is None or c.pair(BENDING) is None else c.pair(BENDING).index
    bend = ee.bending(est.modes, index)
    out = {cols[0]: (f"this model has no {BENDING} below {r.case.band_hz:g} Hz to estimate" if bend is None
                     else f"the estimates' reference has no partner of this model's {BENDING} ({bend.hz:.4g} Hz)"),
           cols[2]: _frf_note(est.frf_error, v)}
    out[cols[1]] = "at 0 km/h the comfort index is 0: no ratio" if v == 0 else None
    return out


def _frf_note(frf_error, v: float) -> str | None:
    """Why an FRF norm error (or estimate) ``frf_error`` has no value at ``v`` km/h."""
    if not frf_error.size:
        return "no FRF was computed"
    return "the FRF to the track is not defined at 0 km/h" if v <= 0 else None


def _linear_notes(r: CaseResult, name: str, i: int, v: float) -> dict:
    """{column: reason} for every column of model ``name``'s row at speed index ``i`` (``v``
    km/h) that may be null, for the case it is null (the caller keeps those that are)."""
    c = r.comparisons.get(name)
    out = {"body_bending_hz": _bending_note(r, name), "bar_mode_hz": _no_bar_mode(r.case.vehicle)}
    errors = ("body_bending_rel_error", "comfort_rel_error", "frf_norm_rel_error")
    if c is None:
        out.update(dict.fromkeys(errors, _uncompared_note(r, name)))
    else:
        out.update(body_bending_rel_error=out["body_bending_hz"],
                   comfort_rel_error=_ratio_note(float(r.reference.ride.comfort_index[i, 0]), v, "the full model's"),
                   frf_norm_rel_error=_frf_note(c.frf_error, v))
    out.update(_estimate_notes(r, name, i, v))
    return {k: w for k, w in out.items() if w}


def _time_rows(task: Task, vehicle, track, r: CaseResult) -> list[dict]:
    """full-time: the full model's modes, and the time-domain ride values at each speed against
    the spectral ones of the full linear model."""
    from validation.timedomain import STEP, run_case

    if "full" not in r.results:
        return [{"error": r.failed.get("full", "not computed")} for _ in task.speeds]
    full = r.results["full"]
    out = []
    for i, v in enumerate(task.speeds):
        row = {"body_bending_hz": _none(full.labelled_bending_hz), "bar_mode_hz": _bar_mode_hz(full.modes), "error": None}
        why = {"body_bending_hz": f"the full model has no mode below {MODES_BELOW_HZ:g} Hz labelled {BENDING}",
               "bar_mode_hz": _no_bar_mode(vehicle),
               "comfort_rel_error": _ratio_note(float(full.ride.comfort_index[i, 0]), v, "the full model's spectral"),
               **dict.fromkeys(("body_bending_rel_error", "frf_norm_rel_error"),
                               "full-time is compared with the full model on the comfort index only"),
               **dict.fromkeys(("body_bending_error_estimate", "comfort_error_estimate", "frf_norm_error_estimate"),
                               "the time-domain run carries no error estimate")}
        try:
            p = run_case(vehicle, v, record_s=FULL_TIME_RECORD_S, discard_s=FULL_TIME_DISCARD_S, step=STEP,
                         points=["body-centre"], lin=full.model, track=track)["points"]["body-centre"]
            n_ref = float(full.ride.comfort_index[i, 0])
            row.update(rms_acceleration=p["rms_time"], comfort_index=p["comfort_rms_time"],
                       comfort_rel_error=p["comfort_rms_time"] / n_ref - 1.0 if n_ref > 0 else None)
        except FAILURES as e:
            row.update(error=f"{type(e).__name__}: {e}")
        row["note"] = {k: w for k, w in why.items() if w and row.get(k) is None}
        out.append(row)
    return out


def evaluate(task: Task) -> list[dict]:
    """The rows of one point: one per (model, speed) in the order of ``task.models``, ``task.speeds``."""
    t0 = time.perf_counter()
    bar_mass = bar_bending = None
    no_bars = {}
    try:
        vehicle = build_vehicle(task.vehicle_text, task.params, task.vehicle_source)
        track = spectrum(task)
        if has_bars(vehicle):
            bar_mass, bar_bending = 2.0 * vehicle.bars.m, design_rule.bar_bending_hz(vehicle)
        else:
            no_bars = dict.fromkeys(("bar_bending_hz", "bar_mass_kg"), "this design has no bars")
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
            note = None if values.get("error") else note_text({**no_bars, **values.get("note", {})})
            rows.append({**base, **{k: float(x) for k, x in task.params.items()}, **values, "point_key": task.key,
                         "model": name, "speed_kmh": float(v), "bar_bending_hz": bar_bending, "bar_mass_kg": bar_mass,
                         "seconds": seconds, "note": note})
    return rows
