"""Hostile input is refused before any work, naming the parameter and its range: overflowing and
complex values, sizes beyond the documented limits (carriage/limits.py), empty output paths,
malformed thresholds files; --json stays JSON when Exudyn warns."""

import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import reduced
import reduced.cli as rcli
import validation.ride as vride
import validation.timedomain as vtd
from carriage import limits
from carriage.frf import track_frf
from carriage.parameters import paper_vehicle
from carriage.ride import spectral_ride
from carriage.validate import array
from validation.checks import THRESHOLDS, load_thresholds

ROOT = Path(__file__).resolve().parents[1]


def _cli(func, argv, capsys):
    try:
        code = func(argv)
    except SystemExit as e:  # argparse's own refusals (types): exit 2 with the usage
        code = e.code
    out, err = capsys.readouterr()
    return code, out, err


# --- B: overflow, complex, sizes ------------------------------------------------------------------
@pytest.mark.parametrize("value", [[1.0, 2j], np.array([1 + 0j]), [True], ["1.5"]])
def test_array_refuses_complex_bool_and_text(value):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the old code dropped the imaginary part with a ComplexWarning
        with pytest.raises(ValueError, match="freq_hz = .* must be an array of real numbers"):
            array("freq_hz", value, "Hz")


def test_frf_refuses_complex_and_huge_frequencies():
    m = reduced.build(paper_vehicle("abb"))
    with pytest.raises(ValueError, match="real numbers"):
        track_frf(m, np.array([1.0, 2.0 + 1j]), speed_kmh=200.0)
    with pytest.raises(ValueError, match=r"freq_hz\[1\] = 5e\+307 Hz must be a finite number in \[0, 100000\]"):
        track_frf(m, np.linspace(0.0, 1e308, 3), speed_kmh=200.0)


@pytest.mark.parametrize("argv, words", [
    (["frf", "--freq", "0:1e308:3"], ["--freq", "100000"]),
    (["frf", "--freq", "0:100:100000000"], ["--freq", "1000000"]),
    (["frf", "--speed", "1e308"], ["speed", "1000"]),
    (["frf", "--csv", ""], ["--csv", "empty"]),
    (["modes", "--body-modes", "5000"], ["body_modes = 5000", "[1, 200]"]),
    (["modes", "--kz", "1e20"], ["kz", "(0, "]),
])
def test_reduced_cli_refuses(argv, words, capsys):
    code, out, err = _cli(rcli.cli, argv, capsys)
    assert code == 2 and out == "" and "Traceback" not in err
    for w in words:
        assert w in err, err


@pytest.mark.parametrize("argv, words", [
    (["--speeds", "0:1e308:1e-300"], ["--speeds", "STOP = 1e308 km/h", "[0, 1000]"]),
    (["--speeds", "0:1000:1e-5"], ["--speeds", "1e+08 speeds", "limit of 10000", "MAX_SPEEDS"]),
    (["--speeds", "1e308"], ["--speeds", "1000"]),
    (["--band", "0.5:1e308"], ["band", "100000"]),
    (["--model", "full", "--K", "1e12"], ["K = kx/k", "or inf"]),
])
def test_ride_cli_refuses_before_building(argv, words, capsys, monkeypatch):
    monkeypatch.setattr(vride, "build_model", lambda args: pytest.fail("built a model"))
    if "--K" in argv:
        monkeypatch.undo()  # the fastening is refused while building, before any ride value
    code, out, err = _cli(lambda a: vride.run(vride.main, a), argv, capsys)
    assert code == 2 and out == "" and "Traceback" not in err
    for w in words:
        assert w in err, err


def test_library_size_limits():
    m = reduced.build(paper_vehicle("none"))
    with pytest.raises(ValueError, match="n_freq"):
        spectral_ride(m, "body-centre", [100.0], n_freq=10**9)
    with pytest.raises(ValueError, match="MAX_SPEEDS"):
        spectral_ride(m, "body-centre", np.zeros(limits.MAX_SPEEDS + 1))
    with pytest.raises(ValueError, match="band_hz"):
        spectral_ride(m, "body-centre", [100.0], band_hz=(0.5, 1e308))
    with pytest.raises(ValueError, match="MAX_FREQUENCIES"):
        track_frf(m, np.zeros(limits.MAX_FREQUENCIES + 1), speed_kmh=100.0)
    with pytest.raises(ValueError, match=r"bar_modes = 1000 must be an integer in \[1, 200\]"):
        reduced.build(paper_vehicle("abb"), 1, 1000)


def test_full_model_size_limits_before_exudyn():
    import models

    with pytest.raises(ValueError, match=r"body_elements = 1000 must be an integer in \[1, 100\]"):
        models.build_linear(paper_vehicle("abb"), 1000)
    with pytest.raises(ValueError, match=r"bar_elements = 65"):
        models.build_linear(paper_vehicle("abb"), None, 65)
    with pytest.raises(ValueError, match="MAX_TIME_STEPS"):
        models.simulate(paper_vehicle("abb"), models.HarmonicProfile(0.001, 20.0), speed_kmh=100.0,
                        duration_s=40.0, step_s=1e-7)


@pytest.mark.parametrize("argv, words", [
    (["--speeds", "100", "0"], ["--speeds", "0 km/h", "(0, 1000]"]),  # the old code simulated 100 km/h first
    (["--speeds", "100", "100"], ["--speeds", "100.0 km/h is given twice"]),
    (["--step", "1e-7"], ["MAX_TIME_STEPS"]),
    (["--record", "1"], ["--record", "1.0 s", "[5, ∞)"]),
    (["--record", "nan"], ["--record", "'nan' is not a number"]),
    (["--discard", "0.5"], ["--discard (at least the fade-in, 1 s) = 0.5 s"]),
    (["--seed", "-1"], ["seed"]),
    (["--realisations", "0"], ["--realisations = 0", "[1, 1000]"]),
    (["--realisations", "2.5"], ["--realisations = '2.5'", "[1, 1000]"]),
    (["--realisations", "1001"], ["--realisations = 1001", "[1, 1000]"]),
    (["--seed", "4294967295", "--realisations", "2"], ["--seed + --realisations − 1", "[0, 4294967295]"]),
    (["--workers", "0"], ["--workers", "≥ 1"]),
    (["--workers", "many"], ["--workers", "whole number"]),
    (["--integration", "rk4"], ["--integration", "rk4"]),
    (["--inputs", "python"], ["--inputs", "python", "pre-step", "symbolic"]),
    (["--out", ""], ["--out", "empty"]),
    (["--out", "/"], ["--out", "folder"]),
    (["--out", "/etc/passwd/x"], ["--out"]),
])
def test_timedomain_cli_checks_everything_before_simulating(argv, words, capsys, monkeypatch):
    monkeypatch.setattr(vtd, "time_vs_spectral", lambda *a, **k: pytest.fail("simulated"))
    code, out, err = _cli(lambda a: vtd.run(vtd.main, a), argv, capsys)
    assert code == 2 and out == "" and "Traceback" not in err
    for w in words:
        assert w in err, err


# --- C: JSON on standard output while Exudyn warns ------------------------------------------------
def _json_stdout(args):
    r = subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=300,
                       env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin", "PYTHONPATH": str(ROOT)})
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout), r.stderr


@pytest.mark.slow
def test_json_outputs_parse_while_exudyn_warns():
    """Standard output of every --json command is one JSON document, whatever Exudyn prints (its
    console goes to standard error: test_exudyn_console_output_goes_to_stderr); the finest mesh."""
    doc, _ = _json_stdout(["-m", "models", "modes", "--body-elements", "100", "--bar-elements", "64", "--json"])
    assert doc["modes"]
    doc, _ = _json_stdout(["-m", "validation.timedomain", "--speeds", "100", "--record", "5", "--discard", "1",
                           "--step", "1e-3", "--json"])
    assert doc["cases"][0]["speed_kmh"] == 100.0
    assert doc["cases"][0]["inputs"] == "pre-step"
    sym, _ = _json_stdout(["-m", "validation.timedomain", "--speeds", "100", "--record", "5", "--discard", "1",
                           "--step", "1e-3", "--inputs", "symbolic", "--json"])
    assert sym["cases"][0]["inputs"] == "symbolic"  # the same run with no Python in the step loop: the same values
    for p, r in sym["cases"][0]["points"].items():
        assert abs(r["rms_time"] / doc["cases"][0]["points"][p]["rms_time"] - 1) < 1e-9, p
    for args in (["-m", "reduced", "modes", "--json"], ["-m", "validation.ride", "--speeds", "0:250:50", "--json"],
                 ["-m", "models", "modes", "--json"]):
        doc, _ = _json_stdout(args)
        assert doc


def test_exudyn_console_output_goes_to_stderr(capfd):
    import exudyn as exu

    from models.console import to_stderr

    with to_stderr():
        exu.Print("exudyn says hello")
        print("python says hello")
    out, err = capfd.readouterr()
    assert "hello" not in out and "exudyn says hello" in err and "python says hello" in err


# --- D: the thresholds file ------------------------------------------------------------------------
SRC = THRESHOLDS.read_text()


@pytest.mark.parametrize("text, words", [
    (SRC + "\n[[[", ["not valid TOML"]),
    (SRC.replace("version = 1", ""), ["version"]),
    (SRC.replace("min_mac = 0.8", "min_maac = 0.8"), ["min_maac", "did you mean 'min_mac'"]),
    (SRC.replace("rms_rel = 0.012", "rms_rel = 1e308"), ["[timedomain] rms_rel = 1e+308", "(0, 1]"]),
    (SRC.replace("min_mac = 0.8", 'min_mac = "0.8"'), ["[pairing] min_mac = '0.8'"]),
    (SRC.replace("frf_rel = 0.02\n", ""), ["[enriched] frf_rel is missing"]),
    (SRC.replace("[mesh]", "[mesch]"), ["[mesch]", "did you mean 'mesh'"]),
    (SRC.replace("body_modes = 80", "body_modes = 80.5"), ["body_modes = 80.5", "integer"]),
    (SRC.replace("frequency_rel = 0.005", "frequency_rel = -0.005", 1), ["[paper] frequency_rel = -0.005"]),
])
def test_thresholds_are_validated_against_the_shipped_schema(tmp_path, text, words):
    p = tmp_path / "t.toml"
    p.write_text(text)
    with pytest.raises(ValueError) as e:
        load_thresholds(p)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_shipped_thresholds_fit_their_schema():
    assert load_thresholds()["pairing"]["min_mac"] == 0.8


def test_run_all_refuses_a_bad_thresholds_file_before_any_study(tmp_path, capsys, monkeypatch):
    import validation.run_all as ra

    monkeypatch.setattr(ra, "run_study", lambda *a: pytest.fail("a study ran"))
    p = tmp_path / "t.toml"
    p.write_text(SRC.replace("min_mac = 0.8", "min_maac = 0.8"))
    code = ra.cli(["--only", "modes", "--out", str(tmp_path / "o"), "--thresholds", str(p)])
    err = capsys.readouterr().err
    assert code == 2 and "min_maac" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


class _HalfBuilt:
    """An object whose constructor Ctrl-C interrupts, its finaliser failing on the missing field
    (as distributed's Future: AttributeError '_cleared' in __del__)."""

    def __init__(self, interrupt: bool):
        if interrupt:
            raise KeyboardInterrupt
        self.other = 1

    def __del__(self):
        self.field


def test_ctrl_c_leaves_one_line_and_other_finaliser_errors_are_still_reported(monkeypatch, capsys):
    """After Ctrl-C a sweep printed 'Exception ignored in: <function Future.__del__ ...>' with a
    traceback: a Future stopped inside its constructor failed in its finaliser. After an
    interrupt such reports are dropped; without one they reach the hook as before."""
    from carriage.cli import run

    seen = []
    monkeypatch.setattr(sys, "unraisablehook", seen.append)
    assert run(lambda argv: _HalfBuilt(True)) == 130
    assert seen == [] and capsys.readouterr().err == "interrupted\n"

    def leaks(argv):
        _HalfBuilt(False)  # its __del__ fails once the object goes, as it does here
        return 0

    monkeypatch.setattr(sys, "unraisablehook", seen.append)
    assert run(leaks) == 0
    assert len(seen) == 1 and isinstance(seen[0].exc_value, AttributeError)
    assert sys.unraisablehook == seen.append  # restored after a command that was not interrupted


def test_after_ctrl_c_a_finaliser_run_at_exit_is_not_reported(monkeypatch):
    """A sweep interrupted while computing printed Future.__del__'s AttributeError as the
    interpreter exited: a library's thread held the half-built Future past the command. After
    an interrupt the hook stays quiet for the rest of the process (which exits with 130)."""
    from carriage.cli import run

    seen, held = [], []
    monkeypatch.setattr(sys, "unraisablehook", seen.append)

    def interrupted(argv):
        obj = _HalfBuilt(False)
        del obj.other  # half-built: its finaliser will fail
        held.append(obj)  # as a library's thread holds it
        raise KeyboardInterrupt

    assert run(interrupted) == 130
    held.clear()  # released later, as at interpreter exit
    assert seen == []
