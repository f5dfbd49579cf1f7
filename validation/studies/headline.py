"""The answer, first: per variant, body bending 1 and the comfort index at the headline speeds of
the paper-faithful model, the enriched basis and the full model, with their errors against the
full model and each reduced model's own estimate of them (made without the full model) — one
case evaluation per variant (validation.evaluation)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..catalogue import describe
from ..evaluation import HEADLINE_SPEEDS_KMH, Case, evaluate
from ..figures import MODEL_STYLE, figure, legend, png
from ..registry import ENRICHED, FULL, PAPER
from ..study import Context, Figure

MODELS = ("paper", "enriched", "full")
MODEL_NAMES = {"paper": "paper's model", "enriched": "enriched basis", "full": "full model"}


@dataclass(frozen=True)
class HeadlineRow:
    """One variant: body bending 1 [Hz] per model (None: no MAC partner), its error against the
    full model, the comfort index at the body centre per model and speed [km/h], its error."""

    variant: str
    dof: dict
    body_bending_hz: dict
    body_bending_error: dict
    speeds_kmh: tuple[float, ...]
    comfort_index: dict
    comfort_error: dict
    body_bending_best: dict = field(default_factory=dict)  # {model: (Hz, MAC)} where unpaired
    body_bending_estimate: dict = field(default_factory=dict)  # {model: estimated |error|} (docs/model.md §2.10)
    comfort_estimate: dict = field(default_factory=dict)  # {model: (estimated |error| per speed)}


@dataclass(frozen=True)
class HeadlineData:
    rows: tuple[HeadlineRow, ...]
    track: str


def case(v, track, min_mac: float) -> Case:
    """The headline case of a vehicle: the paper-faithful model and the enriched basis against the
    full model, comfort index at the headline speeds (also validation.compare's headline)."""
    return Case(v, (PAPER, ENRICHED), reference=FULL, track=track, speeds_kmh=HEADLINE_SPEEDS_KMH, min_mac=min_mac,
                name=describe(v), estimates=True)


def row(ctx: Context, v) -> HeadlineRow:
    r = evaluate(case(v, ctx.catalogue.track, ctx.min_mac), ctx.models)
    n = {k: tuple(r.results[k].ride.comfort_index[:, 0].tolist()) for k in MODELS}
    return HeadlineRow(
        describe(v), {k: r.results[k].n_dof for k in MODELS}, {k: r.body_bending_hz(k) for k in MODELS},
        {k: r.comparisons[k].body_bending_error for k in MODELS[:2]}, HEADLINE_SPEEDS_KMH, n,
        {k: tuple(float(e) for e in r.comparisons[k].comfort_error[:, 0]) for k in MODELS[:2]},
        {k: r.comparisons[k].body_bending_best for k in MODELS[:2] if r.comparisons[k].body_bending_hz is None},
        {k: r.estimates[k].body_bending for k in MODELS[:2] if k in r.estimates},
        {k: tuple(float(e) for e in r.estimates[k].comfort_error[:, 0]) for k in MODELS[:2] if k in r.estimates})


def compute(ctx: Context) -> HeadlineData:
    return HeadlineData(tuple(row(ctx, v) for v in ctx.catalogue.headline(ctx.quick)), ctx.catalogue.track.name)


def figures(d: HeadlineData) -> list:
    """Body bending 1 [Hz] and the comfort index's error against the full model, per variant and model,
    with each reduced model's estimate of that error (± about zero: where the estimate says the
    error lies, drawn without the full model)."""
    rows = [r for r in d.rows if r.body_bending_hz["full"] is not None]
    if not rows:
        return []
    fig, axes = figure(1, 2, width=6.0, height=3.1)
    x, w = np.arange(len(rows)), 0.27
    ax = axes[0, 0]
    for k, m in enumerate(MODELS):
        vals = [np.nan if r.body_bending_hz[m] is None else r.body_bending_hz[m] for r in rows]
        ax.bar(x + (k - 1) * w, vals, w, color=MODEL_STYLE[m]["color"], label=MODEL_NAMES[m])
    ax.set_xticks(x, [r.variant for r in rows], rotation=12, fontsize=7)
    ax.set_ylabel("body bending 1 frequency [Hz]")
    ax.set_title("Body bending 1: paper's model, enriched basis, full model", fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    legend(ax, fontsize=7, loc="upper left")
    ax = axes[0, 1]
    speeds = d.rows[0].speeds_kmh
    xr, n = np.arange(len(d.rows)), 2 * max(len(speeds), 1)
    wr, k = 0.8 / n, 0
    for m, hatch in (("paper", None), ("enriched", "//")):
        for j, s in enumerate(speeds):
            vals = [100 * r.comfort_error[m][j] for r in d.rows]
            pos = xr + (k - n / 2 + 0.5) * wr
            ax.bar(pos, vals, wr, color=MODEL_STYLE[m]["color"], alpha=1.0 - 0.45 * j,
                   hatch=hatch, label=f"{MODEL_NAMES[m]}, {s:g} km/h")
            est = [100 * r.comfort_estimate[m][j] if m in r.comfort_estimate else np.nan for r in d.rows]
            ax.errorbar(pos, np.zeros(len(pos)), yerr=est, fmt="none", ecolor="k", elinewidth=0.8, capsize=2,
                        label="± the model's own error estimate (without the full model)" if k == 0 else None)
            k += 1
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xticks(xr, [r.variant for r in d.rows], rotation=15, fontsize=6)
    ax.set_ylabel("comfort index N, error vs full model [%]")
    ax.set_title(f"Comfort index at the body centre ({d.track}): error against the full model", fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    legend(ax, fontsize=6, loc="lower left")
    return [Figure("headline", "Headline: body bending 1 and the comfort index, paper's model, enriched basis and "
                               "full model", png(fig))]
