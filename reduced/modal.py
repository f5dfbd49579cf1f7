"""The paper's modal basis of a uniform beam: rigid bounce 1, rigid pitch (x − l/2) and the
first free-free bending modes Y_n(x) (docs/model.md §2), with the vehicle's modal values. A beam
with shear takes the Timoshenko modes (docs/model.md §2.11): slope rows are then the section
rotation ψ, curvature rows ψ'; the rigid modes (w, ψ) = (1, 0) and (x − l/2, 1) are orthogonal to
them in ∫ρ w w + ρI ψ ψ, so the mass matrix stays diagonal."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from carriage.beam import FreeFreeModes
from carriage.timoshenko import TimoshenkoModes


@dataclass(frozen=True, eq=False)
class ModalBasis:
    """Rigid modes and the first ``n`` free-free bending modes of a uniform beam.

    mass: total mass [kg]; pitch_inertia [kg m²] about the centre; modal_mass,
    modal_stiffness, modal_damping: (n,) of the bending modes [kg, N/m, N s/m];
    prefix: name of the coordinates ("c" for the body, "" for the bars).
    """

    modes: FreeFreeModes | TimoshenkoModes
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

    def curvature(self, x) -> np.ndarray:
        """Φ''(x), (len(x), size): curvature per coordinate [1/(m unit)] (rigid modes: none)."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        return np.column_stack([np.zeros_like(x), np.zeros_like(x), self.modes.curvature(x)])

    def mass_matrix(self) -> np.ndarray:
        return np.diag(np.concatenate([[self.mass, self.pitch_inertia], self.modal_mass]))

    def stiffness_matrix(self) -> np.ndarray:
        return np.diag(np.concatenate([[0.0, 0.0], self.modal_stiffness]))

    def damping_matrix(self) -> np.ndarray:
        return np.diag(np.concatenate([[0.0, 0.0], self.modal_damping]))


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
