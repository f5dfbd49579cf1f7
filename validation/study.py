"""What a study is: data, then checks, figures, tables and findings — each a pure function of the data.

A :class:`Study` computes typed, JSON-able data from a :class:`Context` (``compute``); its
``checks(data, thresholds)``, ``figures(data)``, ``tables(data)`` and ``findings(data)`` only
read that data. :func:`run` puts them together into a :class:`Result`. Studies are
module-level functions and the context is picklable, so studies run in worker processes.
Figures are PNG bytes, tables rows of JSON-able values.
"""

from __future__ import annotations

import math
import time
import traceback
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any, Callable

import numpy as np

from carriage.parameters import paper_vehicle

from .catalogue import Catalogue
from .checks import Check
from .registry import ModelCache


@dataclass(frozen=True)
class Context:
    """What every study is given: the run's mode, the gate's thresholds, the case catalogue
    (vehicle, track) it takes its cases from, and the cache of the models it builds (empty in
    each process: validation.registry.ModelCache)."""

    quick: bool
    thresholds: dict
    catalogue: Catalogue = field(default_factory=lambda: Catalogue(paper_vehicle()))
    models: ModelCache = field(default_factory=ModelCache, compare=False)

    @property
    def min_mac(self) -> float:
        return float(self.thresholds["pairing"]["min_mac"])


@dataclass
class Table:
    title: str
    columns: list[str]
    rows: list[list]
    note: str = ""

    def as_dict(self) -> dict:
        return {"title": self.title, "columns": self.columns, "rows": self.rows, "note": self.note}


@dataclass
class Figure:
    name: str  # file stem: figures/<name>.png
    title: str
    png: bytes
    caption: str = ""


@dataclass
class Result:
    name: str
    title: str
    figures: list[Figure] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    checks: list[Check] = field(default_factory=list)
    findings: list[str] = field(default_factory=list)  # one-line statements for the summary
    missing: list[str] = field(default_factory=list)  # what could not be computed, and why
    data: Any = None  # the study's typed data (as_json gives its results.json form)
    seconds: float = 0.0
    error: str = ""  # traceback if the study crashed


def _nothing(*_):
    return []


@dataclass(frozen=True)
class Study:
    """``compute(ctx) -> data``; ``checks(data, thresholds)``, ``figures(data)``,
    ``tables(data)``, ``findings(data)`` (each a list); ``in_quick``: part of the --quick subset;
    ``cost``: rough relative run time (the longest are scheduled first); ``scope``: "paper" (the
    paper's vehicle only), "bars" (vehicles with bars) or "any"; ``speeds(quick)``: the speeds
    [km/h] at which it evaluates ride values on the run's track (None: it does not)."""

    name: str
    title: str
    compute: Callable[[Context], Any]
    checks: Callable[[Any, dict], list] = _nothing
    figures: Callable[[Any], list] = _nothing
    tables: Callable[[Any], list] = _nothing
    findings: Callable[[Any], list] = _nothing
    in_quick: bool = False
    cost: float = 1.0
    scope: str = "any"
    speeds: Callable[[bool], Any] | None = None

    def applies(self, catalogue: Catalogue) -> bool:
        """Whether the study runs for this catalogue's vehicle."""
        return {"paper": catalogue.paper, "bars": catalogue.has_bars, "any": True}[self.scope]


def run(study: Study, ctx: Context) -> Result:
    """The study's Result; a crash becomes a Result carrying the traceback."""
    t0 = time.perf_counter()
    try:
        data = study.compute(ctx)
        res = Result(study.name, study.title, data=data, checks=list(study.checks(data, ctx.thresholds)),
                     figures=list(study.figures(data)), tables=list(study.tables(data)),
                     findings=list(study.findings(data)), missing=list(getattr(data, "missing", []) or []))
    except Exception:
        res = Result(study.name, study.title, error=traceback.format_exc())
    res.seconds = time.perf_counter() - t0
    return res


def as_json(x):
    """Plain JSON values of typed data: dataclasses by their fields (a field with
    ``metadata={"json": False}`` is left out: arrays for figures), numpy scalars and arrays
    converted, NaN and ±inf as None."""
    if is_dataclass(x) and not isinstance(x, type):
        if hasattr(x, "as_dict"):
            return as_json(x.as_dict())
        return {f.name: as_json(getattr(x, f.name)) for f in fields(x) if f.metadata.get("json", True)}
    if isinstance(x, dict):
        return {str(k): as_json(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [as_json(v) for v in x]
    if isinstance(x, np.ndarray):
        return as_json(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, (float, np.floating)):
        v = float(x)
        return v if math.isfinite(v) else None
    return x


FIGURE_ONLY = {"json": False}
"""Field metadata of data that only figures use (left out of results.json)."""


def check_track(catalogue: Catalogue, studies, quick: bool) -> None:
    """ValueError, before any work, unless the run's track spectrum covers the wavenumbers every
    study needs at its speeds (validation.evaluation.check_track)."""
    from .evaluation import check_track as check

    for s in studies:
        if s.speeds is not None:
            check(catalogue.track, s.speeds(quick), f"study {s.name!r}")
