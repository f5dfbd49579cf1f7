"""The report's headline: body-bending frequencies per variant and comfort-index differences."""

from __future__ import annotations

import math

from .study import Result

TOP_STUDIES = ("modes", "enriched", "time-100", "time-160", "time-250")  # whose findings go to the top


def _fmt(x, spec=".3f"):
    return "—" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def headline_and_summary(results: list[Result]) -> tuple[dict, list[str]]:
    """(headline numbers for results.json, summary lines for the top of the report)."""
    by = {r.name: r for r in results}
    headline: dict = {}
    lines: list[str] = []
    att = by.get("attribution")
    if att is not None and "bending" in att.data:
        headline["body_bending_hz"] = att.data["bending"]
        for row in att.data["bending"]:
            full = row.get("full_hz")
            pct = None if full is None else 100 * (row["paper_hz"] / full - 1)
            err = "" if pct is None else f"; the paper's model is {pct if abs(pct) >= 0.005 else 0.0:+.2f} % off"
            order = row.get("truncation_order")
            conv = "" if order is None or not math.isfinite(order) else \
                f", modal series converging at order {order:.2f} in N"
            lines.append(f"{row['variant']}: body bending {row['paper_hz']:.3f} Hz (paper's model), "
                         f"{_fmt(row.get('reduced20_hz'))} Hz (reduced, 20 modes), {row['converged_hz']:.3f} Hz "
                         f"(reduced, {row['converged_modes']} modes), {_fmt(full)} Hz (full model){err}{conv}.")
        classes = {}
        for key, a in att.data.items():
            if isinstance(a, dict) and "rows" in a:
                for r in a["rows"]:
                    if r["label"] == "carriage body bending 1":
                        classes[a["vehicle"]] = r["class"]
        if classes:
            lines.append("Cause of the body-bending difference (largest share): " +
                         "; ".join(f"{k}: {v}" for k, v in classes.items()) + ".")
    ride = by.get("ride")
    if ride is not None and "comfort_difference" in ride.data:
        headline["comfort_difference"] = ride.data["comfort_difference"]
        for row in ride.data["comfort_difference"]:
            parts = ", ".join(
                f"{s:g} km/h: {p:.3f} vs {_fmt(f)} (Δ {_fmt(d, '+.3f')})"
                for s, p, f, d in zip(row["speeds_kmh"], row["paper"], row["full"], row["paper_minus_full"]))
            lines.append(f"{row['variant']}: comfort index at the body centre, paper's model vs full model — {parts}.")
    for r in results:
        if r.name in TOP_STUDIES:
            lines += r.findings
        if r.error:
            lines.append(f"Study {r.name} crashed (see its section).")
    missing = sorted({m for r in results for m in r.missing})
    if missing:
        lines.append(f"{len(missing)} piece(s) could not be computed and are marked as such (see below).")
    return headline, lines
