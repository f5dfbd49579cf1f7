"""``python -m reduced``: output against the library, and bad input (message, exit code 2, no work)."""

import csv
import json
import math
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import reduced
import reduced.cli as rcli
from carriage.frf import track_frf
from carriage.modes import damped_modes, undamped_modes
from carriage.parameters import paper_vehicle

ROOT = Path(__file__).resolve().parents[1]


def run(argv, capsys):
    code = rcli.cli(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_module_entry_point_prints_json_modes():
    r = subprocess.run([sys.executable, "-m", "reduced", "modes", "--variant", "none", "--json"],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    records = json.loads(r.stdout)["modes"]
    ref = undamped_modes(reduced.build(paper_vehicle("none"))).as_records()
    assert [x["label"] for x in records] == [x["label"] for x in ref]
    np.testing.assert_allclose([x["frequency_hz"] for x in records], [x["frequency_hz"] for x in ref], rtol=1e-12)


def test_module_entry_point_bad_input_exits_2():
    r = subprocess.run([sys.executable, "-m", "reduced", "modes", "--kz", "-1"],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert "kz = -1.0 N/m must be a finite number in (0, ∞)" in r.stderr and r.stdout == ""


@pytest.mark.parametrize("damped", [False, True])
def test_modes_json_matches_the_library(damped, capsys):
    argv = ["modes", "--variant", "abb", "--kz", "1e8", "--K", "2", "--body-modes", "2", "--bar-modes", "2", "--json"]
    code, out, _ = run(argv + (["--damped"] if damped else []), capsys)
    assert code == 0
    doc = json.loads(out)
    records = doc["modes"]
    assert set(records[0]) == {"frequency_hz", "damping_ratio", "label", "error_estimate", "reference_hz",
                               "reference_mac"}
    assert doc["error_estimate"]["relative"] is True
    low = [r for r in records if r["frequency_hz"] < 25.0]
    assert low and all(r["error_estimate"] > 0 for r in low)  # every mode below the band has a partner
    bending = next(r for r in records if r["label"] == "carriage body bending 1")
    assert bending["error_estimate"] > 0.05  # two free-free modes: body bending 1 is ~9 % high
    freq = [r["frequency_hz"] for r in records]
    assert freq == sorted(freq)
    m = reduced.build(paper_vehicle("abb", kz=1e8, K=2.0), 2, 2)
    ref = (damped_modes if damped else undamped_modes)(m)
    np.testing.assert_allclose(freq, ref.frequency_hz, rtol=1e-12)
    np.testing.assert_allclose([r["damping_ratio"] for r in records], ref.damping_ratio, atol=1e-12)
    assert tuple(r["label"] for r in records) == ref.labels
    ratios = [r["damping_ratio"] for r in records if r["label"].startswith("carriage body")]
    assert min(ratios) > 0.01 if damped else max(ratios) == 0.0


def test_modes_table(capsys):
    code, out, _ = run(["modes", "--variant", "spring", "--K", "inf", "--basis", "modal"], capsys)
    assert code == 0
    lines = out.strip().splitlines()
    assert "frequency [Hz]" in lines[0] and "label" in lines[0]
    assert len(lines) == 1 + 7  # the ABBs–spring model has 7 coordinates
    rows = {" ".join(ln.split()[3:]): float(ln.split()[1]) for ln in lines[1:]}
    # the paper's 14.10 Hz, printed to 4 significant figures (measured 14.096)
    assert rows["carriage body bending 1"] == pytest.approx(14.10, abs=0.005)
    assert rows["carriage body bounce"] == pytest.approx(1.18, abs=0.005)  # measured 1.178


def test_bar_length_option(capsys):
    code, out, _ = run(["modes", "--bar-length", "8.48", "--json"], capsys)
    assert code == 0
    # --bar-length implies integrated modal values (the tables hold for 5.28 m only)
    v = replace(paper_vehicle("abb"), modal_values="integrated").with_bar_length(8.48)
    ref = undamped_modes(reduced.build(v))
    np.testing.assert_allclose([r["frequency_hz"] for r in json.loads(out)["modes"]], ref.frequency_hz, rtol=1e-12)


def _read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.mark.parametrize("damped", [True, False])
def test_frf_csv_matches_the_library(tmp_path, capsys, damped):
    path = tmp_path / "frf.csv"
    argv = ["frf", "--variant", "abb", "--point", "body-centre", "--point", "bogie1", "--point", "7.5",
            "--point", "bar-centre", "--speed", "160", "--freq", "0.5:60:0.5", "--acceleration", "--csv", str(path)]
    code, out, err = run(argv + ([] if damped else ["--undamped"]), capsys)
    assert code == 0 and out == ""
    assert os.listdir(tmp_path) == ["frf.csv"]  # no temporary file left behind
    header, data = _read_csv(path)
    assert header[0] == "frequency_hz" and header[1].startswith("body-centre_abs") and header[5] == "body x=7.5 m_abs [(m/s2)/m]"
    f = np.linspace(0.5, 60, 120)
    np.testing.assert_allclose(data[:, 0], f, rtol=1e-10)
    m = reduced.build(paper_vehicle("abb"))
    if not damped:
        m = m.undamped()
    H = track_frf(m, f, ["body-centre", "bogie1", 7.5, "bar-centre"], speed_kmh=160.0, acceleration=True).response
    np.testing.assert_allclose(data[:, 1::2], np.abs(H), rtol=1e-8)  # 9 printed digits
    ph = np.degrees(np.angle(H))
    dph = (data[:, 2::2] - ph + 180) % 360 - 180
    assert np.abs(dph).max() < 1e-3
    if not damped:  # --undamped really removed the damping
        H_damped = track_frf(reduced.build(paper_vehicle("abb")), f, speed_kmh=160.0, acceleration=True)
        assert not np.allclose(data[:, 1], H_damped.magnitude[:, 0], rtol=1e-3)


def test_frf_table_defaults(capsys):
    code, out, _ = run(["frf", "--variant", "none"], capsys)
    assert code == 0
    lines = out.strip().splitlines()
    assert lines[0].split()[:2] == ["frequency_hz", "body-centre_abs"]
    assert len(lines) == 1 + 399  # default grid 0.5:100:0.25 Hz: (100 - 0.5)/0.25 + 1 values
    first = np.array(lines[1].split(), dtype=float)
    H = track_frf(reduced.build(paper_vehicle("none")), [0.5], speed_kmh=200.0)["body-centre"][0]
    assert first[0] == 0.5 and first[1] == pytest.approx(abs(H), rel=1e-8)
    assert float(lines[-1].split()[0]) == 100.0


def test_frf_csv_replaces_an_existing_file(tmp_path, capsys):
    path = tmp_path / "out.csv"
    path.write_text("old\n")
    code, _, _ = run(["frf", "--freq", "1:2:0.5", "--csv", str(path)], capsys)
    assert code == 0
    assert "old" not in path.read_text()
    header, data = _read_csv(path)
    assert header[0] == "frequency_hz" and header[1].startswith("body-centre_abs")
    np.testing.assert_array_equal(data[:, 0], [1.0, 1.5, 2.0])


BAD = [
    (["frf", "--freq", "1:2"], "--freq = '1:2' must be START:STOP:STEP"),
    (["frf", "--freq", "a:b:c"], "--freq = 'a:b:c': START 'a' is not a number"),
    (["frf", "--freq", "5:1:10"], "is reversed: it needs START <= STOP"),
    (["frf", "--freq=-1:2:3"], "START = -1 Hz must be a finite number in [0, 100000] Hz"),
    (["frf", "--freq", "0:10:0"], "STEP = 0 Hz must be a finite number in (0, ∞)"),
    (["frf", "--freq", "0:inf:10"], "STOP = inf Hz must be a finite number in [0, 100000] Hz"),
    (["frf", "--freq", "0.5:100:400"], "STOP = 100 is not START + k·400 for a whole k (the nearest on the grid: "
                                       "0.5 and 400.5); for 400 points use 0.5:100:0.2493734336"),
    (["frf", "--freq", "1,2,2"], "--freq: 2.0 Hz is given twice"),
    (["frf", "--speed", "-5"], "--speed = '-5' km/h must be finite and > 0"),
    (["frf", "--speed", "nan"], "--speed = 'nan'"),
    (["frf", "--point", "roof"], "point = 'roof' must be one of body-centre"),
    (["frf", "--point", "30"], "body position xc = 30.0 m must be in [0, 26.4] m"),
    (["frf", "--variant", "spring", "--point", "bar-centre"], "point 'bar-centre' needs bar coordinates"),
    (["frf", "--csv", "/no/such/folder/x.csv"], "does not exist"),
    (["modes", "--kz", "0"], "fastening vertical stiffness kz = 0.0 N/m must be a finite number in (0, ∞)"),
    (["modes", "--kz", "abc"], "--kz"),
    (["modes", "--K", "0"], "K = kx/k = 0.0 must be a number in (0, ∞]"),
    (["modes", "--K", "x"], "K = 'x' must be a number > 0 or 'inf'"),
    (["modes", "--bar-length", "30"], "bar length l = 30.0 m must be shorter than the body"),
    (["modes", "--bar-length", "-2"], "bar length l = -2.0 m must be a finite number in (0, ∞)"),
    (["modes", "--bar-length", "6.08", "--modal-values", "table"], "modal_values = 'table'"),
    (["modes", "--body-modes", "0"], "number of modes = '0' must be an integer >= 1"),
    (["modes", "--bar-modes", "1.5"], "number of modes = '1.5'"),
    (["modes", "--basis", "bogus"], "invalid choice: 'bogus'"),
    (["modes", "--variant", "both"], "invalid choice: 'both'"),
    (["frf", "--damped", "--undamped"], "not allowed with argument"),
    ([], "required"),
]


@pytest.mark.parametrize("argv, message", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_is_refused_before_any_work(argv, message, capsys, monkeypatch, tmp_path):
    def no_work(*a, **k):
        raise AssertionError("the model was built despite bad input")

    monkeypatch.setattr(rcli, "build", no_work)
    monkeypatch.chdir(tmp_path)
    try:
        code = rcli.cli(argv)
    except SystemExit as e:  # argparse's own refusals
        code = e.code
    out, err = capsys.readouterr()
    assert code == 2
    assert message in err, err
    assert out == "" and os.listdir(tmp_path) == []


def test_parse_grid():
    """START:STOP:STEP: START + k·STEP up to STOP, which is exact; a list; one value."""
    np.testing.assert_array_equal(rcli.parse_grid("0.5:100:0.25"), 0.5 + 0.25 * np.arange(399))
    np.testing.assert_array_equal(rcli.parse_grid("3:3:1"), [3.0])
    g = rcli.parse_grid("0:1:0.1")  # 0.1 is not exact in binary: STOP is still on the grid, and last
    assert g.size == 11 and g[-1] == 1.0 and math.isclose(g[1], 0.1)
    np.testing.assert_array_equal(rcli.parse_grid("5,1.5,2"), [5.0, 1.5, 2.0])
    np.testing.assert_array_equal(rcli.parse_grid("1e−1:0.3:0.1"), [0.1, 0.2, 0.3])  # U+2212 is a minus


def test_basis_choices_come_from_the_library():
    assert list(reduced.BASES) == ["modal", "enriched", "fe"]
    parser = rcli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name in ("modes", "frf"):
        basis = next(a for a in sub.choices[name]._actions if a.dest == "basis")
        assert tuple(basis.choices) == tuple(reduced.BASES) and basis.default == "modal"


def test_frf_json_carries_an_error_estimate_per_point(capsys):
    """frf --json: per point the magnitude and an error_estimate of the FRF norm, larger for the
    one-mode model than for the enriched basis (its body bending is 30 % off: the estimate says so)."""
    argv = ["frf", "--json", "--freq", "0.5:30:0.05", "--point", "body-centre", "--point", "bogie1"]
    code, out, _ = run(argv, capsys)
    assert code == 0
    modal = json.loads(out)
    code, out, _ = run(argv + ["--basis", "enriched"], capsys)
    enriched = json.loads(out)
    for doc in (modal, enriched):
        assert [p["label"] for p in doc["points"]] == ["body-centre", "bogie1"]
        assert len(doc["points"][0]["magnitude"]) == len(doc["freq_hz"]) == 591
    e_modal = [p["error_estimate"] for p in modal["points"]]
    e_enriched = [p["error_estimate"] for p in enriched["points"]]
    assert all(m > 0.03 for m in e_modal) and all(0 < e < 0.03 for e in e_enriched)
    code, out, _ = run(argv + ["--basis", "fe"], capsys)
    assert code == 0 and json.loads(out)["points"][0]["error_estimate"] is None


@pytest.mark.parametrize("basis, modes", [("modal", 1), ("enriched", None)])
def test_frf_json_estimate_is_the_case_evaluations(capsys, basis, modes):
    """`frf --json` on the metric grid gives the FRF-norm estimate the harness gives the same model
    (validation.evaluation, the sweep, compare): both take body bending's axial share. The CLI took
    the largest share of any mode and gave 0.0082 for the enriched basis where the harness gives
    0.0021 (actual error against the full model: 0.0011)."""
    from validation.evaluation import Case, evaluate
    from validation.registry import ModelSpec

    code, out, _ = run(["frf", "--variant", "abb", "--basis", basis, "--json", "--freq", "0.5:30:0.01",
                        "--speed", "200"], capsys)
    assert code == 0
    cli_estimate = json.loads(out)["points"][0]["error_estimate"]
    spec = ModelSpec(basis, modes, modal_values=None, jc=None)  # the vehicle's own choices, as the CLI builds it
    case = Case(paper_vehicle("abb"), (spec,), reference=None, frf_speeds_kmh=(200.0,), estimates=True)
    harness = float(evaluate(case).estimates[spec.name].frf_error[0, 0])
    assert cli_estimate == pytest.approx(harness, rel=1e-9)  # same matrices and grid: round-off only
