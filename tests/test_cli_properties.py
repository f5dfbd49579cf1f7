"""Every CLI, driven in-process with generated (often hostile) arguments: exit 0 with finite,
parseable output, or exit 2 with a one-line message naming a parameter as the user wrote it (no
internal name, no numpy repr); never a traceback, never NaN. Heavy work (the Exudyn model,
simulations, the studies, a sweep's points) is replaced by stubs that keep every check the real
code makes before that work. The sweep's files too: points files with ∞, constant and duplicated
columns, spec files with keys of the wrong type and huge integers."""

import contextlib
import io
import json
import math
import re

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import models.cli as mcli
import reduced
import reduced.cli as rcli
import validation.ride as vride
import validation.run_all as ra
import validation.timedomain as vtd

NUMBERS = st.sampled_from(["1", "0", "-1", "nan", "inf", "-inf", "1e308", "1e-300", "1j", "", "abc", "5",
                           "1e9", "1e12", "1e20", "200", "0.5", "100", "5000", "3", "2.5"])
GRIDS = st.sampled_from(["0.5:100:50", "0:1e308:3", "0:100:100000000", "1:1:1", "5:1:3", "0:10:0", "a:b:c",
                         "0:250:50", "0:1e308:1e-300", "0:1e7:1", "0.5:1e308", "1:2", "0:nan:3", "10",
                         "0.5:100:400", "0.5:100:0.25", "100:250:4", "0:1:0.1", "1,2,5", "1,1", "−1:2:1",
                         "1e400", "0:1000:1e-5", "50:250:50"])
SETTINGS = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                           HealthCheck.function_scoped_fixture])
PARAMETER = re.compile(r"kz|K|freq|frequen|speed|band|mode|element|point|record|discard|step|seed|out|csv|parameter|"
                       r"--param|--spec|--sample|--n\b|"
                       r"variant|bar.length|bar supports|jobs|only|thresholds|level|standard|basis|model|jc|argument")


def vehicle_options(draw):
    argv = []
    for flag in ("--kz", "--K", "--bar-length"):
        if draw(st.booleans()):
            argv += [flag, draw(NUMBERS)]
    if draw(st.booleans()):
        argv += ["--variant", draw(st.sampled_from(["none", "spring", "abb", "bogus"]))]
    return argv


def call(func, argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = func(argv)
        except SystemExit as e:  # argparse: usage and exit 2
            code = e.code
    return code, out.getvalue(), err.getvalue()


INTERNAL = re.compile(r"np\.|numpy|\b(speed_kmh|speeds_kmh|freq_hz|band_hz|record_s|discard_s|n_freq)\b")
"""What a message must not show: numpy's repr of a number, or a library's argument name instead
of the option the user wrote."""


def check(code, out, err, as_json=False):
    assert "Traceback" not in err and "Traceback" not in out
    assert code in (0, 2), (code, err)
    if code == 2:
        last = err.strip().splitlines()[-1]
        assert "error" in last and PARAMETER.search(last), err
        assert not INTERNAL.search(last), last
        assert out == ""
        return
    assert not re.search(r"\bnan\b|\binf\b", out, re.IGNORECASE), out
    if as_json:
        doc = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
        assert doc


@SETTINGS
@given(data=st.data())
def test_reduced_cli(data):
    draw = data.draw
    command = draw(st.sampled_from(["modes", "frf"]))
    argv = [command] + vehicle_options(draw)
    if draw(st.booleans()):
        argv += ["--body-modes", draw(NUMBERS)]
    if command == "modes":
        argv += draw(st.sampled_from([[], ["--json"], ["--damped", "--json"]]))
    else:
        argv += ["--freq", draw(GRIDS)] if draw(st.booleans()) else []
        argv += ["--speed", draw(NUMBERS)] if draw(st.booleans()) else []
        argv += ["--point", draw(st.sampled_from(["body-centre", "bar-centre", "3.5", "-1", "nan", "99"]))]
    as_json = "--json" in argv
    check(*call(rcli.cli, argv), as_json=as_json)


def _stub_build_linear(vehicle, body_elements=None, bar_elements=None, **kw):
    """Every check of models.build_linear before Exudyn (element counts, meshes, the fastening on
    them), then a reduced model in its place."""
    from carriage.limits import check_fastening, mesh_inverse_mass
    from models.builder import check_elements
    from models.mesh import bar_nodes, body_nodes

    check_elements(body_elements, bar_elements)
    xb, xr = body_nodes(vehicle, body_elements), bar_nodes(vehicle, bar_elements)
    if vehicle.variant.has_bar_dofs:
        check_fastening(vehicle, mesh_inverse_mass(vehicle, xb.size - 1, xr.size - 1))
    return reduced.build(vehicle.like_for_like())


@SETTINGS
@given(data=st.data())
def test_models_cli(data, monkeypatch):
    monkeypatch.setattr(mcli, "build_linear", _stub_build_linear)
    draw = data.draw
    argv = ["modes"] + vehicle_options(draw)
    for flag in ("--body-elements", "--bar-elements"):
        if draw(st.booleans()):
            argv += [flag, draw(NUMBERS)]
    argv += draw(st.sampled_from([[], ["--json"], ["--damped", "--json"]]))
    check(*call(mcli.cli, argv), as_json="--json" in argv)


@settings(SETTINGS, max_examples=15)  # each accepted case computes ride values (~0.3 s)
@given(data=st.data())
def test_ride_cli(data, monkeypatch):
    import models

    monkeypatch.setattr(models, "build_linear", _stub_build_linear)
    draw = data.draw
    argv = vehicle_options(draw) + ["--speeds", draw(GRIDS)]
    if draw(st.booleans()):
        argv += ["--band", draw(st.sampled_from(["0.5:100", "0.5:1e308", "0:10", "10:1", "a:b", "1:80"]))]
    argv += draw(st.sampled_from([[], ["--json"], ["--model", "full", "--json"], ["--model", "bogus"]]))
    check(*call(lambda a: vride.run(vride.main, a), argv), as_json="--json" in argv)


@SETTINGS
@given(data=st.data())
def test_timedomain_cli_argument_checks(data, monkeypatch):
    seen = []
    monkeypatch.setattr(vtd, "time_vs_spectral", lambda vehicle, speeds, **kw: seen.append(speeds) or [])
    draw = data.draw
    argv = vehicle_options(draw) + ["--speeds", *draw(st.lists(NUMBERS | GRIDS, min_size=1, max_size=3))]
    for flag in ("--record", "--discard", "--step", "--seed"):
        if draw(st.booleans()):
            argv += [flag, draw(NUMBERS)]
    if draw(st.booleans()):
        argv += ["--out", draw(st.sampled_from(["", "/", "/etc/passwd/x", "/tmp"]))]
    argv += ["--json"]
    code, out, err = call(lambda a: vtd.run(vtd.main, a), argv)
    check(code, out, err, as_json=True)
    if code == 0:  # every speed reached the simulation only after all the checks passed
        assert all(math.isfinite(v) and 0 < v <= 1000 for v in seen[0])


@SETTINGS
@given(data=st.data())
def test_run_all_argument_checks(data, monkeypatch, tmp_path):
    monkeypatch.setattr(ra, "run", lambda args: 0)
    draw = data.draw
    argv = []
    if draw(st.booleans()):
        argv += ["--jobs", draw(NUMBERS)]
    if draw(st.booleans()):
        argv += ["--only", draw(st.sampled_from(["modes", "nope", "fig8"]))]
    argv += ["--out", draw(st.sampled_from(["", "/", "/etc/passwd/x", str(tmp_path / "o"), str(tmp_path)]))]
    if draw(st.booleans()):
        argv += ["--thresholds", draw(st.sampled_from(["/nonexistent.toml", "/etc/passwd"]))]
    check(*call(ra.cli, argv))


# --- the sweep: its command line and its files ---------------------------------------------------
PARAMS = st.sampled_from(["bar_length=3:12:2.25", "bar_length=3:12:5", "kz=1e7:1e10:10:log", "kz=1e7:1e10:3:log",
                          "K=0.5,1,inf", "K=0:1", "bar_length=3:9", "bar_diameter=0.1,0.2", "kz=0:1e9:10:log",
                          "body.bending_stiffness=2e9,3e9", "bars.tabulated_first_mode.modal_mass=900,1e400",
                          "bar_length=1e400", "bar_length=−3,5", "colour=1,2", "kz", "kz=",
                          "fastening.longitudinal_ratio=5,inf", "bar_length=3:12:1000001"])


def _sweep_prepare(argv):
    """The sweep's every check (prepare), then stop: no point is computed."""
    from validation.sweep import cli as sweep_cli

    sweep_cli.prepare(sweep_cli._parser().parse_args(argv))
    return 0


@SETTINGS
@given(data=st.data())
def test_sweep_cli_argument_checks(data, tmp_path):
    from carriage.cli import run

    draw = data.draw
    argv = [x for p in draw(st.lists(PARAMS, min_size=1, max_size=3)) for x in ("--param", p)]
    argv += ["--speeds", draw(GRIDS), "--models", "modal-1", "--out", str(tmp_path / "o"), "--quiet"]
    if draw(st.booleans()):
        argv += ["--sample", "sobol", "--n", draw(st.sampled_from(["4", "0", "2000000"]))]
    check(*call(lambda a: run(_sweep_prepare, a), argv))
    assert not (tmp_path / "o").exists()  # the checks write nothing


# cells a points file may hold, and what each means, typed here (None: refused)
CELLS = {"5": 5.0, "5.0": 5.0, "6.08": 6.08, "1e9": 1e9, "−2": -2.0, "-2": -2.0, "inf": math.inf, "∞": math.inf,
         "Infinity": math.inf, "nan": None, "": None, "5.2B": None, "1e400": None, "1,5": None}
COLUMNS = ["bar_length", "K", "kz", "fastening.longitudinal_ratio", "bars.tabulated_first_mode.modal_mass"]
INF_OK = {"K", "fastening.longitudinal_ratio"}


@settings(SETTINGS, max_examples=60)
@given(data=st.data())
def test_points_files(data, tmp_path):
    """A points file is taken with its distinct rows (a row given twice once, said; constant columns
    and one row fine), or refused naming the first bad cell's line and column: not a number, or
    ∞ in a column whose parameter must be finite."""
    from validation.sweep.spec import load_points_csv

    draw = data.draw
    cols = draw(st.lists(st.sampled_from(COLUMNS), min_size=1, max_size=3, unique=True))
    pool = draw(st.lists(st.lists(st.sampled_from(list(CELLS)), min_size=len(cols), max_size=len(cols)),
                         min_size=1, max_size=3))
    rows = [draw(st.sampled_from(pool)) for _ in range(draw(st.integers(1, 5)))]  # duplicates likely
    if draw(st.booleans()):  # a constant column
        rows = [[rows[0][0]] + r[1:] for r in rows]
    lines = [",".join(cols)] + [",".join(f'"{c}"' if "," in c else c for c in r) for r in rows]
    f = tmp_path / "p.csv"
    f.write_text("\n".join(lines) + "\n", encoding=draw(st.sampled_from(["utf-8", "utf-8-sig", "utf-16"])))
    first_bad = next(((i, c) for i, r in enumerate(rows, 2) if any(r) for c, cell in zip(cols, r)  # (a blank line)
                      if CELLS[cell] is None or (math.isinf(CELLS[cell]) and c not in INF_OK)), None)
    rows = [r for r in rows if any(r)]
    try:
        s = load_points_csv(f)
    except ValueError as e:
        if not rows:
            assert str(e) == f"--points {str(f)!r}: no rows after the header"
            return
        assert first_bad is not None, e
        assert str(e).startswith(f"--points {str(f)!r}: line {first_bad[0]}, column {first_bad[1]}: "), e
        assert not INTERNAL.search(str(e)), e
        return
    assert first_bad is None
    want = []
    for r in rows:
        p = {c: CELLS[cell] for c, cell in zip(cols, r)}
        if p not in want:
            want.append(p)
    assert s.points() == want
    assert bool(s.notes) == (len(want) < len(rows))


def _toml(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value) if not isinstance(value, float) or math.isfinite(value) else str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return "{" + ", ".join(f"{k} = {_toml(v)}" for k, v in value.items()) + "}"


HUGE = st.integers(min_value=2**1024, max_value=10**420) | st.integers(min_value=-(10**420), max_value=-(2**1024))
SCALARS = (st.integers(-3, 12) | st.sampled_from([0.5, 3.0, 12.0, 1e7, 1e10, math.inf, 2.25]) | HUGE
           | st.sampled_from(["3", "inf", "false", "3:12:2.25", "abc"]) | st.booleans())
VALUES = SCALARS | st.lists(SCALARS, max_size=3) | st.fixed_dictionaries({}, optional={"lo": SCALARS})


@settings(SETTINGS, max_examples=80)
@given(data=st.data())
def test_spec_files_with_wrong_types_and_huge_integers(data, tmp_path):
    """Any table {lo, hi, n, step, log, values} of any TOML types, and huge integers anywhere:
    a spec, every key of the right type, or a ValueError naming the file (never a TypeError or an
    OverflowError); a boolean key takes true/false only, values a list only."""
    from validation.sweep.spec import load_spec

    draw = data.draw
    table = draw(st.fixed_dictionaries({}, optional={k: VALUES for k in ("lo", "hi", "n", "step", "log", "values")}))
    entry = draw(st.one_of(st.just(table), VALUES))
    top = draw(st.fixed_dictionaries({}, optional={"n": SCALARS, "seed": SCALARS, "sample": st.just("sobol")}))
    f = tmp_path / "s.toml"
    f.write_text("".join(f"{k} = {_toml(v)}\n" for k, v in top.items()) + f"[parameters]\nbar_length = {_toml(entry)}\n",
                 encoding="utf-8")
    try:
        s = load_spec(f)
    except ValueError as e:
        assert str(e).startswith(f"--spec {f}: "), e
        assert not INTERNAL.search(str(e)) and "Error" not in str(e), e
        return
    p = s.params[0]
    if isinstance(entry, dict):
        assert not ("log" in entry and not isinstance(entry["log"], bool))
        assert not ("values" in entry and not isinstance(entry["values"], list))
        assert not any(isinstance(entry.get(k), bool) for k in ("lo", "hi", "n", "step"))
    assert isinstance(p.log, bool) and (p.n is None or type(p.n) is int)
    assert all(type(v) is float and math.isfinite(v) for v in (p.values or (p.lo, p.hi)))
    assert isinstance(s.n, (int, type(None))) and type(s.seed) is int and 0 <= s.seed < 2**32


POINT_CELLS = {"bar_length": ["5.28", "6.88", "6,88", "inf", "∞", "1e400", "30", "5.280"],
               "bar_diameter": ["0.17", "0.12", "−0.1", "inf"],
               "K": ["5", "inf", "∞", "Infinity", "0.5", "−1", "nan"],
               "kz": ["1e9", "1e8", "inf", "0"],
               "fastening.longitudinal_ratio": ["5", "inf", "2"],
               "body.bending_stiffness": ["3.158e9", "2.5e9", "inf", ""]}


def _stub_evaluate(task):
    """A point's rows without the models: finite values from its parameters; a point whose bar
    length is 6.88 m fails in one model (as a singular model would)."""
    rows = []
    for m in task.models:
        for v in task.speeds:
            bad = m == task.models[-1] and task.params.get("bar_length") == 6.88
            row = {k: None for k in ("body_bending_hz", "bar_bending_hz", "bar_mode_hz", "rms_acceleration",
                                     "comfort_index", "bar_mass_kg", "body_bending_rel_error", "comfort_rel_error",
                                     "frf_norm_rel_error")}
            if not bad:
                row.update(body_bending_hz=10.0 + len(task.key) % 3, bar_bending_hz=40.0, comfort_index=0.5 + v / 1000,
                           bar_mass_kg=300.0, rms_acceleration=0.1)
            rows.append({**task.params, **row, "point_key": task.key, "model": m, "speed_kmh": v, "seconds": 0.01,
                         "error": "RuntimeError: singular (stub)" if bad else None})
    return rows


@settings(SETTINGS, max_examples=25)
@given(data=st.data())
def test_sweep_cli_points_files_give_a_page_or_a_message(data, tmp_path_factory, monkeypatch):
    """Points files with ∞ (where it is allowed and where not), constant columns, duplicated rows
    and columns, one row, a vehicle-file key, through the whole command (the points' models
    replaced by a stub, one model failing at some points): exit 0 with sweep.html drawn from the
    rows there are, or exit 2 with one line before anything is written."""
    from carriage.cli import run
    from validation.sweep import cli as sweep_cli

    monkeypatch.setattr(sweep_cli, "evaluate", _stub_evaluate)
    draw = data.draw
    cols = draw(st.lists(st.sampled_from(list(POINT_CELLS)), min_size=1, max_size=3))  # a column twice: refused
    rows = [[draw(st.sampled_from(POINT_CELLS[c])) for c in cols] for _ in range(draw(st.integers(1, 4)))]
    if draw(st.booleans()):  # a constant column
        rows = [[rows[0][0]] + r[1:] for r in rows]
    if draw(st.booleans()):  # a row twice
        rows.append(list(rows[0]))
    tmp = tmp_path_factory.mktemp("points")
    f = tmp / "p.csv"
    f.write_text("\n".join([",".join(cols)] + [",".join(f'"{c}"' if "," in c else c for c in r) for r in rows]) + "\n",
                 encoding="utf-8")
    out = tmp / "o"
    argv = ["--points", str(f), "--models", "modal-1,enriched", "--speeds", "160,250", "--out", str(out), "--quiet"]
    code, stdout, err = call(lambda a: run(sweep_cli.main, a), argv)
    check(code, stdout, err)
    event(f"exit {code}")
    if code == 2:
        assert not out.exists()
        return
    page = (out / "sweep.html").read_text(encoding="utf-8")
    doc = json.loads(re.search(r'<script type="application/json" id="sweep-data">(.*?)</script>', page, re.S).group(1))
    value = {"5.280": 5.28, "∞": math.inf, "Infinity": math.inf, "inf": math.inf, "−1": -1.0, "−0.1": -0.1}
    rows = [r for r in rows if any(r)]  # a row of one empty cell is a blank line, skipped
    distinct = {tuple(value.get(c, None) or float(c) for c in r) for r in rows}  # 5.28 and 5.280: one point
    assert doc["n_points"] == len(distinct)
    assert ("given twice, taken once" in err) == (len(distinct) < len(rows))
    assert doc["n_failed"] == sum(v == 6.88 for v in doc["columns"].get("param|bar_length", []))
