"""The full model's shear-deformable (Timoshenko) body: mesh convergence and round-off.

1. The body alone, free–free, on the model's graded body mesh, against the closed-form
   frequency equation (tests/timoshenko_closed_form.py): relative error of bending 1–3 and the
   observed order ln(e(n)/e(n'))/ln(n'/n) (the linear element: 2).
2. The whole carriage (like-for-like, the none and new-ABB variants): every mode below 30 Hz of
   the mesh 4n + 4·8 MAC-paired with the mesh n + 8 (body and bars refined together, as the
   harness's mesh study does); the largest |f_n / f_4n − 1| is what the mesh gate (0.05 %) tests.
3. Round-off of the damped modes: the state-space eigenvalues (carriage.modes.damped_modes)
   against the damped eigenvalues of the same M, C, K computed in the undamped modal basis
   (Φᵀ C Φ with Ω², a small well-scaled state matrix of the modes kept): the largest relative
   difference of the frequencies below 30 Hz, per mesh.
5. Shear-deformable bars (κ = 0.9, ν = 0.3 for the solid round bars): bar elements n against 4n
   with the Timoshenko body at 144 elements, modes below 30 Hz (and the bars' modes to 60 Hz).
4. Cost: build + linearise on the default meshes, Timoshenko against Euler–Bernoulli (ratio),
   and the eigen-solutions.

Usage: OPENBLAS_NUM_THREADS=1 python benchmarks/bench_timoshenko_mesh.py [--quick] [--s 5e-3] [--radius 1.2]
(the paper's vehicle with κGA = EcIc/(s lc²) and ρI = ρ r², r the radius of gyration [m]).
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import scipy.linalg as sla

ROOT = Path(__file__).resolve().parents[1]


def shear_vehicle(variant: str, s: float, radius: float):
    """The paper's vehicle (like-for-like) with a shear-deformable body: s = EI/(κGA L²), ρI = ρ r²."""
    from carriage.parameters import paper_vehicle

    v = paper_vehicle(variant).like_for_like()
    c = v.carriage
    return replace(v, carriage=replace(c, shear_stiffness=c.EcIc / (s * c.lc**2), rotary_inertia=c.rho_c * radius**2))


def body_alone(v, meshes) -> None:
    from models.builder import build_free_body
    from timoshenko_closed_form import free_free_frequencies_hz

    c = v.carriage
    exact = np.array(free_free_frequencies_hz(c.lc, c.rho_c, c.EcIc, c.shear_stiffness, c.rotary_inertia, 3), float)
    print(f"1. body alone, closed form bending 1–3: {np.round(exact, 5).tolist()} Hz")
    print(f"{'elements':>9} {'e1':>10} {'e2':>10} {'e3':>10} {'order1':>7} {'order3':>7}")
    prev = None
    for n in meshes:
        _, mbs, _, _ = build_free_body(v, n)
        M, K, _ = mbs.ComputeLinearizedSystem()
        f = np.sqrt(np.abs(sla.eigh(K, M, eigvals_only=True)[3:6])) / (2 * np.pi)
        e = f / exact - 1
        order = ["" if prev is None else f"{np.log(prev[1][k] / e[k]) / np.log(n / prev[0]):.2f}" for k in (0, 2)]
        print(f"{n:>9} {e[0]:>10.2e} {e[1]:>10.2e} {e[2]:>10.2e} {order[0]:>7} {order[1]:>7}")
        prev = (n, e)


def carriage_gate(v, meshes, bar: int = 8) -> None:
    from carriage.modes import undamped_modes
    from carriage.pairing import pair_modes
    from models import build_linear

    print(f"2. whole carriage ({v.variant.value}): mesh n + {bar} against 4n + {4 * bar}, modes below 30 Hz")
    for n in meshes:
        t0 = time.perf_counter()
        a = build_linear(v, n, bar if v.variant.value == "abb" else None)
        t1 = time.perf_counter()
        b = build_linear(v, 4 * n, 4 * bar if v.variant.value == "abb" else None)
        ma, mb = undamped_modes(a, below_hz=45.0), undamped_modes(b, below_hz=30.0)
        pairs = pair_modes(a, ma, b, mb, below_hz=30.0, min_mac=0.9)
        worst = max(pairs, key=lambda p: abs(p.rel_error))
        print(f"  n = {n:4d}: build+linearise {t1 - t0:.2f} s; {len(pairs)} pairs (of {mb.frequency_hz.size}); "
              f"largest |f_n/f_4n − 1| = {abs(worst.rel_error):.2e} ({worst.label}, {worst.freq_b:.4f} Hz)")
        for p in pairs:
            if "body bending" in p.label:
                print(f"      {p.label}: {p.freq_a:.5f} vs {p.freq_b:.5f} Hz ({p.rel_error:+.2e})")


def modal_basis_damped(model, below_hz: float = 30.0) -> np.ndarray:
    """Damped frequencies [Hz] below ``below_hz`` from the undamped modal basis (all modes kept:
    Φᵀ C Φ and Ω² in the state matrix of the modal coordinates, which is well scaled)."""
    w2, phi = sla.eigh(model.K, model.M)
    Cm = phi.T @ model.C @ phi
    n = w2.size
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(w2), -Cm]])
    lam = sla.eigvals(A)
    lam = lam[lam.imag > 0]
    f = np.sort(np.abs(lam) / (2 * np.pi))
    return f[f < below_hz]


def damped_round_off(v, meshes, bar: int = 8) -> None:
    from models import build_linear

    print(f"3. damped round-off ({v.variant.value}): state-space eig against the modal-basis damped modes")
    for n in meshes:
        m = build_linear(v, n, bar if v.variant.value == "abb" else None)
        t0 = time.perf_counter()
        lam = np.asarray(m.eig()[0])  # the state-space eigen-solution the harness's damped modes use
        t_eig = time.perf_counter() - t0
        f_ss = np.sort(np.abs(lam[lam.imag > 0]) / (2 * np.pi))
        f_ss = f_ss[f_ss < 30.0]
        f_mb = modal_basis_damped(m)
        k = min(f_ss.size, f_mb.size)
        err = np.max(np.abs(f_ss[:k] / f_mb[:k] - 1)) if k else float("nan")
        print(f"  n = {n:4d} ({m.n} coordinates): {k} modes below 30 Hz, largest relative difference {err:.2e} "
              f"(state-space eig {t_eig:.1f} s)")


def cost(v, repeat: int = 3) -> None:
    """Build + linearise of the default mesh: the Timoshenko body against the Euler–Bernoulli one
    (best of ``repeat``, interleaved), and the undamped and damped eigen-solutions."""
    from timing import best_of

    from models import build_linear

    print(f"4. cost ({v.variant.value}): build + linearise, default meshes, best of {repeat}")
    eb = v.euler_bernoulli()
    t_t, m_t = best_of(lambda: build_linear(v), repeat)
    t_e, m_e = best_of(lambda: build_linear(eb), repeat)
    print(f"  Timoshenko {m_t.name}: {t_t:.3f} s; Euler–Bernoulli {m_e.name}: {t_e:.3f} s; ratio {t_t / t_e:.1f}")
    for name, m in (("Timoshenko", m_t), ("Euler–Bernoulli", m_e)):
        t_h, _ = best_of(lambda: sla.eigh(m.K, m.M), repeat)
        t_s, _ = best_of(lambda: sla.eig(m.state_space().A), 1)
        print(f"  {name} ({m.n} coordinates): undamped eigh {t_h:.3f} s, damped eig {t_s:.3f} s")


def shear_bars(v, kappa: float = 0.9, poisson: float = 0.3):
    """``v`` with solid round bars made shear-deformable: κGA = κ E/(2(1 + ν)) π d²/4, ρI = ρ d²/16."""
    import math

    b = v.bars
    kga = kappa * b.E / (2 * (1 + poisson)) * math.pi * b.d**2 / 4
    return replace(v, bars=replace(b, shear_stiffness=kga, rotary_inertia=b.rho * b.d**2 / 16))


def bar_gate(v, meshes, body: int = 144) -> None:
    """The bars' mesh: bar elements n against 4n at ``body`` body elements, modes below 30 Hz, and
    the free bar pair alone against its closed form."""
    from carriage.modes import undamped_modes
    from carriage.pairing import pair_modes
    from models import build_linear
    from timoshenko_closed_form import free_free_frequencies_hz

    b = v.bars
    exact = np.array(free_free_frequencies_hz(b.l, b.rho, b.EI, b.shear_stiffness, b.rotary_inertia, 2), float)
    print(f"5. Timoshenko bars (s = {b.shear_parameter:.3g}): free bar closed form {np.round(exact, 4).tolist()} Hz")
    for n in meshes:
        a = build_linear(v, body, n)
        fine = build_linear(v, body, 4 * n)
        ma, mb = undamped_modes(a, below_hz=90.0), undamped_modes(fine, below_hz=60.0)
        pairs = pair_modes(a, ma, fine, mb, below_hz=60.0, min_mac=0.9)
        low = [p for p in pairs if p.freq_b < 30.0]
        worst = max(low, key=lambda p: abs(p.rel_error))
        bars = [f"{p.label} {p.freq_a:.4f}/{p.freq_b:.4f} ({p.rel_error:+.1e})" for p in pairs if "bars" in p.label]
        print(f"  bars {n:3d} vs {4 * n}: largest below 30 Hz {abs(worst.rel_error):.2e} ({worst.label}); {'; '.join(bars)}")


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--quick", action="store_true")
    p.add_argument("--s", type=float, default=5e-3, help="shear parameter s = EI/(κGA L²)")
    p.add_argument("--radius", type=float, default=1.2, help="radius of gyration of the section [m]")
    p.add_argument("--part", default="1234", help="which parts to run (digits)")
    a = p.parse_args(argv)
    for path in (str(ROOT), str(ROOT / "tests"), str(ROOT / "benchmarks")):  # the project and the tests' closed form
        if path not in sys.path:
            sys.path.insert(0, path)
    v_none, v_abb = shear_vehicle("none", a.s, a.radius), shear_vehicle("abb", a.s, a.radius)
    if "1" in a.part:
        body_alone(v_none, (24, 48, 96, 192) if a.quick else (24, 48, 96, 144, 192, 288, 384, 576))
    if "2" in a.part:
        for v in (v_none, v_abb):
            carriage_gate(v, (48, 96) if a.quick else (72, 96, 120, 144, 192))
    if "3" in a.part:
        for v in (v_abb, v_none) if "abb-first" in a.part else (v_none, v_abb):
            damped_round_off(v, (144, 288) if a.quick else (144, 288, 576))
    if "5" in a.part:
        bar_gate(shear_bars(v_abb), (8, 16, 32, 64))
    if "4" in a.part:
        for v in (v_none, v_abb):
            cost(v)


if __name__ == "__main__":
    main()
