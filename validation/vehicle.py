"""``python -m validation.vehicle check FILE [--json]`` and ``python -m validation.vehicle template``.

check: reads a vehicle file (docs/vehicle_file.md), refuses it with exit code 2 and a message
naming the file, the key and the value if it cannot be used, and otherwise shows what follows
from it: masses, the body's and the bars' modal values and free-free bending frequencies, the
body's bending with the bars attached (enriched reduced model) against the design rule "the
bars bend at least twice as high as the body with bars" (docs/model.md §8.1), and the static
deflections under gravity. template: prints the paper's vehicle file, a template to start from.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from carriage import design_rule
from carriage.cli import run
from carriage.parameters import Variant, Vehicle
from carriage.vehicle_file import load_vehicle, template, with_variant

from .evaluation import Case, evaluate
from .registry import ENRICHED, FE, build

GRAVITY = 9.81  # [m/s²]


def static_deflection(vehicle: Vehicle) -> dict:
    """Deflections [m] under the vehicle's own weight (g = 9.81 m/s²), from the truncation-free
    FE reduced model: K q = −g M r with r the rigid unit lift (q for a unit lift of every
    wheelset): secondary and primary springs, and the body's sag at its centre relative to the
    line through the two pivots."""
    m = build(FE, vehicle)
    r = m.static_input_response()
    q = np.linalg.solve(m.K, -GRAVITY * (m.M @ r))
    g = m.geometry
    z = m.body_rows(np.array([g["lc2"], 0.5 * g["lc"], g["lc1"]])) @ q
    zb = m.bogie_rows[:, 0] @ q  # bogie bounce
    mid = z[0] + (z[2] - z[0]) * (0.5 * g["lc"] - g["lc2"]) / (g["lc1"] - g["lc2"])
    return {"secondary_front_m": float(zb[0] - z[2]), "secondary_rear_m": float(zb[1] - z[0]),
            "primary_m": float(-zb.mean()), "body_sag_at_centre_m": float(z[1] - mid)}


def summary(vehicle: Vehicle, meta: dict | None = None) -> dict:
    """What follows from a vehicle (JSON-able; SI units, frequencies in Hz)."""
    c, b = vehicle.carriage, vehicle.bars
    modes = vehicle.body_modes(3)
    out = {
        "name": (meta or {}).get("name"), "illustrative": (meta or {}).get("illustrative", False),
        "variant": vehicle.variant.value,
        "masses_kg": {"body": c.mc, "bogies": 2 * c.mb,
                      "bars": 0.0 if b is None else 2 * b.m},
        "body": {
            "line_density_kg_m": c.rho_c, "bending_stiffness_Nm2": c.EcIc,
            "pitch_inertia_kgm2": vehicle.Jc,
            "free_free_bending_hz": vehicle.body_bending_hz(3).tolist(),
            "modal_mass_kg": float(modes.modal_mass(c.rho_c)[0]),
            "modal_stiffness_N_m": float(modes.modal_stiffness(c.EcIc)[0]),
            "tabulated": None if c.mmc is None else {"modal_mass_kg": c.mmc, "modal_stiffness_N_m": c.kmc},
            "traction_rods": c.has_traction_rods,
        },
        "static_deflection_m": static_deflection(with_variant(vehicle, "none") if b is None else vehicle),
    }
    out["masses_kg"]["total"] = sum(out["masses_kg"].values())
    out["body"]["beam"] = _beam(vehicle)
    if b is not None:
        out.update(_bars(vehicle))
    return out


def _beam(vehicle: Vehicle) -> dict:
    """The body's beam theory: s = EI/(κGA lc²), r² = ρI/(ρ lc²) and the expected shift of the
    free-free bending frequencies from the Euler–Bernoulli body's (relative)."""
    c = vehicle.carriage
    if c.shear_stiffness is None:
        return {"theory": "Euler–Bernoulli", "shear_parameter": 0.0, "rotary_parameter": 0.0}
    eb, own = vehicle.body_bending_hz(3, euler_bernoulli=True), vehicle.body_bending_hz(3)
    return {"theory": "Timoshenko", "shear_parameter": c.shear_parameter, "rotary_parameter": c.rotary_parameter,
            "euler_bernoulli_hz": eb.tolist(), "shift_rel": (own / eb - 1.0).tolist()}


def _bars(vehicle: Vehicle) -> dict:
    """The bars and the design rule: their own bending against the body's with them (the enriched
    model of the new ABB model, like-for-like)."""
    b = vehicle.bars
    bar_hz = design_rule.bar_bending_hz(vehicle)
    r = evaluate(Case(with_variant(vehicle, Variant.ABB), (ENRICHED,), reference=None))
    body_hz = r.body_bending_hz("enriched")
    out = {"bars": {"mass_one_kg": b.m, "length_m": b.l, "bending_stiffness_Nm2": b.EI, "axial_stiffness_N_m": b.k,
                    "bending_1_hz": bar_hz,
                    "note": "one bar's first bending, free-free or clamped-clamped between the supports (the same "
                            "root 4.730 of cos βl cosh βl = 1)"}}
    model = r.results["enriched"].model.name + f", kz = {vehicle.fastening.kz:g} N/m, K = {vehicle.fastening.K:g}"
    out["design_rule"] = {"body_bending_with_bars_hz": body_hz, "bar_bending_hz": bar_hz,
                          "ratio": None if body_hz is None else bar_hz / body_hz,
                          "required_ratio": design_rule.RATIO,
                          "met": None if body_hz is None else design_rule.met(bar_hz, body_hz), "model": model}
    return out


def _print(s: dict, file) -> None:
    w = file.write
    tag = " (illustrative values)" if s["illustrative"] else ""
    w(f"vehicle {s['name']}{tag}, variant {s['variant']}\n")
    m = s["masses_kg"]
    w(f"  masses: body {m['body']:.0f} kg, bogies {m['bogies']:.0f} kg, bars {m['bars']:.0f} kg, "
      f"total {m['total']:.0f} kg\n")
    bo = s["body"]
    w(f"  body: EI {bo['bending_stiffness_Nm2']:.4g} N m², {bo['line_density_kg_m']:.4g} kg/m, "
      f"pitch inertia {bo['pitch_inertia_kgm2']:.6g} kg m², traction rods: "
      f"{'yes' if bo['traction_rods'] else 'none'}\n")
    w("  body free-free bending: " + ", ".join(f"{f:.3f}" for f in bo["free_free_bending_hz"]) + " Hz\n")
    beam = bo["beam"]
    if beam["theory"] == "Euler–Bernoulli":
        w("  body beam: Euler–Bernoulli (no shear_stiffness given)\n")
    else:
        w(f"  body beam: Timoshenko, s = EI/(κGA lc²) = {beam['shear_parameter']:.4g}, r² = ρI/(ρ lc²) = "
          f"{beam['rotary_parameter']:.4g}; bending shifted from the Euler–Bernoulli body's "
          + ", ".join(f"{e:.3f}" for e in beam["euler_bernoulli_hz"]) + " Hz by "
          + ", ".join(f"{100 * x:+.2f}" for x in beam["shift_rel"]) + " %\n")
    line = f"  body bending 1 modal mass {bo['modal_mass_kg']:.6g} kg, stiffness {bo['modal_stiffness_N_m']:.6g} N/m"
    if bo["tabulated"]:
        t = bo["tabulated"]
        line += (f" (tabulated {t['modal_mass_kg']:.6g} kg, {t['modal_stiffness_N_m']:.6g} N/m: "
                 f"{100 * (t['modal_mass_kg'] / bo['modal_mass_kg'] - 1):+.3f} %, "
                 f"{100 * (t['modal_stiffness_N_m'] / bo['modal_stiffness_N_m'] - 1):+.3f} %)")
    w(line + "\n")
    if "bars" in s:
        b, d = s["bars"], s["design_rule"]
        w(f"  bars: l = {b['length_m']:.3f} m, {b['mass_one_kg']:.1f} kg each, EI {b['bending_stiffness_Nm2']:.4g} "
          f"N m², axial k {b['axial_stiffness_N_m']:.4g} N/m, bending 1 {b['bending_1_hz']:.2f} Hz\n")
        if d["body_bending_with_bars_hz"] is None:
            w(f"  design rule bar bending >= {d['required_ratio']:g} x body bending with bars: bar bending "
              f"{d['bar_bending_hz']:.2f} Hz; no mode of the coupled model is the body's first bending (the bars' "
              f"modes mix with it: {d['model']})\n")
        else:
            verdict = "met" if d["met"] else "NOT met"
            w(f"  design rule bar bending >= {d['required_ratio']:g} x body bending with bars: "
              f"{d['bar_bending_hz']:.2f} vs {d['body_bending_with_bars_hz']:.3f} Hz (ratio {d['ratio']:.2f}): "
              f"{verdict} ({d['model']})\n")
    sd = s["static_deflection_m"]
    w(f"  static deflection under gravity: secondary {1e3 * sd['secondary_front_m']:.1f} / "
      f"{1e3 * sd['secondary_rear_m']:.1f} mm (front / rear), primary {1e3 * sd['primary_m']:.1f} mm, "
      f"body sag at the centre {1e3 * sd['body_sag_at_centre_m']:.2f} mm\n")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.vehicle", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("check", help="check a vehicle file and show what follows from it")
    c.add_argument("file", help="vehicle file (TOML)")
    c.add_argument("--json", action="store_true", help="print the summary as JSON")
    sub.add_parser("template", help="print the paper's vehicle file, a template to start from")
    args = p.parse_args(argv)
    if args.command == "template":
        sys.stdout.write(template())
        return 0
    vehicle, meta = load_vehicle(args.file)
    s = summary(vehicle, meta)
    if args.json:
        json.dump(s, sys.stdout, indent=1, allow_nan=False)
        sys.stdout.write("\n")
    else:
        _print(s, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
