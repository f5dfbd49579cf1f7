"""The tests' Timoshenko reference itself: its κGA → ∞, ρI = 0 limit is the Euler–Bernoulli
beam, whose free–free frequencies (βl)² √(EI/ρ)/(2π l²) with βl = 4.730041, 7.853205, 10.995608
(the roots of cos βl cosh βl = 1, typed here) are known independently."""

import math

import pytest

from timoshenko_closed_form import free_free_frequencies_hz

L, RHO, EI = 26.4, 34000 / 26.4, 3.158e9
ROOTS = (4.730040744862704, 7.853204624095838, 10.995607838001671)


def test_the_euler_bernoulli_limit():
    """s = 1e-9 moves the frequencies by O(s (βl)²) ≈ 1e-7 at most (bending 3): 1e-6 allows it."""
    got = free_free_frequencies_hz(L, RHO, EI, EI / (1e-9 * L * L), 0.0, 3)
    want = [(b / L) ** 2 * math.sqrt(EI / RHO) / (2 * math.pi) for b in ROOTS]
    assert got == pytest.approx(want, rel=1e-6)


def test_shear_and_rotary_inertia_lower_every_frequency():
    s = 5e-3
    shear = free_free_frequencies_hz(L, RHO, EI, EI / (s * L * L), 0.0, 3)
    both = free_free_frequencies_hz(L, RHO, EI, EI / (s * L * L), RHO * 1.2**2, 3)
    eb = [(b / L) ** 2 * math.sqrt(EI / RHO) / (2 * math.pi) for b in ROOTS]
    assert all(x < e for x, e in zip(shear, eb)) and all(y < x for x, y in zip(shear, both))
