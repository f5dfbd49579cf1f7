"""Output rows over node coordinates: the cubic Hermite shape functions of ObjectANCFCable2D and
the linear interpolation of the Timoshenko elements (:func:`timoshenko_rows`).

An element of length L between nodes i and j interpolates the position r(ξ), ξ = s/L ∈ [0, 1],
from the nodal positions and slopes: r = S1 r_i + S2 r'_i + S3 r_j + S4 r'_j with
S1 = 1 − 3ξ² + 2ξ³, S2 = L(ξ − 2ξ² + ξ³), S3 = 3ξ² − 2ξ³, S4 = L(ξ³ − ξ²).
The vertical displacement uses the y and y' coordinates ([x, y, x', y'] per node); its slope
and curvature are the x-derivatives of the same interpolation (the reference is straight, so
the arc length is x): the curvature is linear within an element and jumps at the nodes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def hermite(xi: np.ndarray, length: np.ndarray, order: int = 0) -> np.ndarray:
    """(m, 4) values S1..S4 (order 0) or their first / second x-derivatives (order 1 [1/m], 2
    [1/m²]) at local coordinates xi (m,) of elements of lengths (m,) [m]."""
    xi = np.asarray(xi, dtype=float)
    L = np.asarray(length, dtype=float)
    x2, x3 = xi * xi, xi * xi * xi
    if order == 0:
        return np.column_stack([1 - 3 * x2 + 2 * x3, L * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, L * (x3 - x2)])
    if order == 1:  # d/dx = (1/L) d/dξ
        return np.column_stack([(-6 * xi + 6 * x2) / L, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / L, 3 * x2 - 2 * xi])
    if order == 2:
        return np.column_stack([(-6 + 12 * xi) / L**2, (-4 + 6 * xi) / L, (6 - 12 * xi) / L**2, (6 * xi - 2) / L])
    raise ValueError(f"derivative order = {order!r} must be 0, 1 or 2")


def locate(nodes_x: np.ndarray, x, name: str = "position"):
    """(element index, element length [m], local ξ ∈ [0, 1]) of each position x [m] on the mesh at
    nodes_x; at a node the element to its right (the last node: the last element). Positions
    outside the beam raise ValueError naming ``name``."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    lo, hi = nodes_x[0], nodes_x[-1]
    tol = 1e-9 * (hi - lo)
    if x.ndim != 1 or not np.all(np.isfinite(x)) or np.any(x < lo - tol) or np.any(x > hi + tol):
        raise ValueError(f"{name} = {x!r} must be finite and in [{lo:g}, {hi:g}] m")
    x = np.clip(x, lo, hi)
    e = np.clip(np.searchsorted(nodes_x, x, side="right") - 1, 0, nodes_x.size - 2)
    L = nodes_x[e + 1] - nodes_x[e]
    return e, L, (x - nodes_x[e]) / L


def vertical_rows(nodes_x: np.ndarray, node_q: np.ndarray, n_total: int, x, *, name: str = "position",
                  order: int = 0) -> np.ndarray:
    """Rows (m, n_total) giving the vertical displacement (``order`` 0) [m], its slope (1)
    [rad] or its curvature (2) [1/m] at positions x [m] of a beam meshed at nodes_x; node_q
    (nodes, 4) are the indices of [x, y, x', y'] of each node among the n_total coordinates
    (only y, y' are used). At a node the element to its right is used (the last node: the
    last element). Positions outside the beam raise ValueError."""
    e, L, xi = locate(nodes_x, x, name)
    S = hermite(xi, L, order)
    rows = np.zeros((e.size, n_total))
    m = np.arange(e.size)
    for k, (node_off, coord) in enumerate(((0, 1), (0, 3), (1, 1), (1, 3))):
        np.add.at(rows, (m, node_q[e + node_off, coord]), S[:, k])
    return rows


@dataclass(frozen=True, eq=False)
class HermiteRows:
    """A beam's output rows (:data:`carriage.linear.RowMap`) of the ANCF mesh at ``nodes_x`` [m]:
    :func:`vertical_rows` over the model's ``n`` coordinates, ``node_q`` the indices of each
    node's [x, y, x', y'] (``name``: the position's name in messages). Data, not a closure: a
    model holding it pickles."""

    nodes_x: np.ndarray
    node_q: np.ndarray
    n: int
    name: str = "position"

    def __call__(self, x, order: int = 0) -> np.ndarray:
        return vertical_rows(self.nodes_x, self.node_q, self.n, x, name=self.name, order=order)


def timoshenko_rows(nodes_x: np.ndarray, node_q: np.ndarray, n_total: int, x, *, name: str = "position",
                    order: int = 0) -> np.ndarray:
    """Rows (m, n_total) of a Timoshenko (linear-element) mesh at positions x [m]: the vertical
    displacement (``order`` 0) [m] and the section rotation ψ (1) [rad] interpolated linearly
    from the nodes' y and ψ, and the curvature (2) [1/m] (ψ_j − ψ_i)/L, constant within an
    element. node_q (nodes, 3): indices of each node's [x, y, ψ]. At a node the element to its
    right is used (the last node: the last element). Positions outside the beam raise ValueError."""
    if order not in (0, 1, 2):
        raise ValueError(f"derivative order = {order!r} must be 0, 1 or 2")
    e, L, xi = locate(nodes_x, x, name)
    coord = 1 if order == 0 else 2
    weights = (1.0 - xi, xi) if order < 2 else (-1.0 / L, 1.0 / L)
    rows = np.zeros((e.size, n_total))
    m = np.arange(e.size)
    for node_off, w in zip((0, 1), weights):
        np.add.at(rows, (m, node_q[e + node_off, coord]), w)
    return rows


@dataclass(frozen=True, eq=False)
class TimoshenkoRows:
    """A Timoshenko body's output rows (:data:`carriage.linear.RowMap`) of the mesh at ``nodes_x``
    [m]: :func:`timoshenko_rows` over the model's ``n`` coordinates, ``node_q`` the indices of each
    node's [x, y, ψ]; the "slope" (order 1) is the section rotation ψ. Data, not a closure."""

    nodes_x: np.ndarray
    node_q: np.ndarray
    n: int
    name: str = "position"

    def __call__(self, x, order: int = 0) -> np.ndarray:
        return timoshenko_rows(self.nodes_x, self.node_q, self.n, x, name=self.name, order=order)
