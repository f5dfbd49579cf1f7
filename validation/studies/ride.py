"""Ride values on the run's track: r.m.s. acceleration and comfort index against speed, the
paper-faithful reduced model (solid) and the full model (dashed) — the paper's Figs. 9–12 —
and the comfort index at the headline speeds (paper-faithful, converged reduced, full), with
the check that without bars the converged reduced model and the full model agree."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..catalogue import KZ_VALUES, RIDE_POINTS, SHORT_BAR_LENGTHS, describe, ride_speeds
from ..checks import at_most
from ..evaluation import HEADLINE_SPEEDS_KMH, Case, Comparison, evaluate
from ..figures import COLOURS, FULL as FULL_STYLE, PAPER as PAPER_STYLE, figure, legend, png
from ..registry import FULL, PAPER, modal
from ..study import Context, Figure, Table
from .common import fmt_k

PT = {"body-centre": "body centre", "bogie1": "above bogie 1", "bogie2": "above bogie 2"}


@dataclass(frozen=True)
class RideCurve:
    """Ride values [m/s², -] against the figure's speeds of one vehicle at one point, both models."""

    vehicle: str
    point: str
    label: str
    colour: int
    reduced_rms: tuple[float, ...]
    reduced_comfort: tuple[float, ...]
    full_rms: tuple[float, ...]
    full_comfort: tuple[float, ...]


@dataclass(frozen=True)
class RidePanel:
    title: str
    curves: tuple[RideCurve, ...]


@dataclass(frozen=True)
class RideFigure:
    name: str
    title: str
    track: str
    speeds_kmh: tuple[float, ...]
    panels: tuple[RidePanel, ...]  # one row of (r.m.s., comfort) axes each


@dataclass(frozen=True)
class ComfortRow:
    """Comfort index at the body centre at the headline speeds [km/h]."""

    variant: str
    speeds_kmh: tuple[float, ...]
    paper: tuple[float, ...]
    converged: tuple[float, ...]
    full: tuple[float, ...]
    converged_modes: int


@dataclass(frozen=True)
class Agreement:
    """The largest |relative difference| of a ride value between two models, and where."""

    quantity: str
    error: float
    point: str
    speed_kmh: float


@dataclass(frozen=True)
class RideData:
    figures: tuple[RideFigure, ...]
    comfort: tuple[ComfortRow, ...] = ()
    none_converged_vs_full: tuple[Agreement, ...] = ()
    converged_modes: int = 0


def _panel(ctx: Context, speeds, title: str, entries, done: dict) -> RidePanel:
    """entries: (vehicle, point index, label, colour); ``done``: evaluations by vehicle (each once)."""
    curves = []
    for v, k, label, colour in entries:
        if v not in done:
            done[v] = evaluate(Case(v, (PAPER,), reference=FULL, track=ctx.catalogue.track, speeds_kmh=speeds,
                                    ride_points=RIDE_POINTS, min_mac=ctx.min_mac), ctx.models)
        red, full = done[v].results["paper"].ride, done[v].reference.ride
        curves.append(RideCurve(describe(v), RIDE_POINTS[k], label, colour,
                                *(tuple(getattr(x, q)[:, k].tolist()) for x in (red, full)
                                  for q in ("rms_acceleration", "comfort_index"))))
    return RidePanel(title, tuple(curves))


def _figure(ctx, name, title, panels) -> RideFigure:
    speeds = tuple(ride_speeds(ctx.quick).tolist())
    done: dict = {}
    return RideFigure(name, title, ctx.catalogue.track.name, speeds,
                      tuple(_panel(ctx, speeds, t, e, done) for t, e in panels))


def fig9(ctx: Context) -> RideFigure:
    cat = ctx.catalogue
    panels = [(describe(v), [(v, k, PT[RIDE_POINTS[k]], k) for k in range(3)])
              for v in (cat.variant("none"), cat.variant("spring"))]
    return _figure(ctx, "fig09_ride_reference", "Fig. 9: ABBs–spring model vs without ABBs", panels)


def fig10(ctx: Context) -> RideFigure:
    cat = ctx.catalogue
    named = [("without ABBs", cat.variant("none")), ("ABBs–spring", cat.variant("spring"))]
    named += [(f"kz = {kz:.0e}", cat.abb(kz, math.inf)) for kz in KZ_VALUES]
    panels = [("body centre, new ABB model K = ∞ and the reference cases",
               [(v, 0, lab, c) for c, (lab, v) in enumerate(named)])]
    return _figure(ctx, "fig10_ride_kz", "Fig. 10: new ABB model, K = ∞, four kz, body centre", panels)


def comfort_rows(ctx: Context, converged: int) -> tuple[ComfortRow, ...]:
    """Comfort index at the body centre at the headline speeds: paper-faithful, N = converged, full."""
    cat = ctx.catalogue
    rows = []
    for v in [cat.variant("none"), cat.variant("spring")] + [cat.abb(kz, math.inf) for kz in KZ_VALUES]:
        spec = modal(converged)
        r = evaluate(Case(v, (PAPER, spec), reference=FULL, track=cat.track, speeds_kmh=HEADLINE_SPEEDS_KMH,
                          min_mac=ctx.min_mac), ctx.models)
        n = {k: tuple(r.results[k].ride.comfort_index[:, 0].tolist()) for k in ("paper", spec.name, "full")}
        rows.append(ComfortRow(describe(v), HEADLINE_SPEEDS_KMH, n["paper"], n[spec.name], n["full"], converged))
    return tuple(rows)


def none_agreement(ctx: Context, converged: int) -> tuple[Agreement, ...]:
    """Without bars the converged reduced model and the full model are the same continuum: their
    ride values at the headline speeds, body centre and above both bogies."""
    spec = modal(converged)
    r = evaluate(Case(ctx.catalogue.variant("none"), (spec,), reference=FULL, track=ctx.catalogue.track,
                      speeds_kmh=HEADLINE_SPEEDS_KMH, ride_points=RIDE_POINTS, min_mac=ctx.min_mac), ctx.models)
    return agreements(r.comparisons[spec.name], HEADLINE_SPEEDS_KMH)


def agreements(c: Comparison, speeds_kmh) -> tuple[Agreement, ...]:
    """The largest |relative error| of r.m.s. acceleration and of comfort index over the speeds and
    the ride points (RIDE_POINTS) of a comparison, and where."""
    out = []
    for q, err in (("r.m.s. acceleration", c.rms_error), ("comfort index", c.comfort_error)):
        k, p = np.unravel_index(np.nanargmax(np.abs(err)), err.shape)
        out.append(Agreement(q, float(abs(err[k, p])), RIDE_POINTS[p], float(speeds_kmh[k])))
    return tuple(out)


def compute_reference(ctx: Context) -> RideData:
    n = ctx.thresholds["converged"]["body_modes"]
    return RideData((fig9(ctx), fig10(ctx)), comfort_rows(ctx, n), none_agreement(ctx, n), n)


def compute_K(ctx: Context) -> RideData:
    cat = ctx.catalogue
    panels = [(f"body centre, K = {fmt_k(K)}", [(cat.abb(kz, K), 0, f"kz = {kz:.0e}", c) for c, kz in enumerate(KZ_VALUES)])
              for K in (5.0, 2.0, 1.0, 0.5)]
    return RideData((_figure(ctx, "fig11_ride_K", "Fig. 11: new ABB model, K = 5, 2, 1, 0.5, body centre", panels),))


def compute_length(ctx: Context) -> RideData:
    cat = ctx.catalogue
    panels = [(f"body centre, K = 0.5, l = {l:.2f} m",
               [(cat.abb(kz, 0.5, l), 0, f"kz = {kz:.0e}", c) for c, kz in enumerate(KZ_VALUES)])
              for l in SHORT_BAR_LENGTHS]
    return RideData((_figure(ctx, "fig12_ride_length", "Fig. 12: K = 0.5, bar lengths 5.28, 6.88, 8.48 m, body "
                                                       "centre", panels),))


def checks(d: RideData, th: dict) -> list:
    lim = th["ride"]["none_converged_vs_full_rel"]
    where = f"body centre and above both bogies, {' and '.join(f'{s:g}' for s in HEADLINE_SPEEDS_KMH)} km/h"
    return [at_most(f"ride without ABBs, converged reduced (N={d.converged_modes}) vs full: {a.quantity}, {where}",
                    a.error, lim, f"largest at {a.point}, {a.speed_kmh:g} km/h") for a in d.none_converged_vs_full]


def figures(d: RideData) -> list:
    out = []
    for f in d.figures:
        n = len(f.panels)
        fig, axes = figure(n, 2, width=5.6, height={1: 3.6, 2: 3.4}.get(n, 3.2))
        for row, panel in zip(axes, f.panels):
            for c in panel.curves:
                colour = COLOURS[c.colour % len(COLOURS)]
                for ax, red, full in ((row[0], c.reduced_rms, c.full_rms), (row[1], c.reduced_comfort, c.full_comfort)):
                    ax.plot(f.speeds_kmh, red, color=colour, label=f"{c.label}, reduced", **PAPER_STYLE)
                    ax.plot(f.speeds_kmh, full, color=colour, label=f"{c.label}, full", **FULL_STYLE)
            for ax, q in zip(row, ("r.m.s. acceleration [m/s²]", "comfort index N [-]")):
                ax.set_xlabel("speed [km/h]")
                ax.set_ylabel(q)
                ax.set_xlim(0, 250)
                ax.grid(alpha=0.3)
                ax.set_title(f"{q.split(' [')[0]}: {panel.title}", fontsize=8)
        for ax in axes.flat:
            legend(ax, fontsize=6, ncol=2)
        fig.suptitle(f"{f.title} — reduced (paper-faithful, solid) vs full model (dashed), {f.track}", fontsize=10)
        out.append(Figure(f.name, f.title, png(fig)))
    return out


def tables(d: RideData) -> list:
    if not d.comfort:
        return []
    rows = []
    for r in d.comfort:
        for k, s in enumerate(r.speeds_kmh):
            diff = r.paper[k] - r.full[k]
            rows.append([r.variant, s, round(r.paper[k], 4), round(r.converged[k], 4), round(r.full[k], 4),
                         round(diff, 4), round(100 * diff / r.full[k], 2)])
    return [Table("Comfort index N at the body centre (EN 12299 Wb)",
                  ["variant", "speed [km/h]", "paper-faithful", f"reduced, {d.converged_modes} modes", "full",
                   "paper − full", "paper − full [%]"], rows)]
