"""The distributed sweep engine: speed-up with workers, and its overhead on cheap points.

1. Speed-up: the same sweep of 40 points of moderate cost (the enriched reduced model with a
   bar length each, and its ride values at 12 speeds, ~0.2 s a point) on a local cluster of 1
   and of 2 worker processes: sweep times (cluster already started, best of 2) and their ratio (target
   ≥ 1.7× on two free cores); the cluster start-up (with each worker's imports) is printed apart.
2. Overhead: 400 cheap points (the body bending frequency of the plain reduced model, ~4 ms)
   through the engine on a started 1-worker cluster against a plain loop in this process that
   writes the same rows to the same kind of store (best of 3 interleaved; target ≤ 10 %).

Usage: python benchmarks/bench_sweep.py [--points N] [--cheap N]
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
    """First body bending frequency [Hz] of the plain reduced model."""
    import reduced
    from carriage.modes import undamped_modes
    from carriage.parameters import paper_vehicle

    modes = undamped_modes(reduced.build(paper_vehicle("abb").like_for_like().with_bar_length(p.bar_length)))
    return [{"point_key": p.key, "f_bend_hz": float(modes.frequency_hz[modes.labels.index("carriage body bending 1")])}]


class Store:
    """JSON-lines parts in a folder, each written to a temporary file and renamed."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def done_keys(self) -> set[str]:
        return {json.loads(line)["point_key"] for p in self.folder.glob("*.jsonl")
                for line in p.read_text().splitlines()}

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


def _engine(tasks, evaluate, n_workers, folder, repeat=1, serial=None):
    """(best sweep time [s] on a started cluster, start-up [s], counts, best serial time [s]):
    `repeat` sweeps into fresh folders, interleaved with the plain loop when `serial` is true
    (the best of each is kept: on shared cores the noise is ±20 %)."""
    from validation.sweep.dask_engine import run_dask

    cluster, t_up = _cluster(n_workers, evaluate, Point("warm-up", 5.0))
    best, best_serial = float("inf"), float("inf")
    try:
        for i in range(repeat):
            if serial:
                best_serial = min(best_serial, _serial(tasks, evaluate, Path(folder) / f"serial-{i}"))
            t = time.perf_counter()
            counts = run_dask(tasks, evaluate, Store(Path(folder) / f"engine-{i}"),
                              scheduler=cluster.scheduler_address, progress=False)
            best = min(best, time.perf_counter() - t)
        return best, t_up, counts, best_serial
    finally:
        cluster.close()


def _serial(tasks, evaluate, folder, part=50):
    """A plain loop writing parts of `part` points [s]."""
    store = Store(folder)
    t = time.perf_counter()
    for i in range(0, len(tasks), part):
        chunk = tasks[i:i + part]
        store.write([r for p in chunk for r in evaluate(p)], f"serial-{i}")
    return time.perf_counter() - t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=40, help="points of moderate cost (speed-up)")
    ap.add_argument("--cheap", type=int, default=400, help="cheap points (overhead)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        tasks = points(args.points)
        moderate(tasks[0])  # imports and caches of this process warm
        t1, up1, c1, _ = _engine(tasks, moderate, 1, tmp / "w1", repeat=2)
        t2, up2, c2, _ = _engine(tasks, moderate, 2, tmp / "w2", repeat=2)
        assert c1["computed"] == c2["computed"] == len(tasks) and c1["failed"] == c2["failed"] == 0
        print(f"1. speed-up, {len(tasks)} points of moderate cost ({t1 / len(tasks) * 1e3:.0f} ms a point):")
        print(f"   1 worker  {t1:7.2f} s   (start-up and imports {up1:.2f} s)")
        print(f"   2 workers {t2:7.2f} s   (start-up and imports {up2:.2f} s)")
        print(f"   ratio 1/2 workers: {t1 / t2:.2f}x   (with start-up: {(t1 + up1) / (t2 + up2):.2f}x; target >= 1.7x)")

        cheap_tasks = points(args.cheap)
        cheap(cheap_tasks[0])
        te, up, c, ts = _engine(cheap_tasks, cheap, 1, tmp / "cheap", repeat=3, serial=True)
        assert c["computed"] == len(cheap_tasks)
        print(f"2. overhead, {len(cheap_tasks)} cheap points ({ts / len(cheap_tasks) * 1e3:.1f} ms a point):")
        print(f"   plain loop        {ts:7.2f} s")
        print(f"   engine, 1 worker  {te:7.2f} s   (start-up and imports {up:.2f} s)")
        print(f"   overhead: {100 * (te / ts - 1):+.1f} %   (with start-up: {100 * ((te + up) / ts - 1):+.1f} %; "
              "target <= 10 %)")


if __name__ == "__main__":
    main()
