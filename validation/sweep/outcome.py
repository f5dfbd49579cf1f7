"""What a failed point is, for every engine of the sweep (validation/sweep/engine.py,
validation/sweep/dask_engine.py): one definition, so that their counts agree."""

from __future__ import annotations

import math


def failed(rows: list[dict]) -> bool:
    """A point failed when one of its rows has an "error" value other than None, "" or NaN (the
    nulls a row may carry: point.py writes None, a table read back through pandas NaN); both
    engines count failures with this."""
    def is_error(v) -> bool:
        return v is not None and not (isinstance(v, str) and v == "") and not (isinstance(v, float) and math.isnan(v))

    return any(is_error(r.get("error")) for r in rows)
