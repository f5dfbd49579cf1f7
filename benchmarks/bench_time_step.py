"""Convergence of the time-domain ride values in the step: the study behind validation.timedomain.STEP.

For each vehicle file, speed and step h = 2^-k s: validation.timedomain.run_case (full model,
fast integration, 25 s record after 15 s, track seed 0) and, per point, the r.m.s. and comfort
index 6·aw against the spectral values, their change against the finest step (the step's own
share, second order in h), the Exudyn history against the linear model integrated by the same
rule, and the wall time. docs/model.md §3.10 quotes its output.

Usage: python benchmarks/bench_time_step.py [--vehicles FILE …] [--steps K …] [--speeds KMH …]
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def _parse(argv=None):
    root = Path(__file__).resolve().parents[1]
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--vehicles", nargs="+", default=[str(root / "vehicles" / f) for f in ("paper.toml", "regional.toml")])
    p.add_argument("--steps", nargs="+", type=int, default=[10, 11, 12, 13], metavar="K", help="h = 2^-K s (10 11 12 13)")
    p.add_argument("--speeds", nargs="+", type=float, default=[100.0, 160.0, 250.0], metavar="KMH")
    args = p.parse_args(argv)
    if any(not 10 <= k <= 16 for k in args.steps):
        p.error(f"--steps {args.steps}: each K in [10, 16] (h ≤ 1 ms, and at most 2^16 steps a second)")
    return args


def main(argv=None) -> int:
    args = _parse(argv)
    import models
    from validation.catalogue import Catalogue
    from validation.timedomain import run_case

    ks = sorted(args.steps)
    for path in args.vehicles:
        v = Catalogue.from_files(path).variant("abb").like_for_like()
        lin = models.build_linear(v)
        print(f"== {Path(path).name}, ABB: per step h = 2^-k s, [%]: rms and N vs spectral, ΔN vs 2^-{ks[-1]}, "
              "vs linear (same rule); wall [s] ==")
        for kmh in args.speeds:
            runs = {k: run_case(v, kmh, step=2.0**-k, lin=lin) for k in ks}
            fine = runs[ks[-1]]["points"]
            for p in fine:
                cells = []
                for k in ks:
                    r = runs[k]["points"][p]
                    cells.append(f"2^-{k}: {100 * r['rms_rel_error']:+.3f} {100 * r['comfort_rel_error']:+.3f} "
                                 f"Δ{100 * (r['comfort_rms_time'] / fine[p]['comfort_rms_time'] - 1):+.3f} "
                                 f"lin {100 * r['time_vs_linear_rel_rms_error']:.3f}")
                print(f"  {kmh:5.0f} {p:12s} " + " | ".join(cells))
            print("        wall: " + ", ".join(f"2^-{k} {runs[k]['wall_s']:.1f} s" for k in ks))
    return 0


if __name__ == "__main__":
    sys.exit(main())
