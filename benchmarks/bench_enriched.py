"""Cost of the enriched reduced model against the plain one and the FE reference.

Prints the time to build each model and to compute a damped body-centre FRF on 2951
frequencies (direct solve), and the ratios to the plain modal model, in one run.
Usage: python benchmarks/bench_enriched.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.timing import best_of  # noqa: E402
import reduced  # noqa: E402
from carriage.frf import track_frf  # noqa: E402
from validation.catalogue import Catalogue  # noqa: E402
from validation.registry import FE, build  # noqa: E402


def main():
    vehicle = sys.argv[1] if len(sys.argv) > 1 else None  # a vehicle file (default: the paper's)
    v = Catalogue.from_files(vehicle).design.like_for_like()
    f = np.linspace(0.5, 30.0, 2951)
    makers = {
        "modal (paper, 1+1 modes)": lambda: reduced.build(v),
        "enriched (default)": lambda: reduced.build(v, basis="enriched"),
        "FE reference": lambda: build(FE, v),
    }
    rows = []
    for name, make in makers.items():
        tb, model = best_of(make)
        tf, _ = best_of(lambda: track_frf(model, f, "body-centre", speed_kmh=200.0), repeat=1 if model.n > 50 else 3)
        rows.append((name, model.n, tb, tf))
    base = rows[0]
    print(f"{'model':28s} {'DOF':>4s} {'build [s]':>10s} {'x modal':>8s} {'FRF [s]':>9s} {'x modal':>8s}")
    for name, n, tb, tf in rows:
        print(f"{name:28s} {n:4d} {tb:10.4f} {tb / base[2]:8.1f} {tf:9.4f} {tf / base[3]:8.1f}")


if __name__ == "__main__":
    main()
