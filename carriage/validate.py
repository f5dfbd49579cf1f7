"""Input checks shared by every package: a ValueError naming the parameter and its range."""

from __future__ import annotations


def integer(name: str, value, low: int, high: int | None = None) -> int:
    """``value`` as an int if it is a whole number in [low, high] (high None: no upper bound)."""
    try:
        ok = int(value) == value and value >= low and (high is None or value <= high)
    except (TypeError, ValueError, OverflowError):  # nan, inf, non-numbers
        ok = False
    if not ok:
        rng = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} = {value!r} must be an integer {rng}")
    return int(value)
