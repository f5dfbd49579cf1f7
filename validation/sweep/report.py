"""The sweep's page: a self-contained, interactive sweep.html (BokehJS inlined, drawn in the
browser from the data of :func:`validation.sweep.maps.page_data`; HTML from the Jinja2 templates
in validation/sweep/templates/), and sweep_maps.json; :func:`trust_section` (static PNG trust
maps, matplotlib) for the main report, which carries no script."""

from __future__ import annotations

import json
import math
from pathlib import Path

from carriage.atomic import write_text

from . import maps

PAGE_CSS = """
.controls{position:sticky;top:0;z-index:10;background:#fff;border-bottom:1px solid #ccc;padding:.4em 0;
font-size:.9em}.controls label,.pickers label{margin-right:1em;white-space:nowrap}
.pickers{margin:.4em 0;font-size:.9em}select{max-width:24em}.plot{min-height:40px}
#selected{margin-top:.3em}#selected input{font-family:monospace;font-size:.85em;max-width:100%}
table.meta th{text-align:left;background:none;border:none;padding-right:1em}table.meta td{text-align:left;border:none}
tr.estimate td{font-style:italic}td.message{text-align:left;font-size:.85em}ul.notes{font-size:.9em}
h2,h3{scroll-margin-top:8em}
"""
SECTIONS = (("explorer", "Any quantity against any other"), ("trust", "Trust: each model's error"),
            ("estimates", "Estimated errors against the actual ones"), ("design", "Design map"),
            ("pareto", "Pareto front: bar mass against comfort"), ("failures", "Failed points"))
MAX_FAILURES = 200
"""Failed points listed on the page (all of them are in the data and the table)."""
PALETTE_STEP = 4  # every 4th of Viridis256's colours: 64 steps


def _environment():
    from jinja2 import Environment, PackageLoader, StrictUndefined

    return Environment(loader=PackageLoader("validation.sweep", "templates"), autoescape=True,
                       undefined=StrictUndefined, keep_trailing_newline=True)


def bokeh_scripts() -> list[str]:
    """BokehJS and its plotting API, inline (nothing is fetched when the page opens)."""
    from bokeh.resources import Resources

    return Resources(mode="inline", components=["bokeh", "bokeh-api"]).js_raw


def _pct(x, spec=".3g") -> str:
    return "—" if x is None or not math.isfinite(x) else format(100 * x, spec)


def _trust_rows(trust) -> list[dict]:
    return [{"model": r["model"], "label": r["quantity"] + (" (estimate)" if r["kind"] == "estimate" else ""),
             "kind": r["kind"], "points": r["points"], "worst": _pct(r["worst"]), "median": _pct(r["median"]),
             "within": [_pct(w, ".1f") + " %" for w in r["within"].values()],
             "holds": "—" if r["holds"] is None else _pct(r["holds"], ".1f") + " %"} for r in trust]


def _value(v) -> str:
    return "∞" if v == "inf" else "—" if v is None else f"{v:g}"


def _meta(d: dict, meta: dict, manifest: dict) -> list[tuple[str, str]]:
    out = [(str(k), str(v)) for k, v in meta.items()]
    spec = (manifest.get("spec") or {}).get("parameters", {})
    for q in (q for q in d["quantities"] if q["group"] == "parameters"):
        vals = [v for v in d["columns"][q["id"]] if v is not None]
        s = spec.get(q["name"], {})
        if q["constant"]:
            text = f"constant, {_value(vals[0]) if vals else '—'}"
        elif "lo" in s:
            text = f"{s['lo']:g} to {s['hi']:g}" + (", log-uniform" if s.get("log") else "")
        else:
            text = f"{len(set(map(str, vals)))} values"
        out.append((f"{q['name']} [{q['unit']}]" if q["unit"] else q["name"], text))
    failed = f", {d['n_failed']} with a failed model" if d["n_failed"] else ""
    out.append(("points", f"{d['n_points']}{failed}"))
    if d["reference"]:
        out.append(("design map and Pareto front", f"the {d['reference']} model's values"))
    return out


def _notes(d: dict) -> list[str]:
    notes = []
    n = d["n_points"]
    for q in (q for q in d["quantities"] if q["group"] == "parameters"):
        k = sum(v == "inf" for v in d["columns"][q["id"]])
        if k and not q["constant"]:
            notes.append(f"{q['name']} = ∞ at {k} of {n} points: drawn at the far edge of an axis, in the grey band "
                         f"labelled {q['name']} = ∞ (as a colour: red).")
    if n == 1:
        notes.append("One point: each plot shows a single design.")
    if not d["full"]:
        has_estimates = any(q["group"] == "estimates" for q in d["quantities"])
        notes.append("No full model in this sweep: " + (
            "the errors shown are the models' own estimates, labelled \"estimated\"." if has_estimates else
            "no model's error is known (add full to --models)."))
    if d["n_failed_rows"]:
        notes.append(f"{d['n_failed_rows']} rows of failed models are left out (listed under Failed points).")
    return notes


def _failures(d: dict) -> list[dict]:
    out = []
    for i, msg in enumerate(d["points"]["failed"]):
        if msg is not None and len(out) < MAX_FAILURES:
            out.append({"index": i + 1, "key": d["points"]["key"][i], "message": msg,
                        "cells": [_value(d["columns"][f"param|{p}"][i]) for p in d["parameters"]]})
    return out


def page(d: dict, meta: dict | None = None, manifest: dict | None = None) -> str:
    """sweep.html as one string, from :func:`validation.sweep.maps.page_data`'s ``d``."""
    from bokeh.palettes import Viridis256
    from markupsafe import Markup

    from ..report import CSS

    env = _environment()
    data = dict(d, palette=list(Viridis256[::PALETTE_STEP]))
    data_json = json.dumps(data, separators=(",", ":"), allow_nan=False, ensure_ascii=False).replace("</", "<\\/")
    has_estimates = any(q["group"] == "estimates" for q in d["quantities"])
    return env.get_template("sweep.html.j2").render(
        title="Design-space sweep", css=Markup(CSS), page_css=Markup(PAGE_CSS),
        scripts=[Markup(js) for js in bokeh_scripts()], page_js=Markup(env.loader.get_source(env, "sweep.js")[0]),
        data_json=Markup(data_json), meta=_meta(d, meta or {}, manifest or {}), notes=_notes(d), sections=SECTIONS,
        trust=_trust_rows(d["trust"]), levels=[f"{100 * lv:g}" for lv in d["levels"]],
        trust_note="Per point the |relative error| against the full model worst over the speeds; worst and median "
                   "over the points; within: the share of points whose error is at most that level. An estimate's "
                   "row (italic) gives the same for the model's own estimate, and the share of rows (point and "
                   "speed) where it is at least the actual error.",
        trust_why="no full model in --models" if not d["full"] else "no row was computed",
        has_pairs=bool(d["views"]["estimates"]),
        estimates_note=("No full model in this sweep: the estimates cannot be checked against actual errors here; "
                        "the plots above draw them as estimates." if has_estimates and not d["full"] else
                        "No model of this sweep estimates its own error (no column *_error_estimate)."),
        has_design=bool(d["views"]["design"]["x"]), has_pareto=bool(d["views"]["pareto"]),
        pareto_note="Needs the bars' mass and a model's comfort index: this sweep has "
                    + ("no bars." if "point|bar_mass_kg" not in d["columns"] else "no comfort index."),
        failures=_failures(d), parameters=d["parameters"])


def render(table, out_dir, meta: dict | None = None, *, manifest: dict | None = None, vehicle: str | None = None,
           track: str | None = None) -> Path:
    """Write out_dir/sweep.html (self-contained, interactive) and out_dir/sweep_maps.json (its
    data) from the rows of ``table`` that exist; ``vehicle``, ``track``: the sweep's options as
    the user wrote them (for each point's compare command)."""
    d = maps.page_data(table, manifest, vehicle=vehicle, track=track)
    out = Path(out_dir)
    write_text(out / "sweep_maps.json", json.dumps({"meta": meta or {}, **d}, separators=(",", ":"),
                                                   allow_nan=False, ensure_ascii=False))
    path = out / "sweep.html"
    write_text(path, page(d, meta, manifest))
    return path


# --- the main report's static section -------------------------------------------------------------
def _label(p: str) -> str:
    name, unit = maps.PARAMETERS.get(p, (p, "-"))
    return f"{name} [{unit}]"


def trust_figure(m: dict) -> bytes:
    """|relative error| of one reduced model against the full model over two parameters (PNG)."""
    import numpy as np
    from matplotlib.collections import LineCollection
    from matplotlib.colors import BoundaryNorm

    from validation.figures import figure, png

    fig, ax = figure()
    ax = ax[0, 0]
    x, y, e = (np.asarray(m[k], float) for k in ("x_values", "y_values", "abs_error"))
    bounds = [0.0, *maps.LEVELS, max(1.0, 2 * e.max())]
    sc = ax.scatter(x, y, c=np.clip(e, 0, bounds[-1]), cmap="viridis",
                    norm=BoundaryNorm(bounds, 256), s=25, edgecolor="k", lw=0.3, label="sweep points")
    estimate = m.get("kind") == "estimate"
    what = "estimated |relative error|" if estimate else "|relative error|"
    fig.colorbar(sc, ax=ax, label=f"{what} of the {m['quantity']} [-]")  # colour = |error|
    for lv, colour in zip(maps.LEVELS, ("tab:green", "tab:orange", "tab:red")):
        if m["contours"][f"{lv:g}"]:
            ax.add_collection(LineCollection(m["contours"][f"{lv:g}"], colors=colour, linewidths=1.5,
                                             label=f"{100 * lv:g} % contour"))
    ax.set_xlabel(_label(m["x"]))
    ax.set_ylabel(_label(m["y"]))
    ax.set_title(f"{m['model']}: its own estimate of the {m['quantity']} error (no full model), worst over speeds"
                 if estimate else f"{m['model']} vs full model: {m['quantity']}, worst over speeds", fontsize=9)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=4, fontsize="small", frameon=False)
    return png(fig)


def trust_section(table) -> tuple[str, list[tuple[str, bytes]]]:
    """(HTML, [(file name, PNG)]) of a small trust-map section for the main report: the trust
    table (one row per model and quantity) and, per model and quantity, the map over the first
    pair of swept parameters."""
    from validation.report import figure_html, html_table

    trust = maps.trust_maps(table)
    figs = [(f"sweep_trust_{m['model']}_{m['metric']}.png", trust_figure(m)) for m in trust
            if (m["x"], m["y"]) == (trust[0]["x"], trust[0]["y"])]
    rows = [[r["model"], r["quantity"] + (" (estimate)" if r["kind"] == "estimate" else ""), r["points"],
             _pct(r["worst"]), _pct(r["median"]), *(_pct(w, ".1f") for w in r["within"].values())]
            for r in maps.trust_table(table)]
    head = ["model", "quantity", "points", "worst |error| [%]", "median |error| [%]",
            *(f"within {100 * lv:g} % [% of points]" for lv in maps.LEVELS)]
    html_ = ("<h2>Where the reduced models can be trusted (design-space sweep)</h2>" + html_table("", head, rows)
             + "".join(figure_html(n, b, n) for n, b in figs))
    return html_, figs
