"""Property-based tests over random valid vehicles: symmetric, definite matrices, finite FRFs,
and the rigid-translation static limit."""

import math

import numpy as np
from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st

import reduced
from carriage.frf import track_frf
from carriage.limits import NumericRangeError
from carriage.parameters import Bars, Carriage, Fastening, Vehicle

SCALED = ("mc", "mb", "Jb", "EcIc", "kzc", "czc", "kxc", "cxc", "kzb", "czb", "mmc", "kmc", "cmc", "hc", "hb")
factor = st.floats(0.3, 3.0)


@st.composite
def vehicles(draw):
    base = Carriage()
    scaled = {name: getattr(base, name) * draw(factor) for name in SCALED}
    lc = draw(st.floats(15.0, 35.0))
    lc2 = lc * draw(st.floats(0.08, 0.3))
    lc1 = lc - lc * draw(st.floats(0.08, 0.3))  # not necessarily symmetric
    ab = min(draw(st.floats(0.8, 1.6)), 0.9 * lc2, 0.9 * (lc - lc1))  # the axles under the body
    carriage = Carriage(**scaled, lc=lc, lc1=lc1, lc2=lc2, ab=ab,
                        Jc=scaled["mc"] * lc**2 / 12 * draw(st.floats(0.8, 1.2)))
    span = lc1 - lc2  # the supports lie between the secondary suspensions
    l = span * draw(st.floats(0.05, 0.9))
    l2 = lc2 + draw(st.floats(0.02, 0.98)) * (span - l)
    bars = Bars(E=210e9 * draw(factor), d=0.17 * draw(factor), rho=178.18 * draw(factor),
                l1=l2 + l, l2=l2, h=1.2 * draw(factor), cm=860.0 * draw(factor))
    fastening = Fastening(kz=10 ** draw(st.floats(6.0, 11.0)),
                          K=draw(st.one_of(st.just(math.inf), st.floats(0.1, 100.0))))
    variant = draw(st.sampled_from(["none", "spring", "abb"]))
    try:  # a vehicle outside the numerical ranges (carriage/limits.py, ~20 % of these draws) is not valid
        return Vehicle(variant=variant, carriage=carriage, bars=bars, fastening=fastening,
                       modal_values="integrated", jc=draw(st.sampled_from(["table", "uniform"])))
    except NumericRangeError:
        reject()


models = st.builds(reduced.build, vehicles(), st.integers(1, 4), st.integers(1, 3))
SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(models)
def test_matrices_symmetric_and_definite(m):
    for key in "MCK":
        A = getattr(m, key)
        np.testing.assert_allclose(A, A.T, rtol=0, atol=1e-13 * np.abs(A).max(), err_msg=key)
    np.linalg.cholesky(m.M)
    for key in "CK":
        w = np.linalg.eigvalsh(getattr(m, key))
        assert w.min() >= -1e-12 * w.max(), key


@SETTINGS
@given(models)
def test_unit_wheelset_lift_is_a_rigid_translation(m):
    q = m.static_input_response()
    x = np.linspace(0.0, m.geometry["lc"], 7)
    # solve accuracy ~ cond(K)·eps, cond(K) up to ~1e9 over these parameter ranges
    np.testing.assert_allclose(m.body_rows(x) @ q, 1.0, atol=1e-6)
    np.testing.assert_allclose(m.bogie_rows[:, 0] @ q, 1.0, atol=1e-6)
    if m.has_bars:
        np.testing.assert_allclose(m.bar_rows(np.linspace(0.0, m.geometry["l"], 5)) @ q, 1.0, atol=1e-6)


@SETTINGS
@given(vehicles(), st.integers(1, 4), st.integers(1, 3), st.floats(1.0, 100.0))
def test_damped_frf_is_the_harmonic_solution(v, nb, nr, speed):
    """(−ω²M + iωC + K) q̄ = (iωP + R) z̄ solved frequency by frequency, with z̄_j = e^{iω x_j/V}
    from the axles' positions x_j = lc1 ± ab, lc2 ± ab along the body (unequal overhangs
    here). The time origin is a convention, so the reference-free products H_p H̄_q are
    compared; the static limit is 1."""
    m = reduced.build(v, nb, nr)
    c = v.carriage
    points = ["body-centre", "bogie1", "bogie2"] + (["bar-centre"] if m.has_bars else [])
    f = np.array([0.0, 0.7, 3.1, 9.0, 27.0, 80.0])
    H = track_frf(m, f, points, speed_kmh=3.6 * speed).response
    np.testing.assert_allclose(H[0], 1.0, atol=1e-6)  # static limit
    x_axle = np.array([c.lc1 + c.ab, c.lc1 - c.ab, c.lc2 + c.ab, c.lc2 - c.ab])
    rows, _ = m.output_rows(points)
    ref = np.empty_like(H)
    bound = np.empty(f.size)
    eps = np.finfo(float).eps
    for k, w in enumerate(2 * np.pi * f):
        D = -(w**2) * m.M + 1j * w * m.C + m.K
        X = rows @ np.linalg.solve(D, 1j * w * m.P + m.R)  # (p, 4): each axle's contribution
        ref[k] = X @ np.exp(1j * w * x_axle / speed)
        # round-off of the two routes: the solves (cond(D)·eps) and the phases ω x/V, whose
        # rounding (|ω x/V|·eps rad) differs between the routes' time origins; both amplified
        # where the four axles' contributions cancel (Σ|X_j|)² / max|H H̄|. Measured at most
        # 0.62 of this bound over 2000 random vehicles; a wrong phase or axle gives errors of order 1
        amp = (np.abs(X).sum(axis=1) ** 2).max() / (np.abs(ref[k]) ** 2).max()
        bound[k] = 4 * eps * (np.linalg.cond(D) + w * np.abs(x_axle).max() / speed) * amp
    cross, cross_ref = (np.einsum("fp,fq->fpq", A, A.conj()) for A in (H, ref))
    err = np.abs(cross - cross_ref).max(axis=(1, 2)) / np.abs(cross_ref).max(axis=(1, 2))
    assert np.all(err <= bound), (err, bound)
