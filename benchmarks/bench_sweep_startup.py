"""What a small sweep spends besides computing its points: start-up (imports, checks, the engine)
and drawing (the page), against the points' own time.

The same 12-point sweep (3 bar lengths × 2 kz × 2 K, modal-1, enriched and full at 160 and
250 km/h) is run as a user runs it, `python -m validation.sweep ... --out NEW_DIR` in a fresh
process, with the command's default engine; its wall time is set against the computing time,
the sum of the points' own run times (the table's `seconds`, one per point). The ratio
wall / computing is what a user waits per second of model work (1 would be no overhead; with
2 workers in parallel it could go below 1). `python -c "import validation.sweep.cli"` is timed
apart (the imports before any work). Each is the best of `--repeat` runs (the least disturbed
on a shared machine); the ratio is taken from the same run.

`--root DIR` runs another checkout of the project (e.g. an earlier commit, `git archive` into a
folder); given twice, the two are run in turn, so that before and after are measured the same
way under the same load.

Usage: python benchmarks/bench_sweep_startup.py [--root DIR [--root DIR]] [--repeat N] [-- EXTRA SWEEP ARGS]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SWEEP = ["--param", "bar_length=5.28,6.88,8.48", "--param", "kz=1e8,1e9", "--param", "K=2,5",
         "--models", "modal-1,enriched,full", "--speeds", "160,250", "--quiet"]


def _env(root: Path) -> dict:
    return dict(os.environ, PYTHONPATH=str(root), MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")


def import_seconds(root: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import validation.sweep.cli"], cwd=root, env=_env(root), check=True)
    return time.perf_counter() - t0


def sweep_once(root: Path, extra) -> tuple[float, float, int]:
    """(wall [s], computing [s]: the sum of the points' own times, points) of one run."""
    import pandas as pd

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "sweep"
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "validation.sweep", *SWEEP, *extra, "--out", str(out)], cwd=root,
                       env=_env(root), check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        df = pd.read_parquet(out / "results.parquet")
        per_point = df.groupby("point_key")["seconds"].first()
        return wall, float(per_point.sum()), int(per_point.size)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", type=Path, action="append", default=None,
                    help="a checkout to run (default this one); repeat to compare: the runs are interleaved")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("extra", nargs="*", help="more sweep arguments, after --")
    a = ap.parse_args(argv)
    roots = [r.resolve() for r in (a.root or [ROOT])]
    imports = {r: [] for r in roots}
    runs = {r: [] for r in roots}
    for _ in range(a.repeat):  # interleaved: the machine's load falls on every checkout alike
        for r in roots:
            imports[r].append(import_seconds(r))
            runs[r].append(sweep_once(r, a.extra))
    for r in roots:
        wall, compute, n = min(runs[r])
        print(f"{r}: {n} points; import validation.sweep.cli {min(imports[r]):.2f} s; sweep wall {wall:.2f} s, "
              f"computing {compute:.2f} s, the rest {wall - compute:.2f} s; wall / computing = {wall / compute:.2f} "
              f"(every run, wall/computing: {', '.join(f'{w:.1f}/{c:.1f}' for w, c, _ in runs[r])})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
