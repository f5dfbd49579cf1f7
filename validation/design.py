"""``python -m validation.design --target N [--speeds ...] [bounds] [vehicle options]``: the
lightest anti-bending bars meeting a comfort target and the design rule.

The bars (solid steel section: the mass follows d², docs/model.md §8.2) are sized by their length
l and diameter d (and, with --kz-bounds, the fastening's kz), minimising the mass of the pair
2 ρ(d) l subject to (i) the comfort index N at the body centre ≤ the target at every given speed
and (ii) the design rule "bar bending ≥ 2 × body bending with the bars" (carriage.design_rule).
Each design is one case evaluation (validation.evaluation) of the enriched reduced model with
its own error estimate (docs/model.md §2.10), which is the margin: the constraints are met by the
bounds the estimate gives for the full model, N / (1 − ε_N) ≤ target at every speed and
bar bending ≥ 2 × body bending / (1 − ε_b) (ε: the estimated relative errors). A coarse scan of
the box, then scipy.optimize's SLSQP in scaled variables from the lightest feasible scan point
(with --kz-bounds, from the lightest of each kz of the scan); the answer is the lightest feasible
design evaluated, scan included. The full model then evaluates it, and the command says whether
it confirms both constraints, with the enriched model's errors against it beside the estimates
(and, if it does not confirm, which estimate fell short).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import minimize

from carriage import design_rule
from carriage.cli import (add_track_argument, add_vehicle_arguments, parse_interval, parse_value_list, run,
                          track_from_args, vehicle_from_args)
from carriage.limits import MAX_SPEED_KMH, MAX_SPEEDS
from carriage.parameters import Variant, Vehicle
from carriage.track import OREB176
from carriage.validate import array, number

from .evaluation import FRF_SPEED_KMH, Case, CaseResult, evaluate as evaluate_case
from .registry import ENRICHED, FULL, ModelCache

SCAN = 7  # points per variable of the coarse scan
AIM = 1e-4  # the optimiser aims this far (relative) inside the constraints


@dataclass(frozen=True)
class Evaluation:
    """One design: bar length l [m], diameter d [m], kz [N/m]; mass of the pair [kg]; comfort
    index at each speed; body bending with the bars and the bar's bending [Hz]; the model's
    estimated relative errors of its comfort index (per speed) and body bending (zeros: the full
    model, or no margin)."""

    length_m: float
    diameter_m: float
    kz: float
    mass_kg: float
    comfort_index: tuple[float, ...]
    body_bending_hz: float
    bar_bending_hz: float
    comfort_estimate: tuple[float, ...] = ()
    bending_estimate: float = 0.0

    @property
    def comfort_bound(self) -> float:
        """The largest N the full model can have by the estimate: max over speeds of N / (1 − ε_N)."""
        eps = self.comfort_estimate or (0.0,) * len(self.comfort_index)
        return max(n / (1.0 - e) if e < 1.0 else math.inf for n, e in zip(self.comfort_index, eps))

    @property
    def body_bending_bound(self) -> float:
        """The highest body bending [Hz] the full model can have by the estimate: f / (1 − ε_b)."""
        e = self.bending_estimate
        return self.body_bending_hz / (1.0 - e) if e < 1.0 else math.inf

    def comfort_margin(self, target: float) -> float:
        return target - self.comfort_bound

    @property
    def rule_margin(self) -> float:
        return design_rule.margin(self.bar_bending_hz, self.body_bending_bound)

    def feasible(self, target: float) -> bool:
        return self.comfort_margin(target) >= 0 and self.rule_margin >= 0

    def as_dict(self) -> dict:
        return {"length_m": self.length_m, "diameter_m": self.diameter_m, "kz_N_m": self.kz, "mass_kg": self.mass_kg,
                "comfort_index": list(self.comfort_index), "body_bending_hz": self.body_bending_hz,
                "bar_bending_hz": self.bar_bending_hz, "rule_ratio": self.bar_bending_hz / self.body_bending_hz,
                "comfort_error_estimate": list(self.comfort_estimate), "body_bending_error_estimate": self.bending_estimate,
                "comfort_bound": self.comfort_bound, "body_bending_bound_hz": self.body_bending_bound}


def design_vehicle(base: Vehicle, length: float, diameter: float, kz: float | None = None) -> Vehicle:
    """The base vehicle's new ABB model with bars of (l, d) and, if given, fastening kz."""
    v = base.with_bar_length(length).with_bar_diameter(diameter)
    if kz is not None:
        v = v.with_fastening(kz=kz)
    return v


def design_case(base: Vehicle, length, diameter, kz, speeds_kmh, track=OREB176("low"), full: bool = False) -> Case:
    """The case of one design: the enriched basis with its error estimate, against the full model
    with ``full`` (then also the FRF error at the paper's speed)."""
    return Case(design_vehicle(base, length, diameter, kz), (ENRICHED,), reference=FULL if full else None,
                track=track, speeds_kmh=tuple(float(s) for s in speeds_kmh),
                frf_speeds_kmh=(FRF_SPEED_KMH,) if full else (), estimates=True)


def evaluation(r: CaseResult, name: str) -> Evaluation:
    """The :class:`Evaluation` of model ``name`` of a design's case result (ValueError when the
    model has no body bending 1)."""
    v = r.case.vehicle
    body = r.body_bending_hz(name)
    if body is None:
        raise ValueError(f"design l = {v.bars.l:g} m, d = {v.bars.d:g} m: {name} has no body bending 1")
    est = r.estimates.get(name)
    margin = {}
    if est is not None:
        if est.body_bending is None:
            raise ValueError(f"design l = {v.bars.l:g} m, d = {v.bars.d:g} m: {name}'s body bending 1 has no "
                             "partner in the estimates' reference: no error estimate")
        margin = {"comfort_estimate": tuple(float(x) for x in est.comfort_error[:, 0]),
                  "bending_estimate": float(est.body_bending)}
    return Evaluation(float(v.bars.l), float(v.bars.d), float(v.fastening.kz), 2.0 * v.bars.m,
                      tuple(float(x) for x in r.results[name].ride.comfort_index[:, 0]), body,
                      design_rule.bar_bending_hz(v), **margin)


def evaluate(base: Vehicle, length, diameter, kz, speeds_kmh, track=OREB176("low"), full: bool = False,
             models: ModelCache | None = None) -> Evaluation:
    """The design's mass, comfort indices, bending frequencies (enriched basis, or the full model)."""
    r = evaluate_case(design_case(base, length, diameter, kz, speeds_kmh, track, full), models)
    return evaluation(r, "full" if full else "enriched")


def confirm(base: Vehicle, e: Evaluation, speeds_kmh, track, kz_bounded: bool) -> tuple[Evaluation, dict]:
    """The full model's evaluation of design ``e`` and the enriched model's errors against it."""
    r = evaluate_case(design_case(base, e.length_m, e.diameter_m, e.kz if kz_bounded else None, speeds_kmh, track,
                                  full=True))
    c, est = r.comparisons["enriched"], r.estimates["enriched"]
    errors = {"body_bending": c.body_bending_error, "comfort_index": c.comfort_error[:, 0].tolist(),
              "frf_norm": float(c.frf_error[0, 0]), "frf_speed_kmh": FRF_SPEED_KMH,
              "body_bending_estimate": est.body_bending, "comfort_index_estimate": est.comfort_error[:, 0].tolist(),
              "frf_norm_estimate": float(est.frf_error[0, 0])}
    return evaluation(r, "full"), errors


def _optimise(at, starts, bounds, target, m0):
    """SLSQP from each start u (scaled [0, 1] variables); every design it evaluates goes through ``at``."""
    aim = target * (1.0 - AIM)  # SLSQP meets its constraints to ~1e-6: aim 1e-4 inside them
    cons = [{"type": "ineq", "fun": lambda u: at(u).comfort_margin(aim) / target},
            {"type": "ineq", "fun": lambda u: at(u).rule_margin / design_rule.RATIO - AIM}]
    for u0 in starts:
        minimize(lambda u: at(u).mass_kg / m0, u0, method="SLSQP", bounds=[(0.0, 1.0)] * len(bounds),
                 constraints=cons, options={"ftol": 1e-6, "eps": 1e-4, "maxiter": 60})


def lightest_bars(base: Vehicle, target: float, speeds_kmh, *, length_bounds, diameter_bounds, kz_bounds=None,
                  track="ore-b176-low") -> dict:
    """The lightest feasible design on the enriched model, and the full model's verdict on it.

    Returns {"enriched": Evaluation of the optimum, "full": the full model's Evaluation of it,
    "errors": the enriched model's errors against the full model there, "confirmed": bool,
    "feasible_found": bool, "evaluations": count, "scan": [Evaluation…]}.
    """
    from carriage.track import track_spectrum

    base = _check(base, target, speeds_kmh, length_bounds, diameter_bounds, kz_bounds)
    track = track_spectrum(track)
    speeds = np.asarray(speeds_kmh, dtype=float)
    bounds = [tuple(length_bounds), tuple(diameter_bounds)] + ([tuple(np.log10(kz_bounds))] if kz_bounds else [])
    lo, hi = np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])
    cache: dict[tuple, Evaluation] = {}

    def at(u):
        x = lo + np.clip(u, 0.0, 1.0) * (hi - lo)
        key = tuple(np.round(x, 12))
        if key not in cache:
            cache[key] = evaluate(base, x[0], x[1], 10.0 ** x[2] if kz_bounds else None, speeds, track)
        return cache[key]

    axes = [np.linspace(0.0, 1.0, SCAN)] * len(bounds)
    scan = [(np.array(u), at(np.array(u))) for u in np.array(np.meshgrid(*axes)).reshape(len(bounds), -1).T]
    feasible = [(u, e) for u, e in scan if e.feasible(target)]
    if not feasible:
        best = min(scan, key=lambda ue: -min(ue[1].comfort_margin(target), ue[1].rule_margin))
        return {"enriched": best[1], "full": None, "errors": None, "confirmed": False, "feasible_found": False,
                "evaluations": len(cache), "scan": [e for _, e in scan]}
    starts = {}  # the lightest feasible scan point of each kz (one start without --kz-bounds)
    for u, e in feasible:
        k = round(float(u[2]), 9) if kz_bounds else 0
        if k not in starts or e.mass_kg < starts[k][1].mass_kg:
            starts[k] = (u, e)
    _optimise(at, [u for u, _ in sorted(starts.values(), key=lambda ue: ue[1].mass_kg)], bounds, target,
              min(e.mass_kg for _, e in feasible))
    best = min((e for e in cache.values() if e.feasible(target)), key=lambda e: e.mass_kg)
    full, errors = confirm(base, best, speeds, track, bool(kz_bounds))
    return {"enriched": best, "full": full, "errors": errors, "confirmed": full.feasible(target),
            "feasible_found": True, "evaluations": len(cache), "scan": [e for _, e in scan]}


def _check(base, target, speeds, length_bounds, diameter_bounds, kz_bounds) -> Vehicle:
    """Every argument before any model is built; the base as the new ABB model."""
    number("--target (comfort index N)", target, "", high=10.0)
    array("--speeds", speeds, "km/h", low=0.0, low_inclusive=False)
    if base.bars is None:
        raise ValueError("the vehicle has no bars to size: give a vehicle file with [bars]")
    span = base.carriage.lc1 - base.carriage.lc2
    for name, b, unit, lo_min, hi_max in (("--length-bounds", length_bounds, "m", 0.0, span),
                                          ("--diameter-bounds", diameter_bounds, "m", 0.0, 1.0),
                                          ("--kz-bounds", kz_bounds, "N/m", 0.0, math.inf)):
        if b is None:
            continue
        lo, hi = (number(f"{name} low", b[0], unit, low=lo_min), number(f"{name} high", b[1], unit, low=lo_min))
        if not lo < hi:
            raise ValueError(f"{name} = {lo:g}:{hi:g} {unit} must be LO:HI with LO < HI")
        if hi >= hi_max:
            raise ValueError(f"{name} high = {hi:g} {unit} must be below {hi_max:g} {unit} (the supports stay between "
                             "the secondary suspensions)" if name == "--length-bounds" else
                             f"{name} high = {hi:g} {unit} must be below {hi_max:g} {unit}")
    v = replace(base, variant=Variant.ABB, modal_values="integrated")  # the bars are resized
    for l in length_bounds:  # the box's corners are valid designs (refused here, before any work, if not)
        for d in diameter_bounds:
            design_vehicle(v, l, d, None if kz_bounds is None else kz_bounds[1])
    return v


def _pair(text: str, name: str) -> tuple[float, float]:
    """LO:HI of a bounds option (carriage.cli.parse_interval; the ranges are checked by _check)."""
    return parse_interval(name, text, ordered=False)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.design", description=__doc__.split("\n\n")[0])
    add_vehicle_arguments(p)
    add_track_argument(p)
    p.add_argument("--target", type=float, required=True, help="comfort index N to meet at every speed")
    p.add_argument("--speeds", nargs="+", default=["250"], metavar="KMH",
                   help="speeds [km/h] > 0: values, lists a,b,c or ranges START:STOP:STEP (250)")
    p.add_argument("--length-bounds", default="3:12", metavar="LO:HI", help="bar length [m] (3:12)")
    p.add_argument("--diameter-bounds", default="0.10:0.25", metavar="LO:HI", help="bar diameter [m] (0.10:0.25)")
    p.add_argument("--kz-bounds", default=None, metavar="LO:HI", help="also size the fastening kz [N/m]")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    args = p.parse_args(argv)
    speeds = parse_value_list("--speeds", args.speeds, "km/h", low=0.0, low_inclusive=False, high=MAX_SPEED_KMH,
                              limit=MAX_SPEEDS, what="speeds")
    base = vehicle_from_args(args)
    track = track_from_args(args)
    kz = None if args.kz_bounds is None else _pair(args.kz_bounds, "--kz-bounds")
    out = lightest_bars(base, args.target, speeds, length_bounds=_pair(args.length_bounds, "--length-bounds"),
                        diameter_bounds=_pair(args.diameter_bounds, "--diameter-bounds"), kz_bounds=kz, track=track)
    if args.json:
        doc = {k: (v.as_dict() if isinstance(v, Evaluation) else v) for k, v in out.items() if k != "scan"}
        json.dump(doc, sys.stdout, indent=1, allow_nan=False)
        sys.stdout.write("\n")
        return 0
    e, f = out["enriched"], out["full"]
    sp = ", ".join(f"{s:g}" for s in speeds)
    if not out["feasible_found"]:
        print(f"no design in the box meets N ≤ {args.target:g} at {sp} km/h and the design rule (enriched model, "
              f"its error estimate as margin; closest: l = {e.length_m:.3f} m, d = {e.diameter_m:.4f} m, "
              f"N = {max(e.comfort_index):.4f}, bound N_full ≤ {e.comfort_bound:.4f}, "
              f"bar/body bending {e.bar_bending_hz / e.body_bending_hz:.2f})")
        return 0
    for name, x in (("enriched model", e), ("full model", f)):
        print(f"{name:15s}: l = {x.length_m:.3f} m, d = {x.diameter_m:.4f} m, kz = {x.kz:.3g} N/m, bars "
              f"{x.mass_kg:.0f} kg; N = " + ", ".join(f"{n:.4f}" for n in x.comfort_index) + f" at {sp} km/h; "
              f"bar bending {x.bar_bending_hz:.2f} Hz vs body bending {x.body_bending_hz:.3f} Hz "
              f"(ratio {x.bar_bending_hz / x.body_bending_hz:.2f})")
    print(margin_text(e, args.target, sp))
    for line in verdict_text(out, args.target):
        print(line)
    return 0


def margin_text(e: Evaluation, target: float, speeds: str) -> str:
    """What margin the design used: the enriched model's error estimates, and the bounds they give."""
    return ("margin: the enriched model's own error estimate (no full model): comfort index "
            + ", ".join(f"{100 * x:.3f} %" for x in e.comfort_estimate) + f" at {speeds} km/h, body bending "
            f"{100 * e.bending_estimate:.3f} %; so N_full ≤ {e.comfort_bound:.4f} ≤ {target:g} and body bending "
            f"≤ {e.body_bending_bound:.3f} Hz ≤ bar bending / {design_rule.RATIO:g}")


def verdict_text(out: dict, target: float) -> list[str]:
    """The errors against the full model beside their estimates, the verdict and, if the full model
    does not confirm, which estimate fell short."""
    err, f = out["errors"], out["full"]
    lines = ["enriched model vs full: body bending " + f"{100 * err['body_bending']:+.3f} % (estimated "
             f"{100 * err['body_bending_estimate']:.3f} %), comfort index "
             + ", ".join(f"{100 * x:+.3f} % (estimated {100 * y:.3f} %)"
                         for x, y in zip(err["comfort_index"], err["comfort_index_estimate"]))
             + f", body-centre FRF {100 * err['frf_norm']:.2f} % (estimated {100 * err['frf_norm_estimate']:.2f} %; "
             f"{err['frf_speed_kmh']:g} km/h)"]
    verdict = "confirms" if out["confirmed"] else "does NOT confirm"
    lines.append(f"the full model {verdict} the design: N ≤ {target:g} and bar bending ≥ {design_rule.RATIO:g} × "
                 f"body bending ({out['evaluations']} enriched-model evaluations)")
    if not out["confirmed"]:
        short = [f"comfort index at speed {i + 1}: estimated {100 * y:.3f} % < actual {100 * abs(x):.3f} %"
                 for i, (x, y) in enumerate(zip(err["comfort_index"], err["comfort_index_estimate"])) if abs(x) > y]
        if err["body_bending"] is not None and abs(err["body_bending"]) > err["body_bending_estimate"]:
            short.append(f"body bending: estimated {100 * err['body_bending_estimate']:.3f} % < actual "
                         f"{100 * abs(err['body_bending']):.3f} %")
        lines.append("why: the estimate fell short of the actual error: " + "; ".join(short) if short else
                     f"why: the full model's N = {max(f.comfort_index):.4f}, ratio "
                     f"{f.bar_bending_hz / f.body_bending_hz:.3f}")
    return lines


if __name__ == "__main__":
    sys.exit(run(main))
