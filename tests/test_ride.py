"""Spectral and time-domain ride values (carriage/ride.py)."""

import math

import numpy as np
import pytest
from scipy import integrate

import reduced
from carriage.comfort import wb_magnitude
from carriage.frf import track_frf
from carriage.linear import LinearModel
from carriage.modes import damped_modes
from carriage.parameters import paper_vehicle
from carriage.ride import (
    lsim_response,
    spectral_ride,
    steady_state_response,
    time_ride,
    wheelset_inputs,
)
from carriage.track import random_track, track_psd

POINTS = ["body-centre", "bogie1", "bogie2", "bar-centre"]


def sdof(m=1000.0, f0=10.0, zeta=0.01, axle=0):
    """Mass on a spring-damper whose base is wheelset ``axle``: m ẍ + c ẋ + k x = c ż + k z."""
    k = m * (2 * np.pi * f0) ** 2
    c = 2 * zeta * math.sqrt(k * m)
    P, R = np.zeros((1, 4)), np.zeros((1, 4))
    P[0, axle], R[0, axle] = c, k
    return LinearModel(
        M=np.array([[m]]), C=np.array([[c]]), K=np.array([[k]]), P=P, R=R, dof_labels=("x",),
        axle_offsets=np.array([10.78, 8.22, -8.22, -10.78]),
        body_rows=lambda x: np.ones((len(x), 1)), bar_rows=None,
        components={"body": np.array([0])}, bogie_rows=np.zeros((2, 2, 1)),
        geometry={"lc": 1.0, "lc1": 1.0, "lc2": 0.0}, line_density={"body": m}, name="sdof",
    ), k, c


@pytest.fixture(scope="module")
def abb():
    return reduced.build(paper_vehicle("abb"))


@pytest.mark.parametrize("standard", ["EN12299", "ISO2631"])
@pytest.mark.parametrize("axle", [0, 3])
def test_sdof_against_closed_form_integral(axle, standard):
    m, f0, zeta = 1000.0, 10.0, 0.01
    model, k, c = sdof(m, f0, zeta, axle)
    speeds = np.array([0.0, 36.0, 120.0, 250.0])
    r = spectral_ride(model, "body-centre", speeds, standard=standard)
    lo, hi = 2 * np.pi * 0.5, 2 * np.pi * 100.0
    for i, vk in enumerate(speeds):
        if vk == 0:
            assert r.rms_acceleration[i, 0] == 0.0 and r.comfort_index[i, 0] == 0.0
            continue
        V = vk / 3.6

        def ga(w, weighted=False):
            h2 = (k**2 + (c * w) ** 2) / ((k - m * w**2) ** 2 + (c * w) ** 2)
            g = w**4 * h2 * track_psd(w / V) / V
            return g * wb_magnitude(w / (2 * np.pi), standard) ** 2 if weighted else g

        wn = 2 * np.pi * f0
        kw = dict(points=[wn * (1 - 3 * zeta), wn, wn * (1 + 3 * zeta)], limit=500, epsabs=0, epsrel=1e-10)
        a = math.sqrt(integrate.quad(ga, lo, hi, **kw)[0])
        aw = math.sqrt(integrate.quad(ga, lo, hi, args=(True,), **kw)[0])
        # the adaptive grid resolves the ζ = 0.01 peak (48 points per half-power width):
        # Simpson's error measured ≤ 2.3e-7 in the r.m.s. values (both standards)
        assert r.rms_acceleration[i, 0] == pytest.approx(a, rel=1e-6)
        assert r.comfort_index[i, 0] == pytest.approx(6 * aw, rel=1e-6)


def test_phase_method_equals_solving_per_speed(abb):
    speeds = np.array([20.0, 140.0, 250.0])
    r = spectral_ride(abb, POINTS, speeds, n_freq=3001)
    f = r.freq_hz
    w = 2 * np.pi * f
    for i, vk in enumerate(speeds):
        V = vk / 3.6
        Ha = track_frf(abb, f, POINTS, speed_kmh=vk, acceleration=True).response
        ga = np.abs(Ha) ** 2 * (track_psd(w / V) / V)[:, None]
        np.testing.assert_allclose(r.rms_acceleration[i], np.sqrt(integrate.simpson(ga, x=w, axis=0)), rtol=1e-12)


def test_adaptive_grid_converged(abb):
    """The bars' bounce (27.9 Hz, ζ = 0.0011, half-power width 0.06 Hz) is the narrowest peak;
    a uniform grid of 100 001 points (1e-3 Hz, 60 points per width; Simpson) is the reference
    (it agrees with 400 001 points to 1e-12). Measured: the adaptive grid is within 3e-6."""
    speeds = [10.0, 100.0, 250.0]
    r = spectral_ride(abb, POINTS, speeds)
    fine = spectral_ride(abb, POINTS, speeds, n_freq=100_001)
    np.testing.assert_allclose(r.rms_acceleration, fine.rms_acceleration, rtol=1e-4)
    np.testing.assert_allclose(r.comfort_index, fine.comfort_index, rtol=1e-4)
    assert r.freq_hz.size < 30_000


def test_levels_standards_and_zero_speed(abb):
    sp = np.arange(0.0, 251.0, 50.0)
    low = spectral_ride(abb, POINTS, sp)
    high = spectral_ride(abb, POINTS, sp, track="ore-b176-high")
    assert np.all(low.rms_acceleration[0] == 0) and not np.any(np.isnan(low.comfort_index))
    np.testing.assert_allclose(high.rms_acceleration[1:] / low.rms_acceleration[1:], math.sqrt(1.080e-6 / 4.032e-7), rtol=1e-12)
    iso = spectral_ride(abb, POINTS, sp, standard="ISO2631")
    assert np.all(iso.rms_acceleration == low.rms_acceleration)
    assert not np.allclose(iso.comfort_index[1:], low.comfort_index[1:], rtol=1e-3)
    assert low.as_records()[1]["speed_kmh"] == 50.0


def test_bad_inputs(abb):
    with pytest.raises(ValueError, match="speeds_kmh"):
        spectral_ride(abb, "body-centre", [-10.0])
    with pytest.raises(ValueError, match="band_hz"):
        spectral_ride(abb, "body-centre", [100.0], band_hz=(50, 10))
    with pytest.raises(ValueError, match="track = 'bad' must be one of ore-b176-low, ore-b176-high"):
        spectral_ride(abb, "body-centre", [100.0], track="bad")
    with pytest.raises(ValueError, match="bar-centre"):
        spectral_ride(reduced.build(paper_vehicle("none")), "bar-centre", [100.0])
    undamped = reduced.build(paper_vehicle("none")).undamped()
    with pytest.raises(ValueError, match="undamped"):
        spectral_ride(undamped, "body-centre", [100.0])
    with pytest.raises(ValueError, match="undamped"):  # the uniform grid checks it too
        spectral_ride(undamped, "body-centre", [100.0], n_freq=2001)
    with pytest.raises(ValueError, match="n_freq"):
        spectral_ride(abb, "body-centre", [100.0], n_freq=float("nan"))
    with pytest.raises(ValueError, match="standard"):
        spectral_ride(abb, "body-centre", [100.0], standard="ISO9999")


@pytest.fixture(scope="module")
def periodic_case(abb):
    """200 km/h on a 4 km periodic track: record = one period (72 s) after 20 s of start-up."""
    V = 200 / 3.6
    tr = random_track(4000.0, speed_kmh=200.0, seed=5)
    fs = 2000.0
    T = tr.period / V
    t = np.arange(0.0, 20.0 + T, 1 / fs)
    a = steady_state_response(abb, tr, t, POINTS, speed_kmh=200.0)
    return V, tr, fs, T, t, a


def test_lsim_from_rest_reaches_the_steady_state(abb):
    V = 200 / 3.6
    tr = random_track(1000.0, speed_kmh=200.0, seed=2)
    fs = 4000.0
    t = np.arange(0.0, 25.0, 1 / fs)
    z, zd = wheelset_inputs(abb, tr, t, speed_kmh=3.6 * V)
    al = lsim_response(abb, t, z, zd, POINTS)
    ass = steady_state_response(abb, tr, t, POINTS, speed_kmh=3.6 * V)
    tail = t >= 20.0
    rms = np.sqrt(np.mean(ass[tail] ** 2, axis=0))
    err = np.sqrt(np.mean((al[tail] - ass[tail]) ** 2, axis=0)) / rms
    # Start-up transient: from rest, the error is the free response to minus the steady state
    # at t = 0, each mode decaying as e^{-ζωt}. The slowest mode seen at these (centre)
    # points is the bars' bounce (27.9 Hz, ζ = 0.0011, ζω = 0.19 /s): e^{-0.19·20} = 0.022
    # at t = 20 s (the others: body bounce 2.7e-6, bars' bending 7.6e-4, the rest < 1e-9).
    # Its transient, at most the bar centre's steady r.m.s. at the start, is seen at point p
    # scaled by the mode shape φ(p)/φ(bar centre): the tolerance at p is
    # e^{-ζω·20 s} |φ(p)/φ(bar centre)| rms(bar centre)/rms(p) = 0.022 (bar centre),
    # 2.4e-3 (body centre), 3.9e-5 (bogies). Measured 2.6e-3, 2.9e-4, 6e-6: the same factor
    # ~8 below at every point, the bars' transient starting at ~0.12 of the r.m.s. The
    # first-order hold of the inputs at 4 kHz is below the 6e-6 of the bogies.
    m = damped_modes(abb)
    k = m.labels.index("bars bounce")
    phi = abb.output_rows(POINTS)[0] @ m.shapes[:, k]
    decay = math.exp(-2 * np.pi * m.frequency_hz[k] * m.damping_ratio[k] * 20.0)
    tol = decay * np.abs(phi / phi[3]) * rms[3] / rms
    assert np.all(err < tol), (err, tol)


def test_time_record_of_one_period_reproduces_the_spectral_sum(abb, periodic_case):
    V, tr, fs, T, t, a = periodic_case
    rec = (t >= 20.0) & (t < 20.0 + T - 0.5 / fs)
    ms_time = np.mean(a[rec] ** 2, axis=0)
    # Parseval over exactly one period: the mean square is Σ_k |A_k|²/2, the discrete spectrum
    w = V * tr.wavenumber
    Ha = track_frf(abb, w / (2 * np.pi), POINTS, speed_kmh=3.6 * V, acceleration=True).response
    discrete = 0.5 * np.sum((tr.amplitude[:, None] * np.abs(Ha)) ** 2, axis=0)
    np.testing.assert_allclose(ms_time, discrete, rtol=1e-8)
    # … which is the midpoint rule of the spectral integral on Δf = V/L = 0.0139 Hz: the
    # narrowest peak (half-width ζf = 0.031 Hz) makes an error ~ e^{-2π ζf/Δf} ≈ 1e-6 of its
    # share; the spectral value's adaptive grid adds ≤ 3e-6 (test_adaptive_grid_converged).
    # Measured 1.1e-6 (bogies) to 7.7e-6 (body centre); 5e-5 leaves a factor 6
    spec = spectral_ride(abb, POINTS, [200.0])
    np.testing.assert_allclose(np.sqrt(ms_time), spec.rms_acceleration[0], rtol=5e-5)


def test_time_ride_against_spectral(abb, periodic_case):
    V, tr, fs, T, t, a = periodic_case
    spec = spectral_ride(abb, POINTS, [200.0])
    n_rec = int(round(T * fs))
    for p in range(len(POINTS)):
        # the Wb filter starts from rest at t = 0 and has settled after 20 s
        r = time_ride(a[: int(20 * fs) + n_rec, p], fs, discard_s=20.0)
        # the same record as above (quadrature errors ~1e-6, measured 1.1e-6 to 7.7e-6)
        assert r.rms_acceleration == pytest.approx(spec.rms_acceleration[0, p], rel=5e-5)
        # digital Wb within 0.35 % of the analogue at 2 kHz up to 80 Hz, plus the quadrature
        assert r.comfort_index_rms == pytest.approx(spec.comfort_index[0, p], rel=5e-3)
        # EN 12299: the 95th percentile of window values lies above their quadratic mean
        assert r.comfort_index > r.comfort_index_rms


def test_any_point_of_body_or_bars(abb):
    named = spectral_ride(abb, ("body-centre", "bar-centre"), [160.0])
    pos = spectral_ride(abb, [13.2, ("bars", 2.64)], [160.0])
    np.testing.assert_allclose(pos.rms_acceleration, named.rms_acceleration, rtol=1e-12)
    assert pos.points == ("body x=13.2 m", "bars x=2.64 m")
    with pytest.raises(ValueError, match="xc"):
        spectral_ride(abb, 30.0, [160.0])


def test_time_domain_bad_inputs(abb):
    tr = random_track(500.0, speed_kmh=200.0, seed=1)
    with pytest.raises(ValueError, match="speed"):
        steady_state_response(abb, tr, np.arange(10.0), speed_kmh=0.0)
    with pytest.raises(ValueError, match="discard_s"):
        time_ride(np.zeros(100), 1000.0, discard_s=1.0)
    with pytest.raises(ValueError, match="shorter than one window"):
        time_ride(np.zeros(1000), 1000.0)
    for fs in (float("nan"), 0.0, -1000.0, float("inf"), "fast"):
        with pytest.raises(ValueError, match="sample rate fs"):
            time_ride(np.zeros(1000), fs)


def test_cli_json(capsys):
    import json

    from validation.ride import main

    assert main(["--variant", "none", "--point", "bogie1", "--speeds", "0:200:100", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [p["speed_kmh"] for p in out["points"]] == [0.0, 100.0, 200.0]
    assert out["points"][0]["rms_acceleration"] == 0.0 and out["points"][0]["comfort_index"] == 0.0
    ref = spectral_ride(reduced.build(paper_vehicle("none")), "bogie1", [100.0, 200.0])
    assert out["points"][2]["comfort_index"] == pytest.approx(ref.comfort_index[1, 0], rel=1e-12)
    with pytest.raises(ValueError, match="speeds"):
        main(["--speeds", "100:0:10"])


def test_cli_json_comfort_error_estimate(capsys):
    """validation.ride --json: each speed's comfort_error_estimate (null at 0 km/h) holds against
    the full model's comfort index at the same speeds (the paper's model here: 1–13 % off)."""
    import json

    from validation import registry
    from validation.ride import main

    assert main(["--speeds", "0,100,250", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)["points"]
    assert out[0]["comfort_error_estimate"] is None
    v = paper_vehicle()
    full = spectral_ride(registry.build(registry.FULL, v), "body-centre", [100.0, 250.0])
    for rec, n_full in zip(out[1:], full.comfort_index[:, 0]):
        actual = abs(rec["comfort_index"] / n_full - 1)
        assert actual > 0.01 and actual <= rec["comfort_error_estimate"] <= 3 * actual
    assert main(["--speeds", "100", "--json", "--model", "full"]) == 0
    assert "comfort_error_estimate" not in json.loads(capsys.readouterr().out)["points"][0]
