"""Free-free Euler–Bernoulli modes (carriage.beam) against independent references.

References: mpmath root finding and shape evaluation at high precision, the free-end
boundary conditions, orthogonality, and the closed forms ∫Y² = l Y(l)²/4 (free-free modes in
this normalisation) and ∫Y''² = α⁴ ∫Y² (from Y'''' = α⁴ Y and the free ends).
"""

import math

import mpmath as mp
import numpy as np
import pytest

from carriage.beam import FreeFreeModes, free_free_roots

L = 26.4  # the carriage body's length [m]


def _mp_root(k: int) -> mp.mpf:
    """k-th positive root of cos b cosh b = 1, by mpmath at 40 digits."""
    with mp.workdps(40):
        return mp.findroot(lambda b: mp.cos(b) - 1 / mp.cosh(b), (k + mp.mpf(1) / 2) * mp.pi)


def test_roots_match_high_precision_roots_to_1e12():
    ks = [1, 2, 3, 4, 5, 10, 50, 100, 240, 400]
    roots = free_free_roots(max(ks))
    for k in ks:
        assert abs(roots[k - 1] - float(_mp_root(k))) < 1e-12, k


def test_roots_are_the_first_n_and_none_is_missed():
    n = 30
    roots = free_free_roots(n)
    assert np.all(np.diff(roots) > 0)
    b = np.linspace(1e-3, roots[-1] + 0.5, 200_001)
    f = np.cos(b) * np.cosh(b) - 1.0
    assert np.count_nonzero(np.diff(np.sign(f)) != 0) == n
    # the k-th root tends to (k + 1/2) π
    assert abs(roots[-1] - (n + 0.5) * np.pi) < 1e-12


def test_roots_as_printed_in_model_md():
    printed = [4.730041, 7.853205, 10.995608]  # 6 decimals
    assert np.all(np.abs(free_free_roots(3) - printed) <= 0.5e-6)


def test_paper_normalisation_of_the_first_body_mode():
    Y = FreeFreeModes(L, 1).shape([0.0, L / 2, L])[:, 0]
    # the paper's values (docs/model.md §2.2): Yc(0) = −2.0356, Yc(lc/2) = 1.2373 (4 decimals); Y(l) = Y(0) (symmetric mode)
    assert abs(Y[0] - (-2.0356)) <= 0.5e-4
    assert abs(Y[1] - 1.2373) <= 0.5e-4
    assert abs(Y[2] - Y[0]) < 1e-12


def _mp_shape(b, l, x, order):
    """Y^(order)(x) of the mode with root b, from the printed formula at high precision."""
    a = b / l
    D = (mp.sin(b) - mp.sinh(b)) / (mp.cosh(b) - mp.cos(b))
    Y = lambda s: mp.sin(a * s) + mp.sinh(a * s) + D * (mp.cos(a * s) + mp.cosh(a * s))
    return mp.diff(Y, x, order)


@pytest.mark.parametrize("k", [1, 2, 3, 10, 240])
def test_shapes_and_two_derivatives_match_high_precision_formula(k):
    modes = FreeFreeModes(L, k)
    x = np.array([0.0, 0.37, 5.1, L / 2, 20.0, L])
    got = [modes.shape(x)[:, -1], modes.slope(x)[:, -1], modes.curvature(x)[:, -1]]
    # βl = 754 for k = 240: the printed formula cancels e^{βl}, so the reference needs ~360 digits
    dps = 40 + int(modes.roots[-1] / math.log(10))
    with mp.workdps(dps):
        b = mp.mpf(modes.roots[-1])  # exactly the root the class uses
        for order in range(3):
            ref = np.array([float(_mp_shape(b, mp.mpf(L), mp.mpf(xi), order)) for xi in x])
            # float evaluation of sin(αx) with αx up to βl: absolute error ~ βl·eps per unit α^order
            scale = 2.0 * modes.alpha[-1] ** order
            assert np.max(np.abs(got[order] - ref)) < 1e-13 * modes.roots[-1] * scale, order


def test_free_ends_carry_no_moment():
    modes = FreeFreeModes(L, 20)
    curv = modes.curvature([0.0, L])
    assert np.max(np.abs(curv) / modes.alpha**2) < 1e-11


def test_modes_are_orthogonal_to_each_other_and_to_the_rigid_modes():
    modes = FreeFreeModes(L, 8)
    xg, wg = np.polynomial.legendre.leggauss(200)  # independent of the class's own quadrature
    x, w = 0.5 * L * (xg + 1), 0.5 * L * wg
    Y = modes.shape(x)
    gram = (Y * w[:, None]).T @ Y
    diag = np.diag(gram)
    assert np.max(np.abs(gram - np.diag(diag))) < 1e-12 * diag.max()
    assert np.max(np.abs(w @ Y)) < 1e-12 * L
    assert np.max(np.abs((w * (x - L / 2)) @ Y)) < 1e-12 * L**2


@pytest.mark.parametrize("n", [1, 5, 60, 240])
def test_modal_mass_and_stiffness_closed_forms(n):
    rho, EI = 1287.9, 3.158e9
    modes = FreeFreeModes(L, n)
    Yl = modes.shape([L])[0]
    mass, stiff = modes.modal_mass(rho), modes.modal_stiffness(EI)
    # relative round-off of the quadrature grows with the number of half-waves
    tol = 1e-15 * (100 + modes.roots[-1])
    np.testing.assert_allclose(mass, rho * L * Yl**2 / 4, rtol=tol)
    np.testing.assert_allclose(stiff, EI * modes.alpha**4 * mass / rho, rtol=tol)
    np.testing.assert_allclose(modes.frequencies(rho, EI) ** 2, stiff / mass, rtol=tol)
    assert np.all(np.isfinite(modes.shape(np.linspace(0, L, 7))))


@pytest.mark.parametrize("n", [0, -1, 1.5, math.nan, math.inf, "3", None])
def test_bad_number_of_modes(n):
    with pytest.raises(ValueError, match=r"number of roots n = .* must be an integer >= 1"):
        FreeFreeModes(L, n)


@pytest.mark.parametrize("length", [0.0, -1.0, math.nan, math.inf])
def test_bad_length(length):
    with pytest.raises(ValueError, match=r"beam length = .* m must be a finite number in \(0, ∞\)"):
        FreeFreeModes(length, 1)
