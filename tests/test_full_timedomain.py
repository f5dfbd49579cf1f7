"""Time domain of the full model: steady-state harmonic response against the linear FRF."""

from __future__ import annotations

import math

import numpy as np
import pytest

import models
from carriage.frf import track_frf
from carriage.parameters import paper_vehicle
from models.timedomain import DEFAULT_STEP, HarmonicProfile, simulate

KMH = 200.0
V = KMH / 3.6  # [m/s]
Z = 1e-3  # track amplitude [m]: rotations ~1e-5 rad, so the ANCF's geometric nonlinearity is ~1e-10


@pytest.fixture(scope="module")
def abb():
    v = paper_vehicle("abb", K=5.0).like_for_like()
    return v, models.build_linear(v)


def _harmonic_amplitude(t, y, f, periods):
    """Complex amplitude Y of y ≈ Re(Y e^{iωt}) by least squares over the last ``periods``."""
    w = 2 * np.pi * f
    sel = t >= t[-1] - periods / f - 1e-9
    B = np.column_stack([np.cos(w * t[sel]), -np.sin(w * t[sel])])
    c = np.linalg.lstsq(B, y[sel], rcond=None)[0]
    return c[0] + 1j * c[1]


CASES = [("abb", 5.0, 2.0), ("abb", 5.0, 8.0), ("abb", 5.0, 14.0), ("abb", math.inf, 8.0), ("spring", math.inf, 14.0)]


@pytest.mark.parametrize("var,K,f", CASES)
def test_harmonic_steady_state_against_frf(abb, var, K, f):
    """Exudyn's generalized-α run (nonlinear ANCF) started on the linear steady state stays
    on it: complex amplitude of displacement and acceleration at the four points within
    0.1 % of the linear model's FRF. The step's frequency warp (ωh)²/12 is 1e-6 at 2 Hz,
    1.3e-5 at 8 Hz, 4e-5 at 14 Hz; times the FRF's slope it predicts |H(ω̃)/H(ω) − 1| up to
    0.3e-5 / 0.85e-4 / 2.75e-4; measured 1.1e-5 / 0.93e-4 / 3.3e-4 (the rest: the start on
    the unwarped steady state and ρ∞ = 0.9). 1e-3 is 3× the largest; a one-step lag of the
    input would be a phase error ωh = 3.1e-3 at 2 Hz (1.3e-2 at 8 Hz) and fail. A wrong FRF
    or a wrong time model would start a transient that the fit over the last two of four
    periods would show."""
    if (var, K) == ("abb", 5.0):
        v, lin = abb
    else:  # K = ∞: the exact longitudinal constraint; spring: the bars as a spring 2k
        v = paper_vehicle(var, K=K).like_for_like() if var == "abb" else paper_vehicle(var).like_for_like()
        lin = models.build_linear(v)
    prof = HarmonicProfile(Z, V / f, phase=0.3)
    sim = simulate(v, prof, speed_kmh=KMH, duration_s=4.0 / f, initial="steady-state")
    pts = list(sim.displacement)
    assert pts == ["body-centre", "bogie1", "bogie2"] + (["bar-centre"] if var == "abb" else [])
    Hd = track_frf(lin, [f], pts, speed_kmh=KMH).response[0] * np.exp(0.3j)
    Ha = track_frf(lin, [f], pts, speed_kmh=KMH, acceleration=True).response[0] * np.exp(0.3j)
    for i, p in enumerate(pts):
        for series, H in ((sim.displacement[p], Hd[i]), (sim.acceleration[p], Ha[i])):
            Y = _harmonic_amplitude(sim.t, series, f, 2) / Z
            assert abs(Y / H - 1) < 1e-3, (p, f, abs(Y / H - 1))
    # the samples prescribed to the wheelsets are the profile under each axle at the same
    # instant (the fast run's wheelsets are forces: test_force_inputs_are_the_constrained_run
    # shows they impose the constrained wheelsets' motion); a one-step lag would be
    # Z ωh ≈ 3e-6 m at 2 Hz
    xi = V * sim.t[:, None] + lin.axle_offsets[None, :]
    assert sim.info["wheelsets"] == "force"
    assert sim.wheelset_displacement.shape == (sim.t.size, 4)
    np.testing.assert_allclose(sim.wheelset_displacement, prof.elevation(xi), rtol=0, atol=1e-15)


@pytest.mark.parametrize("wheelsets", ["constraint", "force"])
def test_rest_start_fades_the_profile_in(capsys, wheelsets):
    """With constrained wheelsets their displacements are Exudyn's (node sensors: the
    constraint is exact, index 3, measured 1e-20 m); as forces, the prescribed samples."""
    v = paper_vehicle("none")
    prof = HarmonicProfile(Z, V / 5.0)
    sim = simulate(v, prof, speed_kmh=KMH, duration_s=0.2, fade=0.1, initial="rest", progress=True,
                   body_elements=12, wheelsets=wheelsets)
    assert sim.t[1] - sim.t[0] == pytest.approx(DEFAULT_STEP)
    assert set(sim.displacement) == {"body-centre", "bogie1", "bogie2"}
    assert np.all(sim.wheelset_displacement[0] == 0.0)
    lin = models.build_linear(v, 12)
    # imposed by Exudyn (node sensors): the faded profile during the fade (a window
    # w = ½(1 − cos πt/T) between 0 and 1, strictly inside at mid-fade), the profile after it
    xi = V * sim.t[:, None] + lin.axle_offsets[None, :]
    w = 0.5 * (1 - np.cos(np.pi * np.clip(sim.t / 0.1, 0, 1)))
    np.testing.assert_allclose(sim.wheelset_displacement, w[:, None] * prof.elevation(xi), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(sim.inputs, w[:, None] * prof.elevation(xi))
    assert sim.displacement["body-centre"][0] == 0.0
    assert np.max(np.abs(sim.acceleration["bogie1"])) > 0
    assert sim.info["realtime_ratio"] > 0
    assert "models.simulate" in capsys.readouterr().err
    # fade = 0: a step input, the wheelsets start on the profile under a vehicle at rest
    step = simulate(v, prof, speed_kmh=KMH, duration_s=4 * DEFAULT_STEP, fade=0.0, initial="rest",
                    body_elements=12, wheelsets=wheelsets)
    np.testing.assert_allclose(step.wheelset_displacement, prof.elevation(xi[:5]), rtol=0, atol=1e-15)
    assert step.displacement["body-centre"][0] == 0.0


def test_bad_input():
    v = paper_vehicle("none")
    prof = HarmonicProfile(Z, 10.0)
    with pytest.raises(ValueError, match="speed_kmh = 0.0 km/h"):
        simulate(v, prof, speed_kmh=0.0, duration_s=1.0)
    with pytest.raises(ValueError, match="duration_s = -1.0 s"):
        simulate(v, prof, speed_kmh=KMH, duration_s=-1.0)
    with pytest.raises(ValueError, match="initial"):
        simulate(v, prof, speed_kmh=KMH, duration_s=1.0, initial="cold")
    with pytest.raises(ValueError, match="harmonic"):
        simulate(v, object.__new__(type("P", (), {"elevation": None, "slope": None})), speed_kmh=KMH,
                 duration_s=1.0, initial="steady-state")
    with pytest.raises(ValueError, match="wavelength"):
        HarmonicProfile(Z, -1.0)
    with pytest.raises(ValueError, match="step_s"):
        simulate(v, prof, speed_kmh=KMH, duration_s=1e-4, step_s=1e-3)


def test_from_rest_settles_on_the_frf():
    """Without the steady-state start: from rest, profile faded in over 1 s, no bars (their
    rigid modes are nearly undamped); the slowest mode seen at the body, bounce with
    ζω = 0.66 1/s, has decayed to e^{-6} after 10 s. Measured 5.3e-4 (body centre), 4.5e-4
    (bogie): the warp accounts for ≤ 1e-4 at 8 Hz, the rest is what is left of the fade's
    transient; 2e-3 is ~4× that and still fails a one-step input lag (ωh = 1.3e-2)."""
    v = paper_vehicle("none").like_for_like()
    lin = models.build_linear(v)
    f = 8.0
    prof = HarmonicProfile(Z, V / f)
    sim = simulate(v, prof, speed_kmh=KMH, duration_s=10.0, fade=1.0, initial="rest")
    H = track_frf(lin, [f], ["body-centre", "bogie1"], speed_kmh=KMH, acceleration=True).response[0]
    for i, p in enumerate(("body-centre", "bogie1")):
        Y = _harmonic_amplitude(sim.t, sim.acceleration[p], f, 2) / Z
        assert abs(Y / H[i] - 1) < 2e-3, (p, abs(Y / H[i] - 1))


def test_step_error_is_the_integrators_frequency_warp(abb):
    """At 50 Hz (near body bending 3 and bar pitch) the response differs from the FRF by
    0.5 % at h = 0.25 ms; that is the generalized-α/trapezoidal frequency warp: the Exudyn
    response equals the FRF at ω̃ = (2/h)tan(ωh/2) to 0.05 % (measured 0.01 %; the rest is
    the ρ∞ = 0.9 numerical damping, O((ωh)³))."""
    from carriage.frf import track_phases, wheelset_response
    from models.timedomain import warped_frequency

    v, lin = abb
    f = 50.0
    w = 2 * np.pi * f
    wt = float(warped_frequency(w))
    sim = simulate(v, HarmonicProfile(Z, V / f), speed_kmh=KMH, duration_s=10.0 / f, initial="steady-state")
    pts = ["body-centre", "bogie1", "bar-centre"]
    rows, _ = lin.output_rows(pts)
    phases = track_phases(lin, np.array([w]), KMH)[0]  # the inputs are sampled exactly
    H_warped = wheelset_response(lin, np.array([wt]), rows)[0] @ phases
    H_exact = wheelset_response(lin, np.array([w]), rows)[0] @ phases
    for i, p in enumerate(pts):
        Y = _harmonic_amplitude(sim.t, sim.displacement[p], f, 4) / Z
        A = _harmonic_amplitude(sim.t, sim.acceleration[p], f, 4) / Z
        assert abs(Y / H_warped[i] - 1) < 5e-4, p
        assert abs(A / (-(wt**2) * H_warped[i]) - 1) < 5e-4, p
        assert abs(Y / H_exact[i] - 1) > 2e-3  # the warp is what separates them


ALLOCATION_WARNING = "memory allocations"


def test_no_memory_allocation_warning(capfd):
    """Exudyn counts memory allocations in the time loop and warns ("… detected large amount
    (N) of memory allocations, which seem to occur in every time step …") once they exceed a
    threshold (~1e5); the earlier K = ∞ coordinate-vector constraint made 4 a step, so 32768
    steps (4 s at 2⁻¹³ s) warn with integration="reference" — the check below is shown to see
    the warning there — and must not with the default (fast) integration."""
    v = paper_vehicle("abb").like_for_like()  # K = ∞: the fastening joint is in the model
    prof = HarmonicProfile(Z, V / 8.0)
    simulate(v, prof, speed_kmh=KMH, duration_s=4.0, step_s=2.0**-13, integration="reference")
    out, err = capfd.readouterr()
    assert ALLOCATION_WARNING in out + err  # the check sees the warning when it is printed
    simulate(v, prof, speed_kmh=KMH, duration_s=4.0, step_s=2.0**-13)
    out, err = capfd.readouterr()
    assert ALLOCATION_WARNING not in out + err, (out + err)[-500:]


@pytest.mark.parametrize("wheelsets", ["constraint", "force"])
def test_symbolic_inputs_impose_the_same_samples(wheelsets):
    """inputs="symbolic" (Exudyn symbolic offsets or loads, no Python in the step loop) against
    the pre-step function: the wheelsets follow the same samples to round-off, and the
    histories agree to round-off of the solver (the same equations, the same steps); a one-step
    lag (the tree's thresholds a step late) would differ by the profile's change over a step,
    ~3 % here."""
    v = paper_vehicle("spring").like_for_like()
    prof = HarmonicProfile(Z, V / 8.0)
    kw = dict(speed_kmh=KMH, duration_s=0.5, step_s=2.0**-11, wheelsets=wheelsets)
    a = simulate(v, prof, **kw)
    b = simulate(v, prof, inputs="symbolic", **kw)
    assert (b.info["inputs"], b.info["wheelsets"]) == ("symbolic", wheelsets)
    np.testing.assert_allclose(b.wheelset_displacement, b.inputs, rtol=0, atol=1e-15)
    np.testing.assert_allclose(a.wheelset_displacement, b.wheelset_displacement, rtol=0, atol=1e-15)
    for p in a.acceleration:
        scale = np.max(np.abs(a.acceleration[p]))
        assert np.max(np.abs(a.acceleration[p] - b.acceleration[p])) < 1e-9 * scale, p
    with pytest.raises(ValueError, match="inputs = 'python' must be one of"):
        simulate(v, prof, speed_kmh=KMH, duration_s=0.5, inputs="python")
    with pytest.raises(ValueError, match="wheelsets = 'rails' must be one of"):
        simulate(v, prof, speed_kmh=KMH, duration_s=0.5, wheelsets="rails")


def test_fast_newton_refreshes_its_jacobian_when_a_step_needs_two_iterations():
    """The fast integration reuses one Jacobian (modified Newton), which is the exact one only
    at the state where it was computed: the ANCF body's axial stiffness EA = 1e13 N acts along
    the current axis, so its tangent turns with the body's pitch and bending slopes (~1e-4 rad
    on this track), and a step's first update leaves ~30 N (1.4e-3 of the initial residual)
    instead of the 0.15 N round-off floor once the body has turned. Exudyn's solver takes a new
    Jacobian for a step's second iteration (newton.maxModifiedNewtonIterations = 0). Random
    track, 250 km/h, 2 s from rest at 2⁻¹⁰ s (2048 steps): measured 2060 iterations with 13
    Jacobians; without the refresh (Exudyn's default 8) 2700 with 1 (1.32 a step). The history
    stays that of the reference integration (full Newton, 1 N; full-order ANCF integration;
    torsional springs on the sections' angles where the fast one has springs on the nodes'
    rotation coordinates) within the Newton tolerances' share: measured r.m.s. differences
    3.1e-5 / 3.4e-5 / 2.4e-5 / 3.7e-5 (body centre, bogies, bar centre); 1.5e-4 is 4× the
    largest (a Newton stopped at 100 N leaves 2.9e-4 at a bogie)."""
    from carriage.track import random_track, track_spectrum
    from models.timedomain import simulate

    v = paper_vehicle("abb").like_for_like()
    track = random_track(250 / 3.6 * 10.0, speed_kmh=250.0, seed=0, track=track_spectrum("ore-b176-low"))
    kw = dict(speed_kmh=250.0, duration_s=2.0, step_s=2.0**-10, fade=1.0)
    fast = simulate(v, track, **kw)
    assert fast.info["newton_iterations"] / fast.t[1:].size < 1.05, fast.info
    assert fast.info["jacobians"] > 1
    ref = simulate(v, track, integration="reference", **kw)
    for p, a in ref.acceleration.items():
        err = np.sqrt(np.mean((fast.acceleration[p] - a) ** 2) / np.mean(a**2))
        assert err < 1.5e-4, (p, err)


@pytest.fixture(scope="module")
def random_runs():
    """The ABB vehicle on a random track, 250 km/h, 2 s from rest at 2⁻¹⁰ s: the fast
    integration with the wheelsets as forces (default) and as constraints."""
    from carriage.track import random_track, track_spectrum

    v = paper_vehicle("abb").like_for_like()
    track = random_track(250 / 3.6 * 10.0, speed_kmh=250.0, seed=0, track=track_spectrum("ore-b176-low"))
    kw = dict(speed_kmh=250.0, duration_s=2.0, step_s=2.0**-10, fade=1.0)
    return simulate(v, track, **kw), simulate(v, track, wheelsets="constraint", **kw)


def test_prescribed_velocity_is_exudyns_wheelset_velocity(random_runs):
    """The velocity Exudyn's generalized-α gives the constrained wheelsets (node sensors) is the
    Newmark recursion of the prescribed samples, typed here from the method's update formulas
    with Chung–Hulbert's β, γ for ρ∞ = 0.9 and ā₀ = 0. Measured: 1.8e-14 m/s of 0.15 m/s (the
    recursion's round-off), and the filter form of prescribed_velocity equals the typed loop to
    1e-15: 1e-12 m/s tells any other derivative of the samples apart."""
    from models.timedomain import SPECTRAL_RADIUS, _newmark, prescribed_velocity

    _, con = random_runs
    z, h = con.inputs, con.t[1] - con.t[0]
    rho = SPECTRAL_RADIUS
    am, af = (2 * rho - 1) / (rho + 1), rho / (rho + 1)
    gamma = 0.5 + af - am
    beta = 0.25 * (gamma + 0.5) ** 2
    v = np.empty_like(z)
    v[0] = con.wheelset_velocity[0]
    abar = np.zeros(z.shape[1])
    for n in range(z.shape[0] - 1):
        a1 = (z[n + 1] - z[n] - h * v[n] - h * h * (0.5 - beta) * abar) / (h * h * beta)
        v[n + 1] = v[n] + h * (1 - gamma) * abar + h * gamma * a1
        abar = a1
    assert np.max(np.abs(con.wheelset_velocity)) > 0.1
    np.testing.assert_allclose(con.info["newmark_beta_gamma"], (beta, gamma), rtol=1e-15)  # Exudyn's own
    np.testing.assert_allclose(_newmark(), (beta, gamma), rtol=1e-15)
    np.testing.assert_allclose(con.wheelset_velocity, v, rtol=0, atol=1e-12)
    np.testing.assert_allclose(prescribed_velocity(z, v[0], h), v, rtol=0, atol=1e-13)


def test_force_inputs_are_the_constrained_run(random_runs):
    """The wheelsets as forces (k z + c ż at the bogie points, primary springs to the rest
    position) against the same integration with the wheelsets constrained: the same equations
    for every other coordinate, so the same history up to where each run's Newton stops (≤ 30 N,
    typically ~1 N after one iteration). Measured: displacements 1.1e-10, accelerations 3.7e-6
    of their largest value (bogie 1), the same iterations. A one-step lag of the loads differs
    by 7e-3 (displacements) and 2.6e-2 (accelerations); the trapezoidal ż (ρ∞ = 1) instead of
    the method's own by 8e-9 in displacement (1e-9 fails it; the velocity check by far)."""
    force, con = random_runs
    assert (force.info["wheelsets"], con.info["wheelsets"]) == ("force", "constraint")
    assert force.info["newton_iterations"] == con.info["newton_iterations"]
    np.testing.assert_allclose(force.wheelset_velocity, con.wheelset_velocity, rtol=0, atol=1e-12)
    for p in con.acceleration:
        for a, b, tol in ((force.displacement[p], con.displacement[p], 1e-9),
                          (force.acceleration[p], con.acceleration[p], 5e-5)):
            err = np.max(np.abs(a - b)) / np.max(np.abs(b))
            assert err < tol, (p, err)


def test_force_systems_are_not_linearised_and_bad_wheelsets_refused():
    from models.builder import build_system
    from models.linearise import linearise

    v = paper_vehicle("none")
    fs = build_system(v, 12, wheelsets="force")
    assert fs.wheelset_q.shape == (0, 2) and len(fs.wheelset_loads) == 4
    with pytest.raises(ValueError, match="wheelsets='constraint'"):
        linearise(fs)
    with pytest.raises(ValueError, match="wheelsets = 'rails' must be one of"):
        build_system(v, 12, wheelsets="rails")
