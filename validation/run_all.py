"""``python -m validation.run_all [--quick] [--out DIR] [--jobs N] [--only STUDY …] [--thresholds TOML]``:
the validation harness.

Runs every study (reduced vs paper vs full model), writes DIR/report.html, DIR/figures/*.png
and DIR/results.json atomically (PNGs of an earlier run that this one did not write are
removed from DIR/figures), prints progress and timings to stderr, and exits 1 with a
table of the failed checks when a check of the CI gate fails (2 on bad arguments).
"""

from __future__ import annotations

import os

# One BLAS thread per process: on this 2-core machine threaded OpenBLAS made a dense eig of
# 800×800 ~9× slower (6.1 s vs 0.67 s); parallelism comes from --jobs processes instead.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import platform  # noqa: E402
import sys
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from datetime import datetime, timezone
from pathlib import Path

from carriage import atomic
from .checks import format_table, load_thresholds
from .report import report_html, results_json
from .study import Context, Result
from .summary import headline_and_summary, headline_figure


HEADLINE_FIGURE = "headline"  # figures/headline.png: the report's headline figure


def _studies():
    from .studies import STUDIES

    return STUDIES


def run_study(name: str, ctx: Context) -> Result:
    """Run one study by name; a crash becomes a Result carrying the traceback."""
    from .studies import by_name

    study = by_name(name)
    t0 = time.perf_counter()
    try:
        res = study.func(ctx)
        res.name, res.title = study.name, study.title
    except Exception:
        res = Result(study.name, study.title, error=traceback.format_exc())
    res.seconds = time.perf_counter() - t0
    return res


def parse_args(argv=None):
    ap = argparse.ArgumentParser(prog="python -m validation.run_all", description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="a representative subset (under a minute on 2 cores)")
    ap.add_argument("--out", default="out", metavar="DIR", help="output folder (default ./out)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="N",
                    help="worker processes for independent studies (default: number of CPUs)")
    ap.add_argument("--only", nargs="+", metavar="STUDY", help="run only these studies (names as in the report)")
    ap.add_argument("--thresholds", default=None, metavar="TOML",
                    help="thresholds file (default: the versioned validation/thresholds.toml)")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        raise ValueError(f"--jobs = {args.jobs!r} must be an integer >= 1")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out = {args.out!r} exists and is not a folder")
    names = [s.name for s in _studies()]
    if args.thresholds is not None and not Path(args.thresholds).is_file():
        raise ValueError(f"--thresholds = {args.thresholds!r} is not a file")
    for n in args.only or []:
        if n not in names:
            raise ValueError(f"--only {n!r} must be one of {names}")
    return args


def _log(msg: str):
    print(msg, file=sys.stderr, flush=True)


def run(args) -> int:
    t_start = time.perf_counter()
    thresholds = load_thresholds(args.thresholds) if args.thresholds else load_thresholds()
    ctx = Context(quick=args.quick, thresholds=thresholds)
    studies = [s for s in _studies() if (s.name in args.only if args.only else (s.in_quick or not args.quick))]
    order = {s.name: i for i, s in enumerate(studies)}
    jobs = min(args.jobs, len(studies))
    _log(f"validation: {len(studies)} studies{' (quick subset)' if args.quick else ''} on {jobs} process(es)")
    results: list[Result] = []

    def done(res: Result):
        results.append(res)
        state = "CRASHED" if res.error else ("incomplete" if res.missing else "ok")
        nf = sum(not c.passed for c in res.checks)
        _log(f"[{len(results):2d}/{len(studies)}] {res.name:<14} {res.seconds:7.2f} s  {state}; "
             f"{len(res.figures)} figure(s), {len(res.checks)} check(s), {nf} failed")

    if jobs == 1:
        for s in studies:
            _log(f"  running {s.name} …")
            done(run_study(s.name, ctx))
    else:
        with ProcessPoolExecutor(max_workers=jobs) as ex:
            # longest studies first so that the pool stays busy
            futs = [ex.submit(run_study, s.name, ctx) for s in sorted(studies, key=lambda s: -s.cost)]
            for fut in as_completed(futs):
                done(fut.result())
    results.sort(key=lambda r: order[r.name])

    out = Path(args.out)
    headline, summary = headline_and_summary(results)
    head_png = headline_figure(headline)
    written = set()
    if head_png is not None:
        written.add(atomic.write_bytes(out / "figures" / f"{HEADLINE_FIGURE}.png", head_png).name)
    for r in results:
        for f in r.figures:
            written.add(atomic.write_bytes(out / "figures" / f"{f.name}.png", f.png).name)
    for old in (out / "figures").glob("*.png"):  # figures of an earlier run: not this report's
        if old.name not in written:
            old.unlink()
    meta = {
        "generated_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "quick": bool(args.quick), "jobs": jobs, "thresholds_version": thresholds["version"],
        "thresholds_file": str(args.thresholds or "validation/thresholds.toml"),
        "seconds": time.perf_counter() - t_start,
        "environment": _environment(),
    }
    doc = results_json(results, meta=meta, headline=headline,
                       headline_figure=None if head_png is None else f"figures/{HEADLINE_FIGURE}.png")
    atomic.write_json(out / "results.json", doc)
    atomic.write_text(out / "report.html", report_html(results, doc, summary, head_png))
    _log(f"wrote {out / 'report.html'}, {out / 'results.json'}, {len(written)} figures "
         f"in {doc['seconds']:.1f} s")
    bad = [c for r in results for c in r.checks if not c.passed]
    crashed = [r.name for r in results if r.error]
    for r in results:
        if r.error:
            _log(f"study {r.name} crashed:\n{r.error}")
    if bad:
        print(f"{len(bad)} of {sum(len(r.checks) for r in results)} checks FAILED:", file=sys.stderr)
        print(format_table(bad), file=sys.stderr)
    if bad or crashed:
        return 1
    _log(f"all {sum(len(r.checks) for r in results)} checks passed")
    return 0


def _environment() -> dict:
    import numpy
    import scipy

    import exudyn

    return {"python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
            "exudyn": exudyn.__version__}


def main(argv=None) -> int:
    try:
        args = parse_args(argv)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
