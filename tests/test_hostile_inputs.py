"""Inputs a hostile but realistic user gives the newer surfaces (vehicle check, run_all's track,
the sweep, the design optimiser): each is taken and answered right, or refused before any work
with a message naming what is wrong — never a traceback."""

from __future__ import annotations

import re

import numpy as np
import pytest

from carriage.cli import run
from carriage.parameters import paper_vehicle
from carriage.vehicle_file import PAPER_FILE
from validation import design, run_all, vehicle as vehicle_cli
from validation.sweep import cli as sweep_cli


def _long_bars(tmp_path, length: float):
    """The paper's vehicle file with bars of ``length`` [m], supports symmetric about the centre
    (the tabulated bar values, which hold at 5.28 m only, replaced by the bars' damping ratio)."""
    t = PAPER_FILE.read_text(encoding="utf-8")
    t = re.sub(r"front_support = .*\n", "", t)
    t = re.sub(r"rear_support = .*\n", f"length = {length}\n", t)
    t = t[:t.index("[bars.tabulated_first_mode]")] + t[t.index("[fastening]"):]
    t = t.replace("depth_below_body_axis = 1.2", "damping_ratio = 0.0025\ndepth_below_body_axis = 1.2")
    p = tmp_path / f"bars{length:g}.toml"
    p.write_text(t, encoding="utf-8")
    return p


@pytest.mark.parametrize("length", [16.0, 18.0])
def test_vehicle_check_with_long_bars(tmp_path, capsys, length):
    """Bars of 16 and 18 m (the supports stay between the suspensions, 19 m apart): the bars bend
    at 2–3 Hz, far below the body; the check used to stop its mode search at 4 × the bars'
    frequency and fail with KeyError. It reports the body's bending with the bars and the rule."""
    assert run(vehicle_cli.main, ["check", str(_long_bars(tmp_path, length)), "--json"]) == 0
    import json

    d = json.loads(capsys.readouterr().out)["design_rule"]
    beta = 4.730040744862704
    EI, rho = 210e9 * np.pi * 0.17**4 / 64, 178.18
    assert d["bar_bending_hz"] == pytest.approx((beta / length) ** 2 * np.sqrt(EI / rho) / (2 * np.pi), rel=1e-12)
    assert d["body_bending_with_bars_hz"] > 8.149 and d["met"] is False  # the bars stiffen; far below 2 ×


def test_run_all_refuses_a_track_narrower_than_a_study_needs(tmp_path, capsys, monkeypatch):
    """A tabulated track that covers 0.01–10 rad/m: the ride studies need 2π·100 Hz / 10 km/h =
    226 rad/m. Refused before any study, naming the study and both bands (it used to crash five
    studies with tracebacks and the trust study to report 'within nan %')."""
    monkeypatch.setattr(run_all, "run_study", lambda *a: pytest.fail("a study ran"))
    track = tmp_path / "narrow.csv"
    w = np.geomspace(0.01, 10.0, 50)
    track.write_text("wavenumber_rad_m,psd\n" + "".join(f"{x:.10g},{1e-6 / (1 + x * x):.10g}\n" for x in w))
    assert run_all.cli(["--quick", "--track", str(track), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert re.search(r"covers 0\.01–10 rad/m, but study '[a-z-]+' needs .* rad/m", err), err
    assert "Traceback" not in err and not (tmp_path / "o").exists()


@pytest.mark.parametrize("speeds", ["0.001", "0.05,100"])
def test_sweep_refuses_a_speed_too_slow_for_the_ride_integral(tmp_path, capsys, speeds):
    """Below ~0.093 km/h the integration grid of 0.5–100 Hz would need more than 2e6 points (the
    wheelbase filter's period, 21.56 m of axle spread): refused before any point, not every point
    failing with exit 0."""
    out = tmp_path / "o"
    assert sweep_cli.cli(["--param", "kz=1e8,1e9", "--speeds", speeds, "--out", str(out), "--serial", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "too slow for the ride integral" in err and "at least 0.0927 km/h" in err and not out.exists()


def test_the_same_model_in_two_spellings_is_refused(tmp_path, capsys):
    assert sweep_cli.cli(["--param", "kz=1e8,1e9", "--models", "modal-01,modal-1", "--out", str(tmp_path / "o"),
                          "--serial", "--quiet"]) == 2
    assert "names the model 'modal-1' twice" in capsys.readouterr().err


@pytest.mark.slow
def test_the_optimiser_finds_a_known_better_design_in_its_box():
    """With --kz-bounds 1e7:1e10 the box holds kz = 1e9, where the 2-D search (kz fixed at the
    file's 1e9) finds a design of ~1820 kg; the 3-D search used to return its coarse scan's
    2266 kg. Its answer must be at least as light (to the optimiser's tolerance, 1e-3), and the
    lightest feasible design it evaluated."""
    base, target, speeds = paper_vehicle(), 0.6, [250.0]
    box = dict(length_bounds=(3.0, 12.0), diameter_bounds=(0.10, 0.25))
    two_d = design.lightest_bars(base, target, speeds, **box)
    three_d = design.lightest_bars(base, target, speeds, kz_bounds=(1e7, 1e10), **box)
    assert two_d["feasible_found"] and three_d["feasible_found"]
    assert three_d["enriched"].feasible(target)
    assert three_d["enriched"].mass_kg <= two_d["enriched"].mass_kg * (1 + 1e-3), \
        (three_d["enriched"].as_dict(), two_d["enriched"].as_dict())
    assert all(e.mass_kg >= three_d["enriched"].mass_kg for e in three_d["scan"] if e.feasible(target))


@pytest.mark.parametrize("encoding", ["utf-16", "utf-8-sig", "utf-32"])
def test_a_vehicle_file_saved_as_unicode_text_is_read(tmp_path, encoding):
    """A vehicle file saved by an editor as "Unicode text" (UTF-16/UTF-32 with a byte-order mark)
    or UTF-8 with a mark failed with a codec message naming no file, or as invalid TOML at line 1;
    it is the same vehicle as the UTF-8 file."""
    from carriage.vehicle_file import load_vehicle

    f = tmp_path / "v.toml"
    f.write_text(PAPER_FILE.read_text(encoding="utf-8"), encoding=encoding)
    assert load_vehicle(f)[0] == paper_vehicle()


def test_a_vehicle_file_in_another_encoding_is_refused_naming_the_file(tmp_path, capsys):
    """Latin-1 bytes (an 'é' in a comment) and UTF-16 without a mark: the refusal names the file and
    says to save it as UTF-8, in every command that reads vehicle files."""
    latin = tmp_path / "latin.toml"
    latin.write_bytes(b"# \xe9\n" + PAPER_FILE.read_bytes())
    bare = tmp_path / "bare.toml"
    bare.write_bytes(PAPER_FILE.read_text(encoding="utf-8").encode("utf-16-le"))
    for f, why in ((latin, "is not UTF-8: byte 0xe9 on line 1"), (bare, "looks like UTF-16-LE without a byte-order mark")):
        assert run(vehicle_cli.main, ["check", str(f)]) == 2
        err = capsys.readouterr().err
        assert str(f) in err and why in err and "Traceback" not in err, err
        assert run(run_all.main, ["--quick", "--vehicle", str(f), "--out", str(tmp_path / "o")]) == 2
        err = capsys.readouterr().err
        assert str(f) in err and why in err, err
        assert not (tmp_path / "o").exists()
