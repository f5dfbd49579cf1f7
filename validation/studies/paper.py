"""Item 1–2 of the harness: the paper's studies with the paper-faithful reduced model, the
full model (like-for-like parameters) overlaid. Figures mirror the paper's Figs. 3–8."""

from __future__ import annotations

import math

import numpy as np

from carriage.beam import FreeFreeModes
from carriage.parameters import Variant
from carriage.reference import PAPER_FREQUENCIES_HZ
from carriage.pairing import pair_modes

from .. import cases
from ..checks import at_most, missing
from ..figures import COLOURS, FULL, PAPER, figure, frf_axes, legend, png
from ..study import Context, Figure, Result, Table
from .common import fmt_k, peak, rel

POINT_NAMES = {"body-centre": "body centre", "bogie1": "above bogie 1", "bogie2": "above bogie 2",
               "bar-centre": "bar centre"}
# The paper prints one value per nearly degenerate bogie pair; it is the in-phase member's
# (6.656 vs 6.66 Hz, while the anti-phase one is 6.705 Hz).
PAPER_LABEL = {"carriage body bounce": "carriage body bounce", "carriage body pitch": "carriage body pitch",
               "bogie bounce in phase": "bogie bounce", "bogie pitch in phase": "bogie pitch",
               "carriage body bending 1": "carriage body bending 1"}


def _pairing(ctx):
    p = ctx.thresholds["pairing"]
    return dict(min_mac=p["min_mac"])


# --- mode tables -------------------------------------------------------------------------
def modes_study(ctx: Context) -> Result:
    res = Result("modes", "Mode tables")
    tol = ctx.thresholds["paper"]["frequency_rel"]
    vehicles = [cases.variant("none"), cases.variant("spring")]
    vehicles += [cases.abb(kz) for kz in (cases.KZ_VALUES[2:3] if ctx.quick else cases.KZ_VALUES)]
    res.data["variants"] = {}
    for v in vehicles:
        red = cases.paper(v)
        md = cases.modes(red)
        ref = PAPER_FREQUENCIES_HZ.get(v.variant.value, {})
        full = cases.full(v)
        below = 1.2 * float(md.frequency_hz.max()) if md.frequency_hz.max() < 30 else 30.0
        fpair = {p.j: p for p in pair_modes(full, cases.modes(full), red, md, below_hz=below, **_pairing(ctx))}
        rows, recs = [], []
        for j, (f, lab) in enumerate(zip(md.frequency_hz, md.labels)):
            if f > 30.0:
                continue
            pf = ref.get(PAPER_LABEL.get(lab, ""), None)
            p = fpair.get(j)
            rows.append([lab, round(float(f), 4), pf, None if pf is None else round(100 * rel(f, pf), 3),
                         None if p is None else round(p.freq_a, 4), None if p is None else round(p.mac, 3),
                         None if p is None else round(100 * rel(p.freq_a, f), 3)])
            recs.append({"label": lab, "reduced_hz": float(f), "paper_hz": pf,
                         "full_hz": None if p is None else p.freq_a, "mac": None if p is None else p.mac})
            if pf is not None:
                res.checks.append(at_most(f"reduced vs paper: {cases.describe(v)}, {lab}",
                                          abs(rel(f, pf)), tol, "relative frequency error"))
                res.checks.append(at_most(f"reduced vs paper to the printed digits: {cases.describe(v)}, {lab}",
                                          abs(f - pf), ctx.thresholds["paper"]["printed_half_unit_hz"],
                                          f"|f − f_paper| [Hz]: {f:.4f} vs {pf}"))
        found = {PAPER_LABEL.get(lab) for f, lab in zip(md.frequency_hz, md.labels) if f <= 30.0}
        for label, pf in ref.items():  # a paper value without a mode of ours fails, never vanishes
            if label not in found:
                res.checks.append(missing(f"reduced vs paper: {cases.describe(v)}, {label}", tol,
                                          f"no mode of the reduced model is labelled as the paper's {label!r}"))
        res.tables.append(Table(
            f"Undamped modes below 30 Hz — {cases.describe(v)}",
            ["mode", "reduced, paper-faithful [Hz]", "paper [Hz]", "Δ vs paper [%]", "full model [Hz]",
             "MAC", "full − reduced [%]"], rows))
        res.data["variants"][cases.describe(v)] = recs
    relchecks = [c for c in res.checks if "printed digits" not in c.name]
    worst = max((c.value for c in relchecks if c.value is not None), default=float("nan"))
    worst_hz = max((c.value for c in res.checks if "printed digits" in c.name and c.value is not None),
                   default=float("nan"))
    res.findings.append(f"Paper-faithful reduced model reproduces the paper's reported frequencies to "
                        f"{100 * worst:.2f} % at worst ({len(relchecks)} values; gate {100 * tol:.1f} %), i.e. to "
                        f"{worst_hz:.4f} Hz: within the rounding of the paper's two printed decimals.")
    return res


# --- FRF figures ---------------------------------------------------------------------------
def _frf_curves(ax, v, points, f, damped, colours, label_prefix, res, acc=False):
    red = cases.paper(v)
    H = cases.frf(red, f, points, damped=damped, acceleration=acc)
    Hf = cases.frf(cases.full(v), f, points, damped=damped, acceleration=acc)
    peaks = []
    for k, pt in enumerate(points):
        name = f"{label_prefix}{POINT_NAMES.get(pt, pt)}"
        ax.plot(f, np.abs(H[:, k]), color=colours[k], label=f"{name}, reduced", **PAPER)
        ax.plot(f, np.abs(Hf[:, k]), color=colours[k], label=f"{name}, full", **FULL)
        peaks.append({"curve": f"{cases.describe(v)} {pt}", "reduced_peak_hz": peak(f, H[:, k])[0],
                      "full_peak_hz": peak(f, Hf[:, k])[0]})
    return peaks


def _fig_per_kz(ctx, res, name, title, points, damped, kzs, K=math.inf):
    f = cases.plot_grid(ctx.quick)
    n = len(kzs)
    fig, axes = figure((n + 1) // 2, min(n, 2), width=6.0, height=3.8)
    data = []
    for ax, kz in zip(axes.flat, kzs):
        v = cases.abb(kz, K)
        data += _frf_curves(ax, v, points, f, damped, COLOURS, "", res)
        frf_axes(ax, f"{'damped' if damped else 'undamped'}, kz = {kz:.0e} N/m, K = {fmt_k(K)}, 200 km/h")
        legend(ax, loc="lower left")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle(title + " — reduced (paper-faithful, solid) vs full model (dashed)", fontsize=10)
    res.figures.append(Figure(name, title, png(fig)))
    res.data.setdefault("peaks", []).extend(data)


def fig3(ctx: Context) -> Result:
    res = Result("fig3", "Fig. 3")
    f = cases.plot_grid(ctx.quick)
    fig, axes = figure(1, 2, width=6.0, height=3.8)
    for ax, var, tag in zip(axes.flat, (Variant.NONE, Variant.SPRING), ("(a) without ABBs", "(b) ABBs–spring")):
        peaks = _frf_curves(ax, cases.variant(var), ["body-centre", "bogie1"], f, False, COLOURS, "", res)
        res.data.setdefault("peaks", []).extend(peaks)
        frf_axes(ax, f"{tag}: undamped displacement FRF, 200 km/h")
        legend(ax, loc="lower left")
    fig.suptitle("Fig. 3 — reduced (paper-faithful, solid) vs full model (dashed)", fontsize=10)
    res.figures.append(Figure("fig03_reference_frf", "Fig. 3: reference cases, undamped FRF", png(fig)))
    return res


def fig4(ctx: Context) -> Result:
    res = Result("fig4", "Fig. 4")
    _fig_per_kz(ctx, res, "fig04_abb_undamped", "Fig. 4: new ABB model, undamped FRF, K = ∞",
                ["body-centre", "bogie1", "bar-centre"], False, cases.KZ_VALUES)
    return res


def fig5(ctx: Context) -> Result:
    res = Result("fig5", "Fig. 5")
    kzs = cases.KZ_VALUES[1:3] if ctx.quick else cases.KZ_VALUES
    _fig_per_kz(ctx, res, "fig05_abb_damped", "Fig. 5: new ABB model, damped FRF, K = ∞",
                ["body-centre", "bogie1", "bogie2", "bar-centre"], True, kzs)
    return res


def _fig_family(ctx, res, name, title, family, curve_label):
    """One panel per kz; in each, damped body-centre FRF for each vehicle of family(kz)."""
    f = cases.plot_grid(ctx.quick)
    fig, axes = figure(2, 2, width=6.0, height=3.8)
    for ax, kz in zip(axes.flat, cases.KZ_VALUES):
        for c, (key, v) in enumerate(family(kz)):
            H = cases.frf(cases.paper(v), f, ["body-centre"])[:, 0]
            Hf = cases.frf(cases.full(v), f, ["body-centre"])[:, 0]
            ax.plot(f, np.abs(H), color=COLOURS[c % len(COLOURS)], label=f"{curve_label(key)}, reduced", **PAPER)
            ax.plot(f, np.abs(Hf), color=COLOURS[c % len(COLOURS)], label=f"{curve_label(key)}, full", **FULL)
            res.data.setdefault("peaks", []).append({"curve": cases.describe(v), "reduced_peak_hz": peak(f, H)[0],
                                                     "full_peak_hz": peak(f, Hf)[0]})
        frf_axes(ax, f"damped, body centre, kz = {kz:.0e} N/m, 200 km/h")
        legend(ax, loc="lower left", ncol=2)
    fig.suptitle(title + " — reduced (paper-faithful, solid) vs full model (dashed)", fontsize=10)
    res.figures.append(Figure(name, title, png(fig)))


def fig6(ctx: Context) -> Result:
    res = Result("fig6", "Fig. 6")
    _fig_family(ctx, res, "fig06_fastening_K", "Fig. 6: damped FRF at body centre for K = kx/k",
                lambda kz: [(K, cases.abb(kz, K)) for K in cases.K_VALUES], lambda K: f"K = {fmt_k(K)}")
    return res


def fig7(ctx: Context) -> Result:
    res = Result("fig7", "Fig. 7")
    _fig_family(ctx, res, "fig07_bar_length", "Fig. 7: damped FRF at body centre for the bar lengths, K = 5",
                lambda kz: [(l, cases.abb(kz, 5.0, l)) for l in cases.BAR_LENGTHS], lambda l: f"l = {l:.2f} m")
    res.findings.append("Bar lengths other than 5.28 m use modal values integrated from the mode shapes "
                        "(the paper's tables hold for 5.28 m only).")
    return res


# --- support rotation ----------------------------------------------------------------------
def bending_slope_at_supports(model, index: int, l1: float, l2: float) -> float:
    """Symmetric section rotation ½(u'(l1) − u'(l2)) [1/m] of mode ``index``, with the body's
    deflection scaled to the paper's first free-free shape: u(lc/2) − ½(u(0) + u(lc)) =
    Yc(lc/2) − Yc(0). Model-agnostic (uses body_rows only)."""
    lc = model.geometry["lc"]
    phi = np.real(cases.modes(model).shapes[:, index])
    ff = FreeFreeModes(lc, 1)
    target = float(ff.shape([0.5 * lc])[0, 0] - ff.shape([0.0])[0, 0])
    u = model.body_rows(np.array([0.0, 0.5 * lc, lc])) @ phi
    scale = target / (u[1] - 0.5 * (u[0] + u[2]))
    h = 1e-4 * lc
    d = model.body_rows(np.array([l1 - h, l1 + h, l2 - h, l2 + h])) @ phi * scale
    return float(0.5 * ((d[1] - d[0]) - (d[3] - d[2])) / (2 * h))


def fig8(ctx: Context) -> Result:
    res = Result("fig8", "Fig. 8")
    c = cases.catalogue().vehicle.carriage
    ff = FreeFreeModes(c.lc, 1)
    x = np.linspace(0.0, c.lc, 400)
    fig, axes = figure(1, 2, width=6.0, height=3.8)
    ax = axes[0, 0]
    ax.plot(x, ff.slope(x)[:, 0], color="k", label="Yc'(xc), free-free bending mode 1")
    rows = []
    kz, K = 1e9, 5.0
    red_s, full_s = [], []
    for i, l in enumerate(cases.BAR_LENGTHS):
        v = cases.abb(kz, K, l)
        l1, l2 = v.bars.l1, v.bars.l2
        col = COLOURS[i % len(COLOURS)]
        ax.plot([l1, l2], ff.slope([l1, l2])[:, 0], "o", color=col, label=f"supports, l = {l:.2f} m")
        y_ff = float(ff.slope([l1])[0, 0])
        red = cases.reduced(v, 20)
        s_red = bending_slope_at_supports(red, cases.modes(red).find("carriage body bending 1"), l1, l2)
        full = cases.full(v)
        s_full = bending_slope_at_supports(full, cases.modes(full).find("carriage body bending 1"), l1, l2)
        red_s.append(s_red)
        full_s.append(s_full)
        mr = cases.modes(red)
        if "bars bounce" in mr.labels and mr.frequency_hz[mr.find("bars bounce")] < \
                mr.frequency_hz[mr.find("carriage body bending 1")]:
            res.findings.append(
                f"l = {l:.2f} m: the bars' bounce ({mr.frequency_hz[mr.find('bars bounce')]:.2f} Hz) lies below the "
                f"body bending ({mr.frequency_hz[mr.find('carriage body bending 1')]:.2f} Hz, reduced N = 20): the "
                f"modes have veered, and the coupled bending shape mixes with the bars' motion.")
        rows.append([l, round(l1, 3), round(y_ff, 5), round(s_red, 5), round(s_full, 5)])
    ax.set_xlabel("position along the body xc [m]")
    ax.set_ylabel("section rotation Yc'(xc) [1/m]")
    ax.set_title("Rotation of the body section, first bending mode (paper normalisation)", fontsize=9)
    ax.grid(alpha=0.3)
    legend(ax, loc="upper right")
    ax = axes[0, 1]
    L = np.array(cases.BAR_LENGTHS)
    ax.plot(L, [r[2] for r in rows], "k-o", label="free-free mode 1 (paper)")
    ax.plot(L, red_s, "-s", color=COLOURS[1], label="coupled mode, reduced 20 modes")
    ax.plot(L, full_s, "--^", color=COLOURS[2], label="coupled mode, full model")
    ax.set_xlabel("bar length l [m]")
    ax.set_ylabel("support rotation Yc'(l1) [1/m]")
    ax.set_title(f"Support rotation vs bar length (coupled: kz = {kz:.0e} N/m, K = {K:g})", fontsize=9)
    ax.grid(alpha=0.3)
    legend(ax)
    fig.suptitle("Fig. 8 — support-section rotation: paper's mode shape vs coupled modes of both models", fontsize=10)
    res.figures.append(Figure("fig08_support_rotation", "Fig. 8: rotation of the support sections", png(fig)))
    res.tables.append(Table("Support rotation Yc'(l1) against bar length [1/m]",
                            ["l [m]", "l1 [m]", "free-free mode 1", "coupled, reduced 20 modes", "coupled, full"],
                            rows, note="Coupled modes scaled to the free-free shape's centre-to-end deflection; "
                                       "rotation is the symmetric part ½(u'(l1) − u'(l2))."))
    res.data["support_rotation"] = [dict(zip(["l", "l1", "free_free", "reduced20", "full"], r)) for r in rows]
    return res
