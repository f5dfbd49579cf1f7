"""Checking a sweep's points before any work (validation.sweep.spec.check_points): the vehicle
file parsed once and each point's edits applied to a copy of the parsed tables, against the
previous way, the file's TOML parsed again for every point (written out here as it was).

Three kinds of Sobol points on the paper's vehicle: (a) bar_length, kz, K (the file's vehicle is
built once and edited as a Vehicle); (b) the same and bar_diameter (whose damping-ratio update,
Vehicle.with_bar_diameter, integrates the bar's first mode: the same cost both ways); (c) a
vehicle-file key, body.bending_stiffness, and bar_length (every point loads the edited tables).
Prints ms per point both ways and their ratio (best of --repeat runs).

Usage: python benchmarks/bench_sweep_check.py [--points N] [--repeat N]
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.timing import best_of  # noqa: E402
from carriage.vehicle_file import vehicle_from_data  # noqa: E402
from validation.sweep.spec import SPECIAL, check_points, default_vehicle_text  # noqa: E402


def reparse_each_point(points, text):
    """The previous check: the file's TOML parsed again for every point."""
    for p in points:
        data = tomllib.loads(text)
        edits = {k: v for k, v in p.items() if k not in SPECIAL}
        for name, value in edits.items():
            sec, _, key = name.rpartition(".")
            data.setdefault(sec, {})[key] = value
        if edits:
            data.setdefault("modelling", {})["modal_values"] = "integrated"
        v = vehicle_from_data(data, "bench")[0].like_for_like()
        if "bar_length" in p:
            v = v.with_bar_length(p["bar_length"])
        if "bar_diameter" in p:
            v = v.with_bar_diameter(p["bar_diameter"])
        if "kz" in p or "K" in p:
            v = v.with_fastening(kz=p.get("kz"), K=p.get("K"))


def kinds(n: int) -> dict[str, list[dict]]:
    from scipy.stats import qmc

    u = qmc.Sobol(4, seed=0).random(n)
    length, diameter = 3 + 9 * u[:, 0], 0.10 + 0.15 * u[:, 1]
    kz, K = 10 ** (7 + 3 * u[:, 2]), 10 ** (-0.3 + 2.3 * u[:, 3])
    ei = 2e9 + 2e9 * u[:, 1]
    return {
        "bar_length, kz, K": [{"bar_length": a, "kz": c, "K": d} for a, c, d in zip(length, kz, K)],
        "bar_length, bar_diameter, kz, K": [{"bar_length": a, "bar_diameter": b, "kz": c, "K": d}
                                            for a, b, c, d in zip(length, diameter, kz, K)],
        "body.bending_stiffness, bar_length": [{"body.bending_stiffness": e, "bar_length": a}
                                               for e, a in zip(ei, length)],
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--points", type=int, default=2048)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args(argv)
    text = default_vehicle_text()
    print(f"{'points':<36} {'re-parse [ms/pt]':>16} {'parse once [ms/pt]':>18} {'ratio':>6}")
    for name, pts in kinds(args.points).items():
        pts = [{k: float(v) for k, v in q.items()} for q in pts]
        old, _ = best_of(lambda: reparse_each_point(pts, text), args.repeat)
        new, _ = best_of(lambda: check_points(pts, text, progress=False), args.repeat)
        print(f"{name:<36} {1e3 * old / len(pts):16.3f} {1e3 * new / len(pts):18.3f} {old / new:6.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
