"""``python -m validation.compare [vehicle options | [--vehicle FILE] --set NAME=VALUE ...] [--track NAME|FILE]
[--below-hz F] --out DIR [--json]``.

One case, three models — the paper-sized reduced model, the enriched basis and the full
model — compared in DIR/compare.html (self-contained), DIR/figures/*.png (+ one GIF) and
DIR/compare.json: MAC-paired modes, mode shapes of body and bars, curvature of body bending 1,
FRFs, ride values against speed and the attribution of the body-bending-1 difference.
``--json`` prints compare.json to stdout (Exudyn's console output goes to stderr). Bad input
exits 2 before any work; DIR must be new, empty or an earlier output of compare, and is
replaced whole (validation.output): nothing else is ever deleted. ``--set NAME=VALUE`` (repeated)
gives a sweep parameter's value (validation.sweep's names: bar_length, bar_diameter, kz, K or a
vehicle-file key section.key) and builds the vehicle as a sweep builds a point's
(validation.sweep.spec.VehicleBuilder), so the design is exactly that point's: the command each
point of sweep.html shows.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
from pathlib import Path

from carriage.atomic import json_bytes
from carriage.cli import add_track_argument, add_vehicle_arguments, track_from_args, vehicle_from_args

from .. import output
from ..evaluation import HEADLINE_SPEEDS_KMH, check_track
from .compute import DEFAULT_BELOW_HZ, MAX_BELOW_HZ, RIDE_SPEEDS_KMH, check_below_hz, compute
from .render import figures, page

COMMAND = "compare"


def render_files(data: dict) -> dict[str, bytes]:
    """{path relative to DIR: bytes}: figures/…, compare.json, compare.html."""
    figs = figures(data)
    files = {f"figures/{name}": b for name, b in figs.items()}
    files["compare.json"] = json_bytes(data)
    files["compare.html"] = page(data, figs).encode("utf-8")
    return files


def write(out: Path, files: dict[str, bytes]) -> None:
    """Replace the output folder ``out`` by ``files`` (validation.output: checked, locked, swapped)."""
    out = output.check(out, COMMAND)
    with output.lock(out, COMMAND):
        output.replace(out, files, COMMAND)


@contextlib.contextmanager
def stdout_to_stderr():
    """Send everything written to stdout — sys.stdout and file descriptor 1 (Exudyn's console
    output) — to stderr."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


SET_EXCLUDES = ("variant", "kz", "K", "bar_length", "modal_values", "jc")
"""Vehicle options that --set replaces (a sweep point's design is the file's with its parameters)."""


def parse_set(items) -> dict:
    """--set NAME=VALUE items -> {name: value}: a sweep parameter's name (validation.sweep.spec)
    and one number (inf only where the parameter may be inf); ValueError naming the item."""
    from ..sweep.spec import Param, check_name

    params = {}
    for item in items:
        name, eq, value = (s.strip() for s in item.partition("="))
        if not eq or not value:
            raise ValueError(f"--set {item!r} must be NAME=VALUE, e.g. --set bar_length=6.88")
        check_name(name, "--set")
        if name in params:
            raise ValueError(f"--set {name} is given twice ({params[name]:g} and {value})")
        if "," in value:
            raise ValueError(f"--set {item!r}: one value, not a list")
        try:
            params[name] = Param(name, values=(value,)).values[0]
        except ValueError as e:
            raise ValueError(f"--set {e}") from None
    return params


def set_vehicle(args):
    """The vehicle of --set (the sweep's construction: the --vehicle file, or the paper's, with the
    values written in); ValueError naming the option."""
    from ..sweep.spec import VehicleBuilder, format_point, vehicle_source

    clash = [f"--{k.replace('_', '-')}" for k in SET_EXCLUDES if getattr(args, k) is not None]
    if clash:
        raise ValueError(f"--set builds the design as a sweep point: give it with --set alone, not with {clash[0]} "
                         "(e.g. --set kz=1e9, --set K=inf, --set bar_length=6.88)")
    params = parse_set(args.set)
    text, source = vehicle_source(args.vehicle)
    try:
        return VehicleBuilder(text, source).vehicle(params)
    except ValueError as e:
        raise ValueError(f"--set {format_point(params)}: {e}") from None


def parse_args(argv=None):
    p = argparse.ArgumentParser(prog="python -m validation.compare", description=__doc__.split("\n\n")[1])
    add_vehicle_arguments(p)
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a sweep parameter's value (bar_length, bar_diameter, kz, K or a vehicle-file key "
                        "section.key), repeated for more: the vehicle is built as validation.sweep builds a "
                        "point's, so the design is exactly that point's (with --vehicle, not with the other "
                        "vehicle options)")
    add_track_argument(p)
    p.add_argument("--below-hz", type=float, default=DEFAULT_BELOW_HZ, metavar="F",
                   help=f"modes below F Hz are tabulated and drawn (default {DEFAULT_BELOW_HZ:g}; at most "
                        f"{MAX_BELOW_HZ:g}, the FRF band's end)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (compare.html, compare.json, figures/)")
    p.add_argument("--json", action="store_true", help="also print compare.json to stdout")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    vehicle = set_vehicle(args) if args.set else vehicle_from_args(args)  # every check before any work
    track = track_from_args(args)
    check_track(track, RIDE_SPEEDS_KMH + HEADLINE_SPEEDS_KMH, "validation.compare")
    below = check_below_hz(args.below_hz)
    out = output.check(args.out, COMMAND)
    t0 = time.perf_counter()

    def say(msg):
        print(f"[{time.perf_counter() - t0:6.1f} s] {msg}", file=sys.stderr, flush=True)

    with output.lock(out, COMMAND), stdout_to_stderr():
        data = compute(vehicle, below_hz=below, track=track, progress=say)
        say("figures and page")
        files = render_files(data)
        output.replace(out, files, COMMAND)
    say(f"wrote {out / 'compare.html'}, {out / 'compare.json'} and {sum(r.startswith('figures/') for r in files)} "
        f"figures")
    if args.json:
        sys.stdout.write(files["compare.json"].decode("utf-8"))
        sys.stdout.flush()
    return 0
