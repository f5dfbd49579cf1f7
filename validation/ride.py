"""Ride values vs speed on the ORE B176 track: r.m.s. acceleration and comfort index N = 6 aw.

    python -m validation.ride [--model reduced|full] [vehicle options] [--point P]
                              [--speeds START:STOP:STEP] [--track NAME|FILE]
                              [--standard EN12299|ISO2631] [--band LO:HI] [--json]

Spectral values (carriage.ride.spectral_ride) of the reduced model (reduced.build, one body
and one bar mode, paper's table values) or the full model (models.build_linear, like-for-like
parameters). Speeds in km/h: START:STOP:STEP (STOP must lie on the grid) or a list a,b,c.
With --json, a reduced model on the modal or enriched basis gives each speed its
``comfort_error_estimate``: the estimated |N / N_full − 1| without the full model (relative;
null at 0 km/h; docs/model.md §2.10).
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from carriage.cli import (add_track_argument, add_vehicle_arguments, parse_interval, parse_values, positive_int, run,
                          track_from_args, vehicle_from_args)
from carriage.limits import MAX_FREQUENCY_HZ, MAX_SPEED_KMH, MAX_SPEEDS
from carriage.linear import POINTS
from carriage.ride import check_speeds, spectral_ride
from reduced.bases import BASES

from carriage import error_estimate as ee
from carriage.modes import undamped_modes

from .evaluation import BAND_HZ, ESTIMATED, check_track, reference_size
from .registry import FULL, ModelSpec, build


def parse_speeds(text: str, option: str = "--speeds") -> np.ndarray:
    """Speeds [km/h] of ``option``: START:STOP:STEP (STOP on the grid), a list a,b,c or one value,
    in [0, MAX_SPEED_KMH], at most MAX_SPEEDS (carriage.cli.parse_values)."""
    return parse_values(option, text, "km/h", low=0.0, high=MAX_SPEED_KMH, limit=MAX_SPEEDS, what="speeds",
                        limit_name="carriage.limits.MAX_SPEEDS")


def check_band(text: str) -> tuple[float, float]:
    """--band LO:HI [Hz]: 0 < LO < HI <= MAX_FREQUENCY_HZ."""
    return parse_interval("--band", text, "Hz", low=0.0, high=MAX_FREQUENCY_HZ, low_inclusive=False)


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
    p.add_argument("--speeds", default="0:250:10", metavar="START:STOP:STEP",
                   help="km/h: START:STOP:STEP with STOP on the grid, or a list a,b,c (0:250:10)")
    add_track_argument(p)
    p.add_argument("--standard", choices=["EN12299", "ISO2631"], default="EN12299", help="Wb set")
    p.add_argument("--band", default="0.5:100", metavar="LO:HI", help="integration band [Hz] (0.5:100)")
    p.add_argument("--json", action="store_true", help='print {"points": [{speed_kmh, rms_acceleration, comfort_index}, ...]}')
    args = p.parse_args(argv)
    speeds = parse_speeds(args.speeds)
    band = check_band(args.band)
    track = track_from_args(args)
    vehicle = vehicle_from_args(args)
    check_speeds(speeds, float(np.ptp(vehicle.carriage.axle_offsets)), band_hz=band)
    check_track(track, speeds, "validation.ride", band)
    model = build(model_spec(args), vehicle)
    r = spectral_ride(model, args.point, speeds, band_hz=band, track=track, standard=args.standard)
    recs = r.as_records(0)
    if args.json:
        spec = model_spec(args)
        if spec.kind in ESTIMATED:
            try:
                est = comfort_estimates(spec, vehicle, model, r, args.point, speeds, band, track, args.standard)
            except (ValueError, np.linalg.LinAlgError):  # the values stand; only their estimate is missing
                est = np.full(len(recs), np.nan)
            for rec, e in zip(recs, est):
                rec["comfort_error_estimate"] = None if not np.isfinite(e) else float(e)
        json.dump({"points": recs}, sys.stdout, indent=1)
        sys.stdout.write("\n")
        return 0
    print(f"# {model.name}, {args.point}, track {track.name}, Wb {args.standard}, {band[0]:g}-{band[1]:g} Hz")
    print(f"{'speed [km/h]':>12}  {'r.m.s. acc. [m/s²]':>18}  {'comfort index N':>15}")
    for x in recs:
        print(f"{x['speed_kmh']:12.1f}  {x['rms_acceleration']:18.5f}  {x['comfort_index']:15.4f}")
    return 0


def comfort_estimates(spec, vehicle, model, ride, point, speeds, band, track, standard) -> np.ndarray:
    """Per speed, the estimate of |N / N_full − 1| of ``model`` (its ride values ``ride``) from the
    estimates' reference (reduced.estimator) with the same band, track and Wb (NaN at 0 km/h)."""
    from reduced.estimator import reference_model

    ref = reference_model(*reference_size(spec, vehicle))
    r_ref = spectral_ride(ref, point, speeds, band_hz=band, track=track, standard=standard)
    modes = ee.mode_estimates(model, undamped_modes(model, ee.PAIR_MARGIN * BAND_HZ), ref,
                              ee.reference_modes(ref, ee.PAIR_MARGIN * BAND_HZ), BAND_HZ)
    return ee.comfort_estimate(ride.comfort_index[:, 0], r_ref.comfort_index[:, 0], ee.bending_axial(modes))


if __name__ == "__main__":
    sys.exit(run(main))
