"""The paper's reduced modal model, generalised to any number of bending modes.

``build(vehicle, body_modes=1, bar_modes=1)`` returns a :class:`carriage.linear.LinearModel`.
"""

from .assembly import BASES, build

__all__ = ["BASES", "build"]
