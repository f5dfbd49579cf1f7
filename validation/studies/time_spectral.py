"""Exudyn time integration on random tracks against the spectral ride values of the full linear
model (validation.timedomain does the work; one speed per study, so that --jobs runs the speeds
in parallel). Each speed runs REALISATIONS independent track realisations (QUICK_REALISATIONS
with --quick) on the sweep's serial engine; the checks: the mean within the 1.2 % gates, the
whole 95 % interval of the mean within the 1.2 % gates, and each record against the linear model;
whether the spectral value lies inside the interval is reported (docs/model.md §6.6: it is not a
gate, the interval being narrower than the deterministic step and integrator terms)."""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from carriage.frf import track_frf
from carriage.track import track_psd_time

from ..checks import at_most
from ..figures import COLOURS, figure, legend, png
from ..registry import FULL
from ..study import FIGURE_ONLY, Context, Figure, Study, Table
from ..timedomain import DEFAULT_SPEEDS_KMH, INTERVAL_LEVEL, realisations

QUICK = dict(record_s=10.0, discard_s=6.0)  # shorter record for --quick (one speed)
REALISATIONS = 4
QUICK_REALISATIONS = 3
"""Track realisations per speed (seeds 0, 1, …): at least 3, so that the Student-t interval of the
mean (t = 4.30 at 2 degrees of freedom, 3.18 at 3) has a width worth reporting."""
PSD_GRID_HZ = np.geomspace(0.5, 100.0, 3000)


@dataclass(frozen=True)
class TimeData:
    """One speed [km/h]: validation.timedomain.realisations' ``summary`` and ``cases`` (JSON-able;
    ``case``: the first realisation's) and, for the figure, the first record's histories and the
    linear model's spectral acceleration PSD [(m/s²)²/Hz] on PSD_GRID_HZ at each point."""

    speed_kmh: float
    track: str
    case: dict
    cases: list
    summary: dict
    series: dict = field(metadata=FIGURE_ONLY)
    psd: dict = field(metadata=FIGURE_ONLY)

    @property
    def worst_comfort_error(self) -> float:
        """The largest |relative error| of the realisations' mean comfort index."""
        return max(abs(q["comfort"]["mean_rel_error"]) for q in self.summary.values())


def compute(ctx: Context, speed: float) -> TimeData:
    cat = ctx.catalogue
    v = cat.vehicles("time", False)[0]
    lin = ctx.models(FULL, v)
    res = realisations(v, speed, QUICK_REALISATIONS if ctx.quick else REALISATIONS, series=True, track=cat.track,
                       lin=lin, **(QUICK if ctx.quick else {}))
    cases = res["cases"]
    series = cases[0]["series"]
    for c in cases:
        c.pop("series")
    pts = [p for p in ("body-centre", "bar-centre") if p in series["exudyn"]]
    f = PSD_GRID_HZ
    w = 2 * np.pi * f
    H = track_frf(lin, f, pts, speed_kmh=speed).response
    ga = 2 * np.pi * (w**4 * track_psd_time(w, speed, cat.track))[:, None] * np.abs(H) ** 2
    return TimeData(speed, cat.track.name, cases[0], cases, res["summary"], series,
                    {p: ga[:, k] for k, p in enumerate(pts)})


def _interval_error(iv: dict) -> float:
    """The largest |relative difference| from the spectral value over the interval of the mean
    (its mean's with one realisation): the 1.2 % gate then holds at the interval's confidence."""
    ends = [iv["mean"]] if iv["low"] is None else [iv["low"], iv["high"]]
    return max(abs(x / iv["spectral"] - 1) for x in ends)


def checks(d: TimeData, th: dict) -> list:
    t, name, out = th["timedomain"], f"time vs spectral, {d.speed_kmh:g} km/h", []
    for p, qs in d.summary.items():
        for q, what, key in (("rms", "r.m.s. acceleration", "rms_rel"), ("comfort", "comfort index 6·aw", "comfort_rel")):
            iv = qs[q]
            inside = "inside" if iv["spectral_inside"] else "outside"
            out.append(at_most(f"{name}, {p}: {what}, {100 * INTERVAL_LEVEL:g} % interval of the mean of {iv['n']} "
                               "realisations vs spectral (farthest end)", _interval_error(iv), t[key],
                               f"mean {iv['mean']:.5g} in [{iv['low']:.5g}, {iv['high']:.5g}] (width "
                               f"{100 * iv['width_rel']:.3f} %), spectral {iv['spectral']:.5g}, {inside} the interval "
                               f"after the deterministic budget {100 * iv['quadrature']:+.3f} %"))
        worst = max(c["points"][p]["time_vs_linear_rel_rms_error"] for c in d.cases)
        out.append(at_most(f"{name}, {p}: Exudyn vs linear model, relative r.m.s. difference (worst realisation)",
                           worst, t["time_vs_linear_rel"]))
    return out


def tables(d: TimeData) -> list:
    c = d.case
    rows = [[p, r["rms_time"], r["rms_spectral"], round(100 * r["rms_rel_error"], 3), r["comfort_rms_time"],
             r["comfort_spectral"], round(100 * r["comfort_rel_error"], 3), r["comfort_en12299_time"],
             round(100 * r["budget_quadrature"], 3), round(100 * r["budget_transient"], 3),
             round(100 * r["time_vs_linear_rel_rms_error"], 3)] for p, r in c["points"].items()]
    return [Table(f"Time (Exudyn) vs spectral (full linear model), {d.speed_kmh:g} km/h, {c['record_s']:g} s record, "
                  f"step {1e3 * c['step_s']:g} ms, wall {c['wall_s']:.1f} s",
                  ["point", "rms time [m/s²]", "rms spectral", "Δ [%]", "6·aw time", "6·aw spectral", "Δ [%]",
                   "N (EN 12299, 95th pct.)", "budget: quadrature [%]", "budget: transient [%]",
                   "Exudyn vs linear [%]"], rows,
                  note=f"Track: one period of a spectral-representation {d.track} realisation (seed {c['seed']}); "
                       "the budget terms are the deterministic differences the linear model predicts (see "
                       "validation/timedomain.py)."),
            _summary_table(d)]


def _summary_table(d: TimeData) -> Table:
    rows = [[p, q, iv["n"], iv["mean"], iv["low"], iv["high"], round(100 * iv["width_rel"], 3), iv["spectral"],
             round(100 * iv["mean_rel_error"], 3), round(100 * iv["quadrature"], 3), "yes" if iv["spectral_inside"] else "no"]
            for p, qs in d.summary.items() for q, iv in qs.items()]
    walls = [c["wall_s"] for c in d.cases]
    return Table(f"Realisations at {d.speed_kmh:g} km/h: mean and {100 * INTERVAL_LEVEL:g} % interval of the mean "
                 f"against the spectral value (wall {min(walls):.1f}–{max(walls):.1f} s a realisation)",
                 ["point", "quantity", "N", "mean", "interval low", "interval high", "width [%]", "spectral",
                  "mean − spectral [%]", "deterministic budget [%]", "spectral inside"], rows,
                 note="Student-t interval of the mean over independent track realisations (seeds 0, 1, …); "
                      "'spectral inside' compares it after division by 1 + the deterministic budget (the one-period "
                      "harmonic sum against the spectral integral and the step's share, both from the linear "
                      "model). The realisations differ only by their start-up transients (the amplitudes are "
                      "the spectrum's), so the interval is narrow: the generalized-α damping and the solver's "
                      "tolerance, a few 0.01 %, can put the spectral value outside it; the gate is on the "
                      "interval's farthest end.")


def findings(d: TimeData) -> list:
    widths = [iv["width_rel"] for qs in d.summary.values() for iv in qs.values()]
    return [f"Time vs spectral at {d.speed_kmh:g} km/h, {len(d.cases)} track realisations: mean comfort index within "
            f"{100 * d.worst_comfort_error:.3f} % at every point; {100 * INTERVAL_LEVEL:g} % intervals of the mean "
            f"{100 * min(widths):.2f}–{100 * max(widths):.2f} % wide."]


def figures(d: TimeData) -> list:
    """Histories (Exudyn vs lsim) and periodograms vs the spectral PSD at body centre and bars."""
    from scipy.signal import periodogram

    s = d.series
    pts = list(d.psd)
    fig, axes = figure(2, len(pts), width=6.0, height=3.4)
    t, fs = s["t"], s["fs"]
    win = t < t[0] + 1.0
    for k, p in enumerate(pts):
        a, al = s["exudyn"][p], s["linear"][p]
        ax = axes[0, k]
        ax.plot(t[win], a[win], color=COLOURS[0], lw=1.0, label="Exudyn (time integration)")
        ax.plot(t[win], al[win], color=COLOURS[1], ls="--", lw=1.0, label="linear model, lsim")
        ax.plot(t[win], (a - al)[win], color="k", lw=0.8, label="difference")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("vertical acceleration [m/s²]")
        ax.set_title(f"{p}: Exudyn vs linear model, {d.speed_kmh:g} km/h", fontsize=9)
        legend(ax, fontsize=7)
        ax = axes[1, k]
        fp, P = periodogram(a, fs, window="boxcar")
        sel = (fp >= 0.5) & (fp <= 100.0)
        ax.loglog(fp[sel], P[sel], ".", ms=2, color=COLOURS[0], label="Exudyn record, periodogram")
        ax.loglog(PSD_GRID_HZ, d.psd[p], color=COLOURS[1], lw=1.2, label="spectral PSD ω⁴|H|²G, linear model")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("acceleration PSD [(m/s²)²/Hz]")
        ax.set_title(f"{p}: acceleration PSD, time vs frequency domain", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        legend(ax, fontsize=7)
    return [Figure(f"time_{d.speed_kmh:g}kmh", f"Exudyn time history against the linear model, {d.speed_kmh:g} km/h",
                   png(fig), "top: acceleration over 1 s of the record; bottom: periodogram of the whole record (one "
                             "track period, so each bin is one harmonic of the track) against the spectral PSD of the "
                             "full linear model")]


def studies() -> tuple[Study, ...]:
    return tuple(
        Study(f"time-{s:g}", f"Time (Exudyn) vs spectral ride values, {s:g} km/h", functools.partial(compute, speed=s),
              checks, figures, tables, findings, in_quick=s == DEFAULT_SPEEDS_KMH[-1], cost=20,
              speeds=functools.partial(lambda quick, v: (v,), v=s))
        for s in DEFAULT_SPEEDS_KMH)
