"""Exudyn time integration on a random track against the spectral ride values of the full linear
model (validation.timedomain does the work; one speed per study, so that --jobs runs the speeds
in parallel)."""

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
from ..timedomain import DEFAULT_SPEEDS_KMH, run_case

QUICK = dict(record_s=10.0, discard_s=6.0)  # shorter record for --quick (one speed)
PSD_GRID_HZ = np.geomspace(0.5, 100.0, 3000)


@dataclass(frozen=True)
class TimeData:
    """One speed [km/h]: validation.timedomain.run_case's record (``case``, JSON-able) and, for
    the figure, the record's histories and the linear model's spectral acceleration PSD
    [(m/s²)²/Hz] on PSD_GRID_HZ at each point."""

    speed_kmh: float
    track: str
    case: dict
    series: dict = field(metadata=FIGURE_ONLY)
    psd: dict = field(metadata=FIGURE_ONLY)

    @property
    def worst_comfort_error(self) -> float:
        return max(abs(r["comfort_rel_error"]) for r in self.case["points"].values())


def compute(ctx: Context, speed: float) -> TimeData:
    cat = ctx.catalogue
    v = cat.vehicles("time", False)[0]
    lin = ctx.models(FULL, v)
    case = run_case(v, speed, series=True, track=cat.track, lin=lin, **(QUICK if ctx.quick else {}))
    series = case.pop("series")
    pts = [p for p in ("body-centre", "bar-centre") if p in series["exudyn"]]
    f = PSD_GRID_HZ
    w = 2 * np.pi * f
    H = track_frf(lin, f, pts, speed_kmh=speed).response
    ga = 2 * np.pi * (w**4 * track_psd_time(w, speed, cat.track))[:, None] * np.abs(H) ** 2
    return TimeData(speed, cat.track.name, case, series, {p: ga[:, k] for k, p in enumerate(pts)})


def checks(d: TimeData, th: dict) -> list:
    t, name, out = th["timedomain"], f"time vs spectral, {d.speed_kmh:g} km/h", []
    for p, r in d.case["points"].items():
        out.append(at_most(f"{name}, {p}: r.m.s. acceleration, time vs spectral", abs(r["rms_rel_error"]), t["rms_rel"],
                           f"time {r['rms_time']:.5g}, spectral {r['rms_spectral']:.5g} m/s²"))
        out.append(at_most(f"{name}, {p}: comfort index 6·aw, time vs spectral", abs(r["comfort_rel_error"]),
                           t["comfort_rel"], f"time {r['comfort_rms_time']:.4g}, spectral {r['comfort_spectral']:.4g}"))
        out.append(at_most(f"{name}, {p}: Exudyn vs linear model, relative r.m.s. difference",
                           r["time_vs_linear_rel_rms_error"], t["time_vs_linear_rel"]))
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
                  note=f"Track: one period of a spectral-representation {d.track} realisation; the budget terms are "
                       "the deterministic differences the linear model predicts (see validation/timedomain.py).")]


def findings(d: TimeData) -> list:
    return [f"Time vs spectral at {d.speed_kmh:g} km/h: comfort index within {100 * d.worst_comfort_error:.3f} % at "
            "every point."]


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
