"""The paper's reduced modal model, generalised to any number of modes and other bases.

``build(vehicle, body_modes=None, bar_modes=None, *, basis="modal", **options)`` returns a
:class:`carriage.linear.LinearModel`: :func:`reduced.bases.make_bases` makes the bases,
:func:`reduced.assembly.assemble` assembles the vehicle on them.
"""

from carriage.linear import LinearModel
from carriage.parameters import Vehicle

from .assembly import assemble
from .bases import BASES, make_bases


def build(vehicle: Vehicle, body_modes=None, bar_modes=None, *, basis: str = "modal", **options) -> LinearModel:
    """The reduced model of ``vehicle`` on the named basis (:data:`reduced.bases.BASES`)."""
    if not isinstance(vehicle, Vehicle):
        raise ValueError(f"vehicle = {vehicle!r} must be a carriage.parameters.Vehicle")
    return assemble(vehicle, *make_bases(vehicle, basis, body_modes, bar_modes, **options))


__all__ = ["BASES", "assemble", "build", "make_bases"]
