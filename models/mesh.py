"""Meshes of the body and the bar pair: nodes at every attachment point.

The body mesh has a node at lc2, l2, lc/2, l1, lc1 (xc from the body's rear end) and
elements of nearly equal length between them; the bar mesh is uniform over [0, l].
Default element counts come from the convergence studies of benchmarks/bench_full.py (ANCF) and
benchmarks/bench_timoshenko_mesh.py (a Timoshenko body) and the mesh study of the harness
(docs/model.md §3.8 and §3.14 give the measured errors).
"""

from __future__ import annotations

import numpy as np

from carriage.validate import integer

DEFAULT_BODY_ELEMENTS = 24
DEFAULT_TIMOSHENKO_BODY_ELEMENTS = 144
"""A shear-deformable body's elements (linear Timoshenko, error ∝ h²): the harness's mesh gate
(0.05 % between the default and the 4× finer mesh, modes below 30 Hz) measured 2.2e-4 on 144
elements (paper's vehicle, s = 5e-3, ρI = ρ·1.2², none and new ABB; body bending 2 the largest),
4.8e-4 on 96 and 3.2e-4 on 120 (benchmarks/bench_timoshenko_mesh.py); the free body alone is
within 7e-5 / 2.3e-4 / 4.4e-4 of the closed form on bending 1–3 at 144."""
DEFAULT_BAR_ELEMENTS = 8
DEFAULT_TIMOSHENKO_BAR_ELEMENTS = 96
"""Shear-deformable bars' elements (linear Timoshenko): the bars' bounce, their first bending
between the fastenings, converges as h² from 8 elements (3.0e-2 against 4× the mesh) — 16:
7.5e-3, 32: 1.9e-3, 64: 4.6e-4; 96 keeps the mesh gate's 5e-4 with the margin of the body's default
(paper's bars, κ = 0.9, ν = 0.3, on the Timoshenko body; benchmarks/bench_timoshenko_mesh.py)."""


def default_body_elements(vehicle) -> int:
    """The body's default element count: DEFAULT_TIMOSHENKO_BODY_ELEMENTS for a shear-deformable
    body (its linear Timoshenko elements converge at second order), else DEFAULT_BODY_ELEMENTS."""
    return DEFAULT_TIMOSHENKO_BODY_ELEMENTS if vehicle.carriage.shear_stiffness is not None else DEFAULT_BODY_ELEMENTS


def default_bar_elements(vehicle) -> int:
    """The bar pair's default element count: DEFAULT_TIMOSHENKO_BAR_ELEMENTS for shear-deformable
    bars (linear Timoshenko elements), else DEFAULT_BAR_ELEMENTS."""
    shear = vehicle.bars is not None and vehicle.bars.shear_stiffness is not None
    return DEFAULT_TIMOSHENKO_BAR_ELEMENTS if shear else DEFAULT_BAR_ELEMENTS


def body_breakpoints(vehicle) -> np.ndarray:
    """Attachment points on the body [m]: 0, lc2, lc/2, lc1, lc and, on a vehicle with bars, the
    supports l2, l1 (sorted, unique).

    The supports are meshed in every variant of a vehicle with bars, so that its three variants
    share a mesh; a vehicle without bars has none.
    """
    c, b = vehicle.carriage, vehicle.bars
    supports = [] if b is None else [b.l2, b.l1]
    pts = np.array([0.0, c.lc2, 0.5 * c.lc, c.lc1, c.lc] + supports)
    pts = np.sort(pts)
    keep = np.concatenate([[True], np.diff(pts) > 1e-9 * c.lc])
    return pts[keep]


def graded_nodes(breaks: np.ndarray, n: int, name: str = "elements") -> np.ndarray:
    """Node positions of ``n`` elements over segments ``breaks``; each segment gets at least
    one element, the rest are shared by length (largest remainder), uniform within a segment."""
    breaks = np.asarray(breaks, dtype=float)
    lengths = np.diff(breaks)
    nseg = lengths.size
    try:
        n = integer(name, n, nseg)
    except ValueError:
        raise ValueError(f"{name} = {n!r} must be an integer >= {nseg} (one element at least between "
                         f"consecutive attachment points {np.round(breaks, 4).tolist()} m)") from None
    ideal = n * lengths / lengths.sum()
    counts = np.maximum(1, np.floor(ideal).astype(int))
    while counts.sum() > n:  # minimum-one rule overshot: take from the most refined segment
        # that has an element to spare (n >= nseg guarantees one): a segment must keep one,
        # or its end point, an attachment point, would lose its node
        k = int(np.argmax(np.where(counts > 1, counts - ideal, -np.inf)))
        counts[k] -= 1
    while counts.sum() < n:
        k = int(np.argmax(ideal - counts))
        counts[k] += 1
    nodes = [breaks[:1]]
    for a, b, m in zip(breaks[:-1], breaks[1:], counts):
        nodes.append(np.linspace(a, b, m + 1)[1:])
    return np.concatenate(nodes)


def body_nodes(vehicle, n: int | None = None) -> np.ndarray:
    """Body node positions xc [m] for ``n`` elements (None: :func:`default_body_elements`)."""
    n = default_body_elements(vehicle) if n is None else n
    return graded_nodes(body_breakpoints(vehicle), n, "body_elements")


def bar_nodes(vehicle, n: int | None = None) -> np.ndarray:
    """Bar node positions x [m] (from the bar's rear end) for ``n`` uniform elements (None:
    :func:`default_bar_elements`)."""
    n = default_bar_elements(vehicle) if n is None else n
    n = integer("bar_elements", n, 1)
    return np.linspace(0.0, vehicle.bars.l, n + 1)
