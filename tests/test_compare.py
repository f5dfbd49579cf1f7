"""``python -m validation.compare`` for the ABBs–spring case: the page's numbers against the
library (frequencies and damping ratios of the three models, recomputed here), the
attribution's closure against the library's own frequency difference, the full model's
curvature jump at the supports against the one-mode model's continuity; stdout is the JSON;
bad input exits 2 before any work; the output folder is written whole or not at all."""

from __future__ import annotations

import base64
import html
import json
import os
import re
from functools import lru_cache

import numpy as np
import pytest

import models
import reduced
from carriage import atomic
from carriage.cli import run
from carriage.modes import damped_modes, undamped_modes
from carriage.parameters import paper_vehicle
from carriage.shapes import mode_shape, support_curvature
from validation import output
from validation.compare import cli

BENDING = "carriage body bending 1"
HALF_UNIT = 0.5e-4  # frequencies and damping ratios are printed to 4 decimals


@lru_cache(maxsize=None)
def _library():
    """The three models of the case, built here from the library, and their modes."""
    v = paper_vehicle("spring")
    ms = {"paper": reduced.build(v), "enriched": reduced.build(v.like_for_like(), basis="enriched"),
          "full": models.build_linear(v.like_for_like())}
    return v, ms, {k: undamped_modes(m, below_hz=45.0) for k, m in ms.items()}, \
        {k: damped_modes(m) for k, m in ms.items()}


def _html(out):
    return (out / "compare.html").read_text(encoding="utf-8")


def _mode_table(text):
    block = text[text.index("<div id='mode-table'>"):]
    block = block[:block.index("</table>")]
    rows = re.findall(r"<tr>(.*?)</tr>", block)[1:]  # header first
    return [[html.unescape(c) for c in re.findall(r"<td>(.*?)</td>", r)] for r in rows]


@pytest.fixture(scope="module")
def run_ok(compare_run):
    out, p = compare_run
    assert p.returncode == 0, p.stderr[-3000:]
    return out, p


@pytest.mark.slow
def test_stdout_is_the_json_and_nothing_else(run_ok):
    out, p = run_ok
    doc = json.loads(p.stdout)  # the whole of stdout: Exudyn's console output went elsewhere
    assert doc == json.loads((out / "compare.json").read_text())
    assert doc["case"]["vehicle"] == "ABBs–spring"


@pytest.mark.slow
def test_page_frequencies_and_damping_against_the_library(run_ok):
    out, _ = run_ok
    v, ms, und, dam = _library()
    rows = _mode_table(_html(out))
    assert len(rows) == int(np.sum(und["full"].frequency_hz < 30.0))  # every full-model mode < 30 Hz
    for r in rows:
        label = r[0]
        j = und["full"].find(label)
        assert abs(float(r[1]) - und["full"].frequency_hz[j]) <= HALF_UNIT, r
        assert abs(float(r[2]) - dam["full"].damping_ratio[dam["full"].find(label)]) <= HALF_UNIT, r
        for k, col in (("paper", 3), ("enriched", 7)):
            if r[col] == "—":
                continue
            f = float(r[col])
            i = int(np.argmin(np.abs(und[k].frequency_hz - f)))
            assert abs(und[k].frequency_hz[i] - f) <= HALF_UNIT and und[k].labels[i] == label, (k, r)
            zi = dam[k].find(label)
            assert abs(float(r[col + 1]) - dam[k].damping_ratio[zi]) <= HALF_UNIT, (k, r)
            err = 100 * (und[k].frequency_hz[i] / und["full"].frequency_hz[j] - 1)
            assert abs(float(r[col + 2]) - err) <= 0.5e-3 * (1 + 1e-9), (k, r)  # printed to 0.001 %
    bending = next(r for r in rows if r[0] == BENDING)
    assert float(bending[3]) == pytest.approx(14.096, abs=5e-4)  # the paper's model (README)


@pytest.mark.slow
def test_attribution_closes_on_the_library_difference(run_ok):
    """The steps telescope: their sum is f_full − f_paper of the library's own models. Asked
    for: within 0.1 % of the difference; measured: round-off (the same eigenvalues, written at
    full precision), so 1e-9 of it — a step left out (the smallest, discretisation, is 8e-6
    of the difference) fails."""
    out, _ = run_ok
    _, _, und, _ = _library()
    doc = json.loads((out / "compare.json").read_text())
    row = doc["attribution"]["row"]
    total = und["full"].frequency_hz[und["full"].find(BENDING)] - und["paper"].frequency_hz[und["paper"].find(BENDING)]
    parts = sum(s["delta_hz"] for s in row["steps"])
    assert abs(parts - total) < 1e-9 * abs(total), (parts, total)
    assert [s["step"] for s in row["steps"]][2:6] == ["Euler–Bernoulli → Timoshenko", "truncation 1→20",
                                                      "truncation 20→80", "truncation 80→∞ (est.)"]
    # the paper's body gives no shear stiffness: its beams are Euler–Bernoulli, the step is nothing
    assert row["steps"][2]["delta_hz"] == 0.0
    m = re.search(r"closure error (\S+) Hz", _html(out))
    assert m and abs(float(m.group(1))) < 1e-3 * abs(total)


@pytest.mark.slow
def test_curvature_jump_of_the_full_model_against_the_one_mode_model(run_ok):
    """Full model: |κ| outside the supports ~6.9 × inside (the bars' moments); the one-mode
    model: the same on both sides. Both recomputed here from the library's models."""
    out, _ = run_ok
    _, ms, und, _ = _library()
    doc = json.loads((out / "compare.json").read_text())
    page = doc["curvature"]["models"]
    for k in ("full", "paper"):
        i = und[k].find(BENDING)
        s = mode_shape(ms[k], und[k], i)
        lib = support_curvature(ms[k], und[k].shapes[:, i], s.factor)
        np.testing.assert_allclose(page[k]["supports"]["ratio_outside_inside"], lib["ratio_outside_inside"], rtol=1e-9)
    full_ratio = np.array(page["full"]["supports"]["ratio_outside_inside"])
    assert np.all(full_ratio > 5.0), full_ratio  # 6.93 measured
    np.testing.assert_allclose(page["paper"]["supports"]["ratio_outside_inside"], 1.0, atol=1e-6)
    text = _html(out)
    section = text[text.index("<h2 id='curvature'>"):text.index("<h2 id='animation'>")]
    assert f"{full_ratio[0]:.3f}" in section and "1.000" in section


@pytest.mark.slow
def test_every_figure_is_written_and_embedded(run_ok):
    out, _ = run_ok
    files = sorted((out / "figures").iterdir())
    names = {f.name for f in files}
    assert {"mac.png", "curvature_bending1.png", "bending1.gif", "frf.png", "ride.png", "attribution.png"} <= names
    assert any(n.startswith("shape_") for n in names)
    srcs = re.findall(r"src='data:image/(png|gif);base64,([^']+)'", _html(out))
    embedded = {base64.b64decode(b, validate=True) for _, b in srcs}
    assert embedded == {f.read_bytes() for f in files}
    for f in files:
        head = f.read_bytes()[:8]
        assert head.startswith(b"\x89PNG") if f.suffix == ".png" else head.startswith(b"GIF89a")
    # no temporary folder left (the lock file that keeps a second compare out stays, like run_all's)
    assert [p.name for p in out.parent.iterdir() if p.name.startswith(".")] == [f".{out.name}.lock"]


# --- fast: bad input, atomic output, stdout redirection ------------------------------------------
@pytest.mark.parametrize("args, word", [
    (["--below-hz", "0"], "--below-hz"), (["--below-hz", "150"], "--below-hz"), (["--below-hz", "nan"], "--below-hz"),
    (["--kz", "-5"], "kz"), (["--variant", "abb", "--bar-length", "30"], "bar length"),
])
def test_bad_input_exits_2_before_any_work(tmp_path, capsys, monkeypatch, args, word):
    monkeypatch.setattr(cli, "compute", lambda *a, **k: pytest.fail("compute ran on bad input"))
    out = tmp_path / "o"
    assert run(cli.main, [*args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and word in err and "Traceback" not in err
    assert not out.exists()


def test_bad_out_exits_2(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cli, "compute", lambda *a, **k: pytest.fail("compute ran on bad input"))
    f = tmp_path / "file"
    f.write_text("x")
    for out, word in ((f, "not a folder"), ("/proc/x", "cannot write into")):
        assert run(cli.main, ["--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert word in err and "Traceback" not in err


FILES = {"figures/a.png": b"\x89PNG a", "compare.json": b"{}\n", "compare.html": b"<html></html>\n"}


def test_write_new_folder_appears_whole(tmp_path):
    out = tmp_path / "o"
    cli.write(out, FILES)
    assert {str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()} == set(FILES) | {output.MARKER}
    assert sorted(p.name for p in tmp_path.iterdir()) == [".o.lock", "o"]
    assert oct(out.stat().st_mode & 0o777) == oct(0o777 & ~atomic.umask())


def test_write_failing_midway_leaves_nothing(tmp_path, monkeypatch):
    calls = []
    real = atomic.write_bytes

    def flaky(path, data):
        calls.append(path)
        if len(calls) == 2:
            raise OSError("disk full")
        return real(path, data)

    monkeypatch.setattr(atomic, "write_bytes", flaky)
    with pytest.raises(OSError, match="disk full"):
        cli.write(tmp_path / "o", FILES)
    assert [p.name for p in tmp_path.iterdir()] == [".o.lock"]  # neither the folder nor its temporary twin


def test_an_earlier_output_is_replaced_whole(tmp_path):
    """compare's own earlier output (its marker lists its files) is replaced, figures of the
    earlier run that this one does not write included: they were compare's."""
    out = tmp_path / "o"
    cli.write(out, {**FILES, "figures/old.png": b"\x89PNG old"})
    cli.write(out, FILES)
    assert not (out / "figures" / "old.png").exists()
    assert (out / "compare.html").read_bytes() == FILES["compare.html"]


@pytest.mark.parametrize("foreign", ["notes.txt", "figures/mine.png", "figures/trust_map.png"])
def test_a_folder_with_files_compare_did_not_write_is_refused_untouched(tmp_path, foreign):
    """A user's figures, a finished sweep's trust maps, notes: refused, named, never deleted —
    whether the folder holds an earlier compare output or nothing of compare's at all."""
    for earlier in (False, True):
        out = tmp_path / f"o{earlier}"
        if earlier:
            cli.write(out, FILES)
        (out / foreign).parent.mkdir(parents=True, exist_ok=True)
        (out / foreign).write_bytes(b"mine")
        before = sorted((p.relative_to(out), p.read_bytes()) for p in out.rglob("*") if p.is_file())
        with pytest.raises(ValueError, match=re.escape(foreign)):
            cli.write(out, FILES)
        assert sorted((p.relative_to(out), p.read_bytes()) for p in out.rglob("*") if p.is_file()) == before


def test_another_commands_output_is_refused(tmp_path):
    out = tmp_path / "o"
    output.replace(out, {"report.html": b"x"}, "run_all")
    with pytest.raises(ValueError, match="output of 'run_all'"):
        cli.write(out, FILES)


def test_stdout_to_stderr_moves_file_descriptor_1(capfd):
    with cli.stdout_to_stderr():
        os.write(1, b"from C code\n")
        print("from Python")
    print("after")
    cap = capfd.readouterr()
    assert cap.out == "after\n"
    assert "from C code" in cap.err and "from Python" in cap.err


@pytest.mark.slow
def test_a_vehicle_without_traction_rods():
    """Without traction rods the bogies pitch without moving the body or the bars: such modes
    are listed, not drawn (there is no shape along the beams to scale), and the page is made."""
    from carriage.vehicle_file import VEHICLES, load_vehicle
    from validation.compare.compute import compute

    v = load_vehicle(VEHICLES / "regional.toml")[0]
    out = compute(v)
    assert out["shapes_not_moving_the_beams"] and all("bogie pitch" in s for s in out["shapes_not_moving_the_beams"])
    assert {r["label"] for r in out["shapes"]} >= {"carriage body bending 1", "carriage body bounce"}
