"""One syntax of ranges on every command line (carriage.cli.parse_range): START:STOP:STEP has a
step as its third field everywhere, STOP on the grid (and exactly the last value), LO:HI:RATIO:log
a ratio step; a STOP off the grid is refused with the step that gives the count a user may have
meant; the count is checked against the limits before anything is allocated."""

import argparse
import contextlib
import io
import json

import numpy as np
import pytest

import reduced.cli as rcli
import validation.design as design
import validation.ride as vride
import validation.timedomain as vtd
from carriage.cli import parse_range, run
from validation.sweep import cli as sweep_cli
from validation.sweep.spec import parse_param


def _speeds_of(command, monkeypatch, tmp_path, text):
    """The speeds [km/h] each command takes from ``--speeds text`` (its work replaced by a probe
    that records them), or the exit code and message of a refusal."""
    seen = []
    if command == "ride":
        monkeypatch.setattr(vride, "spectral_ride", lambda m, p, speeds, **k: seen.append(list(speeds)) or 1 / 0)
        main, argv = vride.main, ["--variant", "none", "--speeds", text]
    elif command == "design":
        monkeypatch.setattr(design, "lightest_bars", lambda b, t, speeds, **k: seen.append(list(speeds)) or 1 / 0)
        main, argv = design.main, ["--target", "0.6", "--speeds", text]
    elif command == "timedomain":
        monkeypatch.setattr(vtd, "time_vs_spectral", lambda v, speeds, **k: seen.append(list(speeds)) or 1 / 0)
        main, argv = vtd.main, ["--speeds", text]
    else:
        monkeypatch.setattr(sweep_cli.engine, "run", lambda tasks, *a, **k: seen.append(list(tasks[0].speeds)) or 1 / 0)
        main, argv = sweep_cli.main, ["--param", "K=5", "--models", "modal-1", "--speeds", text, "--serial",
                                      "--quiet", "--out", str(tmp_path / "out")]
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = run(main, argv)
        except ZeroDivisionError:  # the probe, after the arguments were taken
            code = None
    return (seen[0] if seen else None), code, err.getvalue()


COMMANDS = ["ride", "design", "timedomain", "sweep"]


@pytest.mark.parametrize("command", COMMANDS)
def test_every_speeds_option_takes_a_step(command, monkeypatch, tmp_path):
    speeds, _, err = _speeds_of(command, monkeypatch, tmp_path, "100:250:50")
    assert speeds == [100.0, 150.0, 200.0, 250.0], err  # typed: 100 + 50 k up to 250
    speeds, _, _ = _speeds_of(command, monkeypatch, tmp_path, "100,160,250")
    assert speeds == [100.0, 160.0, 250.0]


@pytest.mark.parametrize("command", COMMANDS)
def test_every_speeds_option_refuses_a_stop_off_the_grid_with_the_count_hint(command, monkeypatch, tmp_path):
    speeds, code, err = _speeds_of(command, monkeypatch, tmp_path, "100:250:4")
    assert speeds is None and code == 2, err
    line = err.strip().splitlines()[-1]
    assert line.startswith("error: --speeds = '100:250:4': STEP is a step [km/h]: STOP = 250 is not START + k·4")
    assert "the nearest on the grid: 248 and 252" in line and line.endswith("for 4 speeds use 100:250:50")
    assert not (tmp_path / "out").exists()


def test_freq_takes_a_step_and_refuses_the_old_count(tmp_path, capsys):
    path = tmp_path / "frf.csv"
    assert rcli.cli(["frf", "--variant", "none", "--freq", "0.5:100:0.25", "--csv", str(path)]) == 0
    f = np.loadtxt(path, delimiter=",", skiprows=1)[:, 0]
    np.testing.assert_array_equal(f, 0.5 + 0.25 * np.arange(399))  # 0.5 + 0.25 k, k = 0 … 398
    assert f[-1] == 100.0
    capsys.readouterr()
    with pytest.raises(SystemExit):
        rcli.cli(["frf", "--freq", "0.5:100:400"])
    err = capsys.readouterr().err
    assert ("--freq = '0.5:100:400': STEP is a step [Hz]: STOP = 100 is not START + k·400" in err
            and "for 400 points use 0.5:100:0.2493734336" in err), err
    # the hinted step gives the 400 points the old form meant, STOP exactly last
    g = rcli.parse_grid("0.5:100:0.2493734336")
    assert g.size == 400 and g[0] == 0.5 and g[-1] == 100.0


def test_sweep_param_grids():
    assert parse_param("bar_length=3:12:2.25").grid().tolist() == [3.0, 5.25, 7.5, 9.75, 12.0]
    assert parse_param("kz=1e7:1e10:10:log").grid().tolist() == [1e7, 1e8, 1e9, 1e10]  # exact decades
    with pytest.raises(ValueError, match=r"--param bar_length = '3:12:5': STEP is a step \[m\]: STOP = 12 is not "
                                         r"START \+ k·5 .*for 5 values use 3:12:2.25$"):
        parse_param("bar_length=3:12:5")
    with pytest.raises(ValueError, match=r"RATIO is a ratio step: HI = 1e10 is not LO·4\^k .*"
                                         r"for 4 values use 1e7:1e10:10:log$"):
        parse_param("kz=1e7:1e10:4:log")
    assert parse_param("kz=1e7:1e10:log").n is None  # a continuous range (quasi-random samples)


def test_stop_on_the_grid_to_round_off_only():
    """STOP within 1e-9 of a step count (decimal round-off) is on the grid and is the last value;
    1e-7 of 1000 steps (a tenth of a thousandth of a step) is another grid."""
    r = parse_range("--x", "0:0.3:0.1", limit=100)  # 0.3/0.1 = 2.9999999999999996
    assert r.count == 4 and r.values()[-1] == 0.3
    r = parse_range("--x", f"0:{1000 * (1 + 1e-13)!r}:1", limit=10_000)
    assert r.count == 1001 and r.values()[-1] == 1000 * (1 + 1e-13)
    with pytest.raises(ValueError, match="STOP = 1000.0001 is not START"):
        parse_range("--x", "0:1000.0001:1", limit=10_000)
    with pytest.raises(ValueError, match=r"nearest on the grid: 0.9 and 1.2"):
        parse_range("--x", "0:1:0.3", limit=100)
    assert parse_range("--x", "3:3:1", limit=10).values().tolist() == [3.0]  # one value


def test_counts_are_checked_before_allocating(monkeypatch):
    import carriage.cli as ccli

    def no_allocation(*a, **k):
        raise AssertionError("allocated")

    monkeypatch.setattr(ccli.np, "linspace", no_allocation)
    monkeypatch.setattr(ccli.np, "geomspace", no_allocation)
    with pytest.raises(argparse.ArgumentTypeError, match=r"--freq = '0:1e5:1e-6' gives 1e\+11 points, more than "
                                                         r"the limit of 1000000 \(carriage.limits.MAX_FREQUENCIES\)"):
        rcli.parse_grid("0:1e5:1e-6")
    with pytest.raises(ValueError, match=r"gives infinitely many values"):
        parse_range("--x", "-1e308:1e308:1e-300", limit=10)  # the count overflows: refused, not inf
    with pytest.raises(ValueError, match=r"gives 3.01e\+06 values, more than the limit of 1000000"):
        parse_param("kz=1:10:1.0000007655:log")  # a ratio step too fine
    with pytest.raises(ValueError, match=r"1000001 values would exceed the limit of 1000000"):
        parse_param("bar_length=3:12:1000001")  # the count hint says the count is too many


def test_ride_json_speeds_and_band(capsys):
    assert vride.main(["--variant", "none", "--speeds", "0:200:100", "--band", "0.5:80", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [p["speed_kmh"] for p in doc["points"]] == [0.0, 100.0, 200.0]
    for band, words in (("0:10", "--band = '0:10': LO = 0 Hz must be a finite number in (0, 100000] Hz"),
                        ("10:1", "--band = '10:1' must have LO < HI"), ("a:b", "--band = 'a:b': LO 'a' is not a number")):
        assert run(vride.main, ["--band", band]) == 2
        assert words in capsys.readouterr().err


def test_messages_show_plain_numbers():
    """carriage.validate's messages print a numpy scalar as a number (not np.float64(…)) and a huge
    integer shortened (not 400 digits, nor an OverflowError)."""
    from carriage.validate import array, integer, number

    for check, value, want in ((number, np.float64(-1.5), "x = -1.5 m must be"), (number, np.int64(-3), "x = -3 m"),
                               (number, 10**400, "x = 100000…(401 digits) m must be"),
                               (integer, np.float64(2.5), "x = 2.5 must be an integer"),
                               (integer, -(10**400), "x = -100000…(401 digits) must be an integer")):
        with pytest.raises(ValueError) as e:
            check("x", value, "m", low=0.0) if check is number else check("x", value, 0)
        assert str(e.value).startswith(want) and "np." not in str(e.value), str(e.value)
    with pytest.raises(ValueError, match=r"^x\[1\] = -2.0 m must be"):
        array("x", np.array([1.0, -2.0]), "m")
