"""Time domain against the linear model and the spectral ride values: the full (Exudyn) model.

For each speed V a spectral-representation track (carriage.track.random_track) of period
L = V·record_s is generated for the band 0.5–100 Hz at that speed; the full model runs
``discard_s + record_s`` seconds on it (models.simulate, profile faded in over ``fade``
seconds), and two comparisons are made on the last ``record_s`` seconds, exactly one
period of the track:

1. time vs linear: the Exudyn acceleration history against the response of the same mesh's
   linear model (models.build_linear) to the same, faded, input from rest, integrated by the
   trapezoidal rule on the same steps (below): this tests the time integration of the
   nonlinear model and the linearisation, and includes the start-up transient;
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

Measured (paper's vehicle, ABB, K = ∞, default mesh; 100/160/250 km/h, 25 s records after
15 s, seed 0): at the earlier step 2⁻¹³ s time vs spectral within 0.005 % (r.m.s. and 6 aw) at
all four points; at STEP = 2⁻¹⁰ s within 0.18 %, Exudyn vs linear (warped) ≤ 0.24 %.

Time vs linear: the reference is the linear model integrated from rest by the trapezoidal
rule on Exudyn's steps (the bilinear map of its state space; :func:`trapezoidal_response`):
the integrator reproduces the FRF at the warped ω̃ = (2/h) tan(ωh/2) (tests/test_full_timedomain.py),
and so does the trapezoidal rule, in steady state and in the start-up transient alike. So the
comparison tests the time integration of the nonlinear model and the linearisation, not the
step's known frequency warp, which the convergence study of STEP measures on the ride values
instead; what remains is generalized-α's numerical damping at ρ∞ = 0.9 (O((ωh)³)). Measured at
STEP, 250 km/h, 5 s start-up: 0.04 % body centre, 0.19 % bar centre, where the exact lsim
differs by 5 % (the warp of the bars' lightly damped bounce, 22.5 Hz, ζ = 0.0025, shifting the
phase of its start-up transient). The lsim difference ("time_vs_lsim_*") is reported too.

Realisations (--realisations N): N seeds (seed, seed + 1, …), each an independent set of random
phases; the amplitudes are the spectrum's, so every realisation's one-period mean square differs
from the spectral integral by the same quadrature term, and the realisations differ by their
start-up transients. Reported: mean and 95 % Student-t interval of the mean of the r.m.s. and
6 aw at each point, and whether the spectral value lies in the interval divided by 1 + the
deterministic budget (quadrature and step, from the linear model). With 25-s records after 15 s
the interval is 0.002–0.03 % wide (the transients are small), narrower than what the budget
leaves (generalized-α's damping, the Newton tolerance: 0.02–0.04 % at the bar centre), so the
spectral value can lie outside it with a correct model: reported, not a gate. They run on the
sweep's engine (validation.sweep.engine: serial, or Dask with --workers).
"""

from __future__ import annotations

if __name__ == "__main__":  # one BLAS thread, before numpy loads (as validation.run_all): threaded
    import os  # BLAS on shared cores made the linear model's eigenproblem 70× slower (3.5 s vs 0.05 s)

    for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_var, "1")

import argparse
import json
import sys
import time
from dataclasses import dataclass

import numpy as np

from carriage.cli import (add_track_argument, add_vehicle_arguments, check_output_file, parse_value_list, run,
                          track_from_args, vehicle_from_args)
from carriage.comfort import wb_weight
from carriage.limits import MAX_SPEED_KMH, MAX_SPEEDS, MAX_TIME_STEPS
from carriage.linear import POINTS
from carriage.ride import lsim_response, spectral_ride, steady_state_response, time_ride
from carriage.track import random_track, track_spectrum
from carriage.validate import integer, non_negative, number, parse_float

DEFAULT_SPEEDS_KMH = (100.0, 160.0, 250.0)
STEP = 2.0**-10
"""Time step of these comparisons [s] (0.977 ms, exact in binary), chosen by the convergence
study of docs/model.md §3.10 (steps 2⁻¹⁰ … 2⁻¹³ s, 100/160/250 km/h, both shipped vehicles, 25 s
records after 15 s): the step moves the comfort index and r.m.s. by at most 0.18 % against the
finest step (paper's vehicle, bar centre, 160 km/h; 0.09 % on the regional vehicle), second order
in h, a sixth of the 1.2 % gate, and every value stays within 0.19 % of the spectral one; the
Exudyn history against the linear model at the integrator's warped frequencies stays within
0.24 % (the 1 % gate). The unwarped lsim differs by up to 16 % at the bar centre: the warp
ω(1 + (ωh)²/12) at the bars' bounce (22.5 Hz, ζ = 0.0025) shifts the phase of a lightly damped
response, not its mean square. 2⁻¹¹ s cuts the step's share fourfold (0.04 %) at twice the cost.
Fs = 1024 Hz: the digital Wb's warp is inside those figures."""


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


def _rebuilt_inputs(lin, track, t, V, fade, sim):
    """The faded track under each axle and its derivative, rebuilt from the documented fade-in
    and checked against what the simulator imposed."""
    xi = V * t[:, None] + np.asarray(lin.axle_offsets)[None, :]
    w, dw = fade_window(t, fade)
    zt, st = track.elevation(xi), V * track.slope(xi)
    z, zd = w[:, None] * zt, w[:, None] * st + dw[:, None] * zt
    input_mismatch = float(np.max(np.abs(z - sim.inputs)) / np.max(np.abs(z)))
    if input_mismatch > 1e-9:
        raise RuntimeError(f"rebuilt wheelset inputs differ from the simulator's by {input_mismatch:.3g}")
    return z, zd


def trapezoidal_response(lin, t, z, points) -> np.ndarray:
    """Acceleration (nt, p) [m/s²] of the linear model integrated from rest by the trapezoidal
    rule on the step grid t [s] (uniform), for the wheelset displacements z (nt, 4) [m], their
    velocities being the rule's own derivative of z (ż_{n+1} = 2(z_{n+1} − z_n)/h − ż_n, ż_0 = 0:
    the faded input starts at rest), as the integrator derives the prescribed wheelsets'.

    The trapezoidal rule on M q̈ + C q̇ + K q = P ż + R z is the bilinear (Tustin) map of the
    state space: it answers a harmonic ω at the warped ω̃ = (2/h) tan(ωh/2) in steady state and
    in the free decay alike. Generalized-α at ρ∞ = 0.9 is the same to O((ωh)³) (its numerical
    damping), so against this the Exudyn history shows its nonlinear model and implementation,
    not the step's warp (which the convergence study of STEP measures on the ride values)."""
    from scipy import signal

    h = float(t[1] - t[0])
    z = np.asarray(z, dtype=float)
    zd = np.zeros_like(z)
    for n in range(z.shape[0] - 1):  # a recurrence; ~1e4 short rows
        zd[n + 1] = 2.0 * (z[n + 1] - z[n]) / h - zd[n]
    rows, _ = lin.output_rows(points)
    ss = lin.state_space()
    Cq, D = ss.outputs(rows, "acceleration")
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete((ss.A, ss.B, Cq, D), h, method="bilinear")
    _, y, _ = signal.dlsim((Ad, Bd, Cd, Dd, h), np.hstack([z, zd]))
    return np.asarray(y).reshape(len(t), -1)


def _point_record(a, a_lin, a_ss, a_trap, spec_rms, spec_n, fs, i0, n_rec, fade, discard_s):
    """One point's comparisons of the Exudyn acceleration history ``a`` [m/s²]."""
    rec = slice(i0, i0 + n_rec)
    tr = time_ride(a[: i0 + n_rec], fs, discard_s=discard_s)  # Wb runs from t = 0
    aw_lin = wb_weight(a_lin[: i0 + n_rec], fs)[rec]
    rms_ss = float(np.sqrt(np.mean(a_ss**2)))
    # the steady state is periodic over the record: Wb over two periods, the second is its own
    # steady state (Wb's slowest pole, 0.4 Hz at ζ = 0.71, decays by e^{-1.8 T} over T ≥ 5 s)
    n_ss = 6 * float(np.sqrt(np.mean(wb_weight(np.concatenate([a_ss, a_ss]), fs)[a_ss.size:] ** 2)))
    i_f = int(round(fade * fs))
    # the step's share of the ride values, from the linear model alone: the trapezoidal rule's
    # record against the exact (lsim) one, both weighted from t = 0 by the same digital Wb
    n_trap = 6 * float(np.sqrt(np.mean(wb_weight(a_trap[: i0 + n_rec], fs)[rec] ** 2)))
    return {
        "time_vs_linear_rel_rms_error": _rel_rms(a[rec], a_trap[rec]),
        "time_vs_linear_rel_rms_error_from_fade": _rel_rms(a[i_f:i0 + n_rec], a_trap[i_f:i0 + n_rec]),
        "time_vs_lsim_rel_rms_error": _rel_rms(a[rec], a_lin[rec]),
        "rms_time": tr.rms_acceleration,
        "rms_spectral": spec_rms,
        "rms_rel_error": tr.rms_acceleration / spec_rms - 1,
        "comfort_rms_time": tr.comfort_index_rms,
        "comfort_spectral": spec_n,
        "comfort_rel_error": tr.comfort_index_rms / spec_n - 1,
        "comfort_en12299_time": tr.comfort_index,
        "comfort_linear_lsim": 6 * float(np.sqrt(np.mean(aw_lin**2))),
        "budget_quadrature": rms_ss / spec_rms - 1,
        "budget_quadrature_comfort": n_ss / spec_n - 1,
        "budget_transient": float(np.sqrt(np.mean(a_lin[rec] ** 2))) / rms_ss - 1,
        "budget_step": float(np.sqrt(np.mean(a_trap[rec] ** 2) / np.mean(a_lin[rec] ** 2))) - 1,
        "budget_step_comfort": n_trap / (6 * float(np.sqrt(np.mean(aw_lin**2)))) - 1,
    }


def run_case(vehicle, speed_kmh: float, *, record_s: float = 25.0, discard_s: float = 15.0,
             fade: float = 1.0, seed: int = 0, step: float = STEP, points=None,
             lin=None, progress: bool = False, series: bool = False, track="ore-b176-low",
             integration: str = "fast", spectral=None, inputs: str = "pre-step") -> dict:
    """One speed, one track realisation: simulate, then the time-vs-linear and time-vs-spectral
    comparisons.

    Returns a dict per point with the r.m.s. acceleration [m/s²] and comfort indices of the
    Exudyn record, the spectral values, the linear budget terms and the relative errors
    ("time_vs_linear": against the linear model integrated by the trapezoidal rule on the same
    steps, :func:`trapezoidal_response`; "time_vs_lsim": against its exact response from rest,
    lsim, which also holds the step's frequency warp); with ``series``, also "series": the record's t [s], fs [Hz] and,
    per point, the Exudyn and linear (lsim) accelerations [m/s²] (arrays: not for JSON).
    ``spectral``: carriage.ride.spectral_ride's result for these points and this speed, if
    already computed (it does not depend on the seed). ``integration``, ``inputs``:
    models.simulate's.
    """
    import models
    from models.timedomain import INPUTS, INTEGRATIONS, simulate

    _, record_s, discard_s, fade, h = check_case(speed_kmh, record_s, discard_s, fade, step, seed)
    if integration not in INTEGRATIONS:
        raise ValueError(f"integration = {integration!r} must be one of {INTEGRATIONS}")
    if inputs not in INPUTS:
        raise ValueError(f"inputs = {inputs!r} must be one of {INPUTS}")
    spectrum = track_spectrum(track)
    fs, V = 1.0 / h, speed_kmh / 3.6
    lin = models.build_linear(vehicle) if lin is None else lin
    points = [p for p in (points or POINTS) if p != "bar-centre" or lin.has_bars]
    track = random_track(V * record_s, speed_kmh=speed_kmh, band_hz=(0.5, 100.0), seed=seed, track=spectrum)
    t0 = time.perf_counter()
    sim = simulate(vehicle, track, speed_kmh=speed_kmh, duration_s=discard_s + record_s, step_s=h, fade=fade,
                   progress=progress, integration=integration, inputs=inputs)
    wall = time.perf_counter() - t0
    t = sim.t
    i0, n_rec = int(round(discard_s * fs)), int(round(record_s * fs))
    rec = slice(i0, i0 + n_rec)
    z, zd = _rebuilt_inputs(lin, track, t, V, fade, sim)
    a_lin = lsim_response(lin, t, z, zd, points)  # from rest, same input
    a_ss = steady_state_response(lin, track, t[rec], points, speed_kmh=speed_kmh)
    a_trap = trapezoidal_response(lin, t, z, points)
    spec = spectral_ride(lin, points, [speed_kmh], track=spectrum) if spectral is None else spectral
    out = {"speed_kmh": float(speed_kmh), "track": spectrum.name, "record_s": record_s, "discard_s": discard_s,
           "fade_s": fade, "step_s": h, "integration": integration, "seed": seed, "track_period_m": track.period,
           "harmonics": int(track.harmonic.size), "wall_s": wall, "inputs": inputs,
           "newton_iterations": sim.info["newton_iterations"], "jacobians": sim.info["jacobians"],
           "realtime_factor": (discard_s + record_s) / wall, "points": {}}
    for j, p in enumerate(points):
        out["points"][p] = _point_record(sim.acceleration[p], a_lin[:, j], a_ss[:, j], a_trap[:, j],
                                         float(spec.rms_acceleration[0, j]), float(spec.comfort_index[0, j]),
                                         fs, i0, n_rec, fade, discard_s)
    if series:
        out["series"] = {"t": t[rec], "fs": fs, "exudyn": {p: sim.acceleration[p][rec] for p in points},
                         "linear": {p: a_lin[rec, j] for j, p in enumerate(points)}}
    return out


MAX_REALISATIONS = 1000
"""Upper bound of --realisations (each is one full simulation)."""
INTERVAL_LEVEL = 0.95
QUANTITIES = (("rms", "rms_time", "rms_spectral", ("budget_quadrature", "budget_step")),
              ("comfort", "comfort_rms_time", "comfort_spectral", ("budget_quadrature_comfort", "budget_step_comfort")))
"""(name, time key, spectral key, deterministic budget keys) of the quantities summarised."""


@dataclass(frozen=True, eq=False)
class RealisationTask:
    """One track realisation for the sweep's engines (validation.sweep.engine): ``key`` names it,
    ``options`` are :func:`run_case`'s keywords as (name, value) pairs."""

    key: str
    vehicle: object
    speed_kmh: float
    seed: int
    options: tuple


def evaluate_realisation(task: RealisationTask) -> list[dict]:
    """The engines' evaluate: one :func:`run_case`, as the single row of its point."""
    return [{"point_key": task.key, "error": None,
             **run_case(task.vehicle, task.speed_kmh, seed=task.seed, **dict(task.options))}]


class _Collected:
    """The engines' store, in memory: nothing done before; rows kept in the order written."""

    def __init__(self):
        self.rows = []

    def done_keys(self) -> set:
        return set()

    def write_part(self, rows) -> None:
        self.rows.extend(rows)

    def write(self, rows, name=None) -> None:
        self.rows.extend(rows)


def interval(values, spectral: float, quadrature: float = 0.0, level: float = INTERVAL_LEVEL) -> dict:
    """Mean and ``level`` confidence interval of the mean (Student t, N − 1 degrees of freedom)
    of the realisations' ``values``, against the ``spectral`` value: relative error of the mean,
    the interval's width relative to the spectral value, and whether it holds the spectral value
    ("spectral_inside") once the interval is divided by 1 + ``quadrature``, the deterministic
    budget the linear model predicts for every seed (:func:`_deterministic`: the one-period
    harmonic sum against the spectral integral, the track's amplitudes being the spectrum's, and
    the step's share); "spectral_inside_raw": without that division.
    N = 1: no interval (None)."""
    from scipy.stats import t as student

    x = np.asarray(values, dtype=float)
    mean = float(x.mean())
    out = {"n": int(x.size), "mean": mean, "spectral": float(spectral), "mean_rel_error": mean / spectral - 1,
           "quadrature": float(quadrature), "low": None, "high": None, "width_rel": None,
           "spectral_inside": None, "spectral_inside_raw": None}
    if x.size >= 2:
        half = float(student.ppf(0.5 + 0.5 * level, x.size - 1) * x.std(ddof=1) / np.sqrt(x.size))
        lo, hi = mean - half, mean + half
        out.update(low=lo, high=hi, width_rel=2 * half / spectral, spectral_inside_raw=bool(lo <= spectral <= hi),
                   spectral_inside=bool(lo / (1 + quadrature) <= spectral <= hi / (1 + quadrature)))
    return out


def _deterministic(cases, point, keys) -> float:
    """(1 + quadrature)(1 + step) − 1 at ``point``: the budget terms every seed shares (the
    quadrature, the same amplitudes for every seed; the step's, the mean over the seeds)."""
    q = cases[0]["points"][point][keys[0]]
    step = float(np.mean([c["points"][point][keys[1]] for c in cases]))
    return (1 + q) * (1 + step) - 1


def realisations(vehicle, speed_kmh: float, n: int, *, seed: int = 0, workers=None, lin=None,
                 progress: bool = False, **kw) -> dict:
    """``n`` independent track realisations at one speed [km/h]: seeds seed, seed+1, … (each a
    separate PCG64 stream of numpy's default_rng, so the phases are independent), run on the
    sweep's engine (serially in this process, or on a Dask LocalCluster of ``workers``).
    Returns {"speed_kmh", "seeds", "cases" (run_case's, in seed order), "summary": {point:
    {quantity: :func:`interval`}}, "wall_s": the engine's seconds}."""
    import models
    from carriage.ride import spectral_ride as _spectral
    from .sweep.engine import run as run_engine
    from .sweep.outcome import failed

    n = integer("realisations", n, 1, MAX_REALISATIONS)
    integer("seed + realisations − 1", seed + n - 1, 0, 2**32 - 1)
    lin = models.build_linear(vehicle) if lin is None else lin
    points = [p for p in (kw.pop("points", None) or POINTS) if p != "bar-centre" or lin.has_bars]
    spec = _spectral(lin, points, [speed_kmh], track=track_spectrum(kw.get("track", "ore-b176-low")))
    opts = tuple(sorted({**kw, "lin": lin, "points": points, "spectral": spec, "progress": False}.items()))
    tasks = [RealisationTask(f"{speed_kmh:g}kmh-seed{seed + i}", vehicle, float(speed_kmh), seed + i, opts)
             for i in range(n)]
    store = _Collected()
    counts = run_engine(tasks, evaluate_realisation, store, workers=workers, progress=progress)
    rows = {r["point_key"]: r for r in store.rows}
    bad = [r for r in rows.values() if failed([r])]
    if bad:
        raise RuntimeError(f"realisation {bad[0]['point_key']} failed: {bad[0]['error']}")
    cases = [{k: v for k, v in rows[t.key].items() if k not in ("point_key", "error")} for t in tasks]
    summary = {p: {q: interval([c["points"][p][tk] for c in cases], cases[0]["points"][p][sk],
                               _deterministic(cases, p, keys)) for q, tk, sk, keys in QUANTITIES} for p in points}
    return {"speed_kmh": float(speed_kmh), "seeds": [t.seed for t in tasks], "cases": cases,
            "summary": summary, "wall_s": counts["seconds"]}


def time_vs_spectral(vehicle, speeds_kmh=DEFAULT_SPEEDS_KMH, *, progress: bool = False, n: int = 1,
                     workers=None, **kw) -> list[dict]:
    """:func:`realisations` (``n`` of them) for each speed [km/h], one linear model for all."""
    import models

    for v in speeds_kmh:  # every speed before the first simulation
        check_case(v, kw.get("record_s", 25.0), kw.get("discard_s", 15.0), kw.get("fade", 1.0),
                   kw.get("step", STEP), kw.get("seed", 0))
    lin = models.build_linear(vehicle)
    out = []
    for v in speeds_kmh:
        if progress:
            print(f"validation.timedomain: {v:g} km/h, {n} realisation(s)", file=sys.stderr, flush=True)
        out.append(realisations(vehicle, float(v), n, lin=lin, progress=progress, workers=workers, **kw))
    return out


def _table(results) -> str:
    lines = [f"{'km/h':>6} {'seed':>5} {'point':<12} {'lin err':>8} {'rms time':>9} {'rms spec':>9} {'err':>7} "
             f"{'N time':>7} {'N spec':>7} {'err':>7} {'N95':>7} {'quad':>8} {'trans':>8} {'wall s':>7}"]
    for res in results:
        for c in res["cases"]:
            for p, r in c["points"].items():
                lines.append(
                    f"{c['speed_kmh']:6.0f} {c['seed']:5d} {p:<12} {100 * r['time_vs_linear_rel_rms_error']:7.3f}% "
                    f"{r['rms_time']:9.5f} {r['rms_spectral']:9.5f} {100 * r['rms_rel_error']:6.2f}% "
                    f"{r['comfort_rms_time']:7.4f} {r['comfort_spectral']:7.4f} {100 * r['comfort_rel_error']:6.2f}% "
                    f"{r['comfort_en12299_time']:7.4f} {100 * r['budget_quadrature']:7.3f}% "
                    f"{100 * r['budget_transient']:7.3f}% {c['wall_s']:7.2f}")
        if len(res["cases"]) > 1:
            lines.append(f"{res['speed_kmh']:6.0f} km/h, {len(res['cases'])} realisations: mean and "
                         f"{100 * INTERVAL_LEVEL:g} % interval of the mean")
            for p, qs in res["summary"].items():
                for q, iv in qs.items():
                    lines.append(f"       {p:<12} {q:<8} mean {iv['mean']:.5g} [{iv['low']:.5g}, {iv['high']:.5g}] "
                                 f"width {100 * iv['width_rel']:.3f} %, spectral {iv['spectral']:.5g} "
                                 f"({100 * iv['mean_rel_error']:+.3f} %; deterministic budget {100 * iv['quadrature']:+.3f} %) "
                                 f"{_inside(iv)}")
            lines.append("       inside / outside: the spectral value against the interval divided by 1 + the "
                         "deterministic budget; reported, not a gate: the realisations share the spectrum's "
                         "amplitudes and differ by their start-up transients only, so the interval can be narrower "
                         "than what the budget leaves out (the transients' mean, the full model's nonlinearity, "
                         "Newton's tolerance; docs/model.md §6.6)")
    return "\n".join(lines)


def _inside(iv: dict) -> str:
    """"inside", or "outside by x %": the spectral value's distance from the budget-corrected
    interval, relative to the spectral value."""
    if iv["low"] is None:
        return "no interval (one realisation)"
    if iv["spectral_inside"]:
        return "inside"
    lo, hi = (x / (1 + iv["quadrature"]) for x in (iv["low"], iv["high"]))
    gap = (lo - iv["spectral"]) if iv["spectral"] < lo else (iv["spectral"] - hi)
    return f"outside by {100 * gap / iv['spectral']:.4f} %"


def main(argv=None) -> int:
    from models.timedomain import INPUTS, INTEGRATIONS
    from .sweep.dask_engine import check_workers

    p = argparse.ArgumentParser(prog="python -m validation.timedomain", description=__doc__.split("\n")[0])
    add_vehicle_arguments(p)
    p.add_argument("--speeds", nargs="+", default=[f"{v:g}" for v in DEFAULT_SPEEDS_KMH], metavar="KMH",
                   help="speeds [km/h] > 0: values, lists a,b,c or ranges START:STOP:STEP (100 160 250)")
    p.add_argument("--record", type=_seconds("--record"), default=25.0, metavar="S",
                   help="record = track period [s], at least 5 (25)")
    p.add_argument("--discard", type=float, default=15.0, metavar="S", help="start-up discarded [s] (15)")
    p.add_argument("--seed", type=int, default=0, help="seed of the first realisation, in [0, 2^32 − N] (0)")
    p.add_argument("--realisations", default="1", metavar="N",
                   help=f"independent track realisations per speed (seeds seed … seed+N−1), an integer in "
                        f"[1, {MAX_REALISATIONS}]; N ≥ 2 reports the mean and its {100 * INTERVAL_LEVEL:g} % interval (1)")
    p.add_argument("--workers", default=None, metavar="W",
                   help="run the realisations on a Dask cluster of W local worker processes (default: serially)")
    p.add_argument("--step", type=float, default=STEP, metavar="S",
                   help=f"time step [s] (default {STEP:.6g}; see validation.timedomain.STEP)")
    p.add_argument("--integration", default="fast", choices=INTEGRATIONS,
                   help="models.simulate's integration (fast; reference: the earlier, slower one)")
    p.add_argument("--inputs", default="pre-step", choices=INPUTS,
                   help="how the sampled track reaches the wheelsets: a Python pre-step function (pre-step, "
                        "the faster) or Exudyn symbolic functions, no Python in the step loop (symbolic)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--out", default=None, metavar="FILE", help="also write the JSON here (atomically)")
    add_track_argument(p)
    args = p.parse_args(argv)
    speeds = parse_value_list("--speeds", args.speeds, "km/h", low=0.0, low_inclusive=False, high=MAX_SPEED_KMH,
                              limit=MAX_SPEEDS, what="speeds")
    n = integer("--realisations", _whole(args.realisations), 1, MAX_REALISATIONS)
    integer("--seed + --realisations − 1", args.seed + n - 1, 0, 2**32 - 1)
    workers = check_workers(args.workers if args.workers is None else _whole(args.workers), "--workers")
    for v in speeds:  # every argument and the output path before the first computation
        check_case(float(v), args.record, args.discard, 1.0, args.step, args.seed, names=CLI_NAMES)
    if args.out is not None:
        check_output_file("--out", args.out)
    track = track_from_args(args)
    vehicle = vehicle_from_args(args).like_for_like()
    results = time_vs_spectral(vehicle, [float(v) for v in speeds], record_s=args.record, discard_s=args.discard,
                               seed=args.seed, step=args.step, progress=True, track=track, n=n, workers=workers,
                               integration=args.integration, inputs=args.inputs)
    doc = {"cases": [c for r in results for c in r["cases"]],
           "realisations": [{k: r[k] for k in ("speed_kmh", "seeds", "summary", "wall_s")} for r in results]}
    if args.out:
        from carriage.atomic import write_json

        write_json(args.out, doc)
    print(json.dumps(doc, indent=1) if args.json else _table(results))
    return 0


def _whole(text: str):
    """An option's text as an int when it is a whole-number literal, else as is (the range check
    that follows then refuses it, naming the option and its range)."""
    try:
        return int(text)
    except ValueError:
        return text


if __name__ == "__main__":
    sys.exit(run(main))
