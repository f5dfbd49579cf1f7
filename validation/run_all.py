"""``python -m validation.run_all [--quick] [--out DIR] [--jobs N] [--only STUDY …] [--thresholds TOML]
[--vehicle FILE] [--track NAME|FILE]``: the validation harness.

Runs every study (reduced vs paper vs full model), writes DIR/report.html, DIR/figures/*.png
and DIR/results.json, prints progress and timings to stderr, and exits 1 with a table of the
failed checks when a check of the CI gate fails (2 on bad arguments, 130 on Ctrl-C).

Every argument, the thresholds file, the track's band against every study's needs and the
output folder are checked before the first study. DIR must be new, empty or an earlier output of
run_all (validation.output: nothing else is ever deleted); the output is built beside it and
swapped in whole, so DIR holds the whole previous output or the whole new one, and an
interrupted run leaves it as it was; a second run into the same DIR is refused while one runs.

Run as a program, it gives every process one BLAS thread (threaded BLAS on shared cores slows
the dense eigen-solutions down; parallelism comes from --jobs processes); imported, it sets
nothing.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import platform
import signal
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from datetime import datetime, timezone
from pathlib import Path

COMMAND = "run_all"
BLAS_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _studies():
    from .studies import STUDIES

    return STUDIES


def run_study(name: str, ctx):
    """Run one study by name (in a worker process or this one); a crash becomes a Result."""
    from .studies import by_name
    from .study import run

    return run(by_name(name), ctx)


def parse_args(argv=None):
    from . import output
    from .catalogue import Catalogue
    from .checks import load_thresholds
    from models.builder import check_shear

    from .study import check_track

    ap = argparse.ArgumentParser(prog="python -m validation.run_all", description=__doc__.split("\n\n")[1])
    ap.add_argument("--quick", action="store_true", help="a representative subset (about a minute on 2 cores)")
    ap.add_argument("--out", default="out", metavar="DIR", help="output folder (default ./out)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="N",
                    help="worker processes for independent studies (default: number of CPUs)")
    ap.add_argument("--only", nargs="+", metavar="STUDY", help="run only these studies (names as in the report)")
    ap.add_argument("--thresholds", default=None, metavar="TOML",
                    help="thresholds file (default: the versioned validation/thresholds.toml)")
    ap.add_argument("--vehicle", default=None, metavar="FILE",
                    help="vehicle file (default vehicles/paper.toml); the paper's figures and reported values "
                         "apply only to the paper's vehicle, every other study to any")
    ap.add_argument("--track", default="ore-b176-low", metavar="NAME|FILE",
                    help="track spectrum: ore-b176-low (default), ore-b176-high, or a CSV file of wavenumber "
                         "[rad/m], one-sided PSD [m²/(rad/m)]")
    args = ap.parse_args(argv)
    names = [s.name for s in _studies()]
    for n in args.only or []:
        if n not in names:
            raise ValueError(f"--only {n!r} must be one of {names}")
    if not 1 <= args.jobs <= max(1, os.cpu_count() or 1):
        raise ValueError(f"--jobs = {args.jobs!r} must be an integer in [1, {os.cpu_count() or 1}] (the CPUs of this "
                         "machine: a study runs single-threaded)")
    if args.thresholds is not None and not Path(args.thresholds).is_file():
        raise ValueError(f"--thresholds = {args.thresholds!r} is not a file")
    args.thresholds_data = load_thresholds(args.thresholds) if args.thresholds else load_thresholds()
    args.catalogue = Catalogue.from_files(args.vehicle, args.track)
    check_shear(args.catalogue.vehicle)  # every study compares with the full model: before any work
    args.studies = selected(args, args.catalogue)
    check_track(args.catalogue, args.studies, args.quick)
    args.out_path = output.check(args.out, COMMAND)
    return args


def selected(args, catalogue) -> list:
    """The studies of this run (--only, --quick) that apply to the catalogue's vehicle."""
    chosen = [s for s in _studies() if (s.name in args.only if args.only else (s.in_quick or not args.quick))]
    return [s for s in chosen if s.applies(catalogue)]


def _worker_init():
    """Workers leave Ctrl-C to the main process, which terminates them."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_pool(studies, ctx, jobs, done):
    ex = ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init)
    try:
        # longest studies first so that the pool stays busy
        futs = [ex.submit(run_study, s.name, ctx) for s in sorted(studies, key=lambda s: -s.cost)]
        for fut in as_completed(futs):
            done(fut.result())
    except BaseException:  # Ctrl-C (or a broken pool): stop the workers now, not after their studies
        for proc in list((getattr(ex, "_processes", None) or {}).values()):
            with contextlib.suppress(Exception):
                proc.terminate()
        ex.shutdown(wait=False)
        raise
    ex.shutdown()


def _log(msg: str):
    print(msg, file=sys.stderr, flush=True)


def run(args) -> int:
    """Run the studies and write the output (the lock held throughout)."""
    from . import output

    out = getattr(args, "out_path", None) or output.check(args.out, COMMAND)
    with output.lock(out, COMMAND):
        return _run(args, out)


def _run_studies(studies, ctx, jobs, interrupt=None) -> list:
    results = []

    def done(res):
        results.append(res)
        state = "CRASHED" if res.error else ("incomplete" if res.missing else "ok")
        nf = sum(not c.passed for c in res.checks)
        _log(f"[{len(results):2d}/{len(studies)}] {res.name:<14} {res.seconds:7.2f} s  {state}; "
             f"{len(res.figures)} figure(s), {len(res.checks)} check(s), {nf} failed")

    if jobs == 1:
        for s in studies:
            _log(f"  running {s.name} …")
            done(run_study(s.name, ctx))
            if interrupt is not None and interrupt.seen:  # a Ctrl-C that C code turned into an error
                raise KeyboardInterrupt
    else:
        _run_pool(studies, ctx, jobs, done)
    order = {s.name: i for i, s in enumerate(studies)}
    return sorted(results, key=lambda r: order[r.name])


def _run(args, out: Path) -> int:
    from .checks import format_table
    from .study import Context

    t_start = time.perf_counter()
    cat = args.catalogue
    ctx = Context(quick=args.quick, thresholds=args.thresholds_data, catalogue=cat)
    studies = args.studies
    skipped = [s.name for s in _studies() if (s.name in args.only if args.only else (s.in_quick or not args.quick))
               and not s.applies(cat)]
    if skipped:
        _log(f"vehicle {cat.name}: not applicable ({'paper only' if not cat.paper else 'needs bars'}): "
             + ", ".join(skipped))
    jobs = max(1, min(args.jobs, len(studies)))
    _log(f"validation: {len(studies)} studies{' (quick subset)' if args.quick else ''} on {jobs} process(es)")
    results = _run_studies(studies, ctx, jobs, getattr(args, "interrupt", None))
    doc = _write_output(out, args, results, jobs, t_start, skipped)
    _log(f"wrote {out / 'report.html'}, {out / 'results.json'}, {sum(len(r.figures) for r in results)} figures "
         f"in {doc['seconds']:.1f} s")
    bad = [c for r in results for c in r.checks if not c.passed]
    for r in results:
        if r.error:
            _log(f"study {r.name} crashed:\n{r.error}")
    if bad:
        print(f"{len(bad)} of {sum(len(r.checks) for r in results)} checks FAILED:", file=sys.stderr)
        print(format_table(bad), file=sys.stderr)
    if bad or any(r.error for r in results):
        return 1
    _log(f"all {sum(len(r.checks) for r in results)} checks passed")
    return 0


def _write_output(out: Path, args, results, jobs, t_start, skipped) -> dict:
    """figures/*.png, results.json and report.html, swapped into ``out`` whole."""
    from carriage.atomic import json_bytes

    from . import output
    from .report import ANSWER, report_html, results_json
    from .summary import headline, summary

    cat = args.catalogue
    files = {f"figures/{f.name}.png": f.png for r in results for f in r.figures}
    answer = next((r for r in results if r.name == ANSWER and r.figures), None)
    meta = {
        "generated_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "quick": bool(args.quick), "jobs": jobs, "thresholds_version": args.thresholds_data["version"],
        "thresholds_file": str(args.thresholds or "validation/thresholds.toml"),
        "seconds": time.perf_counter() - t_start,
        "environment": _environment(),
        "vehicle": {"name": cat.name, "file": cat.file, "paper": cat.paper, "contents": cat.file_text},
        "track": {"name": cat.track.name, "contents": cat.track_text},
        "not_applicable": skipped,
    }
    doc = results_json(results, meta=meta, headline=headline(results),
                       headline_figure=None if answer is None else f"figures/{answer.figures[0].name}.png")
    files["results.json"] = json_bytes(doc)
    files["report.html"] = report_html(results, doc, summary(results, args.thresholds_data)).encode("utf-8")
    output.replace(out, files, COMMAND)
    return doc


def _environment() -> dict:
    import exudyn
    import numpy
    import scipy

    return {"python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
            "exudyn": exudyn.__version__}


class Interrupt:
    """The SIGINT handler of a run: raises KeyboardInterrupt and remembers it (a Ctrl-C that a
    study's C code turned into an error still stops the run after that study)."""

    def __init__(self):
        self.seen = False

    def __call__(self, signum, frame):
        self.seen = True
        raise KeyboardInterrupt


def main(argv=None, interrupt: Interrupt | None = None) -> int:
    """Parse, check and run; bad arguments: one line and 2."""
    try:
        args = parse_args(argv)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    args.interrupt = interrupt
    return run(args)


def cli(argv=None) -> int:
    """Entry point: carriage.cli.run's handling (ValueError → 2, Ctrl-C → one line and 130,
    a closed pipe → quiet)."""
    from carriage.cli import run as run_cli

    interrupt = Interrupt()
    if threading_main():
        signal.signal(signal.SIGINT, interrupt)
    return run_cli(lambda a: main(a, interrupt), argv)


def threading_main() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


if __name__ == "__main__":
    for _var in BLAS_ENV:  # before numpy is imported (the studies' imports come after)
        os.environ.setdefault(_var, "1")
    sys.exit(cli())
