"""Design-space sweeps of the reduced and full models (docs/sweep.md).

- :mod:`.spec`: parameters, ranges, sampling, point keys, the vehicle of a point;
- :mod:`.point`: :class:`~.point.Task` and :func:`~.point.evaluate` (one point's rows);
- :mod:`.store`: the results folder (Parquet parts, sweep.json, results.parquet) and :func:`~.store.load`;
- :mod:`.engine`: the serial engine ``run(tasks, evaluate, store, ...)``;
- :mod:`.maps`: trust maps, design maps and the Pareto front as data; :mod:`.report`: sweep.html;
- :mod:`.cli`: ``python -m validation.sweep``.
"""

from .store import load

__all__ = ["load"]
