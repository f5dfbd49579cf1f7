"""Benchmark of the reduced model's FRF solves; prints the speed-up ratios of two ways in one run.

1. 10 000 frequencies: one batched solve (carriage.frf.wheelset_response) against a Python
   loop of one solve per frequency (and, for reference, the modal route).
2. 126 speeds (0–250 km/h) × 4000 frequencies: the four wheelset inputs solved once, each
   speed applied as phases, against one (frequency-batched) solve per speed.

Usage: python benchmarks/bench_reduced.py [--body-modes N] [--bar-modes N] [--repeat R]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import reduced  # noqa: E402
from carriage.frf import track_phases, wheelset_response  # noqa: E402
from validation.catalogue import Catalogue  # noqa: E402

from carriage.linear import POINTS  # noqa: E402


def best_times(fa, fb, repeat: int):
    """Shortest wall times [s] of ``repeat`` interleaved runs of fa and fb (so that a load
    from elsewhere hits both alike), and their last results."""
    best, out = [np.inf, np.inf], [None, None]
    for _ in range(repeat):
        for i, fn in enumerate((fa, fb)):
            t = time.perf_counter()
            out[i] = fn()
            best[i] = min(best[i], time.perf_counter() - t)
    return best, out


def per_frequency_loop(model, omega, rows):
    out = np.empty((omega.size, rows.shape[0], 4), dtype=complex)
    for k, w in enumerate(omega):
        X = np.linalg.solve(-(w**2) * model.M + 1j * w * model.C + model.K, 1j * w * model.P + model.R)
        out[k] = rows @ X
    return out


def sweep_as_phases(model, omega, rows, speeds):
    H = wheelset_response(model, omega, rows)  # (nf, p, 4), once
    phases = track_phases(model, omega, speeds)  # (nv, nf, 4)
    return np.matmul(phases.transpose(1, 0, 2), H.transpose(0, 2, 1)).transpose(1, 0, 2)  # (nv, nf, p)


def sweep_solve_per_speed(model, omega, rows, speeds):
    w = omega[:, None, None]
    D = -(w**2) * model.M + 1j * w * model.C + model.K  # (nf, n, n)
    B = 1j * w * model.P + model.R  # (nf, n, 4)
    out = np.empty((speeds.size, omega.size, rows.shape[0]), dtype=complex)
    for i, v in enumerate(speeds):
        rhs = np.einsum("fnj,fj->fn", B, track_phases(model, omega, v))[..., None]
        out[i] = (rows @ np.linalg.solve(D, rhs))[..., 0]
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--body-modes", type=int, default=1)
    p.add_argument("--bar-modes", type=int, default=1)
    p.add_argument("--repeat", type=int, default=7, help="runs of each way; the shortest counts")
    p.add_argument("--vehicle", default=None, metavar="FILE", help="vehicle file (default: the paper's)")
    args = p.parse_args(argv)
    model = reduced.build(Catalogue.from_files(args.vehicle).design, args.body_modes, args.bar_modes)
    rows, _ = model.output_rows(list(POINTS))
    print(f"model: {model.name}, {model.n} DOF, {len(POINTS)} output points, "
          f"shortest of {args.repeat} runs")

    omega = 2 * np.pi * np.linspace(0.5, 100.0, 10_000)
    (t_batch, t_loop), (a, b) = best_times(
        lambda: wheelset_response(model, omega, rows), lambda: per_frequency_loop(model, omega, rows), args.repeat)
    err = np.abs(a - b).max() / np.abs(b).max()
    print(f"[1] 10 000 frequencies: batched {t_batch * 1e3:8.1f} ms, per-frequency loop "
          f"{t_loop * 1e3:8.1f} ms, ratio ×{t_loop / t_batch:.1f} (max rel. difference {err:.1e})")

    (t_modal, _), (c, _) = best_times(
        lambda: wheelset_response(model, omega, rows, method="modal"), lambda: None, args.repeat)
    err = np.abs(c - b).max() / np.abs(b).max()
    print(f"    for reference, the modal route (one eigen-decomposition): {t_modal * 1e3:8.1f} ms, "
          f"ratio to the loop ×{t_loop / t_modal:.1f} (max rel. difference {err:.1e})")

    omega = 2 * np.pi * np.linspace(0.5, 100.0, 4000)
    speeds = np.arange(0.0, 251.0, 2.0)  # 126 speeds, 0–250 km/h
    (t_once, t_each), (a, b) = best_times(
        lambda: sweep_as_phases(model, omega, rows, speeds),
        lambda: sweep_solve_per_speed(model, omega, rows, speeds), args.repeat)
    err = np.abs(a - b).max() / np.abs(b).max()
    print(f"[2] {speeds.size} speeds × 4000 frequencies: solved once + phases {t_once * 1e3:8.1f} ms, "
          f"solve per speed {t_each * 1e3:8.1f} ms, ratio ×{t_each / t_once:.1f} "
          f"(max rel. difference {err:.1e})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
