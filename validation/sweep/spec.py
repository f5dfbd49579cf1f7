"""What a sweep is: parameters, their values or ranges, the sampling, and the points.

A parameter is named ``bar_length`` [m], ``bar_diameter`` [m], ``kz`` [N/m], ``K`` [-] (may be
inf) or ``section.key``, any numeric key of the vehicle file (docs/vehicle_file.md), e.g.
``body.bending_stiffness``. Values: a range ``LO:HI[:N][:log]`` or a list ``a,b,c``
(:func:`parse_param`), a TOML spec file (:func:`load_spec`) or a CSV of points
(:func:`load_points_csv`). :func:`build_vehicle` makes the vehicle of one point;
:func:`point_key` names a point's result; :data:`CODE_VERSION` the models' source.
Everything here raises ValueError naming the parameter, the value and what is allowed.
"""

from __future__ import annotations

import csv
import difflib
import hashlib
import io
import itertools
import json
import math
import tomllib
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from carriage.vehicle_file import PAPER_FILE, SCHEMA, vehicle_from_data

SPECIAL = {"bar_length": "m", "bar_diameter": "m", "kz": "N/m", "K": "-"}
"""The parameters that are not keys of the vehicle file, with their units."""
SAMPLES = ("grid", "sobol", "halton", "lhs")
MAX_POINTS = 1_000_000
"""A sweep of more points is refused (a typo in N, not a design study)."""
_NUMERIC_KINDS = ("positive", "non-negative", "ratio", "ratio-inf")


def file_parameters() -> dict[str, str]:
    """``section.key`` -> unit for every numeric key of the vehicle-file schema."""
    return {f"{sec}.{key}": k.unit for sec, keys in SCHEMA.items() if sec
            for key, k in keys.items() if k.kind in _NUMERIC_KINDS}


def parameter_names() -> dict[str, str]:
    """Every parameter name a sweep accepts -> its unit."""
    return {**SPECIAL, **file_parameters()}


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


def _float(name: str, text, what: str = "value") -> float:
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        v = float(text)
    else:
        t = str(text).strip().lower()
        if t in ("inf", "infinity", "∞"):
            v = math.inf
        else:
            try:
                v = float(t)
            except ValueError:
                raise ValueError(f"parameter {name}: {what} {text!r} is not a number") from None
    if math.isnan(v) or (math.isinf(v) and not (name == "K" and v > 0)):
        raise ValueError(f"parameter {name}: {what} {text!r} must be finite (only K may be inf)")
    return v


@dataclass(frozen=True)
class Param:
    """One parameter: an explicit list of ``values``, or a range [lo, hi] with ``n`` grid values
    (n None: only for random sampling), uniform or log-uniform (``log``)."""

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
            object.__setattr__(self, "values", tuple(_float(self.name, v) for v in self.values))
            return
        lo, hi = _float(self.name, self.lo, "LO"), _float(self.name, self.hi, "HI")
        if math.isinf(lo) or math.isinf(hi):
            raise ValueError(f"parameter {self.name}: a range {lo:g}:{hi:g} must be finite (give inf in a list)")
        if not lo < hi:
            raise ValueError(f"parameter {self.name}: range LO:HI = {lo:g}:{hi:g} is "
                             f"{'empty' if lo == hi else 'reversed'}: it needs LO < HI (one value: give a list)")
        if self.log and lo <= 0:
            raise ValueError(f"parameter {self.name}: a log range needs LO > 0, not {lo:g}")
        if self.n is not None and (isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 2):
            raise ValueError(f"parameter {self.name}: N = {self.n!r} grid values must be an integer >= 2")
        if self.n is not None and self.n > MAX_POINTS:
            raise ValueError(f"parameter {self.name}: N = {self.n} exceeds the limit of {MAX_POINTS} points")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    def grid(self) -> np.ndarray:
        """The grid values (a list's values, or N values from LO to HI, both included)."""
        if self.values is not None:
            return np.array(self.values)
        if self.n is None:
            raise ValueError(f"parameter {self.name}: a grid needs the number of values, "
                             f"{self.lo:g}:{self.hi:g}:N (or a quasi-random --sample)")
        if self.log:
            return np.geomspace(self.lo, self.hi, self.n)
        return np.linspace(self.lo, self.hi, self.n)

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
        """JSON-able description (inf written as "inf")."""
        if self.values is not None:
            return {"values": [_json_float(v) for v in self.values]}
        return {"lo": self.lo, "hi": self.hi, "n": self.n, "log": self.log}


def _json_float(v: float):
    return "inf" if math.isinf(v) else v


def parse_param(text: str) -> Param:
    """``NAME=LO:HI[:N][:log]`` or ``NAME=v1,v2,...`` (a single value is a one-entry list)."""
    if "=" not in text:
        raise ValueError(f"--param {text!r} must be NAME=LO:HI[:N][:log] or NAME=v1,v2,...")
    name, _, value = (s.strip() for s in text.partition("="))
    check_name(name, "--param")
    if not value:
        raise ValueError(f"--param {text!r}: no values after '='")
    if ":" not in value:
        return Param(name, values=tuple(v for v in value.split(",")))
    parts = [p.strip() for p in value.split(":")]
    log = parts[-1].lower() == "log"
    if log:
        parts = parts[:-1]
    if len(parts) not in (2, 3):
        raise ValueError(f"--param {text!r} must be NAME=LO:HI[:N][:log]")
    n = None
    if len(parts) == 3:
        try:
            n = int(parts[2])
        except ValueError:
            raise ValueError(f"--param {text!r}: N = {parts[2]!r} must be an integer >= 2") from None
    return Param(name, lo=parts[0], hi=parts[1], n=n, log=log)


def _param_from_toml(name: str, value) -> Param:
    check_name(name, "spec parameter")
    if isinstance(value, str):
        return parse_param(f"{name}={value}")
    if isinstance(value, list):
        return Param(name, values=tuple(value))
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return Param(name, values=(value,))
    if isinstance(value, dict):
        unknown = set(value) - {"lo", "hi", "n", "log", "values"}
        if unknown:
            raise ValueError(f"spec parameter {name}: unknown keys {sorted(unknown)} (lo, hi, n, log or values)")
        if "values" in value:
            return Param(name, values=tuple(value["values"]))
        if "lo" not in value or "hi" not in value:
            raise ValueError(f"spec parameter {name}: a range needs lo and hi")
        return Param(name, lo=value["lo"], hi=value["hi"], n=value.get("n"), log=bool(value.get("log", False)))
    raise ValueError(f"spec parameter {name} = {value!r} must be a list, a range table or 'LO:HI[:N][:log]'")


@dataclass(frozen=True)
class Spec:
    """A sweep: parameters and sampling (grid, or a quasi-random sample of ``n`` points with ``seed``),
    or explicit ``points`` (a CSV)."""

    params: tuple[Param, ...] = ()
    sample: str = "grid"
    n: int | None = None
    seed: int = 0
    points_csv: tuple[dict, ...] | None = field(default=None, compare=True)

    def __post_init__(self):
        if self.sample not in SAMPLES:
            raise ValueError(f"--sample = {self.sample!r} must be one of {', '.join(SAMPLES)}")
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
                p.grid()  # every range has its N
            total = math.prod(len(p.grid()) for p in self.params)
            if total > MAX_POINTS:
                raise ValueError(f"the grid has {total} points, more than the limit of {MAX_POINTS}")
        else:
            if self.n is None or isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 1:
                raise ValueError(f"--n = {self.n!r}: a {self.sample} sample needs a number of points >= 1")
            if self.n > MAX_POINTS:
                raise ValueError(f"--n = {self.n} exceeds the limit of {MAX_POINTS} points")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or not 0 <= self.seed < 2**32:
            raise ValueError(f"--seed = {self.seed!r} must be an integer in [0, 2^32)")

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


def load_spec(path) -> Spec:
    """A TOML spec: optional ``sample``, ``n``, ``seed`` and a ``[parameters]`` table whose entries
    are a list of values, a string 'LO:HI[:N][:log]' or a table {lo, hi, n, log}."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ValueError(f"--spec {str(path)!r} cannot be read: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"--spec {path}: not valid TOML: {e}") from None
    unknown = set(data) - {"sample", "n", "seed", "parameters"}
    if unknown:
        raise ValueError(f"--spec {path}: unknown keys {sorted(unknown)} (sample, n, seed, [parameters])")
    table = data.get("parameters")
    if not isinstance(table, dict) or not table:
        raise ValueError(f"--spec {path}: needs a [parameters] table with at least one parameter")
    try:
        params = tuple(_param_from_toml(k, v) for k, v in table.items())
    except ValueError as e:
        raise ValueError(f"--spec {path}: {e}") from None
    return Spec(params, sample=data.get("sample", "grid"), n=data.get("n"), seed=data.get("seed", 0))


def load_points_csv(path) -> Spec:
    """Points from a CSV: a header naming parameters, one row a point (numbers; 'inf' for K)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise ValueError(f"--points {str(path)!r} cannot be read: {e.strerror}") from None
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"--points {path}: empty (a header naming the parameters, then one row per point)")
    header = [h.strip() for h in rows[0]]
    for h in header:
        check_name(h, f"--points {path}: column")
    if len(set(header)) != len(header):
        raise ValueError(f"--points {path}: a column is named twice in {header}")
    pts = []
    for i, r in enumerate(rows[1:], 2):
        if len(r) != len(header):
            raise ValueError(f"--points {path}: line {i} has {len(r)} cells, the header {len(header)}")
        pts.append({h: _float(h, c, f"line {i}") for h, c in zip(header, r)})
    if not pts:
        raise ValueError(f"--points {path}: no rows after the header")
    if len(pts) > MAX_POINTS:
        raise ValueError(f"--points {path}: {len(pts)} points exceed the limit of {MAX_POINTS}")
    return Spec(points_csv=tuple(pts))


# --- vehicles of points --------------------------------------------------------------------------
def build_vehicle(vehicle_text: str, params: dict, source: str = "vehicle file"):
    """The like-for-like vehicle (integrated modal values, Jc = mc lc²/12: every model of the sweep
    uses it) of one point. ``section.key`` parameters edit the file's TOML, which is loaded again
    (every check of the file applies; [modelling] modal_values is set to "integrated", so the
    tabulated first modes only give the damping); then, in this order, bar_length
    (:meth:`Vehicle.with_bar_length`), bar_diameter (:meth:`Vehicle.with_bar_diameter`), kz, K."""
    data = tomllib.loads(vehicle_text)
    edits = {k: v for k, v in params.items() if k not in SPECIAL}
    if edits:
        for name, value in edits.items():
            sec, _, key = name.rpartition(".")
            data.setdefault(sec, {})
            if not isinstance(data[sec], dict):
                raise ValueError(f"{name}: section [{sec}] of the vehicle file is not a table")
            data[sec][key] = value
            if sec == "bars" and key == "length":
                data[sec].pop("front_support", None)
                data[sec].pop("rear_support", None)
        data.setdefault("modelling", {})["modal_values"] = "integrated"
    v = vehicle_from_data(data, source)[0].like_for_like()
    if "bar_length" in params:
        v = v.with_bar_length(params["bar_length"])
    if "bar_diameter" in params:
        v = v.with_bar_diameter(params["bar_diameter"])
    if "kz" in params or "K" in params:
        if v.bars is None:
            raise ValueError("kz, K: this vehicle has no bars to fasten")
        v = v.with_fastening(kz=params.get("kz"), K=params.get("K"))
    return v


def check_points(points: list[dict], vehicle_text: str, source: str = "vehicle file") -> None:
    """Build the vehicle of every point; ValueError naming the first point that is refused."""
    for i, p in enumerate(points, 1):
        try:
            build_vehicle(vehicle_text, p, source)
        except ValueError as e:
            raise ValueError(f"point {i} ({format_point(p)}): {e}") from None


def format_point(p: dict) -> str:
    return ", ".join(f"{k} = {v:g}" for k, v in p.items())


def default_vehicle_text() -> str:
    return PAPER_FILE.read_text(encoding="utf-8")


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
                 "validation/timedomain.py")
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


CODE_VERSION = code_version()


def point_key(params: dict, vehicle_text: str, track: str, models, speeds, version: str | None = None,
              grid: str = "default") -> str:
    """sha256 (16 hex) of the canonical JSON of the point's parameters, the vehicle file's text, the
    track (name or CSV text), the models and speeds [km/h], the code version and the ride grid."""
    doc = {"params": {k: float(v) for k, v in params.items()}, "vehicle": vehicle_text, "track": track,
           "models": list(models), "speeds": [float(s) for s in speeds],
           "code": code_version() if version is None else version, "grid": grid}
    return hashlib.sha256(_canonical(doc).encode("utf-8")).hexdigest()[:16]


__all__ = ["Param", "Spec", "SPECIAL", "SAMPLES", "parse_param", "load_spec", "load_points_csv", "build_vehicle",
           "check_points", "point_key", "code_version", "source_hash", "MODEL_SOURCES", "parameter_names", "check_name", "CODE_VERSION"]
