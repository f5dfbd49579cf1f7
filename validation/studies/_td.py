"""Import shim: validation.timedomain.run_case (another helper's module), or Unavailable."""

from __future__ import annotations

from .. import cases


def run_case(vehicle, speed, **kw):
    try:
        from ..timedomain import run_case as rc
        import models.timedomain  # noqa: F401  (models.simulate)
    except ImportError as e:
        raise cases.Unavailable(str(e)) from None
    return rc(vehicle, speed, **kw)
