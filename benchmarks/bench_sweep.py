"""The distributed sweep engine: speed-up with workers, and its overhead on cheap points.

1. Speed-up: the same sweep of 100 points of moderate cost (the enriched reduced model with a
   bar length each, and its ride values at 12 speeds, ~0.1 s a point) on a local cluster of 1
   and of 2 worker processes: sweep times (cluster already started, best of 2) and their ratio (target
   ≥ 1.7× on two free cores); the cluster start-up (with each worker's imports) is printed apart.
2. Overhead: 1000 cheap points (the body bending frequency of the plain reduced model, ~4 ms;
   1000 points is the size of the trust-map sweep)
   through the engine on a started 1-worker cluster against a plain loop that writes the same
   rows to the same kind of store in a clean process (spawned, no Dask imported: what a user's
   own loop is), warmed like the worker. On this kind of shared machine the same loop's time
   varies by ±7 % run to run and by ±30 % while another process is busy, so the two are run in
   `--pairs` interleaved pairs (alternating which goes first) and the overhead is the median of
   the pairs' ratios, with its quartiles (target ≤ 10 %). It is split into the time the worker
   spends inside the points (each row carries its own in-point time: the per-point part) and the
   rest: scheduling, transfer and idle time, mostly a fixed cost per sweep (~80–100 ms: connecting,
   the first points' round trips, the last chunk's), printed in ms so that it can be scaled to
   another sweep size.

Usage: python benchmarks/bench_sweep.py [--points N] [--cheap N] [--pairs N] [--part 1|2]
(one BLAS thread everywhere, set before numpy loads; on a machine whose cores are busy with
other work the ratios are lower.)
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import json  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from typing import NamedTuple  # noqa: E402

SPEEDS_KMH = tuple(float(s) for s in range(60, 281, 20))  # 12 speeds [km/h]


class Point(NamedTuple):
    key: str
    bar_length: float  # [m]


def moderate(p: Point) -> list[dict]:
    """Ride comfort [-] at the body centre of the enriched reduced model, at 12 speeds."""
    import reduced
    from carriage.parameters import paper_vehicle
    from carriage.ride import spectral_ride

    model = reduced.build(paper_vehicle("abb").like_for_like().with_bar_length(p.bar_length), basis="enriched")
    ride = spectral_ride(model, ["body-centre"], SPEEDS_KMH)
    return [{"point_key": p.key, "speed_kmh": float(v), "comfort": float(c)}
            for v, c in zip(ride.speed_kmh, ride.comfort_index[:, 0])]


def cheap(p: Point) -> list[dict]:
    """First body bending frequency [Hz] of the plain reduced model, and the point's own time [s]."""
    import reduced
    from carriage.modes import undamped_modes
    from carriage.parameters import paper_vehicle

    t0 = time.perf_counter()
    modes = undamped_modes(reduced.build(paper_vehicle("abb").like_for_like().with_bar_length(p.bar_length)))
    f = float(modes.frequency_hz[modes.labels.index("carriage body bending 1")])
    return [{"point_key": p.key, "f_bend_hz": f, "seconds": time.perf_counter() - t0}]


class Store:
    """JSON-lines parts in a folder, each written to a temporary file and renamed."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def rows(self) -> list[dict]:
        return [json.loads(line) for p in self.folder.glob("*.jsonl") for line in p.read_text().splitlines()]

    def done_keys(self) -> set[str]:
        return {r["point_key"] for r in self.rows()}

    def write(self, rows, name):
        tmp = self.folder / f".{name}.tmp"
        tmp.write_text("".join(json.dumps(r) + "\n" for r in rows))
        os.replace(tmp, self.folder / f"{name}.jsonl")


def points(n: int) -> list[Point]:
    return [Point(f"p{i:04d}", 2.0 + 6.0 * i / max(1, n - 1)) for i in range(n)]


def _cluster(n, evaluate, task):
    """A started local cluster of n single-threaded worker processes whose workers have each
    evaluated `task` once (imports done, as in the warmed plain loop), and its start-up [s]."""
    from distributed import Client

    from validation.sweep.dask_engine import local_cluster

    t = time.perf_counter()
    cluster = local_cluster(n)  # the engine's own: what a sweep's --workers n gets
    with Client(cluster, set_as_default=False) as client:
        client.run(evaluate, task)
    return cluster, time.perf_counter() - t


def _engine(tasks, evaluate, n_workers, folder, repeat=1):
    """(best sweep time [s] on a started cluster of ``n_workers``, its start-up [s], counts)."""
    from validation.sweep.dask_engine import run_dask

    cluster, t_up = _cluster(n_workers, evaluate, Point("warm-up", 5.0))
    best = float("inf")
    try:
        for i in range(repeat):
            t = time.perf_counter()
            counts = run_dask(tasks, evaluate, Store(Path(folder) / f"engine-{i}"),
                              scheduler=cluster.scheduler_address, progress=False)
            best = min(best, time.perf_counter() - t)
        return best, t_up, counts
    finally:
        cluster.close()


def plain_loop(n: int, folder: str, part: int = 50) -> tuple[float, float]:
    """A plain loop over ``points(n)`` writing parts of ``part`` points: (wall [s], Σ in-point [s])."""
    tasks, store = points(n), Store(Path(folder))
    t = time.perf_counter()
    for i in range(0, len(tasks), part):
        store.write([r for p in tasks[i:i + part] for r in cheap(p)], f"serial-{i}")
    return time.perf_counter() - t, sum(r["seconds"] for r in store.rows())


def _warm() -> None:
    cheap(Point("warm-up", 5.0))


def overhead(n: int, pairs: int, folder: Path) -> dict:
    """The engine (1 worker, started and warmed) against the plain loop in a spawned clean process,
    in ``pairs`` interleaved pairs: per pair (engine wall, engine Σ in-point, plain wall, plain Σ in-point)."""
    import multiprocessing

    from validation.sweep.dask_engine import run_dask

    ctx = multiprocessing.get_context("spawn")  # a fresh interpreter: no Dask, no event loop thread
    cluster, t_up = _cluster(1, cheap, Point("warm-up", 5.0))
    out = []
    try:
        with ctx.Pool(1, initializer=_warm) as pool:
            for i in range(pairs):
                def engine():
                    store = Store(folder / f"engine-{i}")
                    t = time.perf_counter()
                    counts = run_dask(points(n), cheap, store, scheduler=cluster.scheduler_address, progress=False)
                    wall = time.perf_counter() - t
                    assert counts["computed"] == n and counts["failed"] == 0
                    return wall, sum(r["seconds"] for r in store.rows())

                def plain():
                    return pool.apply(plain_loop, (n, str(folder / f"plain-{i}")))

                if i % 2:
                    (pw, pin), (ew, ein) = plain(), engine()
                else:
                    (ew, ein), (pw, pin) = engine(), plain()
                out.append((ew, ein, pw, pin))
    finally:
        cluster.close()
    return {"pairs": out, "start_up_s": t_up}


def speedup(n: int) -> None:
    """Part 1: the same sweep on 1 and on 2 workers."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        tasks = points(n)
        moderate(tasks[0])  # imports and caches of this process warm
        t1, up1, c1 = _engine(tasks, moderate, 1, tmp / "w1", repeat=2)
        t2, up2, c2 = _engine(tasks, moderate, 2, tmp / "w2", repeat=2)
        assert c1["computed"] == c2["computed"] == len(tasks) and c1["failed"] == c2["failed"] == 0
        print(f"1. speed-up, {len(tasks)} points of moderate cost ({t1 / len(tasks) * 1e3:.0f} ms a point):")
        print(f"   1 worker  {t1:7.2f} s   (start-up and imports {up1:.2f} s)")
        print(f"   2 workers {t2:7.2f} s   (start-up and imports {up2:.2f} s)")
        print(f"   ratio 1/2 workers: {t1 / t2:.2f}x   (with start-up: {(t1 + up1) / (t2 + up2):.2f}x; target >= 1.7x)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=100, help="points of moderate cost (speed-up)")
    ap.add_argument("--cheap", type=int, default=1000, help="cheap points (overhead)")
    ap.add_argument("--pairs", type=int, default=9, help="interleaved engine / plain-loop pairs (overhead)")
    ap.add_argument("--part", type=int, choices=(1, 2), help="only part 1 (speed-up) or 2 (overhead)")
    args = ap.parse_args(argv)
    import numpy as np

    if args.part != 2:
        speedup(args.points)
    if args.part == 1:
        return
    with tempfile.TemporaryDirectory() as tmp:
        r = overhead(args.cheap, args.pairs, Path(tmp))
        ew, ein, pw, pin = (np.array(c) for c in zip(*r["pairs"]))
        total = ew / pw - 1
        q1, q2, q3 = np.percentile(total, [25, 50, 75])
        print(f"2. overhead, {args.cheap} cheap points ({np.median(pin) / args.cheap * 1e3:.1f} ms a point in a clean "
              f"process), {args.pairs} interleaved pairs:")
        print(f"   plain loop (clean process)  median {np.median(pw):6.3f} s   (range {pw.min():.3f}–{pw.max():.3f})")
        print(f"   engine, 1 worker            median {np.median(ew):6.3f} s   (range {ew.min():.3f}–{ew.max():.3f}; "
              f"start-up and imports {r['start_up_s']:.2f} s)")
        print(f"   overhead: median {100 * q2:+.1f} %   (quartiles {100 * q1:+.1f} % … {100 * q3:+.1f} %; target <= 10 %)")
        print(f"     inside the points (worker vs clean process): median {100 * np.median(ein / pin - 1):+.1f} %")
        print(f"     outside the points (scheduling, transfer, idle): median {100 * np.median((ew - ein) / pw):+.1f} % "
              f"of the plain loop ({1e3 * np.median(ew - ein):.0f} ms a sweep; the plain loop's own: "
              f"{1e3 * np.median(pw - pin):.0f} ms)")


if __name__ == "__main__":
    # Run as the module bench_sweep, so that the workers get its functions by reference (imported,
    # as the sweep's own validation.sweep.point.evaluate), not rebuilt from a pickle of __main__.
    import bench_sweep

    bench_sweep.main()
