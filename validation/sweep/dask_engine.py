"""Distributed engine of the design-space sweep: points evaluated in chunks on a Dask cluster.

``run_dask(tasks, evaluate, store, ...)`` has the contract of the serial engine: every task
(a picklable object with a ``.key`` str) whose key is not yet in ``store.done_keys()`` is
evaluated by ``evaluate(task) -> list[dict]`` and its rows are written by
``store.write(rows, name)``, one complete part per chunk, in the client process only.

Cluster. ``scheduler=None`` starts a ``distributed.LocalCluster`` of ``workers`` (default
:func:`max_workers`, the CPUs this process may use; more are refused: a worker is a
single-threaded process, and more of them than CPUs only share the same CPUs) single-threaded
worker processes and closes it at the end. ``scheduler="tcp://host:port"`` (or ``tls://`` with
Dask's TLS configuration) uses an existing cluster, once :func:`.dask_probe.probe_scheduler` has
found a Dask scheduler there within ``CONNECT_TIMEOUT_S`` (a ValueError says what answers
instead); it must have a worker within ``WORKERS_TIMEOUT_S``. Worker processes of the local
cluster get one BLAS thread (``BLAS_ENV`` is set, only while they spawn: the models are small,
and threaded BLAS on shared cores slows them down) and :data:`QUIET_CONFIG`: no statistical
profiler (it samples the task thread every 10 ms, taking the GIL from it) and fewer periodic
checks. Dask's default configuration gives ``dask worker`` processes one BLAS thread; the same
settings reach them through their environment (docs/sweep.md).

Code identity. Every chunk carries the client's ``identity()`` (default
:func:`validation.sweep.spec.code_version`, the hash of the code that computes a point, under
which the rows are stored); the worker computes its own before it evaluates anything and refuses
the chunk if they differ (:class:`CodeMismatch`), so a worker started from another checkout,
present at the start or joining later, computes no point. The client then stops the sweep with a
ValueError naming the worker; nothing of that chunk is written.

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
(an "error" row). The others are computed. Dask's task ``retries`` are not used: an exception in
``evaluate`` becomes that point's error row on the worker, and any other failure of a chunk
(e.g. ``evaluate`` not importable on the workers) would fail every chunk the same way, so it
stops the sweep with a RuntimeError and nothing of that chunk is written (it stays to do). A
point is written at most once: the client keeps the keys it wrote and drops any row of a key
already written. A point failed when :func:`validation.sweep.outcome.failed` says so.

Ctrl-C in the client, at any stage, cancels the chunks in flight, closes the cluster within
``INTERRUPT_CLOSE_S`` and re-raises; the parts written so far are complete (``store.write``
writes atomically) and a rerun computes only the rest.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import math
import os
import sys
import time
import uuid
from collections.abc import Callable, Sequence
from typing import Any

from .dask_probe import CONNECT_TIMEOUT_S, parse_address, probe_scheduler
from .outcome import failed

WORKERS_TIMEOUT_S = 30.0  # a reachable scheduler must have a worker within this long [s]
CLOSE_TIMEOUT_S = 10.0  # closing the client (and a local cluster) after a sweep [s]
INTERRUPT_CLOSE_S = 1.0  # the same after Ctrl-C or an error: the parts are complete already [s]
LOCAL_START_TIMEOUT_S = 120.0  # the local cluster's workers must have started within this long [s]
MAX_CHUNK_S = 10.0  # a chunk holds at most this much estimated work [s]
MIN_CHUNK_S = 0.5  # and, while every worker still gets its share, at least this much: a chunk costs
# ~15 ms of scheduling and transfer (measured: 400 cheap points, one chunk vs 21), so ≤ 3 % of 0.5 s
CHUNKS_PER_WORKER = 4  # at least this many chunks per worker (load balance)
IN_FLIGHT_PER_WORKER = 2  # chunks submitted ahead per worker
BLAS_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
            "VECLIB_MAXIMUM_THREADS": "1", "NUMEXPR_NUM_THREADS": "1"}

__all__ = ["run_dask", "chunk_size", "chunk_name", "evaluate_chunk", "CodeMismatch", "max_workers",
           "check_workers", "local_cluster", "open_cluster", "close_cluster", "QUIET_CONFIG"]


def max_workers() -> int:
    """The CPUs this process may run on (its affinity mask where the OS keeps one, else
    ``os.cpu_count()``): the most worker processes a local cluster may have."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def check_workers(value, name: str = "workers") -> int | None:
    """``value`` if it is None or a whole number in [1, :func:`max_workers`]; ValueError naming
    ``name`` (e.g. "--workers") and the allowed range otherwise."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"{name} = {value!r}: must be a whole number ≥ 1 (or None for the default)")
    top = max_workers()
    if value > top:
        raise ValueError(f"{name} = {value}: must be 1 to {top}, the CPUs this process may use: a worker is "
                         "a single-threaded process computing one point at a time, and more of them than "
                         "CPUs only share the same CPUs, adding processes, memory and start-up time")
    return value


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


class CodeMismatch(Exception):
    """A worker's evaluation code is not the client's (raised on the worker before any point)."""


def _worker_name() -> str:
    from distributed import get_worker

    try:
        return f"worker {get_worker().address}"
    except ValueError:  # not in a worker (a direct call)
        return f"process {os.getpid()}"


def evaluate_chunk(evaluate: Callable[[Any], list], tasks: Sequence[Any], expected: str | None = None,
                   identity: Callable[[], str] | None = None) -> list[tuple[str, list, float]]:
    """Run on a worker: ``[(key, rows, seconds)]`` for each task; an exception of ``evaluate``
    or a result that is not a non-empty list of dicts becomes the error row of that point.
    With ``expected``, first :class:`CodeMismatch` unless ``identity()`` here equals it."""
    if expected is not None:
        found = identity()
        if found != expected:
            raise CodeMismatch(f"{_worker_name()} runs other evaluation code than the client: "
                               f"{identity.__module__}.{identity.__qualname__}() is {found!r} there, "
                               f"{expected!r} here; start the worker from the client's checkout")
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


def _check(tasks, workers, scheduler, chunk) -> list:
    tasks = list(tasks)
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1):
        raise ValueError(f"chunk = {chunk!r}: must be a whole number ≥ 1 (or None for the default)")
    if scheduler is not None:
        parse_address(scheduler)
        if workers is not None:
            raise ValueError(f"workers = {workers}: applies to a local cluster only; the cluster at "
                             f"{scheduler} has its own workers (leave workers unset)")
    check_workers(workers)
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
    """A LocalCluster of ``n`` single-threaded worker processes with one BLAS thread each, the
    :data:`QUIET_CONFIG`, and SIGINT blocked (see :func:`_block_sigint`); within
    ``LOCAL_START_TIMEOUT_S`` or a RuntimeError."""
    import dask
    from multiprocessing import resource_tracker

    from distributed import LocalCluster

    # The nanny takes the BLAS variables from the client's environment before the configuration,
    # and sets them before it spawns a worker (and keeps them for the restarts of a worker).
    environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}) or {})
    saved = {k: os.environ.get(k) for k in BLAS_ENV}
    os.environ.update(BLAS_ENV)
    # Started from here: started by the thread spawning the first worker, it would unblock SIGINT there.
    resource_tracker.ensure_running()
    try:
        with dask.config.set({"distributed.nanny.pre-spawn-environ": {**environ, **BLAS_ENV}, **QUIET_CONFIG}):
            # no dashboard; the scheduler's own HTTP server (health, metrics) on a free port, not
            # on 8787, which another cluster may hold (Dask then warns and takes another)
            cluster = LocalCluster(n_workers=0, threads_per_worker=1, processes=True, dashboard_address=None,
                                   scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}, silence_logs=logging.ERROR)
            try:
                cluster.sync(_block_sigint)
                cluster.scale(n)
                cluster.wait_for_workers(n, timeout=LOCAL_START_TIMEOUT_S)
            except BaseException as exc:
                close_cluster(None, cluster, interrupted=True)
                if isinstance(exc, TimeoutError):
                    raise RuntimeError(f"the local cluster's {n} workers did not start within "
                                       f"{LOCAL_START_TIMEOUT_S:g} s") from exc
                raise
            return cluster
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


async def _block_sigint() -> None:
    """Block SIGINT in the cluster's event-loop thread, and so in the threads it starts and the
    worker processes they spawn (a signal mask is inherited): a Ctrl-C at the terminal, sent to
    every process of the foreground group, reaches the client alone, which closes the workers,
    instead of ending each worker with a traceback. (Python handles signals in its main thread
    only, so the loop thread loses nothing.)"""
    import signal

    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})


def open_cluster(workers: int | None = None, scheduler: str | None = None):
    """(client, local cluster or None, worker threads): a LocalCluster of ``workers`` processes
    (default :func:`max_workers`), or the cluster at ``scheduler`` once
    :func:`.dask_probe.probe_scheduler` has found its scheduler and it has a worker.
    ValueError for a scheduler that is not one, or has no worker in time."""
    from distributed import Client

    if scheduler is None:
        n = workers or max_workers()
        cluster = local_cluster(n)
        try:
            client = Client(cluster, set_as_default=False)
        except BaseException:
            close_cluster(None, cluster, interrupted=True)
            raise
        return client, cluster, n
    probe_scheduler(scheduler, timeout=CONNECT_TIMEOUT_S)
    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
    except (OSError, TimeoutError):
        raise ValueError(f"scheduler {scheduler}: not reachable within {CONNECT_TIMEOUT_S:g} s") from None
    try:
        client.wait_for_workers(1, timeout=WORKERS_TIMEOUT_S)
    except (OSError, TimeoutError):
        close_cluster(client, None, interrupted=True)
        raise ValueError(f"scheduler {scheduler}: no worker joined within {WORKERS_TIMEOUT_S:g} s") from None
    except BaseException:
        close_cluster(client, None, interrupted=True)
        raise
    return client, None, threads(client)


def close_cluster(client, cluster, *, interrupted: bool) -> None:
    """Close the client (if any), then the local cluster (if any), each within ``CLOSE_TIMEOUT_S``.

    When the sweep was interrupted or failed, or the close itself is (Ctrl-C while closing):
    within ``INTERRUPT_CLOSE_S`` in all, the local worker processes killed rather than waited for
    (a Nanny waits 4 s for a worker busy with a point, and for a starting worker to be up), and
    any failure let go, so that the exception on its way out is the one the caller sees. A local
    cluster still not closed then is left to end with this process (its worker processes watch it
    and exit with it), and Dask's exit hook is told not to wait 10 s more for it."""
    if not interrupted:
        try:
            if client is not None:
                client.close(timeout=CLOSE_TIMEOUT_S)
            if cluster is not None:
                cluster.close(timeout=CLOSE_TIMEOUT_S)
            return
        except BaseException:
            close_cluster(client, cluster, interrupted=True)
            raise
    deadline = time.monotonic() + INTERRUPT_CLOSE_S

    def left() -> float:
        return max(0.1, deadline - time.monotonic())

    try:
        # quiet: a worker killed while it starts logs an error, and so does Dask's sync() when it
        # was interrupted before its coroutine began (a NameError in its cancel callback)
        with _quiet_logs():
            if client is not None:
                with contextlib.suppress(Exception):
                    client.close(timeout=left())
            if cluster is not None:
                nannies = list(cluster.workers.values())
                with contextlib.suppress(Exception):
                    cluster.sync(_kill_workers, nannies, callback_timeout=left())
                _kill_processes(nannies)  # those the nannies did not kill in time (a loaded machine)
                with contextlib.suppress(Exception):
                    cluster.close(timeout=left())
    finally:
        if cluster is not None and getattr(cluster.status, "name", "") != "closed":
            cluster.shutdown_on_close = False  # distributed.deploy.spec.close_clusters skips it at exit


@contextlib.contextmanager
def _quiet_logs():
    """Only critical messages from Dask's and Tornado's loggers, for the duration."""
    loggers = [logging.getLogger(name) for name in ("distributed", "tornado.application")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels):
            lg.setLevel(level)


KILL_GRACE_S = 0.05  # Nanny.close(timeout): the worker process is killed after 0.8 of it [s]


async def _kill_workers(nannies: list) -> None:
    """Close the local cluster's nannies (so that none starts its worker again), each killing its
    worker process at once: before the scheduler closes, so that no worker logs the lost
    scheduler, and without waiting for the point it computes."""
    import asyncio

    await asyncio.gather(*(n.close(timeout=KILL_GRACE_S) for n in nannies), return_exceptions=True)


def _kill_processes(nannies: list) -> None:
    """SIGKILL the worker processes of closed nannies still alive, before the scheduler closes (a
    worker that outlives it logs its failed heartbeat with a traceback)."""
    import signal

    for nanny in nannies:
        pid = getattr(getattr(nanny, "process", None), "pid", None)
        if pid:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)


def threads(client) -> int:
    """Worker threads of the client's cluster now (at least 1)."""
    return max(1, sum(client.nthreads().values()))


class _Sweep:
    """One sweep on a client's cluster: the submission policy (:meth:`fill`), the result handling
    (:meth:`collect`, :meth:`write`) and the resilience to KilledWorker (:meth:`killed`); the
    module docstring gives the rules."""

    def __init__(self, client, evaluate, store, *, workers: int, grows: bool, chunk: int | None,
                 identity: Callable[[], str], counts: dict, bar):
        from distributed import as_completed

        self.client, self.evaluate, self.store, self.bar = client, evaluate, store, bar
        self.workers, self.grows, self.chunk, self.counts = workers, grows, chunk, counts
        self.identity, self.expected = identity, identity()
        self.pending: list = []  # popped from the end
        self.suspects: list = []  # points of chunks Dask gave up on, each retried alone
        self.in_flight: dict = {}  # future -> (name, tasks, retried alone)
        self.written: set[str] = set()
        self.cost = [0.0, 0]  # seconds, points measured on the workers
        self.token, self.serial = uuid.uuid4().hex[:8], 0
        self.futures = as_completed(loop=client.loop)

    def run(self, todo: list) -> None:
        """Evaluate and write ``todo``; on any exception (Ctrl-C too) cancel what is in flight."""
        self.pending = list(reversed(todo))
        try:
            self.fill()
            for future in self.futures:
                name, part, alone = self.in_flight.pop(future)
                self.write(name, self.collect(future, name, part, alone))
                if self.grows:
                    self.workers = threads(self.client)  # an external cluster may grow or shrink
                self.fill()
        except BaseException:
            if self.in_flight:
                with contextlib.suppress(Exception):
                    self.client.cancel(list(self.in_flight), force=True)
            raise

    def submit(self, part: list, alone: bool) -> None:
        name = chunk_name([t.key for t in part])
        self.serial += 1
        future = self.client.submit(evaluate_chunk, self.evaluate, part, self.expected, self.identity,
                                    key=f"sweep-{name}-{self.token}-{self.serial}", pure=False)
        self.in_flight[future] = (name, part, alone)
        self.futures.add(future)

    def fill(self) -> None:
        """The submission policy: suspects one at a time, alone; else chunks of :func:`chunk_size`
        until ``IN_FLIGHT_PER_WORKER`` per worker are in flight."""
        if self.suspects:  # one at a time, once the sweep's other chunks are done
            if not self.in_flight:
                self.submit([self.suspects.pop()], alone=True)
            return
        while self.pending and len(self.in_flight) < IN_FLIGHT_PER_WORKER * self.workers:
            measured = self.cost[0] / self.cost[1] if self.cost[1] else None
            size = self.chunk or chunk_size(len(self.pending), self.workers, measured)
            self.submit([self.pending.pop() for _ in range(min(size, len(self.pending)))], alone=False)

    def collect(self, future, name: str, part: list, alone: bool) -> list:
        """The chunk's ``[(key, rows, seconds)]``; ValueError for a worker of other code,
        RuntimeError for any other failure of the chunk (nothing of it is written)."""
        from distributed.scheduler import KilledWorker

        try:
            return future.result()
        except KilledWorker as exc:
            return self.killed(part, alone, exc)
        except CodeMismatch as exc:
            raise ValueError(f"{exc}; the sweep is refused, and nothing of that chunk ({name}) was written") from None
        except Exception as exc:
            raise RuntimeError(f"sweep chunk {name} failed on the cluster ({type(exc).__name__}: "
                               f"{exc}); nothing of it was written") from exc
        finally:
            future.release()

    def killed(self, part: list, alone: bool, exc) -> list:
        """The resilience: a chunk Dask gave up on is retried a point at a time, alone; a point
        whose worker died while it was alone is recorded as failed."""
        if alone:
            key = part[0].key
            return [(key, [_error_row(key, f"the worker process died evaluating this point alone ({exc})")], 0.0)]
        self.suspects.extend(reversed(part))
        return []

    def write(self, name: str, results: list) -> None:
        """One part of the chunk's points not written before; the counts, costs and progress."""
        results = [r for r in results if r[0] not in self.written]
        if not results:
            return
        self.store.write([row for _, rows, _ in results for row in rows], name)
        n_failed = sum(failed(rows) for _, rows, _ in results)
        self.written.update(key for key, _, _ in results)
        self.cost[0] += sum(s for _, _, s in results)
        self.cost[1] += len(results)
        self.counts["computed"] += len(results)
        self.counts["failed"] += n_failed
        self.bar.update(len(results))
        if n_failed:
            self.bar.set_postfix(failed=self.counts["failed"])


def _code_version() -> Callable[[], str]:
    from .spec import code_version

    return code_version


def run_dask(tasks: Sequence[Any], evaluate: Callable[[Any], list[dict]], store, *,
             workers: int | None = None, scheduler: str | None = None, chunk: int | None = None,
             progress: bool = True, identity: Callable[[], str] | None = None) -> dict:
    """Evaluate the tasks not yet stored on a Dask cluster, writing one part per chunk.

    ``identity``: a function importable on the workers that names the code evaluating a point
    (default :func:`validation.sweep.spec.code_version`); a worker where it differs from the
    client's is refused. Returns {"total", "done_before", "computed", "failed", "seconds" [s],
    "workers"} ("workers": worker threads at the start; "failed": points written with an error).
    """
    from tqdm import tqdm

    tasks = _check(tasks, workers, scheduler, chunk)
    t_start = time.perf_counter()
    done = set(store.done_keys())
    todo = [t for t in tasks if t.key not in done]
    counts = {"total": len(tasks), "done_before": len(tasks) - len(todo), "computed": 0, "failed": 0,
              "seconds": 0.0, "workers": 0}
    if todo:
        client, cluster, counts["workers"] = open_cluster(workers, scheduler)
        finished = False
        try:
            with tqdm(total=len(tasks), initial=counts["done_before"], unit="pt", file=sys.stderr,
                      disable=not progress, desc="sweep", dynamic_ncols=True) as bar:
                bar.set_postfix(failed=0)
                _Sweep(client, evaluate, store, workers=counts["workers"], grows=scheduler is not None,
                       chunk=chunk, identity=identity or _code_version(), counts=counts, bar=bar).run(todo)
            finished = True
        finally:
            close_cluster(client, cluster, interrupted=not finished)
    counts["seconds"] = time.perf_counter() - t_start
    return counts
