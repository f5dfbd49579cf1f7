"""Cost of the free–free Timoshenko modes against the closed-form Euler–Bernoulli ones.

Prints, for n = 1, 20, 40, 80, 160 body modes, the time to construct TimoshenkoModes (a fresh
shear parameter each run, so the cache does not answer), the time of a cached construction, and
the time of FreeFreeModes, with the ratios, in one run. Usage: python benchmarks/bench_timoshenko.py
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.timing import best_of  # noqa: E402
from carriage.beam import FreeFreeModes  # noqa: E402
from carriage.timoshenko import TimoshenkoModes, mesh_elements  # noqa: E402

L, S, R2 = 26.4, 5e-3, (1.2 / 26.4) ** 2


def main():
    fresh = itertools.count(1)
    print(f"{'n':>4s} {'elements':>8s} {'Timoshenko [s]':>15s} {'cached [s]':>11s} {'EB closed form [s]':>19s} "
          f"{'x EB':>7s}")
    for n in (1, 20, 40, 80, 160):
        t_new, _ = best_of(lambda: TimoshenkoModes(L, n, S * (1 + 1e-9 * next(fresh)), R2))
        t_hit, _ = best_of(lambda: TimoshenkoModes(L, n, S, R2))
        t_eb, _ = best_of(lambda: FreeFreeModes(L, n).modal_mass(1.0))
        print(f"{n:4d} {mesh_elements(n):8d} {t_new:15.4f} {t_hit:11.6f} {t_eb:19.6f} {t_new / t_eb:7.0f}")


if __name__ == "__main__":
    main()
