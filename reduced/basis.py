"""What a displacement basis of a beam is, for the reduced model.

A basis expands the vertical displacement of a beam of length l, u(x, t) = Φ(x) q(t), and
knows its mass, stiffness and structural damping matrices. Its first two coordinates are the
rigid bounce (Φ = 1) and pitch (Φ = x − l/2), so that the vehicle's inertia choices apply to
them. :class:`Basis` is the interface :func:`reduced.assemble` needs; the modal basis
(:mod:`reduced.modal`), the enriched bases (:mod:`reduced.enriched`) and the Hermite-FE
basis (:mod:`reduced.febeam`) implement it, and :mod:`reduced.bases` names them.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Basis(Protocol):
    """A displacement basis u(x) = Φ(x) q of a beam on [0, length] [m]."""

    @property
    def length(self) -> float: ...

    @property
    def size(self) -> int:
        """Number of coordinates (rigid bounce and pitch first)."""

    @property
    def labels(self) -> tuple[str, ...]:
        """A coordinate name each ("zc", "θc", "Tc1", …)."""

    @property
    def kinds(self) -> tuple[str, ...]:
        """What each coordinate is: "bounce", "pitch", "bending 1", "correction 1", …"""

    def shape(self, x) -> np.ndarray:
        """Φ(x), (len(x), size): vertical displacement per coordinate [m/unit]."""

    def slope(self, x) -> np.ndarray:
        """Φ'(x), (len(x), size): section rotation per coordinate [rad/unit]."""

    def curvature(self, x) -> np.ndarray:
        """Φ''(x), (len(x), size): curvature per coordinate [1/(m unit)]."""

    def mass_matrix(self) -> np.ndarray:
        """(size, size) [kg, kg m, kg m²]."""

    def stiffness_matrix(self) -> np.ndarray:
        """(size, size) [N/m …]."""

    def damping_matrix(self) -> np.ndarray:
        """(size, size) [N s/m …]: structural (Kelvin–Voigt) damping."""


class MatrixBasis:
    """Shared part of bases that hold full matrices: subclasses set ``_M``, ``_K`` (size ×
    size), ``eta`` [s] (Kelvin–Voigt: damping = η × stiffness) and define ``_eval(x, order)``,
    the ``order``-th x-derivative of every shape at x, (len(x), size)."""

    def shape(self, x) -> np.ndarray:
        """Φ(x), (len(x), size) [m/unit]."""
        return self._eval(x, 0)

    def slope(self, x) -> np.ndarray:
        """Φ'(x), (len(x), size) [rad/unit]."""
        return self._eval(x, 1)

    def curvature(self, x) -> np.ndarray:
        """Φ''(x), (len(x), size) [1/(m unit)]."""
        return self._eval(x, 2)

    def mass_matrix(self) -> np.ndarray:
        return self._M.copy()

    def stiffness_matrix(self) -> np.ndarray:
        return self._K.copy()

    def damping_matrix(self) -> np.ndarray:
        return self.eta * self._K
