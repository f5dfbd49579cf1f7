"""``python -m models modes``: the full model's mode table, options as ``python -m reduced modes``.

Prints frequency [Hz], damping ratio and label, or ``{"modes": [...]}`` JSON. The full model
is a uniform beam: --modal-values and --jc (choices of the reduced model) do not change it.
"""

from __future__ import annotations

import argparse
import sys

from carriage.cli import add_vehicle_arguments, positive_int, print_modes, run, vehicle_from_args
from carriage.modes import damped_modes, undamped_modes

from .linearise import build_linear
from .mesh import DEFAULT_BAR_ELEMENTS, DEFAULT_BODY_ELEMENTS, DEFAULT_TIMOSHENKO_BODY_ELEMENTS


_count = positive_int("number of elements")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m models", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("modes", help="mode table", description="mode table of the full model")
    add_vehicle_arguments(p)
    g = p.add_argument_group("full model")
    g.add_argument("--body-elements", type=_count, default=None, metavar="N",
                   help=f"elements of the body (default {DEFAULT_BODY_ELEMENTS} ANCF; a body with shear: "
                        f"{DEFAULT_TIMOSHENKO_BODY_ELEMENTS} Timoshenko; at least one between attachment points)")
    g.add_argument("--bar-elements", type=_count, default=None, metavar="N",
                   help=f"ANCF elements of the bar pair (default {DEFAULT_BAR_ELEMENTS})")
    p.add_argument("--damped", action="store_true", help="damped (complex) modes")
    p.add_argument("--json", action="store_true", help='print {"modes": [...]} as JSON')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    vehicle = vehicle_from_args(args)
    model = build_linear(vehicle, args.body_elements, args.bar_elements)
    modes = damped_modes(model) if args.damped else undamped_modes(model)
    print_modes(modes, args.json, args.damped, file=sys.stdout)
    return 0


def cli(argv=None) -> int:
    """Entry point: bad input gives a one-line message and exit code 2."""
    return run(main, argv)
