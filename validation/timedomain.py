"""Time domain against the linear model and the spectral ride values: the full (Exudyn) model.

For each speed V a spectral-representation track (carriage.track.random_track) of period
L = V·record_s is generated for the band 0.5–100 Hz at that speed; the full model runs
``discard_s + record_s`` seconds on it (models.simulate, profile faded in over ``fade``
seconds), and two comparisons are made on the last ``record_s`` seconds, exactly one
period of the track:

1. time vs linear: the Exudyn acceleration history against the response of the same mesh's
   linear model (models.build_linear) to the same, faded, input from rest (lsim): this
   tests the time integration and the linearisation, and includes the start-up transient;
2. time vs spectral: plain r.m.s. and the Wb-weighted r.m.s. (×6: the quantity spectral
   N = 6 aw estimates) against carriage.ride.spectral_ride on the linear model. EN 12299's
   N = 6·a95 (95th percentile of 5-s window r.m.s. values) is reported alongside: it is a
   different statistic (above the r.m.s. of the windows), so it is not what 6 aw predicts.

Why a periodic track and one period: the mean square of a steady-state linear response over
one period is Σ_k |H(ω_k)|² S(Ω_k) ΔΩ for every seed (no statistical error); a finite record
of a Gaussian process would have a relative standard error of the mean square of about
1/√(B T) (B ≈ πζf: the bandwidth of the response's dominant peak): over 25 s, 0.35 for the
body's bounce (ζ = 0.09 at 1.15 Hz), i.e. ~17 % on the r.m.s., and 0.5 for the bars' bounce
(ζ = 0.0025 at 22.5 Hz) — useless for a 3 % check, or it would need hours of simulated
record. What remains is deterministic and is reported as two budget terms, from the linear
model alone:
- "quadrature": the one-period sum against the spectral integral (harmonic spacing
  Δf = 1/record_s against each peak's half-width ζf; error ≈ 2 e^{−2π ζf/Δf} of the peak's
  share);
- "transient": the linear response from rest against the steady state over the record
  (start-up decay e^{−ζωt} of the lightly damped modes, t ≥ discard_s).

Measured (new ABB model, kz = 1 GN/m, K = ∞, default mesh; 100/160/250 km/h, 25 s records
after 15 s, step STEP = 2⁻¹³ s): time vs spectral within 0.005 % (r.m.s. and 6 aw) at all four
points, budget terms ≤ 0.003 %; Exudyn vs linear ≤ 0.05 % on the body, 0.03/0.28/0.23 % at the
bar centre. The bar-centre figure is the integrator's period error (ωh)²/12 at the bars'
bounce (22.5 Hz) amplified by its resonance (1/2ζ = 200); it converges at second order
(250 km/h: 2.9/0.8/0.2 % at h = 0.5/0.25/0.125 ms; at 0.25 ms it reached 1.11 % at 160 km/h).
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from carriage.cli import (add_track_argument, add_vehicle_arguments, check_output_file, parse_value_list, run,
                          track_from_args, vehicle_from_args)
from carriage.comfort import wb_weight
from carriage.limits import MAX_SPEED_KMH, MAX_SPEEDS, MAX_TIME_STEPS
from carriage.linear import POINTS
from carriage.ride import lsim_response, spectral_ride, steady_state_response, time_ride
from carriage.track import random_track, track_spectrum
from carriage.validate import integer, non_negative, number, parse_float, positive

DEFAULT_SPEEDS_KMH = (100.0, 160.0, 250.0)
STEP = 2.0**-13
"""Time step of these comparisons [s] (0.122 ms, exact in binary). The integrator reproduces
the FRF at the warped frequency ω(1 + (ωh)²/12); near a lightly damped peak the response
changes by about that shift over ζ. At the models' default 0.25 ms this is 1.1 % in r.m.s.
at the bar centre (the bars' bounce, 22.5 Hz, ζ = 0.0025), above the 1 % time-vs-linear gate
on step error alone; 2⁻¹³ s cuts it fourfold (0.29 % at 160 km/h). Fs = 8192 Hz also keeps
the digital Wb within 0.1 % of the analogue up to 80 Hz."""


def fade_window(t, T):
    """Raised cosine 0 → 1 over [0, T] [s] and its derivative: models.simulate's documented
    fade-in (checked against Simulation.inputs in :func:`run_case`)."""
    t = np.asarray(t, dtype=float)
    if T <= 0:
        return np.ones_like(t), np.zeros_like(t)
    s = np.clip(t / T, 0.0, 1.0)
    return 0.5 * (1 - np.cos(np.pi * s)), np.where((t > 0) & (t < T), 0.5 * np.pi / T * np.sin(np.pi * s), 0.0)


def check_case(speed_kmh: float, record_s: float, discard_s: float, fade: float, step: float, seed: int = 0,
               names: dict | None = None):
    """The arguments of :func:`run_case`, checked before any work: (V [km/h], record, discard, fade,
    step [s]); ValueError naming the first bad one (the steps of the run are bounded by
    :data:`carriage.limits.MAX_TIME_STEPS`). ``names``: how the caller's user wrote an argument
    (e.g. {"record_s": "--record"}), for the messages; the argument's name otherwise."""
    n = {k: k for k in ("speed_kmh", "record_s", "discard_s", "fade", "step", "seed")} | (names or {})
    v = number(n["speed_kmh"], speed_kmh, "km/h", high=MAX_SPEED_KMH, high_inclusive=True)
    # EN 12299's comfort index of the record takes 5-s windows (carriage.ride.time_ride)
    record_s = number(f"{n['record_s']} (at least one 5-s EN 12299 window)", record_s, "s", low=5.0,
                      low_inclusive=True)
    fade = non_negative(n["fade"], fade, "s")
    discard_s = number(f"{n['discard_s']} (at least the fade-in, {fade:g} s)", discard_s, "s", low=fade,
                       low_inclusive=True)
    h = number(f"{n['step']} (content to 100 Hz)", step, "s", high=1e-3, high_inclusive=True)
    integer(n["seed"], seed, 0, 2**32 - 1)
    steps = (discard_s + record_s) / h
    if not steps <= MAX_TIME_STEPS:
        raise ValueError(f"({n['discard_s']} + {n['record_s']}) / {n['step']} = ({discard_s:g} + {record_s:g}) s / "
                         f"{h:g} s = {steps:.3g} steps exceeds the limit of {MAX_TIME_STEPS} "
                         "(carriage.limits.MAX_TIME_STEPS: memory and time)")
    return v, record_s, discard_s, fade, h


CLI_NAMES = {"speed_kmh": "--speeds", "record_s": "--record", "discard_s": "--discard", "step": "--step",
             "seed": "--seed", "fade": "the fade-in"}
"""How the command line writes :func:`check_case`'s arguments (its messages name the options)."""


def _seconds(option: str):
    """An argparse type: a number of seconds (carriage.validate.parse_float), named ``option``."""

    def parse(text: str) -> float:
        try:
            return parse_float(text)
        except ValueError as e:
            raise argparse.ArgumentTypeError(f"{option} = {text!r} {e}") from None

    return parse


def _rel_rms(a, b):
    """‖a − b‖ / ‖b‖ (r.m.s.)."""
    return float(np.sqrt(np.mean((a - b) ** 2) / np.mean(b**2)))


def run_case(vehicle, speed_kmh: float, *, record_s: float = 25.0, discard_s: float = 15.0,
             fade: float = 1.0, seed: int = 0, step: float = STEP, points=None,
             lin=None, progress: bool = False, series: bool = False, track="ore-b176-low") -> dict:
    """One speed: simulate, then the time-vs-linear and time-vs-spectral comparisons.

    Returns a dict per point with the r.m.s. acceleration [m/s²] and comfort indices of the
    Exudyn record, the spectral values, the linear budget terms and the relative errors;
    with ``series``, also "series": the record's t [s], fs [Hz] and, per point, the Exudyn
    and linear (lsim) accelerations [m/s²] (arrays: not for JSON).
    """
    import models
    from models.timedomain import simulate

    _, record_s, discard_s, fade, h = check_case(speed_kmh, record_s, discard_s, fade, step, seed)
    spectrum = track_spectrum(track)
    fs = 1.0 / h
    V = speed_kmh / 3.6
    lin = models.build_linear(vehicle) if lin is None else lin
    points = [p for p in (points or POINTS) if p != "bar-centre" or lin.has_bars]
    track = random_track(V * record_s, speed_kmh=speed_kmh, band_hz=(0.5, 100.0), seed=seed, track=spectrum)
    duration = discard_s + record_s
    t0 = time.perf_counter()
    sim = simulate(vehicle, track, speed_kmh=speed_kmh, duration_s=duration, step_s=h, fade=fade, progress=progress)
    wall = time.perf_counter() - t0
    t = sim.t
    i0, n_rec = int(round(discard_s * fs)), int(round(record_s * fs))
    rec = slice(i0, i0 + n_rec)

    # the same input, rebuilt: faded track under each axle, and its derivative
    xi = V * t[:, None] + np.asarray(lin.axle_offsets)[None, :]
    w, dw = fade_window(t, fade)
    zt, st = track.elevation(xi), V * track.slope(xi)
    z, zd = w[:, None] * zt, w[:, None] * st + dw[:, None] * zt
    input_mismatch = float(np.max(np.abs(z - sim.inputs)) / np.max(np.abs(z)))
    if input_mismatch > 1e-9:
        raise RuntimeError(f"rebuilt wheelset inputs differ from the simulator's by {input_mismatch:.3g}")

    a_lin = lsim_response(lin, t, z, zd, points)  # from rest, same input
    a_ss = steady_state_response(lin, track, t[rec], points, speed_kmh=speed_kmh)
    spec = spectral_ride(lin, points, [speed_kmh], track=spectrum)
    out = {"speed_kmh": float(speed_kmh), "track": spectrum.name, "record_s": record_s, "discard_s": discard_s, "fade_s": fade,
           "step_s": h, "seed": seed, "track_period_m": track.period, "harmonics": int(track.harmonic.size),
           "wall_s": wall, "points": {}}
    for j, p in enumerate(points):
        a = sim.acceleration[p]
        tr = time_ride(a[: i0 + n_rec], fs, discard_s=discard_s)  # Wb runs from t = 0
        aw_lin = wb_weight(a_lin[: i0 + n_rec, j], fs)[rec]
        rms_ss = float(np.sqrt(np.mean(a_ss[:, j] ** 2)))
        rms_lin = float(np.sqrt(np.mean(a_lin[rec, j] ** 2)))
        s_rms, s_n = float(spec.rms_acceleration[0, j]), float(spec.comfort_index[0, j])
        out["points"][p] = {
            "time_vs_linear_rel_rms_error": _rel_rms(a[rec], a_lin[rec, j]),
            "time_vs_linear_rel_rms_error_from_fade": _rel_rms(a[int(round(fade * fs)):i0 + n_rec],
                                                               a_lin[int(round(fade * fs)):i0 + n_rec, j]),
            "rms_time": tr.rms_acceleration,
            "rms_spectral": s_rms,
            "rms_rel_error": tr.rms_acceleration / s_rms - 1,
            "comfort_rms_time": tr.comfort_index_rms,
            "comfort_spectral": s_n,
            "comfort_rel_error": tr.comfort_index_rms / s_n - 1,
            "comfort_en12299_time": tr.comfort_index,
            "comfort_linear_lsim": 6 * float(np.sqrt(np.mean(aw_lin**2))),
            "budget_quadrature": rms_ss / s_rms - 1,
            "budget_transient": rms_lin / rms_ss - 1,
        }
    if series:
        out["series"] = {"t": t[rec], "fs": fs, "exudyn": {p: sim.acceleration[p][rec] for p in points},
                         "linear": {p: a_lin[rec, j] for j, p in enumerate(points)}}
    return out


def time_vs_spectral(vehicle, speeds_kmh=DEFAULT_SPEEDS_KMH, *, progress: bool = False, **kw) -> list[dict]:
    """:func:`run_case` for each speed [km/h], one linear model for all."""
    import models

    for v in speeds_kmh:  # every speed before the first simulation
        check_case(v, kw.get("record_s", 25.0), kw.get("discard_s", 15.0), kw.get("fade", 1.0),
                   kw.get("step", STEP), kw.get("seed", 0))
    lin = models.build_linear(vehicle)
    cases = []
    for v in speeds_kmh:
        if progress:
            print(f"validation.timedomain: {v:g} km/h", file=sys.stderr, flush=True)
        cases.append(run_case(vehicle, float(v), lin=lin, progress=progress, **kw))
    return cases


def _table(cases) -> str:
    lines = [f"{'km/h':>6} {'point':<12} {'lin err':>8} {'rms time':>9} {'rms spec':>9} {'err':>7} "
             f"{'N time':>7} {'N spec':>7} {'err':>7} {'N95':>7} {'quad':>8} {'trans':>8}"]
    for c in cases:
        for p, r in c["points"].items():
            lines.append(
                f"{c['speed_kmh']:6.0f} {p:<12} {100 * r['time_vs_linear_rel_rms_error']:7.3f}% "
                f"{r['rms_time']:9.5f} {r['rms_spectral']:9.5f} {100 * r['rms_rel_error']:6.2f}% "
                f"{r['comfort_rms_time']:7.4f} {r['comfort_spectral']:7.4f} {100 * r['comfort_rel_error']:6.2f}% "
                f"{r['comfort_en12299_time']:7.4f} {100 * r['budget_quadrature']:7.3f}% "
                f"{100 * r['budget_transient']:7.3f}%")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.timedomain", description=__doc__.split("\n")[0])
    add_vehicle_arguments(p)
    p.add_argument("--speeds", nargs="+", default=[f"{v:g}" for v in DEFAULT_SPEEDS_KMH], metavar="KMH",
                   help="speeds [km/h] > 0: values, lists a,b,c or ranges START:STOP:STEP (100 160 250)")
    p.add_argument("--record", type=_seconds("--record"), default=25.0, metavar="S",
                   help="record = track period [s], at least 5 (25)")
    p.add_argument("--discard", type=float, default=15.0, metavar="S", help="start-up discarded [s] (15)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--step", type=float, default=STEP, metavar="S",
                   help=f"time step [s] (default {STEP:.6g}; see validation.timedomain.STEP)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--out", default=None, metavar="FILE", help="also write the JSON here (atomically)")
    add_track_argument(p)
    args = p.parse_args(argv)
    speeds = parse_value_list("--speeds", args.speeds, "km/h", low=0.0, low_inclusive=False, high=MAX_SPEED_KMH,
                              limit=MAX_SPEEDS, what="speeds")
    for v in speeds:  # every argument and the output path before the first computation
        check_case(float(v), args.record, args.discard, 1.0, args.step, args.seed, names=CLI_NAMES)
    if args.out is not None:
        check_output_file("--out", args.out)
    track = track_from_args(args)
    vehicle = vehicle_from_args(args).like_for_like()
    cases = time_vs_spectral(vehicle, [float(v) for v in speeds], record_s=args.record, discard_s=args.discard,
                             seed=args.seed, step=args.step, progress=True, track=track)
    if args.out:
        from carriage.atomic import write_json

        write_json(args.out, {"cases": cases})
    print(json.dumps({"cases": cases}, indent=1) if args.json else _table(cases))
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
