"""Timing shared by the benchmarks: the best of several runs (the shortest is the least disturbed
by the other work of a shared machine)."""

from __future__ import annotations

import time


def best_of(fn, repeat: int = 3):
    """(shortest wall time [s] of ``repeat`` calls of ``fn``, the last call's result)."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out
