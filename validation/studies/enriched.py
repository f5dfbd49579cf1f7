"""The enriched basis (free-free modes + static corrections) in the report: its error against the
number of DOF beside the modal basis's, and the enriched basis against the full model on every
case of the paper's studies (the gate)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..catalogue import describe, tag
from ..checks import at_most
from ..convergence import Errors, dof_error_curve, error_case, errors
from ..evaluation import BENDING, evaluate
from ..figures import figure, png
from ..registry import ENRICHED, PAPER, modal
from ..study import Context, Figure, Table

QUANTITIES = {"frequency": "worst mode < 30 Hz, relative", "frf": "body-centre FRF relative norm",
              "comfort": "comfort index, max relative error over speed"}
GATE_KEYS = {"frequency": "frequency_rel", "frf": "frf_rel", "comfort": "comfort_rel"}


# --- error against DOF -----------------------------------------------------------------------
@dataclass(frozen=True)
class DofCurves:
    """One vehicle: the errors of the modal and enriched bases against the full model by size,
    and body bending 1 of each (for the table)."""

    vehicle: str
    modal: tuple[Errors, ...]
    enriched: tuple[Errors, ...]
    paper: Errors
    targets: dict  # the gate's limits, drawn on the figure


@dataclass(frozen=True)
class EnrichedData:
    vehicles: tuple[DofCurves, ...]
    default_dof: dict  # vehicle -> the enriched basis's default DOF


def _bending(e: Errors):
    p = next((p for p in e.pairs if p.label == BENDING), None)
    return (None, None) if p is None or p.hz is None else (p.hz, p.error)


def compute(ctx: Context) -> EnrichedData:
    out, dof = [], {}
    th = ctx.thresholds["enriched"]
    for v in ctx.catalogue.vehicles("enriched", ctx.quick):
        lfl = v.like_for_like()
        curves = dof_error_curve(lfl, modal_sizes=(1, 2, 3, 5, 10, 20), comfort=not ctx.quick, track=ctx.catalogue.track,
                                 min_mac=ctx.min_mac, models=ctx.models)
        paper = errors(evaluate(error_case(v, (PAPER,), comfort=False, min_mac=ctx.min_mac), ctx.models), "paper")
        out.append(DofCurves(describe(v), tuple(curves["modal"]), tuple(curves["enriched"]), paper,
                             {k: th[g] for k, g in GATE_KEYS.items()}))
        dof[describe(v)] = ctx.models(ENRICHED, v).n
    return EnrichedData(tuple(out), dof)


def _plot_dof_error(c: DofCurves) -> bytes:
    fig, axes = figure(1, 3, width=4.3, height=4.0)
    for ax, key, name in zip(axes[0], QUANTITIES, ("worst mode < 30 Hz", "body-centre displacement FRF 0.5–30 Hz",
                                                    "comfort index 10–250 km/h")):
        for basis, pts, marker in (("modal", c.modal, "o"), ("enriched", c.enriched, "s")):
            n = np.array([e.n_dof for e in pts], float)
            y = np.array([100 * getattr(e, key) for e in pts], float)
            fin = np.isfinite(y)
            ax.semilogy(n[fin], y[fin], marker=marker, label=f"{basis} basis")
            if np.any(~fin) and key == "frequency":
                ax.semilogy(n[~fin], np.full((~fin).sum(), 100.0), "x", color=ax.lines[-1].get_color(),
                            label=f"{basis}: a mode < 30 Hz missing")
        ax.axhline(100 * c.targets[key], ls="--", color="k", label=f"gate {100 * c.targets[key]:g} %")
        ax.set_xlabel("number of DOF [-]")
        ax.set_ylabel("relative error [%]")
        ax.set_title(name, fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle(f"{c.vehicle}: reduced model vs the full model, error against size", fontsize=10)
    return png(fig)


def figures(d: EnrichedData) -> list:
    return [Figure(f"enriched_dof_error_{tag(c.vehicle)}", f"Error against DOF, modal vs enriched basis — {c.vehicle}",
                   _plot_dof_error(c), "reference: the full model; the dashed lines are the gate's limits")
            for c in d.vehicles]


def _rows(c: DofCurves) -> list:
    named = [("modal, paper-faithful", c.paper)] + [(f"enriched +{e.size} corrections", e) for e in c.enriched] \
        + [(f"modal, N = {e.size}", e) for e in c.modal if e.size == 20]
    rows = []
    for label, e in named:
        hz, err = _bending(e)
        rows.append([label, e.n_dof, None if hz is None else round(hz, 4), None if err is None else round(100 * err, 3),
                     round(100 * e.frequency, 3) if math.isfinite(e.frequency) else "inf", e.unpaired,
                     round(e.frf_acceleration, 4)])
    return rows


def tables(d: EnrichedData) -> list:
    return [Table(f"Enriched and modal bases against the full model — {c.vehicle}",
                  ["model", "DOF", "body bending [Hz]", "error [%]", "worst mode < 30 Hz [%]",
                   "full modes < 30 Hz unpaired", "body-centre acc. FRF rel. norm"], _rows(c)) for c in d.vehicles]


def findings(d: EnrichedData) -> list:
    out = []
    for c in d.vehicles:
        default = next((e for e in c.enriched if e.n_dof == d.default_dof[c.vehicle]), None)
        n20 = next((e for e in c.modal if e.size == 20), None)
        if default is None or _bending(default)[0] is None:
            continue
        hz, err = _bending(default)
        fmt = lambda e: "no MAC partner" if e is None or _bending(e)[1] is None else f"{100 * _bending(e)[1]:+.3f} %"  # noqa: E731
        out.append(f"{c.vehicle}: enriched basis at its default size (+{default.size} corrections, {default.n_dof} "
                   f"DOF): body bending {hz:.4f} Hz, {100 * err:+.3f} % from the full model (modal N = 20, "
                   f"{n20.n_dof if n20 else '—'} DOF: {fmt(n20)}; paper-faithful: {fmt(c.paper)}).")
    return out


# --- the gate: every case ---------------------------------------------------------------------
@dataclass(frozen=True)
class GateRow:
    """One case: the enriched basis (default size) and the paper-sized modal basis against the full
    model; without bars also the modal basis of the enriched basis's size."""

    case: str
    enriched: Errors
    modal: Errors
    same_size: Errors | None = None


@dataclass(frozen=True)
class EnrichedCasesData:
    rows: tuple[GateRow, ...]


def gate_row(ctx: Context, v) -> GateRow:
    """v: a like-for-like vehicle."""
    size = ctx.models(ENRICHED, v).n - 6  # the modal basis of the same size (rigid 2 + 4 bogie coordinates)
    specs = (ENRICHED, modal(1)) + ((modal(size),) if v.variant.value == "none" else ())
    r = evaluate(error_case(v, specs, track=ctx.catalogue.track, min_mac=ctx.min_mac), ctx.models)
    same = errors(r, specs[2].name, size) if len(specs) == 3 else None
    return GateRow(describe(v), errors(r, "enriched"), errors(r, "modal-1", 1), same)


def compute_cases(ctx: Context) -> EnrichedCasesData:
    return EnrichedCasesData(tuple(gate_row(ctx, v) for v in ctx.catalogue.enriched_cases(ctx.quick)))


def cases_checks(d: EnrichedCasesData, th: dict) -> list:
    t = th["enriched"]
    out = []
    for r in d.rows:
        for key, what in QUANTITIES.items():
            out.append(at_most(f"enriched vs full, {r.case}: {what}", getattr(r.enriched, key), t[GATE_KEYS[key]],
                               f"{r.enriched.n_dof} DOF; paper-sized modal basis ({r.modal.n_dof} DOF): "
                               f"{getattr(r.modal, key):.4g}"))
        out.append(at_most(f"enriched vs full, {r.case}: full-model modes < 30 Hz left unpaired", r.enriched.unpaired, 0))
        if r.same_size is not None:  # "no worse than the plain one": against the modal basis of the same size
            for key, what in QUANTITIES.items():
                a, b = getattr(r.enriched, key), getattr(r.same_size, key)
                out.append(at_most(f"without ABBs: enriched minus same-size modal basis, {what}", a - b,
                                   t["no_worse_abs"], f"enriched {a:.4g}, modal with {r.same_size.n_dof} DOF {b:.4g}"))
    return out


def _pct(x: float):
    return round(100 * x, 4) if math.isfinite(x) else "inf"


def cases_tables(d: EnrichedCasesData) -> list:
    rows = [[r.case, r.enriched.n_dof, *(_pct(getattr(r.enriched, k)) for k in QUANTITIES),
             round(100 * r.enriched.frf_acceleration, 3), r.enriched.unpaired, r.modal.n_dof,
             *(_pct(getattr(r.modal, k)) for k in QUANTITIES), _pct(r.modal.frf_acceleration)] for r in d.rows]
    return [Table("Enriched basis (default size) and the paper-sized modal basis against the full model",
                  ["case", "enriched DOF", "worst mode < 30 Hz [%]", "body-centre displacement FRF [%]",
                   "comfort index [%]", "acceleration FRF (not gated) [%]", "unpaired", "modal DOF",
                   "modal: worst mode [%]", "modal: displacement FRF [%]", "modal: comfort [%]",
                   "modal: acceleration FRF [%]"], rows,
                  note="Relative norm of the displacement FRF (0.5–30 Hz, 200 km/h; its norm is dominated by the "
                       "rigid-body range, so the acceleration FRF's norm, which weights the bending range, is shown "
                       "beside it); comfort index over 10–250 km/h. 'inf': a full-model mode below 30 Hz has no "
                       "partner in the model. Part of what remains is the bars' longitudinal inertia, which only the "
                       "full model has (body bending 2: ~0.3 %).")]


def cases_findings(d: EnrichedCasesData) -> list:
    if not d.rows:
        return []
    worst = {k: max(getattr(r.enriched, k) for r in d.rows) for k in QUANTITIES}
    acc = max(r.enriched.frf_acceleration for r in d.rows)
    sizes = sorted({r.enriched.n_dof for r in d.rows})
    return [f"Enriched basis at its default size ({' or '.join(map(str, sizes))} DOF) on {len(d.rows)} cases against "
            f"the full model: worst mode below 30 Hz {100 * worst['frequency']:.3f} %, body-centre displacement FRF "
            f"{100 * worst['frf']:.3f} %, comfort index {100 * worst['comfort']:.3f} %; acceleration FRF, not gated: "
            f"up to {100 * acc:.2f} %."]
