"""Track spectra as objects: ORE B176 by name, tabulated spectra from CSV (log–log
interpolation, refused outside their band or when not positive and increasing), used by the
spectral ride values and the random realisations alike."""

from __future__ import annotations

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
    rows = ([f"wavenumber_rad_per_m,psd_m2_per_rad_per_m"] if header else []) + [f"{float(a)!r},{float(b)!r}" for a, b in zip(w, s)]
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
    ("1,1e-6\nx,y\n", r"line 2 'x,y' must be two numbers"),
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
