"""What a study is and what it returns.

A study is a top-level function ``f(ctx: Context) -> Result`` (picklable, so studies can run
in worker processes). Figures come back as PNG bytes, tables as rows of JSON-able values.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from carriage.parameters import paper_vehicle

from .cases import Catalogue
from .checks import Check


@dataclass(frozen=True)
class Context:
    """What every study is given: the run's mode, the gate's thresholds and the case catalogue
    (vehicle, track) it takes its cases from (picklable: studies run in worker processes)."""

    quick: bool
    thresholds: dict
    catalogue: Catalogue = field(default_factory=lambda: Catalogue(paper_vehicle()))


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
    data: dict = field(default_factory=dict)  # JSON-able numbers for results.json
    seconds: float = 0.0
    error: str = ""  # traceback if the study crashed


@dataclass(frozen=True)
class Study:
    name: str
    title: str
    func: Callable[[Context], Result]
    in_quick: bool = False  # part of the --quick subset
    cost: float = 1.0  # rough relative run time (schedules the longest first)
    scope: str = "any"  # "paper": the paper's vehicle only; "bars": vehicles with bars; "any"

    def applies(self, catalogue: Catalogue) -> bool:
        """Whether the study runs for this catalogue's vehicle."""
        return {"paper": catalogue.paper, "bars": catalogue.has_bars, "any": True}[self.scope]
