"""Ride values vs speed on the ORE B176 track: r.m.s. acceleration and comfort index N = 6 aw.

    python -m validation.ride [--model reduced|full] [vehicle options] [--point P]
                              [--speeds START:STOP:STEP] [--track NAME|FILE]
                              [--standard EN12299|ISO2631] [--band LO:HI] [--json]

Spectral values (carriage.ride.spectral_ride) of the reduced model (reduced.build, one body
and one bar mode, paper's table values) or the full model (models.build_linear, like-for-like
parameters). Speeds in km/h, STOP included when on the step.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from carriage.cli import add_track_argument, add_vehicle_arguments, positive_int, run, track_from_args, vehicle_from_args
from carriage.limits import MAX_SPEED_KMH, MAX_SPEEDS
from carriage.linear import POINTS
from carriage.ride import spectral_ride
from carriage.track import check_band as band_hz_check
from carriage.validate import array
from reduced.bases import BASES

from .registry import FULL, ModelSpec, build


def parse_range(text: str, name: str = "speeds") -> np.ndarray:
    """'START:STOP:STEP' (STOP included when on the grid) or a single value."""
    try:
        parts = [float(p) for p in text.split(":")]
    except ValueError:
        raise ValueError(f"--{name} = {text!r} must be START:STOP:STEP or one number") from None
    if len(parts) == 1:
        return np.array(parts)
    if len(parts) != 3:
        raise ValueError(f"--{name} = {text!r} must be START:STOP:STEP or one number")
    a, b, s = parts
    if not all(math.isfinite(x) for x in parts) or s <= 0 or b < a:
        raise ValueError(f"--{name} = {text!r} needs finite START <= STOP and STEP > 0")
    count = (b - a) / s + 1e-9  # a float, inf when STOP − START overflows: checked before allocating
    if not count < MAX_SPEEDS:
        raise ValueError(f"--{name} = {text!r} gives {count + 1:.3g} values, more than the limit of "
                         f"{MAX_SPEEDS} (carriage.limits.MAX_SPEEDS)")
    return a + s * np.arange(int(math.floor(count)) + 1)


def _band(text: str):
    try:
        lo, hi = (float(p) for p in text.split(":"))
    except ValueError:
        raise ValueError(f"--band = {text!r} must be LO:HI in Hz") from None
    return lo, hi


def check_band(band):
    """The library's check of the band [Hz], as a --band message."""
    try:
        return band_hz_check(band)
    except ValueError as e:
        raise ValueError(f"--band: {e}") from None


def model_spec(args) -> ModelSpec:
    """The model the options ask for (validation.registry): the full model, or the reduced model on
    --basis with the vehicle's own modelling choices (--modal-values, --jc)."""
    if args.model == "full":
        return FULL
    opts = {k: n for k, n in (("body_modes", args.body_modes), ("bar_modes", args.bar_modes)) if n is not None}
    if args.basis == "modal":
        n = opts.pop("body_modes", 1)
        if opts.get("bar_modes") == n:
            opts.pop("bar_modes")
        return ModelSpec("modal", n, modal_values=None, jc=None).with_options(**opts)
    return ModelSpec(args.basis, modal_values=None, jc=None).with_options(**opts)


def build_model(args):
    return build(model_spec(args), vehicle_from_args(args))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.ride", description=__doc__.split("\n")[0])
    p.add_argument("--model", choices=["reduced", "full"], default="reduced",
                   help="reduced (default) or full: the Exudyn model, always like-for-like (integrated "
                        "modal values, Jc = mc lc²/12), so --modal-values, --jc and the mode counts do not apply")
    p.add_argument("--body-modes", type=positive_int("number of modes"), default=None,
                   help="reduced model: body bending modes (modal basis: 1; enriched: its default)")
    p.add_argument("--bar-modes", type=positive_int("number of modes"), default=None,
                   help="reduced model: bar bending modes (modal basis: 1; enriched: its default)")
    p.add_argument("--basis", choices=tuple(BASES), default="modal", help="reduced model: displacement basis (modal)")
    add_vehicle_arguments(p)
    p.add_argument("--point", choices=list(POINTS), default="body-centre")
    p.add_argument("--speeds", default="0:250:10", metavar="START:STOP:STEP", help="km/h (0:250:10)")
    add_track_argument(p)
    p.add_argument("--standard", choices=["EN12299", "ISO2631"], default="EN12299", help="Wb set")
    p.add_argument("--band", default="0.5:100", metavar="LO:HI", help="integration band [Hz] (0.5:100)")
    p.add_argument("--json", action="store_true", help='print {"points": [{speed_kmh, rms_acceleration, comfort_index}, ...]}')
    args = p.parse_args(argv)
    speeds = array("--speeds", parse_range(args.speeds), "km/h", high=MAX_SPEED_KMH)
    band = check_band(_band(args.band))
    track = track_from_args(args)
    model = build_model(args)
    r = spectral_ride(model, args.point, speeds, band_hz=band, track=track, standard=args.standard)
    recs = r.as_records(0)
    if args.json:
        json.dump({"points": recs}, sys.stdout, indent=1)
        sys.stdout.write("\n")
        return 0
    print(f"# {model.name}, {args.point}, track {track.name}, Wb {args.standard}, {band[0]:g}-{band[1]:g} Hz")
    print(f"{'speed [km/h]':>12}  {'r.m.s. acc. [m/s²]':>18}  {'comfort index N':>15}")
    for x in recs:
        print(f"{x['speed_kmh']:12.1f}  {x['rms_acceleration']:18.5f}  {x['comfort_index']:15.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
