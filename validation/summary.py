"""The report's headline and summary, built from the studies' typed data (never from a check's
name or a display string): the headline study's table, then a few sentences drawing on the
attribution, shapes, mode-table, enriched-basis and time-domain studies."""

from __future__ import annotations

import math

from .evaluation import BENDING
from .study import Result, as_json


def _pct(e) -> str:
    """A relative error as a signed percentage, two decimals below 1 %."""
    return f"{100 * e:+.2f} %" if abs(e) < 0.01 else f"{100 * e:+.1f} %"


def headline(results: list[Result]) -> dict:
    """results.json's "headline": the headline study's table (or {} without it)."""
    h = next((r for r in results if r.name == "headline" and r.data is not None), None)
    return {} if h is None else {"track": h.data.track, "table": as_json(h.data.rows)}


def _bending_sentence(rows, attribution) -> str | None:
    bent = [r for r in rows if r.body_bending_error["paper"] is not None]
    if not bent:
        return None
    s = "Body bending 1, paper's model against the full model: " + ", ".join(
        f"{_pct(r.body_bending_error['paper'])} ({r.variant})" for r in bent)
    enr = [abs(r.body_bending_error["enriched"]) for r in rows if r.body_bending_error["enriched"] is not None]
    if enr:
        s += f"; the enriched basis within {100 * max(enr):.2f} %"
    if attribution is not None:
        causes, orders = {}, []
        for a in attribution.vehicles:
            row = a.row(BENDING)
            if row is None:
                continue
            if not row.cls.startswith("agree"):
                causes.setdefault(f"{row.cls} ({row.largest})", []).append(a.vehicle)
            if math.isfinite(row.order) and abs(row.paper_hz / row.full_hz - 1) > 1e-3:
                orders.append(row.order)
        if causes:
            s += "; the largest share of the difference: " + "; ".join(f"{c} for {', '.join(v)}" for c, v in causes.items())
        if orders:
            lo, hi = f"{min(orders):.2f}", f"{max(orders):.2f}"
            s += f" — the modal series converges slowly, at order {lo if lo == hi else lo + '–' + hi} in N"
    return s + "."


def _comfort_sentence(rows) -> str | None:
    errs = [(abs(e), e, r.variant, s) for r in rows for e, s in zip(r.comfort_error["paper"], r.speeds_kmh)
            if math.isfinite(e)]
    if not errs:
        return None
    worst = max(errs)
    lo, hi = min(e for _, e, _, _ in errs), max(e for _, e, _, _ in errs)
    speeds = " / ".join(f"{s:g}" for s in rows[0].speeds_kmh)
    s = (f"Comfort index at the body centre ({speeds} km/h), paper's model against the full model: {_pct(lo)} to "
         f"{_pct(hi)} (worst {_pct(worst[1])}, {worst[2]}, {worst[3]:g} km/h)")
    enr = [abs(e) for r in rows for e in r.comfort_error["enriched"] if math.isfinite(e)]
    if enr:
        s += f"; the enriched basis within {100 * max(enr):.2f} %"
    return s + "."


def _time_sentence(times, thresholds) -> str | None:
    if not times:
        return None
    per = ", ".join(f"{100 * r.data.worst_comfort_error:.2f} % at {r.data.speed_kmh:g} km/h" for r in times)
    return (f"Time (Exudyn) against spectral ride values: comfort index within {per} at every point (gate "
            f"{100 * thresholds['timedomain']['comfort_rel']:g} %).")


def summary(results: list[Result], thresholds: dict) -> list[str]:
    """The summary sentences at the top of the report."""
    by = {r.name: r for r in results if r.data is not None}
    rows = by["headline"].data.rows if "headline" in by else ()
    lines = [s for s in (_bending_sentence(rows, by["attribution"].data if "attribution" in by else None),
                         _comfort_sentence(rows)) if s]
    for name in ("shapes", "modes", "enriched-cases"):
        if name in by:
            lines += by[name].findings
    times = [r for r in results if r.name.startswith("time-") and r.data is not None]
    lines += [s for s in (_time_sentence(times, thresholds),) if s]
    lines += [f"Study {r.name} crashed (see its section)." for r in results if r.error]
    missing = sorted({m for r in results for m in r.missing})
    if missing:
        lines.append(f"{len(missing)} piece(s) could not be computed and are marked as such (see below).")
    return lines
