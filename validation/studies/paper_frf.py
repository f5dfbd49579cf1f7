"""The paper's FRF figures (Figs. 3–7): the paper-faithful reduced model (solid) and the full
model (dashed, like-for-like) on the plot grid, 0.5–100 Hz, at the paper's speed."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from carriage.frf import track_frf

from ..catalogue import BAR_LENGTHS, K_VALUES, KZ_VALUES, describe, plot_grid
from ..evaluation import FRF_SPEED_KMH
from ..figures import COLOURS, FULL as FULL_STYLE, PAPER as PAPER_STYLE, figure, frf_axes, legend, png
from ..registry import FULL, PAPER
from ..study import FIGURE_ONLY, Context, Figure
from .common import fmt_k, peak

POINT_NAMES = {"body-centre": "body centre", "bogie1": "above bogie 1", "bogie2": "above bogie 2",
               "bar-centre": "bar centre"}


@dataclass(frozen=True)
class Curve:
    """|H| [m/m] of both models at one point of one vehicle, on the figure's grid."""

    label: str
    colour: int
    paper: np.ndarray = field(metadata=FIGURE_ONLY)
    full: np.ndarray = field(metadata=FIGURE_ONLY)


@dataclass(frozen=True)
class Peak:
    """The largest FRF peak 3–30 Hz [Hz] of each model, for one curve."""

    curve: str
    reduced_peak_hz: float
    full_peak_hz: float


@dataclass(frozen=True)
class Panel:
    title: str
    curves: tuple[Curve, ...]
    ncol: int = 1


@dataclass(frozen=True)
class FrfFigureData:
    name: str
    title: str
    freq_hz: np.ndarray = field(metadata=FIGURE_ONLY)
    panels: tuple[Panel, ...] = field(metadata=FIGURE_ONLY)
    peaks: tuple[Peak, ...] = ()
    notes: tuple[str, ...] = ()


def _curves(ctx: Context, f, entries, damped: bool):
    """(curves, peaks) of entries (vehicle, [(point, label, colour), …]): both models' FRFs of a
    vehicle at all its points at once."""
    curves, peaks = [], []
    for v, lines in entries:
        points = [p for p, _, _ in lines]
        H = {}
        for key, spec in (("paper", PAPER), ("full", FULL)):
            m = ctx.models(spec, v)
            H[key] = np.abs(track_frf(m if damped else m.undamped(), f, points, speed_kmh=FRF_SPEED_KMH).response)
        for k, (point, label, colour) in enumerate(lines):
            curves.append(Curve(label, colour, H["paper"][:, k], H["full"][:, k]))
            peaks.append(Peak(f"{describe(v)} {point}", peak(f, H["paper"][:, k])[0], peak(f, H["full"][:, k])[0]))
    return tuple(curves), peaks


def _data(ctx: Context, name: str, title: str, panels, damped: bool, notes=()) -> FrfFigureData:
    """panels: (title, entries, legend columns)."""
    f = plot_grid(ctx.quick)
    out, peaks = [], []
    for ptitle, entries, ncol in panels:
        curves, p = _curves(ctx, f, entries, damped)
        out.append(Panel(ptitle, curves, ncol))
        peaks += p
    return FrfFigureData(name, title, f, tuple(out), tuple(peaks), tuple(notes))


def _points(v, points):
    return [(v, [(p, POINT_NAMES[p], k) for k, p in enumerate(points)])]


def _per_kz(ctx, name, title, points, damped, kzs, K=math.inf) -> FrfFigureData:
    kind = "damped" if damped else "undamped"
    panels = [(f"{kind}, kz = {kz:.0e} N/m, K = {fmt_k(K)}, {FRF_SPEED_KMH:g} km/h",
               _points(ctx.catalogue.abb(kz, K), points), 1) for kz in kzs]
    return _data(ctx, name, title, panels, damped)


def _family(ctx, name, title, family, curve_label) -> FrfFigureData:
    """One panel per kz; in each the damped body-centre FRF of each vehicle of family(kz)."""
    panels = [(f"damped, body centre, kz = {kz:.0e} N/m, {FRF_SPEED_KMH:g} km/h",
               [(v, [("body-centre", curve_label(key), c)]) for c, (key, v) in enumerate(family(kz))], 2)
              for kz in KZ_VALUES]
    return _data(ctx, name, title, panels, True)


def fig3(ctx: Context) -> FrfFigureData:
    cat = ctx.catalogue
    panels = [(f"{t}: undamped displacement FRF, {FRF_SPEED_KMH:g} km/h", _points(cat.variant(var), ["body-centre", "bogie1"]), 1)
              for var, t in (("none", "(a) without ABBs"), ("spring", "(b) ABBs–spring"))]
    return _data(ctx, "fig03_reference_frf", "Fig. 3: reference cases, undamped FRF", panels, False)


def fig4(ctx: Context) -> FrfFigureData:
    return _per_kz(ctx, "fig04_abb_undamped", "Fig. 4: new ABB model, undamped FRF, K = ∞",
                   ["body-centre", "bogie1", "bar-centre"], False, KZ_VALUES)


def fig5(ctx: Context) -> FrfFigureData:
    return _per_kz(ctx, "fig05_abb_damped", "Fig. 5: new ABB model, damped FRF, K = ∞",
                   ["body-centre", "bogie1", "bogie2", "bar-centre"], True, KZ_VALUES[1:3] if ctx.quick else KZ_VALUES)


def fig6(ctx: Context) -> FrfFigureData:
    return _family(ctx, "fig06_fastening_K", "Fig. 6: damped FRF at body centre for K = kx/k",
                   lambda kz: [(K, ctx.catalogue.abb(kz, K)) for K in K_VALUES], lambda K: f"K = {fmt_k(K)}")


def fig7(ctx: Context) -> FrfFigureData:
    d = _family(ctx, "fig07_bar_length", "Fig. 7: damped FRF at body centre for the bar lengths, K = 5",
                lambda kz: [(l, ctx.catalogue.abb(kz, 5.0, l)) for l in BAR_LENGTHS], lambda l: f"l = {l:.2f} m")
    return FrfFigureData(d.name, d.title, d.freq_hz, d.panels, d.peaks,
                         ("Bar lengths other than 5.28 m use modal values integrated from the mode shapes (the "
                          "paper's tables hold for 5.28 m only).",))


def figures(d: FrfFigureData) -> list:
    n = len(d.panels)
    fig, axes = figure((n + 1) // 2, min(n, 2), width=6.0, height=3.8)
    for ax, panel in zip(axes.flat, d.panels):
        for c in panel.curves:
            colour = COLOURS[c.colour % len(COLOURS)]
            ax.plot(d.freq_hz, c.paper, color=colour, label=f"{c.label}, reduced", **PAPER_STYLE)
            ax.plot(d.freq_hz, c.full, color=colour, label=f"{c.label}, full", **FULL_STYLE)
        frf_axes(ax, panel.title)
        legend(ax, loc="lower left", ncol=panel.ncol)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle(d.title + " — reduced (paper-faithful, solid) vs full model (dashed)", fontsize=10)
    return [Figure(d.name, d.title, png(fig))]


def findings(d: FrfFigureData) -> list:
    return list(d.notes)
