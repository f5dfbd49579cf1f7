"""A sweep rerun: --retry-failed computes the failed points again (and only them), leaving one set
of rows per point; without it they are kept, and said. The default engine of a small sweep:
computed in the process, the choice made from a measured point."""

from __future__ import annotations

import math

import models
import pandas as pd
import pyarrow.parquet as pq

from validation.sweep import cli, engine, load
from validation.sweep.store import Store

ARGS = ["--param", "bar_length=5.28,6.08,6.88", "--models", "modal-1,full", "--speeds", "100:200:100", "--quiet",
        "--chunk", "2"]


REAL = models.build_linear


def _flaky(monkeypatch, broken: bool):
    real = REAL

    def build(vehicle, *a, **k):
        if broken and math.isclose(vehicle.bars.l, 6.08):
            raise RuntimeError("singular matrix (test)")
        return real(vehicle, *a, **k)

    monkeypatch.setattr(models, "build_linear", build)


def _raw_rows(out) -> pd.DataFrame:
    """Every row of every part file, duplicates included."""
    return pd.concat([pq.read_table(f).to_pandas() for f in sorted((out / "parts").glob("*.parquet"))])


def test_retry_failed_computes_the_failed_points_again(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    _flaky(monkeypatch, broken=True)
    assert cli.cli(ARGS + ["--out", str(out), "--serial"]) == 0
    assert load(out).groupby("point_key")["error"].apply(lambda e: e.notna().any()).sum() == 1
    capsys.readouterr()
    _flaky(monkeypatch, broken=False)  # the cause is gone
    assert cli.cli(ARGS + ["--out", str(out), "--serial"]) == 0  # a plain rerun keeps the failure
    io = capsys.readouterr()
    assert "0 computed, 3 done before, 1 failed" in io.out and "--retry-failed computes them again" in io.err
    assert cli.cli(ARGS + ["--out", str(out), "--serial", "--retry-failed"]) == 0
    io = capsys.readouterr()
    assert "1 computed, 2 done before, 0 failed" in io.out, io.out
    assert "1 point that failed before computed again" in io.err
    df = load(out)
    assert df["error"].isna().all() and len(df) == 3 * 2 * 2
    raw = _raw_rows(out)  # the failed rows are gone from the parts, not only hidden
    assert len(raw) == 3 * 2 * 2 and raw["error"].isna().all()
    assert raw.groupby(["point_key", "model", "speed_kmh"]).size().max() == 1
    fixed = df[df.bar_length == 6.08]
    assert fixed["body_bending_hz"].notna().all()
    assert cli.cli(ARGS + ["--out", str(out), "--serial", "--retry-failed"]) == 0  # nothing left to retry
    assert "0 computed, 3 done before, 0 failed" in capsys.readouterr().out


def test_a_point_written_twice_keeps_its_computed_rows(tmp_path):
    """Between a retried point's new part and the rewrite of its old one (an interrupted rerun),
    the folder holds both: the computed rows are the point's, the failed ones not."""
    store = Store(tmp_path, {"parameters": ["K"]})
    base = {"K": 5.0, "point_key": "p", "model": "full", "speed_kmh": 100.0}
    store.write_part([dict(base, error="RuntimeError: x")])
    other = Store(tmp_path / "b", {"parameters": ["K"]})
    other.parts = store.parts  # a second part with the same point, computed
    other.write_part([dict(base, body_bending_hz=10.0, error=None), dict(base, point_key="q", body_bending_hz=9.0)])
    df = load_parts_of(tmp_path)
    assert sorted(df["point_key"]) == ["p", "q"] and df["error"].isna().all()
    assert store.failed_keys() == {"p"}
    assert Store(tmp_path, {"parameters": ["K"]}, retry_failed=True).done_keys() == {"q"}


def load_parts_of(out):
    from validation.sweep.store import load_parts

    return load_parts(out)


def _store(tmp_path, tasks):
    return Store.open(tmp_path / "out", {"parameters": ["bar_length"], "spec": {}, "models": list(tasks[0].models)})


def _tasks(n, models=("modal-1",)):
    from validation.sweep.point import make_tasks
    from validation.sweep.spec import default_vehicle_text

    return make_tasks([{"bar_length": 5.0 + 0.1 * i} for i in range(n)], default_vehicle_text(), "ore-b176-low",
                      models, (100.0,))


def _args(**kw):
    return cli._parser().parse_args(["--param", "bar_length=5", "--out", "x"] + [
        x for k, v in kw.items() for x in ([f"--{k}"] if v is True else [f"--{k}", str(v)])])


def test_a_small_sweep_is_computed_in_the_process(tmp_path, monkeypatch):
    """Without an engine option: two points computed here, then the rest here too when the second
    point's time × the points left is within SERIAL_WORK_S, else on a LocalCluster of every CPU;
    --serial, --workers, --scheduler as asked; full-time (seconds a point) on the cluster."""
    monkeypatch.setattr(cli, "max_workers", lambda: 2)
    tasks = _tasks(6)
    store = _store(tmp_path, tasks)
    workers, scheduler, probes = cli.choose_engine(_args(), tasks, store)
    assert (workers, scheduler) == (None, None) and [p["computed"] for p in probes] == [1, 1]
    assert len(store.done_keys()) == 2
    monkeypatch.setattr(cli, "SERIAL_WORK_S", 0.0)  # any work beyond it: the cluster
    workers, _, probes = cli.choose_engine(_args(), tasks, store)
    assert workers == 2 and len(probes) == 2 and len(store.done_keys()) == 4
    assert cli.choose_engine(_args(serial=True), tasks, store) == (None, None, None)
    assert cli.choose_engine(_args(workers=1), tasks, store) == (1, None, None)
    assert cli.choose_engine(_args(), _tasks(3, ("modal-1", "full-time")), store) == (2, None, None)
    monkeypatch.setattr(cli, "max_workers", lambda: 1)
    assert cli.choose_engine(_args(), tasks, store) == (None, None, None)


def test_the_counts_include_the_points_computed_first(tmp_path, capsys, monkeypatch):
    calls = []
    real = engine.run
    monkeypatch.setattr(engine, "run", lambda tasks, *a, **k: calls.append(len(tasks)) or real(tasks, *a, **k))
    assert cli.cli(["--param", "bar_length=5,5.5,6,6.5,7", "--models", "modal-1", "--speeds", "100", "--quiet",
                    "--out", str(tmp_path / "o")]) == 0
    assert calls == [1, 1, 5]  # two probes, then the sweep (which finds them done)
    assert "5 computed, 0 done before, 0 failed" in capsys.readouterr().out
