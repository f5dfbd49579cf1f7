"""python -m validation.sweep: design-space sweeps of the reduced and full models (docs/sweep.md).

    python -m validation.sweep [--vehicle FILE] [--track NAME|FILE]
        (--spec FILE | --param NAME=LO:HI:STEP|NAME=LO:HI[:RATIO]:log|NAME=a,b,c ... | --points CSV)
        [--sample grid|sobol|halton|lhs --n N --seed S]
        --models modal-1,enriched,full --speeds 50:250:50 [--grid default|fast] --out DIR [--csv]
        [--workers N | --scheduler ADDRESS | --serial] [--chunk N] [--retry-failed]

Every argument, and the vehicle of every point, is checked before any work (exit 2 naming what
is wrong); a rerun computes only the points missing from DIR (and, with --retry-failed, those
that failed); Ctrl-C exits 130 with the part files written so far intact. Without an engine
option a small sweep is computed in this process (:func:`choose_engine`).
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

import numpy as np

from carriage.cli import add_track_argument, positive_int, run
from carriage.ride import GRIDS, check_speeds
from carriage.track import track_spectrum
from carriage.validate import read_text

from . import engine
from .dask_engine import check_workers, max_workers
from .dask_probe import probe_scheduler
from .outcome import failed
from .point import check_models, evaluate, make_tasks
from .spec import (VehicleBuilder, SAMPLES, Spec, check_points, code_version, load_points_csv, load_spec,
                   parse_param, vehicle_source)
from .store import Store
from .uses import check_keys
from .. import output


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m validation.sweep", description=__doc__.split("\n")[0])
    p.add_argument("--vehicle", default=None, metavar="FILE",
                   help="vehicle file (docs/vehicle_file.md; default vehicles/paper.toml)")
    add_track_argument(p)
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--spec", metavar="FILE", help="TOML spec of the parameters and sampling (docs/sweep.md)")
    src.add_argument("--param", action="append", metavar="NAME=LO:HI:STEP|NAME=a,b,c",
                     help="a parameter and its values: a grid LO:HI:STEP (HI on the grid) or LO:HI:RATIO:log, "
                          "a range LO:HI[:log] for a quasi-random --sample, or a list a,b,c (repeat for more)")
    src.add_argument("--points", metavar="CSV", help="explicit points: columns name the parameters, a row a point")
    p.add_argument("--sample", choices=SAMPLES, default=None,
                   help="grid (product of the values; default) or a quasi-random sample of --n points")
    p.add_argument("--n", type=int, default=None, help="points of a quasi-random sample")
    p.add_argument("--seed", type=int, default=None, help="seed of a quasi-random sample (default 0)")
    p.add_argument("--models", default="modal-1,enriched,full",
                   help="comma-separated: modal-1, modal-N, enriched, fe, full, full-time; -eb appended: "
                        "with Euler–Bernoulli beams (default modal-1,enriched,full)")
    p.add_argument("--speeds", default="50:250:50", metavar="START:STOP:STEP",
                   help="km/h: START:STOP:STEP with STOP on the grid, or a list a,b,c (default 50:250:50)")
    p.add_argument("--grid", default="default", choices=tuple(GRIDS),
                   help="spectral ride's integration grid: default (the harness's) or fast (half the points, "
                        "within 1e-5 of it; carriage.ride.GRIDS)")
    p.add_argument("--out", required=True, metavar="DIR", help="results folder (a rerun resumes it)")
    p.add_argument("--csv", action="store_true", help="also write DIR/results.csv")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=positive_int("--workers"), default=None,
                   help="worker processes of the Dask LocalCluster the sweep starts, 1 to the number of CPUs "
                        "(the default)")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on an existing Dask cluster, e.g. tcp://host:8786 (a `dask scheduler` with "
                        "`dask worker`s, dask-jobqueue, Kubernetes); tls://host:port with Dask's TLS configuration")
    g.add_argument("--serial", action="store_true", help="no Dask: evaluate the points one by one in this process")
    p.add_argument("--chunk", type=positive_int("--chunk"), default=None,
                   help=f"points per part file (default: serial {engine.DEFAULT_CHUNK}; Dask: chosen from the "
                        "points, the workers and the measured cost per point)")
    p.add_argument("--retry-failed", action="store_true",
                   help="compute again the points of DIR where a model failed (a rerun otherwise keeps them)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def _spec(args) -> Spec:
    if args.spec is not None:
        return load_spec(args.spec, sample=args.sample, n=args.n, seed=args.seed)
    if args.points is not None:
        if args.sample not in (None, "grid") or args.n is not None:
            raise ValueError("--sample and --n do not apply to --points (the CSV gives the points)")
        return load_points_csv(args.points)
    return Spec(tuple(parse_param(t) for t in args.param), sample=args.sample or "grid", n=args.n,
                seed=0 if args.seed is None else args.seed)


def prepare(args):
    """(tasks, store) of the arguments; every check done, nothing computed. ValueError names the
    first problem."""
    from validation.ride import parse_speeds

    from carriage.vehicle_file import vehicle_from_data

    vehicle_text, source = vehicle_source(args.vehicle)
    import tomllib

    try:
        vehicle_from_data(tomllib.loads(vehicle_text), source)
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{source}: not valid TOML: {e}") from None
    spectrum = track_spectrum(args.track)
    track_csv = Path(args.track).suffix.lower() in (".csv", ".txt") and args.track not in ("low", "high")
    track = read_text(args.track, f"track file {args.track!r}") if track_csv else spectrum.name
    models = check_models(args.models)
    speeds = parse_speeds(args.speeds)
    pos = speeds[speeds > 0]
    if pos.size:  # the spectrum must cover the band 0.5-100 Hz at every speed (as spectral_ride asks)
        import math

        spectrum.psd([2 * math.pi * 0.5 / (pos.max() / 3.6), 2 * math.pi * 100.0 / (pos.min() / 3.6)])
    plain = VehicleBuilder(vehicle_text, source).vehicle({})
    check_speeds(speeds, float(np.ptp(plain.carriage.axle_offsets)), grid=args.grid)
    if "full-time" in models and not pos.size == speeds.size:
        raise ValueError("--speeds: full-time needs speeds > 0 km/h (a track realisation is run at each)")
    spec = _spec(args)
    for note in spec.notes:
        print(f"note: {note}", file=sys.stderr)
    points = spec.points()
    check_points(points, vehicle_text, source, progress=not args.quiet)
    for note in check_keys(vehicle_text, points[0], models, source):
        print(f"note: {note}", file=sys.stderr)
    tasks = make_tasks(points, vehicle_text, track, models, speeds, track_csv=track_csv, vehicle_source=source,
                       grid=args.grid)
    manifest = {
        "parameters": list(spec.names), "spec": spec.describe(),
        "vehicle_source": source, "vehicle_sha256": hashlib.sha256(vehicle_text.encode()).hexdigest(),
        "track": spectrum.name if not track_csv else "csv:" + hashlib.sha256(track.encode()).hexdigest(),
        "models": list(models), "speeds_kmh": [float(s) for s in speeds], "grid": args.grid,
        "code_version": code_version(),
        "points": len(tasks),
    }
    store = Store.open(args.out, manifest, retry_failed=args.retry_failed)
    return tasks, store


SERIAL_WORK_S = 20.0
"""Without an engine option, a sweep whose points would take at most this long one after the
other [s] (estimated from the first point's time) is computed in this process: a LocalCluster
costs seconds to start (its workers import the models), more than two workers save on such a
sweep (docs/sweep.md, "Engines")."""


PROBE_POINTS = 2
"""Points computed in this process to estimate the cost of one (the second's time: the first
carries one-time costs of the process)."""


def choose_engine(args, tasks, store):
    """(workers, scheduler, counts of the points computed here): --serial, --workers and
    --scheduler as asked; without them, the first :data:`PROBE_POINTS` points missing from the
    store are computed here, and the rest too (serially) when the last one's time × the points
    left is at most :data:`SERIAL_WORK_S`, else on a LocalCluster of every CPU. With full-time (~1 s a speed a
    point: seconds a point) straight on the LocalCluster; with one CPU serially."""
    if args.serial:
        return None, None, None
    if args.scheduler is not None or args.workers is not None:
        return args.workers, args.scheduler, None
    if max_workers() < 2:  # one CPU: nothing to run in parallel
        return None, None, None
    if "full-time" in tasks[0].models:
        return max_workers(), None, None
    done = store.done_keys()
    todo = [t for t in tasks if t.key not in done]
    if len(todo) <= PROBE_POINTS:
        return None, None, None
    probes = [engine.run([t], evaluate, store, chunk=1, progress=False) for t in todo[:PROBE_POINTS]]
    if probes[-1]["seconds"] * (len(todo) - PROBE_POINTS) <= SERIAL_WORK_S:
        return None, None, probes
    return max_workers(), None, probes


def _merged(counts: dict, probes: list[dict] | None) -> dict:
    """The counts of the whole run when its first points were computed apart (:func:`choose_engine`)."""
    out = dict(counts)
    for p in probes or ():
        out.update(done_before=out["done_before"] - p["computed"], computed=out["computed"] + p["computed"],
                   failed=out["failed"] + p["failed"], seconds=out["seconds"] + p["seconds"])
    return out


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    check_workers(args.workers, "--workers")
    if args.scheduler is not None:  # before anything is written to --out
        probe_scheduler(args.scheduler, name="--scheduler")
    tasks, store = prepare(args)
    if store.retry:
        print(f"note: {len(store.retry)} point{'s' if len(store.retry) > 1 else ''} that failed before computed "
              "again (--retry-failed)", file=sys.stderr)
    with output.lock(store.out, "sweep"):
        workers, scheduler, probes = choose_engine(args, tasks, store)
        counts = _merged(engine.run(tasks, evaluate, store, workers=workers, scheduler=scheduler, chunk=args.chunk,
                                    progress=not args.quiet), probes)
        df = store.finish(counts, csv=args.csv)
        from .report import render

        page = render(df, store.out, {"vehicle": args.vehicle or "vehicles/paper.toml", "track": args.track,
                                      "models": args.models, "speeds [km/h]": args.speeds, "grid": args.grid},
                      manifest=store.manifest, vehicle=args.vehicle, track=args.track)
    failed_total = sum(failed(g.to_dict("records")) for _, g in df.groupby("point_key")) if len(df) else 0
    kept = failed_total if not args.retry_failed else 0
    print(f"{counts['total']} points ({len(df)} rows): {counts['computed']} computed, {counts['done_before']} "
          f"done before, {failed_total} failed; {counts['seconds']:.1f} s; results in "
          f"{store.out / 'results.parquet'}, maps in {page}")
    if kept and counts["done_before"]:
        print("note: points that failed in an earlier run are kept as they are; --retry-failed computes them again",
              file=sys.stderr)
    return 0


def cli(argv=None) -> int:
    return run(main, argv)
