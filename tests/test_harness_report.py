"""End-to-end: `python -m validation.run_all` on a few studies writes a self-contained
report.html, decodable figures and a results.json with the documented checks; a failing
check makes the command exit non-zero with a table of the failures; bad options exit 2."""

from __future__ import annotations

import base64
import json
import os
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # runs the harness end to end (a few seconds a run)

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ["modes", "fig3", "fig8"]  # reduced and full model, a few seconds
PNG = b"\x89PNG\r\n\x1a\n"


def _run(*args, cwd=None):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "validation.run_all", *args], cwd=cwd or ROOT, env=env,
                          capture_output=True, text=True, timeout=300)


class _Refs(HTMLParser):
    """Every URL-bearing attribute and every tag."""

    def __init__(self):
        super().__init__()
        self.urls, self.tags, self.imgs = [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        for k, v in attrs:
            if k in ("src", "href", "data", "poster", "srcset", "action") and v is not None:
                self.urls.append((tag, k, v))
            if tag == "img" and k == "src":
                self.imgs.append(v)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("harness") / "out"
    p = _run("--only", *STUDIES, "--out", str(out), "--jobs", "2")
    return out, p


def test_run_succeeds_and_reports_progress(run_dir):
    out, p = run_dir
    assert p.returncode == 0, p.stderr
    for s in STUDIES:
        assert f"] {s}" in p.stderr  # progress line per study with its time
    assert "all" in p.stderr and "checks passed" in p.stderr


def test_report_is_self_contained(run_dir):
    out, _ = run_dir
    text = (out / "report.html").read_text(encoding="utf-8")
    refs = _Refs()
    refs.feed(text)
    assert "link" not in refs.tags and "script" not in refs.tags and "iframe" not in refs.tags
    assert "url(" not in text and "@import" not in text  # no external CSS resources
    figs = sorted((out / "figures").glob("*.png"))
    assert len(refs.imgs) == len(figs) >= 2
    for tag, attr, url in refs.urls:
        assert url.startswith("data:image/png;base64,") or url.startswith("#"), (tag, attr, url[:60])
    disk = {f.read_bytes() for f in figs}
    for src in refs.imgs:
        data = base64.b64decode(src.split(",", 1)[1], validate=True)
        assert data.startswith(PNG) and data in disk  # each embedded figure is one written to figures/


def test_results_json_schema(run_dir):
    out, _ = run_dir
    doc = json.loads((out / "results.json").read_text())
    for key in ("schema_version", "generated_utc", "passed", "checks", "studies", "headline", "missing", "seconds"):
        assert key in doc
    assert doc["checks"]
    for c in doc["checks"]:
        assert {"name", "value", "limit", "passed"} <= set(c)
        assert isinstance(c["passed"], bool)
        if c["value"] is None:  # absent or non-finite data never passes
            assert c["passed"] is False, c
        elif c["kind"] == "max":
            assert (c["value"] <= c["limit"]) == c["passed"], c
        else:
            assert c["kind"] == "min", c
            assert (c["value"] >= c["limit"]) == c["passed"], c
    assert doc["passed"] == all(c["passed"] for c in doc["checks"])
    names = [s["name"] for s in doc["studies"]]
    assert names == STUDIES
    for s in doc["studies"]:
        assert s["seconds"] > 0
        for f in s["figures"]:
            assert (out / f).is_file()


def test_failing_check_exits_nonzero_with_a_table(tmp_path):
    src = (ROOT / "validation" / "thresholds.toml").read_text()
    strict = src.replace("frequency_rel = 0.005", "frequency_rel = 1e-12", 1)  # [paper] is the first
    assert strict != src
    th = tmp_path / "strict.toml"
    th.write_text(strict)
    p = _run("--only", "modes", "--out", str(tmp_path / "o"), "--jobs", "1", "--thresholds", str(th))
    assert p.returncode == 1
    assert "checks FAILED" in p.stderr and "reduced vs paper" in p.stderr
    doc = json.loads((tmp_path / "o" / "results.json").read_text())
    assert doc["passed"] is False and any(not c["passed"] for c in doc["checks"])


@pytest.mark.parametrize("args, word", [(["--jobs", "0"], "--jobs"), (["--only", "nope"], "--only")])
def test_bad_options_exit_2_naming_the_option(tmp_path, args, word):
    p = _run(*args, "--out", str(tmp_path / "o"))
    assert p.returncode == 2 and word in p.stderr
    assert not (tmp_path / "o").exists()  # refused before any work
