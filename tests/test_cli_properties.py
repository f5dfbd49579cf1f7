"""Every CLI, driven in-process with generated (often hostile) arguments: exit 0 with finite,
parseable output, or exit 2 with a one-line message naming a parameter; never a traceback,
never NaN. Heavy work (the Exudyn model, simulations, the studies) is replaced by stubs that
keep every check the real code makes before that work."""

import contextlib
import io
import json
import math
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import models.cli as mcli
import reduced
import reduced.cli as rcli
import validation.ride as vride
import validation.run_all as ra
import validation.timedomain as vtd
from carriage.cli import vehicle_from_args

NUMBERS = st.sampled_from(["1", "0", "-1", "nan", "inf", "-inf", "1e308", "1e-300", "1j", "", "abc", "5",
                           "1e9", "1e12", "1e20", "200", "0.5", "100", "5000", "3", "2.5"])
GRIDS = st.sampled_from(["0.5:100:50", "0:1e308:3", "0:100:100000000", "1:1:1", "5:1:3", "0:10:0", "a:b:c",
                         "0:250:50", "0:1e308:1e-300", "0:1e7:1", "0.5:1e308", "1:2", "0:nan:3", "10"])
SETTINGS = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                           HealthCheck.function_scoped_fixture])
PARAMETER = re.compile(r"kz|K|freq|frequen|speed|band|mode|element|point|record|discard|step|seed|out|csv|"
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


def check(code, out, err, as_json=False):
    assert "Traceback" not in err and "Traceback" not in out
    assert code in (0, 2), (code, err)
    if code == 2:
        last = err.strip().splitlines()[-1]
        assert "error" in last and PARAMETER.search(last), err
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
    argv = vehicle_options(draw) + ["--speeds", *draw(st.lists(NUMBERS, min_size=1, max_size=3))]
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
