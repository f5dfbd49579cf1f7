"""Item 5: Exudyn time integration on a random track against the spectral ride values of the
full linear model (validation.timedomain does the work; one speed per study, so that --jobs
runs the three speeds in parallel)."""

from __future__ import annotations

import functools

import numpy as np

from .. import cases
from ..timedomain import DEFAULT_SPEEDS_KMH, run_case
from ..checks import at_most
from ..figures import COLOURS, figure, legend, png
from ..study import Context, Figure, Result, Table

QUICK = dict(record_s=10.0, discard_s=6.0)  # shorter record for --quick (one speed)


def vehicle():
    """The vehicle's design point (the paper's: the new ABB model, kz = 1 GN/m, K = ∞),
    like-for-like (the full model's parameters)."""
    return cases.catalogue().vehicles("time", False)[0]


def run_speed(ctx: Context, speed: float) -> Result:
    res = Result(f"time-{speed:g}", f"Time vs spectral, {speed:g} km/h")
    th = ctx.thresholds["timedomain"]
    name = f"time vs spectral, {speed:g} km/h"
    case = run_case(vehicle(), speed, series=True, track=cases.catalogue().track,
                    **(QUICK if ctx.quick else {}))  # step: timedomain.STEP
    rows = []
    for p, r in case["points"].items():
        res.checks.append(at_most(f"{name}, {p}: r.m.s. acceleration, time vs spectral", abs(r["rms_rel_error"]),
                                  th["rms_rel"], f"time {r['rms_time']:.5g}, spectral {r['rms_spectral']:.5g} m/s²"))
        res.checks.append(at_most(f"{name}, {p}: comfort index 6·aw, time vs spectral", abs(r["comfort_rel_error"]),
                                  th["comfort_rel"], f"time {r['comfort_rms_time']:.4g}, spectral "
                                                     f"{r['comfort_spectral']:.4g}"))
        res.checks.append(at_most(f"{name}, {p}: Exudyn vs linear model, relative r.m.s. difference",
                                  r["time_vs_linear_rel_rms_error"], th["time_vs_linear_rel"]))
        rows.append([p, r["rms_time"], r["rms_spectral"], round(100 * r["rms_rel_error"], 3), r["comfort_rms_time"],
                     r["comfort_spectral"], round(100 * r["comfort_rel_error"], 3), r["comfort_en12299_time"],
                     round(100 * r["budget_quadrature"], 3), round(100 * r["budget_transient"], 3),
                     round(100 * r["time_vs_linear_rel_rms_error"], 3)])
    res.tables.append(Table(
        f"Time (Exudyn) vs spectral (full linear model), {speed:g} km/h, {case['record_s']:g} s record, "
        f"step {1e3 * case['step_s']:g} ms, wall {case['wall_s']:.1f} s",
        ["point", "rms time [m/s²]", "rms spectral", "Δ [%]", "6·aw time", "6·aw spectral", "Δ [%]",
         "N (EN 12299, 95th pct.)", "budget: quadrature [%]", "budget: transient [%]", "Exudyn vs linear [%]"], rows,
        note="Track: one period of a spectral-representation ORE B176 (low) realisation; the budget terms are "
             "the deterministic differences the linear model predicts (see validation/timedomain.py)."))
    res.figures.append(Figure(f"time_{speed:g}kmh", f"Exudyn time history against the linear model, {speed:g} km/h",
                              _figure(case.pop("series"), speed),
                              "top: acceleration over 1 s of the record; bottom: periodogram of the whole record "
                              "(one track period, so each bin is one harmonic of the track) against the spectral "
                              "PSD of the full linear model"))
    res.data = case
    worst = max(abs(r["comfort_rel_error"]) for r in case["points"].values())
    res.findings.append(f"Time vs spectral at {speed:g} km/h: comfort index within {100 * worst:.3f} % "
                        f"at every point (gate {100 * th['comfort_rel']:g} %).")
    return res


def _figure(series, speed: float) -> bytes:
    """Histories (Exudyn vs lsim) and periodograms vs the spectral PSD at body centre and bars."""
    from scipy.signal import periodogram

    from carriage.frf import track_frf
    from carriage.track import track_psd_time

    lin = cases.full(vehicle())
    pts = [p for p in ("body-centre", "bar-centre") if p in series["exudyn"]]
    fig, axes = figure(2, len(pts), width=6.0, height=3.4)
    t, fs = series["t"], series["fs"]
    win = t < t[0] + 1.0
    f = np.geomspace(0.5, 100.0, 3000)
    w = 2 * np.pi * f
    H = track_frf(lin, f, pts, speed_kmh=speed).response
    Ga_hz = 2 * np.pi * (w**4 * track_psd_time(w, speed, cases.catalogue().track))[:, None] * np.abs(H) ** 2
    for k, p in enumerate(pts):
        a, al = series["exudyn"][p], series["linear"][p]
        ax = axes[0, k]
        ax.plot(t[win], a[win], color=COLOURS[0], lw=1.0, label="Exudyn (time integration)")
        ax.plot(t[win], al[win], color=COLOURS[1], ls="--", lw=1.0, label="linear model, lsim")
        ax.plot(t[win], (a - al)[win], color="k", lw=0.8, label="difference")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("vertical acceleration [m/s²]")
        ax.set_title(f"{p}: Exudyn vs linear model, {speed:g} km/h", fontsize=9)
        legend(ax, fontsize=7)
        ax = axes[1, k]
        fp, P = periodogram(a, fs, window="boxcar")
        sel = (fp >= 0.5) & (fp <= 100.0)
        ax.loglog(fp[sel], P[sel], ".", ms=2, color=COLOURS[0], label="Exudyn record, periodogram")
        ax.loglog(f, Ga_hz[:, k], color=COLOURS[1], lw=1.2, label="spectral PSD ω⁴|H|²G, linear model")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("acceleration PSD [(m/s²)²/Hz]")
        ax.set_title(f"{p}: acceleration PSD, time vs frequency domain", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        legend(ax, fontsize=7)
    return png(fig)


def studies():
    from ..study import Study

    return tuple(
        Study(f"time-{s:g}", f"Time (Exudyn) vs spectral ride values, {s:g} km/h",
              functools.partial(run_speed, speed=s), s == DEFAULT_SPEEDS_KMH[-1], cost=20)
        for s in DEFAULT_SPEEDS_KMH)
