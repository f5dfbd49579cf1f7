"""What a sweep is: parameters, their values or ranges, the sampling, and the points.

A parameter is named ``bar_length`` [m], ``bar_diameter`` [m], ``kz`` [N/m], ``K`` [-] (may be
inf) or ``section.key``, any numeric key of the vehicle file (docs/vehicle_file.md), e.g.
``body.bending_stiffness`` or ``bars.tabulated_first_mode.modal_mass``. Values: a grid
``LO:HI:STEP`` (HI on the grid) or ``LO:HI:RATIO:log``, a continuous range ``LO:HI[:log]`` (a
quasi-random sample's) or a list ``a,b,c`` (:func:`parse_param`, the syntax of every CLI:
carriage.cli.parse_range), a TOML spec file (:func:`load_spec`) or a CSV of points
(:func:`load_points_csv`). :class:`VehicleBuilder` makes the vehicles of points from one
vehicle file, parsed once (:func:`build_vehicle`, :func:`check_points`); :func:`point_key`
names a point's result; :func:`code_version` the models' source.
Everything here raises ValueError naming the parameter as the user wrote it, the value and what
is allowed.
"""

from __future__ import annotations

import csv
import difflib
import hashlib
import io
import itertools
import json
import math
import numbers
import sys
import tomllib
from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path

import numpy as np

from carriage.cli import grid_range, parse_range
from carriage.validate import parse_float, read_text, show
from carriage.vehicle_file import PAPER_FILE, SCHEMA, vehicle_from_data

SPECIAL = {"bar_length": "m", "bar_diameter": "m", "kz": "N/m", "K": "-"}
"""The parameters that are not keys of the vehicle file, with their units."""
SAMPLES = ("grid", "sobol", "halton", "lhs")
MAX_POINTS = 1_000_000
"""A sweep of more points is refused (a typo in N, not a design study)."""
CHECK_PROGRESS_POINTS = 20_000
"""check_points shows a progress bar (tqdm, stderr) from this many points (~1 s of checks)."""
_NUMERIC_KINDS = ("positive", "non-negative", "ratio", "ratio-inf")
_TABLE_KEYS = ("lo", "hi", "n", "step", "log", "values")


def file_parameters() -> dict[str, str]:
    """``section.key`` -> unit for every numeric key of the vehicle-file schema."""
    return {f"{sec}.{key}": k.unit for sec, keys in SCHEMA.items() if sec
            for key, k in keys.items() if k.kind in _NUMERIC_KINDS}


def parameter_names() -> dict[str, str]:
    """Every parameter name a sweep accepts -> its unit."""
    return {**SPECIAL, **file_parameters()}


def infinite_allowed(name: str) -> bool:
    """Whether parameter ``name`` may be inf: K, and the vehicle-file keys that take "inf"."""
    if name == "K":
        return True
    sec, _, key = name.rpartition(".")
    return sec in SCHEMA and key in SCHEMA[sec] and SCHEMA[sec][key].kind == "ratio-inf"


def check_name(name: str, where: str = "parameter") -> str:
    """``name`` if it is a parameter; ValueError suggesting the nearest one otherwise."""
    names = parameter_names()
    if name in names:
        return name
    near = difflib.get_close_matches(name, list(names), n=1, cutoff=0.5)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    raise ValueError(f"{where} {name!r} is not a sweep parameter{hint}; parameters: "
                     f"{', '.join(SPECIAL)} or a numeric key of the vehicle file as section.key "
                     "(e.g. body.bending_stiffness; docs/vehicle_file.md)")


def _float(name: str, value, what: str = "value", where: str | None = None) -> float:
    """A value of parameter ``name`` as given (a number, or text as carriage.validate.parse_float
    reads it); inf only where :func:`infinite_allowed`. ``where`` starts the messages (default
    "parameter NAME")."""
    where = f"parameter {name}" if where is None else where
    if isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
        try:
            v = float(value)
        except OverflowError:  # a TOML integer of hundreds of digits
            raise ValueError(f"{where}: {what} {show(value)} is beyond the largest float "
                             f"({np.finfo(float).max:.3g})") from None
    elif isinstance(value, str):
        try:
            v = parse_float(value)
        except ValueError as e:
            raise ValueError(f"{where}: {what} {value!r} {e}") from None
    else:
        raise ValueError(f"{where}: {what} {show(value)} must be a number")
    if math.isnan(v) or (math.isinf(v) and not (infinite_allowed(name) and v > 0)):
        raise ValueError(f"{where}: {what} {repr(value) if isinstance(value, str) else show(value)} is not allowed: "
                         f"{name} must be finite (only K and fastening.longitudinal_ratio may be inf)")
    return v


@dataclass(frozen=True)
class Param:
    """One parameter: an explicit list of ``values``, or a range [lo, hi] with ``n`` grid values
    (both ends included; n None: a continuous range, for a quasi-random sample), evenly or
    geometrically (``log``) spaced. :func:`parse_param` and :func:`load_spec` make it from a
    step (``LO:HI:STEP``), which must put HI on the grid."""

    name: str
    values: tuple[float, ...] | None = None
    lo: float | None = None
    hi: float | None = None
    n: int | None = None
    log: bool = False

    def __post_init__(self):
        check_name(self.name)
        if self.values is not None:
            if len(self.values) == 0:
                raise ValueError(f"parameter {self.name}: the list of values is empty")
            if len(self.values) > MAX_POINTS:
                raise ValueError(f"parameter {self.name}: {len(self.values)} values exceed the limit of {MAX_POINTS}")
            object.__setattr__(self, "values", tuple(_float(self.name, v) for v in self.values))
            return
        lo, hi = _float(self.name, self.lo, "LO"), _float(self.name, self.hi, "HI")
        if math.isinf(lo) or math.isinf(hi):
            raise ValueError(f"parameter {self.name}: a range {lo:g}:{hi:g} must be finite (give inf in a list)")
        if not lo < hi:
            raise ValueError(f"parameter {self.name}: range LO:HI = {lo:g}:{hi:g} is "
                             f"{'empty' if lo == hi else 'reversed'}: it needs LO < HI (one value: give a list)")
        if not isinstance(self.log, bool):
            raise ValueError(f"parameter {self.name}: log = {show(self.log)} must be true or false")
        if self.log and lo <= 0:
            raise ValueError(f"parameter {self.name}: a log range needs LO > 0, not {lo:g}")
        if self.n is not None and (isinstance(self.n, bool) or not isinstance(self.n, numbers.Integral)
                                   or self.n < 2):
            raise ValueError(f"parameter {self.name}: n = {show(self.n)} grid values must be an integer >= 2")
        if self.n is not None and self.n > MAX_POINTS:
            raise ValueError(f"parameter {self.name}: n = {show(self.n)} exceeds the limit of {MAX_POINTS} points")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)
        object.__setattr__(self, "n", None if self.n is None else int(self.n))

    def grid(self) -> np.ndarray:
        """The grid values (a list's values, or n values from LO to HI, both included)."""
        if self.values is not None:
            return np.array(self.values)
        if self.n is None:
            raise ValueError(f"parameter {self.name}: a grid needs a step, {self.lo:g}:{self.hi:g}:STEP "
                             "(or a quasi-random --sample)")
        return (np.geomspace if self.log else np.linspace)(self.lo, self.hi, self.n)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Values for samples u in [0, 1): uniform or log-uniform in a range, a list's entries
        chosen with equal probability."""
        if self.values is not None:
            idx = np.minimum((u * len(self.values)).astype(int), len(self.values) - 1)
            return np.array(self.values)[idx]
        if self.log:
            return np.exp(np.log(self.lo) + u * (np.log(self.hi) - np.log(self.lo)))
        return self.lo + u * (self.hi - self.lo)

    def describe(self) -> dict:
        """JSON-able description (inf written as "inf"); a grid by its count n, however given."""
        if self.values is not None:
            return {"values": [_json_float(v) for v in self.values]}
        return {"lo": self.lo, "hi": self.hi, "n": self.n, "log": self.log}


def _json_float(v: float):
    return "inf" if math.isinf(v) else v


def parse_param(text: str, option: str = "--param") -> Param:
    """``NAME=LO:HI:STEP``, ``NAME=LO:HI:RATIO:log``, ``NAME=LO:HI[:log]`` (continuous) or
    ``NAME=v1,v2,...`` (a single value is a one-entry list); ``option`` names it in messages."""
    if "=" not in text:
        raise ValueError(f"{option} {text!r} must be NAME=LO:HI:STEP, NAME=LO:HI[:RATIO]:log, NAME=LO:HI "
                         "or NAME=v1,v2,...")
    name, _, value = (s.strip() for s in text.partition("="))
    check_name(name, option)
    if not value:
        raise ValueError(f"{option} {text!r}: no values after '='")
    if ":" not in value:
        return Param(name, values=tuple(v for v in value.split(",")))
    unit = parameter_names()[name]
    r = parse_range(f"{option} {name}", value, "" if unit in ("-", "") else unit, limit=MAX_POINTS,
                    step_required=False, log_allowed=True, limit_name="the sweep's limit")
    return Param(name, lo=r.start, hi=r.stop, n=r.count, log=r.log)


def _table_number(name: str, key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"parameter {name}: {key} = {show(value)} must be a number")
    return _float(name, value, key)


def _param_from_table(name: str, value: dict) -> Param:
    """{lo, hi[, n | step][, log]} or {values}: every key type-checked (module docstring)."""
    unknown = set(value) - set(_TABLE_KEYS)
    if unknown:
        raise ValueError(f"parameter {name}: unknown keys {sorted(unknown)} (lo, hi, n or step, log; or values)")
    if "values" in value:
        if set(value) != {"values"}:
            raise ValueError(f"parameter {name}: values is a list on its own, not with "
                             f"{', '.join(sorted(set(value) - {'values'}))}")
        if not isinstance(value["values"], list):
            raise ValueError(f"parameter {name}: values = {show(value['values'])} must be a list, e.g. [1, 2, 3]")
        return Param(name, values=tuple(value["values"]))
    if "lo" not in value or "hi" not in value:
        raise ValueError(f"parameter {name}: a range needs lo and hi")
    log = value.get("log", False)
    if not isinstance(log, bool):
        raise ValueError(f"parameter {name}: log = {show(log)} must be true or false (a TOML boolean, unquoted)")
    lo, hi = _table_number(name, "lo", value["lo"]), _table_number(name, "hi", value["hi"])
    if "n" in value and "step" in value:
        raise ValueError(f"parameter {name}: give n (the number of grid values) or step, not both")
    n = value.get("n")
    if n is not None and (isinstance(n, bool) or not isinstance(n, int)):
        raise ValueError(f"parameter {name}: n = {show(n)} must be an integer >= 2 (the number of grid values)")
    if "step" in value:
        step = _table_number(name, "step", value["step"])
        Param(name, lo=lo, hi=hi, log=log)  # the range's own checks first
        if not (step > 1 if log else step > 0):
            raise ValueError(f"parameter {name}: step = {show(step)} must be {'a ratio > 1' if log else '> 0'}")
        n = grid_range(f"parameter {name}", lo, hi, step, log, limit=MAX_POINTS,
                       limit_name="the sweep's limit", spell=lambda t, count: f"step = {t} (or n = {count})").count
    return Param(name, lo=lo, hi=hi, n=n, log=log)


def _param_from_toml(name: str, value) -> Param:
    check_name(name, "spec parameter")
    if isinstance(value, str):
        return parse_param(f"{name}={value}", option="parameter")
    if isinstance(value, list):
        return Param(name, values=tuple(value))
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return Param(name, values=(value,))
    if isinstance(value, dict):
        return _param_from_table(name, value)
    raise ValueError(f"spec parameter {name} = {show(value)} must be a list, a range table or 'LO:HI:STEP'")


@dataclass(frozen=True)
class Spec:
    """A sweep: parameters and sampling (grid, or a quasi-random sample of ``n`` points with ``seed``),
    or explicit ``points`` (a CSV; ``notes``: what reading it said, e.g. duplicates taken once)."""

    params: tuple[Param, ...] = ()
    sample: str = "grid"
    n: int | None = None
    seed: int = 0
    points_csv: tuple[dict, ...] | None = field(default=None, compare=True)
    notes: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self):
        if self.sample not in SAMPLES:
            raise ValueError(f"--sample = {show(self.sample)} must be one of {', '.join(SAMPLES)}")
        if self.points_csv is not None:
            if not self.points_csv:
                raise ValueError("--points: the CSV has no rows")
            return
        if not self.params:
            raise ValueError("a sweep needs at least one parameter (--param, --spec or --points)")
        names = [p.name for p in self.params]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"parameter {dup[0]!r} is given more than once")
        if self.sample == "grid":
            if self.n is not None:
                raise ValueError("--n applies to a quasi-random --sample (sobol, halton, lhs), not to the grid")
            for p in self.params:
                p.grid()  # every range has its step
            total = math.prod(p.n if p.values is None else len(p.values) for p in self.params)
            if total > MAX_POINTS:
                raise ValueError(f"the grid has {total} points, more than the limit of {MAX_POINTS}")
        else:
            if self.n is None or isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 1:
                raise ValueError(f"--n = {show(self.n)}: a {self.sample} sample needs a number of points >= 1")
            if self.n > MAX_POINTS:
                raise ValueError(f"--n = {show(self.n)} exceeds the limit of {MAX_POINTS} points")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or not 0 <= self.seed < 2**32:
            raise ValueError(f"--seed = {show(self.seed)} must be an integer in [0, 2^32)")

    @property
    def names(self) -> tuple[str, ...]:
        if self.points_csv is not None:
            return tuple(self.points_csv[0])
        return tuple(p.name for p in self.params)

    def points(self) -> list[dict]:
        """Each point a dict name -> value, in a fixed order; identical points once."""
        if self.points_csv is not None:
            pts = [dict(p) for p in self.points_csv]
        elif self.sample == "grid":
            grids = [p.grid() for p in self.params]
            pts = [{p.name: float(v) for p, v in zip(self.params, combo)} for combo in itertools.product(*grids)]
        else:
            from scipy.stats import qmc

            d = len(self.params)
            if self.sample == "sobol":
                eng = qmc.Sobol(d, scramble=True, seed=self.seed)
            elif self.sample == "halton":
                eng = qmc.Halton(d, scramble=True, seed=self.seed)
            else:
                eng = qmc.LatinHypercube(d, seed=self.seed)
            import warnings

            with warnings.catch_warnings():  # Sobol's balance warning for n not a power of 2
                warnings.simplefilter("ignore", UserWarning)
                u = eng.random(self.n)
            cols = [p.from_unit(u[:, j]) for j, p in enumerate(self.params)]
            pts = [{p.name: float(c[i]) for p, c in zip(self.params, cols)} for i in range(self.n)]
        seen, out = set(), []
        for p in pts:
            t = tuple(sorted(p.items()))
            if t not in seen:
                seen.add(t)
                out.append(p)
        return out

    def describe(self) -> dict:
        """JSON-able description (stored in sweep.json and compared on a rerun)."""
        if self.points_csv is not None:
            return {"points_csv_sha256": hashlib.sha256(_canonical(list(self.points_csv)).encode()).hexdigest()}
        d = {"sample": self.sample, "parameters": {p.name: p.describe() for p in self.params}}
        if self.sample != "grid":
            d.update(n=self.n, seed=self.seed)
        return d


def load_spec(path, *, sample: str | None = None, n: int | None = None, seed: int | None = None) -> Spec:
    """A TOML spec: optional ``sample`` (text), ``n``, ``seed`` (integers) and a ``[parameters]``
    table whose entries are a list of values, a string 'LO:HI:STEP' (the --param syntax) or a
    table {lo, hi, n or step, log} (docs/sweep.md); every key type-checked. ``sample``, ``n``,
    ``seed`` given here (the command line's) replace the file's."""
    path = Path(path)
    try:
        data = tomllib.loads(read_text(path, f"--spec {str(path)!r}"))
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"--spec {path}: not valid TOML: {e}") from None
    unknown = set(data) - {"sample", "n", "seed", "parameters"}
    if unknown:
        raise ValueError(f"--spec {path}: unknown keys {sorted(unknown)} (sample, n, seed, [parameters])")
    if "sample" in data and data["sample"] not in SAMPLES:
        raise ValueError(f"--spec {path}: sample = {show(data['sample'])} must be one of {', '.join(SAMPLES)}")
    for key, lo, hi in (("n", 1, MAX_POINTS), ("seed", 0, 2**32 - 1)):
        v = data.get(key)
        if v is not None and (isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi):
            raise ValueError(f"--spec {path}: {key} = {show(v)} must be an integer in [{lo}, {hi}]")
    table = data.get("parameters")
    if not isinstance(table, dict) or not table:
        raise ValueError(f"--spec {path}: needs a [parameters] table with at least one parameter")
    try:
        params = tuple(_param_from_toml(k, v) for k, v in table.items())
        return Spec(params, sample=sample or data.get("sample", "grid"), n=data.get("n") if n is None else n,
                    seed=data.get("seed", 0) if seed is None else seed)
    except ValueError as e:
        raise ValueError(f"--spec {path}: {e}") from None


def _csv_rows(text: str):
    """(line number, cells) of the CSV's rows that are not blank or comments (#)."""
    reader = csv.reader(io.StringIO(text.lstrip("\ufeff")))
    for cells in reader:
        if cells and any(c.strip() for c in cells) and not cells[0].lstrip().startswith("#"):
            yield reader.line_num, [c.strip() for c in cells]


def _header(where: str, line: int, cells: list[str]) -> list[str]:
    """The header row: parameter names; a row of numbers (or a mistyped one) is not a header."""
    for j, c in enumerate(cells, 1):
        try:
            parse_float(c)
        except ValueError:
            continue
        raise ValueError(f"{where}: line {line} is not a header (column {j} is the number {c!r}): the first row "
                         "names the parameters, e.g. bar_length,K")
    for c in cells:
        check_name(c, f"{where}: column")
    if len(set(cells)) != len(cells):
        raise ValueError(f"{where}: a column is named twice in {cells}")
    return cells


def load_points_csv(path) -> Spec:
    """Points from a CSV (UTF-8, a byte-order mark dropped; UTF-16 with its mark; carriage.validate.
    read_text): a header naming parameters, then one row a point, numbers as
    carriage.validate.parse_float reads them ('−' a minus sign; inf only where the parameter may
    be inf); lines starting with # skipped. A point given twice is taken once (said in ``notes``);
    constant columns and a single point are fine."""
    path = Path(path)
    where = f"--points {str(path)!r}"
    rows = _csv_rows(read_text(path, where))
    first = next(rows, None)
    if first is None:
        raise ValueError(f"{where}: empty (a header naming the parameters, then one row per point)")
    header = _header(where, *first)
    seen: dict[tuple, int] = {}
    pts, dups = [], []
    for i, r in rows:
        if len(r) != len(header):
            raise ValueError(f"{where}: line {i} has {len(r)} cells, the header {len(header)}")
        if len(seen) >= MAX_POINTS:
            raise ValueError(f"{where}: more than {MAX_POINTS} points (the sweep's limit)")
        p = {}
        for h, c in zip(header, r):
            p[h] = _float(h, c, "value", f"{where}: line {i}, column {h}")
        key = tuple(p.values())
        if key in seen:
            dups.append(f"line {i} (= line {seen[key]})")
            continue
        seen[key] = i
        pts.append(p)
    if not pts:
        raise ValueError(f"{where}: no rows after the header")
    notes = ()
    if dups:
        shown = ", ".join(dups[:5]) + (f" and {len(dups) - 5} more" if len(dups) > 5 else "")
        notes = (f"{where}: {len(dups)} point{'s' if len(dups) > 1 else ''} given twice, taken once: {shown}",)
    return Spec(points_csv=tuple(pts), notes=notes)


# --- vehicles of points --------------------------------------------------------------------------
class VehicleBuilder:
    """The vehicles of a sweep's points from one vehicle file, its TOML parsed once.

    A point's vehicle is the file's with its ``section.key`` values written into a copy of the parsed
    file (only the tables edited are copied; nested tables such as [bars.tabulated_first_mode]
    as such), which is loaded through vehicle_from_data (every check of the file applies;
    [modelling] modal_values is set to "integrated", so the tabulated first modes only give the
    damping), with integrated modal values when the bars are resized; then, in this order,
    bar_length (:meth:`Vehicle.with_bar_length`), bar_diameter (:meth:`Vehicle.with_bar_diameter`),
    kz, K. Without file keys the file's own vehicle, built once, is the start. Each model applies
    its own modelling choices (validation.registry: like-for-like for all but "paper")."""

    def __init__(self, vehicle_text: str, source: str = "vehicle file"):
        try:
            self._data = tomllib.loads(vehicle_text)
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"{source}: not valid TOML: {e}") from None
        self.source = source
        self._plain = None

    def _edited(self, edits: dict) -> dict:
        """The parsed file with the edits written in; the parsed file itself is never changed."""
        data, copied = dict(self._data), set()

        def table(path: tuple[str, ...], name: str) -> dict:
            d = data
            for i, part in enumerate(path):
                cur = d.get(part, {})
                if not isinstance(cur, dict):
                    raise ValueError(f"{name}: [{'.'.join(path[:i + 1])}] of the vehicle file is not a table")
                if path[:i + 1] not in copied:
                    cur = d[part] = dict(cur)
                    copied.add(path[:i + 1])
                d = cur
            return d

        for name, value in edits.items():
            sec, _, key = name.rpartition(".")
            t = table(tuple(sec.split(".")), name)
            t[key] = value
            if sec == "bars" and key == "length":
                t.pop("front_support", None)
                t.pop("rear_support", None)
        table(("modelling",), "modal_values")["modal_values"] = "integrated"
        return data

    def vehicle(self, params: dict):
        """The vehicle of one point (class docstring); ValueError naming what is refused."""
        edits = {k: v for k, v in params.items() if k not in SPECIAL}
        if edits:
            v = vehicle_from_data(self._edited(edits), self.source)[0]
        else:
            if self._plain is None:
                self._plain = vehicle_from_data(self._data, self.source)[0]
            v = self._plain
        if "bar_length" in params or "bar_diameter" in params:  # the tabulated bar values no longer hold
            v = replace(v, modal_values="integrated")
        if "bar_length" in params:
            v = v.with_bar_length(params["bar_length"])
        if "bar_diameter" in params:
            v = v.with_bar_diameter(params["bar_diameter"])
        if "kz" in params or "K" in params:
            if v.bars is None:
                raise ValueError("kz, K: this vehicle has no bars to fasten")
            v = v.with_fastening(kz=params.get("kz"), K=params.get("K"))
        return v


def build_vehicle(vehicle_text: str, params: dict, source: str = "vehicle file"):
    """The vehicle of one point (:class:`VehicleBuilder`: the file parsed for this point, 3 ms,
    against the point's own ~0.1–1 s; a sweep's check of many points keeps one builder)."""
    return VehicleBuilder(vehicle_text, source).vehicle(params)


def check_points(points: list[dict], vehicle_text: str, source: str = "vehicle file", progress: bool = True) -> None:
    """Build the vehicle of every point (the file parsed once); ValueError naming the first point
    that is refused. From :data:`CHECK_PROGRESS_POINTS` points a progress bar (tqdm, stderr)."""
    from tqdm import tqdm

    builder = VehicleBuilder(vehicle_text, source)
    bar = tqdm(points, desc="checking points", unit="point", file=sys.stderr, dynamic_ncols=True,
               disable=not progress or len(points) < CHECK_PROGRESS_POINTS)
    with bar:
        for i, p in enumerate(bar, 1):
            try:
                builder.vehicle(p)
            except ValueError as e:
                raise ValueError(f"point {i} ({format_point(p)}): {e}") from None


def format_point(p: dict) -> str:
    return ", ".join(f"{k} = {v:g}" for k, v in p.items())


def default_vehicle_text() -> str:
    return PAPER_FILE.read_text(encoding="utf-8")


def vehicle_source(path) -> tuple[str, str]:
    """(text, source name) of ``--vehicle path`` (None: the paper's file); ValueError naming the
    option for a file that cannot be read (carriage.validate.read_text)."""
    if path is None:
        return default_vehicle_text(), "vehicles/paper.toml"
    return read_text(path, f"--vehicle {path!r}"), str(path)


# --- keys -------------------------------------------------------------------------------------------
def _canonical(obj) -> str:
    def enc(x):
        if isinstance(x, float):
            return repr(x)  # exact, and inf as 'inf'
        if isinstance(x, dict):
            return {str(k): enc(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [enc(v) for v in x]
        return x

    return json.dumps(enc(obj), sort_keys=True, separators=(",", ":"), ensure_ascii=False)


MODEL_SOURCES = ("carriage", "reduced", "models", "validation/sweep/point.py", "validation/sweep/spec.py",
                 "validation/timedomain.py", "validation/evaluation.py", "validation/registry.py")
"""What computes a point's rows (folders: their .py files), relative to the project root."""


def source_hash(root) -> str:
    """sha256 (16 hex) of the paths and contents of the :data:`MODEL_SOURCES` under ``root``."""
    root = Path(root)
    h = hashlib.sha256()
    for entry in MODEL_SOURCES:
        path = root / entry
        for f in sorted(path.rglob("*.py")) if path.is_dir() else [path]:
            h.update(str(f.relative_to(root).as_posix()).encode())
            h.update(b"\0")
            h.update(f.read_bytes())
            h.update(b"\0")
    return h.hexdigest()[:16]


@cache
def code_version() -> str:
    """:func:`source_hash` of this project, computed once per process: a change of the code that
    computes a point (the models, the point's evaluation, the time-domain run) changes every key."""
    return source_hash(Path(__file__).resolve().parents[2])



def point_key(params: dict, vehicle_text: str, track: str, models, speeds, version: str | None = None,
              grid: str = "default") -> str:
    """sha256 (16 hex) of the canonical JSON of the point's parameters, the vehicle file's text, the
    track (name or CSV text), the models and speeds [km/h], the code version and the ride grid."""
    doc = {"params": {k: float(v) for k, v in params.items()}, "vehicle": vehicle_text, "track": track,
           "models": list(models), "speeds": [float(s) for s in speeds],
           "code": code_version() if version is None else version, "grid": grid}
    return hashlib.sha256(_canonical(doc).encode("utf-8")).hexdigest()[:16]


__all__ = ["Param", "Spec", "SPECIAL", "SAMPLES", "parse_param", "load_spec", "load_points_csv", "build_vehicle",
           "check_points", "point_key", "code_version", "source_hash", "MODEL_SOURCES", "parameter_names", "check_name",
           "VehicleBuilder"]
