"""``python -m reduced modes|frf``: modes and track FRFs of the reduced model.

modes: a table of frequency [Hz], damping ratio and label, or ``{"modes": [...]}`` JSON.
frf: the FRF of displacement [m/m] or acceleration [(m/s²)/m] at named points or body
positions xc [m] to a harmonic track of unit amplitude at speed V, as magnitude and phase
[deg] per point, printed as a table, written as CSV or as JSON. Phase convention: e^{+iωt},
relative to the track under the body centre xc = lc/2 (axle j sees z̄_j = Z e^{iω s_j/V}).

With --json, the modal and enriched bases carry an a-posteriori ``error_estimate`` of their
error against the full model (relative, positive; docs/model.md §2.10): per mode below
ESTIMATE_BAND_HZ, and per point of the FRF (‖H − H_full‖₂ / ‖H_full‖₂ over the grid).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from carriage import error_estimate as ee
from carriage.cli import (add_vehicle_arguments, check_output_file, parse_values, positive_int, print_modes, run,
                          vehicle_from_args)
from carriage.frf import track_frf
from carriage.limits import MAX_FREQUENCIES, MAX_FREQUENCY_HZ, MAX_SPEED_KMH
from carriage.linear import POINTS, resolve_point
from carriage.modes import damped_modes, undamped_modes
from carriage.validate import parse_float

from . import build
from .bases import BASES
from .estimator import reference_model

ESTIMATE_BAND_HZ = ee.BAND_HZ
"""Modes are given an error estimate below this frequency [Hz] (the harness's mode band)."""


_count = positive_int("number of modes")


def _point(text: str) -> str | float:
    if text in POINTS:
        return text
    try:
        x = float(text)
    except ValueError:
        x = math.nan
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(
            f"point = {text!r} must be one of {', '.join(POINTS)} or a body position xc in m"
        )
    return x


def _speed(text: str) -> float:
    try:
        v = parse_float(text)
    except ValueError:
        v = math.nan
    if not (math.isfinite(v) and 0 < v <= MAX_SPEED_KMH):
        raise argparse.ArgumentTypeError(f"--speed = {text!r} km/h must be finite and > 0, at most {MAX_SPEED_KMH:g} km/h")
    return v


def parse_grid(text: str) -> np.ndarray:
    """Frequencies [Hz] of --freq: START:STOP:STEP (STOP on the grid), a list a,b,c or one value,
    in [0, MAX_FREQUENCY_HZ], at most MAX_FREQUENCIES (carriage.cli.parse_values)."""
    try:
        return parse_values("--freq", text, "Hz", low=0.0, high=MAX_FREQUENCY_HZ, limit=MAX_FREQUENCIES,
                            what="points", limit_name="carriage.limits.MAX_FREQUENCIES")
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m reduced", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for name, text in (("modes", "mode table"), ("frf", "FRF to a harmonic track")):
        p = sub.add_parser(name, help=text, description=text)
        add_vehicle_arguments(p)
        g = p.add_argument_group("reduced model")
        g.add_argument("--body-modes", type=_count, default=None, metavar="N",
                       help="body free-free bending modes (default 1; enriched: 2)")
        g.add_argument("--bar-modes", type=_count, default=None, metavar="N",
                       help="bar bending modes (default 1; enriched: 2 clamped modes)")
        g.add_argument("--basis", choices=tuple(BASES), default="modal",
                       help="displacement basis (default modal): " + "; ".join(
                           f"{k.name}: {k.description}" for k in BASES.values()))
        if name == "modes":
            p.add_argument("--damped", action="store_true", help="damped (complex) modes")
            p.add_argument("--json", action="store_true", help='print {"modes": [...]} as JSON')
        else:
            p.add_argument("--point", type=_point, action="append", metavar="NAME|XC",
                           help=f"output point: {', '.join(POINTS)} or xc [m] from the body's "
                                "rear end; repeatable (default body-centre)")
            p.add_argument("--speed", type=_speed, default=200.0, metavar="KMH",
                           help="vehicle speed [km/h] (default 200)")
            p.add_argument("--freq", type=parse_grid, default="0.5:100:0.25", metavar="START:STOP:STEP",
                           help="frequencies [Hz]: START:STOP:STEP with STOP on the grid, or a list a,b,c "
                                "(default 0.5:100:0.25, 399 points)")
            p.add_argument("--acceleration", action="store_true",
                           help="acceleration FRF [(m/s²)/m] instead of displacement [m/m]")
            d = p.add_mutually_exclusive_group()
            d.add_argument("--damped", dest="damped", action="store_true", default=True,
                           help="with the model's damping (default)")
            d.add_argument("--undamped", dest="damped", action="store_false",
                           help="without damping: C and the dampers' track input P set to zero")
            p.add_argument("--csv", metavar="PATH", help="write a CSV file instead of printing a table")
            p.add_argument("--json", action="store_true",
                           help="print JSON: frequencies and, per point, magnitude, phase and error_estimate")
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    vehicle = vehicle_from_args(args)
    if args.command == "frf":  # the remaining checks, before any work
        points = args.point or ["body-centre"]
        for p in points:
            resolve_point(p, vehicle.geometry, vehicle.variant.has_bar_dofs, f"variant {vehicle.variant.value!r}")
        if args.csv is not None:  # '' is refused, not ignored
            check_output_file("--csv", args.csv)
        if args.csv is not None and args.json:
            raise ValueError("--csv and --json: choose one output")
    model = build(vehicle, args.body_modes, args.bar_modes, basis=args.basis)
    ref, why = None, None
    if args.json and args.basis in ee.ESTIMATED_BASES:
        try:
            ref = reference_model(vehicle, args.body_modes or 1, args.bar_modes or 1)
        except (ValueError, np.linalg.LinAlgError) as e:  # the model stands; only its estimate is missing
            why = f"no error estimate: its reference model could not be built ({e})"
    if args.command == "modes":
        modes = damped_modes(model) if args.damped else undamped_modes(model)
        if args.json:
            json.dump(modes_json(model, modes, ref, why), sys.stdout, indent=1)
            sys.stdout.write("\n")
            return 0
        # file= at call time: the default of print_modes is the sys.stdout of import time
        print_modes(modes, args.json, args.damped, file=sys.stdout)
        return 0
    if not args.damped:
        model = model.undamped()
        ref = None if ref is None else ref.undamped()
    H = track_frf(model, args.freq, points, speed_kmh=args.speed, acceleration=args.acceleration)
    if args.json:
        json.dump(frf_json(model, H, ref, args, why), sys.stdout, indent=1)
        sys.stdout.write("\n")
        return 0
    if args.csv is not None:
        H.to_csv(args.csv)
        print(f"wrote {H.freq_hz.size} frequencies × {len(points)} points to {args.csv}", file=sys.stderr)
    else:
        header, rows = H.table()
        widths = [max(len(h), 14) for h in header]
        print("  ".join(h.rjust(w) for h, w in zip(header, widths)))
        for row in rows:
            print("  ".join(c.rjust(w) for c, w in zip(row, widths)))
    return 0


def _mode_estimates(model, modes, ref):
    """{index: ModeEstimate} of the modes below ESTIMATE_BAND_HZ (empty without a reference)."""
    if ref is None:
        return {}
    ref_modes = ee.reference_modes(ref, ee.PAIR_MARGIN * ESTIMATE_BAND_HZ)
    return {e.index: e for e in ee.mode_estimates(model, modes, ref, ref_modes, ESTIMATE_BAND_HZ)}


def _about(ref, why=None) -> dict:
    if ref is None:
        return {"error_estimate": None, "note": why or "no error estimate: only the modal and enriched bases carry "
                                                      "one (fe is the truncation-free reference itself)"}
    return {"error_estimate": {"reference": ref.name, "relative": True, "band_hz": ESTIMATE_BAND_HZ,
                               "method": "hierarchical against the estimates' reference (docs/model.md §2.10)"}}


def modes_json(model, modes, ref, why=None) -> dict:
    """{"modes": [... with error_estimate and reference_hz], "error_estimate": what it is}."""
    est = _mode_estimates(model, modes, ref)
    recs = modes.as_records()
    for i, r in enumerate(recs):
        e = est.get(i)
        r["error_estimate"] = None if e is None else e.estimate
        r["reference_hz"] = None if e is None else e.reference_hz
        r["reference_mac"] = None if e is None else e.mac
    return {"modes": recs, **_about(ref, why)}


def frf_json(model, H, ref, args, why=None) -> dict:
    """Frequencies and per point magnitude, phase [deg] and error_estimate (relative FRF norm)."""
    est = [None] * len(H.points)
    if ref is not None:
        h_ref = track_frf(ref, args.freq, args.point or ["body-centre"], speed_kmh=args.speed,
                          acceleration=args.acceleration)
        modes = undamped_modes(model, below_hz=ee.PAIR_MARGIN * ESTIMATE_BAND_HZ)
        a = ee.bending_axial(list(_mode_estimates(model, modes, ref).values()))
        est = [None if not math.isfinite(x) else float(x)
               for x in ee.frf_estimate(H.response, h_ref.response, a)]
    points = [{"label": p, "magnitude": H.magnitude[:, k].tolist(), "phase_deg": H.phase_deg[:, k].tolist(),
               "error_estimate": est[k]} for k, p in enumerate(H.points)]
    return {"speed_kmh": args.speed, "unit": H.unit, "freq_hz": H.freq_hz.tolist(), "points": points,
            **_about(ref, why)}


def cli(argv=None) -> int:
    """Entry point: bad input gives a one-line message and exit code 2."""
    return run(main, argv)
