"""The sweeps' coarser ride grid, spectral_ride(..., grid="fast") (carriage/ride.py GRIDS)."""

import math

import numpy as np
import pytest
from scipy import integrate

import reduced
from carriage.comfort import wb_magnitude
from carriage.parameters import paper_vehicle
from carriage.ride import frequency_grid, spectral_ride
from carriage.track import track_psd
from test_ride import sdof

SPEEDS = np.linspace(10.0, 250.0, 25)
POINTS = ["body-centre", "bogie1", "bogie2", "bar-centre"]


# ζ = 0.01: the base step (0.011 Hz) already gives the peak 18 points per half-power width,
# the grid is uniform there: measured 3.5e-13. ζ = 0.001: the peak is refined to 6 points per
# width: measured 8.3e-6 (the default grid's 48: 2.8e-7).
@pytest.mark.parametrize("zeta, rel", [(0.01, 1e-10), (0.001, 2e-5)])
@pytest.mark.parametrize("axle", [0, 3])
def test_fast_sdof_against_closed_form_integral(axle, zeta, rel):
    """Independent route: adaptive quadrature of the hand-typed SDOF base-excitation integrand."""
    m, f0 = 1000.0, 10.0
    model, k, c = sdof(m, f0, zeta, axle)
    speeds = np.array([10.0, 36.0, 120.0, 250.0])
    r = spectral_ride(model, "body-centre", speeds, grid="fast")
    lo, hi, wn = 2 * np.pi * 0.5, 2 * np.pi * 100.0, 2 * np.pi * f0
    for i, vk in enumerate(speeds):
        V = vk / 3.6

        def ga(w, weighted=False):
            h2 = (k**2 + (c * w) ** 2) / ((k - m * w**2) ** 2 + (c * w) ** 2)
            g = w**4 * h2 * track_psd(w / V) / V
            return g * wb_magnitude(w / (2 * np.pi)) ** 2 if weighted else g

        kw = dict(points=[wn * (1 - 3 * zeta), wn, wn * (1 + 3 * zeta)], limit=500, epsabs=0, epsrel=1e-10)
        a = math.sqrt(integrate.quad(ga, lo, hi, **kw)[0])
        aw = math.sqrt(integrate.quad(ga, lo, hi, args=(True,), **kw)[0])
        assert r.rms_acceleration[i, 0] == pytest.approx(a, rel=rel)
        assert r.comfort_index[i, 0] == pytest.approx(6 * aw, rel=rel)


@pytest.fixture(scope="module", params=["none", "spring", "abb"])
def paper_reduced(request):
    return reduced.build(paper_vehicle(request.param).like_for_like())


def test_fast_agrees_with_default_and_a_fine_uniform_grid(paper_reduced):
    """All four output points, the paper's three variants (reduced model), 10–250 km/h.
    Reference: a uniform grid of 100 001 points (1e-3 Hz; 60 points per half-power width of
    the narrowest peak, the bars' bounce), which agrees with 400 001 points to 1e-12 (tests/test_ride.py)."""
    fast = spectral_ride(paper_reduced, POINTS if paper_reduced.has_bars else POINTS[:3], SPEEDS, grid="fast")
    default = spectral_ride(paper_reduced, fast.points, SPEEDS)
    fine = spectral_ride(paper_reduced, fast.points, SPEEDS, n_freq=100_001)
    for q in ("rms_acceleration", "comfort_index"):
        # measured: fast vs fine ≤ 2.6e-7; default vs fine ≤ 3.1e-6 (the default is the less
        # accurate of the two: its graded steps), so fast vs default ≤ 3.1e-6
        np.testing.assert_allclose(getattr(fast, q), getattr(fine, q), rtol=1e-6, atol=0)
        np.testing.assert_allclose(getattr(fast, q), getattr(default, q), rtol=1e-5, atol=0)
    assert fast.freq_hz.size < 0.55 * default.freq_hz.size  # it is coarser: the point of it


def test_fast_grid_is_piecewise_uniform_in_pairs(paper_reduced):
    """Simpson pairs steps 0-1, 2-3, …: with the paired layout both steps of every pair are
    equal (the property that keeps it fourth-order), and the grid spans the band."""
    g = frequency_grid(paper_reduced, (0.5, 100.0), SPEEDS, points_per_width=12, points_per_period=12,
                       max_step_hz=0.04, paired=True)
    h = np.diff(g)
    assert g[0] == 0.5 and g[-1] == 100.0 and h.size % 2 == 0 and np.all(h > 0)
    np.testing.assert_allclose(h[0::2], h[1::2], rtol=1e-9)
    assert h.max() <= (10 / 3.6) / np.ptp(paper_reduced.axle_offsets) / 12 * (1 + 1e-12)


def test_grid_peaks_are_the_state_matrix_eigenvalues():
    """damped_peaks takes the model's one eigen-decomposition (LinearModel.eig): its peaks are the
    eigenvalues of the state matrix, computed here by scipy's eigvals alone, to round-off."""
    import models
    import scipy.linalg as sla

    from carriage.ride import damped_peaks

    for variant in ("abb", "none"):
        m = models.build_linear(paper_vehicle(variant).like_for_like())
        lam = sla.eigvals(m.state_space().A)
        lam = lam[(lam.imag > 0)]
        f, z = np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam)
        keep = (0.25 < f) & (f < 200.0) & (z < 0.5)
        expected = sorted(zip(f[keep], z[keep]))
        got = sorted(damped_peaks(m, (0.5, 100.0)))
        assert len(got) == len(expected) > 10
        # eig and eigvals round differently: the state matrix reaches |λ| = 6.8e5 rad/s (the
        # axial modes), and its lowest modes are the most sensitive; measured up to 4.1e-9 in
        # frequency and damping ratio (the bounce, 1.15 Hz), 1.3e-12 in the ride values
        np.testing.assert_allclose(np.array(got), np.array(expected), rtol=2e-8, atol=0)


def test_bad_grid_refused():
    model = reduced.build(paper_vehicle("none"))
    with pytest.raises(ValueError, match="grid = 'quick' must be one of default, fast"):
        spectral_ride(model, "body-centre", [100.0], grid="quick")
    with pytest.raises(ValueError, match="n_freq"):
        spectral_ride(model, "body-centre", [100.0], grid="fast", n_freq=1001)
    with pytest.raises(ValueError, match="points_per_period"):
        frequency_grid(model, (0.5, 100.0), [100.0], points_per_period=0)
    with pytest.raises(ValueError, match="max_step_hz"):
        frequency_grid(model, (0.5, 100.0), [100.0], max_step_hz=-1.0)


def test_fast_full_model_against_default():
    """The full model (the sweeps' expensive one), paper's ABB vehicle, body centre and bar centre."""
    import models

    m = models.build_linear(paper_vehicle("abb").like_for_like())
    fast = spectral_ride(m, ["body-centre", "bar-centre"], SPEEDS, grid="fast")
    default = spectral_ride(m, ["body-centre", "bar-centre"], SPEEDS)
    # measured 1.7e-6 (the default's own error against a 4× finer grid: 1.7e-6)
    np.testing.assert_allclose(fast.comfort_index, default.comfort_index, rtol=5e-6, atol=0)
    np.testing.assert_allclose(fast.rms_acceleration, default.rms_acceleration, rtol=5e-6, atol=0)
