"""Raw shapes of a Timoshenko beam for the enriched bases, in a fine finite-element space.

Where a beam has a shear stiffness κGA, the enriched bases (:mod:`reduced.enriched`) take
their raw shapes from a mesh of the exact Timoshenko element (:mod:`carriage.timoshenko`):
the free–free modes, the clamped–clamped modes, the interface (constraint) shapes of the two
ends, and the static deflections under a unit force or moment with inertia relief — every one
including its shear deflection. Mass ∫ρ w² + ρI ψ² and stiffness ∫EI ψ'² + κGA (w' − ψ)² are
those of the mesh; shapes are interpolated with the element, slope = the section rotation ψ,
curvature = ψ'. Same interface as :class:`reduced.enriched.RawShapes`. Lengths in m, ρ in
kg/m, EI in N m², κGA in N, ρI in kg m.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from carriage import timoshenko

from .febeam import mesh

MAX_ELEMENT = 0.125
"""[m] Elements of the enriched bases' Timoshenko mesh (at most 1/64 of the beam): its bending
1–3 of the paper's body within 2e-6, 1.2e-5, 3.8e-5 of the closed form at s = 5e-3 (h²)."""

LOAD_KINDS = ("force", "moment")


def _lowest(M, K, sigma: float, count: int, skip: int) -> np.ndarray:
    """The ``count`` lowest modes after ``skip`` from the pencil (M, K + σM) (robust where M is
    nearly singular: a fine mesh without ρI)."""
    n = M.shape[0]
    mu, vec = sla.eigh(M, K + sigma * M, subset_by_index=[n - skip - count, n - 1])
    return vec[:, np.argsort(-mu)][:, skip:]


class FEShapes:
    """Columns of nodal vectors on a Timoshenko mesh of [0, length]: rigid bounce and pitch,
    then ``free_modes`` free–free modes, ``clamped`` clamped–clamped modes, (``interface``) the
    four static shapes of unit end displacements and rotations, and the inertia-relief static
    shapes of ``loads`` ((kind, position) pairs), in that order."""

    def __init__(self, length, rho, EI, kGA, rhoI=0.0, *, free_modes=0, clamped=0, interface=False, loads=()):
        self.length = float(length)
        self.loads = tuple((str(k), float(a)) for k, a in loads)
        for kind, a in self.loads:
            if kind not in LOAD_KINDS or not 0.0 <= a <= self.length:
                raise ValueError(f"load ({kind!r}, {a!r}) must be a kind in {LOAD_KINDS} at a "
                                 f"position in [0, {self.length}] m")
        self.nodes = mesh(self.length, [a for _, a in self.loads] + [0.5 * self.length],
                          min(MAX_ELEMENT, self.length / 64))
        self.EI, self.kGA = float(EI), float(kGA)
        M, K = (a.toarray() for a in timoshenko.assemble(self.nodes, rho, EI, kGA, rhoI or 0.0))
        self.phi = timoshenko.element_phi(np.diff(self.nodes), EI, kGA)
        sigma = 500.0 * EI / (rho * self.length**4)
        R = timoshenko.rigid_vectors(self.nodes)
        cols = [R]
        if free_modes:
            if free_modes > 2 * self.nodes.size - 2:
                raise ValueError(f"free-free modes = {free_modes} must be at most {2 * self.nodes.size - 2} "
                                 "(the modes of the mesh)")
            cols.append(_lowest(M, K, sigma, free_modes, 2))
        if clamped or interface:
            inner = np.arange(2, 2 * self.nodes.size - 2)
            ends = np.array([0, 1, 2 * self.nodes.size - 2, 2 * self.nodes.size - 1])
        if clamped:
            if clamped > inner.size:
                raise ValueError(f"clamped modes = {clamped} must be at most {inner.size} (the modes of the mesh)")
            V = np.zeros((2 * self.nodes.size, clamped))
            V[inner] = _lowest(M[np.ix_(inner, inner)], K[np.ix_(inner, inner)], sigma, clamped, 0)
            cols.append(V)
        if interface:  # the exact static solution between the ends: the element's own shapes over l
            V = np.zeros((2 * self.nodes.size, 4))
            V[ends] = np.eye(4)
            V[inner] = -np.linalg.solve(K[np.ix_(inner, inner)], K[np.ix_(inner, ends)])
            cols.append(V)
        if self.loads:
            cols.append(self._static(M, K, R, sigma))
        self.V = np.hstack(cols)
        size = np.sqrt(np.einsum("ik,ij,jk->k", self.V[:, 2:], M, self.V[:, 2:]) / (rho * self.length))
        self.V[:, 2:] /= size  # columns of modal mass ρl; the rigid ones stay 1 and x − l/2
        edges = np.cumsum([2, free_modes, clamped, 4 * bool(interface), len(self.loads)])
        self.slices = {name: slice(a, b) for name, a, b in
                       zip(("free", "clamped", "cubic", "loads"), edges[:-1], edges[1:])}
        self.width = int(edges[-1])
        self._M = self.V.T @ M @ self.V
        self._K = timoshenko.stiffness_gram(self.nodes, self.V, EI, kGA)

    def _static(self, M, K, R, sigma):
        """Inertia-relief static deflections (w, ψ nodal) under unit force (on w) or moment (on ψ)."""
        F = np.zeros((2 * self.nodes.size, len(self.loads)))
        for j, (kind, a) in enumerate(self.loads):
            F[2 * int(np.argmin(np.abs(self.nodes - a))) + (kind == "moment"), j] = 1.0
        MR = M @ R
        P = MR @ np.linalg.inv(R.T @ MR)
        F = F - P @ (R.T @ F)  # balanced by rigid-body inertia
        U = np.linalg.solve(K + sigma * P @ MR.T, F)
        return U - R @ np.linalg.solve(R.T @ MR, MR.T @ U)

    def columns(self, name: str) -> np.ndarray:
        """(width, k) selection of the raw columns of one family."""
        return np.eye(self.width)[:, self.slices[name]]

    def matrices(self, rho: float, EI: float):
        """(M, K) of the raw columns [kg …, N/m …] (the mesh's own; rho, EI as built)."""
        return self._M, self._K

    def __call__(self, x, order: int) -> np.ndarray:
        field = ("w", "psi", "dpsi")[order]
        return timoshenko.interpolate(self.nodes, self.V, x, field, self.phi)
