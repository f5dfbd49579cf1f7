"""One point of a sweep: its models, modes and ride values as rows of the tidy table.

:class:`Task` is what a worker needs (picklable, small); :func:`evaluate` turns it into rows,
one per (model, speed), with the columns of :data:`COLUMNS` (docs/sweep.md). A model that
fails (ValueError, RuntimeError, numpy LinAlgError) gives rows carrying its message in
``error``; it never ends the sweep.
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass

import numpy as np

from reduced.convergence import FRF_BAND_HZ, FRF_POINTS

from .spec import build_vehicle, point_key

MODEL_NAMES = ("modal-1", "modal-N", "enriched", "full", "full-time")
FAILURES = (ValueError, RuntimeError, np.linalg.LinAlgError, ArithmeticError)
MODES_BELOW_HZ = 1000.0
"""Modes are computed (and labelled) below this frequency [Hz]; the bars' first bending lies
between 120 and 250 Hz for the paper's bars."""
FULL_TIME_RECORD_S = 10.0
"""full-time: record [s] (one period of the track realisation: its harmonics are 1/10 s apart),
after FULL_TIME_DISCARD_S of start-up, at models.DEFAULT_STEP. Measured on the paper's vehicle
(6.88 m bars): the record's comfort index is 0.095 % (120 km/h) and 0.026 % (200 km/h) from the
spectral value, the harmonic sum's quadrature; with a 5 s record 0.42 % at 120 km/h."""
FULL_TIME_DISCARD_S = 15.0
"""The start-up left out [s]: the fade-in transient decays with the modes' time constants (bars'
bounce 2.8 s); measured at 120 km/h, its share of the record's r.m.s. is 3e-5 after 15 s,
0.9 % after 5 s."""
_BAR_MODE = re.compile(r"^bars ")

COLUMNS = {  # name -> unit (after the parameters' own columns)
    "point_key": "", "model": "", "speed_kmh": "km/h", "body_bending_hz": "Hz", "bar_bending_hz": "Hz", "bar_mode_hz": "Hz",
    "rms_acceleration": "m/s2", "comfort_index": "-", "bar_mass_kg": "kg", "body_bending_rel_error": "-",
    "comfort_rel_error": "-", "frf_norm_rel_error": "-", "seconds": "s", "error": "",
}
STRING_COLUMNS = ("point_key", "model", "error")


def check_models(text) -> tuple[str, ...]:
    """'modal-1,enriched,full' -> names; ValueError naming a bad one (modal-N: 1 <= N <= MAX_MODES)."""
    from carriage.limits import MAX_MODES

    names = [m.strip() for m in (text.split(",") if isinstance(text, str) else text)]
    if not names or any(not m for m in names):
        raise ValueError(f"--models = {text!r} must be a comma-separated list of {', '.join(MODEL_NAMES)}")
    for m in names:
        g = re.fullmatch(r"modal-(\d+)", m)
        if g and 1 <= int(g.group(1)) <= MAX_MODES:
            continue
        if m in ("enriched", "full", "full-time"):
            continue
        raise ValueError(f"--models: {m!r} is not a model; models: modal-1, modal-N (N modes per beam, "
                         f"1 <= N <= {MAX_MODES}), enriched, full, full-time")
    if len(set(names)) != len(names):
        raise ValueError(f"--models = {text!r} names a model twice")
    return tuple(names)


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
    models, speeds = tuple(models), tuple(float(s) for s in speeds)
    return [Task(point_key(p, vehicle_text, track, models, speeds, grid=grid), dict(p), vehicle_text, track,
                 models, speeds, track_csv, vehicle_source, grid) for p in points]


def _spectrum(task: Task):
    from carriage.track import TabulatedSpectrum, track_spectrum

    if not task.track_csv:
        return track_spectrum(task.track)
    return TabulatedSpectrum.from_text(task.track, "track CSV")


def _linear_model(name: str, vehicle):
    if name.startswith("modal-"):
        import reduced

        n = int(name.split("-")[1])
        return reduced.build(vehicle, n, n)
    if name == "enriched":
        import reduced

        return reduced.build(vehicle, basis="enriched")
    import models

    return models.build_linear(vehicle)


def _modes(model) -> tuple[float | None, float | None]:
    """(body bending 1, the lowest mode held by the bars) undamped frequencies [Hz], None where absent."""
    from carriage.modes import undamped_modes

    m = undamped_modes(model, below_hz=MODES_BELOW_HZ)
    body = bar = None
    for f, lab in zip(m.frequency_hz, m.labels):
        if body is None and lab == "carriage body bending 1":
            body = float(f)
        if bar is None and _BAR_MODE.match(lab):
            bar = float(f)
    return body, bar


def _body_frf(lin, speeds) -> np.ndarray:
    """(nv, FRF_POINTS) body-centre displacement FRF [m/m] to the track at each speed [km/h], on
    the harness's FRF grid (reduced.convergence.frf_error: FRF_POINTS uniform over FRF_BAND_HZ);
    NaN rows at V = 0. Modal superposition on the model's one eigen-decomposition: the wheelset
    responses once, the axles' phases per speed."""
    from carriage.frf import track_phases, wheelset_response

    f = np.linspace(*FRF_BAND_HZ, FRF_POINTS)
    w = 2 * np.pi * f
    rows, _ = lin.output_rows("body-centre")
    H = wheelset_response(lin, w, rows, method="modal")[:, 0, :]  # (nf, 4)
    v = np.asarray(speeds, float)
    out = np.einsum("fj,vfj->vf", H, track_phases(lin, w, v))
    out[v <= 0] = np.nan
    return out


def _model_values(name: str, vehicle, spectrum, speeds, grid: str = "default",
                  frf: bool = True) -> tuple[list[dict], np.ndarray | None]:
    """Per speed: body_bending_hz, bar_mode_hz, rms_acceleration, comfort_index (error None);
    and, with ``frf``, the body-centre FRF (:func:`_body_frf`; None for full-time or without)."""
    from carriage.ride import spectral_ride

    lin = _linear_model("full" if name == "full-time" else name, vehicle)
    body, bar = _modes(lin)
    out = []
    if name == "full-time":
        from models import DEFAULT_STEP
        from validation.timedomain import run_case

        for v in speeds:
            row = {"body_bending_hz": body, "bar_mode_hz": bar, "error": None}
            try:
                r = run_case(vehicle, v, record_s=FULL_TIME_RECORD_S, discard_s=FULL_TIME_DISCARD_S,
                             step=DEFAULT_STEP, points=["body-centre"], lin=lin, track=spectrum)
                p = r["points"]["body-centre"]
                row.update(rms_acceleration=p["rms_time"], comfort_index=p["comfort_rms_time"])
            except FAILURES as e:
                row.update(rms_acceleration=None, comfort_index=None, error=_message(e))
            out.append(row)
        return out, None
    r = spectral_ride(lin, "body-centre", np.asarray(speeds, float), track=spectrum, grid=grid)
    for i in range(len(speeds)):
        out.append({"body_bending_hz": body, "bar_mode_hz": bar, "error": None,
                    "rms_acceleration": float(r.rms_acceleration[i, 0]),
                    "comfort_index": float(r.comfort_index[i, 0])})
    return out, _body_frf(lin, speeds) if frf else None


def _message(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


def _frf_rel(h, ref) -> list:
    """Per speed ‖h − ref‖₂ / ‖ref‖₂ (None at V = 0)."""
    out = []
    for a, b in zip(h, ref):
        e = float(np.linalg.norm(a - b) / np.linalg.norm(b))
        out.append(e if math.isfinite(e) else None)
    return out


def _rel(a, b):
    if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return None
    return a / b - 1.0


def evaluate(task: Task) -> list[dict]:
    """The rows of one point: one per (model, speed) in the order of ``task.models``, ``task.speeds``."""
    t0 = time.perf_counter()
    per_model: dict[str, list[dict]] = {}
    frf: dict[str, np.ndarray | None] = {}
    # the FRF serves only a reduced model's comparison with full
    need_frf = "full" in task.models and any(m not in ("full", "full-time") for m in task.models)
    bar_mass = bar_bending = None
    try:
        vehicle = build_vehicle(task.vehicle_text, task.params, task.vehicle_source)
        spectrum = _spectrum(task)
        if vehicle.bars is not None and vehicle.variant.value != "none":
            b = vehicle.bars
            bar_mass = 2.0 * b.m
            # one bar's first bending, free-free or clamped–clamped between its supports (the same
            # root of cos βl cosh βl = 1): the bar design's own frequency of the design rule
            bar_bending = float(vehicle.bar_modes(1).frequencies(b.rho, b.EI)[0] / (2 * np.pi))
        fail = None
    except FAILURES as e:
        fail = _message(e)
    for name in task.models:
        if fail is None:
            try:
                per_model[name], frf[name] = _model_values(name, vehicle, spectrum, task.speeds, task.grid,
                                                           frf=need_frf)
                continue
            except FAILURES as e:
                msg = _message(e)
        else:
            msg = fail
        per_model[name] = [{"body_bending_hz": None, "bar_mode_hz": None, "rms_acceleration": None,
                            "comfort_index": None, "error": msg} for _ in task.speeds]
    full = per_model.get("full")
    seconds = time.perf_counter() - t0
    rows = []
    for name in task.models:
        h, h_full = frf.get(name), frf.get("full")
        frf_err = (_frf_rel(h, h_full) if name != "full" and h is not None and h_full is not None
                   else [None] * len(task.speeds))
        for i, v in enumerate(task.speeds):
            r = per_model[name][i]
            ref = full[i] if full is not None and name != "full" else None
            rows.append({
                **{k: float(x) for k, x in task.params.items()},
                "point_key": task.key, "model": name, "speed_kmh": float(v),
                "body_bending_hz": r["body_bending_hz"], "bar_bending_hz": bar_bending,
                "bar_mode_hz": r["bar_mode_hz"],
                "rms_acceleration": r["rms_acceleration"], "comfort_index": r["comfort_index"],
                "bar_mass_kg": bar_mass,
                "body_bending_rel_error": None if ref is None else _rel(r["body_bending_hz"], ref["body_bending_hz"]),
                "comfort_rel_error": None if ref is None else _rel(r["comfort_index"], ref["comfort_index"]),
                "frf_norm_rel_error": frf_err[i],
                "seconds": seconds, "error": r["error"],
            })
    return rows
