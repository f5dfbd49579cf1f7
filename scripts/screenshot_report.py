"""Open a report.html in headless Chromium and save a screenshot (CI need not run this).

    python scripts/screenshot_report.py [out/report.html] [--png out/report.png] [--height 6000]

Looks for a Chromium-family browser on PATH (chromium, chromium-browser, google-chrome,
google-chrome-stable, or $CHROMIUM); the report is self-contained, so the browser runs with
networking off to prove it needs nothing else.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable", "headless_shell")


def find_browser() -> str:
    env = os.environ.get("CHROMIUM")
    if env and shutil.which(env):
        return shutil.which(env)
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    raise SystemExit("error: no Chromium found on PATH (tried $CHROMIUM, " + ", ".join(CANDIDATES) +
                     "); e.g. apt-get install chromium")


def screenshot(report: Path, png: Path, width: int = 1300, height: int = 6000, timeout: float = 120.0) -> Path:
    if not report.is_file():
        raise SystemExit(f"error: report = {str(report)!r} is not a file")
    browser = find_browser()
    png.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".shot-", suffix=".png", dir=png.parent)
    os.close(fd)
    with tempfile.TemporaryDirectory() as profile:
        cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               f"--user-data-dir={profile}", "--proxy-server=127.0.0.1:9", "--proxy-bypass-list=<-loopback>",
               f"--window-size={width},{height}", f"--screenshot={tmp}", report.resolve().as_uri()]
        try:
            subprocess.run(cmd, check=True, timeout=timeout, capture_output=True)
            if os.path.getsize(tmp) == 0:
                raise SystemExit("error: the browser wrote an empty screenshot")
            os.replace(tmp, png)  # atomic
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    return png


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("report", nargs="?", default="out/report.html")
    ap.add_argument("--png", default=None, help="screenshot path (default: beside the report, report.png)")
    ap.add_argument("--width", type=int, default=1300)
    ap.add_argument("--height", type=int, default=6000)
    a = ap.parse_args(argv)
    report = Path(a.report)
    png = Path(a.png) if a.png else report.with_name("report.png")
    print(screenshot(report, png, a.width, a.height))
    return 0


if __name__ == "__main__":
    sys.exit(main())
