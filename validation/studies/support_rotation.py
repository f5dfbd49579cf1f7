"""Fig. 8: rotation of the body section at the bar supports in body bending 1, against bar
length — the paper's free-free shape, and the coupled mode of the reduced model (20 modes) and
of the full model (kz = 1 GN/m, K = 5)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from carriage.beam import FreeFreeModes

from ..catalogue import BAR_LENGTHS
from ..evaluation import BENDING, Case, evaluate
from ..figures import COLOURS, figure, legend, png
from ..registry import FULL, modal
from ..study import Context, Figure, Table

KZ, K = 1e9, 5.0
REDUCED_MODES = 20


@dataclass(frozen=True)
class RotationRow:
    """Support rotation Yc'(l1) [1/m] for bar length l [m] (supports l1, l2 [m]): the free-free
    first mode, and the coupled body bending 1 of the reduced (20 modes) and full models."""

    l: float
    l1: float
    l2: float
    free_free: float
    reduced20: float
    full: float
    veering: str = ""  # a note when the reduced model's bars bounce lies below its body bending


@dataclass(frozen=True)
class RotationData:
    lc: float
    rows: tuple[RotationRow, ...]


def bending_slope_at_supports(model, modes, index: int, l1: float, l2: float) -> float:
    """Symmetric section rotation ½(u'(l1) − u'(l2)) [1/m] of mode ``index`` of ``modes``, with the
    body's deflection scaled to the paper's first free-free shape: u(lc/2) − ½(u(0) + u(lc)) =
    Yc(lc/2) − Yc(0). Model-agnostic (uses body_rows only)."""
    lc = model.geometry["lc"]
    phi = np.real(modes.shapes[:, index])
    ff = FreeFreeModes(lc, 1)
    target = float(ff.shape([0.5 * lc])[0, 0] - ff.shape([0.0])[0, 0])
    u = model.body_rows(np.array([0.0, 0.5 * lc, lc])) @ phi
    scale = target / (u[1] - 0.5 * (u[0] + u[2]))
    h = 1e-4 * lc
    d = model.body_rows(np.array([l1 - h, l1 + h, l2 - h, l2 + h])) @ phi * scale
    return float(0.5 * ((d[1] - d[0]) - (d[3] - d[2])) / (2 * h))


def _row(ctx: Context, l: float, ff: FreeFreeModes) -> RotationRow:
    v = ctx.catalogue.abb(KZ, K, l)
    b = v.bars
    spec = modal(REDUCED_MODES)
    r = evaluate(Case(v, (spec,), reference=FULL, min_mac=ctx.min_mac), ctx.models)
    p = r.comparisons[spec.name].pair(BENDING)
    red, full = r.results[spec.name], r.reference
    s_red = bending_slope_at_supports(red.model, red.modes, p.index, b.l1, b.l2) if p and p.index is not None \
        else float("nan")
    s_full = bending_slope_at_supports(full.model, full.modes, p.reference_index, b.l1, b.l2) if p else float("nan")
    md = red.modes
    note = ""
    if p and p.hz is not None and "bars bounce" in md.labels and md.frequency_hz[md.labels.index("bars bounce")] < p.hz:
        note = (f"l = {l:.2f} m: the bars' bounce ({md.frequency_hz[md.labels.index('bars bounce')]:.2f} Hz) lies below "
                f"the body bending ({p.hz:.2f} Hz, reduced N = {REDUCED_MODES}): the modes have veered, and the coupled "
                "bending shape mixes with the bars' motion.")
    return RotationRow(l, b.l1, b.l2, float(ff.slope([b.l1])[0, 0]), s_red, s_full, note)


def compute(ctx: Context) -> RotationData:
    lc = ctx.catalogue.vehicle.carriage.lc
    ff = FreeFreeModes(lc, 1)
    return RotationData(lc, tuple(_row(ctx, l, ff) for l in BAR_LENGTHS))


def figures(d: RotationData) -> list:
    ff = FreeFreeModes(d.lc, 1)
    x = np.linspace(0.0, d.lc, 400)
    fig, axes = figure(1, 2, width=6.0, height=3.8)
    ax = axes[0, 0]
    ax.plot(x, ff.slope(x)[:, 0], color="k", label="Yc'(xc), free-free bending mode 1")
    for i, r in enumerate(d.rows):
        ax.plot([r.l1, r.l2], ff.slope([r.l1, r.l2])[:, 0], "o", color=COLOURS[i % len(COLOURS)],
                label=f"supports, l = {r.l:.2f} m")
    ax.set_xlabel("position along the body xc [m]")
    ax.set_ylabel("section rotation Yc'(xc) [1/m]")
    ax.set_title("Rotation of the body section, first bending mode (paper normalisation)", fontsize=9)
    ax.grid(alpha=0.3)
    legend(ax, loc="upper right")
    ax = axes[0, 1]
    L = [r.l for r in d.rows]
    ax.plot(L, [r.free_free for r in d.rows], "k-o", label="free-free mode 1 (paper)")
    ax.plot(L, [r.reduced20 for r in d.rows], "-s", color=COLOURS[1], label=f"coupled mode, reduced {REDUCED_MODES} modes")
    ax.plot(L, [r.full for r in d.rows], "--^", color=COLOURS[2], label="coupled mode, full model")
    ax.set_xlabel("bar length l [m]")
    ax.set_ylabel("support rotation Yc'(l1) [1/m]")
    ax.set_title(f"Support rotation vs bar length (coupled: kz = {KZ:.0e} N/m, K = {K:g})", fontsize=9)
    ax.grid(alpha=0.3)
    legend(ax)
    fig.suptitle("Fig. 8 — support-section rotation: paper's mode shape vs coupled modes of both models", fontsize=10)
    return [Figure("fig08_support_rotation", "Fig. 8: rotation of the support sections", png(fig))]


def tables(d: RotationData) -> list:
    rows = [[r.l, round(r.l1, 3), round(r.free_free, 5), round(r.reduced20, 5), round(r.full, 5)] for r in d.rows]
    return [Table("Support rotation Yc'(l1) against bar length [1/m]",
                  ["l [m]", "l1 [m]", "free-free mode 1", f"coupled, reduced {REDUCED_MODES} modes", "coupled, full"],
                  rows, note="Coupled modes scaled to the free-free shape's centre-to-end deflection; rotation is the "
                             "symmetric part ½(u'(l1) − u'(l2)).")]


def findings(d: RotationData) -> list:
    return [r.veering for r in d.rows if r.veering]
