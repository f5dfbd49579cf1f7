"""Where can the reduced models be trusted? A small design-space sweep of the run's vehicle:
bar length × bar diameter around the vehicle's own bars (its fastening), the paper-sized modal
model, the enriched basis and the full model at two speeds (validation.sweep's point evaluation,
serially in this study's process), drawn as trust maps with the 0.5 / 1 / 5 % contours
(validation.sweep.report). Bigger sweeps: ``python -m validation.sweep``."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..study import FIGURE_ONLY, Context, Figure, Table
from ..sweep.point import evaluate, make_tasks
from ..sweep.report import trust_section

MODELS = ("modal-1", "enriched", "full")
SPEEDS_KMH = (160.0, 250.0)
ERRORS = {"body_bending": "body_bending_rel_error", "frf_norm": "frf_norm_rel_error", "comfort": "comfort_rel_error"}
WITHIN = 0.005


@dataclass(frozen=True)
class ModelTrust:
    """One reduced model over the points: per quantity the worst |relative error| against the
    full model and the fraction of rows within 0.5 %."""

    model: str
    points: int
    worst: dict
    within: dict


@dataclass(frozen=True)
class TrustData:
    points: tuple[dict, ...]
    models: tuple[str, ...]
    speeds_kmh: tuple[float, ...]
    trust: tuple[ModelTrust, ...]
    failed: tuple[str, ...]
    table: pd.DataFrame = field(metadata=FIGURE_ONLY)

    @property
    def worst(self) -> dict:
        return {t.model: t.worst for t in self.trust}


def grid(ctx: Context) -> list[dict]:
    """Bar lengths 0.6–1.6 × the vehicle's and diameters 0.75–1.25 × (3 × 3; quick 2 × 2),
    supports kept between the secondary suspensions."""
    v = ctx.catalogue.vehicle
    c, b = v.carriage, v.bars
    n = 2 if ctx.quick else 3
    lengths = np.linspace(0.6 * b.l, min(1.6 * b.l, 0.9 * (c.lc1 - c.lc2)), n)
    diameters = np.linspace(0.75 * b.d, 1.25 * b.d, n)
    return [{"bar_length": float(l), "bar_diameter": float(d)} for l in lengths for d in diameters]


def compute(ctx: Context) -> TrustData:
    cat = ctx.catalogue
    track = cat.track.name if not cat.track_text else cat.track_text
    points = grid(ctx)
    tasks = make_tasks(points, cat.file_text, track, MODELS, SPEEDS_KMH, track_csv=bool(cat.track_text))
    table = pd.DataFrame([r for t in tasks for r in evaluate(t)])
    bad = table["error"].notna()
    ok = table[~bad]
    trust = []
    for model in MODELS[:-1]:
        sub = ok[ok["model"] == model]
        e = {k: sub[c].abs() for k, c in ERRORS.items()}
        trust.append(ModelTrust(model, int(sub["point_key"].nunique()), {k: float(x.max()) for k, x in e.items()},
                                {k: float((x <= WITHIN).mean()) for k, x in e.items()}))
    return TrustData(tuple(points), MODELS, SPEEDS_KMH, tuple(trust), tuple(sorted(set(table.loc[bad, "error"]))),
                     table)


def figures(d: TrustData) -> list:
    _, figs = trust_section(d.table)
    return [Figure(name.removesuffix(".png"), name.removesuffix(".png").replace("_", " "), png,
                   "|relative error| of a reduced model against the full model over bar length and diameter, worst "
                   "over the speeds; contours at 0.5, 1 and 5 %") for name, png in figs]


def tables(d: TrustData) -> list:
    rows = [[t.model, t.points, *(v for k in ERRORS for v in (round(100 * t.worst[k], 3), round(100 * t.within[k], 1)))]
            for t in d.trust]
    return [Table(f"Reduced models against the full model over {len(d.points)} bar designs, "
                  f"{', '.join(f'{s:g}' for s in d.speeds_kmh)} km/h",
                  ["model", "points", "worst body bending 1 error [%]", "within 0.5 % [% of rows]",
                   "worst FRF norm error [%]", "within 0.5 % [% of rows]", "worst comfort index error [%]",
                   "within 0.5 % [% of rows]"], rows,
                  note="Bar length and diameter around the vehicle's own bars (solid section: the mass follows d); the "
                       "fastening is the vehicle's. python -m validation.sweep runs bigger sweeps.")]


def findings(d: TrustData) -> list:
    out = [f"{len(d.failed)} kinds of failed rows: " + "; ".join(d.failed)[:300]] if d.failed else []
    for t in d.trust:
        if not t.points or not all(math.isfinite(x) for x in t.worst.values()):
            out.append(f"{t.model}: no bar design computed against the full model (see the failed rows).")
            continue
        out.append(f"Over {len(d.points)} bar designs, {t.model}: body bending 1 within {100 * t.worst['body_bending']:.2f} "
                   f"%, FRF norm within {100 * t.worst['frf_norm']:.2f} %, comfort index within "
                   f"{100 * t.worst['comfort']:.2f} % of the full model.")
    return out
