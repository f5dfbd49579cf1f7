"""Vehicle files: the paper's file is the paper's vehicle; the second vehicle's values follow
from its file by hand; every class of bad input is refused naming the file and the key; the
check command's numbers against closed forms."""

from __future__ import annotations

import json
import math
import re
from dataclasses import fields, replace
from pathlib import Path

import pytest

from carriage.parameters import Variant, paper_vehicle
from carriage.vehicle_file import PAPER_FILE, SCHEMA, VEHICLES, VehicleFileError, load_vehicle, template
from validation import vehicle as vcli

ROOT = Path(__file__).resolve().parents[1]
BETA1 = 4.730040744862704  # first root of cos x cosh x = 1


def test_paper_file_is_the_papers_vehicle():
    v, meta = load_vehicle(PAPER_FILE)
    p = paper_vehicle()
    for part in ("carriage", "bars", "fastening"):
        for f in fields(getattr(p, part)):
            assert getattr(getattr(v, part), f.name) == getattr(getattr(p, part), f.name), (part, f.name)
    assert (v.variant, v.modal_values, v.jc) == (p.variant, p.modal_values, p.jc) and v == p
    assert meta["name"] == "paper" and meta["illustrative"] is False
    assert template() == PAPER_FILE.read_text(encoding="utf-8")


def test_regional_vehicle_values_by_hand():
    v, meta = load_vehicle(VEHICLES / "regional.toml")
    c, b = v.carriage, v.bars
    assert meta["illustrative"] is True and v.variant is Variant.ABB and v.modal_values == "integrated"
    assert (c.kzc, c.czc, c.kzb, c.czb) == (0.5e6, 15000.0, 1.0e6, 12000.0)  # per spring: half a bogie's
    assert not c.has_traction_rods and c.Jc is None and v.Jc == pytest.approx(28000 * 24.5**2 / 12)
    assert c.ab == 1.25 and c.zeta == 0.02 and b.zeta == 0.003
    # EI from the free-free body's first bending frequency: p1 = (β1/L)² √(EI/ρ)
    rho = 28000 / 24.5
    assert 2 * math.pi * 9.0 == pytest.approx((BETA1 / 24.5) ** 2 * math.sqrt(c.EcIc / rho), rel=1e-12)
    assert b.rho == pytest.approx(7850 * math.pi * 0.16**2 / 4, rel=1e-14)
    assert (b.l1, b.l2) == pytest.approx((24.5 / 2 + 2.5, 24.5 / 2 - 2.5))
    assert v.fastening.kz == 5e8 and v.fastening.K == 5.0


def _write(tmp_path, text: str) -> Path:
    p = tmp_path / "v.toml"
    p.write_text(text, encoding="utf-8")
    return p


def _paper_with(old: str, new: str) -> str:
    text = PAPER_FILE.read_text(encoding="utf-8")
    assert old in text, old
    return text.replace(old, new, 1)


BAD = [
    # (what is changed in the paper's file, the words the message must contain)
    (("mass = 34000.0", "mas = 34000.0"), ["[body] mas", "did you mean 'mass'"]),
    (("mass = 34000.0", "# no mass"), ["missing key [body] mass", "kg"]),
    (("[secondary]", "[secondry]"), ["unknown section [secondry]", "did you mean 'secondary'"]),
    (("mass = 34000.0", 'mass = "34000"'), ["[body] mass = '34000'", "must be a number [kg]"]),
    (("mass = 34000.0", "mass = nan"), ["[body] mass = nan kg", "finite number in (0, ∞)"]),
    (("mass = 34000.0", "mass = inf"), ["[body] mass = inf kg", "finite number in (0, ∞)"]),
    (("mass = 34000.0", "mass = -3.0"), ["[body] mass = -3.0 kg", "finite number in (0, ∞)"]),
    (('longitudinal_ratio = "inf"', "longitudinal_ratio = 0"), ["[fastening] longitudinal_ratio = 0", "(0, ∞]"]),
    (("front_position = 22.7", "front_position = 30.0"), ["[bogies]", "front_position = 30.0", "< [body] length"]),
    (("wheelbase = 2.56", "wheelbase = 9.0"), ["[bogies] wheelbase = 9.0 m", "under the body"]),
    (("front_support = 15.84", "front_support = 24.0"), ["[bars]", "front_support = 24.0", "between the secondary"]),
    (("rear_support = 10.56", "rear_support = 3.7"), ["[bars]", "rear_support = 3.7", "may not coincide"]),
    (("front_support = 15.84", "length = 30.0"), ["[bars] give length", "not both"]),
    (("front_support = 15.84             # m from the body's rear end (l1)\nrear_support = 10.56",
      "length = 20.0\n#"),  # longer than the span between the secondary suspensions
     ["[bars] length = 20.0 m (supports at 3.2 and 23.2 m)", "between the secondary suspensions"]),
    (("modal_stiffness = 88.998e6", "modal_stiffness = 95e6"),
     ["tabulated modal stiffness", "+6.74 %", "deliberate"]),
    (("longitudinal_ratio = \"inf\"", "longitudinal_ratio = \"rigid\""),
     ["[fastening] longitudinal_ratio = 'rigid'", "must be a number"]),
    (("line_density = 178.18", "line_density = 178.18\ndensity = 7850.0"), ["exactly one of density", "line_density"]),
    (("[body]\n", 'colour = "red"\n[body]\n'), ["unknown key colour", "keys of [top level]"]),
]


@pytest.mark.parametrize("change, words", BAD, ids=[w[0] for _, w in BAD])
def test_bad_file_is_refused_naming_the_key(tmp_path, change, words, capsys):
    path = _write(tmp_path, _paper_with(*change))
    with pytest.raises(VehicleFileError) as e:
        load_vehicle(path)
    msg = str(e.value)
    assert msg.startswith(f"{path}:"), msg
    for w in words:
        assert w in msg, (w, msg)
    # the command: exit code 2, one line, no traceback
    assert vcli.main.__module__ == "validation.vehicle"
    code = __import__("carriage.cli", fromlist=["run"]).run(vcli.main, ["check", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("error: ") and "Traceback" not in err and err.count("\n") == 1


def test_not_toml_and_no_file(tmp_path):
    with pytest.raises(VehicleFileError, match=r"not valid TOML"):
        load_vehicle(_write(tmp_path, "mass = = 3"))
    with pytest.raises(VehicleFileError, match=r"cannot be read"):
        load_vehicle(tmp_path / "absent.toml")


def test_tabulated_values_declared_deliberate_are_kept(tmp_path):
    text = _paper_with("modal_stiffness = 88.998e6", "modal_stiffness = 95e6\ndeliberate = true")
    v, _ = load_vehicle(_write(tmp_path, text))
    assert v.carriage.kmc == 95e6 and v.carriage.table_deliberate


def test_a_vehicle_without_bars_and_rods(tmp_path):
    text = PAPER_FILE.read_text(encoding="utf-8")
    for section in ("[bars]", "[bars.tabulated_first_mode]", "[fastening]", "[traction_rods]"):
        a = text.index(section)
        b = text.find("\n[", a + 1)
        text = text[:a] + (text[b + 1:] if b >= 0 else "")
    v, _ = load_vehicle(_write(tmp_path, text))
    assert v.bars is None and v.variant is Variant.NONE and not v.carriage.has_traction_rods


def test_every_key_is_documented():
    doc = (ROOT / "docs" / "vehicle_file.md").read_text(encoding="utf-8")
    for section, keys in SCHEMA.items():
        if section:
            assert f"### `[{section}]`" in doc, section
        for k in keys:
            assert f"| `{k}` |" in doc, (section, k)


def test_check_shows_closed_form_values(capsys):
    """Bars' bending (β1/l)² √(EI/ρ), static deflections: secondary (mc + 2 m_bar)/2 · g / 2kzc,
    primary (total)/4 · g / 2kzb, typed here from the paper's values."""
    assert vcli.main(["check", str(PAPER_FILE), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    EI = 210e9 * math.pi * 0.17**4 / 64
    bar_hz = (BETA1 / 5.28) ** 2 * math.sqrt(EI / 178.18) / (2 * math.pi)
    assert s["bars"]["bending_1_hz"] == pytest.approx(bar_hz, rel=1e-12)
    m_bars = 2 * 178.18 * 5.28
    assert s["masses_kg"]["total"] == pytest.approx(34000 + 6400 + m_bars, rel=1e-12)
    sd = s["static_deflection_m"]
    assert sd["secondary_front_m"] == pytest.approx((34000 + m_bars) / 2 * 9.81 / 1.2e6, rel=1e-9)  # compression
    assert sd["primary_m"] == pytest.approx((34000 + 6400 + m_bars) / 4 * 9.81 / 2.2e6, rel=1e-9)
    d = s["design_rule"]
    # body bending with the bars: the full model's 9.999 Hz (tests/reference_values.toml), the
    # enriched basis within its 0.5 % gate
    assert d["body_bending_with_bars_hz"] == pytest.approx(9.999, rel=0.005)
    assert d["met"] is True and d["ratio"] == pytest.approx(bar_hz / d["body_bending_with_bars_hz"])
    assert s["body"]["free_free_bending_hz"][0] == pytest.approx(
        (BETA1 / 26.4) ** 2 * math.sqrt(3.158e9 / (34000 / 26.4)) / (2 * math.pi), rel=1e-12)


def test_body_sag_without_bars_is_the_beam_on_two_supports(tmp_path):
    """Without bars and traction rods (whose lever hc resists the section's rotation at the
    pivots: 1.5 % less sag with the paper's) the body hangs on two point springs at the pivots:
    its sag at the centre relative to them is that of a uniform beam of span s with overhangs a
    under its weight, w s² (5 s² − 24 a²) / (384 EI)."""
    v = paper_vehicle("none")
    v = replace(v, carriage=replace(v.carriage, kxc=0.0, cxc=0.0))
    sd = vcli.static_deflection(v)
    w, s_, a = 34000 / 26.4 * 9.81, 19.0, 3.7
    sag = w * s_**2 * (5 * s_**2 - 24 * a**2) / (384 * 3.158e9)
    # the FE basis (0.5 m elements, cubic: exact for this quartic field up to its own round-off)
    assert -sd["body_sag_at_centre_m"] == pytest.approx(sag, rel=1e-6)


def test_check_text_output(capsys):
    assert vcli.main(["check", str(VEHICLES / "regional.toml")]) == 0
    out = capsys.readouterr().out
    assert "illustrative values" in out and "traction rods: none" in out
    assert re.search(r"design rule .*: (met|NOT met)", out)


def test_every_command_takes_a_vehicle_file(tmp_path, capsys):
    """The CLIs build the file's vehicle (plumbing: their modes are the library's for that
    vehicle); a bad file or an impossible variant is exit code 2 before any work."""
    import reduced
    from carriage.modes import undamped_modes
    from models import cli as mcli
    from reduced import cli as rcli
    from validation import run_all

    regional = str(VEHICLES / "regional.toml")
    assert rcli.cli(["modes", "--vehicle", regional, "--json"]) == 0
    got = [m["frequency_hz"] for m in json.loads(capsys.readouterr().out)["modes"]]
    want = undamped_modes(reduced.build(load_vehicle(regional)[0])).frequency_hz
    assert got == pytest.approx(list(want), rel=1e-12)
    assert mcli.cli(["modes", "--vehicle", regional, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["modes"]
    no_bars = tmp_path / "nobars.toml"
    text = PAPER_FILE.read_text(encoding="utf-8")
    no_bars.write_text(text[: text.index("[bars]")], encoding="utf-8")
    assert rcli.cli(["modes", "--vehicle", str(no_bars), "--variant", "abb"]) == 2
    assert "variant = 'abb' needs bars" in capsys.readouterr().err
    bad = _write(tmp_path, _paper_with("mass = 34000.0", "mas = 34000.0"))
    for main in (rcli.cli, mcli.cli):
        assert main(["modes", "--vehicle", str(bad)]) == 2
        assert "did you mean 'mass'" in capsys.readouterr().err
    out = tmp_path / "out"
    assert run_all.main(["--vehicle", str(bad), "--out", str(out)]) == 2
    assert "did you mean 'mass'" in capsys.readouterr().err and not out.exists()
