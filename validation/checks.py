"""CI-gate checks: a named value against a limit, with thresholds from thresholds.toml.

A check on data that could not be computed is recorded with value None and passed False:
nothing passes on absent data.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import asdict, dataclass
from pathlib import Path

THRESHOLDS = Path(__file__).with_name("thresholds.toml")


@dataclass(frozen=True)
class Check:
    """``value`` compared with ``limit``: passed when value <= limit (or >= for "min")."""

    name: str
    value: float | None
    limit: float
    passed: bool
    kind: str = "max"  # "max": value must not exceed limit; "min": must reach it
    detail: str = ""

    def as_dict(self) -> dict:
        d = asdict(self)
        if d["value"] is not None and not math.isfinite(d["value"]):
            d["value"] = None
        return d


def at_most(name: str, value, limit: float, detail: str = "") -> Check:
    v = None if value is None else float(value)
    ok = v is not None and math.isfinite(v) and v <= limit
    return Check(name, v, float(limit), bool(ok), "max", detail)


def at_least(name: str, value, limit: float, detail: str = "") -> Check:
    v = None if value is None else float(value)
    ok = v is not None and math.isfinite(v) and v >= limit
    return Check(name, v, float(limit), bool(ok), "min", detail)


def missing(name: str, limit: float, why: str) -> Check:
    """A check whose data are absent: recorded as failed, with the reason."""
    return Check(name, None, float(limit), False, "max", f"not computed: {why}")


def load_thresholds(path=THRESHOLDS) -> dict:
    """The versioned thresholds; raises ValueError if the file lacks a version."""
    with open(path, "rb") as f:
        data = tomllib.load(f)
    if "version" not in data:
        raise ValueError(f"thresholds file {path} has no 'version' key")
    return data


def failed(checks) -> list[Check]:
    return [c for c in checks if not c.passed]


def format_table(checks) -> str:
    """A plain-text table of checks (for the terminal)."""
    rows = [("check", "value", "limit", "passed")]
    for c in checks:
        val = "—" if c.value is None else f"{c.value:.4g}"
        op = "≤" if c.kind == "max" else "≥"
        rows.append((c.name, val, f"{op} {c.limit:.4g}", "yes" if c.passed else "NO"))
    w = [max(len(r[i]) for r in rows) for i in range(4)]
    lines = ["  ".join(s.ljust(w[i]) for i, s in enumerate(r)) for r in rows]
    lines.insert(1, "  ".join("-" * x for x in w))
    return "\n".join(lines)
