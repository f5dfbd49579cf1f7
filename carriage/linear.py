"""The linear-model object that both the reduced and the full model produce.

    M q̈ + C q̇ + K q = P ż + R z,     z = [z1, z2, z3, z4]  (wheelset vertical displacements)

Axle 1 is the leading one (under bogie 1, the front bogie). Every analysis takes a
:class:`LinearModel` and nothing else, so nothing downstream knows which model made it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable, Mapping

import numpy as np

RowMap = Callable[[np.ndarray], np.ndarray]
"""Maps positions (m,) [m] to output rows (m, n): row @ q is the vertical displacement [m]."""

# Named output points, as functions of the model's geometry.
POINTS = ("body-centre", "bogie1", "bogie2", "bar-centre")


@dataclass(frozen=True, eq=False)
class LinearModel:
    """A linear vehicle model in physical units (SI; displacements m, rotations rad).

    M, C, K: (n, n) mass, damping and stiffness matrices.
    P, R: (n, 4) track-input matrices multiplying ż and z of the four wheelsets.
    dof_labels: a name per coordinate.
    axle_offsets: (4,) axles' positions ahead of the vehicle centre [m]; axle j sees the
        track irregularity at ξ = V t + axle_offsets[j].
    body_rows(xc): output rows for the body's vertical displacement at xc from its rear end.
    bar_rows(x): the same for the bars at x from their rear end (None without bars).
    components: DOF indices of each physical part: "body", "bogie1", "bogie2" and, with
        bar coordinates, "bars" (used to attribute kinetic energy).
    bogie_rows: (2, 2, n): for bogie i, the rows of its bounce [m] and pitch [rad].
    geometry: named lengths [m]: "lc", "lc1", "lc2" and, with bars, "l", "l1", "l2".
    line_density: [kg/m] of "body" and, with bars, "bars" (for mode labels).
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

    @property
    def n(self) -> int:
        return self.M.shape[0]

    @property
    def has_bars(self) -> bool:
        return self.bar_rows is not None

    def point_rows(self, point: str | float, where: str = "body") -> np.ndarray:
        """Output row (n,) for a named point or a position [m] on the body or the bars.

        Named points: "body-centre" (xc = lc/2), "bogie1" / "bogie2" (body above xc = lc1 /
        lc2), "bar-centre" (x = l/2). A number is xc on the body (``where="body"``) or x on
        the bars (``where="bars"``).
        """
        g = self.geometry
        if isinstance(point, str):
            if point == "body-centre":
                return self.body_rows(np.array([0.5 * g["lc"]]))[0]
            if point == "bogie1":
                return self.body_rows(np.array([g["lc1"]]))[0]
            if point == "bogie2":
                return self.body_rows(np.array([g["lc2"]]))[0]
            if point == "bar-centre":
                if not self.has_bars:
                    raise ValueError(f"point 'bar-centre' needs bar coordinates; {self.name} has none")
                return self.bar_rows(np.array([0.5 * g["l"]]))[0]
            raise ValueError(f"point = {point!r} must be one of {POINTS} or a position in m")
        x = float(point)
        if where == "body":
            if not 0.0 <= x <= g["lc"]:
                raise ValueError(f"body position xc = {x!r} m must be in [0, {g['lc']}]")
            return self.body_rows(np.array([x]))[0]
        if where == "bars":
            if not self.has_bars:
                raise ValueError(f"bar position needs bar coordinates; {self.name} has none")
            if not 0.0 <= x <= g["l"]:
                raise ValueError(f"bar position x = {x!r} m must be in [0, {g['l']}]")
            return self.bar_rows(np.array([x]))[0]
        raise ValueError(f"where = {where!r} must be 'body' or 'bars'")

    def undamped(self) -> "LinearModel":
        """The same model without damping: C = 0 and P = 0 (the track's velocity input is
        the primary dampers' force, which goes with them)."""
        return replace(self, C=np.zeros_like(self.C), P=np.zeros_like(self.P), name=f"{self.name}, undamped")

    def static_input_response(self) -> np.ndarray:
        """q for a unit static displacement of every wheelset: K⁻¹ R 1 (n,)."""
        return np.linalg.solve(self.K, self.R @ np.ones(4))
