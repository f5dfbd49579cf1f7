"""What a user writes for a sweep, taken or refused before any work: spec files (every key of a
parameter's table type-checked, huge integers), points files (∞, constant and duplicated
columns, a single point, vehicle-file keys, encodings), every numeric key of the vehicle file
(nested tables too), the points' vehicles built from one parse of the file, a refused rerun
that leaves the folder as it was, and no source hashing at import."""

import re
import json
import math
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import validation.sweep.spec as spec
from carriage.vehicle_file import vehicle_from_data
from sweep_refusal import refused as _refused
from validation.sweep import cli
from validation.sweep.spec import VehicleBuilder, build_vehicle, check_points, default_vehicle_text, load_points_csv, load_spec

ROOT = Path(__file__).resolve().parents[1]
TEXT = default_vehicle_text()




def _prepare(tmp_path, *argv):
    """The sweep's tasks for the arguments: every check, nothing computed."""
    args = cli._parser().parse_args([*argv, "--models", "modal-1", "--speeds", "100", "--out", str(tmp_path / "o"),
                                     "--quiet"])
    return cli.prepare(args)[0]


# --- spec files ---------------------------------------------------------------------------------
HUGE = "1" + "0" * 400  # a TOML integer beyond the largest float

BAD_SPECS = [
    ("kz = {values = 5}", ["kz", "values = 5 must be a list"]),
    ('kz = {lo = 1e7, hi = 1e10, log = "false"}', ["kz", "log = 'false' must be true or false"]),
    ("kz = {lo = 1e7, hi = 1e10, log = 1}", ["kz", "log = 1 must be true or false"]),
    ('kz = {lo = "1e7", hi = 1e10}', ["kz", "lo = '1e7' must be a number"]),
    ("kz = {lo = 1e7, hi = [1e10]}", ["kz", "hi = [10000000000.0] must be a number"]),
    ("kz = {lo = 1e7, hi = 1e10, n = 4.0}", ["kz", "n = 4.0 must be an integer >= 2"]),
    ("kz = {lo = 1e7, hi = 1e10, n = true}", ["kz", "n = True must be an integer >= 2"]),
    ("kz = {lo = 1e7, hi = 1e10, n = 4, step = 10}", ["kz", "n (the number of grid values) or step, not both"]),
    ('kz = {lo = 1e7, hi = 1e10, step = "10"}', ["kz", "step = '10' must be a number"]),
    ("kz = {lo = 1e7, hi = 1e10, step = 1, log = true}", ["kz", "step = 1.0 must be a ratio > 1"]),
    ("bar_length = {lo = 3, hi = 12, step = 5}", ["bar_length", "STOP = 12 is not START + k·5",
                                                  "for 5 values use step = 2.25 (or n = 5)"]),
    ("bar_length = {lo = 3, hi = 12, values = [4]}", ["values is a list on its own, not with hi, lo"]),
    ("bar_length = {lo = 3}", ["bar_length", "a range needs lo and hi"]),
    ("bar_length = {lo = 3, hi = 12, colour = 1}", ["unknown keys ['colour']"]),
    ("bar_length = true", ["bar_length = True must be a list, a range table or 'LO:HI:STEP'"]),
    ("bar_length = 1979-05-27", ["bar_length = datetime.date(1979, 5, 27) must be a list"]),
    ("bar_length = [true, 5]", ["bar_length", "value True must be a number"]),
    ('bar_length = ["5x"]', ["bar_length", "value '5x' is not a number"]),
    ('bar_length = "3:12:5"', ["parameter bar_length = '3:12:5'", "for 5 values use 3:12:2.25"]),
    (f"bar_length = [{HUGE}]", ["bar_length", "value 100000…(401 digits) is beyond the largest float"]),
    (f"bar_length = {{lo = 3, hi = {HUGE}}}", ["bar_length", "hi 100000…(401 digits) is beyond the largest float"]),
    (f"bar_length = {{lo = 3, hi = 12, n = {HUGE}}}", ["n = 100000…(401 digits) exceeds the limit of 1000000"]),
]


@pytest.mark.parametrize("entry, words", BAD_SPECS, ids=[e[:40] for e, _ in BAD_SPECS])
def test_spec_entries_refused_with_a_message(tmp_path, capsys, entry, words):
    f = tmp_path / "s.toml"
    f.write_text(f"[parameters]\n{entry}\n", encoding="utf-8")
    with pytest.raises(ValueError) as e:
        load_spec(f)
    assert str(e.value).startswith(f"--spec {f}: ")
    for w in words:
        assert w in str(e.value), (w, str(e.value))
    _refused(capsys, ["--spec", str(f), "--out", str(tmp_path / "o")], *words)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("top, words", [
    (f"sample = \"sobol\"\nn = {HUGE}", ["n = 100000…(401 digits) must be an integer in [1, 1000000]"]),
    ("sample = \"sobol\"\nn = 2.5", ["n = 2.5 must be an integer"]),
    (f"seed = {HUGE}", ["seed = 100000…(401 digits) must be an integer in [0, 4294967295]"]),
    ("seed = -1", ["seed = -1 must be an integer in [0, 4294967295]"]),
    ("sample = 5", ["sample = 5 must be one of grid, sobol, halton, lhs"]),
])
def test_spec_top_level_keys_type_checked(tmp_path, top, words):
    f = tmp_path / "s.toml"
    f.write_text(f"{top}\n[parameters]\nbar_length = [5.28]\n", encoding="utf-8")
    with pytest.raises(ValueError) as e:
        load_spec(f)
    for w in words:
        assert w in str(e.value), (w, str(e.value))


def test_spec_table_by_count_or_by_step_is_one_grid(tmp_path):
    """{lo, hi, n} and {lo, hi, step} name the same grid: equal values (typed here) and equal
    descriptions, so that either spelling resumes the other's folder."""
    f = tmp_path / "s.toml"
    f.write_text("[parameters]\nbar_length = {lo = 3, hi = 12, n = 5}\nkz = {lo = 1e7, hi = 1e10, n = 4, log = true}\n")
    g = tmp_path / "g.toml"
    g.write_text('[parameters]\nbar_length = {lo = 3, hi = 12, step = 2.25}\nkz = "1e7:1e10:10:log"\n')
    a, b = load_spec(f), load_spec(g)
    assert a.params[0].grid().tolist() == [3.0, 5.25, 7.5, 9.75, 12.0] and a.params[1].grid().tolist() == [1e7, 1e8, 1e9, 1e10]
    assert [p.grid().tolist() for p in a.params] == [p.grid().tolist() for p in b.params]
    assert a.describe() == b.describe()


def test_command_line_sample_overrides_the_file(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('sample = "sobol"\n[parameters]\nbar_length = {lo = 4.0, hi = 8.0}\n')  # no n in the file
    s = load_spec(f, n=8, seed=3)
    assert s.sample == "sobol" and s.n == 8 and s.seed == 3 and len(s.points()) == 8


# --- points files -------------------------------------------------------------------------------
def _points(tmp_path, text, encoding="utf-8"):
    f = tmp_path / "p.csv"
    f.write_bytes(text.encode(encoding))
    return f


def test_points_file_takes_inf_where_allowed_constants_and_a_single_point(tmp_path):
    s = load_points_csv(_points(tmp_path, "bar_length,K\n5.28,5\n6.08,∞\n6.88,Inf\n"))
    assert [p["K"] for p in s.points()] == [5.0, math.inf, math.inf]
    s = load_points_csv(_points(tmp_path, "\ufeffK,kz\n5,1e9\n"))  # a byte-order mark; one point
    assert s.points() == [{"K": 5.0, "kz": 1e9}] and s.notes == ()
    s = load_points_csv(_points(tmp_path, "bar_length,kz\n5.28,1e9\n6.08,1e9\n", "utf-16"))  # a constant column
    assert s.points() == [{"bar_length": 5.28, "kz": 1e9}, {"bar_length": 6.08, "kz": 1e9}]
    s = load_points_csv(_points(tmp_path, "fastening.longitudinal_ratio,body.bending_stiffness\ninf,−3e9\n"))
    assert s.points() == [{"fastening.longitudinal_ratio": math.inf, "body.bending_stiffness": -3e9}]


def test_duplicated_points_taken_once_and_said(tmp_path, capsys):
    f = _points(tmp_path, "bar_length,K\n5.28,5\n6.08,5\n5.28,5.0\n# a comment\n6.08,5e0\n")
    s = load_points_csv(f)
    assert s.points() == [{"bar_length": 5.28, "K": 5.0}, {"bar_length": 6.08, "K": 5.0}]
    assert s.notes == (f"--points {str(f)!r}: 2 points given twice, taken once: line 4 (= line 2), "
                       "line 6 (= line 3)",)
    assert len(_prepare(tmp_path, "--points", str(f))) == 2
    assert capsys.readouterr().err.strip() == f"note: {s.notes[0]}"


@pytest.mark.parametrize("text, words", [
    ("bar_length,K\n5.28,5\ninf,5\n", ["line 3, column bar_length: value 'inf' is not allowed", "must be finite"]),
    ("bar_length,kz\n5.28,∞\n", ["line 2, column kz: value '∞' is not allowed"]),
    ("body.bending_stiffness\n3e9\n1e400\n", ["line 3, column body.bending_stiffness: value '1e400' is beyond"]),
    ("bar_length,K\n5.2B,5\n", ["line 2, column bar_length: value '5.2B' is not a number"]),
    ("bar_length,K\n5.28,\n", ["line 2, column K: value '' is not a number"]),
    ("bar_length,K\n5.28,5,1\n", ["line 2 has 3 cells, the header 2"]),
    ("5.28,5\n6.08,5\n", ["line 1 is not a header (column 1 is the number '5.28')"]),
    ("bar_length,bar_length\n5.28,6\n", ["a column is named twice"]),
    ("bar_length,colour\n5.28,1\n", ["column 'colour' is not a sweep parameter"]),
    ("bar_length\n", ["no rows after the header"]),
    ("# only a comment\n", ["empty"]),
])
def test_points_files_refused_naming_line_and_column(tmp_path, capsys, text, words):
    f = _points(tmp_path, text)
    with pytest.raises(ValueError) as e:
        load_points_csv(f)
    assert str(e.value).startswith(f"--points {str(f)!r}")
    for w in words:
        assert w in str(e.value), (w, str(e.value))
    _refused(capsys, ["--points", str(f), "--out", str(tmp_path / "o")], *words)


def test_points_file_encodings(tmp_path):
    f = _points(tmp_path, "bar_length\n5.28\n", "utf-16-le")
    with pytest.raises(ValueError, match=r"--points .*p.csv' looks like UTF-16-LE without a byte-order mark"):
        load_points_csv(f)
    f = _points(tmp_path, "bar_length\n5,28\n".replace(",", "\xb7"), "latin-1")
    with pytest.raises(ValueError, match=r"--points .*p.csv' is not UTF-8: byte 0xb7 on line 2"):
        load_points_csv(f)


# --- the vehicle file's keys --------------------------------------------------------------------
# every numeric key of vehicles/paper.toml -> (part of the Vehicle, field, factor), typed from
# docs/vehicle_file.md ("per bogie" and "per wheelset" values are two springs: × 0.5)
FIELDS = {
    "body.mass": ("carriage", "mc", 1), "body.length": ("carriage", "lc", 1),
    "body.bending_stiffness": ("carriage", "EcIc", 1), "body.pitch_inertia": ("carriage", "Jc", 1),
    "body.tabulated_first_mode.modal_mass": ("carriage", "mmc", 1),
    "body.tabulated_first_mode.modal_stiffness": ("carriage", "kmc", 1),
    "body.tabulated_first_mode.modal_damping": ("carriage", "cmc", 1),
    "bogies.mass": ("carriage", "mb", 1), "bogies.pitch_inertia": ("carriage", "Jb", 1),
    "bogies.wheelbase": ("carriage", "ab", 0.5), "bogies.front_position": ("carriage", "lc1", 1),
    "bogies.rear_position": ("carriage", "lc2", 1),
    "secondary.vertical_stiffness_per_bogie": ("carriage", "kzc", 0.5),
    "secondary.vertical_damping_per_bogie": ("carriage", "czc", 0.5),
    "traction_rods.stiffness_per_bogie": ("carriage", "kxc", 0.5),
    "traction_rods.damping_per_bogie": ("carriage", "cxc", 0.5),
    "traction_rods.body_point_below_axis": ("carriage", "hc", 1),
    "traction_rods.bogie_point_above_centre": ("carriage", "hb", 1),
    "primary.vertical_stiffness_per_wheelset": ("carriage", "kzb", 0.5),
    "primary.vertical_damping_per_wheelset": ("carriage", "czb", 0.5),
    "bars.youngs_modulus": ("bars", "E", 1), "bars.diameter": ("bars", "d", 1), "bars.line_density": ("bars", "rho", 1),
    "bars.front_support": ("bars", "l1", 1), "bars.rear_support": ("bars", "l2", 1),
    "bars.depth_below_body_axis": ("bars", "h", 1),
    "bars.tabulated_first_mode.modal_mass": ("bars", "mm", 1),
    "bars.tabulated_first_mode.modal_stiffness": ("bars", "km", 1),
    "bars.tabulated_first_mode.modal_damping": ("bars", "cm", 1),
    "fastening.vertical_stiffness": ("fastening", "kz", 1), "fastening.longitudinal_ratio": ("fastening", "K", 1),
}


def _numeric_keys(table, prefix=""):
    for k, v in table.items():
        if isinstance(v, dict):
            yield from _numeric_keys(v, f"{prefix}{k}.")
        elif prefix and (isinstance(v, (int, float)) and not isinstance(v, bool) or v == "inf"):
            yield f"{prefix}{k}", v


def test_every_numeric_key_of_the_vehicle_file_can_be_swept():
    """Each key at 1.05 × the file's value (K: 5) lands in its field of the point's vehicle, the
    others keep the file's; the nested [*.tabulated_first_mode] keys among them."""
    keys = dict(_numeric_keys(tomllib.loads(TEXT)))
    assert set(keys) == set(FIELDS)
    plain = build_vehicle(TEXT, {})
    for key, file_value in keys.items():
        value = 5.0 if file_value == "inf" else 1.05 * file_value
        part, name, factor = FIELDS[key]
        v = build_vehicle(TEXT, {key: value})
        assert getattr(getattr(v, part), name) == pytest.approx(value * factor, rel=1e-15), key
        others = [f for f in FIELDS.values() if f[:2] != (part, name) and not (key == "body.length" and f[1] == "lc")]
        assert all(getattr(getattr(v, p), n) == getattr(getattr(plain, p), n) for p, n, _ in others), key


def test_a_nested_key_point_equals_the_file_edited_by_hand():
    """The vehicle of bars.tabulated_first_mode.modal_mass = 900 is the vehicle of the file with
    that line edited (and integrated modal values), loaded as a file (each model then applies its
    own modelling choices)."""
    edited = TEXT.replace("modal_mass = 975.0", "modal_mass = 900.0") + '\n[modelling]\nmodal_values = "integrated"\n'
    assert edited.count("900.0") == 1
    want = vehicle_from_data(tomllib.loads(edited), "edited")[0]
    assert build_vehicle(TEXT, {"bars.tabulated_first_mode.modal_mass": 900.0}) == want


def test_the_docs_nested_example_is_taken(tmp_path):
    tasks = _prepare(tmp_path, "--param", "bars.tabulated_first_mode.modal_damping=700,1000")
    assert [t.params for t in tasks] == [{"bars.tabulated_first_mode.modal_damping": 700.0},
                                         {"bars.tabulated_first_mode.modal_damping": 1000.0}]


@pytest.mark.parametrize("key, value, why", [
    ("bars.tabulated_first_mode.modal_mass", "900,1000", "the tabulated modal mass enters no model"),
    ("body.pitch_inertia", "1.9e6,2e6", "Jc = mc lc²/12"),
])
def test_a_key_no_model_uses_is_refused_with_the_reason(tmp_path, key, value, why):
    """A point that edits the file uses integrated modal values, and the like-for-like models the
    uniform beam's Jc: sweeping these keys with modal-1 alone would give bit-identical rows."""
    with pytest.raises(ValueError, match=f"parameter {re.escape(key)}: no model of the sweep .* depends on it"
                                         f".*{re.escape(why)}"):
        _prepare(tmp_path, "--param", f"{key}={value}")


def test_a_key_some_models_ignore_is_said(tmp_path, capsys):
    args = cli._parser().parse_args(["--param", "body.pitch_inertia=1.9e6,2e6", "--models", "paper,modal-1",
                                     "--speeds", "100", "--out", str(tmp_path / "o"), "--quiet"])
    cli.prepare(args)
    assert "note: parameter body.pitch_inertia does not enter modal-1" in capsys.readouterr().err


def test_points_are_checked_on_one_parse_of_the_file(monkeypatch, capsys):
    """check_points parses the vehicle file once for all points (it used to parse it for each);
    the parsed tables are never changed by a point's edits; many points show a progress bar."""
    real, calls = tomllib.loads, []
    monkeypatch.setattr(spec.tomllib, "loads", lambda text: calls.append(1) or real(text))
    points = [{"bars.length": 4.0 + 0.1 * i, "kz": 1e9} for i in range(20)] + [{"bar_diameter": 0.2}, {}]
    check_points(points, TEXT, progress=False)
    assert len(calls) == 1
    b = VehicleBuilder(TEXT)
    assert b.vehicle({"bars.length": 6.0}).bars.l == pytest.approx(6.0)
    assert b.vehicle({}).bars.l1 == 15.84 and b.vehicle({}) == build_vehicle(TEXT, {})  # the file's supports
    assert capsys.readouterr().err == ""
    monkeypatch.setattr(spec, "CHECK_PROGRESS_POINTS", 10)
    check_points(points, TEXT)
    err = capsys.readouterr().err
    assert "checking points" in err and "22/22" in err
    check_points(points, TEXT, progress=False)  # --quiet
    assert capsys.readouterr().err == ""


def test_a_refused_point_is_named():
    with pytest.raises(ValueError, match=r"point 2 \(bars.tabulated_first_mode.modal_mass = -1\): .*modal_mass = -1"):
        check_points([{"bars.tabulated_first_mode.modal_mass": 900.0}, {"bars.tabulated_first_mode.modal_mass": -1.0}],
                     TEXT)


# --- the folder of a rerun ----------------------------------------------------------------------
def _args(out, *extra):
    return ["--param", "bar_length=5.28,6.08", "--models", "modal-1", "--speeds", "100", "--out", str(out),
            "--quiet", "--chunk", "1", "--serial", *extra]


def test_a_rerun_refused_after_the_checks_leaves_the_folder_as_it_was(tmp_path, monkeypatch, capsys):
    """A rerun that the engine refuses (e.g. an unreachable --scheduler) or that is interrupted
    keeps sweep.json, counts included, as the last finished run wrote it; so does another sweep
    refused in the same folder. A new sweep refused there writes nothing."""
    from validation.sweep import engine

    out = tmp_path / "out"
    assert cli.cli(_args(out)) == 0
    before = (out / "sweep.json").read_bytes()
    assert json.loads(before)["counts"]["computed"] == 2
    sorted((out / "parts").iterdir())[0].unlink()

    def unreachable(*a, **k):
        raise ValueError("scheduler tcp://127.0.0.1:1: not reachable within 5 s")

    monkeypatch.setattr(engine, "run", unreachable)
    _refused(capsys, _args(out), "not reachable")
    assert (out / "sweep.json").read_bytes() == before
    _refused(capsys, _args(out)[:1] + ["bar_length=5.28"] + _args(out)[2:], "another sweep")
    assert (out / "sweep.json").read_bytes() == before
    monkeypatch.undo()

    def interrupted(tasks, evaluate, store, **kw):  # computes the missing point, then Ctrl-C
        store.write_part(evaluate(next(t for t in tasks if t.key not in store.done_keys())))
        raise KeyboardInterrupt

    monkeypatch.setattr(engine, "run", interrupted)
    assert cli.cli(_args(out)) == 130
    assert capsys.readouterr().err.strip() == "interrupted"
    assert (out / "sweep.json").read_bytes() == before  # the counts stay until new ones are written
    monkeypatch.undo()
    assert cli.cli(_args(out)) == 0
    assert json.loads((out / "sweep.json").read_text())["counts"]["done_before"] == 2
    monkeypatch.setattr(engine, "run", unreachable)
    _refused(capsys, _args(tmp_path / "new"), "not reachable")
    assert not (tmp_path / "new").exists()


def test_no_source_hashing_at_import():
    code = ("import validation.sweep.spec as s, validation.sweep.cli; "
            "print(s.code_version.cache_info().currsize, hasattr(s, 'CODE_VERSION'))")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120,
                       env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["0", "False"]
