"""The linear-model object that both the reduced and the full model produce.

    M q̈ + C q̇ + K q = P ż + R z,     z = [z1, z2, z3, z4]  (wheelset vertical displacements)

Axle 1 is the leading one (under bogie 1, the front bogie). Every analysis takes a
:class:`LinearModel` and nothing else, so nothing downstream knows which model made it.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, replace
from typing import Callable, Mapping

import numpy as np
import scipy.linalg as sla

RowMap = Callable[..., np.ndarray]
"""``rows(x, order=0)``: positions x (m,) [m] to output rows (m, n): row @ q is the vertical
displacement [m] (order 0), the slope [rad] (1) or the curvature [1/m] (2) of the beam at x.
A model states in :attr:`LinearModel.row_order` the highest order its maps take; a map of
order 0 only is called as ``rows(x)``. Builders give picklable objects (data with a
``__call__``), not closures, so that a model can be pickled."""

ROW_QUANTITIES = ("displacement", "slope", "curvature")  # by derivative order

# Named output points, as functions of the model's geometry.
POINTS = ("body-centre", "bogie1", "bogie2", "bar-centre")


def _is_located(p) -> bool:
    """("body", xc) or ("bars", x)."""
    return (isinstance(p, tuple) and len(p) == 2 and p[0] in ("body", "bars")
            and isinstance(p[1], numbers.Real) and not isinstance(p[1], bool))


def resolve_point(point, geometry: Mapping[str, float], has_bars: bool, name: str = "the model"):
    """(where, x [m], label) of one output point (see :meth:`LinearModel.output_rows`), checked
    against the geometry ("lc", "lc1", "lc2" and, with bars, "l") — the one place points are
    resolved, usable before a model is built."""
    g = geometry
    if isinstance(point, str):
        named = {"body-centre": ("body", 0.5 * g["lc"]), "bogie1": ("body", g["lc1"]),
                 "bogie2": ("body", g["lc2"]), "bar-centre": ("bars", 0.5 * g.get("l", math.nan))}
        if point not in named:
            raise ValueError(f"point = {point!r} must be one of {', '.join(POINTS)}, a body position xc in m, "
                             "or ('body', xc) / ('bars', x)")
        (where, x), label = named[point], point
    elif _is_located(point):
        where, x = point[0], float(point[1])
        label = f"{where} x={x:g} m"
    elif isinstance(point, numbers.Real) and not isinstance(point, bool):
        where, x = "body", float(point)
        label = f"body x={x:g} m"
    else:
        raise ValueError(f"point = {point!r} must be one of {', '.join(POINTS)}, a body position xc in m, "
                         "or ('body', xc) / ('bars', x)")
    if where == "bars" and not has_bars:
        raise ValueError(f"point {label!r} needs bar coordinates; {name} has none")
    length = g["lc"] if where == "body" else g["l"]
    if not (math.isfinite(x) and 0.0 <= x <= length):
        what = "body position xc" if where == "body" else "bar position x"
        raise ValueError(f"point {label!r}: {what} = {x!r} m must be in [0, {length:g}] m")
    return where, x, label


@dataclass(frozen=True, eq=False)
class StateSpace:
    """ẋ = A x + B u, x = [q, q̇], u = [z, ż] (the four wheelsets, axle 1 first)."""

    A: np.ndarray  # (2n, 2n)
    B: np.ndarray  # (2n, 8)
    n: int

    def outputs(self, rows: np.ndarray, quantity: str = "displacement") -> tuple[np.ndarray, np.ndarray]:
        """(C, D) of y = C x + D u for output rows (p, n): "displacement" [m], "velocity" [m/s] or
        "acceleration" [m/s²] (q̈ = M⁻¹(R z + P ż − K q − C q̇))."""
        n = self.n
        rows = np.asarray(rows, dtype=float)
        zero = np.zeros((rows.shape[0], n))
        if quantity == "displacement":
            return np.hstack([rows, zero]), np.zeros((rows.shape[0], 8))
        if quantity == "velocity":
            return np.hstack([zero, rows]), np.zeros((rows.shape[0], 8))
        if quantity == "acceleration":
            return rows @ self.A[n:], rows @ self.B[n:]
        raise ValueError(f"quantity = {quantity!r} must be 'displacement', 'velocity' or 'acceleration'")


@dataclass(frozen=True, eq=False)
class LinearModel:
    """A linear vehicle model in physical units (SI; displacements m, rotations rad).

    M, C, K: (n, n) mass, damping and stiffness matrices.
    P, R: (n, 4) track-input matrices multiplying ż and z of the four wheelsets.
    dof_labels: a name per coordinate.
    axle_offsets: (4,) axles' positions ahead of the body centre xc = lc/2 [m]; axle j sees the
        track irregularity at ξ = V t + axle_offsets[j].
    body_rows(xc, order=0): output rows for the body's vertical displacement at xc from its
        rear end (order 1: its slope, 2: its curvature; see :data:`RowMap`).
    bar_rows(x, order=0): the same for the bars at x from their rear end (None without bars).
    components: DOF indices of each physical part: "body", "bogie1", "bogie2" and, with
        bar coordinates, "bars" (used to attribute kinetic energy).
    bogie_rows: (2, 2, n): for bogie i, the rows of its bounce [m] and pitch [rad].
    geometry: named lengths [m]: "lc", "lc1", "lc2" and, with bars, "l", "l1", "l2".
    line_density: [kg/m] of "body" and, with bars, "bars" (for mode labels).
    row_order: the highest derivative order body_rows / bar_rows take (0: displacement only;
        both builders give 2: slope and curvature too). Read them through :meth:`beam_rows`.
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    P: np.ndarray
    R: np.ndarray
    dof_labels: tuple[str, ...]
    axle_offsets: np.ndarray
    body_rows: RowMap
    bar_rows: RowMap | None
    components: Mapping[str, np.ndarray]
    bogie_rows: np.ndarray
    geometry: Mapping[str, float]
    line_density: Mapping[str, float]
    name: str = "model"
    info: Mapping[str, object] = field(default_factory=dict)
    row_order: int = 0
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        n = self.M.shape[0]
        for key in ("M", "C", "K"):
            a = getattr(self, key)
            if a.shape != (n, n):
                raise ValueError(f"{key} has shape {a.shape}, expected ({n}, {n})")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"{key} has non-finite entries")
        for key in ("P", "R"):
            if getattr(self, key).shape != (n, 4):
                raise ValueError(f"{key} has shape {getattr(self, key).shape}, expected ({n}, 4)")
        if len(self.dof_labels) != n:
            raise ValueError(f"{len(self.dof_labels)} DOF labels for {n} coordinates")
        if self.bogie_rows.shape != (2, 2, n):
            raise ValueError(f"bogie_rows has shape {self.bogie_rows.shape}, expected (2, 2, {n})")
        if self.row_order not in (0, 1, 2):
            raise ValueError(f"row_order = {self.row_order!r} must be 0, 1 or 2")

    def __getstate__(self):
        """Pickled without the computed state space and eigen-decomposition (recomputed, to the
        same bits, on first use): every field is data, so a model can be cached or shipped."""
        return {**self.__dict__, "_cache": {}}

    def __setstate__(self, state):
        self.__dict__.update(state)

    @property
    def n(self) -> int:
        return self.M.shape[0]

    @property
    def has_bars(self) -> bool:
        return self.bar_rows is not None

    # --- outputs --------------------------------------------------------------------------
    def output_rows(self, points) -> tuple[np.ndarray, tuple[str, ...]]:
        """(rows (p, n), labels) of the vertical displacement [m] at ``points``.

        A point is a name of :data:`POINTS` ("body-centre": xc = lc/2; "bogie1" / "bogie2": the
        body above xc = lc1 / lc2; "bar-centre": x = l/2), a body position xc [m] from the
        body's rear end, or ("body", xc) / ("bars", x) with x [m] from the bars' rear end.
        ``points`` is one point, a list of them, or a (p, n) array of rows (labels "row 1", …).
        """
        if isinstance(points, np.ndarray) and points.ndim == 2:
            if points.shape[1] != self.n or points.shape[0] == 0:
                raise ValueError(f"rows of shape {points.shape} must be (p, n) = (p >= 1, {self.n}) output "
                                 f"rows over the model's {self.n} coordinates")
            return np.asarray(points, dtype=float), tuple(f"row {i + 1}" for i in range(points.shape[0]))
        if isinstance(points, (str, numbers.Real)) or _is_located(points):
            points = [points]
        rows, labels = [], []
        for p in points:
            row, label = self._point(p)
            rows.append(row)
            labels.append(label)
        if not rows:
            raise ValueError("points must name at least one output point")
        return np.array(rows), tuple(labels)

    def beam_rows(self, part: str, x, order: int = 0) -> np.ndarray:
        """Rows (m, n) along a beam: ``part`` "body" (x = xc [m] from the body's rear end) or
        "bars" (x [m] from the bars' rear end); ``order`` 0 gives the vertical displacement
        [m], 1 the slope [rad], 2 the curvature [1/m] (up to :attr:`row_order`).

        The full model's curvature is linear within an element and jumps at nodes (one-sided
        values: evaluate just beside the node); the reduced model's is smooth.
        """
        if part not in ("body", "bars"):
            raise ValueError(f"part = {part!r} must be 'body' or 'bars'")
        if part == "bars" and not self.has_bars:
            raise ValueError(f"part = 'bars' needs bar coordinates; {self.name} has none")
        if isinstance(order, bool) or not isinstance(order, numbers.Integral) or not 0 <= order <= 2:
            raise ValueError(f"order = {order!r} must be 0 (displacement), 1 (slope) or 2 (curvature)")
        if order > self.row_order:
            raise ValueError(f"order = {order} ({ROW_QUANTITIES[order]}) is beyond what {self.name} provides: "
                             f"its rows go up to order {self.row_order}")
        length = self.geometry["lc" if part == "body" else "l"]
        x = np.atleast_1d(np.asarray(x, dtype=float))
        if x.ndim != 1 or x.size == 0 or not np.all(np.isfinite(x)) or np.any(x < 0) or np.any(x > length):
            what = "body position xc" if part == "body" else "bar position x"
            raise ValueError(f"{what} = {x!r} m must be finite and in [0, {length:g}] m")
        rows = self.body_rows if part == "body" else self.bar_rows
        return rows(x) if order == 0 else rows(x, order)

    def _point(self, point) -> tuple[np.ndarray, str]:
        where, x, label = resolve_point(point, self.geometry, self.has_bars, self.name)
        rows = self.body_rows if where == "body" else self.bar_rows
        return rows(np.array([x]))[0], label

    # --- computed once per model --------------------------------------------------------------
    def memo(self, key, compute: Callable[[], object]):
        """``compute()`` the first time ``key`` is asked for, the same object afterwards: what
        depends only on the model (its state space, eigen-solutions, modes) is computed once."""
        if key not in self._cache:
            self._cache[key] = compute()
        return self._cache[key]

    def state_space(self) -> "StateSpace":
        """ẋ = A x + B u with x = [q, q̇] (2n) and u = [z, ż] (8): the wheelset displacements [m]
        and velocities [m/s]. Computed once per model; every time and frequency analysis uses it."""
        def compute():
            n = self.n
            MiK, MiC = np.linalg.solve(self.M, self.K), np.linalg.solve(self.M, self.C)
            A = np.block([[np.zeros((n, n)), np.eye(n)], [-MiK, -MiC]])
            B = np.vstack([np.zeros((n, 8)), np.linalg.solve(self.M, np.hstack([self.R, self.P]))])
            return StateSpace(A, B, n)

        return self.memo("ss", compute)

    def eig(self) -> tuple[np.ndarray, np.ndarray]:
        """Eigenvalues λ (2n,) [rad/s] and eigenvectors (2n, 2n) of the state matrix A, computed
        once per model and shared by damped modes, the modal FRF and the ride grid."""
        return self.memo("eig", lambda: sla.eig(self.state_space().A))

    def eigh(self) -> tuple[np.ndarray, np.ndarray]:
        """ω² (n,) [rad²/s²] ascending and the mass-normalised eigenvectors (n, n) of K φ = ω² M φ,
        computed once per model (the undamped modes)."""
        return self.memo("eigh", lambda: sla.eigh(self.K, self.M))

    def undamped(self) -> "LinearModel":
        """The same model without damping: C = 0 and P = 0 (the track's velocity input is
        the primary dampers' force, which goes with them)."""
        return replace(self, C=np.zeros_like(self.C), P=np.zeros_like(self.P), name=f"{self.name}, undamped")

    def static_input_response(self) -> np.ndarray:
        """q for a unit static displacement of every wheelset: K⁻¹ R 1 (n,)."""
        return np.linalg.solve(self.K, self.R @ np.ones(4))
