"""The Dask engine's guards (validation/sweep/dask_probe.py, validation/sweep/dask_engine.py).

What is not a Dask scheduler is refused within a bounded time, saying what answered; --workers is
bounded by the CPUs; a worker whose evaluation code differs from the client's computes nothing;
Ctrl-C ends a sweep within seconds at every stage; "a point failed" means one thing in both
engines. Fake servers listen on 127.0.0.1 at ports the OS picks; real clusters as in
tests/test_sweep_dask.py.

Time bounds are the guards' own (a refusal or an exit bounded by a deadline), not speed: each is
the deadline plus a margin for a loaded 2-core machine, far below the unbounded waits (minutes)
they replace.
"""

from __future__ import annotations

import http.server
import math
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

from test_sweep_dask import PartStore, Point, as_set, evaluate, free_port, points, serial
from validation.sweep import dask_engine, engine, outcome
from validation.sweep.cli import cli
from validation.sweep.dask_engine import CodeMismatch, check_workers, evaluate_chunk, max_workers, run_dask
from validation.sweep.dask_probe import HTTP_PROBE_S, probe_scheduler

ROOT = Path(__file__).resolve().parents[1]
PROBE_S = 1.0  # the probes' deadline in these tests [s]
MARGIN_S = 2.0  # scheduling on a loaded 2-core machine [s]


# ---------------------------------------------------------------------------------------------
# fake servers


@contextmanager
def fake_server(reply):
    """A TCP server on 127.0.0.1 (port chosen by the OS) that, on each connection, calls
    ``reply(conn)`` in a thread and then holds the connection open; yields 'tcp://127.0.0.1:P'."""
    listener = socket.create_server(("127.0.0.1", 0))
    conns, stop = [], threading.Event()

    def serve():
        listener.settimeout(0.1)
        while not stop.is_set():
            try:
                conn, _ = listener.accept()
            except TimeoutError:
                continue
            conns.append(conn)
            threading.Thread(target=reply, args=(conn,), daemon=True).start()

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{listener.getsockname()[1]}"
    finally:
        stop.set()
        thread.join(timeout=5)
        for c in conns:
            c.close()
        listener.close()


def silent(conn):
    pass


def garbage(conn):
    conn.sendall(b"\xde\xad\xbe\xef" * 64)


def closes(conn):
    conn.close()


def announces(nbytes: int, body: bytes = b""):
    def reply(conn):
        conn.sendall(struct.pack("Q", nbytes) + body)
    return reply


@contextmanager
def http_server():
    """The standard library's HTTP server (it answers 501 to HEAD: still HTTP)."""
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


def refused_within(address: str, seconds: float) -> str:
    """The probe's ValueError message; it must come within ``seconds``."""
    t0 = time.monotonic()
    with pytest.raises(ValueError) as err:
        probe_scheduler(address, timeout=PROBE_S)
    elapsed = time.monotonic() - t0
    assert elapsed < seconds, f"refused after {elapsed:.2f} s"
    return str(err.value)


# ---------------------------------------------------------------------------------------------
# fast: the probe against what is not a scheduler


def test_http_server_is_named():
    with http_server() as address:
        msg = refused_within(address, PROBE_S + HTTP_PROBE_S + MARGIN_S)
    assert msg.startswith(f"scheduler {address}: not a Dask scheduler: the peer sent HTTP")
    assert "8787" in msg and "8786" in msg


def test_silent_server_is_refused_at_the_deadline():
    with fake_server(silent) as address:
        msg = refused_within(address, PROBE_S + HTTP_PROBE_S + MARGIN_S)
    assert msg == (f"scheduler {address}: not a Dask scheduler: the peer accepted the connection but sent "
                   "nothing within 1 s (a Dask scheduler sends its handshake at once)")


def test_garbage_is_refused_without_reading_what_it_announces():
    # de ad be ef de ad be ef read as Dask reads a length (8 bytes, little-endian on this machine):
    # 0xefbeaddeefbeadde = 1.7e19 bytes, which Dask's own client tries to allocate
    with fake_server(garbage) as address:
        msg = refused_within(address, MARGIN_S)
    assert "not a Dask scheduler: the peer sent b'\\xde\\xad\\xbe\\xef" in msg
    assert f"(a message of {0xefbeaddeefbeadde} bytes announced)" in msg


@pytest.mark.parametrize("reply, words", [
    (announces(2**30), "not Dask's comm protocol (a message of 1073741824 bytes announced)"),  # > 64 KiB
    (announces(40, struct.pack("Q", 10**6) + bytes(32)), "a message of 1000000 frames in 40 bytes"),
    (announces(40, struct.pack("QQ", 1, 100) + bytes(24)), "its message's frames overrun it"),
    (announces(17, struct.pack("QQ", 1, 1) + b"\xc1"), "its message is not msgpack"),
    (announces(100, bytes(20)), "a message of 100 bytes announced, 20 received within 1 s"),
    (closes, "the peer closed the connection without a word"),
])
def test_malformed_peers_are_refused(reply, words):
    with fake_server(reply) as address:
        msg = refused_within(address, PROBE_S + MARGIN_S)
    assert msg.startswith(f"scheduler {address}: ") and words in msg, msg


def test_refused_connection_is_retried_until_the_deadline():
    port = free_port()
    t0 = time.monotonic()
    msg = refused_within(f"tcp://127.0.0.1:{port}", PROBE_S + MARGIN_S)
    assert time.monotonic() - t0 >= PROBE_S  # retried, as a Dask client does, for a scheduler starting
    assert msg == (f"scheduler tcp://127.0.0.1:{port}: connection refused for 1 s "
                   f"(nothing listens at 127.0.0.1 port {port})")


@pytest.mark.parametrize("address", ["127.0.0.1:8786", "http://127.0.0.1:8787", "tcp://127.0.0.1",
                                     "tcp://127.0.0.1:0", "tcp://127.0.0.1:70000", "tcp://a b:1", ""])
def test_malformed_addresses_are_refused_at_once(address):
    with pytest.raises(ValueError, match=r"^--scheduler = .*: must be a Dask scheduler address 'tcp://host:port'"):
        probe_scheduler(address, name="--scheduler")


def test_tls_without_dask_tls_configuration_says_what_to_set():
    import dask

    with dask.config.set({"distributed.comm.tls.ca-file": None, "distributed.comm.tls.client.cert": None,
                          "distributed.comm.tls.client.key": None}):
        msg = refused_within("tls://127.0.0.1:1", MARGIN_S)  # refused before connecting
    assert "a tls:// scheduler needs Dask's TLS configuration" in msg
    assert "DASK_DISTRIBUTED__COMM__TLS__CA_FILE" in msg and "tcp:// address" in msg


def test_cli_refuses_a_bad_scheduler_before_writing_anything(tmp_path, capsys):
    out = tmp_path / "out"
    with fake_server(garbage) as address:
        code = cli(["--param", "bar_length=5,6", "--models", "modal-1", "--speeds", "100:100:1",
                    "--out", str(out), "--scheduler", address])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith(f"error: --scheduler {address}: not a Dask scheduler")
    assert err.count("\n") == 1 and not out.exists()


# ---------------------------------------------------------------------------------------------
# fast: --workers


def cpus_allowed() -> int:
    """The CPUs of this process from /proc (an independent reading of the affinity mask)."""
    status = Path("/proc/self/status")
    if not status.exists():
        return os.cpu_count() or 1
    spec = next(line.split(":", 1)[1].strip() for line in status.read_text().splitlines()
                if line.startswith("Cpus_allowed_list"))
    n = 0
    for part in spec.split(","):
        lo, _, hi = part.partition("-")
        n += int(hi or lo) - int(lo) + 1
    return n


def test_workers_bounded_by_the_cpus():
    top = cpus_allowed()
    assert max_workers() == top
    assert check_workers(top) == top and check_workers(1) == 1 and check_workers(None) is None
    with pytest.raises(ValueError) as err:
        check_workers(top + 1, "--workers")
    assert str(err.value).startswith(f"--workers = {top + 1}: must be 1 to {top}, the CPUs this process may use")


def test_cli_refuses_too_many_workers_before_any_work(tmp_path, capsys, monkeypatch):
    def no_cluster(n):
        raise AssertionError(f"a cluster of {n} workers was started")

    monkeypatch.setattr(dask_engine, "local_cluster", no_cluster)
    out = tmp_path / "out"
    code = cli(["--param", "bar_length=5,6", "--models", "modal-1", "--speeds", "100:100:1", "--out", str(out),
                "--workers", "1000"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith(f"error: --workers = 1000: must be 1 to {cpus_allowed()}, the CPUs")
    assert err.count("\n") == 1 and not out.exists()


# ---------------------------------------------------------------------------------------------
# fast: one definition of a failed point; the worker's code check


@pytest.mark.parametrize("rows, failed", [
    ([{"error": None}], False), ([{"error": ""}], False), ([{"error": float("nan")}], False),
    ([{"error": np.float64("nan")}], False), ([{"f": 1.0}], False),
    ([{"error": "ValueError: x"}], True), ([{"error": None}, {"error": "RuntimeError: y"}], True),
])
def test_a_failed_point_is_one_with_a_non_null_error(rows, failed):
    assert engine.failed(rows) is failed
    assert dask_engine.failed is engine.failed is outcome.failed  # both engines count with one function


def nan_error(p: Point) -> list[dict]:
    """A point whose rows carry a NaN error (a null, as read back through pandas) unless p.fail."""
    return [{"point_key": p.key, "error": "synthetic" if p.fail else math.nan}]


def test_serial_engine_counts_only_real_errors(tmp_path):
    class Rows:
        def __init__(self):
            self.parts = []

        def done_keys(self):
            return set()

        def write_part(self, rows):
            self.parts.append(rows)

    tasks = [Point("a", 1.0), Point("b", 1.0, fail="row"), Point("c", 1.0)]
    counts = engine.run(tasks, nan_error, Rows(), progress=False)
    assert counts["failed"] == 1 and counts["computed"] == 3


def other_code() -> str:
    return "other"


def test_worker_of_other_code_refuses_before_evaluating():
    calls = []

    def spy(task):
        calls.append(task.key)
        return [{"point_key": task.key}]

    with pytest.raises(CodeMismatch) as err:
        evaluate_chunk(spy, points(2), "mine", other_code)
    assert calls == []
    assert "runs other evaluation code than the client" in str(err.value)
    assert "test_sweep_dask_guards.other_code() is 'other' there, 'mine' here" in str(err.value)
    assert [k for k, _, _ in evaluate_chunk(spy, points(2), "other", other_code)] == ["p000", "p001"]


def test_importing_the_engines_changes_no_environment():
    code = ("import os, sys; before = dict(os.environ); "
            "import validation.sweep.engine, validation.sweep.dask_engine, validation.sweep.dask_probe; "
            "sys.exit(0 if dict(os.environ) == before else 1)")
    env = {k: os.environ[k] for k in ("PATH", "HOME") if k in os.environ}  # not this process's (the
    # engines are imported here already)
    p = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env={**env, "PYTHONPATH": str(ROOT)})
    assert p.returncode == 0


# ---------------------------------------------------------------------------------------------
# slow: real schedulers, workers and dashboards


@pytest.mark.slow
def test_real_scheduler_worker_and_dashboard(tmp_path):
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, processes=False, protocol="tcp://", host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as cluster:
        ident = probe_scheduler(cluster.scheduler_address, timeout=PROBE_S)
        assert ident["type"] == "Scheduler" and ident["n_workers"] == 1
        worker = next(iter(cluster.scheduler.workers))
        msg = refused_within(worker, PROBE_S + MARGIN_S)
        assert msg == (f"scheduler {worker}: not a Dask scheduler: a Dask Worker of the scheduler "
                       f"{cluster.scheduler_address} answers there; give the scheduler's address")
        dashboard = "tcp://" + cluster.dashboard_link.split("//")[1].split("/")[0]
        msg = refused_within(dashboard, PROBE_S + HTTP_PROBE_S + MARGIN_S)
        assert "not a Dask scheduler: the peer sent HTTP" in msg
        # the sweep still runs on it, and counts a NaN error as no failure (one definition)
        tasks = [Point("a", 1.0), Point("b", 1.0, fail="row"), Point("c", 1.0)]
        counts = run_dask(tasks, nan_error, PartStore(tmp_path), scheduler=cluster.scheduler_address,
                          progress=False)
        assert counts["failed"] == 1 and counts["computed"] == 3


@pytest.mark.slow
def test_tls_scheduler_with_dask_tls_configuration(tmp_path):
    import dask
    from distributed import LocalCluster
    from distributed.security import Security

    sec = Security.temporary()
    config = {"distributed.comm.tls.ca-file": sec.tls_ca_file, "distributed.comm.tls.client.cert": sec.tls_client_cert,
              "distributed.comm.tls.client.key": sec.tls_client_key}
    free = {"dashboard_address": "127.0.0.1:0"}  # the schedulers' HTTP servers: two clusters, no port 8787 clash
    with LocalCluster(n_workers=1, processes=False, dashboard_address=None, security=sec, protocol="tls://",
                      host="127.0.0.1", scheduler_kwargs=free) as tls, \
            LocalCluster(n_workers=0, processes=False, protocol="tcp://", host="127.0.0.1",
                         dashboard_address=None, scheduler_kwargs=free) as plain:
        address = tls.scheduler_address
        assert address.startswith("tls://")
        msg = refused_within(address.replace("tls://", "tcp://"), PROBE_S + HTTP_PROBE_S + MARGIN_S)
        assert "and closed it on an HTTP request (a TLS server? then give its tls:// address)" in msg
        with dask.config.set(config):
            assert probe_scheduler(address, timeout=PROBE_S)["type"] == "Scheduler"
            msg = refused_within(plain.scheduler_address.replace("tcp://", "tls://"), PROBE_S + MARGIN_S)
            assert "the TLS handshake failed" in msg
            tasks = points(4)
            store = PartStore(tmp_path)
            counts = run_dask(tasks, evaluate, store, scheduler=address, progress=False)
        assert counts["computed"] == 4
        assert as_set(store.rows(), drop=("blas",)) == as_set(serial(tasks), drop=("blas",))


# ---------------------------------------------------------------------------------------------
# slow: a worker from another checkout


def project_copy(folder: Path, differs: bool) -> Path:
    """A copy of this project's files (as git lists them, with the working tree's contents); with
    ``differs`` its sweep point computes the body's bending frequency 1 % high."""
    files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split()
    for name in files:
        if (ROOT / name).is_file():
            (folder / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, folder / name)
    if differs:
        point = folder / "validation" / "sweep" / "point.py"
        text = point.read_text()
        assert "def evaluate(" in text
        point.write_text(text + "\n\n_evaluate = evaluate\n\n\n"
                         "def evaluate(task):  # a checkout with other point code\n"
                         "    rows = _evaluate(task)\n    for r in rows:\n"
                         "        if r.get('body_bending_hz') is not None:\n"
                         "            r['body_bending_hz'] *= 1.01\n    return rows\n")
    return folder


class Cluster:
    """`dask scheduler` and `dask worker`s on 127.0.0.1, each started from a given project folder."""

    def __init__(self, tmp: Path):
        self.tmp, self.procs, self.logs = tmp, {}, []
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"

    def start(self, name: str, project: Path, *args: str):
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(project), str(project / "tests")]))
        log = open(self.tmp / f"{name}.log", "w")
        self.logs.append(log)
        self.procs[name] = subprocess.Popen(["dask", *args], cwd=project, env=env, stdout=log, stderr=log)

    def scheduler(self, project: Path):
        self.start("scheduler", project, "scheduler", "--host", "127.0.0.1", "--port", str(self.port),
                   "--no-dashboard")

    def worker(self, name: str, project: Path) -> str:
        port = free_port()
        self.start(name, project, "worker", self.address, "--nthreads", "1", "--no-dashboard", "--no-nanny",
                   "--host", "127.0.0.1", "--worker-port", str(port))
        return f"tcp://127.0.0.1:{port}"

    def wait_for(self, workers: set[str], timeout: float = 90):
        from distributed import Client

        with Client(self.address, timeout=60, set_as_default=False) as c:
            deadline = time.monotonic() + timeout
            while set(c.scheduler_info()["workers"]) != workers:
                assert time.monotonic() < deadline, f"workers {c.scheduler_info()['workers'].keys()}, not {workers}"
                time.sleep(0.2)

    def stop(self, name: str):
        p = self.procs.pop(name)
        p.terminate()
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()

    def close(self):
        for name in list(reversed(self.procs)):
            self.stop(name)
        for f in self.logs:
            f.close()


@pytest.mark.slow
def test_cli_refuses_a_worker_of_another_checkout(tmp_path):
    other = project_copy(tmp_path / "other", differs=True)
    cluster = Cluster(tmp_path)
    try:
        cluster.scheduler(ROOT)
        bad = cluster.worker("bad", other)
        cluster.wait_for({bad})
        out = tmp_path / "out"
        p = subprocess.run([sys.executable, "-m", "validation.sweep", "--param", "bar_length=5,6", "--models",
                            "modal-1", "--speeds", "100:100:1", "--out", str(out), "--scheduler", cluster.address,
                            "--quiet"], cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True,
                           text=True, timeout=300)
    finally:
        cluster.close()
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith(f"error: worker {bad} runs other evaluation code than the client: "
                               "validation.sweep.spec.code_version() is ")
    assert "the sweep is refused, and nothing of that chunk" in p.stderr and p.stderr.count("\n") == 1
    assert not list((out / "parts").glob("*"))  # no point computed with the other code


@pytest.mark.slow
def test_a_worker_of_another_checkout_joining_later_computes_nothing(tmp_path):
    same = project_copy(tmp_path / "same", differs=False)  # a copy of the same code is accepted
    other = project_copy(tmp_path / "other", differs=True)
    cluster = Cluster(tmp_path)
    store = PartStore(tmp_path / "parts")
    tasks = points(200, sleep=0.2)
    try:
        cluster.scheduler(ROOT)
        good = cluster.worker("good", same)
        cluster.wait_for({good})
        swapped = []

        def swap():  # after two parts, a worker of other code joins and the good one leaves
            deadline = time.monotonic() + 120
            while len(store.parts()) < 2 and time.monotonic() < deadline:
                time.sleep(0.05)
            swapped.append(cluster.worker("bad", other))
            cluster.wait_for({good, swapped[0]})
            cluster.stop("good")

        thread = threading.Thread(target=swap, daemon=True)
        thread.start()
        with pytest.raises(ValueError) as err:
            run_dask(tasks, evaluate, store, scheduler=cluster.address, progress=False)
        thread.join(timeout=60)
    finally:
        cluster.close()
    assert str(err.value).startswith(f"worker {swapped[0]} runs other evaluation code than the client")
    rows = store.rows()
    assert 2 <= len(rows) < len(tasks)
    written = {r["point_key"] for r in rows}
    expected = serial([Point(t.key, t.bar_length) for t in tasks if t.key in written])
    assert as_set(rows, drop=("blas",)) == as_set(expected, drop=("blas",))  # all from the good worker


def busy(seconds: float) -> float:
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        pass
    return seconds


def test_a_local_cluster_beside_another_says_nothing():
    """With port 8787 taken (another cluster's dashboard, a second sweep), opening the local cluster
    printed Dask's "Port 8787 is already in use ... Hosting the HTTP server on port N instead"."""
    import socket
    import warnings

    held = socket.socket()
    try:
        held.bind(("127.0.0.1", 8787))
        held.listen()
    except OSError:
        pass  # already held by something else: the case the test is about
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            cluster = dask_engine.local_cluster(1)
        dask_engine.close_cluster(None, cluster, interrupted=False)
    finally:
        held.close()


@pytest.mark.slow
def test_interrupted_close_kills_the_local_workers_at_once():
    """After Ctrl-C the local cluster is closed within INTERRUPT_CLOSE_S, its worker processes
    gone, even while one is busy with a long point (Dask's own close waits 4 s for it)."""
    import psutil
    from distributed import Client

    cluster = dask_engine.local_cluster(1)
    client = Client(cluster, set_as_default=False)
    pid = next(iter(client.run(os.getpid).values()))
    future = client.submit(busy, 30.0, pure=False)
    while not client.processing() or not any(client.processing().values()):
        time.sleep(0.05)
    t0 = time.monotonic()
    dask_engine.close_cluster(client, cluster, interrupted=True)
    elapsed = time.monotonic() - t0
    del future
    assert elapsed < dask_engine.INTERRUPT_CLOSE_S + MARGIN_S
    assert cluster.status.name == "closed"
    assert not psutil.pid_exists(pid) or psutil.Process(pid).status() == psutil.STATUS_ZOMBIE


# ---------------------------------------------------------------------------------------------
# slow: Ctrl-C at each stage


def _stage_child(stage: str, folder: str, scheduler: str) -> int:
    """Run in a subprocess by the test below: a sweep that prints "STAGE <stage>" on reaching it
    (opening a local cluster, probing or waiting for a scheduler's workers, computing: once a
    part is written, closing: after a finished sweep); 130 on Ctrl-C."""
    import distributed

    def mark(name, f, after=False):
        def wrapped(*a, **k):
            if name == stage and not after:
                print(f"STAGE {stage}", flush=True)
            out = f(*a, **k)
            if name == stage and after:
                print(f"STAGE {stage}", flush=True)
            return out
        return wrapped

    dask_engine.local_cluster = mark("opening", dask_engine.local_cluster)
    dask_engine.probe_scheduler = mark("probing", dask_engine.probe_scheduler)
    dask_engine.close_cluster = mark("closing", dask_engine.close_cluster)
    distributed.Client.wait_for_workers = mark("waiting", distributed.Client.wait_for_workers)
    PartStore.write = mark("computing", PartStore.write, after=True)  # (this store is not Ctrl-C safe)
    tasks = points(4) if stage == "closing" else points(200, sleep=0.05)
    try:
        run_dask(tasks, evaluate, PartStore(Path(folder) / "parts"), progress=False,
                 **({"scheduler": scheduler} if scheduler else {"workers": 2}))
    except KeyboardInterrupt:
        return 130
    return 0


EXIT_S = 5.0  # INTERRUPT_CLOSE_S (1 s), the interpreter's exit (< 1 s measured) and the margin [s]


@pytest.mark.slow
@pytest.mark.parametrize("stage, delay", [("probing", 0.5), ("waiting", 0.5), ("opening", 1.0),
                                          ("computing", 0.0), ("closing", 0.0)])
def test_ctrl_c_ends_the_sweep_within_seconds_at_every_stage(tmp_path, stage, delay):
    """SIGINT to the whole process group, as a terminal's Ctrl-C: exit 130 within EXIT_S, no
    traceback (the local workers do not see it), the parts written complete."""
    from distributed import LocalCluster

    with fake_server(silent) as quiet, LocalCluster(n_workers=0, processes=False, protocol="tcp://", host="127.0.0.1",
                                                    dashboard_address=None) as empty:
        scheduler = {"probing": quiet, "waiting": empty.scheduler_address}.get(stage, "")
        code = (f"import sys; sys.path[:0] = [{str(ROOT)!r}, {str(ROOT / 'tests')!r}]; "
                "import test_sweep_dask_guards as t; "
                f"sys.exit(t._stage_child({stage!r}, {str(tmp_path)!r}, {scheduler!r}))")
        child = subprocess.Popen([sys.executable, "-c", code], cwd=ROOT, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True, start_new_session=True,
                                 env=dict(os.environ, PYTHONPATH=str(ROOT)))
        try:
            line = child.stdout.readline()
            assert line == f"STAGE {stage}\n", child.stderr.read()
            time.sleep(delay)
            t0 = time.monotonic()
            os.killpg(child.pid, signal.SIGINT)
            out, err = child.communicate(timeout=60)
            elapsed = time.monotonic() - t0
        finally:
            if child.poll() is None:
                os.killpg(child.pid, signal.SIGKILL)
                child.wait()
    assert child.returncode == 130, err
    assert elapsed < EXIT_S, f"exit {elapsed:.2f} s after Ctrl-C"
    assert "Traceback" not in err, err
    parts = tmp_path / "parts"
    assert not list(parts.glob(".*.tmp"))
    for rows in PartStore(parts).parts().values():  # every part parses: complete
        assert rows and all("point_key" in r for r in rows)
    if stage == "closing":
        assert len(PartStore(parts).rows()) == 4
