"""``python -m validation.compare --set NAME=VALUE``: a sweep point's design, built as the sweep
builds it. Every value is taken or refused (exit 2, one line naming --set) before any work; that
the command a sweep page shows opens the sweep row's design is tests/test_browser.py's
test_the_command_of_a_point_opens_the_same_design."""

from __future__ import annotations

import math

import pytest

from carriage.cli import run
from validation.compare import cli


def _vehicle(*sets, vehicle=None):
    argv = [x for s in sets for x in ("--set", s)] + (["--vehicle", vehicle] if vehicle else []) + ["--out", "x"]
    return cli.set_vehicle(cli.parse_args(argv))


def test_set_builds_the_point_of_a_sweep():
    """The paper's vehicle with the values written in, as typed here: bars between supports
    6.88 m apart, the fastening's kz and K, the body's EI from the file key; integrated modal
    values (the tabulated first mode is of the 5.28 m bars)."""
    v = _vehicle("bar_length=6.88", "kz=2e8", "K=inf", "body.bending_stiffness=2.5e9", "bar_diameter=0.15")
    assert v.bars.l == pytest.approx(6.88, rel=1e-12) and v.bars.d == 0.15
    assert v.fastening.kz == 2e8 and math.isinf(v.fastening.K)
    assert v.carriage.EcIc == 2.5e9 and v.modal_values == "integrated"


def test_set_takes_the_vehicle_file(tmp_path):
    text = (cli.Path(__file__).resolve().parents[1] / "vehicles" / "regional.toml").read_text(encoding="utf-8")
    f = tmp_path / "v.toml"
    f.write_text(text, encoding="utf-8")
    from validation.sweep.spec import VehicleBuilder

    assert _vehicle("kz=5e8", vehicle=str(f)) == VehicleBuilder(text, str(f)).vehicle({"kz": 5e8})


@pytest.mark.parametrize("argv, words", [
    (["--set", "kz"], ["--set 'kz' must be NAME=VALUE"]),
    (["--set", "kz="], ["--set 'kz=' must be NAME=VALUE"]),
    (["--set", "colour=1"], ["--set 'colour' is not a sweep parameter"]),
    (["--set", "bar_lenght=6"], ["did you mean 'bar_length'"]),
    (["--set", "kz=abc"], ["--set parameter kz", "'abc'", "not a number"]),
    (["--set", "kz=1,2"], ["one value, not a list"]),
    (["--set", "bar_length=inf"], ["bar_length must be finite", "only K and fastening.longitudinal_ratio"]),
    (["--set", "kz=nan"], ["--set parameter kz"]),
    (["--set", "kz=1e9", "--set", "kz=2e9"], ["--set kz is given twice"]),
    (["--set", "bar_length=30"], ["--set bar_length = 30", "shorter than the body"]),
    (["--set", "bar_diameter=-0.1"], ["--set bar_diameter = -0.1", "bar diameter"]),
    (["--set", "kz=1e9", "--kz", "1e9"], ["not with --kz"]),
    (["--set", "K=5", "--K", "5"], ["not with --K"]),
    (["--set", "K=5", "--bar-length", "6"], ["not with --bar-length"]),
    (["--set", "K=5", "--variant", "spring"], ["not with --variant"]),
    (["--set", "K=5", "--vehicle", "/nonexistent.toml"], ["--vehicle '/nonexistent.toml' cannot be read"]),
])
def test_set_refused_before_any_work(capsys, tmp_path, argv, words):
    out = tmp_path / "out"
    assert run(cli.main, argv + ["--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and "Traceback" not in err[0], err
    for w in words:
        assert w in err[0], (w, err[0])
    assert not out.exists()
