"""run_all's output folder: checked before any study, replaced whole or not at all (an
interrupted run leaves the previous output byte-identical), one run at a time, Ctrl-C within
2 s with one line and exit 130."""

import fcntl
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import validation.run_all as ra
from validation import output

ROOT = Path(__file__).resolve().parents[1]


def _snapshot(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _fake_output(out: Path):
    """An earlier run_all output (its marker lists its files)."""
    output.replace(out, {"results.json": b'{"old": true}\n', "report.html": b"<p>old</p>\n",
                         "figures/old.png": b"\x89PNG old"}, "run_all")


@pytest.mark.parametrize("out, word", [("", "empty string"), ("/etc/passwd/x", "is not a folder"), ("/", "root")])
def test_bad_out_is_refused_before_any_study(out, word, capsys, monkeypatch):
    monkeypatch.setattr(ra, "run_study", lambda *a: pytest.fail("a study ran"))
    assert ra.cli(["--only", "modes", "--out", out]) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err


def test_a_folder_with_other_files_is_not_replaced(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(ra, "run_study", lambda *a: pytest.fail("a study ran"))
    (tmp_path / "notes.txt").write_text("mine")
    assert ra.cli(["--only", "modes", "--out", str(tmp_path)]) == 2
    assert "notes.txt" in capsys.readouterr().err and (tmp_path / "notes.txt").read_text() == "mine"


@pytest.mark.parametrize("earlier", [False, True], ids=["figures only", "an earlier output"])
def test_a_users_figures_are_never_replaced(tmp_path, capsys, monkeypatch, earlier):
    """A folder holding only figures/ with the user's own files (or an earlier run_all output
    into whose figures/ the user put one) is refused before any study, the files untouched."""
    monkeypatch.setattr(ra, "run_study", lambda *a: pytest.fail("a study ran"))
    out = tmp_path / "out"
    if earlier:
        _fake_output(out)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    (out / "figures" / "my_plot.png").write_bytes(b"mine")
    before = _snapshot(out)
    assert ra.cli(["--only", "modes", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "figures/my_plot.png" in err and "Traceback" not in err
    assert _snapshot(out) == before


def test_an_unwritable_place_is_refused_before_any_study(capsys, monkeypatch):
    monkeypatch.setattr(ra, "run_study", lambda *a: pytest.fail("a study ran"))
    assert ra.cli(["--only", "modes", "--out", "/proc/x"]) == 2
    err = capsys.readouterr().err
    assert "cannot write into '/proc'" in err and "Traceback" not in err


def test_a_second_run_into_the_same_folder_refuses(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(ra, "run_study", lambda *a: pytest.fail("a study ran"))
    out = tmp_path / "out"
    fd = os.open(tmp_path / ".out.lock", os.O_RDWR | os.O_CREAT)
    fcntl.flock(fd, fcntl.LOCK_EX)  # as a running run_all holds it
    try:
        assert ra.cli(["--only", "modes", "--out", str(out), "--jobs", "1"]) == 2
    finally:
        os.close(fd)
    err = capsys.readouterr().err
    assert "another run_all" in err and "Traceback" not in err and not out.exists()


def test_output_is_swapped_in_whole(tmp_path, monkeypatch):
    """A failure while writing the new output leaves the old one; success replaces every file
    (the old figure is gone) and leaves no temporary folder."""
    from validation.study import Result

    out = tmp_path / "out"
    _fake_output(out)
    before = _snapshot(out)
    monkeypatch.setattr(ra, "run_study", lambda name, ctx: Result(name, name))
    monkeypatch.setattr(ra, "_environment", lambda: {})

    def broken(*a, **k):
        raise KeyboardInterrupt  # as a Ctrl-C between results.json and report.html

    import validation.report as report

    real = report.report_html
    monkeypatch.setattr(report, "report_html", broken)
    with pytest.raises(KeyboardInterrupt):
        ra.main(["--only", "fig8", "--out", str(out), "--jobs", "1"])
    assert _snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.lock", "out"]
    monkeypatch.setattr(report, "report_html", real)
    assert ra.main(["--only", "fig8", "--out", str(out), "--jobs", "1"]) == 0
    after = _snapshot(out)
    assert set(after) == {"results.json", "report.html", output.MARKER} and b'"old"' not in after["results.json"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.lock", "out"]


@pytest.mark.slow
def test_sigint_stops_within_2_s_and_leaves_the_previous_output(tmp_path):
    out = tmp_path / "out"
    _fake_output(out)
    before = _snapshot(out)
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    p = subprocess.Popen([sys.executable, "-m", "validation.run_all", "--quick", "--out", str(out), "--jobs", "2"],
                         cwd=ROOT, env=env, stderr=subprocess.PIPE, text=True)
    try:
        while "studies" not in p.stderr.readline():  # the pool has started
            assert p.poll() is None
        time.sleep(1.0)  # the workers are inside their studies
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        rest = p.stderr.read()
        code = p.wait(timeout=10)
        elapsed = time.monotonic() - t0
    finally:
        if p.poll() is None:
            p.kill()
    assert code == 130 and elapsed < 2.0, (code, elapsed, rest)
    assert rest.strip().splitlines()[-1] == "interrupted" and "Traceback" not in rest, rest
    assert _snapshot(out) == before  # byte for byte
    assert sorted(x.name for x in tmp_path.iterdir()) == [".out.lock", "out"]
    time.sleep(0.5)
    left = [d for d in os.listdir("/proc") if d.isdigit() and str(out) in _cmdline(d)]
    assert not left, "worker processes left running"


def _cmdline(pid: str) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
    except OSError:
        return ""
