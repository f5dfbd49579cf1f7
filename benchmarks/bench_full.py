"""Benchmark and studies of the full (Exudyn) model; prints ratios of two ways in one run.

1. FRF over 2000 frequencies (0.5–100 Hz, four points): complex state-space modes
   (carriage.frf method="modal") against the batched direct solve (method="direct"):
   largest relative difference and speed ratio (best of interleaved repeats).
2. Time domain: the earlier integration against the fast one, same case (bench_timedomain.py).
3. Step size: harmonic steady-state error against the FRF at 20–90 Hz for three steps.
4. Studies behind the defaults: free-free body against the closed form, mesh convergence
   with the bars attached, body axial stiffness, gravity, and the reduced model with many
   modes against the full one.

Usage: python benchmarks/bench_full.py [--repeat R] [--quick] [--threads N]
(--threads sets OPENBLAS_NUM_THREADS before numpy loads, the same for both ways; default 1:
on a shared 2-core machine, BLAS threads fighting for cores slow small solves ~10×.)
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path


def _parse():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repeat", type=int, default=3, help="interleaved repeats (best time kept)")
    p.add_argument("--quick", action="store_true", help="smaller studies")
    p.add_argument("--threads", type=int, default=1, help="BLAS threads (default 1)")
    p.add_argument("--vehicle", default=None, metavar="FILE", help="vehicle file (default: the paper's)")
    return p.parse_args()


ARGS = _parse() if __name__ == "__main__" else None
if ARGS is not None:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", str(ARGS.threads))
    os.environ.setdefault("OMP_NUM_THREADS", str(ARGS.threads))

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_reduced import best_times  # noqa: E402  (interleaved repeats, best time kept)

import models  # noqa: E402
import reduced  # noqa: E402
from carriage.frf import as_omega, track_frf, wheelset_response  # noqa: E402
from carriage.modes import damped_modes  # noqa: E402
from validation.catalogue import Catalogue  # noqa: E402

CAT = Catalogue.from_files(ARGS.vehicle if ARGS is not None else None)


def paper_vehicle(variant="abb", **fastening):
    """The benchmark's vehicle (default: the paper's) as a variant, with a fastening."""
    v = CAT.variant(variant)
    return v.with_fastening(**fastening) if fastening else v
from carriage.track import random_track  # noqa: E402
from validation.full_defaults import (axial_stiffness_study, free_free_body, gravity_study,  # noqa: E402
                            mesh_study, tracked_frequencies)
from models.timedomain import DEFAULT_STEP, HarmonicProfile, simulate  # noqa: E402

V = 200 / 3.6


def bench_frf(repeat):
    print("== 1. FRF, 2000 frequencies, modal (state-space modes) vs direct batched solve ==")
    omega = as_omega(np.linspace(0.5, 100.0, 2000))
    for var in ("none", "spring", "abb"):
        lin = models.build_linear(paper_vehicle(var).like_for_like())
        pts = ["body-centre", "bogie1", "bogie2"] + (["bar-centre"] if lin.has_bars else [])
        rows, _ = lin.output_rows(pts)
        (td, tm), (Hd, Hm) = best_times(lambda: wheelset_response(lin, omega, rows, "direct"),
                                        lambda: wheelset_response(lin, omega, rows, "modal"), repeat)
        err = float(np.max(np.abs(Hm - Hd)) / np.max(np.abs(Hd)))
        pointwise = float(np.max(np.abs(Hm - Hd) / np.abs(Hd)))
        print(f"  {var:6s} n = {lin.n:3d}: direct {td:.3f} s, modal {tm:.3f} s, ratio ×{td / tm:.1f}; "
              f"max |ΔH|/max|H| = {err:.1e}, max pointwise relative = {pointwise:.1e}")


def bench_timedomain(quick):
    """The earlier time integration against the fast one on the same case: bench_timedomain.py."""
    import bench_timedomain

    bench_timedomain.main(["--repeat", "1"] + (["--vehicle", ARGS.vehicle] if ARGS and ARGS.vehicle else []))


def bench_step(quick):
    print("== 3. Step size: harmonic steady state vs FRF, body-centre acceleration ==")
    v = paper_vehicle("abb", K=5.0).like_for_like()
    lin = models.build_linear(v)
    freqs = (20.0, 50.0, 90.0) if not quick else (50.0,)
    print("  f [Hz]  " + "  ".join(f"h = {h * 1e3:.2f} ms" for h in (1e-3, 5e-4, 2.5e-4)))
    for f in freqs:
        errs = []
        for h in (1e-3, 5e-4, 2.5e-4):
            sim = simulate(v, HarmonicProfile(1e-3, V / f), speed_kmh=3.6 * V, duration_s=10.0 / f, step_s=h,
                           initial="steady-state")
            w = 2 * np.pi * f
            sel = sim.t >= sim.t[-1] - 4 / f - 1e-9
            B = np.column_stack([np.cos(w * sim.t[sel]), -np.sin(w * sim.t[sel])])
            out = []
            for p in ("body-centre", "bar-centre"):
                c = np.linalg.lstsq(B, sim.acceleration[p][sel], rcond=None)[0]
                H = track_frf(lin, [f], p, speed_kmh=3.6 * V, acceleration=True)[p][0]
                out.append(abs((c[0] + 1j * c[1]) / 1e-3 / H - 1))
            errs.append(max(out))
        print(f"  {f:6.1f}  " + "  ".join(f"{100 * e:12.3f} %" for e in errs))


def studies(quick):
    print("== 4a. Free-free ANCF body vs closed form (bending 1–3), relative error ==")
    v = paper_vehicle("none")
    for nb in (12, 18, 24, 36, 48):
        f, ex = free_free_body(v, nb)
        f = np.sort(f)
        print(f"  {nb:3d} elements: rigid {np.round(f[:3], 5).tolist()} Hz, bending "
              + ", ".join(f"{x:.5f} Hz ({100 * (x / e - 1):+.5f} %)" for x, e in zip(f[3:], ex)))

    print("== 4b. Mesh convergence with the bars attached (Hz) ==")
    nbs = (6, 12, 24, 48) if quick else (6, 12, 24, 48, 96)
    nrs = (2, 4, 8, 16) if quick else (2, 4, 8, 16, 32)
    for var in ("spring", "abb"):
        for r in mesh_study(paper_vehicle(var).like_for_like(), nbs, nrs):
            print(f"  {var:6s} body {r.pop('body_elements'):3d} bars {r.pop('bar_elements'):3d}: "
                  + ", ".join(f"{k} {x:.5f}" for k, x in r.items()))

    print("== 4c. Body axial stiffness EA (Hz) ==")
    for var in ("spring", "abb"):
        for r in axial_stiffness_study(paper_vehicle(var).like_for_like()):
            print(f"  {var:6s} EA = {r.pop('body_axial_stiffness'):.0e} N: "
                  + ", ".join(f"{k} {x:.5f}" for k, x in r.items()))

    print("== 4d. Gravity: linearised about the static equilibrium vs left out ==")
    for var in ("none", "spring", "abb"):
        labels, a, b = gravity_study(paper_vehicle(var).like_for_like(), 70.0)
        print(f"  {var}: " + "; ".join(f"{lab} {x:.4f} → {y:.4f} ({100 * (y / x - 1):+.3f} %)"
                                     for lab, x, y in zip(labels, a, b)))

    print("== 4e. Reduced model with N body (N/3 bar) modes vs full: body bending 1 (Hz) ==")
    for var in ("spring", "abb"):
        v = paper_vehicle(var).like_for_like()
        full = tracked_frequencies(models.build_linear(v))["carriage body bending 1"]
        line = [f"full {full:.4f}"]
        for n in (1, 3, 10, 30, 60):
            r = tracked_frequencies(reduced.build(v, n, max(1, n // 3)))["carriage body bending 1"]
            line.append(f"N={n}: {r:.4f} ({100 * (r / full - 1):+.2f} %)")
        print(f"  {var:6s} " + ", ".join(line))

    print("== 4f. Damping of the full model (abb, K = ∞): ζ grows ∝ frequency on bending modes ==")
    dm = damped_modes(models.build_linear(paper_vehicle("abb").like_for_like()))
    keep = dm.frequency_hz < 130
    print("  " + "; ".join(f"{lab} {f:.2f} Hz ζ={z:.4f}" for f, z, lab in
                           zip(dm.frequency_hz[keep], dm.damping_ratio[keep], np.array(dm.labels)[keep])))


def main():
    args = ARGS
    print(f"BLAS threads: {os.environ.get('OPENBLAS_NUM_THREADS')}")
    bench_frf(args.repeat)
    bench_timedomain(args.quick)
    bench_step(args.quick)
    studies(args.quick)


if __name__ == "__main__":
    main()
