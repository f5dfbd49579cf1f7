"""``python -m validation.run_all [--quick] [--out DIR] [--jobs N] [--only STUDY …] [--thresholds TOML]``:
the validation harness.

Runs every study (reduced vs paper vs full model), writes DIR/report.html, DIR/figures/*.png
and DIR/results.json, prints progress and timings to stderr, and exits 1 with a table of the
failed checks when a check of the CI gate fails (2 on bad arguments, 130 on Ctrl-C).

Every argument, the thresholds file and the output folder are checked before the first study.
The output is built in a temporary folder beside DIR and then swapped in (carriage.atomic.
replace_folder): DIR holds the whole previous output or the whole new one, never a mix, and an
interrupted run leaves it as it was. DIR must be new, empty or an earlier output (it is replaced
whole); a lock file beside it (.DIR.lock) makes a second run into the same DIR refuse.
"""

from __future__ import annotations

import os

# One BLAS thread per process: on this 2-core machine threaded OpenBLAS made a dense eig of
# 800×800 ~9× slower (6.1 s vs 0.67 s); parallelism comes from --jobs processes instead.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import contextlib
import fcntl
import platform  # noqa: E402
import shutil
import signal
import sys
import tempfile
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from datetime import datetime, timezone
from pathlib import Path

from carriage import atomic
from carriage.cli import run as run_cli

from . import cases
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
    cases.configure(ctx.catalogue)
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
    ap.add_argument("--vehicle", default=None, metavar="FILE",
                    help="vehicle file (default vehicles/paper.toml); the paper's figures and reported values "
                         "apply only to the paper's vehicle, every other study to any")
    ap.add_argument("--track", default="ore-b176-low", metavar="NAME|FILE",
                    help="track spectrum: ore-b176-low (default), ore-b176-high, or a CSV file of wavenumber "
                         "[rad/m], one-sided PSD [m²/(rad/m)]")
    args = ap.parse_args(argv)
    args.catalogue = cases.Catalogue.from_files(args.vehicle, args.track)  # refused here, before any work
    if args.jobs < 1:
        raise ValueError(f"--jobs = {args.jobs!r} must be an integer >= 1")
    args.out_path = check_out_folder(args.out)
    names = [s.name for s in _studies()]
    if args.thresholds is not None and not Path(args.thresholds).is_file():
        raise ValueError(f"--thresholds = {args.thresholds!r} is not a file")
    # the whole file against the schema, before any study (a typo would crash one mid-run)
    args.thresholds_data = load_thresholds(args.thresholds) if args.thresholds else load_thresholds()
    for n in args.only or []:
        if n not in names:
            raise ValueError(f"--only {n!r} must be one of {names}")
    return args


OUTPUT_ENTRIES = frozenset({"results.json", "report.html", "figures"})
"""What a run writes into --out; a folder holding anything else is not replaced."""


def check_out_folder(text: str) -> Path:
    """The absolute --out folder; ValueError unless it can be created or replaced by a run's output."""
    if not text or not text.strip():
        raise ValueError("--out must name a folder, not an empty string")
    out = Path(text).absolute()
    if out.name in ("", ".", ".."):
        raise ValueError(f"--out = {text!r} must name a folder by its name (not a root or '..')")
    if out.exists() or out.is_symlink():
        if not out.is_dir():
            raise ValueError(f"--out = {text!r} exists and is not a folder")
        others = sorted(p.name for p in out.iterdir() if p.name not in OUTPUT_ENTRIES)
        if others:
            raise ValueError(f"--out = {text!r} holds files that are not a run_all output "
                             f"({', '.join(others[:3])}{', …' if len(others) > 3 else ''}): the folder is "
                             "replaced whole, so choose a new or empty folder, or an earlier output folder")
    ancestor = out.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ValueError(f"--out = {text!r}: {str(ancestor)!r} is not a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise ValueError(f"--out = {text!r}: folder {str(ancestor)!r} is not writable")
    return out


@contextlib.contextmanager
def output_lock(out: Path):
    """Hold the lock file beside ``out`` (fcntl.flock); ValueError if another run holds it."""
    out.parent.mkdir(parents=True, exist_ok=True)
    path = out.parent / f".{out.name}.lock"
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise ValueError(f"--out {str(out)!r} is being written by another run_all (lock {str(path)!r} is "
                         "held): wait for it to finish, or choose another --out") from None
    try:
        for stale in (*out.parent.glob(f".{out.name}.new-*"), *out.parent.glob(f".{out.name}.old-*")):
            shutil.rmtree(stale, ignore_errors=True)  # left by a killed run (we hold the lock)
        yield
    finally:
        os.close(fd)


def _worker_init():
    """Workers leave Ctrl-C to the main process, which terminates them."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_pool(studies, ctx, jobs, done):
    ex = ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init)
    futs = []
    try:
        # longest studies first so that the pool stays busy
        futs = [ex.submit(run_study, s.name, ctx) for s in sorted(studies, key=lambda s: -s.cost)]
        for fut in as_completed(futs):
            done(fut.result())
    except BaseException:  # Ctrl-C (or a broken pool): stop the workers now, not after their studies
        # (futures are not cancelled: the pool's manager thread then sets BrokenProcessPool on
        # them, unread, where on cancelled ones it would raise InvalidStateError)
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
    out = getattr(args, "out_path", None) or check_out_folder(args.out)
    with output_lock(out):
        return _run(args, out)


def _run(args, out: Path) -> int:
    t_start = time.perf_counter()
    thresholds = getattr(args, "thresholds_data", None)
    if thresholds is None:
        thresholds = load_thresholds(args.thresholds) if args.thresholds else load_thresholds()
    cat = getattr(args, "catalogue", None) or cases.Catalogue.from_files(args.vehicle, args.track)
    ctx = Context(quick=args.quick, thresholds=thresholds, catalogue=cat)
    studies = [s for s in _studies() if (s.name in args.only if args.only else (s.in_quick or not args.quick))]
    skipped = [s.name for s in studies if not s.applies(cat)]
    studies = [s for s in studies if s.applies(cat)]
    if skipped:
        _log(f"vehicle {cat.name}: not applicable ({'paper only' if not cat.paper else 'needs bars'}): "
             + ", ".join(skipped))
    order = {s.name: i for i, s in enumerate(studies)}
    jobs = max(1, min(args.jobs, len(studies)))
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
            if _INTERRUPTED:  # a Ctrl-C that a study's C code turned into an error
                raise KeyboardInterrupt
    else:
        _run_pool(studies, ctx, jobs, done)
    results.sort(key=lambda r: order[r.name])

    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.new-", dir=out.parent))
    try:
        os.chmod(tmp, 0o777 & ~atomic._umask())
        doc = _write_output(tmp, args, results, jobs, thresholds, t_start, cat, skipped)
        atomic.replace_folder(tmp, out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    _log(f"wrote {out / 'report.html'}, {out / 'results.json'}, {sum(len(r.figures) for r in results)} figures "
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


def _write_output(out: Path, args, results, jobs, thresholds, t_start, cat, skipped) -> dict:
    """figures/*.png, results.json and report.html into the (new, temporary) folder ``out``."""
    headline, summary = headline_and_summary(results)
    head_png = headline_figure(headline)
    if head_png is not None:
        atomic.write_bytes(out / "figures" / f"{HEADLINE_FIGURE}.png", head_png)
    for r in results:
        for f in r.figures:
            atomic.write_bytes(out / "figures" / f"{f.name}.png", f.png)
    meta = {
        "generated_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "quick": bool(args.quick), "jobs": jobs, "thresholds_version": thresholds["version"],
        "thresholds_file": str(args.thresholds or "validation/thresholds.toml"),
        "seconds": time.perf_counter() - t_start,
        "environment": _environment(),
        "vehicle": {"name": cat.name, "file": cat.file, "paper": cat.paper, "contents": cat.file_text},
        "track": {"name": cat.track.name, "contents": cat.track_text},
        "not_applicable": skipped,
    }
    doc = results_json(results, meta=meta, headline=headline,
                       headline_figure=None if head_png is None else f"figures/{HEADLINE_FIGURE}.png")
    atomic.write_json(out / "results.json", doc)
    atomic.write_text(out / "report.html", report_html(results, doc, summary, head_png))
    return doc


def _environment() -> dict:
    import numpy
    import scipy

    import exudyn

    return {"python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
            "exudyn": exudyn.__version__}


_INTERRUPTED = False


def _on_sigint(signum, frame):
    global _INTERRUPTED
    _INTERRUPTED = True
    raise KeyboardInterrupt


def main(argv=None) -> int:
    """Parse, check and run; bad arguments: one line and 2."""
    try:
        args = parse_args(argv)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return run(args)


def cli(argv=None) -> int:
    """Entry point: carriage.cli.run's handling (ValueError → 2, Ctrl-C → one line and 130,
    a closed pipe → quiet)."""
    if threading_main():
        signal.signal(signal.SIGINT, _on_sigint)
    return run_cli(main, argv)


def threading_main() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


if __name__ == "__main__":
    sys.exit(cli())
