"""The free–free uniform Timoshenko beam's bending frequencies from its frequency equation —
the tests' independent reference for the shear-deformable body (no finite elements).

Equations (w deflection, ψ section rotation, harmonic at ω):
    κGA (w'' − ψ') + ρ ω² w = 0,    EI ψ'' + κGA (w' − ψ) + ρI ω² ψ = 0.
With w ∝ e^{λx}: κGA EI λ⁴ + ω² (κGA ρI + ρ EI) λ² + ρ ω² (ρI ω² − κGA) = 0, a quadratic in
λ²; below the cut-off ω² < κGA/ρI its roots are α² > 0 and −β² < 0, and
    w = C1 cosh αx + C2 sinh αx + C3 cos βx + C4 sin βx,
    ψ = a (C1 sinh αx + C2 cosh αx) + b (−C3 sin βx + C4 cos βx),
    a = α + k/α,  b = β − k/β,  k = ρ ω²/κGA.
Free ends: bending moment EI ψ' = 0 and shear force κGA (w' − ψ) = 0 at x = 0 and L; the
frequencies are the zeros of the 4 × 4 determinant, found by sign changes on a grid and
bisection in 40-digit arithmetic (mpmath), so that cosh αL does not swamp it. Typed from
the equations above, not from the project's code.
"""

from __future__ import annotations

import math

import mpmath as mp


def _determinant(omega, length, rho, EI, kGA, rhoI):
    w2 = omega * omega
    A, B, C = kGA * EI, w2 * (kGA * rhoI + rho * EI), rho * w2 * (rhoI * w2 - kGA)
    root = mp.sqrt(B * B - 4 * A * C)
    mu_plus, mu_minus = (-B + root) / (2 * A), (-B - root) / (2 * A)
    if not (mu_plus > 0 and mu_minus < 0):
        raise ValueError("above the cut-off frequency √(κGA/ρI): the second spectrum is not covered here")
    alpha, beta = mp.sqrt(mu_plus), mp.sqrt(-mu_minus)
    k = rho * w2 / kGA
    a, b = alpha + k / alpha, beta - k / beta

    def rows(x):
        ch, sh, c, s = mp.cosh(alpha * x), mp.sinh(alpha * x), mp.cos(beta * x), mp.sin(beta * x)
        moment = [a * alpha * ch, a * alpha * sh, -b * beta * c, -b * beta * s]  # ψ' per C1..C4
        shear = [-(k / alpha) * sh, -(k / alpha) * ch, -(k / beta) * s, (k / beta) * c]  # w' − ψ
        return [moment, shear]

    return mp.det(mp.matrix(rows(mp.mpf(0)) + rows(mp.mpf(length))))


def free_free_frequencies_hz(length: float, rho: float, EI: float, kGA: float, rhoI: float = 0.0,
                             n: int = 3) -> list[float]:
    """The first ``n`` bending frequencies [Hz] of a free–free uniform Timoshenko beam: length
    [m], line density ρ [kg/m], EI [N m²], κGA [N], ρI [kg m] (0: no rotary inertia)."""
    with mp.workdps(40):
        L, r, E, G, J = (mp.mpf(v) for v in (length, rho, EI, kGA, rhoI))
        f_eb = 22.3733 / (2 * math.pi * length**2) * math.sqrt(EI / rho)  # Euler–Bernoulli bending 1
        grid = [f_eb * 0.05 * (1 + i) for i in range(60 * n)]  # steps of 5 % of f_EB1
        cut = math.inf if rhoI == 0 else math.sqrt(kGA / rhoI) / (2 * math.pi)
        found, prev = [], None
        for f in grid:
            if f >= cut:
                break
            d = _determinant(2 * mp.pi * f, L, r, E, G, J)
            if prev is not None and mp.sign(d) != mp.sign(prev[1]):
                lo, hi, dlo = prev[0], f, prev[1]
                for _ in range(80):
                    mid = 0.5 * (lo + hi)
                    dm = _determinant(2 * mp.pi * mid, L, r, E, G, J)
                    if mp.sign(dm) == mp.sign(dlo):
                        lo, dlo = mid, dm
                    else:
                        hi = mid
                found.append(0.5 * (lo + hi))
                if len(found) == n:
                    return found
            prev = (f, d)
    raise ValueError(f"fewer than {n} bending frequencies below the grid's end or the cut-off {cut:g} Hz")
