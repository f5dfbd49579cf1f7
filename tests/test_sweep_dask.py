"""The distributed sweep engine (validation/sweep/dask_engine.py) on real Dask clusters.

Synthetic points: each computes the body's first bending frequency of the reduced model with
the bars of a given length (a few ms), so a serial loop over the same points is the
independent reference; rows are compared as sets. The store here is an in-test one (JSON-lines
parts, written atomically, refusing to write a part twice).
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import dask
import distributed  # noqa: F401  (loads its configuration before the tests' dask.config.set)
import pytest

import reduced
from carriage.modes import undamped_modes
from carriage.parameters import paper_vehicle
from validation.sweep import dask_engine
from validation.sweep.dask_engine import chunk_name, chunk_size, run_dask

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Point:
    key: str
    bar_length: float  # [m]
    fail: str = ""  # "row": evaluate returns an error row; "raise": evaluate raises; "kill": kills its process
    sleep: float = 0.0  # extra cost [s]
    log: str = ""  # file to which each evaluation appends "key pid"


def evaluate(p: Point) -> list[dict]:
    """Rows of one point: the first body bending frequency [Hz] with bars of p.bar_length [m]."""
    if p.log:
        with open(p.log, "a") as f:
            f.write(f"{p.key} {os.getpid()}\n")
    if p.fail == "raise":
        raise ValueError(f"synthetic exception at {p.key}")
    if p.fail == "kill":  # after p.sleep: time for the scheduler to queue the next chunk behind it
        time.sleep(p.sleep)
        os.kill(os.getpid(), signal.SIGKILL)
    if p.fail == "row":
        return [{"point_key": p.key, "error": "synthetic failure"}]
    if p.sleep:
        time.sleep(p.sleep)
    model = reduced.build(paper_vehicle("abb").like_for_like().with_bar_length(p.bar_length))
    modes = undamped_modes(model)
    f = float(modes.frequency_hz[modes.labels.index("carriage body bending 1")])
    return [{"point_key": p.key, "bar_length_m": p.bar_length, "f_bend_hz": f,
             "blas": os.environ.get("OPENBLAS_NUM_THREADS")}]


def points(n, **kw) -> list[Point]:
    return [Point(f"p{i:03d}", 2.0 + 6.0 * i / max(1, n - 1), **kw) for i in range(n)]


class PartStore:
    """JSON-lines parts in a folder; a part is written to a temporary file and renamed."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.writes = 0

    def parts(self) -> dict[str, list[dict]]:
        return {p.stem: [json.loads(line) for line in p.read_text().splitlines()]
                for p in sorted(self.folder.glob("*.jsonl"))}

    def rows(self) -> list[dict]:
        return [r for rows in self.parts().values() for r in rows]

    def done_keys(self) -> set[str]:
        return {r["point_key"] for r in self.rows()}

    def write(self, rows: list[dict], name: str) -> None:
        path = self.folder / f"{name}.jsonl"
        assert not path.exists(), f"part {name} written twice"
        tmp = self.folder / f".{name}.tmp"
        tmp.write_text("".join(json.dumps(r, sort_keys=True) + "\n" for r in rows))
        os.replace(tmp, path)
        self.writes += 1


def as_set(rows, drop=()) -> list[str]:
    """Rows as sorted JSON strings (a multiset: duplicates stay)."""
    return sorted(json.dumps({k: v for k, v in r.items() if k not in drop}, sort_keys=True) for r in rows)


def serial(tasks) -> list[dict]:
    """The independent reference: a plain loop; the raising point's row is typed by hand."""
    out = []
    for t in tasks:
        if t.fail == "raise":
            out.append({"point_key": t.key, "error": f"ValueError: synthetic exception at {t.key}"})
        else:
            out.extend(evaluate(t))
    return out


def keys_once(store, tasks):
    keys = [r["point_key"] for r in store.rows()]
    assert sorted(keys) == sorted(t.key for t in tasks), "a point is missing or stored twice"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# ---------------------------------------------------------------------------------------------
# fast: the rule and the refusals (no cluster)


def test_chunk_size_rule():
    # hand-typed from the documented rule: ceil(remaining / (4 workers)), at most 10 s of work
    assert chunk_size(100, 2, None) == 1  # no cost measured yet: single points
    assert chunk_size(100, 2, 0.01) == 50  # ceil(100 / 8) = 13 raised to 0.5 s of work, a worker's share
    assert chunk_size(100, 2, 0.1) == 13  # ceil(100 / 8): 13 points are more than 0.5 s
    assert chunk_size(100_000, 2, 0.01) == 1000  # 10 s / 0.01 s
    assert chunk_size(100_000, 2, 0.5) == 20  # 10 s / 0.5 s
    assert chunk_size(3, 2, 0.01) == 2  # the tail: a worker's share (ceil(3 / 2))
    assert chunk_size(3, 2, 1.0) == 1  # the tail of dear points: single points
    assert chunk_size(100, 2, 60.0) == 1  # a point dearer than 10 s still goes alone


def test_chunk_names_unique_and_stable():
    assert chunk_name(["a", "b"]) == chunk_name(["a", "b"])
    assert chunk_name(["a", "b"]) != chunk_name(["a"])
    assert chunk_name(["ab"]) != chunk_name(["a", "b"])


@pytest.mark.parametrize("kwargs, words", [
    ({"workers": 0}, ["workers = 0", "≥ 1"]),
    ({"workers": 1.5}, ["workers = 1.5", "whole number"]),
    ({"chunk": -2}, ["chunk = -2", "≥ 1"]),
    ({"scheduler": "127.0.0.1:8786"}, ["scheduler = '127.0.0.1:8786'", "tcp://host:port"]),
    ({"scheduler": "tcp://127.0.0.1:1", "workers": 2}, ["workers = 2", "local cluster only"]),
])
def test_bad_arguments_refused_before_any_work(tmp_path, kwargs, words):
    store = PartStore(tmp_path)
    t0 = time.perf_counter()
    with pytest.raises(ValueError) as err:
        run_dask(points(3), evaluate, store, progress=False, **kwargs)
    assert time.perf_counter() - t0 < 1.0  # no cluster was started
    for w in words:
        assert w in str(err.value)
    assert store.writes == 0


def test_duplicate_keys_refused(tmp_path):
    tasks = points(2) + [Point("p000", 3.0)]
    with pytest.raises(ValueError, match="'p000': appears twice"):
        run_dask(tasks, evaluate, PartStore(tmp_path), progress=False)


def test_all_done_starts_no_cluster(tmp_path):
    store = PartStore(tmp_path)
    tasks = points(4)
    store.write(serial(tasks), "earlier")
    t0 = time.perf_counter()
    counts = run_dask(tasks, evaluate, store, workers=2, progress=False)
    assert time.perf_counter() - t0 < 1.0
    assert counts == {**counts, "total": 4, "done_before": 4, "computed": 0, "failed": 0, "workers": 0}


def test_unreachable_scheduler_is_a_clear_error(tmp_path, monkeypatch):
    assert dask_engine.CONNECT_TIMEOUT_S <= 10.0  # "within a few seconds"
    monkeypatch.setattr(dask_engine, "CONNECT_TIMEOUT_S", 1.0)
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"  # nothing listens there
    t0 = time.perf_counter()
    with pytest.raises(ValueError) as err:
        run_dask(points(3), evaluate, PartStore(tmp_path), scheduler=address, progress=False)
    assert time.perf_counter() - t0 < 4.0  # 1 s timeout + margin for a loaded machine
    assert str(err.value) == f"scheduler {address}: connection refused for 1 s (nothing listens at 127.0.0.1 port {port})"


# ---------------------------------------------------------------------------------------------
# slow: real clusters


@pytest.mark.slow
def test_local_cluster_gives_the_serial_rows(tmp_path, monkeypatch, capfd):
    tasks = points(30)
    tasks[7] = Point(tasks[7].key, 4.0, fail="row")
    tasks[19] = Point(tasks[19].key, 4.0, fail="raise")
    expected = serial(tasks)
    # the client asks for 4 BLAS threads and the Dask configuration sets none: the engine
    # must still give its workers one
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "4")
    store = PartStore(tmp_path)
    with dask.config.set({"distributed.nanny.pre-spawn-environ": {}}):
        counts = run_dask(tasks, evaluate, store, workers=2)
    rows = store.rows()
    assert as_set(rows, drop=("blas",)) == as_set(expected, drop=("blas",))
    assert {r["blas"] for r in rows if "blas" in r} == {"1"}
    assert counts["total"] == 30 and counts["done_before"] == 0 and counts["computed"] == 30
    assert counts["failed"] == 2 and counts["workers"] == 2
    assert len(store.parts()) >= 8  # chunks: at least 4 per worker
    err = capfd.readouterr().err
    assert "30/30" in err and "failed=2" in err  # the progress bar, on stderr
    assert "Traceback" not in err


@pytest.mark.slow
def test_existing_cluster_gives_the_serial_rows(tmp_path):
    from distributed import Client

    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    # the scheduler and the workers unpickle this module's points and functions
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), str(ROOT / "tests")]))
    logs = [open(tmp_path / name, "w") for name in ("scheduler.log", "worker.log")]
    procs = [subprocess.Popen(["dask", "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], cwd=ROOT, env=env, stdout=logs[0], stderr=logs[0])]
    try:
        procs.append(subprocess.Popen(["dask", "worker", address, "--nworkers", "2", "--nthreads", "1",
                                       "--no-dashboard"], cwd=ROOT, env=env, stdout=logs[1], stderr=logs[1]))
        with Client(address, timeout=30, set_as_default=False) as c:
            c.wait_for_workers(2, timeout=60)
        tasks = points(20)
        store = PartStore(tmp_path / "parts")
        counts = run_dask(tasks, evaluate, store, scheduler=address, progress=False)
        assert as_set(store.rows(), drop=("blas",)) == as_set(serial(tasks), drop=("blas",))
        assert counts["computed"] == 20 and counts["workers"] == 2
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        for f in logs:
            f.close()


@pytest.mark.slow
@pytest.mark.parametrize("allowed_failures", [3, 0], ids=["dask-reschedules", "engine-retries"])
def test_worker_killed_mid_sweep_loses_and_duplicates_nothing(tmp_path, allowed_failures):
    """A worker is SIGKILLed while it evaluates the "trap" point (its chunk is lost); with
    allowed-failures 3 Dask reschedules the chunk, with 0 it gives up (KilledWorker) and the
    engine retries the chunk's points one by one."""
    from distributed import Client, LocalCluster

    log = tmp_path / "evaluations.log"
    log.touch()
    tasks = points(40, sleep=0.02, log=str(log))
    trap = tasks[20] = Point("trap", 5.0, sleep=1.5, log=str(log))
    with dask.config.set({"distributed.scheduler.allowed-failures": allowed_failures}):
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    try:
        with Client(cluster, set_as_default=False) as c:
            pids = set(c.run(os.getpid).values())
        killed = []

        def killer():  # kill the worker evaluating the trap, as soon as it has started
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                for line in log.read_text().splitlines():
                    key, pid = line.split()
                    if key == "trap" and int(pid) in pids:
                        os.kill(int(pid), signal.SIGKILL)
                        killed.append(int(pid))
                        return
                time.sleep(0.02)

        thread = threading.Thread(target=killer, daemon=True)
        thread.start()
        store = PartStore(tmp_path / "parts")
        counts = run_dask(tasks, evaluate, store, scheduler=cluster.scheduler_address, progress=False)
        thread.join(timeout=5)
    finally:
        cluster.close()
    assert killed, "the trap point was never evaluated"
    trap_runs = [line for line in log.read_text().splitlines() if line.startswith("trap ")]
    assert len(trap_runs) == 2  # lost with the killed worker, then evaluated again
    keys_once(store, tasks)
    assert as_set(store.rows(), drop=("blas",)) == as_set(serial([replace_log(t) for t in tasks]),
                                                          drop=("blas",))
    assert counts["computed"] == 40 and counts["failed"] == 0
    assert trap.key in store.done_keys()


@pytest.mark.slow
def test_a_point_that_kills_its_worker_is_the_only_failure(tmp_path):
    """One point kills every worker that evaluates it. Dask (allowed-failures 0) gives up on the
    chunk it is in and on any chunk queued behind it on the same worker; one worker, single-point
    chunks and two in flight a worker make that certain. Each suspect is retried alone: only the
    killer is recorded as failed, every other point equals the plain loop's, none is lost or
    stored twice."""
    from distributed import LocalCluster

    tasks = points(12)
    tasks[5] = Point("killer", 5.0, fail="kill", sleep=0.5)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None)
    try:
        store = PartStore(tmp_path / "parts")
        counts = run_dask(tasks, evaluate, store, scheduler=cluster.scheduler_address, chunk=1, progress=False)
    finally:
        cluster.close()
    keys_once(store, tasks)
    rows = store.rows()
    bad = [r for r in rows if r.get("error")]
    assert [r["point_key"] for r in bad] == ["killer"] and "died evaluating this point alone" in bad[0]["error"]
    assert as_set([r for r in rows if not r.get("error")], drop=("blas",)) == as_set(
        serial([t for t in tasks if t.fail != "kill"]), drop=("blas",))
    assert counts["computed"] == 12 and counts["failed"] == 1


def replace_log(t: Point) -> Point:
    """The same point without the evaluation log and the delay (the reference's rows)."""
    return Point(t.key, t.bar_length, t.fail)


def _interrupted_child(folder: str, n: int) -> int:
    """Run in a subprocess by the test below: a sweep of n points into folder; 130 on Ctrl-C."""
    tasks = points(n, sleep=0.05, log=str(Path(folder) / "evaluations.log"))
    try:
        run_dask(tasks, evaluate, PartStore(Path(folder) / "parts"), workers=2, progress=False)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        return 130
    return 0


@pytest.mark.slow
def test_interrupted_sweep_resumes_with_only_the_missing_points(tmp_path):
    n = 60
    parts = tmp_path / "parts"
    log = tmp_path / "evaluations.log"
    code = (f"import sys; sys.path[:0] = [{str(ROOT)!r}, {str(ROOT / 'tests')!r}]; "
            f"import test_sweep_dask as t; sys.exit(t._interrupted_child({str(tmp_path)!r}, {n}))")
    child = subprocess.Popen([sys.executable, "-c", code], cwd=ROOT, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while len(list(parts.glob("*.jsonl"))) < 3 and child.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=60)
    assert child.returncode == 130, err
    assert "interrupted" in out and "Traceback" not in err
    assert not list(parts.glob(".*.tmp"))  # nothing half-written
    store = PartStore(parts)
    before = store.done_keys()  # every part parses: the parts are complete
    assert 3 <= len(before) < n, f"{len(before)} points were written before the interrupt"
    log.write_text("")
    tasks = points(n, sleep=0.05, log=str(log))
    counts = run_dask(tasks, evaluate, store, workers=2, progress=False)
    evaluated = [line.split()[0] for line in log.read_text().splitlines()]
    assert sorted(evaluated) == sorted({t.key for t in tasks} - before)  # only the missing, once each
    assert counts["done_before"] == len(before) and counts["computed"] == n - len(before)
    keys_once(store, tasks)
