"""The shear-deformable (Timoshenko) beam: its exact two-node element and its free–free modes.

Displacement w [m] and section rotation ψ [rad]; strain energy ½∫EI ψ'² + κGA (w' − ψ)² dx,
kinetic energy ½∫ρ ẇ² + ρI ψ̇² dx (ρ [kg/m] line density, ρI [kg m] the section's rotary
inertia per length, EI [N m²], κGA [N]). The element interpolates w (cubic) and ψ (quadratic)
with the static solution of the unloaded beam, so that it is exact in statics and free of
shear locking; φ = 12 EI/(κGA h²) of an element of length h. φ = 0 (κGA = ∞) is the Hermite
Euler–Bernoulli element, with ψ = w'. Element DOFs (w1, ψ1, w2, ψ2).

:class:`TimoshenkoModes` are the first free–free bending modes of a uniform Timoshenko beam,
from a fine uniform mesh of this element, in the normalisation of
:class:`carriage.beam.FreeFreeModes` (the same ∫w² dx and the sign of w(0) of each mode), so
that they tend to those as κGA → ∞ and ρI → 0.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .beam import FreeFreeModes
from .validate import integer, non_negative, positive

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)  # exact for the degree-6 mass integrands
_XI, _WXI = 0.5 * (_GAUSS_X + 1.0), 0.5 * _GAUSS_W  # on [0, 1]


def element_phi(h, EI: float, kGA: float | None) -> np.ndarray:
    """φ = 12 EI/(κGA h²) of elements of length h [m] (0 for κGA None or inf: no shear)."""
    h = np.asarray(h, dtype=float)
    if kGA is None or np.isinf(kGA):
        return np.zeros_like(h)
    return 12.0 * EI / (kGA * h**2)


def shape_functions(xi, h, phi, field: str) -> np.ndarray:
    """Interpolation of one field at local ξ = (x − x1)/h ∈ [0, 1], (m, 4) over the element DOFs
    (w1, ψ1, w2, ψ2); ξ, h [m] and φ broadcast. field: "w" [m], "dw" = w' [1], "psi" = ψ [rad],
    "dpsi" = ψ' [1/m], "gamma" = w' − ψ [1] (the shear strain)."""
    xi, h, phi = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, dtype=float)) for a in (xi, h, phi)))
    c = 1.0 / (1.0 + phi)
    x2, x3 = xi**2, xi**3
    if field == "w":
        N = [c * (2 * x3 - 3 * x2 - phi * xi + 1 + phi), c * h * (x3 - (2 + phi / 2) * x2 + (1 + phi / 2) * xi),
             -c * (2 * x3 - 3 * x2 - phi * xi), c * h * (x3 - (1 - phi / 2) * x2 - (phi / 2) * xi)]
    elif field == "dw":
        N = [c * (6 * x2 - 6 * xi - phi) / h, c * (3 * x2 - (4 + phi) * xi + 1 + phi / 2),
             -c * (6 * x2 - 6 * xi - phi) / h, c * (3 * x2 - (2 - phi) * xi - phi / 2)]
    elif field == "psi":
        N = [6 * c * (x2 - xi) / h, c * (3 * x2 - (4 + phi) * xi + 1 + phi),
             -6 * c * (x2 - xi) / h, c * (3 * x2 - (2 - phi) * xi)]
    elif field == "dpsi":
        N = [6 * c * (2 * xi - 1) / h**2, c * (6 * xi - 4 - phi) / h,
             -6 * c * (2 * xi - 1) / h**2, c * (6 * xi - 2 + phi) / h]
    elif field == "gamma":  # w' − ψ, constant on the element, without cancellation
        g = c * phi
        N = [-g / h, -0.5 * g, g / h, -0.5 * g]
    else:
        raise ValueError(f"field = {field!r} must be 'w', 'dw', 'psi', 'dpsi' or 'gamma'")
    return np.stack(N, axis=-1)


def element_mass(h, rho: float, rhoI: float = 0.0, phi=0.0) -> np.ndarray:
    """Consistent mass of elements of length h [m], (…, 4, 4) [kg, kg m, kg m²]: ∫ρ NwᵀNw +
    ρI NψᵀNψ dx with the element's own interpolation (4-point Gauss: exact)."""
    h, phi = np.broadcast_arrays(np.asarray(h, dtype=float), np.asarray(phi, dtype=float))
    hq, pq = h[..., None], phi[..., None]
    Nw, Np = shape_functions(_XI, hq, pq, "w"), shape_functions(_XI, hq, pq, "psi")  # (…, 4 points, 4)
    wq = _WXI * hq
    m = rho * np.einsum("...q,...qi,...qj->...ij", wq, Nw, Nw)
    if rhoI:
        m = m + rhoI * np.einsum("...q,...qi,...qj->...ij", wq, Np, Np)
    return m


def element_stiffness(h, EI: float, phi=0.0) -> np.ndarray:
    """Stiffness of elements of length h [m], (…, 4, 4): ∫EI ψ'² + κGA (w' − ψ)² dx exactly,
    EI/((1 + φ) h³) [[12, 6h, −12, 6h], [6h, (4 + φ)h², −6h, (2 − φ)h²], …]."""
    h, phi = np.broadcast_arrays(np.asarray(h, dtype=float), np.asarray(phi, dtype=float))
    a, b, c = 12.0 + 0 * h, 6.0 * h, h**2
    k = np.stack([np.stack([a, b, -a, b], -1), np.stack([b, (4 + phi) * c, -b, (2 - phi) * c], -1),
                  np.stack([-a, -b, a, -b], -1), np.stack([b, (2 - phi) * c, -b, (4 + phi) * c], -1)], -2)
    return (EI / ((1.0 + phi) * h**3))[..., None, None] * k


def assemble(nodes, rho: float, EI: float, kGA: float | None = None, rhoI: float = 0.0):
    """Global sparse (M, K) (CSC) of the free beam on ``nodes`` [m], DOFs (w0, ψ0, w1, ψ1, …)."""
    nodes = np.asarray(nodes, dtype=float)
    h = np.diff(nodes)
    phi = element_phi(h, EI, kGA)
    idx = 2 * np.arange(h.size)[:, None] + np.arange(4)[None, :]
    rows = np.broadcast_to(idx[:, :, None], (h.size, 4, 4)).ravel()
    cols = np.broadcast_to(idx[:, None, :], (h.size, 4, 4)).ravel()
    n = 2 * nodes.size
    M = sp.coo_matrix((element_mass(h, rho, rhoI, phi).ravel(), (rows, cols)), shape=(n, n)).tocsc()
    K = sp.coo_matrix((element_stiffness(h, EI, phi).ravel(), (rows, cols)), shape=(n, n)).tocsc()
    return M, K


def stiffness_gram(nodes, vectors, EI: float, kGA: float | None = None) -> np.ndarray:
    """Vᵀ K V of nodal ``vectors`` V (2 len(nodes), k) without forming K, (k, k): per element
    EI/h [(ψ2 − ψ1)² + 12 Δ²/(1 + φ)] with Δ = (w2 − w1)/h − (ψ1 + ψ2)/2 (bending and shear
    together). Free of the cancellation of 1/h³ entries that limits K's small eigenvalues to
    ~ε (L/h)⁴ relative: used for the Rayleigh–Ritz refinement of the modes."""
    nodes = np.asarray(nodes, dtype=float)
    h = np.diff(nodes)[:, None]
    w, psi = vectors[0::2], vectors[1::2]
    D = psi[1:] - psi[:-1]
    delta = (w[1:] - w[:-1]) / h - 0.5 * (psi[1:] + psi[:-1])
    c = 1.0 / (1.0 + element_phi(h, EI, kGA))
    return EI * ((D / h).T @ D + (12.0 * c * delta / h).T @ delta)


def rigid_vectors(nodes) -> np.ndarray:
    """Nodal (w, ψ) of rigid bounce (1, 0) and pitch (x − l/2, 1) on ``nodes`` [m], (2 len(nodes), 2)."""
    nodes = np.asarray(nodes, dtype=float)
    R = np.zeros((2 * nodes.size, 2))
    R[0::2, 0], R[0::2, 1], R[1::2, 1] = 1.0, nodes - 0.5 * (nodes[0] + nodes[-1]), 1.0
    return R


def refine_modes(nodes, vectors, M, EI: float, kGA: float | None):
    """Elastic mode vectors (2 len(nodes), k) of the free beam made exactly M-orthogonal to the
    rigid modes, then Rayleigh–Ritz within their span with :func:`stiffness_gram`: (λ = ω² [1/s²]
    ascending, M-orthonormal vectors). Recovers the low eigenvalues that K's 1/h³ entries limit to
    ~ε (L/h)⁴ relative in a direct solve."""
    R = rigid_vectors(nodes)
    MR = M @ R
    V = vectors - R @ np.linalg.solve(R.T @ MR, MR.T @ vectors)
    lam, U = sla.eigh(stiffness_gram(nodes, V, EI, kGA), V.T @ (M @ V))
    return lam, V @ U


def interpolate(nodes, vectors, x, field: str, phi) -> np.ndarray:
    """``field`` of nodal ``vectors`` (2 len(nodes), k) at x [m] (on [nodes[0], nodes[-1]]),
    (len(x), k); phi: φ of each element."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    h = nodes[e + 1] - nodes[e]
    N = shape_functions((x - nodes[e]) / h, h, np.asarray(phi)[e], field)
    idx = 2 * e[:, None] + np.arange(4)[None, :]
    return np.einsum("mj,mjk->mk", N, vectors[idx])


# --- free–free modes of the uniform beam -------------------------------------------------------
ELEMENTS_PER_MODE = 32
"""Uniform mesh of the modes: 32 elements per mode, at least 512. Once the elements are shorter
than the shear length √(EI/κGA) (φ ≫ 1) the element's frequencies converge as h² (h⁴ for
φ → 0). Measured (against a mesh twice as fine, s ≤ 1e-2, with and without ρI): the n-th
frequency within 4e-4, the first three within 1.2e-5; without shear the n-th within 6e-8
(docs/model.md §2.11, tests/test_timoshenko.py)."""


def mesh_elements(n: int) -> int:
    """Elements of the uniform mesh on which the first n modes are computed."""
    return max(512, ELEMENTS_PER_MODE * (n + 1))


@lru_cache(maxsize=16)
def _unit_modes(n: int, s: float, r2: float, elements: int):
    """Modes of the unit beam (ρ = EI = L = 1, κGA = 1/s, ρI = r²): (nodes, vectors (2 nodes, n),
    λ = ω² ρL⁴/EI, ∫W², ∫Ψ², φ), vectors in the FreeFreeModes normalisation; read-only arrays."""
    nodes = np.linspace(0.0, 1.0, elements + 1)
    kGA = None if s == 0.0 else 1.0 / s
    Mw, K = assemble(nodes, 1.0, 1.0, kGA, 0.0)
    Mp = assemble(nodes, 0.0, 1.0, kGA, 1.0)[0]
    M = Mw + r2 * Mp
    v0 = np.cos(np.linspace(0.0, 3.0, 2 * nodes.size)) + 0.1  # deterministic start
    lam, vec = spla.eigsh(K, k=n + 2, M=M, sigma=-1.0, which="LM", v0=v0)
    order = np.argsort(lam)
    lam, vec = lam[order][2:], vec[:, order][:, 2:]
    lam, vec = refine_modes(nodes, vec, M, 1.0, kGA)
    target = FreeFreeModes(1.0, n).modal_mass(1.0)  # ∫Y² of the Euler–Bernoulli modes
    ww = np.einsum("ik,ik->k", vec, Mw @ vec)
    sign = np.sign(FreeFreeModes(1.0, n).shape(0.0)[0] * vec[0])
    vec = vec * (np.sqrt(target / ww) * np.where(sign == 0.0, 1.0, sign))
    pp = np.einsum("ik,ik->k", vec, Mp @ vec)
    phi = element_phi(np.diff(nodes), 1.0, kGA)
    out = (nodes, vec, lam, target * np.ones(n), pp, phi)
    for a in out:
        a.setflags(write=False)
    return out


class TimoshenkoModes:
    """The first ``n`` bending modes of a uniform free–free Timoshenko beam of length ``length`` [m].

    shear_parameter s = EI/(κGA L²) ≥ 0, rotary_parameter r² = ρI/(ρ L²) ≥ 0 (both 0: the
    Euler–Bernoulli beam). shape w (dimensionless), slope = section rotation ψ [1/m],
    curvature = ψ' [1/m²], each (len(x), n); normalised as :class:`carriage.beam.FreeFreeModes`
    (∫w² dx and the sign of w(0) of each mode). Modal mass ∫ρ w² + ρI ψ² dx [kg] with
    ρI = r² ρ L², modal stiffness ∫EI ψ'² + κGA (w' − ψ)² dx [N/m] with κGA = EI/(s L²).
    """

    def __init__(self, length: float, n: int, shear_parameter: float = 0.0, rotary_parameter: float = 0.0):
        self.length = positive("beam length", length, "m")
        n = integer("number of modes n", n, 1)
        self.shear_parameter = non_negative("shear parameter s = EI/(κGA L²)", shear_parameter)
        self.rotary_parameter = non_negative("rotary parameter r² = ρI/(ρ L²)", rotary_parameter)
        self._unit = _unit_modes(n, self.shear_parameter, self.rotary_parameter, mesh_elements(n))

    @property
    def n(self) -> int:
        return self._unit[1].shape[1]

    @property
    def eigenvalues(self) -> np.ndarray:
        """λ_n = ω_n² ρ L⁴ / EI (dimensionless; Euler–Bernoulli: (β_n L)⁴)."""
        return self._unit[2].copy()

    def _eval(self, x, order: int) -> np.ndarray:
        """w (order 0), ψ (1) or ψ' (2) of every mode at x [m], (len(x), n)."""
        if order not in (0, 1, 2):
            raise ValueError(f"derivative order = {order!r} must be 0, 1 or 2")
        L = self.length
        x = np.atleast_1d(np.asarray(x, dtype=float))
        if np.any(~np.isfinite(x)) or np.any(x < -1e-9 * L) or np.any(x > L * (1 + 1e-9)):
            raise ValueError(f"positions x must lie on the beam, [0, {L}] m")
        nodes, vec, *_, phi = self._unit
        field = ("w", "psi", "dpsi")[order]
        return interpolate(nodes, vec, np.clip(x / L, 0.0, 1.0), field, phi) / L**order

    def shape(self, x) -> np.ndarray:
        """w_n(x), (len(x), n), dimensionless."""
        return self._eval(x, 0)

    def slope(self, x) -> np.ndarray:
        """Section rotation ψ_n(x), (len(x), n) [1/m] (w_n' in the Euler–Bernoulli limit)."""
        return self._eval(x, 1)

    def curvature(self, x) -> np.ndarray:
        """ψ_n'(x), (len(x), n) [1/m²]."""
        return self._eval(x, 2)

    def shear_strain(self, x) -> np.ndarray:
        """w_n' − ψ_n at x, (len(x), n) [1/m]."""
        L = self.length
        nodes, vec, *_, phi = self._unit
        u = np.clip(np.atleast_1d(np.asarray(x, dtype=float)) / L, 0.0, 1.0)
        return (interpolate(nodes, vec, u, "dw", phi) - interpolate(nodes, vec, u, "psi", phi)) / L

    def modal_mass(self, rho: float) -> np.ndarray:
        """∫ρ w_n² + ρI ψ_n² dx [kg] for line density ``rho`` [kg/m], ρI = r² ρ L²."""
        _, _, _, ww, pp, _ = self._unit
        return rho * self.length * (ww + self.rotary_parameter * pp)

    def modal_stiffness(self, EI: float) -> np.ndarray:
        """∫EI ψ_n'² + κGA (w_n' − ψ_n)² dx [N/m] for ``EI`` [N m²], κGA = EI/(s L²)."""
        _, _, lam, ww, pp, _ = self._unit
        return EI / self.length**3 * lam * (ww + self.rotary_parameter * pp)

    def frequencies(self, rho: float, EI: float) -> np.ndarray:
        """Bending eigenfrequencies p_n = √(λ_n EI/(ρ L⁴)) [rad/s]."""
        return np.sqrt(self._unit[2] * EI / rho) / self.length**2
