"""Benchmark: the cost of a reduced model's error estimate against a full-model point, in one run.

    OMP_NUM_THREADS=1 python benchmarks/bench_error_estimate.py [--repeat N]

A sweep point's work (validation.sweep.point: modes below 1000 Hz, ride values and metric-grid
FRFs at 50:250:50 km/h, body centre) on the paper's vehicle with 6.88 m bars, kz = 1 GN/m,
K = 5. "full point": building the full model and its answers (validation.evaluation.model_result);
"estimate": the estimate of one reduced model (validation.evaluation.estimate: building the
estimates' reference model, its answers and the comparison), each the best of ``--repeat``
fresh runs (nothing reused between runs). The ratio estimate / full point is the figure of merit
(≤ 0.2 required, docs/model.md §2.10).
"""

from __future__ import annotations

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks.timing import best_of  # noqa: E402
from carriage.parameters import paper_vehicle  # noqa: E402
from validation import registry  # noqa: E402
from validation.evaluation import Case, estimate, model_result  # noqa: E402

SPEEDS = (50.0, 100.0, 150.0, 200.0, 250.0)


def case_for(spec):
    v = paper_vehicle().like_for_like().with_bar_length(6.88).with_fastening(kz=1e9, K=5.0)
    return Case(v, (spec,), reference=None, speeds_kmh=SPEEDS, frf_speeds_kmh=SPEEDS, modes_below_hz=1000.0,
                estimates=True)


def full_point():
    case = case_for(registry.ENRICHED)
    return model_result(case, registry.FULL, registry.build(registry.FULL, case.vehicle))


def reduced_result(spec):
    case = case_for(spec)
    return case, model_result(case, spec, registry.build(spec, case.vehicle))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args(argv)
    t_full, _ = best_of(full_point, args.repeat)
    print(f"full point (build + answers): {t_full * 1e3:8.1f} ms")
    for name in ("modal-1", "enriched"):
        spec = registry.parse(name)
        t_red, (case, r) = best_of(lambda: reduced_result(spec), args.repeat)
        t_est, e = best_of(lambda: estimate(case, r), args.repeat)
        print(f"{name:9s} model {t_red * 1e3:7.1f} ms   estimate {t_est * 1e3:7.1f} ms   "
              f"estimate / full point = {t_est / t_full:.3f}   (reference: {e.reference_dof} DOF)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
