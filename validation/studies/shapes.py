"""Body bending 1 along the body, for the headline cases of the run's vehicle: displacement and
curvature of the paper-sized reduced model, the enriched basis and the full model (carriage.shapes).

With the bars, the full model's curvature jumps at the supports — the bars act on the body
through concentrated moments there — which the paper's one smooth free-free mode cannot
draw: this is why its body-bending frequency is too high (the attribution study's
truncation share). ``python -m validation.compare`` shows the same for any one case.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from carriage.shapes import beam_grid, mode_shape, support_curvature

from ..catalogue import describe
from ..evaluation import BENDING, Case, evaluate
from ..figures import MODEL_SHORT, MODEL_STYLE, figure, legend, mark_attachments, png
from ..registry import ENRICHED, FULL, PAPER
from ..study import FIGURE_ONLY, Context, Figure, Table

MODELS = ("paper", "enriched", "full")


@dataclass(frozen=True)
class BendingShape:
    """Body bending 1 of one model: frequency [Hz], |κ| just outside over just inside the bar
    supports (l2, l1; None without bars), and the shape along the body (unit max displacement,
    curvature [1/m²]) for the figure."""

    model: str
    frequency_hz: float
    ratio_outside_inside: tuple[float, float] | None
    displacement: np.ndarray = field(metadata=FIGURE_ONLY)
    curvature: np.ndarray = field(metadata=FIGURE_ONLY)


@dataclass(frozen=True)
class CaseShapes:
    vehicle: str
    geometry: dict
    x: np.ndarray = field(metadata=FIGURE_ONLY)
    models: tuple[BendingShape, ...] = ()
    unpaired: tuple[str, ...] = ()  # models whose body bending has no MAC partner of the full model's


@dataclass(frozen=True)
class ShapesData:
    cases: tuple[CaseShapes, ...]


def bending_shapes(ctx: Context, v) -> CaseShapes:
    """Body bending 1 of the paper-sized, enriched and full models of ``v`` (each model's MAC
    partner of the full model's mode) on the full model's body grid (both sides of every node
    and attachment point)."""
    r = evaluate(Case(v, (PAPER, ENRICHED), reference=FULL, min_mac=ctx.min_mac), ctx.models)
    full = r.reference
    x = beam_grid(full.model, "body")
    ref_pair = r.comparisons["paper"].pair(BENDING)  # None: the full model has no body bending below the band
    out, unpaired = [], []
    for k in MODELS:
        res = r.results[k]
        i = None if ref_pair is None else ref_pair.reference_index if k == "full" else r.comparisons[k].pair(BENDING).index
        if i is None:
            unpaired.append(k)
            continue
        s = mode_shape(res.model, res.modes, i, body_x=x)
        sup = support_curvature(res.model, res.modes.shapes[:, i], s.factor) if "l1" in v.geometry else None
        ratio = None if sup is None else tuple(float(q) for q in sup["ratio_outside_inside"])
        out.append(BendingShape(k, s.frequency_hz, ratio, s.body.displacement, s.body.curvature))
    return CaseShapes(describe(v), dict(v.geometry), x, tuple(out), tuple(unpaired))


def compute(ctx: Context) -> ShapesData:
    return ShapesData(tuple(bending_shapes(ctx, v) for v in ctx.catalogue.vehicles("shapes", ctx.quick)))


def figures(d: ShapesData) -> list:
    fig, axes = figure(len(d.cases), 2, width=6.2, height=3.6)
    for row, c in enumerate(d.cases):
        for s in c.models:
            lab = f"{MODEL_SHORT[s.model]} {s.frequency_hz:.3f} Hz"
            axes[row, 0].plot(c.x, s.displacement, label=lab, **MODEL_STYLE[s.model])
            if s.ratio_outside_inside is not None:
                lab += f"; |κ| out/in at the supports {abs(s.ratio_outside_inside[0]):.2f}"
            axes[row, 1].plot(c.x, s.curvature, label=lab, **MODEL_STYLE[s.model])
        for col, (q, unit) in enumerate((("displacement", "[-] (unit max)"), ("curvature", "[1/m²]"))):
            ax = axes[row, col]
            mark_attachments(ax, c.geometry)
            ax.axhline(0, color="k", lw=0.4)
            ax.set_xlabel("xc [m] from the body's rear end")
            ax.set_ylabel(f"{q} {unit}")
            ax.set_title(f"{c.vehicle}: body bending 1, {q} — paper-sized vs enriched vs full", fontsize=8)
            ax.grid(alpha=0.3)
            legend(ax, fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)
    return [Figure("shapes_bending1", "Body bending 1 of the headline cases: shape and curvature", png(fig),
                   "Scaled alike (carriage.shapes): unit max |displacement|, body centre up. "
                   "Dash-dotted: suspensions; dotted: bar supports.")]


def tables(d: ShapesData) -> list:
    rows = []
    for c in d.cases:
        for s in c.models:
            r = s.ratio_outside_inside
            rows.append([c.vehicle, MODEL_SHORT[s.model], round(s.frequency_hz, 4)]
                        + ([None, None] if r is None else [round(r[0], 3), round(r[1], 3)]))
        rows += [[c.vehicle, MODEL_SHORT[k], "no MAC partner of the full model's body bending 1", None, None]
                 for k in c.unpaired]
    return [Table("Body bending 1: frequency and the curvature jump at the bar supports",
                  ["case", "model", "frequency [Hz]", "|κ| outside / inside at l2", "at l1"], rows,
                  note="Curvature just outside over just inside the span between the supports: 1 for a smooth "
                       "shape; the full model's jump is the bars' concentrated moment.")]


def findings(d: ShapesData) -> list:
    with_bars = [c for c in d.cases if "l1" in c.geometry and len(c.models) == len(MODELS)]
    if not with_bars:
        return []

    def each(k, spec):
        return ", ".join(f"{format(abs(next(s for s in c.models if s.model == k).ratio_outside_inside[0]), spec)}×"
                         for c in with_bars)

    return [f"Why: with the bars, the body curvature of bending 1 jumps at the supports — |κ| outside / inside "
            f"({', '.join(c.vehicle for c in with_bars)}): full model {each('full', '.1f')}, enriched basis "
            f"{each('enriched', '.1f')}, the paper's one smooth mode {each('paper', '.2f')} — the bars act through "
            "concentrated moments, which one free-free mode cannot draw."]
