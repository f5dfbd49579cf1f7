"""The sweep's figures and its self-contained sweep.html (images base64-embedded), from the data
of :mod:`validation.sweep.maps`; :func:`trust_section` for the main report."""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np
from matplotlib.colors import BoundaryNorm

from carriage.atomic import write_bytes, write_text
from validation.figures import figure, png
from validation.report import figure_html

from . import maps

STYLE = ("body{font-family:sans-serif;max-width:1100px;margin:auto}figure{margin:1em 0}"
         "img{max-width:100%}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px}")


def _legend_below(ax) -> None:
    """The legend under the axes: over a scatter of sweep points it would hide some."""
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=4, fontsize="small", frameon=False)


def _label(p: str) -> str:
    name, unit = maps.PARAMETERS.get(p, (p, "-"))
    return f"{name} [{unit}]"


def _lines(ax, segments, **kw):
    from matplotlib.collections import LineCollection

    if segments:
        ax.add_collection(LineCollection(segments, **kw))


def trust_figure(m: dict) -> bytes:
    """|relative error| of one reduced model against the full model over two parameters."""
    fig, ax = figure()
    ax = ax[0, 0]
    x, y, e = (np.asarray(m[k], float) for k in ("x_values", "y_values", "abs_error"))
    bounds = [0.0, *maps.LEVELS, max(1.0, 2 * e.max())]
    sc = ax.scatter(x, y, c=np.clip(e, 0, bounds[-1]), cmap="viridis",
                    norm=BoundaryNorm(bounds, 256), s=25, edgecolor="k", lw=0.3, label="sweep points")
    fig.colorbar(sc, ax=ax, label=f"|relative error| of the {m['quantity']} [-]")  # colour = |error|
    if x.size >= 3 and np.ptp(x) > 0 and np.ptp(y) > 0:
        for lv, colour in zip(maps.LEVELS, ("tab:green", "tab:orange", "tab:red")):
            _lines(ax, m["contours"][f"{lv:g}"], colors=colour, linewidths=1.5, label=f"{100 * lv:g} % contour")
    ax.set_xlabel(_label(m["x"]))
    ax.set_ylabel(_label(m["y"]))
    ax.set_title(f"{m['model']} vs full model: {m['quantity']}, worst over speeds")
    _legend_below(ax)
    return png(fig)


def design_figure(d: dict) -> bytes:
    """Full model: comfort index and body bending over bar length × diameter, rule boundary."""
    fig, axes = figure(1, 2)
    x, y = np.asarray(d["x_values"]), np.asarray(d["y_values"])
    for ax, key, label in ((axes[0, 0], "comfort_index", f"comfort index N at {d['speed_kmh']:g} km/h [-]"),
                           (axes[0, 1], "body_bending_hz", "body bending frequency [Hz]")):
        z = np.asarray(d[key], float)
        if x.size >= 3:
            cs = ax.tricontourf(x, y, z, levels=12, cmap="viridis")
            fig.colorbar(cs, ax=ax, label=label)
        ax.scatter(x, y, c="k", s=6, label="sweep points")
        _lines(ax, d["rule_boundary"], colors="tab:red", linewidths=2.0, linestyles="--",
               label=f"bar bending = {d['rule_ratio']:g} × body bending")
        ax.set_xlabel(_label(d["x"]))
        ax.set_ylabel(_label(d["y"]))
        ax.set_title(f"full model: {label.split(' [')[0]}")
        _legend_below(ax)
    return png(fig)


def pareto_figure(p: dict) -> bytes:
    """Bar mass against comfort index (full model): the front and the rule-violating points."""
    fig, ax = figure()
    ax = ax[0, 0]
    m, n = np.asarray(p["bar_mass_kg"]), np.asarray(p["comfort_index"])
    front, ok = np.asarray(p["front"], bool), np.asarray(p["rule_ok"], bool)
    ax.scatter(m[~front], n[~front], c="0.6", s=15, label="dominated designs")
    order = np.argsort(m[front])
    ax.plot(m[front][order], n[front][order], "o-", c="tab:blue", label="non-dominated (Pareto front)")
    ax.scatter(m[~ok], n[~ok], marker="x", c="tab:red", s=30, label="violates bar bending ≥ 2 × body bending")
    ax.set_xlabel("bar mass [kg]")
    ax.set_ylabel(f"comfort index N at {p['speed_kmh']:g} km/h [-]")
    ax.set_title("full model: lighter bars against ride comfort")
    ax.legend(loc="best", fontsize="small")
    return png(fig)


def figures(data: dict) -> list[tuple[str, bytes, str]]:
    """[(file name, PNG, title)] of every figure of the page."""
    out = [(f"trust_{m['model']}_{m['metric']}_{m['x']}_{m['y']}.png", trust_figure(m),
            f"{m['model']} vs full: {m['quantity']} over {m['x']} × {m['y']}") for m in data["trust"]]
    if "design" in data:
        out.append(("design_map.png", design_figure(data["design"]), "design map (full model)"))
        out.append(("pareto.png", pareto_figure(data["pareto"]), "bar mass against comfort (full model)"))
    return out


def _trust_table(trust) -> str:
    rows = "".join(
        f"<tr><td>{html.escape(m['model'])}</td><td>{html.escape(m['quantity'])}</td><td>{m['x']} × {m['y']}</td>"
        f"<td>{100 * m['max_abs_error']:.3g} %</td>"
        + "".join(f"<td>{100 * v:.0f} %</td>" for v in m["fraction_within"].values()) + "</tr>"
        for m in trust)
    head = "".join(f"<th>within {100 * lv:g} %</th>" for lv in maps.LEVELS)
    return (f"<table><tr><th>model</th><th>quantity</th><th>parameters</th><th>worst |error|</th>{head}</tr>"
            f"{rows}</table>")


def render(table, out_dir, meta: dict | None = None, *, speed_kmh=None) -> Path:
    """Write out_dir/sweep.html (self-contained), out_dir/figures/*.png and out_dir/sweep_maps.json."""
    data = maps.compute(table, speed_kmh)
    out = Path(out_dir)
    figs = figures(data)
    for name, b, _ in figs:
        write_bytes(out / "figures" / name, b)
    write_text(out / "sweep_maps.json", json.dumps({"meta": meta or {}, **data}, indent=1))
    meta_html = "".join(f"<li>{html.escape(str(k))}: {html.escape(str(v))}</li>" for k, v in (meta or {}).items())
    body = (f"<h1>Design-space sweep</h1><ul>{meta_html}<li>points: {data['points']}; parameters: "
            f"{', '.join(data['parameters'])}; rows with an error left out: {data['failed_rows']}</li></ul>"
            f"<h2>Trust: reduced models against the full model</h2>{_trust_table(data['trust'])}"
            + "".join(figure_html(n, b, t) for n, b, t in figs))
    path = out / "sweep.html"
    write_text(path, f"<!doctype html><html><head><meta charset='utf-8'><title>sweep</title>"
                     f"<style>{STYLE}</style></head><body>{body}</body></html>")
    return path


def trust_section(table) -> tuple[str, list[tuple[str, bytes]]]:
    """(HTML, [(file name, PNG)]) of a small trust-map section for the main report."""
    trust = maps.trust_maps(table)
    figs = [(f"sweep_trust_{m['model']}_{m['metric']}.png", trust_figure(m)) for m in trust
            if (m["x"], m["y"]) == (trust[0]["x"], trust[0]["y"])]
    html_ = ("<h2>Where the reduced models can be trusted (design-space sweep)</h2>" + _trust_table(trust)
             + "".join(figure_html(n, b, n) for n, b in figs))
    return html_, figs
