"""The serial engine: evaluate the tasks a store does not hold yet, one part file per chunk.

``run(tasks, evaluate, store, *, workers=None, scheduler=None, chunk=None, progress=True)`` is
the contract a distributed engine (validation/sweep/dask_engine.py's ``run_dask``) meets too:
the same tasks, evaluate and store, the same counts returned, the same :func:`failed`.
"""

from __future__ import annotations

import sys
import time

from .outcome import failed

DEFAULT_CHUNK = 8
"""Points per part file (a Ctrl-C loses at most the point being evaluated)."""

__all__ = ["run", "failed", "DEFAULT_CHUNK"]


def run(tasks, evaluate, store, *, workers=None, scheduler=None, chunk=None, progress=True) -> dict:
    """Evaluate the tasks whose key ``store`` does not hold; write each chunk's rows as one part.

    With ``workers`` or ``scheduler``: on Dask (:func:`validation.sweep.dask_engine.run_dask`: a
    LocalCluster of ``workers`` processes, or the cluster at ``scheduler``). Without: serially in
    this process, in order, ``chunk`` tasks a part. A progress bar (tqdm, stderr) shows done /
    total, failed and the ETA. Returns {"total", "done_before", "computed", "failed", "seconds"}.
    On KeyboardInterrupt the points finished so far are written before it propagates."""
    if workers is not None or scheduler is not None:
        from .dask_engine import run_dask

        return run_dask(tasks, evaluate, store, workers=workers, scheduler=scheduler, chunk=chunk, progress=progress)
    from tqdm import tqdm

    chunk = DEFAULT_CHUNK if chunk is None else int(chunk)
    if chunk < 1:
        raise ValueError(f"chunk = {chunk!r} points per part must be >= 1")
    t0 = time.perf_counter()
    done = store.done_keys()
    tasks = list(tasks)
    todo = [t for t in tasks if t.key not in done]
    counts = {"total": len(tasks), "done_before": len(tasks) - len(todo), "computed": 0, "failed": 0}
    bar = tqdm(total=len(tasks), initial=counts["done_before"], file=sys.stderr, disable=not progress,
               unit="point", dynamic_ncols=True)
    bar.set_postfix(failed=0)
    pending: list[dict] = []
    n_pending = 0
    try:
        for task in todo:
            rows = evaluate(task)
            pending.extend(rows)
            n_pending += 1
            counts["computed"] += 1
            counts["failed"] += failed(rows)
            bar.update(1)
            bar.set_postfix(failed=counts["failed"])
            if n_pending >= chunk:
                store.write_part(pending)
                pending, n_pending = [], 0
    finally:
        if pending:  # also on Ctrl-C: the whole points evaluated so far
            store.write_part(pending)
        bar.close()
    counts["seconds"] = time.perf_counter() - t0
    return counts
