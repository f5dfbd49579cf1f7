"""Command-line options shared by every CLI: the vehicle variant and its fastening, and the one
syntax of values and ranges (:func:`parse_values`, :func:`parse_range`, :func:`parse_interval`).

Ranges: ``START:STOP:STEP`` — START, START + STEP, …, STOP: the third field is a step (in the
unit of the values) everywhere, and STOP must lie on the grid, STOP = START + k·STEP for a whole
k to :data:`GRID_TOLERANCE` (the last value is STOP exactly); ``LO:HI:RATIO:log`` — LO, LO·RATIO,
…, HI, a ratio step > 1 with HI = LO·RATIO^k. A STOP off the grid is refused with the step that
gives the count a user may have meant (``0.5:100:400``: "for 400 points use 0.5:100:0.2493734336").
The count is checked against the caller's limit before anything is allocated.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from dataclasses import dataclass, replace

import numpy as np

from .modes import Modes
from .parameters import Variant, Vehicle, paper_vehicle
from .track import SPECTRA, TrackSpectrum, track_spectrum
from .validate import parse_float, show
from .vehicle_file import load_vehicle

GRID_TOLERANCE = 1e-9
"""STOP is on the grid when (STOP − START)/STEP (log: ln(HI/LO)/ln RATIO) is within this
fraction of a whole number k (relative to k, at least 1e-9 of a step): round-off of the
decimal numbers a user writes, not a different grid."""


def _ratio(text: str) -> float:
    try:
        return parse_float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"K = {text!r} must be a number > 0 or 'inf'") from None


def positive_int(what: str):
    """An argparse type: an integer >= 1, the error naming ``what`` (e.g. "number of modes")."""

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            n = 0
        if n < 1:
            raise argparse.ArgumentTypeError(f"{what} = {text!r} must be an integer >= 1")
        return n

    return parse


@dataclass(frozen=True)
class Range:
    """``start:stop:step`` (``log``: ``start:stop:ratio:log``); ``step`` None: the continuous
    range [start, stop] (a quasi-random sample's). ``count`` values, checked against the limit."""

    start: float
    stop: float
    step: float | None = None
    log: bool = False
    count: int | None = None

    def values(self) -> np.ndarray:
        """The grid: ``count`` values from ``start`` to ``stop``, both exactly, evenly spaced
        (``log``: geometrically)."""
        if self.count is None:
            raise ValueError("a continuous range has no grid values")
        if self.count == 1:
            return np.array([self.start])
        return (np.geomspace if self.log else np.linspace)(self.start, self.stop, self.count)


def _field(option: str, text: str, name: str, part: str, unit: str, low: float, high: float,
           low_inclusive: bool = True) -> float:
    """One number of a range or list, as the user wrote it, in [low, high] (low exclusive if asked)."""
    try:
        v = parse_float(part)
    except ValueError as e:
        raise ValueError(f"{option} = {text!r}: {name} {part.strip()!r} {e}") from None
    if not (v >= low if low_inclusive else v > low) or not v <= high or math.isinf(v):
        lo = ("[" if low_inclusive else "(") + ("−∞" if low == -math.inf else f"{low:g}")
        hi = ("∞)" if high == math.inf else f"{high:g}]")
        u = f" {unit}" if unit else ""
        raise ValueError(f"{option} = {text!r}: {name} = {part.strip()}{u} must be a finite number in {lo}, {hi}{u}")
    return v


def _grid_count(k: float) -> int | None:
    """The whole number of steps k is, to :data:`GRID_TOLERANCE`, or None."""
    K = round(k)
    return K if abs(k - K) <= GRID_TOLERANCE * max(K, 1) else None


def _steps(start: float, stop: float, step: float, log: bool) -> float:
    """(stop − start)/step, or ln(stop/start)/ln(step) for a log range (inf if it overflows)."""
    with np.errstate(over="ignore"):
        if log:
            return (math.log(stop) - math.log(start)) / math.log(step)
        return float((np.float64(stop) - np.float64(start)) / step)


def _hint(start: float, stop: float, x: float, log: bool, what: str, limit: int, spell) -> str:
    """What to write for ``x`` values, when the step ``x`` may have been meant as a count."""
    if not (x >= 2 and float(x).is_integer() and x <= 1e15) or start == stop:
        return ""
    n = int(x)
    if n > limit:
        return f"; {n} {what} would exceed the limit of {limit}"
    step = (stop / start) ** (1.0 / (n - 1)) if log else (stop - start) / (n - 1)
    text = f"{step:.10g}"
    if _grid_count(_steps(start, stop, float(text), log)) != n - 1:
        text = repr(step)
    return f"; for {n} {what} use {spell(text, n)}"


def grid_range(where: str, start: float, stop: float, step: float, log: bool = False, *, limit: int,
               unit: str = "", what: str = "values", limit_name: str = "", stop_text: str | None = None,
               step_text: str | None = None, spell=None) -> Range:
    """The grid START, START + STEP, …, STOP (``log``: LO, LO·RATIO, …, HI) of checked numbers
    (START <= STOP, STEP > 0, RATIO > 1): ValueError, its message starting with ``where``, when
    it has more than ``limit`` values (checked before anything is allocated) or STOP is not on
    it (module docstring; the hint spelled by ``spell(step, count)``, "step = …" by default)."""
    k = _steps(start, stop, step, log)
    lim = f" ({limit_name})" if limit_name else ""
    if not k < limit:  # also inf
        many = f"{k + 1:.3g}" if math.isfinite(k) else "infinitely many"
        raise ValueError(f"{where} gives {many} {what}, more than the limit of {limit}{lim}")
    K = _grid_count(k)
    if K is None:
        with np.errstate(over="ignore"):
            ends = [start * np.float64(step) ** j if log else start + j * step
                    for j in (math.floor(k), math.floor(k) + 1)]
        near = " and ".join(f"{float(e):.10g}" for e in ends)
        stop_text = f"{stop:.10g}" if stop_text is None else stop_text
        step_text = f"{step:.10g}" if step_text is None else step_text
        what_x = (f"RATIO is a ratio step: HI = {stop_text} is not LO·{step_text}^k" if log else
                  f"STEP is a step{f' [{unit}]' if unit else ''}: STOP = {stop_text} is not START + k·{step_text}")
        raise ValueError(f"{where}: {what_x} for a whole k (the nearest on the grid: {near})"
                         + _hint(start, stop, step, log, what, limit, spell or (lambda t, n: f"step = {t}")))
    if K + 1 > limit:
        raise ValueError(f"{where} gives {K + 1} {what}, more than the limit of {limit}{lim}")
    return Range(start, stop, step, log, K + 1)


def parse_range(option: str, text: str, unit: str = "", *, low: float = -math.inf, high: float = math.inf,
                limit: int, what: str = "values", step_required: bool = True, log_allowed: bool = False,
                limit_name: str = "") -> Range:
    """``START:STOP:STEP``, ``LO:HI:RATIO:log`` (``log_allowed``) or, without ``step_required``,
    a continuous ``LO:HI[:log]``, named ``option`` in messages (as the user wrote it), its
    values in [low, high] [``unit``]; at most ``limit`` grid values (``limit_name`` names the
    limit in messages, e.g. carriage.limits.MAX_SPEEDS), checked before allocating. ValueError
    otherwise, naming what is wrong (module docstring)."""
    parts = [p.strip() for p in str(text).split(":")]
    log = log_allowed and parts[-1].lower() == "log"
    body = parts[:-1] if log else parts
    forms = "START:STOP:STEP" + ("" if step_required else " or LO:HI") + (
        " (or LO:HI:RATIO:log" + ("" if step_required else ", LO:HI:log") + ")" if log_allowed else "")
    if len(body) not in ((3,) if step_required else (2, 3)):
        raise ValueError(f"{option} = {text!r} must be {forms}")
    start = _field(option, text, "LO" if log else "START", body[0], unit, low, high)
    stop = _field(option, text, "HI" if log else "STOP", body[1], unit, low, high)
    if stop < start:
        raise ValueError(f"{option} = {text!r} is reversed: it needs {'LO <= HI' if log else 'START <= STOP'}")
    if log and start <= 0:
        raise ValueError(f"{option} = {text!r}: a log range needs LO > 0, not {show(start)}")
    if len(body) == 2:
        return Range(start, stop, None, log)
    x = _field(option, text, "RATIO" if log else "STEP", body[2], "" if log else unit, 1.0 if log else 0.0,
               math.inf, low_inclusive=False)
    return grid_range(f"{option} = {text!r}", start, stop, x, log, limit=limit, unit=unit, what=what,
                      limit_name=limit_name, stop_text=body[1], step_text=body[2],
                      spell=lambda t, n: ":".join([body[0], body[1], t] + (["log"] if log else [])))


def parse_values(option: str, text: str, unit: str = "", *, low: float = -math.inf, high: float = math.inf,
                 limit: int, what: str = "values", low_inclusive: bool = True, limit_name: str = "") -> np.ndarray:
    """One number, a list ``a,b,c`` or a range ``START:STOP:STEP`` (:func:`parse_range`), as a
    float array, every value finite and in [low, high] [``unit``] (``low_inclusive`` False:
    (low, high]), at most ``limit`` of them, none given twice. ValueError naming ``option``."""
    text = str(text)
    if ":" in text:
        r = parse_range(option, text, unit, low=low, high=high, limit=limit, what=what, limit_name=limit_name)
        v = r.values()
        if not low_inclusive and v[0] <= low:
            u = f" {unit}" if unit else ""
            raise ValueError(f"{option} = {text!r}: START = {v[0]:g}{u} must be > {low:g}{u}")
        return v
    parts = text.split(",")
    if len(parts) > limit:
        lim = f" ({limit_name})" if limit_name else ""
        raise ValueError(f"{option} = {text[:40]!r}… gives {len(parts)} {what}, more than the limit of {limit}{lim}")
    values = [_field(option, text, "value", p, unit, low, high, low_inclusive) for p in parts]
    return _distinct(option, values, unit)


def _distinct(option: str, values, unit: str) -> np.ndarray:
    seen = set()
    for v in values:
        if v in seen:
            raise ValueError(f"{option}: {show(v)}{' ' + unit if unit else ''} is given twice")
        seen.add(v)
    return np.array(values, dtype=float)


def parse_value_list(option: str, texts, unit: str = "", **kw) -> np.ndarray:
    """Several arguments of one option (``nargs="+"``), each a value, a list or a range
    (:func:`parse_values`, same keywords), joined; none given twice, at most ``limit``."""
    arrays = [parse_values(option, t, unit, **kw) for t in texts]
    values = np.concatenate(arrays) if arrays else np.array([])
    if values.size > kw["limit"]:
        raise ValueError(f"{option} gives {values.size} {kw.get('what', 'values')}, more than the limit of "
                         f"{kw['limit']}")
    return _distinct(option, values.tolist(), unit)


def parse_interval(option: str, text: str, unit: str = "", *, low: float = -math.inf, high: float = math.inf,
                   low_inclusive: bool = True, ordered: bool = True) -> tuple[float, float]:
    """``LO:HI``, both finite and in [low, high] [``unit``] (low exclusive if asked), LO < HI
    unless not ``ordered`` (the caller checks it); ValueError naming ``option``."""
    parts = str(text).split(":")
    if len(parts) != 2:
        raise ValueError(f"{option} = {text!r} must be LO:HI{' [' + unit + ']' if unit else ''}")
    lo = _field(option, text, "LO", parts[0], unit, low, high, low_inclusive)
    hi = _field(option, text, "HI", parts[1], unit, low, high, low_inclusive)
    if ordered and not lo < hi:
        raise ValueError(f"{option} = {text!r} must have LO < HI")
    return lo, hi


def add_vehicle_arguments(parser: argparse.ArgumentParser) -> None:
    """--vehicle, --variant, --kz, --K, --bar-length, --modal-values, --jc."""
    g = parser.add_argument_group("vehicle")
    g.add_argument("--vehicle", default=None, metavar="FILE",
                   help="vehicle file (docs/vehicle_file.md; default vehicles/paper.toml, the paper's)")
    g.add_argument("--variant", choices=[v.value for v in Variant], default=None,
                   help="none: without ABBs; spring: ABBs-spring model; abb: new ABB model "
                        "(default: the file's, abb for the paper's vehicle)")
    g.add_argument("--kz", type=float, default=None, metavar="N_PER_M",
                   help="fastening vertical stiffness [N/m] (default: the file's, 1e9)")
    g.add_argument("--K", type=_ratio, default=None, metavar="RATIO",
                   help="fastening longitudinal stiffness ratio kx/k, > 0 or 'inf' (default: the file's, inf)")
    g.add_argument("--bar-length", type=float, default=None, metavar="M",
                   help="bar length [m], supports symmetric about the body centre (default: the file's, 5.28)")
    g.add_argument("--modal-values", choices=["table", "integrated"], default=None,
                   help="first-mode modal mass/stiffness from the tables or integrated from the "
                        "mode shapes (default: the file's — table for the paper's vehicle —, "
                        "integrated when --bar-length is given)")
    g.add_argument("--jc", choices=["table", "uniform"], default=None,
                   help="body pitch inertia: as given, or mc lc²/12 (default table)")


def add_track_argument(parser: argparse.ArgumentParser) -> None:
    """--track NAME|FILE."""
    parser.add_argument("--track", default="ore-b176-low", metavar="NAME|FILE",
                        help=f"track spectrum: {', '.join(SPECTRA)}, or a CSV file of wavenumber [rad/m], "
                             "one-sided PSD [m²/(rad/m)] (default ore-b176-low)")


def track_from_args(args: argparse.Namespace) -> TrackSpectrum:
    """The track spectrum of --track; ValueError naming it (a file is read and checked here)."""
    return track_spectrum(args.track)


def base_vehicle(path=None) -> Vehicle:
    """The vehicle of a file, or the paper's (vehicles/paper.toml) for None."""
    return paper_vehicle() if path is None else load_vehicle(path)[0]


def vehicle_from_args(args: argparse.Namespace) -> Vehicle:
    """The Vehicle the options describe; raises ValueError naming a bad parameter."""
    base = base_vehicle(args.vehicle)
    modal_values = args.modal_values or ("integrated" if args.bar_length is not None else base.modal_values)
    v = replace(base, variant=Variant(args.variant or base.variant.value), modal_values=modal_values,
                jc=args.jc or base.jc)
    if args.kz is not None or args.K is not None:
        v = v.with_fastening(kz=args.kz, K=args.K)
    if args.bar_length is not None:
        v = v.with_bar_length(args.bar_length)
    return v


def print_modes(modes: Modes, as_json: bool, damped: bool, file=None) -> None:
    """A mode table (frequency [Hz], damping ratio, label) or ``{"modes": [...]}`` JSON."""
    file = sys.stdout if file is None else file
    if as_json:
        json.dump({"modes": modes.as_records()}, file, indent=1)
        file.write("\n")
        return
    file.write(f"{'#':>3}  {'frequency [Hz]':>14}  {'damping ratio':>13}  label\n")
    for i, r in enumerate(modes.as_records(), 1):
        z = f"{r['damping_ratio']:13.4f}" if damped else f"{'—':>13}"
        file.write(f"{i:3d}  {r['frequency_hz']:14.4f}  {z}  {r['label']}\n")
    if modes.overdamped:
        file.write(f"({modes.overdamped} overdamped real eigenvalue pairs, without a frequency, left out)\n")


class _AfterInterrupt:
    """sys.unraisablehook while a command runs: the previous hook's, until Ctrl-C; after it, the
    finalisers of objects the interrupt left half-built (a Dask Future stopped inside its
    constructor fails in ``__del__`` when the traceback that holds it goes) are not reported."""

    def __init__(self, previous):
        self.previous, self.interrupted = previous, False

    def __call__(self, unraisable) -> None:
        if not self.interrupted:
            self.previous(unraisable)


def run(main, argv=None) -> int:
    """Run ``main(argv)``: a ValueError becomes a one-line message and exit code 2, Ctrl-C one
    line and 130 (and nothing more: see :class:`_AfterInterrupt`), a closed output pipe
    (``| head``) a quiet exit."""
    import gc

    hook = _AfterInterrupt(sys.unraisablehook)
    sys.unraisablehook = hook
    try:
        return _run(main, argv, hook)
    finally:
        if hook.interrupted:
            # the half-built objects in reference cycles too, while the hook is quiet; it stays
            # quiet: some are held by a library's thread until the interpreter exits (a sweep
            # interrupted while computing printed Future.__del__'s AttributeError at exit)
            gc.collect()
        else:
            sys.unraisablehook = hook.previous


def _run(main, argv, hook: _AfterInterrupt) -> int:
    try:
        return main(argv) or 0
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        hook.interrupted = True
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader has gone: send the rest of the output nowhere, so that the interpreter's
        # final flush does not fail again
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141


def check_output_file(option: str, path: str) -> None:
    """ValueError naming ``option`` unless ``path`` can be written as a new or replaced file."""
    if not path:
        raise ValueError(f"{option} must name a file, not an empty string")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"{option} {path!r}: folder {folder!r} does not exist")
    if os.path.isdir(path):
        raise ValueError(f"{option} {path!r} is a folder, not a file")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{option} {path!r}: folder {folder!r} is not writable")
