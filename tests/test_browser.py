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
    assert cells[0] == "14.096 (+36.81 %)" and cells[2] == "10.303"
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
