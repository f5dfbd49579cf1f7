"""Free-free Euler–Bernoulli beam modes, in the paper's normalisation.

Y(x) = sin αx + sinh αx + D (cos αx + cosh αx),  D = (sin αl − sinh αl)/(cosh αl − cos αl),
with αl a root of cos αl cosh αl = 1. Lengths in m, α in 1/m.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from .validate import integer, positive


def _sech(b):
    # 1/cosh b without overflow for large b
    e = np.exp(-np.abs(b))
    return 2.0 * e / (1.0 + e * e)


def _characteristic(b: float) -> float:
    # cos b cosh b − 1, divided by cosh b to stay O(1) for large b
    return np.cos(b) - _sech(b)


_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(24)  # per panel of _integral


@lru_cache(maxsize=None)
def _roots(n: int) -> tuple[float, ...]:
    roots = []
    for k in range(1, n + 1):
        # the k-th root lies within (k π, (k + 1) π) and tends to (k + 1/2) π
        roots.append(brentq(_characteristic, k * np.pi, (k + 1) * np.pi, xtol=1e-14, rtol=1e-15))
    return tuple(roots)


def free_free_roots(n: int) -> np.ndarray:
    """The first ``n`` positive roots βl of cos βl cosh βl = 1 (4.730041, 7.853205, …)."""
    return np.array(_roots(integer("number of roots n", n, 1)))


class FreeFreeModes:
    """The first ``n`` bending modes of a uniform free-free beam of length ``length``.

    Shapes are dimensionless (paper's normalisation: Y(0) = −2.0356 for mode 1 … with sign
    conventions as printed); derivatives are per metre and per metre².
    Modal mass ∫ρY² dx [kg] and modal stiffness ∫EI Y''² dx [N/m] for line density ``rho``
    [kg/m] and bending stiffness ``EI`` [N m²].
    """

    def __init__(self, length: float, n: int):
        self.length = positive("beam length", length, "m")
        self.roots = free_free_roots(n)
        self.alpha = self.roots / self.length
        b = self.roots
        # num and denom of D times 2e^{-βl}: no overflow at any βl
        e = np.exp(-b)
        denom = 1.0 + e * e - 2.0 * np.cos(b) * e
        self.D = (2.0 * np.sin(b) * e - 1.0 + e * e) / denom
        # (1 + D) e^{βl} without cancellation (D → −1 as βl grows)
        self._grow = 2.0 * (e + np.sin(b) - np.cos(b)) / denom

    @property
    def n(self) -> int:
        return self.roots.size

    def _eval(self, x, order: int) -> np.ndarray:
        """Derivative of ``order`` (0–3) of every shape at x [m], shape (len(x), n)."""
        if order not in (0, 1, 2, 3):
            raise ValueError(f"derivative order = {order!r} must be 0, 1, 2 or 3")
        x = np.atleast_1d(np.asarray(x, dtype=float))[:, None]
        a, D, g = self.alpha[None, :], self.D[None, :], self._grow[None, :]
        ax = a * x
        s, c = np.sin(ax), np.cos(ax)
        # hyperbolic parts in exponentials: (1 + D) e^{αx} = g e^{αx − αl} stays O(1)
        grow, decay = 0.5 * g * np.exp(ax - self.roots[None, :]), 0.5 * (D - 1.0) * np.exp(-ax)
        even = grow + decay  # sinh αx + D cosh αx
        odd = grow - decay  # cosh αx + D sinh αx
        trig = (s + D * c, c - D * s, -s - D * c, -c + D * s)[order]
        hyp = (even, odd, even, odd)[order]
        return a**order * (trig + hyp)

    def shape(self, x) -> np.ndarray:
        """Y_n(x), shape (len(x), n), dimensionless."""
        return self._eval(x, 0)

    def slope(self, x) -> np.ndarray:
        """Y_n'(x), shape (len(x), n), 1/m."""
        return self._eval(x, 1)

    def curvature(self, x) -> np.ndarray:
        """Y_n''(x), shape (len(x), n), 1/m²."""
        return self._eval(x, 2)

    def _integral(self, order: int) -> np.ndarray:
        """∫₀ˡ Y_n^(order)² dx, by composite Gauss–Legendre quadrature (exact to round-off).

        One panel per half-wave of the highest mode, so the cost grows linearly with n.
        """
        panels = int(self.roots[-1] / np.pi) + 4
        edges = np.linspace(0.0, self.length, panels + 1)
        half = 0.5 * np.diff(edges)[:, None]
        x = ((edges[:-1, None] + half) + half * _GAUSS_X[None, :]).ravel()
        w = (half * _GAUSS_W[None, :]).ravel()
        return w @ (self._eval(x, order) ** 2)

    def modal_mass(self, rho: float) -> np.ndarray:
        """∫ρ Y_n² dx [kg] for line density ``rho`` [kg/m]."""
        return rho * self._integral(0)

    def modal_stiffness(self, EI: float) -> np.ndarray:
        """∫EI Y_n''² dx [N/m] for bending stiffness ``EI`` [N m²]."""
        return EI * self._integral(2)

    def frequencies(self, rho: float, EI: float) -> np.ndarray:
        """Bending eigenfrequencies p_n = α_n² √(EI/ρ) [rad/s]."""
        return self.alpha**2 * np.sqrt(EI / rho)
