"""Command-line options shared by every CLI: the vehicle variant and its fastening."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from dataclasses import replace

from .modes import Modes
from .parameters import Variant, Vehicle, paper_vehicle
from .track import SPECTRA, TrackSpectrum, track_spectrum
from .vehicle_file import load_vehicle


def _ratio(text: str) -> float:
    if text.lower() in ("inf", "infinity", "∞"):
        return math.inf
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"K = {text!r} must be a number > 0 or 'inf'") from None


def positive_int(what: str):
    """An argparse type: an integer >= 1, the error naming ``what`` (e.g. "number of modes")."""

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            n = 0
        if n < 1:
            raise argparse.ArgumentTypeError(f"{what} = {text!r} must be an integer >= 1")
        return n

    return parse


def add_vehicle_arguments(parser: argparse.ArgumentParser) -> None:
    """--vehicle, --variant, --kz, --K, --bar-length, --modal-values, --jc."""
    g = parser.add_argument_group("vehicle")
    g.add_argument("--vehicle", default=None, metavar="FILE",
                   help="vehicle file (docs/vehicle_file.md; default vehicles/paper.toml, the paper's)")
    g.add_argument("--variant", choices=[v.value for v in Variant], default=None,
                   help="none: without ABBs; spring: ABBs-spring model; abb: new ABB model "
                        "(default: the file's, abb for the paper's vehicle)")
    g.add_argument("--kz", type=float, default=None, metavar="N_PER_M",
                   help="fastening vertical stiffness [N/m] (default: the file's, 1e9)")
    g.add_argument("--K", type=_ratio, default=None, metavar="RATIO",
                   help="fastening longitudinal stiffness ratio kx/k, > 0 or 'inf' (default: the file's, inf)")
    g.add_argument("--bar-length", type=float, default=None, metavar="M",
                   help="bar length [m], supports symmetric about the body centre (default: the file's, 5.28)")
    g.add_argument("--modal-values", choices=["table", "integrated"], default=None,
                   help="first-mode modal mass/stiffness from the tables or integrated from the "
                        "mode shapes (default: the file's — table for the paper's vehicle —, "
                        "integrated when --bar-length is given)")
    g.add_argument("--jc", choices=["table", "uniform"], default=None,
                   help="body pitch inertia: as given, or mc lc²/12 (default table)")


def add_track_argument(parser: argparse.ArgumentParser) -> None:
    """--track NAME|FILE."""
    parser.add_argument("--track", default="ore-b176-low", metavar="NAME|FILE",
                        help=f"track spectrum: {', '.join(SPECTRA)}, or a CSV file of wavenumber [rad/m], "
                             "one-sided PSD [m²/(rad/m)] (default ore-b176-low)")


def track_from_args(args: argparse.Namespace) -> TrackSpectrum:
    """The track spectrum of --track; ValueError naming it (a file is read and checked here)."""
    return track_spectrum(args.track)


def base_vehicle(path=None) -> Vehicle:
    """The vehicle of a file, or the paper's (vehicles/paper.toml) for None."""
    return paper_vehicle() if path is None else load_vehicle(path)[0]


def vehicle_from_args(args: argparse.Namespace) -> Vehicle:
    """The Vehicle the options describe; raises ValueError naming a bad parameter."""
    base = base_vehicle(args.vehicle)
    modal_values = args.modal_values or ("integrated" if args.bar_length is not None else base.modal_values)
    v = replace(base, variant=Variant(args.variant or base.variant.value), modal_values=modal_values,
                jc=args.jc or base.jc)
    if args.kz is not None or args.K is not None:
        v = v.with_fastening(kz=args.kz, K=args.K)
    if args.bar_length is not None:
        v = v.with_bar_length(args.bar_length)
    return v


def print_modes(modes: Modes, as_json: bool, damped: bool, file=None) -> None:
    """A mode table (frequency [Hz], damping ratio, label) or ``{"modes": [...]}`` JSON."""
    file = sys.stdout if file is None else file
    if as_json:
        json.dump({"modes": modes.as_records()}, file, indent=1)
        file.write("\n")
        return
    file.write(f"{'#':>3}  {'frequency [Hz]':>14}  {'damping ratio':>13}  label\n")
    for i, r in enumerate(modes.as_records(), 1):
        z = f"{r['damping_ratio']:13.4f}" if damped else f"{'—':>13}"
        file.write(f"{i:3d}  {r['frequency_hz']:14.4f}  {z}  {r['label']}\n")
    if modes.overdamped:
        file.write(f"({modes.overdamped} overdamped real eigenvalue pairs, without a frequency, left out)\n")


def run(main, argv=None) -> int:
    """Run ``main(argv)``: a ValueError becomes a one-line message and exit code 2, Ctrl-C one
    line and 130, a closed output pipe (``| head``) a quiet exit."""
    try:
        return main(argv) or 0
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader has gone: send the rest of the output nowhere, so that the interpreter's
        # final flush does not fail again
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141


def check_output_file(option: str, path: str) -> None:
    """ValueError naming ``option`` unless ``path`` can be written as a new or replaced file."""
    if not path:
        raise ValueError(f"{option} must name a file, not an empty string")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"{option} {path!r}: folder {folder!r} does not exist")
    if os.path.isdir(path):
        raise ValueError(f"{option} {path!r} is a folder, not a file")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{option} {path!r}: folder {folder!r} is not writable")
