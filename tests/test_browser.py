"""The report and the comparison page in a real browser (headless Chromium through Selenium):
every <img> decodes (naturalWidth > 0) and is drawn to its last row (Chromium shows a
truncated PNG's top part with a valid width; the figures are opaque, so a transparent last
row is a truncated one), every internal link (href="#…") has its target id, and the console
shows no error. A copy with one image broken, one truncated, one link dangling and one
console error shows that each check can fail.

Needs Debian's chromium and chromium-driver (.ci/run installs them); skipped, saying so,
only when they are absent. Selenium talks to /usr/bin/chromedriver directly: its own driver
download cannot reach the internet here.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # a harness run and a browser: ~20 s

ROOT = Path(__file__).resolve().parents[1]
CHROMEDRIVER = "/usr/bin/chromedriver"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# the headline study (the answer) and studies with figures, tables and the summary's sources
STUDIES = ["headline", "modes", "shapes", "attribution", "ride", "enriched-cases"]
SECTIONS = STUDIES[1:]  # the headline is the answer, not a section

if not (CHROMIUM and os.path.exists(CHROMEDRIVER)):
    pytest.skip("Chromium and chromedriver are not installed (apt-get install chromium chromium-driver; "
                ".ci/run installs them)", allow_module_level=True)

from selenium import webdriver  # noqa: E402  (in the test extra)
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    opts = Options()
    opts.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run", "--window-size=1300,900",
                f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("harness-browser") / "out"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-m", "validation.run_all", "--quick", "--only", *STUDIES, "--out", str(out),
                        "--jobs", "2"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    return out


_INSPECT = """
const imgs = Array.from(document.images);
function drawnToTheEnd(i) {  // no transparent pixel in the last row
  const c = document.createElement('canvas');
  c.width = i.naturalWidth; c.height = i.naturalHeight;
  const g = c.getContext('2d');
  g.drawImage(i, 0, 0);
  const p = g.getImageData(0, c.height - 1, c.width, 1).data;
  for (let k = 3; k < p.length; k += 4) { if (p[k] === 0) return false; }
  return true;
}
const broken = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.alt || i.src.slice(0, 60));
const partial = imgs.filter(i => i.naturalWidth > 0 && !drawnToTheEnd(i)).map(i => i.alt || i.src.slice(0, 60));
const links = Array.from(document.querySelectorAll('a[href^="#"]')).map(a => a.getAttribute('href').slice(1));
const dangling = links.filter(id => !document.getElementById(decodeURIComponent(id)));
return {images: imgs.length, broken: broken, partial: partial, links: links.length, dangling: dangling};
"""


def inspect(driver, page: Path) -> dict:
    """Load ``page`` and return {images, broken, links, dangling, errors}: errors are the
    console's SEVERE entries."""
    driver.get_log("browser")  # drop what earlier pages left
    driver.get(page.resolve().as_uri())
    WebDriverWait(driver, 60).until(lambda d: d.execute_script(
        "return document.readyState === 'complete' && Array.from(document.images).every(i => i.complete)"))
    out = driver.execute_script(_INSPECT)
    out["errors"] = [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    return out


def _assert_clean(res: dict, n_img: int, n_links: int):
    assert res["images"] == n_img and res["links"] == n_links, res
    assert res["broken"] == [], res["broken"]
    assert res["partial"] == [], res["partial"]
    assert res["dangling"] == [], res["dangling"]
    assert res["errors"] == [], res["errors"]


def _counts(text: str) -> tuple[int, int]:
    return len(re.findall(r"<img\b", text)), len(re.findall(r"""href=['"]#""", text))


def test_report_renders_in_the_browser(browser, report_dir):
    page = report_dir / "report.html"
    text = page.read_text(encoding="utf-8")
    n_img, n_links = _counts(text)
    assert n_img >= 4 and n_links >= len(SECTIONS) + 2  # headline, attribution, ride, shapes …; the contents
    for sid in ("answer", "gate", "contents", "findings", *SECTIONS, "all-checks"):
        assert f"id='{sid}'" in text
    _assert_clean(inspect(browser, page), n_img, n_links)


def test_report_leads_with_the_answer(report_dir):
    """The headline table first, with the README's body-bending frequencies (ABBs–spring: paper's
    model 14.096 Hz, full model 10.303 Hz, so +36.81 %) and the enriched basis's, then the gate."""
    import json

    text = (report_dir / "report.html").read_text(encoding="utf-8")
    assert text.index("id='answer'") < text.index("class='headline'") < text.index("id='gate'") < \
        text.index("id='contents'") < text.index("id='findings'") < text.index("id='modes'")
    row = re.search(r"<tr><td>ABBs–spring</td>(.*?)</tr>", text[text.index("class='headline'"):]).group(1)
    cells = re.findall(r"<td>(.*?)</td>", row)
    assert cells[0].startswith("14.096 (+36.81 %; estimated 36.8") and cells[2] == "10.303"
    doc = json.loads((report_dir / "results.json").read_text())
    enr = next(r for r in doc["headline"]["table"] if r["variant"] == "ABBs–spring")
    assert cells[1].startswith(f"{enr['body_bending_hz']['enriched']:.3f} (")
    assert doc["headline_figure"] == "figures/headline.png" and (report_dir / "figures" / "headline.png").is_file()


def test_compare_page_renders_in_the_browser(browser, compare_run):
    out, p = compare_run
    assert p.returncode == 0, p.stderr[-3000:]
    page = out / "compare.html"
    n_img, n_links = _counts(page.read_text(encoding="utf-8"))
    assert n_img >= 8 and n_links >= 9
    _assert_clean(inspect(browser, page), n_img, n_links)


def test_the_checks_fail_on_a_broken_image_a_dangling_link_and_a_console_error(browser, report_dir, tmp_path):
    import base64

    text = (report_dir / "report.html").read_text(encoding="utf-8")
    n_img, n_links = _counts(text)
    i = text.index("base64,") + len("base64,")
    broken = text[:i] + "bm90IGFuIGltYWdl" + text[text.index("'", i):]  # "not an image", still valid base64
    j = broken.index("base64,", i + 100) + len("base64,")  # the second image: its first half only
    end = broken.index("'", j)
    half = base64.b64encode(base64.b64decode(broken[j:end])[: (end - j) * 3 // 8]).decode("ascii")
    broken = broken[:j] + half + broken[end:]
    broken = broken.replace("<h2 id='contents'>", "<a href='#nowhere'>dangling</a><h2 id='contents'>", 1)
    broken = broken.replace("</body>", "<script>console.error('deliberate error')</script></body>", 1)
    page = tmp_path / "report.html"
    page.write_text(broken, encoding="utf-8")
    res = inspect(browser, page)
    assert res["images"] == n_img and len(res["broken"]) == 1 and len(res["partial"]) == 1, res
    assert res["dangling"] == ["nowhere"] and res["links"] == n_links + 1, res
    assert any("deliberate error" in e for e in res["errors"]), res["errors"]
    with pytest.raises(AssertionError):
        _assert_clean(res, n_img, n_links + 1)


# --- the sweep page ---------------------------------------------------------------------------------
SWEEP_POINTS = "bar_length,bar_diameter,K\n5.28,0.17,5\n6.88,0.17,inf\n8.48,0.2,inf\n6.08,0.14,2\n"
"""Four designs, two with the paper's rigid fastening K = ∞ (a points file with ∞ made the old
page fail after every point was computed)."""


@pytest.fixture(scope="module")
def sweep_pages(tmp_path_factory):
    """A real sweep of SWEEP_POINTS (modal-1 and full, 160 and 250 km/h, serial) and its page; and
    the page of the same rows without the K = ∞ points: (table, page with ∞, page without)."""
    import pandas as pd

    from validation.sweep import report

    base = tmp_path_factory.mktemp("sweep-page")
    (base / "points.csv").write_text(SWEEP_POINTS, encoding="utf-8")
    out = base / "sweep"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-m", "validation.sweep", "--points", str(base / "points.csv"), "--models",
                        "modal-1,full", "--speeds", "160,250", "--grid", "fast", "--serial", "--quiet", "--out",
                        str(out)], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    table = pd.read_parquet(out / "results.parquet")
    finite = table[table["K"] < float("inf")]
    plain = report.render(finite, base / "finite", manifest=json.loads((out / "sweep.json").read_text()))
    return table, out / "sweep.html", plain


_VIEW = """
function view(name) { let found = null; for (const v of Bokeh.index) { if (v.model && v.model.name === name) found = v; }
  return found; }
function deep(root, sel, out) { for (const e of root.querySelectorAll('*')) { if (e.matches(sel)) out.push(e);
  if (e.shadowRoot) deep(e.shadowRoot, sel, out); } return out; }
"""

_PLOTS = _VIEW + """
const out = {};
for (const name of arguments[0]) {
  const v = view(name), el = document.getElementById(name);
  const canvases = deep(el, 'canvas', []).filter(c => c.width > 0 && c.height > 0);
  let painted = 0;
  for (const c of canvases) { const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    for (let k = 0; k < d.length; k += 4 * 97) if (d[k + 3] && (d[k] < 200 || d[k + 1] < 200 || d[k + 2] < 200)) painted++; }
  const n = v ? v.model.renderers.filter(r => r.data_source && r.data_source.data.i)
                 .reduce((a, r) => a + r.data_source.data.i.length, 0) : -1;
  out[name] = {points: n, canvases: canvases.length, painted: painted,
               caption: document.getElementById(name + '-caption').textContent};
}
return out;
"""

_POINT_AT = _VIEW + """
const v = view(arguments[0]), k = arguments[1];
const r = v.model.renderers.find(r => r.data_source && r.data_source.data.i && r.data_source.data.i.includes(k));
const d = r.data_source.data, j = d.i.indexOf(k);
v.el.scrollIntoView({block: 'center'});
const rect = v.el.getBoundingClientRect();
return {x: rect.left + v.frame.x_scale.compute(d.x[j]), y: rect.top + v.frame.y_scale.compute(d.y[j]), xv: d.x[j]};
"""

_TIPS = _VIEW + "return deep(document, '.sweep-tip', []).filter(e => e.isConnected && e.offsetParent !== null)" \
                ".map(e => e.textContent);"


def _open_sweep(driver, page: Path) -> None:
    driver.get_log("browser")
    driver.get(page.resolve().as_uri())
    WebDriverWait(driver, 60).until(lambda d: d.execute_script("return document.documentElement.dataset.drawnMs"))


def _hover(driver, plot: str, k: int) -> str:
    """Move the mouse onto point ``k`` (its index in the page's data) of ``plot``; the tooltip's text."""
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    at = driver.execute_script(_POINT_AT, plot, k)
    action = ActionBuilder(driver)
    action.pointer_action.move_to_location(int(round(at["x"])), int(round(at["y"])))
    action.perform()
    WebDriverWait(driver, 10).until(lambda d: d.execute_script(_TIPS))
    return " ".join(driver.execute_script(_TIPS))


def _check_sweep_page(driver, page: Path, table) -> dict:
    """Every plot drawn (points in its data and pixels on its canvas), another quantity redraws
    the explorer, a hovered point shows its values and command, the console stays clean."""
    from selenium.webdriver.support.ui import Select

    _open_sweep(driver, page)
    data = json.loads(driver.execute_script("return document.getElementById('sweep-data').textContent"))
    n = data["n_points"]
    plots = driver.execute_script(_PLOTS, ["explorer-plot", "design-plot", "pareto-plot"])
    for name, p in plots.items():
        assert p["points"] == n and p["canvases"] >= 1 and p["painted"] > 20, (name, p)
        assert p["caption"].startswith(f"{n} of {n} points drawn"), (name, p)
    # another quantity: the explorer is drawn again with it
    Select(driver.find_element("id", "explorer-y")).select_by_value("full|comfort_index")
    WebDriverWait(driver, 20).until(lambda d: d.execute_script(
        _VIEW + "const v = view('explorer-plot'); return v && v.model.left[0].axis_label.startsWith("
                "'comfort index N, full')"))
    assert driver.execute_script(_PLOTS, ["explorer-plot"])["explorer-plot"]["points"] == n
    # hovering a point shows its design, its values and the command that opens it
    k = 0
    tip = _hover(driver, "explorer-plot", k)
    row = table[(table["point_key"] == data["points"]["key"][k]) & (table["model"] == "full")
                & (table["speed_kmh"] == 250.0)].iloc[0]
    assert data["points"]["key"][k] in tip and data["points"]["command"][k] in tip, tip
    assert f"bar_length [m]{row['bar_length']:g}" in tip and f"{row['comfort_index']:.5g}" in tip, tip
    errors = [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == [], errors
    return data


def test_sweep_page_draws_redraws_and_shows_a_point(browser, sweep_pages):
    table, _, plain = sweep_pages
    data = _check_sweep_page(browser, plain, table[table["K"] < float("inf")])
    assert data["n_points"] == 2


def test_sweep_page_with_infinite_points(browser, sweep_pages):
    """K = ∞ drawn at a labelled edge of the axis, beyond every finite K, and said in the tooltip;
    the Pareto front of the page is the one maps.pareto finds."""
    from selenium.webdriver.support.ui import Select

    from validation.sweep import maps

    table, page, _ = sweep_pages
    data = _check_sweep_page(browser, page, table)
    assert data["n_points"] == 4
    front = int(browser.execute_script("return document.getElementById('pareto-plot').dataset.front"))
    assert front == sum(maps.pareto(table, 250.0)["front"])
    Select(browser.find_element("id", "explorer-x")).select_by_value("param|K")
    WebDriverWait(browser, 20).until(lambda d: d.execute_script(
        _VIEW + "const v = view('explorer-plot'); return v && v.model.below[0].axis_label.startsWith('fastening ratio K')"))
    k = data["columns"]["param|K"].index("inf")
    labels = browser.execute_script(_VIEW + "return view('explorer-plot').model.center.filter(m => m.text !== undefined)"
                                            ".map(m => m.text);")
    assert "K = ∞" in labels, labels
    at = browser.execute_script(_POINT_AT, "explorer-plot", k)
    assert at["xv"] > max(v for v in data["columns"]["param|K"] if v != "inf")
    tip = _hover(browser, "explorer-plot", k)
    assert "K∞" in tip and data["points"]["key"][k] in tip, tip
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def test_sweep_page_says_why_a_value_is_missing(browser, sweep_pages):
    """The K = 2 design (6.08 m, 0.14 m): modal-1 has no MAC partner of the full model's body
    bending 1 there (tests/test_sweep_core.py shows it by the pairing), so the explorer's default
    colour, modal-1's body bending error, has no value; its tooltip shows "—" and then the row's
    reason (the table's note), as text; a point with the value shows no reason."""
    from validation.sweep import maps

    table, page, _ = sweep_pages
    _open_sweep(browser, page)
    data = json.loads(browser.execute_script("return document.getElementById('sweep-data').textContent"))
    assert data["views"]["explorer"]["colour"] == "modal-1|body_bending_rel_error"
    k = data["columns"]["param|K"].index(2.0)
    row = table[(table["point_key"] == data["points"]["key"][k]) & (table["model"] == "modal-1")].iloc[0]
    assert row["body_bending_rel_error"] != row["body_bending_rel_error"]  # NaN: no value
    reason = maps.note_reasons(row["note"], table.columns)["body_bending_rel_error"]
    assert reason.startswith("no MAC partner of the full model's carriage body bending 1")
    tip = _hover(browser, "explorer-plot", k)
    assert f"— {reason}" in tip and tip.count(reason) == 1, tip
    browser.get(page.resolve().as_uri())  # afresh: another point, with the value
    WebDriverWait(browser, 60).until(lambda d: d.execute_script("return document.documentElement.dataset.drawnMs"))
    j = data["columns"]["param|K"].index(5.0)
    tip = _hover(browser, "explorer-plot", j)
    assert "no MAC partner" not in tip and "—" not in tip, tip
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def test_sweep_page_shows_a_reason_as_text(browser, sweep_pages, tmp_path):
    """A reason holding markup (a model's error message may hold anything) is shown as the
    characters it is: no element made of it, no script run."""
    from validation.sweep import report

    table, page, _ = sweep_pages
    evil = "<b>bold</b> & <img src=x onerror=\"document.title='injected'\"></script>"
    t = table.copy()
    bad = t["note"].fillna("").str.contains("body_bending_rel_error: no MAC")
    t.loc[bad, "note"] = f"body_bending_rel_error: {evil}"
    plain = report.render(t, tmp_path / "evil", manifest=json.loads((page.parent / "sweep.json").read_text()))
    _open_sweep(browser, plain)
    keys = browser.execute_script("return JSON.parse(document.getElementById('sweep-data').textContent).points.key")
    k = keys.index(t.loc[bad, "point_key"].iloc[0])
    tip = _hover(browser, "explorer-plot", k)
    assert f"— {evil}" in tip, tip
    tags = browser.execute_script(_TIPS.replace(".map(e => e.textContent)", ".map(e => e.querySelectorAll('b, img').length)"))
    assert tags == [0] and browser.title != "injected", (tags, browser.title)


def test_the_command_of_a_point_opens_the_same_design(sweep_pages, tmp_path):
    """The command the page shows for the rigid-fastening point, run as written: compare's full
    model has the sweep row's body bending frequency (the same vehicle built the same way, so the
    same number to the last digit)."""
    import shlex

    table, page, _ = sweep_pages
    text = page.read_text(encoding="utf-8")
    data = json.loads(re.search(r'<script type="application/json" id="sweep-data">(.*?)</script>', text, re.S).group(1))
    k = data["columns"]["param|K"].index("inf")
    argv = shlex.split(data["points"]["command"][k])
    assert argv[:3] == ["python", "-m", "validation.compare"]
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, *argv[1:]], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    doc = json.loads(next(tmp_path.glob("compare-*/compare.json")).read_text())
    row = table[(table["point_key"] == data["points"]["key"][k]) & (table["model"] == "full")].iloc[0]
    assert doc["headline"]["body_bending_hz"]["full"] == row["body_bending_hz"]
