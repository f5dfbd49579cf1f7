"""Finite elements of a free uniform beam, used as a basis: Hermite-cubic Euler–Bernoulli
elements, or the exact Timoshenko element (:mod:`carriage.timoshenko`) where the beam has a
shear stiffness κGA.

The converged, truncation-free reference of the reduced model: the beam is meshed with
nodes at its attachment points, and ALL its finite-element modes are kept, written as rigid
bounce 1, rigid pitch (x − l/2) and the elastic modes (each scaled to modal mass ρl). With
the interface :class:`reduced.basis.Basis` it plugs into :func:`reduced.assemble`; it is
the axially rigid limit of the full model. Nodal DOFs (w, θ = w') or, with shear, (w, ψ) with
ψ the section rotation: rigid bounce w = 1, ψ = 0, rigid pitch w = x − l/2, ψ = 1; the
slope rows are ψ and the curvature rows ψ'. Lengths in m, ρ in kg/m, EI in N m², κGA in N,
ρI in kg m.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from carriage import timoshenko
from carriage.validate import integer, non_negative, positive

from .basis import MatrixBasis

DEFAULT_MAX_ELEMENT = 0.5
"""[m] of the "fe" basis, the truncation-free reference (its convergence: docs/model.md §2.9,
tests/test_enriched.py)."""


def mesh(length: float, breakpoints=(), max_element: float = 0.25) -> np.ndarray:
    """Node positions [m]: every breakpoint is a node, elements no longer than max_element."""
    length = positive("beam length", length, "m")
    max_element = positive("max_element", max_element, "m")
    b = np.asarray(breakpoints, dtype=float).ravel()
    if np.any(~np.isfinite(b)) or np.any(b < 0) or np.any(b > length):
        raise ValueError(f"breakpoints = {breakpoints!r} must lie in [0, {length}] m")
    knots = np.unique(np.concatenate([[0.0, length], b]))
    knots = knots[np.concatenate([[True], np.diff(knots) > 1e-9 * length])]
    knots[-1] = length
    nodes = [knots[:1]]
    for a, c in zip(knots[:-1], knots[1:]):
        ne = max(1, int(np.ceil((c - a) / max_element - 1e-9)))
        nodes.append(np.linspace(a, c, ne + 1)[1:])
    return np.concatenate(nodes)


def element_matrices(h: float, rho: float, EI: float):
    """Consistent mass and stiffness of one element of length h, DOFs (w1, θ1, w2, θ2)."""
    m = rho * h / 420.0 * np.array(
        [[156, 22 * h, 54, -13 * h], [22 * h, 4 * h**2, 13 * h, -3 * h**2],
         [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h**2, -22 * h, 4 * h**2]]
    )
    k = EI / h**3 * np.array(
        [[12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2],
         [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]]
    )
    return m, k


def assemble(nodes: np.ndarray, rho: float, EI: float):
    """Global (M, K) of the free beam on ``nodes``, DOFs (w0, θ0, w1, θ1, …)."""
    n = 2 * nodes.size
    M, K = np.zeros((n, n)), np.zeros((n, n))
    for e, h in enumerate(np.diff(nodes)):
        me, ke = element_matrices(h, rho, EI)
        s = slice(2 * e, 2 * e + 4)
        M[s, s] += me
        K[s, s] += ke
    return M, K


def _hermite(xi: np.ndarray, h: np.ndarray, order: int) -> np.ndarray:
    """Hermite shape functions (or their x-derivatives) at local ξ ∈ [0, 1], (m, 4)."""
    if order == 0:
        N = [1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3, h * (xi**3 - xi**2)]
    elif order == 1:
        N = [(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2, (6 * xi - 6 * xi**2) / h, 3 * xi**2 - 2 * xi]
    else:
        N = [(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h, (6 - 12 * xi) / h**2, (6 * xi - 2) / h]
    return np.column_stack(N)


def _timoshenko_modes(M, K, sigma: float):
    """(λ [1/s²], vectors) of the elastic modes of a Timoshenko mesh, ascending, from the pencil
    (M, K + σM): μ = 1/(λ + σ), the low modes with the largest μ, accurate to round-off relative to
    λ + σ. (K, M) directly fails on fine meshes without ρI: there the mass of the shear motion
    ψ = const, w = 0 is ~1/φ² of the rest, and M cannot be factored accurately.)"""
    mu, vec = sla.eigh(M, K + sigma * M)
    order = np.argsort(-mu)[2:]  # the two rigid modes (μ = 1/σ) dropped
    return 1.0 / mu[order] - sigma, vec[:, order]


MAX_SPREAD = 1e12
"""Largest ω²_max/ω²_1 of a Timoshenko mesh's modes kept in the fe basis: beyond it the vehicle's
eigen-solution loses its low modes to round-off (measured on the paper's carriage without ρI,
s = 1e-3…1e-2: ≤ 7e-6 at spreads up to 1e12, 1.6e-5 at 3.4e12, 2 % at 1.7e15)."""


def _check_spread(w2, max_element) -> None:
    spread = float(w2[-1] / w2[0])
    if spread > MAX_SPREAD:
        raise ValueError(
            f"max_element = {max_element!r} m is too fine for this Timoshenko beam without rotary inertia: its "
            f"mesh's highest mode is {spread:.2g} × its bending 1 in ω² (the shear motion of nearly massless "
            f"sections), beyond the {MAX_SPREAD:g} that the vehicle's eigen-solution resolves; use a larger "
            "max_element, or give the sections' rotary_inertia")


class FEBasis(MatrixBasis):
    """All finite-element modes of a free uniform beam as a basis (rigid first).

    rho [kg/m], EI [N m²]; shear_stiffness κGA [N] (None: Euler–Bernoulli) and
    rotary_inertia ρI [kg m] (only with κGA) make it the Timoshenko beam; pitch_inertia
    replaces ρl³/12 (+ ρI l) on the pitch coordinate (the vehicle's Jc choice); eta [s] is
    the Kelvin–Voigt factor, damping = η × stiffness. n_modes: elastic modes kept (None: all
    of them, no truncation).
    """

    def __init__(self, length, rho, EI, *, breakpoints=(), max_element=0.25, pitch_inertia=None,
                 eta=0.0, n_modes=None, prefix="", shear_stiffness=None, rotary_inertia=None):
        positive("line density rho", rho, "kg/m")
        positive("bending stiffness EI", EI, "N m²")
        non_negative("damping factor eta", eta, "s")
        self.shear_stiffness = None if shear_stiffness is None else positive("shear stiffness κGA", shear_stiffness, "N")
        if rotary_inertia is not None and shear_stiffness is None:
            raise ValueError(f"rotary inertia ρI = {rotary_inertia!r} kg m needs the shear stiffness κGA as well")
        self.rotary_inertia = 0.0 if rotary_inertia is None else positive("rotary inertia ρI", rotary_inertia, "kg m")
        self.nodes = mesh(length, breakpoints, max_element)
        self._length, self.rho, self.EI, self.eta, self.prefix = float(length), float(rho), float(EI), float(eta), prefix
        if self.shear_stiffness is None:
            M, K = assemble(self.nodes, rho, EI)
        else:
            M, K = (a.toarray() for a in timoshenko.assemble(self.nodes, rho, EI, self.shear_stiffness,
                                                               self.rotary_inertia))
        self._phi = timoshenko.element_phi(np.diff(self.nodes), EI, self.shear_stiffness)
        if self.shear_stiffness is None:
            w2, vec = sla.eigh(K, M)
            w2, elastic = w2[2:], vec[:, 2:]
        else:  # σ: the first free–free eigenvalue of the Euler–Bernoulli beam, (4.73)⁴ EI/(ρ l⁴)
            w2, elastic = _timoshenko_modes(M, K, 500.0 * EI / (rho * float(length) ** 4))
            _check_spread(w2, max_element)
        if n_modes is not None:
            k = integer(f"{'body' if prefix == 'c' else 'bar'} FE modes", n_modes, 1, elastic.shape[1])
            w2, elastic = w2[:k], elastic[:, :k]
        x = self.nodes
        rigid = np.zeros((2 * x.size, 2))
        rigid[0::2, 0] = 1.0
        rigid[0::2, 1] = x - 0.5 * length
        rigid[1::2, 1] = 1.0
        total = rho * length
        elastic = elastic * np.sqrt(total / np.einsum("ik,ij,jk->k", elastic, M, elastic))
        self.vectors = np.hstack([rigid, elastic])  # nodal values of each coordinate
        mass = self.vectors.T @ M @ self.vectors
        self._M = np.diag(np.diag(mass))
        if self.shear_stiffness is None:
            self._K = np.diag(np.concatenate([[0.0, 0.0], np.diag(self.vectors.T @ K @ self.vectors)[2:]]))
        else:  # the Rayleigh quotients are the eigenvalues: λ × modal mass, without K's round-off
            self._K = np.diag(np.concatenate([[0.0, 0.0], w2 * np.diag(mass)[2:]]))
        if pitch_inertia is not None:
            self._M[1, 1] = float(pitch_inertia)
        self.fe_matrices = (M, K)

    @property
    def length(self) -> float:
        return self._length

    @property
    def size(self) -> int:
        return self.vectors.shape[1]

    @property
    def labels(self) -> tuple[str, ...]:
        p = self.prefix
        return (f"z{p}", f"θ{p}") + tuple(f"T{p}{i + 1}" for i in range(self.size - 2))

    @property
    def kinds(self) -> tuple[str, ...]:
        return ("bounce", "pitch") + tuple(f"bending {i + 1}" for i in range(self.size - 2))

    def frequencies_hz(self) -> np.ndarray:
        """The elastic modes' frequencies of the free beam [Hz]."""
        return np.sqrt(np.diag(self._K)[2:] / np.diag(self._M)[2:]) / (2 * np.pi)

    def _eval(self, x, order: int) -> np.ndarray:
        x = np.atleast_1d(np.asarray(x, dtype=float))
        if np.any(x < -1e-9 * self._length) or np.any(x > self._length * (1 + 1e-9)):
            raise ValueError(f"positions x must lie on the beam, [0, {self._length}] m")
        if self.shear_stiffness is not None:  # rows: w, the section rotation ψ, ψ'
            return self._eval_timoshenko(x, order)
        e = np.clip(np.searchsorted(self.nodes, x, side="right") - 1, 0, self.nodes.size - 2)
        h = self.nodes[e + 1] - self.nodes[e]
        N = _hermite((x - self.nodes[e]) / h, h, order)  # (m, 4)
        idx = 2 * e[:, None] + np.arange(4)[None, :]
        return np.einsum("mj,mjk->mk", N, self.vectors[idx])

    def _eval_timoshenko(self, x, order: int) -> np.ndarray:
        return timoshenko.interpolate(self.nodes, self.vectors, x, ("w", "psi", "dpsi")[order], self._phi)


def body_fe(vehicle, max_element: float = 0.25, n_modes=None) -> FEBasis:
    """FE basis of the carriage body, nodes at the suspensions and (with bars) the supports."""
    c = vehicle.carriage
    points = [c.lc1, c.lc2, 0.5 * c.lc]
    if vehicle.variant.value != "none":
        points += [vehicle.bars.l1, vehicle.bars.l2]
    return FEBasis(c.lc, c.rho_c, c.EcIc, breakpoints=points, max_element=max_element,
                   pitch_inertia=vehicle.Jc, eta=vehicle.body_eta, n_modes=n_modes, prefix="c",
                   shear_stiffness=c.shear_stiffness, rotary_inertia=c.rotary_inertia)


def _pair(value):
    return None if value is None else 2 * value


def bar_fe(vehicle, max_element: float = 0.25, n_modes=None) -> FEBasis:
    """FE basis of the bar pair (twice one bar's mass, bending and shear stiffness, rotary inertia)."""
    b = vehicle.bars
    return FEBasis(b.l, 2 * b.rho, 2 * b.EI, breakpoints=[0.5 * b.l], max_element=max_element,
                   pitch_inertia=2 * b.J, eta=vehicle.bar_eta, n_modes=n_modes, prefix="",
                   shear_stiffness=_pair(b.shear_stiffness), rotary_inertia=_pair(b.rotary_inertia))
