"""CI-gate checks: a named value against a limit, with thresholds from thresholds.toml.

A check on data that could not be computed is recorded with value None and passed False:
nothing passes on absent data.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import asdict, dataclass
from pathlib import Path

from carriage.limits import MAX_MODES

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


# The schema of a thresholds file: the sections, keys and types of the shipped thresholds.toml,
# and for each key a plausible range, by what the key limits (a limit outside it is a typo or a
# gate that gates nothing).
_RANGES = (  # (matches(section, key), kind, low, high, what)
    (lambda s, k: k == "version", int, 1, math.inf, "the file's version"),
    (lambda s, k: k == "min_mac", float, 0.0, 1.0, "a MAC lies in [0, 1]"),
    (lambda s, k: k == "body_modes", int, 1, MAX_MODES, "modes of the reduced model (carriage.limits.MAX_MODES)"),
    (lambda s, k: k.endswith("_hz"), float, 0.0, 1000.0, "a frequency of the harness's range [Hz]"),
    (lambda s, k: k.endswith(("_rel", "_rel_norm", "_abs")), float, 0.0, 1.0,
     "a relative error: above 1 (100 %) it gates nothing"),
)


def _rule(section: str | None, key: str):
    for match, kind, low, high, what in _RANGES:
        if match(section, key):
            return kind, low, high, what
    raise LookupError(f"no plausible range for [{section}] {key}")  # a new key needs a rule here


def _shipped_schema() -> dict:
    """{section or None (top level): {key: (kind, low, high, what)}} of the shipped file."""
    with open(THRESHOLDS, "rb") as f:
        data = tomllib.load(f)
    schema = {None: {}}
    for k, v in data.items():
        if isinstance(v, dict):
            schema[k] = {kk: _rule(k, kk) for kk in v}
        else:
            schema[None][k] = _rule(None, k)
    return schema


def _suggest(name: str, known) -> str:
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else f" (known: {', '.join(sorted(known))})"


def validate_thresholds(data: dict, path="thresholds") -> dict:
    """``data`` checked against the shipped file's schema; ValueError naming the first bad key:
    unknown (the nearest known key suggested), missing, of the wrong type or outside its range."""
    schema = _shipped_schema()
    where = f"thresholds file {str(path)!r}"
    sections = [k for k in schema if k is not None]
    for k, v in data.items():
        if isinstance(v, dict):
            if k not in schema:
                raise ValueError(f"{where}: unknown section [{k}]{_suggest(k, sections)}")
        elif k not in schema[None]:
            hint = _suggest(k, list(schema[None]) + sections)
            raise ValueError(f"{where}: unknown top-level key {k!r}{hint}")
    for section, keys in schema.items():
        if section is not None and not isinstance(data.get(section), dict):
            raise ValueError(f"{where}: section [{section}] is missing")
        table = data if section is None else data[section]
        label = "" if section is None else f"[{section}] "
        for k in table:
            if section is not None and k not in keys:
                raise ValueError(f"{where}: {label}{k} is not a known key{_suggest(k, keys)}")
        for k, (kind, low, high, what) in keys.items():
            if k not in table:
                raise ValueError(f"{where}: {label}{k} is missing")
            v = table[k]
            number_ok = isinstance(v, (int, float)) and not isinstance(v, bool)
            ok = number_ok and (isinstance(v, int) if kind is int else True)
            ok = ok and math.isfinite(v) and low < v <= high if kind is float else ok and low <= v <= high
            if not ok:
                rng = (f"an integer in [{low}, {high}]" if high != math.inf else f"an integer >= {low}") \
                    if kind is int else f"a finite number in ({low:g}, {high:g}]"
                raise ValueError(f"{where}: {label}{k} = {v!r} must be {rng} ({what})")
    return data


def load_thresholds(path=THRESHOLDS) -> dict:
    """The versioned thresholds, validated (:func:`validate_thresholds`); ValueError naming the
    problem for a file that cannot be read, is not TOML or does not fit the schema."""
    try:
        with open(path, "rb") as f:
            text = f.read()
    except OSError as e:
        raise ValueError(f"thresholds file {str(path)!r} cannot be read: {e.strerror}") from None
    try:
        data = tomllib.loads(text.decode("utf-8"))
    except UnicodeDecodeError:
        raise ValueError(f"thresholds file {str(path)!r} is not UTF-8 text") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"thresholds file {str(path)!r} is not valid TOML: {e}") from None
    if "version" not in data:
        raise ValueError(f"thresholds file {str(path)!r} has no 'version' key")
    return validate_thresholds(data, path)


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
