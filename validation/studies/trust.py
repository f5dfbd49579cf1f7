"""Where can the reduced models be trusted? A small design-space sweep of the run's vehicle:
bar length × bar diameter around the vehicle's own bars (its fastening), the paper-sized modal
model, the enriched basis and the full model at two speeds (validation.sweep's point evaluation,
serially in this study's process), drawn as trust maps with the 0.5 / 1 / 5 % contours
(validation.sweep.report). Bigger sweeps: ``python -m validation.sweep``."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import cases
from ..study import Context, Figure, Result, Table
from ..sweep.point import evaluate, make_tasks
from ..sweep.report import trust_section

MODELS = ("modal-1", "enriched", "full")
SPEEDS_KMH = (160.0, 250.0)


def grid(ctx: Context) -> list[dict]:
    """Bar lengths 0.6–1.6 × the vehicle's and diameters 0.75–1.25 × (3 × 3; quick 2 × 2),
    supports kept between the secondary suspensions."""
    v = ctx.catalogue.vehicle
    c, b = v.carriage, v.bars
    span = c.lc1 - c.lc2
    n = 2 if ctx.quick else 3
    lengths = np.linspace(0.6 * b.l, min(1.6 * b.l, 0.9 * span), n)
    diameters = np.linspace(0.75 * b.d, 1.25 * b.d, n)
    return [{"bar_length": float(l), "bar_diameter": float(d)} for l in lengths for d in diameters]


def trust_study(ctx: Context) -> Result:
    res = Result("trust", "Trust maps")
    cat = ctx.catalogue
    track = cat.track.name if not cat.track_text else cat.track_text
    tasks = make_tasks(grid(ctx), cat.file_text, track, MODELS, SPEEDS_KMH, track_csv=bool(cat.track_text))
    rows = [r for t in tasks for r in evaluate(t)]
    table = pd.DataFrame(rows)
    failed = table["error"].notna()
    if failed.any():
        res.findings.append(f"{int(failed.sum())} of {len(table)} rows failed: "
                            + "; ".join(sorted(set(table.loc[failed, "error"])))[:300])
    _, figs = trust_section(table)
    for name, png in figs:
        res.figures.append(Figure(name.removesuffix(".png"), name.removesuffix(".png").replace("_", " "), png,
                                  "|relative error| of a reduced model against the full model over bar length "
                                  "and diameter, worst over the speeds; contours at 0.5, 1 and 5 %"))
    ok = table[~failed & (table["model"] != "full")]
    rows_out, worst = [], {}
    for model in MODELS[:-1]:
        sub = ok[ok["model"] == model]
        e_f, e_h, e_n = (sub[c].abs() for c in ("body_bending_rel_error", "frf_norm_rel_error", "comfort_rel_error"))
        worst[model] = {"body_bending": float(e_f.max()), "frf_norm": float(e_h.max()), "comfort": float(e_n.max())}
        rows_out.append([model, len(sub["point_key"].unique()),
                         *(v for e in (e_f, e_h, e_n) for v in (round(100 * float(e.max()), 3),
                                                               round(100 * float((e <= 0.005).mean()), 1)))])
    res.tables.append(Table(
        f"Reduced models against the full model over {len(tasks)} bar designs, {', '.join(f'{s:g}' for s in SPEEDS_KMH)} "
        "km/h", ["model", "points", "worst body bending 1 error [%]", "within 0.5 % [% of rows]",
                 "worst FRF norm error [%]", "within 0.5 % [% of rows]",
                 "worst comfort index error [%]", "within 0.5 % [% of rows]"], rows_out,
        note="Bar length and diameter around the vehicle's own bars (solid section: the mass follows d); the "
             "fastening is the vehicle's. python -m validation.sweep runs bigger sweeps."))
    res.data = {"points": grid(ctx), "models": list(MODELS), "speeds_kmh": list(SPEEDS_KMH), "worst": worst}
    for model, w in worst.items():
        res.findings.append(f"Over {len(tasks)} bar designs, {model}: body bending 1 within "
                            f"{100 * w['body_bending']:.2f} %, FRF norm within {100 * w['frf_norm']:.2f} %, "
                            f"comfort index within {100 * w['comfort']:.2f} % "
                            "of the full model.")
    return res
