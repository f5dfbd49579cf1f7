"""Benchmark: the cost of one design-space sweep point, and the convergence of the ride grid.

    OMP_NUM_THREADS=1 python benchmarks/bench_sweep_point.py [--repeat N] [--no-convergence]

One point = build the model, its undamped modes below 30 Hz and the spectral ride values at the
body centre for 25 speeds 10–250 km/h. Per model (reduced and full, the paper's ABB vehicle,
like for like) it prints the wall time of each step (best of ``--repeat``), the ride with the
default grid and with ``grid="fast"``, and their ratio. Then the grid convergence table: for
the paper's three variants and three other bar designs (reduced and full), the largest
relative difference of comfort index and r.m.s. acceleration over the speeds between a grid
and a reference grid 4× finer than the default in every respect (itself checked against 8×).
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks.timing import best_of  # noqa: E402
import models  # noqa: E402
import reduced  # noqa: E402
from carriage import ride as ride_module  # noqa: E402
from carriage.modes import undamped_modes  # noqa: E402
from carriage.parameters import paper_vehicle  # noqa: E402
from carriage.ride import GRIDS, spectral_ride  # noqa: E402

SPEEDS = np.linspace(10.0, 250.0, 25)
POINT = "body-centre"
REFERENCE = dict(points_per_width=192, points_per_period=96, max_step_hz=0.005, paired=False)
CHECK = dict(points_per_width=384, points_per_period=192, max_step_hz=0.0025, paired=False)
CANDIDATES = {
    "default": GRIDS["default"],
    "graded 24/12": dict(points_per_width=24, points_per_period=12, max_step_hz=0.04, paired=False),
    "graded 12/6": dict(points_per_width=12, points_per_period=6, max_step_hz=0.08, paired=False),
    "paired 24/12": dict(points_per_width=24, points_per_period=12, max_step_hz=0.04, paired=True),
    "paired 16/8": dict(points_per_width=16, points_per_period=8, max_step_hz=0.06, paired=True),
    "fast": GRIDS["fast"],
}


def ride_on(model, settings):
    """spectral_ride with the adaptive grid's settings ``settings`` (frequency_grid keywords)."""
    ride_module.GRIDS["_bench"] = settings  # a temporary named grid, removed again
    try:
        return spectral_ride(model, POINT, SPEEDS, grid="_bench")
    finally:
        ride_module.GRIDS.pop("_bench", None)


def rel(a, b) -> float:
    return float(max(np.max(np.abs(a.comfort_index / b.comfort_index - 1)),
                     np.max(np.abs(a.rms_acceleration / b.rms_acceleration - 1))))


def timing(repeat: int) -> None:
    v = paper_vehicle("abb").like_for_like()
    print(f"one sweep point, {POINT}, {SPEEDS.size} speeds {SPEEDS[0]:g}-{SPEEDS[-1]:g} km/h, best of {repeat} [s]")
    print(f"{'model':8s} {'n':>4s} {'build':>7s} {'modes':>7s} {'ride':>7s} {'ride fast':>9s} {'ratio':>6s} "
          f"{'point':>7s} {'point fast':>10s} {'nf':>6s} {'nf fast':>7s}")
    for name, build in (("reduced", reduced.build), ("full", models.build_linear)):
        t_build, m = best_of(lambda: build(v), repeat)
        t_modes, _ = best_of(lambda: undamped_modes(build(v), below_hz=30), repeat)
        t_modes -= t_build
        # a fresh model each time: its eigen-decomposition is part of the point's cost
        t_ride, r = best_of(lambda: spectral_ride(build(v), POINT, SPEEDS), repeat)
        t_fast, rf = best_of(lambda: spectral_ride(build(v), POINT, SPEEDS, grid="fast"), repeat)
        t_ride, t_fast = t_ride - t_build, t_fast - t_build
        print(f"{name:8s} {m.n:4d} {t_build:7.3f} {max(t_modes, 0):7.3f} {t_ride:7.3f} {t_fast:9.3f} "
              f"{t_ride / t_fast:6.2f} {t_build + t_modes + t_ride:7.3f} {t_build + t_modes + t_fast:10.3f} "
              f"{r.freq_hz.size:6d} {rf.freq_hz.size:7d}")


def cases():
    out = [(f"paper {var}", paper_vehicle(var).like_for_like()) for var in ("none", "spring", "abb")]
    for l, d in ((8.09, 0.078), (5.15, 0.077), (6.49, 0.051)):
        out.append((f"abb l={l:g} d={d:g}", paper_vehicle("abb").like_for_like().with_bar_length(l).with_bar_diameter(d)))
    return out


def convergence() -> float:
    names = list(CANDIDATES)
    print("\ngrid convergence: max relative difference (comfort index, r.m.s.) over 10-250 km/h "
          "against the reference (4x finer than the default); points of each grid in brackets")
    print(f"{'case':24s} {'model':8s} {'ref vs 8x':>10s} " + " ".join(f"{n:>20s}" for n in names))
    worst = dict.fromkeys(names, 0.0)
    for label, v in cases():
        for name, m in (("reduced", reduced.build(v)), ("full", models.build_linear(v))):
            ref = ride_on(m, REFERENCE)
            line = f"{label:24s} {name:8s} {rel(ref, ride_on(m, CHECK)):10.1e} "
            for n in names:
                r = ride_on(m, CANDIDATES[n])
                e = rel(r, ref)
                worst[n] = max(worst[n], e)
                line += f" {e:9.1e} ({r.freq_hz.size:6d})  "
            print(line, flush=True)
    print(f"{'worst':33s} {'':10s} " + " ".join(f"{worst[n]:20.1e}" for n in names))
    return worst["fast"]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--no-convergence", action="store_true")
    args = p.parse_args(argv)
    timing(max(1, args.repeat))
    if not args.no_convergence:
        worst = convergence()
        print(f"\nfast grid: worst relative difference {worst:.1e} (documented bound 1e-5)")
        return 0 if worst < 1e-5 else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
