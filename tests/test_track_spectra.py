"""Track spectra as objects: ORE B176 by name, tabulated spectra from CSV (log–log
interpolation, refused outside their band or when not positive and increasing), used by the
spectral ride values and the random realisations alike."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import reduced
from carriage.parameters import paper_vehicle
from carriage.ride import spectral_ride
from carriage.track import OREB176, TabulatedSpectrum, random_track, track_spectrum
from validation import ride as ride_cli

# ORE B176, typed here (docs/model.md §5.1): S = A Ωc² / ((Ω² + Ωr²)(Ω² + Ωc²))
A_LOW, WC, WR = 4.032e-7, 0.8246, 0.0206


def ore_low(w):
    return A_LOW * WC**2 / ((w**2 + WR**2) * (w**2 + WC**2))


def _csv(tmp_path, w, s, header=True, name="track.csv"):
    p = tmp_path / name
    rows = (["wavenumber_rad_per_m,psd_m2_per_rad_per_m"] if header else []) + [f"{float(a)!r},{float(b)!r}" for a, b in zip(w, s)]
    p.write_text("# a tabulated spectrum\n" + "\n".join(rows) + "\n", encoding="utf-8")
    return p


def test_named_spectra():
    w = np.geomspace(1e-3, 50.0, 40)
    np.testing.assert_allclose(track_spectrum("ore-b176-low").psd(w), ore_low(w), rtol=1e-15)
    assert track_spectrum("high").name == "ore-b176-high" and track_spectrum(OREB176("low")) == OREB176("low")
    with pytest.raises(ValueError, match=r"track = 'ore' must be one of ore-b176-low, ore-b176-high or a CSV"):
        track_spectrum("ore")


def test_tabulated_interpolates_log_log(tmp_path):
    """A power law S = C Ω^-n is reproduced exactly by log–log interpolation; ORE B176 sampled at
    400 log-spaced points to within the interpolation bound h²/8 · max|d² ln S / d(ln Ω)²| ≤ h²/8·8
    (the curvature of ln S in ln Ω is at most 8 for two second-order corners)."""
    w = np.geomspace(0.01, 20.0, 30)
    t = TabulatedSpectrum.from_csv(_csv(tmp_path, w, 3e-6 * w**-3.5))
    x = np.geomspace(0.011, 19.0, 97)
    np.testing.assert_allclose(t.psd(x), 3e-6 * x**-3.5, rtol=1e-12)
    t, h = _ore_table(tmp_path)
    x = np.geomspace(0.006, 39.0, 2000)
    err = np.abs(np.log(t.psd(x) / ore_low(x)))
    assert err.max() <= h**2 / 8 * 8, (err.max(), h**2)


def _ore_table(tmp_path):
    w = np.geomspace(0.005, 40.0, 400)
    return TabulatedSpectrum.from_csv(_csv(tmp_path, w, ore_low(w), name="ore.csv")), math.log(w[1] / w[0])


def test_ride_values_from_a_tabulated_spectrum(tmp_path):
    """The paper's model on ORE B176 tabulated at 400 points: the same ride values as on the
    formula, to the interpolation error (measured 2e-5 of the PSD: the same on the values)."""
    t, _ = _ore_table(tmp_path)
    m = reduced.build(paper_vehicle("spring"))
    a = spectral_ride(m, "body-centre", [80.0, 200.0], track=t)
    b = spectral_ride(m, "body-centre", [80.0, 200.0], track="ore-b176-low")
    np.testing.assert_allclose(a.comfort_index, b.comfort_index, rtol=1e-4)
    assert a.track == str(tmp_path / "ore.csv") and b.track == "ore-b176-low"
    # a realisation of it: its variance Σ S ΔΩ (the same for every seed) equals the formula's
    ra = random_track(2000.0, speed_kmh=(80.0, 200.0), track=t, seed=1)
    rb = random_track(2000.0, speed_kmh=(80.0, 200.0), track="ore-b176-low", seed=1)
    assert ra.variance == pytest.approx(rb.variance, rel=1e-4)


def test_asked_outside_its_band(tmp_path):
    w = np.geomspace(0.1, 10.0, 20)
    t = TabulatedSpectrum.from_csv(_csv(tmp_path, w, ore_low(w)))
    with pytest.raises(ValueError, match=r"tabulated for 0.1 to 10 rad/m, not 0.05 to 0.05 rad/m"):
        t.psd([0.05])
    m = reduced.build(paper_vehicle("none"))
    # 0.5 Hz at 200 km/h is Ω = 0.057 rad/m, below the table: refused before any work
    with pytest.raises(ValueError, match=r"tabulated for 0.1 to 10 rad/m, not 0.0565487 to"):
        spectral_ride(m, "body-centre", [100.0, 200.0], track=t)


BAD_FILES = [
    ("2,1e-6\n1,1e-6\n", r"strictly increasing; row 2 has 1.0 rad/m"),
    ("1,1e-6\n2,0\n", r"PSD must be finite and > 0 .*row 2 has 0.0"),
    ("1,1e-6\n2,-1e-7\n", r"row 2 has -1e-07"),
    ("0,1e-6\n2,1e-7\n", r"row 1 has 0.0 rad/m"),
    ("1,1e-6\nx,y\n", r"line 2, column 1: 'x' is not a number"),
    ("1,1e-6\n", r"at least 2 rows"),
    ("", r"no rows"),
]


@pytest.mark.parametrize("text, words", BAD_FILES)
def test_bad_spectrum_files_are_refused(tmp_path, text, words):
    p = tmp_path / "bad.csv"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError, match=words) as e:
        TabulatedSpectrum.from_csv(p)
    assert str(p) in str(e.value)


def test_ride_cli_takes_a_track_file(tmp_path, capsys):
    w = np.geomspace(0.005, 40.0, 400)
    path = _csv(tmp_path, w, ore_low(w))
    assert ride_cli.main(["--track", str(path), "--speeds", "100", "--json", "--variant", "none"]) == 0
    import json

    n_file = json.loads(capsys.readouterr().out)["points"][0]["comfort_index"]
    assert ride_cli.main(["--speeds", "100", "--json", "--variant", "none"]) == 0
    n_ore = json.loads(capsys.readouterr().out)["points"][0]["comfort_index"]
    assert n_file == pytest.approx(n_ore, rel=1e-4)
    bad = tmp_path / "bad.csv"
    bad.write_text("1,1\n0.5,1\n", encoding="utf-8")
    from carriage.cli import run

    assert run(ride_cli.main, ["--track", str(bad)]) == 2
    assert "strictly increasing" in capsys.readouterr().err


# --- what a track file may look like ---------------------------------------------------------------
W4 = [0.01, 0.1, 1.0, 10.0]  # rad/m
S4 = [1e-3, 1e-5, 1e-7, 1e-9]  # m²/(rad/m)
ROWS4 = "0.01,1e-3\n0.1,1e-5\n1,1e-7\n10,1e-9\n"


@pytest.mark.parametrize("text", [
    "\ufeff" + ROWS4,  # a byte-order mark before a row of numbers: the row is data, not a header
    "\ufeffwavenumber_rad_per_m,psd_m2_per_rad_per_m\n" + ROWS4,  # ... and before a header
    "# Ω [rad/m]; S [m²/(rad/m)]\nΩ;S\n0.01;1e−3\n0.1;1e−5\n1;1e−7\n10;1e−9\n",  # '−' (U+2212), ';'
    "wavenumber\tpsd\n" + ROWS4.replace(",", "\t"),  # tab-separated, as spreadsheets save text
])
def test_track_files_read_every_row(tmp_path, text):
    p = tmp_path / "t.csv"
    p.write_text(text, encoding="utf-8")
    t = TabulatedSpectrum.from_csv(p)
    assert t.wavenumber.tolist() == W4 and t.values.tolist() == S4


@pytest.mark.parametrize("mark, encoding", [(b"\xff\xfe", "utf-16-le"), (b"\xfe\xff", "utf-16-be"),
                                           (b"\xff\xfe\0\0", "utf-32-le")])
def test_track_files_in_utf16_with_a_byte_order_mark_are_read(tmp_path, mark, encoding):
    p = tmp_path / "t.csv"
    p.write_bytes(mark + ("wavenumber,psd\n" + ROWS4).encode(encoding))
    t = TabulatedSpectrum.from_csv(p)
    assert t.wavenumber.tolist() == W4 and t.values.tolist() == S4


@pytest.mark.parametrize("data, words", [
    (("1.O, 2e-7\n" + ROWS4).encode(), r"line 1, column 1: '1.O' is not a number"),  # a typo, not a header
    (("0.01,1e-3\n0.1,1e-5,3\n").encode(), r"line 2 '0.1,1e-5,3' must be two numbers"),
    (("wavenumber,psd\n0.01,1e-3\n0.1,nan\n").encode(), r"line 3, column 2: 'nan' is not a number \(nan\)"),
    (("0.01,1e-3\n0.1,1e400\n").encode(), r"line 2, column 2: '1e400' is beyond the largest float"),
    (("wavenumber,psd\n" + ROWS4).encode("utf-16-le"), r"looks like UTF-16-LE without a byte-order mark"),
    (("wavenumber [1/m], PSD [m²/(rad/m)]\n" + ROWS4).encode("latin-1"),
     r"is not UTF-8: byte 0xb2 on line 1 \(Latin-1 or Windows-1252\?\): save it as UTF-8"),
])
def test_track_files_refused_naming_file_line_and_cell(tmp_path, data, words):
    p = tmp_path / "bad.csv"
    p.write_bytes(data)
    with pytest.raises(ValueError, match=words) as e:
        TabulatedSpectrum.from_csv(p)
    assert str(p) in str(e.value)


def test_a_utf16_track_file_on_the_command_line(tmp_path, capsys):
    """The ride and the sweep take a UTF-16 track file as its UTF-8 twin (the sweep reads the text
    again for its tasks); a Latin-1 one is refused in one line naming it."""
    from carriage.cli import run
    from validation.sweep import cli as sweep_cli

    w = np.geomspace(0.005, 40.0, 400)
    utf8 = _csv(tmp_path, w, ore_low(w), name="a.csv")
    utf16 = tmp_path / "b.csv"
    utf16.write_bytes(utf8.read_text(encoding="utf-8").encode("utf-16"))
    values = []
    for path in (utf8, utf16):
        assert ride_cli.main(["--track", str(path), "--speeds", "100", "--json", "--variant", "none"]) == 0
        values.append(json.loads(capsys.readouterr().out)["points"][0]["comfort_index"])
    assert values[0] == values[1]
    out = tmp_path / "sweep"
    assert sweep_cli.cli(["--track", str(utf16), "--param", "K=5", "--models", "modal-1", "--speeds", "100",
                          "--serial", "--quiet", "--out", str(out)]) == 0
    import pandas as pd

    assert pd.read_parquet(out / "results.parquet").error.isna().all()
    latin = tmp_path / "c.csv"
    latin.write_bytes("Ω [1/m],S\n".encode("utf-8").replace("Ω".encode(), b"\xa9") + b"1,1\n2,1\n")
    assert run(ride_cli.main, ["--track", str(latin)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and str(latin) in err and "not UTF-8" in err
