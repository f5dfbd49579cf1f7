"""Benchmark: spectral ride sweep, phase method (one solve per frequency) vs one solve per speed.

    python benchmarks/bench_ride.py [--model reduced|full] [--speeds START:STOP:STEP] [--repeat N]

Both ways use the same frequency grid, point and integration; the script checks that they
agree and prints their wall times and ratio.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np
from scipy import integrate

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks.timing import best_of  # noqa: E402
from carriage.comfort import wb_magnitude  # noqa: E402
from carriage.frf import choose_method, track_frf  # noqa: E402
from carriage.ride import spectral_ride  # noqa: E402
from carriage.track import track_psd  # noqa: E402
from validation.catalogue import Catalogue  # noqa: E402
from validation.ride import parse_speeds  # noqa: E402


def per_speed(model, point, speeds_kmh, f, method):
    """r.m.s. and N = 6 aw, solving the model at every frequency for each speed."""
    w = 2 * np.pi * f
    wb2 = wb_magnitude(f) ** 2
    a, n = np.zeros(len(speeds_kmh)), np.zeros(len(speeds_kmh))
    for i, vk in enumerate(speeds_kmh):
        if vk == 0:
            continue
        V = vk / 3.6
        Ha = track_frf(model, f, point, speed_kmh=vk, acceleration=True, method=method)[point]
        ga = np.abs(Ha) ** 2 * track_psd(w / V) / V
        a[i] = np.sqrt(integrate.simpson(ga, x=w))
        n[i] = 6 * np.sqrt(integrate.simpson(ga * wb2, x=w))
    return a, n


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--model", choices=["reduced", "full"], default="reduced")
    p.add_argument("--speeds", default="0:250:10")
    p.add_argument("--point", default="body-centre")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--vehicle", default=None, metavar="FILE", help="vehicle file (default: the paper's)")
    args = p.parse_args(argv)
    speeds = parse_speeds(args.speeds)
    v = Catalogue.from_files(args.vehicle).design
    if args.model == "full":
        import models

        model = models.build_linear(v.like_for_like())
    else:
        import reduced

        model = reduced.build(v)
    method = choose_method(model, "auto")
    t_phase, r = best_of(lambda: spectral_ride(model, args.point, speeds), args.repeat)
    f = r.freq_hz
    t_solve, (a, n) = best_of(lambda: per_speed(model, args.point, speeds, f, method), args.repeat)
    err = max(np.max(np.abs(a - r.rms_acceleration[:, 0]) / np.maximum(a, 1e-300) * (a > 0)),
              np.max(np.abs(n - r.comfort_index[:, 0]) / np.maximum(n, 1e-300) * (n > 0)))
    print(f"model {model.name} (n = {model.n}, {method}), point {args.point}, {speeds.size} speeds, "
          f"{f.size} frequencies")
    print(f"phase method (one solve per frequency): {t_phase:8.3f} s")
    print(f"solve per speed:                        {t_solve:8.3f} s")
    print(f"ratio solve-per-speed / phase:          {t_solve / t_phase:8.1f}")
    print(f"max relative difference of the values:  {err:.2e}")
    return 0 if err < 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
