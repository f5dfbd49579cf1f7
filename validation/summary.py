"""The report's headline: the answer first — per variant, body bending 1 and the comfort index
of the paper's model, the enriched basis and the full model, with the errors — then a few
sentences (the per-variant details stay in the studies' sections), and the headline figure."""

from __future__ import annotations

import math

import numpy as np

from .figures import MODEL_STYLE, figure, legend, png
from .study import Result

MODELS = ("paper", "enriched", "full")
MODEL_NAMES = {"paper": "paper's model", "enriched": "enriched basis", "full": "full model"}


def _fmt(x, spec=".3f"):
    return "—" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def _pct(e) -> str:
    """A relative error as a signed percentage, two decimals below 1 %."""
    return f"{100 * e:+.2f} %" if abs(e) < 0.01 else f"{100 * e:+.1f} %"


def _rel(a, b):
    return None if a is None or b is None or not b else a / b - 1.0


def headline_table(by: dict) -> list[dict]:
    """One record per variant, joining the attribution study's ``bending`` (paper, full), the ride
    study's ``comfort_difference`` (paper, full) and the enriched-cases study's ``headline``:
    {"variant", "body_bending_hz": {model: Hz}, "body_bending_error": {model: fraction vs full},
    "speeds_kmh", "comfort_index": {model: [N per speed]}, "comfort_error": {model: [...]}}."""
    att = by.get("attribution")
    ride = by.get("ride")
    enr = by.get("enriched-cases")
    bend = {r["variant"]: r for r in (att.data.get("bending", []) if att else [])}
    comfort = {r["variant"]: r for r in (ride.data.get("comfort_difference", []) if ride else [])}
    enriched = {r["variant"]: r for r in (enr.data.get("headline", []) if enr else [])}
    variants = list(dict.fromkeys([*bend, *comfort]))
    out = []
    for name in variants:
        b, c, e = bend.get(name, {}), comfort.get(name), enriched.get(name, {})
        f = {"paper": b.get("paper_hz"), "enriched": e.get("body_bending_hz"), "full": b.get("full_hz")}
        speeds = (c or e).get("speeds_kmh", []) if (c or e) else []
        N = {"paper": c["paper"] if c else None, "enriched": e.get("comfort_index"), "full": c["full"] if c else None}
        rec = {"variant": name, "body_bending_hz": f,
               "body_bending_error": {k: _rel(f[k], f["full"]) for k in ("paper", "enriched")},
               "speeds_kmh": speeds, "comfort_index": N,
               "comfort_error": {k: (None if N[k] is None or N["full"] is None else
                                     [_rel(a, b) for a, b in zip(N[k], N["full"])]) for k in ("paper", "enriched")}}
        out.append(rec)
    return out


def _sentences(by: dict, table: list[dict]) -> list[str]:
    lines = []
    bent = [r for r in table if r["body_bending_hz"]["paper"] is not None and r["body_bending_hz"]["full"] is not None]
    if bent:
        parts = ", ".join(f"{_pct(r['body_bending_error']['paper'])} ({r['variant']})" for r in bent)
        enr = [abs(r["body_bending_error"]["enriched"]) for r in bent if r["body_bending_error"]["enriched"] is not None]
        s = f"Body bending 1, paper's model against the full model: {parts}"
        if enr:
            s += f"; the enriched basis within {100 * max(enr):.2f} %"
        att = by["attribution"].data
        causes = {}
        for key, a in att.items():
            if isinstance(a, dict) and "rows" in a:
                for r in a["rows"]:
                    if r["label"] == "carriage body bending 1" and not r["class"].startswith("agree"):
                        causes.setdefault(f"{r['class']} ({r['largest']})", []).append(a["vehicle"])
        orders = [r["truncation_order"] for r in att.get("bending", [])
                  if r.get("truncation_order") is not None and math.isfinite(r["truncation_order"])
                  and r.get("full_hz") and abs(r["paper_hz"] / r["full_hz"] - 1) > 1e-3]
        if causes:
            s += "; the largest share of the difference: " + "; ".join(
                f"{c} for {', '.join(v)}" for c, v in causes.items())
        if orders:
            lo, hi = f"{min(orders):.2f}", f"{max(orders):.2f}"
            s += f" — the modal series converges slowly, at order {lo if lo == hi else lo + '–' + hi} in N"
        lines.append(s + ".")
    rated = [r for r in table if r["comfort_error"]["paper"] is not None]
    if rated:
        errs = [(abs(e), e, r["variant"], s) for r in rated for e, s in zip(r["comfort_error"]["paper"], r["speeds_kmh"])]
        worst = max(errs)
        lo, hi = min(e for _, e, _, _ in errs), max(e for _, e, _, _ in errs)
        speeds = " / ".join(f"{s:g}" for s in rated[0]["speeds_kmh"])
        s = (f"Comfort index at the body centre ({speeds} km/h), paper's model against the full model: "
             f"{_pct(lo)} to {_pct(hi)} (worst {_pct(worst[1])}, {worst[2]}, {worst[3]:g} km/h)")
        enr = [abs(e) for r in rated if r["comfort_error"]["enriched"] for e in r["comfort_error"]["enriched"]]
        if enr:
            s += f"; the enriched basis within {100 * max(enr):.2f} %"
        lines.append(s + ".")
    for name in ("shapes", "modes", "enriched-cases"):
        if name in by:
            lines += by[name].findings
    times = [r for r in by.values() if r.name.startswith("time-") and r.checks]
    if times:
        per = []
        gate = None
        for r in times:
            cs = [c for c in r.checks if "comfort index 6·aw" in c.name]
            vals = [c.value for c in cs if c.value is not None]
            if vals:
                per.append(f"{100 * max(vals):.2f} % at {r.name[5:]} km/h")
                gate = cs[0].limit
        if per:
            lines.append("Time (Exudyn) against spectral ride values: comfort index within " + ", ".join(per) +
                         f" at every point (gate {100 * gate:g} %).")
    return lines


def headline_and_summary(results: list[Result]) -> tuple[dict, list[str]]:
    """(headline numbers for results.json, the summary sentences for the top of the report)."""
    by = {r.name: r for r in results}
    headline: dict = {}
    att, ride, enr = by.get("attribution"), by.get("ride"), by.get("enriched-cases")
    if att is not None and "bending" in att.data:
        headline["body_bending_hz"] = att.data["bending"]
    if ride is not None and "comfort_difference" in ride.data:
        headline["comfort_difference"] = ride.data["comfort_difference"]
    if enr is not None and "headline" in enr.data:
        headline["enriched"] = enr.data["headline"]
    table = headline_table(by)
    if table:
        headline["table"] = table
    lines = _sentences(by, table)
    for r in results:
        if r.error:
            lines.append(f"Study {r.name} crashed (see its section).")
    missing = sorted({m for r in results for m in r.missing})
    if missing:
        lines.append(f"{len(missing)} piece(s) could not be computed and are marked as such (see below).")
    return headline, lines


def headline_figure(headline: dict) -> bytes | None:
    """Body bending 1 [Hz] and the comfort index's error against the full model, per variant
    and model (None without the headline table's data)."""
    everything = headline.get("table", [])
    table = [r for r in everything if r["body_bending_hz"]["full"] is not None]
    if not table:
        return None
    fig, axes = figure(1, 2, width=6.0, height=3.1)
    x = np.arange(len(table))
    w = 0.27
    ax = axes[0, 0]
    for k, m in enumerate(MODELS):
        vals = [np.nan if r["body_bending_hz"][m] is None else r["body_bending_hz"][m] for r in table]
        ax.bar(x + (k - 1) * w, vals, w, color=MODEL_STYLE[m]["color"], label=MODEL_NAMES[m])
    ax.set_xticks(x, [r["variant"] for r in table], rotation=12, fontsize=7)
    ax.set_ylabel("body bending 1 frequency [Hz]")
    ax.set_title("Body bending 1: paper's model, enriched basis, full model", fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    legend(ax, fontsize=7, loc="upper left")
    ax = axes[0, 1]
    rated = [r for r in everything if r["comfort_error"]["paper"] is not None]
    speeds = rated[0]["speeds_kmh"] if rated else []
    xr = np.arange(len(rated))
    n = 2 * max(len(speeds), 1)
    wr = 0.8 / n
    k = 0
    for m, hatch in (("paper", None), ("enriched", "//")):
        for j, s in enumerate(speeds):
            vals = [np.nan if r["comfort_error"][m] is None else 100 * r["comfort_error"][m][j] for r in rated]
            ax.bar(xr + (k - n / 2 + 0.5) * wr, vals, wr, color=MODEL_STYLE[m]["color"], alpha=1.0 - 0.45 * j,
                   hatch=hatch, label=f"{MODEL_NAMES[m]}, {s:g} km/h")
            k += 1
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xticks(xr, [r["variant"] for r in rated], rotation=15, fontsize=6)
    ax.set_ylabel("comfort index N, error vs full model [%]")
    ax.set_title("Comfort index at the body centre (ORE B176 low): error against the full model", fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    legend(ax, fontsize=6, loc="lower left")
    return png(fig)
