"""Distributed engine of the design-space sweep: points evaluated in chunks on a Dask cluster.

``run_dask(tasks, evaluate, store, ...)`` has the contract of the serial engine: every task
(a picklable object with a ``.key`` str) whose key is not yet in ``store.done_keys()`` is
evaluated by ``evaluate(task) -> list[dict]`` and its rows are written by
``store.write(rows, name)``, one complete part per chunk, in the client process only.

Cluster. ``scheduler=None`` starts a ``distributed.LocalCluster`` of ``workers`` (default
``os.cpu_count()``) single-threaded worker processes and closes it at the end;
``scheduler="tcp://host:port"`` uses an existing cluster (its workers must be able to import
this project: start them from the project root or with it on ``PYTHONPATH``). An unreachable
scheduler is a ValueError after ``CONNECT_TIMEOUT_S``. Worker processes of the local cluster
get one BLAS thread (``BLAS_ENV`` is set before they spawn: the models are small, and threaded
BLAS on shared cores slows them down) and :data:`QUIET_CONFIG`: no statistical profiler (it
samples the task thread every 10 ms, taking the GIL from it) and fewer periodic checks. Dask's
default configuration gives ``dask worker`` processes one BLAS thread; the same settings reach
them through their environment (docs/sweep.md: ``DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False``
and the like).

Chunks (the rule, when ``chunk`` is not given): a chunk of ``ceil(remaining / (4 workers))``
points, so that there are at least ~4 chunks per worker and the last ones are small (the
cluster finishes together: guided self-scheduling), and at most ``MAX_CHUNK_S`` (10 s) of
work at the mean cost per point measured on the workers so far (the first chunks, before any
measurement, are single points). At most ``2 workers`` chunks are in flight, so no worker
waits for the client while it writes, and memory stays flat; each chunk's rows are written as
soon as it completes (``as_completed``): an interruption loses at most the chunks in flight.

Resilience. A worker that dies (killed, out of memory) loses its chunk; Dask reschedules it on
another worker (``distributed.scheduler.allowed-failures`` times). When Dask gives up on a
chunk (``KilledWorker``), its points become suspects: Dask blames every chunk that was on the
dying worker, including one only queued there, so a suspect is retried alone, one point with
nothing else of the sweep in flight. A suspect that completes is written as usual; one whose
worker dies again while it is alone is the point that kills workers, and is recorded as failed
(an "error" row). The others are computed. Dask's task ``retries`` are not used: an exception in ``evaluate`` becomes that
point's error row on the worker, and any other failure of a chunk (e.g. ``evaluate`` not
importable on the workers) would fail every chunk the same way, so it stops the sweep with a
RuntimeError and nothing of that chunk is written (it stays to do). A point is written at most
once: the client keeps the keys it wrote and drops any row of a key already written.

Ctrl-C in the client cancels the chunks in flight, closes the cluster and re-raises; the parts
written so far are complete (``store.write`` writes atomically) and a rerun computes only the
rest.
"""

from __future__ import annotations

import hashlib
import logging
import math
import os
import re
import sys
import time
import uuid
from collections.abc import Callable, Sequence
from typing import Any

CONNECT_TIMEOUT_S = 5.0  # an unreachable scheduler is refused after this long [s]
WORKERS_TIMEOUT_S = 30.0  # a reachable scheduler must have a worker within this long [s]
MAX_CHUNK_S = 10.0  # a chunk holds at most this much estimated work [s]
MIN_CHUNK_S = 0.5  # and, while every worker still gets its share, at least this much: a chunk costs
# ~15 ms of scheduling and transfer (measured: 400 cheap points, one chunk vs 21), so ≤ 3 % of 0.5 s
CHUNKS_PER_WORKER = 4  # at least this many chunks per worker (load balance)
IN_FLIGHT_PER_WORKER = 2  # chunks submitted ahead per worker
BLAS_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
            "VECLIB_MAXIMUM_THREADS": "1", "NUMEXPR_NUM_THREADS": "1"}

_ADDRESS = re.compile(r"^(tcp|tls)://\S+:\d{1,5}$")


def chunk_size(remaining: int, workers: int, seconds_per_point: float | None = None) -> int:
    """Points in the next chunk: ``ceil(remaining / (4 workers))``, raised to ``MIN_CHUNK_S`` of work
    at ``seconds_per_point`` [s] (but not beyond a worker's share ``ceil(remaining / workers)``),
    at most ``MAX_CHUNK_S`` of work; 1 while no cost is measured yet; at least 1."""
    w = max(1, workers)
    size = math.ceil(remaining / (CHUNKS_PER_WORKER * w))
    if seconds_per_point is None:
        size = 1
    elif seconds_per_point > 0:
        size = max(size, min(math.floor(MIN_CHUNK_S / seconds_per_point), math.ceil(remaining / w)))
        size = min(size, math.floor(MAX_CHUNK_S / seconds_per_point))
    return max(1, size)


def chunk_name(keys: Sequence[str]) -> str:
    """Name of the part holding these points: a hash of their keys (unique per set of points,
    the same on every run, so a rerun never overwrites a part: it has none of its keys)."""
    return "chunk-" + hashlib.sha1("\n".join(keys).encode()).hexdigest()[:16]


def _error_row(key: str, message: str) -> dict:
    return {"point_key": key, "error": message}


def evaluate_chunk(evaluate: Callable[[Any], list], tasks: Sequence[Any]) -> list[tuple[str, list, float]]:
    """Run on a worker: ``[(key, rows, seconds)]`` for each task; an exception of ``evaluate``
    or a result that is not a non-empty list of dicts becomes the error row of that point."""
    out = []
    for task in tasks:
        t0 = time.perf_counter()
        try:
            rows = evaluate(task)
            if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
                rows = [_error_row(task.key, f"evaluate returned {type(rows).__name__} "
                                   f"{str(rows)[:80]!r}, not a non-empty list of dicts")]
        except Exception as exc:  # a failing point must not stop the sweep
            rows = [_error_row(task.key, f"{type(exc).__name__}: {exc}")]
        out.append((task.key, rows, time.perf_counter() - t0))
    return out


def _failed(rows: list[dict]) -> bool:
    """A point failed when one of its rows has an "error" value (not None, "" or NaN)."""
    def is_error(v):
        return v is not None and v != "" and not (isinstance(v, float) and math.isnan(v))
    return any(is_error(r.get("error")) for r in rows)


def _check(tasks, workers, scheduler, chunk) -> list:
    tasks = list(tasks)
    for name, value in (("workers", workers), ("chunk", chunk)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int) or value < 1):
            raise ValueError(f"{name} = {value!r}: must be a whole number ≥ 1 (or None for the default)")
    if scheduler is not None:
        if not isinstance(scheduler, str) or not _ADDRESS.match(scheduler):
            raise ValueError(f"scheduler = {scheduler!r}: must be a Dask scheduler address "
                             "'tcp://host:port' (or None for a local cluster)")
        if workers is not None:
            raise ValueError(f"workers = {workers}: applies to a local cluster only; the cluster at "
                             f"{scheduler} has its own workers (leave workers unset)")
    seen = set()
    for t in tasks:
        key = getattr(t, "key", None)
        if not isinstance(key, str) or not key:
            raise ValueError(f"task {t!r}: has no key (a non-empty str .key is needed)")
        if key in seen:
            raise ValueError(f"task key {key!r}: appears twice; each point needs its own key")
        seen.add(key)
    return tasks


QUIET_CONFIG = {
    "distributed.worker.profile.enabled": False,  # samples the task thread every 10 ms
    "distributed.admin.tick.interval": "1s",  # event-loop responsiveness check (default 20 ms)
    "distributed.admin.system-monitor.interval": "5s",  # CPU/memory/network statistics (default 0.5 s)
    "distributed.worker.memory.monitor-interval": "1s",  # memory limits (default 0.1 s)
}
"""The local cluster's settings that wake its event loops less often. Each wake of a worker's event
loop takes the GIL from the thread computing a point: with Dask's defaults a worker's loop woke
188 times a second during a sweep of 4 ms points, 81 times with these (cProfile of the loop)."""


def local_cluster(n: int):
    """A LocalCluster of ``n`` single-threaded worker processes with one BLAS thread each and the
    :data:`QUIET_CONFIG` (see the module docstring)."""
    import dask
    from distributed import LocalCluster

    # The nanny takes the BLAS variables from the client's environment before the configuration,
    # and sets them before it spawns a worker (and keeps them for the restarts of a worker).
    environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}) or {})
    saved = {k: os.environ.get(k) for k in BLAS_ENV}
    os.environ.update(BLAS_ENV)
    try:
        with dask.config.set({"distributed.nanny.pre-spawn-environ": {**environ, **BLAS_ENV}, **QUIET_CONFIG}):
            return LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                                silence_logs=logging.ERROR)
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _open(workers, scheduler):
    """(client, cluster or None, number of worker threads)."""
    from distributed import Client

    if scheduler is None:
        n = workers or os.cpu_count() or 1
        cluster = local_cluster(n)
        try:
            client = Client(cluster, set_as_default=False)
        except BaseException:
            cluster.close()
            raise
        return client, cluster, n
    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
    except (OSError, TimeoutError):
        raise ValueError(f"scheduler {scheduler}: not reachable within {CONNECT_TIMEOUT_S:g} s") from None
    try:
        client.wait_for_workers(1, timeout=WORKERS_TIMEOUT_S)
    except (OSError, TimeoutError):
        client.close()
        raise ValueError(f"scheduler {scheduler}: no worker joined within {WORKERS_TIMEOUT_S:g} s") from None
    except BaseException:
        client.close()
        raise
    return client, None, _threads(client)


def _threads(client) -> int:
    return max(1, sum(client.nthreads().values()))


def run_dask(tasks: Sequence[Any], evaluate: Callable[[Any], list[dict]], store, *,
             workers: int | None = None, scheduler: str | None = None, chunk: int | None = None,
             progress: bool = True) -> dict:
    """Evaluate the tasks not yet stored on a Dask cluster, writing one part per chunk.

    Returns {"total", "done_before", "computed", "failed", "seconds" [s], "workers"}
    ("workers": worker threads at the start; "failed": points written with an error).
    """
    from distributed import as_completed
    from distributed.scheduler import KilledWorker
    from tqdm import tqdm

    tasks = _check(tasks, workers, scheduler, chunk)
    t_start = time.perf_counter()
    done = set(store.done_keys())
    todo = [t for t in tasks if t.key not in done]
    counts = {"total": len(tasks), "done_before": len(tasks) - len(todo), "computed": 0, "failed": 0,
              "seconds": 0.0, "workers": 0}
    if not todo:
        counts["seconds"] = time.perf_counter() - t_start
        return counts

    client, cluster, n_workers = _open(workers, scheduler)
    counts["workers"] = n_workers
    token = uuid.uuid4().hex[:8]
    pending = list(reversed(todo))  # popped from the end
    suspects: list = []  # points of chunks Dask gave up on, each retried alone
    in_flight: dict = {}  # future -> (name, tasks, retried alone)
    written: set[str] = set()
    cost = [0.0, 0]  # seconds, points measured on the workers
    serial = [0]
    bar = tqdm(total=len(tasks), initial=counts["done_before"], unit="pt", file=sys.stderr,
               disable=not progress, desc="sweep", dynamic_ncols=True)
    bar.set_postfix(failed=0)
    futures = as_completed(loop=client.loop)

    def submit(part: list, alone: bool) -> None:
        name = chunk_name([t.key for t in part])
        serial[0] += 1
        future = client.submit(evaluate_chunk, evaluate, part, key=f"sweep-{name}-{token}-{serial[0]}",
                               pure=False)
        in_flight[future] = (name, part, alone)
        futures.add(future)

    def fill() -> None:
        if suspects:  # one at a time, once the sweep's other chunks are done
            if not in_flight:
                submit([suspects.pop()], alone=True)
            return
        while pending and len(in_flight) < IN_FLIGHT_PER_WORKER * n_workers:
            size = chunk or chunk_size(len(pending), n_workers, cost[0] / cost[1] if cost[1] else None)
            submit([pending.pop() for _ in range(min(size, len(pending)))], alone=False)

    try:
        fill()
        for future in futures:
            name, part, alone = in_flight.pop(future)
            try:
                results = future.result()
            except KilledWorker as exc:
                if alone:
                    results = [(part[0].key, [_error_row(part[0].key, f"the worker process died evaluating "
                                                         f"this point alone ({exc})")], 0.0)]
                else:
                    suspects.extend(reversed(part))
                    results = []
            except Exception as exc:
                raise RuntimeError(f"sweep chunk {name} failed on the cluster ({type(exc).__name__}: "
                                   f"{exc}); nothing of it was written") from exc
            finally:
                future.release()
            results = [r for r in results if r[0] not in written]
            if results:
                store.write([row for _, rows, _ in results for row in rows], name)
                failed = sum(_failed(rows) for _, rows, _ in results)
                written.update(key for key, _, _ in results)
                cost[0] += sum(s for _, _, s in results)
                cost[1] += len(results)
                counts["computed"] += len(results)
                counts["failed"] += failed
                bar.update(len(results))
                if failed:
                    bar.set_postfix(failed=counts["failed"])
            if scheduler is not None:
                n_workers = _threads(client)  # an external cluster may grow or shrink
            fill()
    except BaseException:
        if in_flight:
            client.cancel(list(in_flight), force=True)
        raise
    finally:
        bar.close()
        try:
            client.close(timeout=10)
        finally:
            if cluster is not None:
                cluster.close(timeout=10)
    counts["seconds"] = time.perf_counter() - t_start
    return counts
