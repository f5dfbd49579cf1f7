"""The design rule for anti-bending bars (docs/model.md §8.1): the bars must not interfere with
the body's bending, so the bars' first bending frequency is at least :data:`RATIO` times the
body's first bending frequency with the bars.

The bars' first bending is one bar's own: free-free or clamped–clamped between its supports,
the same root β₁l = 4.730 of cos βl cosh βl = 1, f = (β₁/l)² √(EI/ρ) / 2π [Hz].
"""

from __future__ import annotations

import math

RATIO = 2.0


def bar_bending_hz(vehicle) -> float:
    """The first bending frequency [Hz] of one bar of ``vehicle`` (ValueError without bars)."""
    b = vehicle.bars
    if b is None:
        raise ValueError("the design rule needs bars: this vehicle has none")
    return float(vehicle.bar_modes(1).frequencies(b.rho, b.EI)[0] / (2 * math.pi))


def margin(bar_hz: float, body_hz: float) -> float:
    """bar / body bending − RATIO: ≥ 0 where the rule is met."""
    return bar_hz / body_hz - RATIO


def met(bar_hz: float, body_hz: float) -> bool:
    return bool(bar_hz >= RATIO * body_hz)
