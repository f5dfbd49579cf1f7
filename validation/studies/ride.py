"""Ride values on the ORE B176 (low) track: r.m.s. acceleration and comfort index vs speed,
paper-faithful reduced model (solid) and full model (dashed): the paper's Figs. 9–12; and
the headline comfort-index differences at 178 and 250 km/h."""

from __future__ import annotations


import numpy as np

from carriage.parameters import Variant

from .. import cases
from ..checks import at_most
from ..figures import COLOURS, FULL, PAPER, figure, legend, png
from ..study import Context, Figure, Result, Table
from .common import fmt_k

HEADLINE_SPEEDS = (178.0, 250.0)  # [km/h]
PT = {"body-centre": "body centre", "bogie1": "above bogie 1", "bogie2": "above bogie 2"}


def _curves(res, axes_pair, v, label, colour, speeds, point=0):
    """Plot rms and comfort of v at RIDE_POINTS[point] on (ax_rms, ax_n), both models."""
    rv = cases.ride(cases.paper(v), speeds)
    rf = cases.ride(cases.full(v), speeds)
    for ax, q in zip(axes_pair, ("rms_acceleration", "comfort_index")):
        ax.plot(speeds, getattr(rv, q)[:, point], color=colour, label=f"{label}, reduced", **PAPER)
        ax.plot(speeds, getattr(rf, q)[:, point], color=colour, label=f"{label}, full", **FULL)
    res.data.setdefault("curves", []).append({
        "vehicle": cases.describe(v), "point": cases.RIDE_POINTS[point], "speed_kmh": speeds.tolist(),
        "reduced_rms": rv.rms_acceleration[:, point].tolist(), "reduced_comfort": rv.comfort_index[:, point].tolist(),
        "full_rms": rf.rms_acceleration[:, point].tolist(), "full_comfort": rf.comfort_index[:, point].tolist()})


def _style(ax_pair, title):
    for ax, q in zip(ax_pair, ("r.m.s. acceleration [m/s²]", "comfort index N [-]")):
        ax.set_xlabel("speed [km/h]")
        ax.set_ylabel(q)
        ax.set_xlim(0, 250)
        ax.grid(alpha=0.3)
        ax.set_title(f"{q.split(' [')[0]}: {title}", fontsize=8)


def _finish(res, fig, axes, name, title):
    for ax in axes.flat:
        legend(ax, fontsize=6, ncol=2)
    fig.suptitle(title + " — reduced (paper-faithful, solid) vs full model (dashed), ORE B176 low", fontsize=10)
    res.figures.append(Figure(name, title, png(fig)))


def fig9(ctx, res, speeds):
    fig, axes = figure(2, 2, width=5.6, height=3.4)
    for row, var in enumerate((Variant.NONE, Variant.SPRING)):
        v = cases.variant(var)
        for k in range(3):
            _curves(res, axes[row], v, PT[cases.RIDE_POINTS[k]], COLOURS[k], speeds, k)
        _style(axes[row], cases.describe(v))
    _finish(res, fig, axes, "fig09_ride_reference", "Fig. 9: ABBs–spring model vs without ABBs")


def fig10(ctx, res, speeds):
    fig, axes = figure(1, 2, width=5.6, height=3.6)
    cases_ = [("without ABBs", cases.variant("none")), ("ABBs–spring", cases.variant("spring"))]
    cases_ += [(f"kz = {kz:.0e}", cases.abb(kz)) for kz in cases.KZ_VALUES]
    for c, (lab, v) in enumerate(cases_):
        _curves(res, axes[0], v, lab, COLOURS[c % len(COLOURS)], speeds)
    _style(axes[0], "body centre, new ABB model K = ∞ and the reference cases")
    _finish(res, fig, axes, "fig10_ride_kz", "Fig. 10: new ABB model, K = ∞, four kz, body centre")


def fig11(ctx, res, speeds):
    Ks = (5.0, 2.0, 1.0, 0.5)
    fig, axes = figure(len(Ks), 2, width=5.6, height=3.2)
    for r, K in enumerate(Ks):
        for c, kz in enumerate(cases.KZ_VALUES):
            _curves(res, axes[r], cases.abb(kz, K), f"kz = {kz:.0e}", COLOURS[c], speeds)
        _style(axes[r], f"body centre, K = {fmt_k(K)}")
    _finish(res, fig, axes, "fig11_ride_K", "Fig. 11: new ABB model, K = 5, 2, 1, 0.5, body centre")


def fig12(ctx, res, speeds):
    ls = (5.28, 6.88, 8.48)
    fig, axes = figure(len(ls), 2, width=5.6, height=3.2)
    for r, l in enumerate(ls):
        for c, kz in enumerate(cases.KZ_VALUES):
            _curves(res, axes[r], cases.abb(kz, 0.5, l), f"kz = {kz:.0e}", COLOURS[c], speeds)
        _style(axes[r], f"body centre, K = 0.5, l = {l:.2f} m")
    _finish(res, fig, axes, "fig12_ride_length", "Fig. 12: K = 0.5, bar lengths 5.28, 6.88, 8.48 m, body centre")


def headline(ctx, res):
    """Comfort index at body centre at 178 and 250 km/h: paper's model, converged reduced, full."""
    sp = np.array(HEADLINE_SPEEDS)
    vs = [cases.variant("none"), cases.variant("spring")] + [cases.abb(kz) for kz in cases.KZ_VALUES]
    rows, recs = [], []
    nconv = ctx.thresholds["converged"]["body_modes"]
    for v in vs:
        n_p = cases.ride(cases.paper(v), sp).comfort_index[:, 0]
        n_c = cases.ride(cases.reduced(v, nconv), sp).comfort_index[:, 0]
        full = cases.full(v)
        n_f = cases.ride(full, sp).comfort_index[:, 0]
        if v.variant is Variant.NONE:
            res.checks += _none_checks(ctx, v, sp, nconv, full)
        d = n_p - n_f
        recs.append({"variant": cases.describe(v), "speeds_kmh": sp.tolist(), "paper": n_p.tolist(),
                     "converged": n_c.tolist(), "converged_modes": nconv,
                     "full": n_f.tolist(), "paper_minus_full": d.tolist()})
        for k, s in enumerate(sp):
            rows.append([cases.describe(v), s, round(float(n_p[k]), 4), round(float(n_c[k]), 4),
                         round(float(n_f[k]), 4), round(float(d[k]), 4), round(100 * float(d[k] / n_f[k]), 2)])
    res.data["comfort_difference"] = recs
    res.tables.append(Table("Comfort index N at the body centre (ORE B176 low, EN 12299 Wb)",
                            ["variant", "speed [km/h]", "paper-faithful", f"reduced, {nconv} modes", "full",
                             "paper − full", "paper − full [%]"], rows))


def _none_checks(ctx, v, sp, nconv, full) -> list:
    """Without ABBs the converged reduced model and the full model are the same continuum: their
    ride values at the headline speeds, body centre and above both bogies, must agree."""
    lim = ctx.thresholds["ride"]["none_converged_vs_full_rel"]
    where = f"body centre and above both bogies, {' and '.join(f'{s:g}' for s in sp)} km/h"
    names = {q: f"ride without ABBs, converged reduced (N={nconv}) vs full: {w}, {where}"
             for q, w in (("rms_acceleration", "r.m.s. acceleration"), ("comfort_index", "comfort index"))}
    rc, rf = cases.ride(cases.reduced(v, nconv), sp), cases.ride(full, sp)
    out = []
    for q, n in names.items():
        err = np.abs(getattr(rc, q) / getattr(rf, q) - 1.0)  # (speeds, points)
        k, p = np.unravel_index(np.argmax(err), err.shape)
        out.append(at_most(n, float(err[k, p]), lim, f"largest at {cases.RIDE_POINTS[p]}, {sp[k]:g} km/h"))
    return out


def _speeds(ctx):
    return cases.ride_speeds(ctx.quick)


def ride_reference(ctx: Context) -> Result:
    res = Result("ride", "Ride values")
    sp = _speeds(ctx)
    fig9(ctx, res, sp)
    fig10(ctx, res, sp)
    headline(ctx, res)
    return res


def ride_K(ctx: Context) -> Result:
    res = Result("ride-K", "Ride values vs K")
    fig11(ctx, res, _speeds(ctx))
    return res


def ride_length(ctx: Context) -> Result:
    res = Result("ride-length", "Ride values vs bar length")
    fig12(ctx, res, _speeds(ctx))
    return res
