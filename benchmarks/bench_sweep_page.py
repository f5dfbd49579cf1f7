"""How long a sweep page takes to open in a browser: headless Chromium (Debian's chromium and
chromedriver, through Selenium) loads sweep.html and the page records when every plot is drawn
(`document.documentElement.dataset.drawnMs`, from the first plot's start); the time from the
navigation's start to that moment is the wait of a user. Best of `--repeat` loads (a shared
machine), with the parts: the document parsed (DOMContentLoaded: BokehJS and the data) and the
plots drawn.

Usage: python benchmarks/bench_sweep_page.py DIR_OR_PAGE [--repeat N]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

CHROMEDRIVER = "/usr/bin/chromedriver"


def open_times(page: Path, repeat: int) -> list[tuple[float, float, float]]:
    """[(to drawn [s], DOMContentLoaded [s], drawing [s])] of ``repeat`` loads."""
    import shutil

    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    opts = Options()
    opts.binary_location = shutil.which("chromium") or shutil.which("chromium-browser")
    with tempfile.TemporaryDirectory() as profile:
        for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1300,900",
                    "--disable-background-networking", "--disable-component-update", "--no-first-run",
                    f"--user-data-dir={profile}"):
            opts.add_argument(arg)
        driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
        out = []
        try:
            for _ in range(repeat):
                driver.get(page.resolve().as_uri())
                t0 = time.perf_counter()
                while not driver.execute_script("return document.documentElement.dataset.drawnMs"):
                    if time.perf_counter() - t0 > 60:
                        raise SystemExit("error: the page did not finish drawing within 60 s")
                    time.sleep(0.02)
                done, parsed, drawing = driver.execute_script(
                    "const n = performance.getEntriesByType('navigation')[0];"
                    "return [performance.now(), n.domContentLoadedEventEnd, Number(document.documentElement.dataset.drawnMs)];")
                out.append((done / 1000, parsed / 1000, drawing / 1000))
        finally:
            driver.quit()
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("page", type=Path, help="a sweep folder or its sweep.html")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args(argv)
    page = a.page / "sweep.html" if a.page.is_dir() else a.page
    runs = open_times(page, a.repeat)
    best = min(runs)
    print(f"{page} ({page.stat().st_size / 1e6:.2f} MB): drawn {best[0]:.2f} s after the navigation started "
          f"(parsed {best[1]:.2f} s, plots {best[2]:.2f} s); every load: "
          f"{', '.join(f'{r[0]:.2f}' for r in runs)} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
