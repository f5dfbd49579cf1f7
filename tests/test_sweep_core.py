"""The sweep's core: spec parsing and refusals, point keys, the table against the library's own
values computed independently, failed points, resume, the table on disk, another sweep's --out."""

import math

import numpy as np
import pandas as pd
import pytest

import models
import reduced
from carriage.modes import undamped_modes
from carriage.pairing import pair_modes
from carriage.parameters import paper_vehicle
from carriage.ride import spectral_ride
from sweep_refusal import refused as _refused
from validation.sweep import cli, engine, load
from validation.sweep.point import COLUMNS, check_models, evaluate, make_tasks
from validation.sweep.spec import Spec, build_vehicle, default_vehicle_text, load_points_csv, load_spec, parse_param, point_key
from validation.sweep.store import Store

PAPER_LENGTHS = (5.28, 6.08, 6.88, 7.68, 8.48)  # docs/model.md §7.2, typed here




# --- spec ---------------------------------------------------------------------------------------
def test_param_syntax():
    p = parse_param("bar_length=3:9:2")  # a step, STOP on the grid
    assert np.allclose(p.grid(), [3, 5, 7, 9])
    q = parse_param("kz=1e7:1e9:10:log")  # a ratio step
    assert np.allclose(q.grid(), [1e7, 1e8, 1e9], rtol=1e-12)
    k = parse_param("K=0.5,1,2,5,inf")
    assert k.values == (0.5, 1.0, 2.0, 5.0, math.inf)
    s = Spec((p, k))
    pts = s.points()
    assert len(pts) == 20 and pts[0] == {"bar_length": 3.0, "K": 0.5} and pts[-1] == {"bar_length": 9.0, "K": math.inf}


def test_quasi_random_in_range_and_log_uniform():
    s = Spec((parse_param("kz=1e6:1e10:log"), parse_param("bar_length=4:8")), sample="sobol", n=256, seed=3)
    pts = s.points()
    kz = np.array([p["kz"] for p in pts])
    bl = np.array([p["bar_length"] for p in pts])
    assert len(pts) == 256 and kz.min() >= 1e6 and kz.max() <= 1e10 and bl.min() >= 4 and bl.max() <= 8
    # log-uniform: the median of log10 kz at the range's log-centre 8 (uniform would put it near 9.7);
    # a Sobol sample of 256 is balanced to ~1/256 per dimension, so 0.05 decades is loose
    assert abs(np.median(np.log10(kz)) - 8.0) < 0.05
    assert Spec(s.params, sample="sobol", n=256, seed=3).points() == pts  # the seed fixes it
    assert Spec(s.params, sample="sobol", n=256, seed=4).points() != pts


def test_spec_file(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('sample = "lhs"\nn = 5\nseed = 1\n[parameters]\nbar_length = {lo = 4.0, hi = 8.0}\n'
                 'K = [0.5, "inf"]\n"body.bending_stiffness" = "2e9:4e9"\n')
    s = load_spec(f)
    assert s.sample == "lhs" and s.n == 5 and [p.name for p in s.params] == ["bar_length", "K", "body.bending_stiffness"]
    assert all(p["K"] in (0.5, math.inf) for p in s.points())


@pytest.mark.parametrize("param, words", [
    ("bar_lenght=3:9:3", ["'bar_lenght'", "did you mean 'bar_length'"]),
    ("secondary.vertical_stifness_per_bogie=1e6,2e6", ["did you mean 'secondary.vertical_stiffness_per_bogie'"]),
    ("bar_length=9:3:3", ["bar_length", "9:3", "reversed"]),
    ("bar_length=3:3:3", ["bar_length", "3:3", "empty"]),
    ("bar_length=3:9:4", ["--param bar_length = '3:9:4'", "STOP = 9 is not START + k·4", "for 4 values use 3:9:2"]),
    ("bar_length=3:9:0", ["bar_length", "STEP = 0", "(0, ∞)"]),
    ("kz=1e7:1e10:1:log", ["kz", "RATIO = 1", "(1, ∞)"]),
    ("bar_length=3:9", ["bar_length", "a grid needs a step, 3:9:STEP"]),
    ("kz=0:1e9:3:log", ["kz", "log range needs LO > 0"]),
    ("bar_length=3,inf", ["bar_length", "value 'inf' is not allowed", "finite (only K and fastening.longitudinal_ratio"]),
])
def test_bad_param_refused(capsys, tmp_path, param, words):
    out = tmp_path / "out"
    _refused(capsys, ["--param", param, "--out", str(out), "--quiet"], *words)
    assert not out.exists()  # before any work


def test_bad_sample_count_refused(capsys, tmp_path):
    _refused(capsys, ["--param", "bar_length=3:9", "--sample", "sobol", "--n", "0", "--out", str(tmp_path / "o")],
             "--n = 0", ">= 1")


@pytest.mark.parametrize("param, words", [
    ("bar_length=5.28,30", ["point 2", "bar_length = 30", "shorter than the body"]),
    ("body.bending_stiffness=3e9,-1", ["point 2", "bending_stiffness = -1", "(0, ∞)"]),
    ("K=5,0", ["point 2", "K = 0", "(0, ∞]"]),
    ("bar_diameter=0.17,-0.1", ["point 2", "bar_diameter = -0.1", "bar diameter d"]),
])
def test_vehicle_out_of_range_refused_naming_point(capsys, tmp_path, param, words):
    out = tmp_path / "out"
    _refused(capsys, ["--param", param, "--models", "modal-1", "--out", str(out)], *words)
    assert not out.exists()


def test_points_csv(capsys, tmp_path):
    f = tmp_path / "p.csv"
    f.write_text("bar_length,K\n5.28,5\n6.88,inf\n")
    assert load_points_csv(f).points() == [{"bar_length": 5.28, "K": 5.0}, {"bar_length": 6.88, "K": math.inf}]
    f.write_text("bar_length,colour\n5.28,5\n")
    _refused(capsys, ["--points", str(f), "--out", str(tmp_path / "o")], "column", "'colour'", "not a sweep parameter")


def test_models_refused(capsys, tmp_path):
    _refused(capsys, ["--param", "K=5", "--models", "modal-1,modal-0", "--out", str(tmp_path / "o")], "'modal-0'")
    with pytest.raises(ValueError, match="twice"):
        check_models("full,full")


# --- keys ---------------------------------------------------------------------------------------
def test_point_keys_stable_and_sensitive():
    text = default_vehicle_text()
    base = dict(params={"bar_length": 5.28, "K": 5.0}, vehicle_text=text, track="ore-b176-low",
                models=("modal-1", "full"), speeds=(100.0, 200.0), version="v1")
    k = point_key(**base)
    assert len(k) == 16 and int(k, 16) >= 0
    assert point_key(**base) == k
    assert point_key(**{**base, "params": {"K": 5.0, "bar_length": 5.28}}) == k  # order does not matter
    assert point_key(**{**base, "params": {"bar_length": 5.28, "K": 5}}) == k  # 5 and 5.0 are one value
    changed = [
        {"params": {"bar_length": 5.2800001, "K": 5.0}},
        {"params": {"bar_length": 5.28, "K": math.inf}},
        {"vehicle_text": text + "\n# edited\n"},
        {"track": "ore-b176-high"},
        {"models": ("modal-1",)},
        {"speeds": (100.0, 250.0)},
        {"version": "v2"},
        {"grid": "fast"},
    ]
    keys = {point_key(**{**base, **c}) for c in changed}
    assert k not in keys and len(keys) == len(changed)


def test_code_version_covers_what_computes_a_point(tmp_path):
    """An edit of the models or of the point's evaluation changes every key; an edit of the report
    does not (a resumed sweep never mixes rows of two versions of the code that computed them)."""
    import shutil
    from pathlib import Path

    from validation.sweep.spec import MODEL_SOURCES, code_version, source_hash

    root = Path(__file__).resolve().parents[1]
    for pkg in ("carriage", "reduced", "models", "validation"):
        shutil.copytree(root / pkg, tmp_path / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    assert source_hash(tmp_path) == code_version()
    for edited in ("validation/sweep/point.py", "validation/timedomain.py", "models/builder.py",
                   "carriage/ride.py", "validation/sweep/report.py"):
        f = tmp_path / edited
        before = f.read_bytes()
        f.write_bytes(before + b"\n# edited\n")
        changed = source_hash(tmp_path) != code_version()
        f.write_bytes(before)
        assert changed == (edited != "validation/sweep/report.py"), edited
    assert "validation/sweep/point.py" in MODEL_SOURCES


# --- values against the library, computed independently ----------------------------------------
def _direct(l):
    """The paper's design point built through carriage.parameters (not the vehicle file), its models,
    modes and ride values by direct calls: body bending 1 is the full model's mode of that label
    and, in the reduced model, its MAC partner (carriage.pairing, MAC ≥ 0.8 below 30 Hz)."""
    v = paper_vehicle(kz=1e9, K=5.0).like_for_like().with_bar_length(l)
    ms = {"modal-1": reduced.build(v, 1, 1), "full": models.build_linear(v)}
    md = {k: undamped_modes(m, below_hz=1000.0) for k, m in ms.items()}
    j = md["full"].find("carriage body bending 1")
    pair = next(p for p in pair_modes(ms["modal-1"], md["modal-1"], ms["full"], md["full"], below_hz=30.0,
                                      min_mac=0.8) if p.j == j)
    out = {}
    for name, m in ms.items():
        body = md["full"].frequency_hz[j] if name == "full" else pair.freq_a
        r = spectral_ride(m, "body-centre", [100.0, 200.0], track="ore-b176-low")
        out[name] = (body, r.rms_acceleration[:, 0], r.comfort_index[:, 0])
    return out


def test_paper_design_points_equal_library(tmp_path):
    pts = [{"bar_length": l, "kz": 1e9, "K": 5.0} for l in PAPER_LENGTHS]
    tasks = make_tasks(pts, default_vehicle_text(), "ore-b176-low", ("modal-1", "full"), (100.0, 200.0))
    rows = [r for t in tasks for r in evaluate(t)]
    df = pd.DataFrame(rows)
    assert len(df) == 5 * 2 * 2 and df["error"].isna().all()
    for l in PAPER_LENGTHS:
        d = _direct(l)
        for name in ("modal-1", "full"):
            sel = df[(df.bar_length == l) & (df.model == name)].sort_values("speed_kmh")
            body, rms, comfort = d[name]
            # the same computations on equal vehicles: equal to round-off
            assert np.allclose(sel.body_bending_hz, body, rtol=1e-12, atol=0)
            assert np.allclose(sel.rms_acceleration, rms, rtol=1e-10, atol=0)
            assert np.allclose(sel.comfort_index, comfort, rtol=1e-10, atol=0)
            assert np.allclose(sel.bar_mass_kg, 2 * 178.18 * l, rtol=1e-12)  # two bars, Table 2's ρ
        m1 = df[(df.bar_length == l) & (df.model == "modal-1")].sort_values("speed_kmh")
        assert np.allclose(m1.body_bending_rel_error, d["modal-1"][0] / d["full"][0] - 1, rtol=1e-9)
        assert np.allclose(m1.comfort_rel_error, d["modal-1"][2] / d["full"][2] - 1, rtol=1e-9)
        assert df[(df.bar_length == l) & (df.model == "full")].body_bending_rel_error.isna().all()
    # the paper's vehicle at 5.28 m: like-for-like full model body bending 1 near 10 Hz (models/__init__)
    assert 9.5 < df[(df.bar_length == 5.28) & (df.model == "full")].body_bending_hz.iloc[0] < 10.5


def test_frf_norm_error_by_an_independent_route():
    """frf_norm_rel_error against per-speed, per-frequency direct solves (not the sweep's modal
    superposition with vectorised axle phases), with the norm written out here: the harness's FRF
    measure, body-centre displacement on 2951 points over 0.5–30 Hz (docs/model.md §7.5). The two
    routes' FRFs differ by round-off: 3e-12–2e-11 in norm for the reduced models, 8e-9–1.1e-8 for
    the full model (its 278 state-space eigenvectors), so the errors can differ by ~1.1e-8 (measured
    1.1e-8); the tolerance 5e-8 is far below what an acceleration FRF, another point, band or
    reference, or a missing axle phase changes (1e-4 and more)."""
    from carriage.frf import track_frf

    speeds = (0.0, 100.0, 250.0)
    l = 6.88
    task = make_tasks([{"bar_length": l, "kz": 1e9, "K": 5.0}], default_vehicle_text(), "ore-b176-low",
                      ("modal-1", "enriched", "full"), speeds)[0]
    df = pd.DataFrame(evaluate(task))
    v = paper_vehicle(kz=1e9, K=5.0).like_for_like().with_bar_length(l)
    built = {"modal-1": reduced.build(v, 1, 1), "enriched": reduced.build(v, basis="enriched"),
             "full": models.build_linear(v)}
    f = np.linspace(0.5, 30.0, 2951)
    for speed in speeds[1:]:
        h = {k: track_frf(m, f, "body-centre", speed_kmh=speed, method="direct")["body-centre"]
             for k, m in built.items()}
        for name in ("modal-1", "enriched"):
            expected = math.sqrt(np.sum(np.abs(h[name] - h["full"]) ** 2) / np.sum(np.abs(h["full"]) ** 2))
            got = df[(df.model == name) & (df.speed_kmh == speed)].frf_norm_rel_error.item()
            assert abs(got - expected) < 5e-8, (name, speed, got, expected)
    assert df[df.model == "full"].frf_norm_rel_error.isna().all()
    assert df[df.speed_kmh == 0.0].frf_norm_rel_error.isna().all()  # no track FRF at rest
    # what the numbers say: the one-mode model misses the bars' coupling; the enriched basis does not
    e = df[df.speed_kmh == 250.0].set_index("model").frf_norm_rel_error
    assert e["enriched"] < 0.02 < e["modal-1"]


def test_one_state_space_decomposition_per_model_and_point(monkeypatch):
    """A point's modes, FRF and ride values of a model share one eigen-decomposition of its state
    matrix (LinearModel.eig): counted over every eig / eigvals of scipy and numpy."""
    import scipy.linalg

    calls = []

    def counting(name, real):
        def wrapper(a, *args, **kw):
            calls.append((name, np.shape(a)))
            return real(a, *args, **kw)
        return wrapper

    for mod, name in ((scipy.linalg, "eig"), (scipy.linalg, "eigvals"), (np.linalg, "eig"), (np.linalg, "eigvals")):
        monkeypatch.setattr(mod, name, counting(f"{mod.__name__}.{name}", getattr(mod, name)))
    task = make_tasks([{"bar_length": 6.88, "kz": 1e9, "K": 5.0}], default_vehicle_text(), "ore-b176-low",
                      ("full",), (100.0, 200.0))[0]
    rows = evaluate(task)
    assert all(r["error"] is None for r in rows)
    n = models.build_linear(build_vehicle(default_vehicle_text(), task.params)).n
    assert calls == [("scipy.linalg.eig", (2 * n, 2 * n))], calls


def test_fast_grid_rows_within_its_stated_accuracy(tmp_path, capsys):
    """--grid fast: the rows of the same points within 1e-5 of the default grid's (GRIDS' stated
    accuracy; measured 1.9e-6 here), bending frequencies identical, other keys; a bad name and a
    folder of the other grid refused."""
    pts = [{"bar_length": l, "kz": 1e9, "K": 5.0} for l in (5.28, 8.48)]
    args = (pts, default_vehicle_text(), "ore-b176-low", ("modal-1", "full"), (100.0, 250.0))
    default = pd.DataFrame([r for t in make_tasks(*args) for r in evaluate(t)])
    fast_tasks = make_tasks(*args, grid="fast")
    fast = pd.DataFrame([r for t in fast_tasks for r in evaluate(t)])
    assert not set(default.point_key) & set(fast.point_key)
    assert np.array_equal(default.body_bending_hz, fast.body_bending_hz)
    for col in ("comfort_index", "rms_acceleration"):
        np.testing.assert_allclose(fast[col], default[col], rtol=1e-5, atol=0)
        assert not np.array_equal(fast[col], default[col])  # another grid indeed
    with pytest.raises(ValueError, match="--grid = 'coarse' must be one of default, fast"):
        make_tasks(*args, grid="coarse")
    out = tmp_path / "out"
    assert cli.cli(_args(out)) == 0
    _refused(capsys, _args(out, "--grid", "fast"), "another sweep", "grid")


def test_file_key_parameter_applies():
    text = default_vehicle_text()
    v = build_vehicle(text, {"body.bending_stiffness": 2 * 3.158e9, "secondary.vertical_stiffness_per_bogie": 2.4e6})
    assert v.carriage.EcIc == 2 * 3.158e9 and v.carriage.kzc == 1.2e6  # per bogie -> per spring (÷ 2)
    d = build_vehicle(text, {"bar_diameter": 0.34})
    assert math.isclose(d.bars.rho, 4 * 178.18, rel_tol=1e-12)  # mass ∝ d²


# --- failures, resume, disk ---------------------------------------------------------------------
def _args(out, *extra):
    return ["--param", "bar_length=5.28,6.08,6.88", "--models", "modal-1", "--speeds", "100", "--out", str(out),
            "--quiet", "--chunk", "1", "--serial", *extra]


@pytest.mark.parametrize("exc", [np.linalg.LinAlgError, RuntimeError])  # (LinAlgError is a ValueError)
def test_failed_point_is_rows_with_error(tmp_path, monkeypatch, exc):
    real = models.build_linear

    def flaky(vehicle, *a, **k):
        if math.isclose(vehicle.bars.l, 6.08):
            raise exc("singular matrix (test)")
        return real(vehicle, *a, **k)

    monkeypatch.setattr(models, "build_linear", flaky)
    out = tmp_path / "out"
    argv = ["--param", "bar_length=5.28,6.08,6.88", "--models", "modal-1,full", "--speeds", "100:200:100",
            "--out", str(out), "--quiet", "--serial"]
    assert cli.cli(argv) == 0
    df = load(out)
    bad = df[df.bar_length == 6.08]
    assert len(df) == 3 * 2 * 2
    assert bad[bad.model == "full"].error.str.contains(f"{exc.__name__}: singular matrix").all()
    assert bad[bad.model == "full"].body_bending_hz.isna().all()
    assert bad[bad.model == "modal-1"].comfort_rel_error.isna().all()  # no full value to compare with
    assert df[df.bar_length != 6.08].error.isna().all()  # the sweep went on
    assert not df[df.bar_length == 6.88].comfort_index.isna().any()


def test_resume_computes_only_missing(tmp_path, monkeypatch):
    out = tmp_path / "out"
    assert cli.cli(_args(out)) == 0
    parts = sorted((out / "parts").glob("*.parquet"))
    assert len(parts) == 3
    full = load(out)
    parts[1].unlink()
    calls = []
    real = engine.run

    def counting(tasks, evaluate, store, **kw):
        c = real(tasks, lambda t: calls.append(t.key) or evaluate(t), store, **kw)
        calls.append(c)
        return c

    monkeypatch.setattr(engine, "run", counting)
    assert cli.cli(_args(out)) == 0
    counts = calls[-1]
    assert len(calls) - 1 == 1 and counts["computed"] == 1 and counts["done_before"] == 2
    again = load(out).sort_values("bar_length").reset_index(drop=True)
    pd.testing.assert_frame_equal(again.drop(columns="seconds"),
                                  full.sort_values("bar_length").reset_index(drop=True).drop(columns="seconds"))


def test_table_on_disk(tmp_path):
    out = tmp_path / "out"
    assert cli.cli(_args(out, "--csv")) == 0
    df = pd.read_parquet(out / "results.parquet")
    assert list(df.columns) == ["bar_length", *COLUMNS]
    assert df.point_key.str.fullmatch(r"[0-9a-f]{16}").all() and (df.model == "modal-1").all()
    c = pd.read_csv(out / "results.csv")
    assert np.allclose(c.comfort_index, df.comfort_index, rtol=1e-12)
    assert not list(out.glob("**/*.tmp"))


def test_other_sweep_refused(capsys, tmp_path):
    out = tmp_path / "out"
    assert cli.cli(_args(out)) == 0
    before = sorted(p.name for p in (out / "parts").iterdir())
    _refused(capsys, ["--param", "bar_length=5.28,6.08", "--models", "modal-1", "--speeds", "100", "--out", str(out)],
             "holds the results of another sweep", "spec")
    _refused(capsys, _args(out)[:4] + ["--models", "full"] + _args(out)[6:], "another sweep", "models")
    assert sorted(p.name for p in (out / "parts").iterdir()) == before


def test_store_refuses_foreign_folder(tmp_path):
    (tmp_path / "x.txt").write_text("mine")
    with pytest.raises(ValueError, match="holds files that no sweep wrote \\(x.txt\\)"):
        Store.open(tmp_path, {"parameters": ["K"]})
    assert [p.name for p in tmp_path.iterdir()] == ["x.txt"]


def test_bar_bending_is_the_bar_designs_closed_form():
    """bar_bending_hz = (β1/l)² √(EI/ρ)/2π of one bar (typed here), the same for every model;
    bar_mode_hz is each model's own lowest bar mode."""
    import math

    tasks = make_tasks([{"bar_length": 6.88, "kz": 1e9, "K": 5.0}], default_vehicle_text(), "ore-b176-low",
                       ("modal-1", "enriched"), (100.0,))
    rows = evaluate(tasks[0])
    EI = 210e9 * math.pi * 0.17**4 / 64
    want = (4.730040744862704 / 6.88) ** 2 * math.sqrt(EI / 178.18) / (2 * math.pi)
    assert all(abs(r["bar_bending_hz"] / want - 1) < 1e-12 for r in rows)
    assert all(r["bar_mode_hz"] is not None for r in rows)


@pytest.mark.slow
def test_cli_on_a_local_cluster_equals_serial(tmp_path):
    """The command's default engine (a Dask LocalCluster of 2 workers) stores the same rows as the
    serial engine: every value equal, each point once."""
    base = ["--param", "bar_length=5.28,6.88", "--param", "kz=1e8,1e9", "--models", "modal-1,enriched",
            "--speeds", "100:200:100", "--quiet"]
    assert cli.cli(base + ["--out", str(tmp_path / "serial"), "--serial"]) == 0
    assert cli.cli(base + ["--out", str(tmp_path / "dask"), "--workers", "2"]) == 0
    cols = ["point_key", "model", "speed_kmh", "body_bending_hz", "comfort_index", "rms_acceleration"]
    a = pd.read_parquet(tmp_path / "serial" / "results.parquet")[cols].sort_values(cols[:3]).reset_index(drop=True)
    b = pd.read_parquet(tmp_path / "dask" / "results.parquet")[cols].sort_values(cols[:3]).reset_index(drop=True)
    pd.testing.assert_frame_equal(a, b)
    assert len(b) == 4 * 2 * 2 and b.groupby(["point_key", "model", "speed_kmh"]).size().max() == 1


def test_point_rows_carry_each_reduced_models_error_estimate():
    """Without the full model the estimate columns are filled (relative, positive) and the error
    columns null; with it, the estimates hold against the errors of the same rows (6.88 m bars,
    K = 5: modal-1 body bending ~+30 %, enriched ~1e-4); V = 0 has no comfort or FRF estimate."""
    pt = [{"bar_length": 6.88, "kz": 1e9, "K": 5.0}]
    alone = [r for t in make_tasks(pt, default_vehicle_text(), "ore-b176-low", ("modal-1", "enriched"),
                                   (0.0, 200.0)) for r in evaluate(t)]
    for r in alone:
        assert r["body_bending_error_estimate"] > 0 and r["body_bending_rel_error"] is None
        assert (r["comfort_error_estimate"] is None) == (r["speed_kmh"] == 0.0)
        assert (r["frf_norm_error_estimate"] is None) == (r["speed_kmh"] == 0.0)
    both = [r for t in make_tasks(pt, default_vehicle_text(), "ore-b176-low", ("modal-1", "enriched", "full"),
                                  (200.0,)) for r in evaluate(t)]
    for r in (r for r in both if r["model"] != "full"):
        for q in ("body_bending", "comfort", "frf_norm"):
            assert r[f"{q}_error_estimate"] >= abs(r[f"{q}_rel_error"]), (r["model"], q)
    assert next(r for r in both if r["model"] == "modal-1")["body_bending_rel_error"] > 0.1
    assert all(r["body_bending_error_estimate"] is None for r in both if r["model"] == "full")


def test_point_rows_say_why_a_value_is_missing():
    """The ``note`` of a row names exactly its null columns, each with its cause, stated here
    independently: at 6.08 m bars of 0.14 m, K = 2 (a point of the browser test's sweep) the MAC
    pairing, called directly on the models built here, gives the full model's body bending 1 no
    partner among modal-1's modes (its best MAC below 0.8), so modal-1's body bending and its
    error are null; at 0 km/h every comfort index is 0 and the track FRF undefined; fe is not
    among the estimated bases (modal, enriched: typed here); the full model is the reference.
    Without the full model modal-1 has its own labelled mode and no error columns."""
    from carriage.pairing import assign_modes

    from validation.sweep import maps

    text, pt = default_vehicle_text(), {"bar_length": 6.08, "bar_diameter": 0.14, "K": 2.0}
    v = build_vehicle(text, pt)
    ms = {"modal-1": reduced.build(v, 1, 1), "full": models.build_linear(v)}
    md = {k: undamped_modes(m, below_hz=1000.0) for k, m in ms.items()}
    j = md["full"].find("carriage body bending 1")
    assert not [p for p in pair_modes(ms["modal-1"], md["modal-1"], ms["full"], md["full"], below_hz=30.0,
                                      min_mac=0.8) if p.j == j]  # the cause: unpaired
    best = next(p for p in assign_modes(ms["modal-1"], md["modal-1"], ms["full"], md["full"], below_hz=30.0)
                if p.j == j)
    rows = evaluate(make_tasks([pt], text, "ore-b176-low", ("modal-1", "fe", "full"), (0.0, 250.0), grid="fast")[0])
    alone = evaluate(make_tasks([pt], text, "ore-b176-low", ("modal-1",), (250.0,), grid="fast")[0])
    for r in rows + alone:
        why = maps.note_reasons(r["note"], COLUMNS)
        assert r["error"] is None and set(why) == {c for c in COLUMNS if r[c] is None and c not in ("error", "note")}, r
    for r in rows:
        why, at_rest = maps.note_reasons(r["note"], COLUMNS), r["speed_kmh"] == 0.0
        assert ("comfort_rel_error" in why) == (at_rest or r["model"] == "full"), r
        if at_rest and r["model"] != "full":
            assert why["comfort_rel_error"] == "the full model's comfort index is 0 at 0 km/h: no ratio"
            assert why["frf_norm_rel_error"] == "the FRF to the track is not defined at 0 km/h"
    m1 = {r["speed_kmh"]: maps.note_reasons(r["note"], COLUMNS) for r in rows if r["model"] == "modal-1"}
    assert set(m1[250.0]) == {"body_bending_hz", "body_bending_rel_error"}
    bend = m1[250.0]["body_bending_hz"]
    assert bend.startswith("no MAC partner of the full model's carriage body bending 1") and bend == \
        m1[250.0]["body_bending_rel_error"]
    assert f"({md['full'].frequency_hz[j]:.4g} Hz)" in bend and f"MAC {best.mac:.2f} < 0.8" in bend and best.mac < 0.8
    fe = maps.note_reasons(next(r for r in rows if r["model"] == "fe")["note"], COLUMNS)
    assert fe["comfort_error_estimate"] == "this basis carries no error estimate"
    full = maps.note_reasons(next(r for r in rows if r["model"] == "full")["note"], COLUMNS)
    assert full["body_bending_rel_error"] == "this is the full model, the reference of every error"
    assert alone[0]["body_bending_hz"] is not None and alone[0]["note"] == (
        "body_bending_rel_error: no full model in this sweep to compare with; "
        "comfort_rel_error: no full model in this sweep to compare with; "
        "frf_norm_rel_error: no full model in this sweep to compare with")


def test_a_store_of_rows_without_note_still_finishes(tmp_path):
    """Parts written before the ``note`` column existed (the same sweep otherwise): the table is
    read and finished, their notes null, beside a part that has them."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    manifest = {"parameters": ["bar_length"]}
    store = Store.open(tmp_path / "out", manifest)
    row = {"bar_length": 5.0, **{c: None for c in COLUMNS}, "point_key": "old", "model": "modal-1",
           "speed_kmh": 100.0, "comfort_index": 0.5}
    store.parts.mkdir(parents=True)
    old = pa.schema([f for f in store.schema if f.name != "note"])
    pq.write_table(pa.Table.from_pylist([row], schema=old), store.parts / "0old.parquet")
    assert pd.isna(store.finish({"total": 1})["note"]).all()  # only old parts
    store.write_part([{**row, "point_key": "new", "note": "comfort_rel_error: why"}])
    assert store.done_keys() == {"old", "new"}
    df = store.finish({"total": 2}).set_index("point_key")
    assert df.loc["new", "note"] == "comfort_rel_error: why" and pd.isna(df.loc["old", "note"])
    assert load(tmp_path / "out").note.isna().sum() == 1


def test_point_notes_of_a_failed_or_partnerless_estimate(monkeypatch):
    """The estimate's own causes, made here: an estimate that raises leaves the model's values
    and says "no error estimate: <message>" in its three estimate columns; a reference without
    a partner of body bending 1 (the mode estimates' partner removed) nulls that estimate alone,
    and the note says so with the mode's frequency."""
    from dataclasses import replace

    from carriage import error_estimate as ee
    from validation import evaluation
    from validation.sweep import maps

    pt, text = [{"bar_length": 6.88, "kz": 1e9, "K": 5.0}], default_vehicle_text()
    task = make_tasks(pt, text, "ore-b176-low", ("modal-1",), (250.0,), grid="fast")[0]
    plain = evaluate(task)[0]

    def fails(*a, **k):
        raise ValueError("singular reference (test)")

    with monkeypatch.context() as m:
        m.setattr(evaluation, "estimate", fails)
        r = evaluate(task)[0]
    why = maps.note_reasons(r["note"], COLUMNS)
    assert r["error"] is None and r["comfort_index"] == plain["comfort_index"]
    assert {k: why[k] for k in why if k.endswith("_estimate")} == dict.fromkeys(
        ("body_bending_error_estimate", "comfort_error_estimate", "frf_norm_error_estimate"),
        "no error estimate: ValueError: singular reference (test)")
    real = ee.mode_estimates

    def partnerless(*a, **k):
        return [replace(e, reference_hz=None, mac=None, paired=False, estimate=None)
                if e.label == "carriage body bending 1" else e for e in real(*a, **k)]

    with monkeypatch.context() as m:
        m.setattr(ee, "mode_estimates", partnerless)
        r = evaluate(task)[0]
    why = maps.note_reasons(r["note"], COLUMNS)
    assert r["body_bending_error_estimate"] is None and r["comfort_error_estimate"] is not None
    assert why["body_bending_error_estimate"] == ("the estimates' reference has no partner of this model's carriage "
                                                 f"body bending 1 ({plain['body_bending_hz']:.4g} Hz)")
    assert "comfort_error_estimate" not in why
