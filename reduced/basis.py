"""Displacement bases of a uniform beam for the reduced model.

A basis expands the vertical displacement of a beam of length l, u(x, t) = Φ(x) q(t), and
knows its mass, stiffness and structural damping matrices. The modal basis is the paper's:
rigid bounce 1, rigid pitch (x − l/2) and free-free bending modes Y_n(x).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from carriage.beam import FreeFreeModes


@dataclass(frozen=True, eq=False)
class ModalBasis:
    """Rigid modes and the first ``n`` free-free bending modes of a uniform beam.

    mass: total mass [kg]; pitch_inertia [kg m²] about the centre; modal_mass,
    modal_stiffness, modal_damping: (n,) of the bending modes [kg, N/m, N s/m];
    prefix: name of the coordinates ("c" for the body, "" for the bars).
    """

    modes: FreeFreeModes
    mass: float
    pitch_inertia: float
    modal_mass: np.ndarray
    modal_stiffness: np.ndarray
    modal_damping: np.ndarray
    prefix: str = ""

    @property
    def length(self) -> float:
        return self.modes.length

    @property
    def size(self) -> int:
        return 2 + self.modes.n

    @property
    def labels(self) -> tuple[str, ...]:
        p = self.prefix
        return (f"z{p}", f"θ{p}") + tuple(f"T{p}{i + 1}" for i in range(self.modes.n))

    @property
    def kinds(self) -> tuple[str, ...]:
        """What each coordinate is: "bounce", "pitch", "bending 1", … (for mode labels)."""
        return ("bounce", "pitch") + tuple(f"bending {i + 1}" for i in range(self.modes.n))

    def shape(self, x) -> np.ndarray:
        """Φ(x), (len(x), size): vertical displacement per coordinate [m/unit]."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        return np.column_stack([np.ones_like(x), x - 0.5 * self.length, self.modes.shape(x)])

    def slope(self, x) -> np.ndarray:
        """Φ'(x), (len(x), size): section rotation per coordinate [rad/unit]."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        return np.column_stack([np.zeros_like(x), np.ones_like(x), self.modes.slope(x)])

    def mass_matrix(self) -> np.ndarray:
        return np.diag(np.concatenate([[self.mass, self.pitch_inertia], self.modal_mass]))

    def stiffness_matrix(self) -> np.ndarray:
        return np.diag(np.concatenate([[0.0, 0.0], self.modal_stiffness]))

    def damping_matrix(self) -> np.ndarray:
        return np.diag(np.concatenate([[0.0, 0.0], self.modal_damping]))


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


def body_basis(vehicle, n: int) -> ModalBasis:
    """The carriage body's modal basis with ``n`` bending modes."""
    c = vehicle.carriage
    m, k, d = vehicle.body_modal(n)
    return ModalBasis(vehicle.body_modes(n), c.mc, vehicle.Jc, m, k, d, prefix="c")


def bar_basis(vehicle, n: int) -> ModalBasis:
    """The bar pair's modal basis (twice one bar) with ``n`` bending modes."""
    b = vehicle.bars
    m, k, d = vehicle.bar_modal(n)
    return ModalBasis(vehicle.bar_modes(n), 2 * b.m, 2 * b.J, 2 * m, 2 * k, 2 * d, prefix="")
