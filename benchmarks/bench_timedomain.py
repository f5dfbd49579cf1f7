"""Time domain of the full model: the earlier integration against the fast one, same case, one run.

Cases: the vehicle (default: the paper's) in its ABBs–spring variant (the case the time domain's
speed was first reported on) and its ABB variant (bars as flexible beams: 8 more elements, two
torsional springs and two joints), 250 km/h, an ORE B176 (low) track (seed 0), 5 s start-up +
10 s record: validation.timedomain.run_case, so each way's r.m.s. and comfort index are compared
with the spectral values too (agreement before / after).

- old: models.simulate(integration="reference") at 2⁻¹³ s, the earlier validation.timedomain.STEP
  (the K = ∞ fastening as a coordinate-vector constraint that allocates memory at every step,
  full-order ANCF integration, the earlier Newton settings, the wheelsets as constraints);
- old at the new step: the same integration at validation.timedomain.STEP (what the step alone gives);
- new: integration="fast" at validation.timedomain.STEP (the step chosen by the convergence
  study of docs/model.md): the wheelsets as forces (k z + c ż at the bogie points, ż the method's
  own derivative of the prescribed samples), the K = ∞ fastening as a joint on global x,
  reduced-order ANCF integration, modified Newton at 30 N with a new Jacobian for a step's
  second iteration, the sparse solver's analysed pattern reused (docs/model.md §3.10);
- new, no Python: the same with inputs="symbolic" (the loads as Exudyn symbolic functions, no
  Python in the step loop; building them is part of its wall time).

Wall times are the simulations' own (models.simulate, building and solving), best of R
interleaved repeats; the process is pinned to one CPU (``--cpu``) and BLAS to one thread, so
the real-time factor (simulated / wall seconds) is a one-core figure. The machine's load
average is printed: other work on the same cores slows both ways alike (the ratio holds).

Usage: python benchmarks/bench_timedomain.py [--repeat R] [--cpu N] [--vehicle FILE] [--variant V ...]
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

OLD_STEP = 2.0**-13  # [s], validation.timedomain.STEP before the convergence study
SPEED_KMH = 250.0
RECORD_S, DISCARD_S = 10.0, 5.0
VARIANTS = ("spring", "abb")


def _parse(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repeat", type=int, default=2, help="interleaved repeats, best kept (2)")
    p.add_argument("--cpu", type=int, default=0, help="the CPU to pin this process to (0)")
    p.add_argument("--vehicle", default=None, metavar="FILE", help="vehicle file (default: the paper's)")
    p.add_argument("--variant", action="append", choices=VARIANTS, default=None,
                   help=f"variant (repeatable; default: {' and '.join(VARIANTS)})")
    args = p.parse_args(argv)
    if args.repeat < 1:
        p.error(f"--repeat = {args.repeat} must be ≥ 1")
    if args.cpu not in os.sched_getaffinity(0):
        p.error(f"--cpu = {args.cpu} must be one of this process's CPUs {sorted(os.sched_getaffinity(0))}")
    return args


def _worst(case, key):
    return max(abs(r[key]) for r in case["points"].values())


def main(argv=None) -> int:
    args = _parse(argv)
    os.sched_setaffinity(0, {args.cpu})
    from validation.catalogue import Catalogue

    catalogue = Catalogue.from_files(args.vehicle)
    who = args.vehicle or "the paper's vehicle"
    for variant in args.variant or VARIANTS:
        _compare(catalogue.variant(variant).like_for_like(), f"{who}, {variant}", args.repeat)
    return 0


def _compare(v, who, repeat):
    import models
    from validation.timedomain import STEP, run_case

    lin = models.build_linear(v)
    ways = (("old", "reference", OLD_STEP, "pre-step"), ("old, new step", "reference", STEP, "pre-step"),
            ("new", "fast", STEP, "pre-step"), ("new, no Python", "fast", STEP, "symbolic"))
    best = {}
    for _ in range(repeat):
        for name, integration, h, inputs in ways:
            c = run_case(v, SPEED_KMH, record_s=RECORD_S, discard_s=DISCARD_S, step=h, lin=lin,
                         integration=integration, inputs=inputs)
            if name not in best or c["wall_s"] < best[name]["wall_s"]:
                best[name] = c
    T = RECORD_S + DISCARD_S
    print(f"== Time domain, {who}, {SPEED_KMH:g} km/h, {DISCARD_S:g} s + {RECORD_S:g} s record, one CPU "
          f"(load average {os.getloadavg()[0]:.2f}), best of {repeat} ==")
    for name, integration, h, _ in ways:
        c = best[name]
        print(f"  {name:14s} {integration:9s} h = {1e3 * h:.4f} ms: wall {c['wall_s']:6.2f} s, real-time factor "
              f"{T / c['wall_s']:5.1f}; vs spectral: r.m.s. ≤ {100 * _worst(c, 'rms_rel_error'):.3f} %, comfort ≤ "
              f"{100 * _worst(c, 'comfort_rel_error'):.3f} %; vs linear ≤ {100 * _worst(c, 'time_vs_linear_rel_rms_error'):.3f} %; "
              f"Newton {c['newton_iterations'] / round(T / h):.2f} a step, {c['jacobians']} Jacobians")
    old, new = best["old"]["wall_s"], best["new"]["wall_s"]
    print(f"  ratio old / new = ×{old / new:.1f} (step alone ×{old / best['old, new step']['wall_s']:.1f}, "
          f"integration at the new step ×{best['old, new step']['wall_s'] / new:.2f}); "
          f"old / new with no Python in the step loop ×{old / best['new, no Python']['wall_s']:.1f}", flush=True)


if __name__ == "__main__":
    sys.exit(main())
