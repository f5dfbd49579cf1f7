"""Modes (labels, damping) and track FRFs of the reduced model, each against an independent route:
perturbation theory, the eigenproblem's residual, a per-frequency solve with the track phases
built from the axle positions, the state-space modal sum, the static limit and an exact
time-domain solution."""

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sla

import reduced
from carriage.frf import as_omega, track_frf, track_phases, wheelset_response
from carriage.modes import damped_modes, undamped_modes
from carriage.parameters import paper_vehicle

V200 = 200 / 3.6  # m/s


def frf(m, f, speed_ms, points, **kw):
    """track_frf's response (nf, p) at a speed given in m/s (the independent routes use m/s)."""
    return track_frf(m, f, points, speed_kmh=3.6 * speed_ms, **kw).response


def row(m, point):
    return m.output_rows([point])[0][0]


def model(variant="abb", nb=1, nr=1, **fastening):
    return reduced.build(paper_vehicle(variant, **fastening), nb, nr)


BOGIE = ["bogie bounce in phase", "bogie bounce anti-phase", "bogie pitch in phase", "bogie pitch anti-phase"]


@pytest.mark.parametrize(
    "variant, expected",
    [
        ("none", ["carriage body bounce", "carriage body pitch", "carriage body bending 1"] + BOGIE),
        ("spring", ["carriage body bounce", "carriage body pitch", "carriage body bending 1"] + BOGIE),
        ("abb", ["carriage body bounce", "carriage body pitch", "carriage body bending 1"] + BOGIE
         + ["bars bounce", "bars pitch", "bars bending 1"]),
    ],
)
def test_labels_of_the_paper_vehicle(variant, expected):
    for modes in (undamped_modes(model(variant)), damped_modes(model(variant))):
        assert sorted(modes.labels) == sorted(expected)
        np.testing.assert_allclose(modes.energy.sum(axis=1), 1.0, rtol=1e-12)
        assert np.all(np.diff(modes.frequency_hz) >= 0)


def test_labels_with_more_modes_name_each_bending_mode():
    labels = undamped_modes(model("none", nb=4)).labels
    for k in range(1, 5):
        assert labels.count(f"carriage body bending {k}") == 1
    labels = undamped_modes(model("abb", kz=1e7, nb=2, nr=3)).labels
    for k in range(1, 4):
        assert labels.count(f"bars bending {k}") == 1, labels


def test_bogie_phase_labels_follow_the_shapes():
    m = model("none")
    modes = undamped_modes(m)
    for k, lab in enumerate(modes.labels):
        if lab.startswith("bogie"):
            kind = 0 if "bounce" in lab else 1
            b1, b2 = m.bogie_rows[:, kind] @ modes.shapes[:, k]
            assert (b1 * b2 > 0) == ("in phase" in lab), lab
            # a bogie mode moves the bogies more than the body (kinetic-energy share)
            assert modes.energy[k, [1, 2]].sum() > 0.5


@pytest.mark.parametrize("variant", ["none", "abb"])
def test_damped_modes_without_damping_are_the_undamped_ones(variant):
    m = model(variant)
    und = undamped_modes(m)
    dmp = damped_modes(replace(m, C=np.zeros_like(m.C)))
    np.testing.assert_allclose(dmp.frequency_hz, und.frequency_hz, rtol=1e-9)
    np.testing.assert_allclose(dmp.damping_ratio, 0.0, atol=1e-9)
    assert dmp.labels == und.labels


@pytest.mark.parametrize("variant", ["none", "abb"])
def test_light_damping_ratios_match_first_order_perturbation(variant):
    m = model(variant)
    eps = 1e-6  # scales C: first-order theory is then exact to O(eps) relative
    light = replace(m, C=eps * m.C)
    dmp = damped_modes(light)
    w2, phi = sla.eigh(m.K, m.M)
    w = np.sqrt(w2)
    zeta = np.einsum("ik,ij,jk->k", phi, light.C, phi) / (2 * w * np.einsum("ik,ij,jk->k", phi, m.M, phi))
    np.testing.assert_allclose(dmp.frequency_hz, w / (2 * np.pi), rtol=1e-9)
    np.testing.assert_allclose(dmp.damping_ratio, zeta, rtol=1e-3, atol=1e-12)


@pytest.mark.parametrize("variant", ["none", "spring", "abb"])
def test_damped_modes_solve_the_quadratic_eigenproblem(variant):
    m = model(variant, nb=2)
    modes = damped_modes(m)
    w = 2 * np.pi * modes.frequency_hz
    z = modes.damping_ratio
    assert np.all((z > 0) & (z < 1))
    lam = w * (-z + 1j * np.sqrt(1 - z**2))
    for k in range(len(modes)):
        phi = modes.shapes[:, k]
        res = (lam[k] ** 2 * m.M + lam[k] * m.C + m.K) @ phi
        scale = (abs(lam[k]) ** 2 * np.abs(m.M).max() + np.abs(m.K).max()) * np.abs(phi).max()
        assert np.abs(res).max() < 1e-9 * scale, modes.labels[k]


def _axle_xc(m):
    g = m.geometry
    ab = paper_vehicle().carriage.ab
    return np.array([g["lc1"] + ab, g["lc1"] - ab, g["lc2"] + ab, g["lc2"] - ab])


def _per_frequency(m, f_hz, speed, row):
    """Per-frequency solve; the track phases from the axles' positions along the body."""
    out = []
    xi = _axle_xc(m) - 0.5 * m.geometry["lc"]  # track coordinate of each axle at t = 0
    for f in f_hz:
        w = 2 * np.pi * f
        zbar = np.exp(1j * w * xi / speed)  # z(ξ) = cos(2π ξ/Λ), ω = 2πV/Λ
        q = np.linalg.solve(-(w**2) * m.M + 1j * w * m.C + m.K, (1j * w * m.P + m.R) @ zbar)
        out.append(row @ q)
    return np.array(out)


@pytest.mark.parametrize("variant", ["none", "spring", "abb"])
def test_batched_track_frf_equals_a_per_frequency_solve(variant):
    m = model(variant, nb=2)
    f = np.linspace(0.5, 100, 61)
    points = ["body-centre", "bogie1", "bogie2", 5.0] + (["bar-centre"] if m.has_bars else [])
    H = frf(m, f, V200, points)
    for j, p in enumerate(points):
        ref = _per_frequency(m, f, V200, row(m, p))
        np.testing.assert_allclose(H[:, j], ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("variant", ["none", "spring", "abb"])
def test_modal_and_direct_frf_agree(variant):
    m = model(variant, nb=3, nr=2)
    f = np.linspace(0.0, 100, 801)
    points = ["body-centre", "bogie1"] + (["bar-centre"] if m.has_bars else [])
    Hd = frf(m, f, V200, points, method="direct")
    Hm = frf(m, f, V200, points, method="modal")
    # the modal route sums 2n poles: agreement to round-off of the eigenvector condition
    assert np.abs(Hd - Hm).max() < 1e-9 * np.abs(Hd).max()


@pytest.mark.parametrize("variant", ["none", "spring", "abb"])
def test_static_limit_of_the_frf_is_one(variant):
    m = model(variant, nb=2)
    points = ["body-centre", "bogie1", "bogie2", 0.0, 26.4] + (["bar-centre"] if m.has_bars else [])
    H = frf(m, [0.0], V200, points)
    np.testing.assert_allclose(H, 1.0, rtol=0, atol=1e-9)  # the whole vehicle lifted rigidly
    assert np.all(frf(m, [0.0], V200, points, acceleration=True) == 0)


def test_acceleration_is_minus_omega_squared_times_displacement():
    m = model()
    f = np.linspace(0.5, 100, 50)
    d = frf(m, f, V200, ["body-centre", "bar-centre"])
    a = frf(m, f, V200, ["body-centre", "bar-centre"], acceleration=True)
    np.testing.assert_allclose(a, -((2 * np.pi * f[:, None]) ** 2) * d, rtol=1e-14)


def test_named_points_are_their_positions():
    m = model()
    g = m.geometry
    for name, xc in (("body-centre", g["lc"] / 2), ("bogie1", g["lc1"]), ("bogie2", g["lc2"])):
        np.testing.assert_array_equal(row(m, name), row(m, xc))
        np.testing.assert_array_equal(row(m, name), row(m, ("body", xc)))
    np.testing.assert_array_equal(row(m, "bar-centre"), row(m, ("bars", g["l"] / 2)))
    rows, labels = m.output_rows(["bogie1", 3.0, ("bars", 1.0)])
    assert labels == ("bogie1", "body x=3 m", "bars x=1 m") and rows.shape == (3, m.n)
    with pytest.raises(ValueError, match="bar-centre"):
        model("none").output_rows("bar-centre")
    with pytest.raises(ValueError, match=r"xc = 30.0 m must be in \[0, 26.4\]"):
        m.output_rows(30.0)
    with pytest.raises(ValueError, match=r"point = 'roof' must be one of"):
        m.output_rows(["body-centre", "roof"])


def test_speed_sweep_as_phases_equals_one_call_per_speed():
    m = model()
    f = np.linspace(0.5, 100, 40)
    speeds = np.array([10.0, 33.0, V200])
    w = as_omega(f)
    Hw = wheelset_response(m, w, row(m, "body-centre")[None, :])[:, 0, :]
    sweep = np.einsum("fj,vfj->vf", Hw, track_phases(m, w, 3.6 * speeds))
    for i, v in enumerate(speeds):
        np.testing.assert_allclose(sweep[i], frf(m, f, v, ["body-centre"])[:, 0], rtol=1e-13)


def test_bad_frequency_and_speed():
    m = model()
    with pytest.raises(ValueError, match=r"frequencies freq_hz\[0\] = -1.0 Hz"):
        track_frf(m, [-1.0], speed_kmh=200.0)
    with pytest.raises(ValueError, match=r"speed_kmh = 0.0 km/h must be a finite number in \(0, ∞\)"):
        track_frf(m, [1.0], speed_kmh=0.0)
    with pytest.raises(ValueError, match="method"):
        wheelset_response(m, [1.0], method="spectral")
    with pytest.raises(ValueError, match=r"speed_kmh = .* must be a single number > 0"):
        track_frf(m, [1.0], speed_kmh=np.array([10.0, 200.0]))  # not numpy's truth-value error
    with pytest.raises(ValueError, match="speed_kmh = 'fast'"):
        track_frf(m, [1.0], speed_kmh="fast")
    with pytest.raises(TypeError):  # the unit is in the keyword: a bare speed is refused
        track_frf(m, [1.0], "body-centre", 200.0)
    for bad in (row(m, "body-centre"), np.ones((1, m.n + 1)), np.ones((0, m.n))):
        with pytest.raises(ValueError, match=rf"rows of shape .* must be \(p, n\) = \(p >= 1, {m.n}\)"):
            wheelset_response(m, [1.0], bad)


@pytest.mark.parametrize("f_hz", [1.3, 8.0])
def test_frf_equals_the_steady_state_of_an_exact_time_solution(f_hz):
    # Without ABBs every mode is damped (slowest decay ζω = 0.66 1/s), so after T = 40 s the
    # free transient is below 1e-11. The moving track z(Vt + ξj) = cos(ω t + ω ξj/V) is
    # generated by an oscillator appended to the state; x(T) = expm(A T) x(0) is exact.
    m = model("none", nb=2)
    n, w = m.n, 2 * np.pi * f_hz
    phase = w * (_axle_xc(m) - 0.5 * m.geometry["lc"]) / V200
    Zc = np.column_stack([np.cos(phase), -np.sin(phase)])  # z_j = Zc_j · [cos ωt, sin ωt]
    S = np.array([[0.0, -w], [w, 0.0]])  # d/dt [cos ωt, sin ωt]
    Minv = np.linalg.inv(m.M)
    A = np.zeros((2 * n + 2, 2 * n + 2))
    A[:n, n : 2 * n] = np.eye(n)
    A[n : 2 * n, :n] = -Minv @ m.K
    A[n : 2 * n, n : 2 * n] = -Minv @ m.C
    A[n : 2 * n, 2 * n :] = Minv @ (m.R @ Zc + m.P @ Zc @ S)
    A[2 * n :, 2 * n :] = S
    x0 = np.zeros(2 * n + 2)
    x0[2 * n] = 1.0  # cos 0 = 1, sin 0 = 0; vehicle at rest
    T = 40.0
    x = sla.expm(A * T) @ x0
    points = ["body-centre", "bogie1", "bogie2"]
    rows = np.array([row(m, p) for p in points])
    y, ydot = rows @ x[:n], rows @ x[n : 2 * n]
    # y = Re(H e^{iωT}), ẏ = Re(iωH e^{iωT}) → H
    H_time = (y - 1j * ydot / w) * np.exp(-1j * w * T)
    H = frf(m, [f_hz], V200, points)[0]
    np.testing.assert_allclose(H_time, H, rtol=1e-9, atol=1e-11)


@pytest.mark.parametrize("variant", ["none", "abb"])
def test_undamped_frf_is_the_undamped_equation_solved_by_hand(variant):
    """LinearModel.undamped(): (K − ω²M) q̄ = R z̄ — without the primary dampers' velocity
    input P ż (keeping P would overstate |H| by |kzb + iωczb|/kzb, ×2.4 at 30 Hz)."""
    m = model(variant)
    f = np.array([1.0, 7.3, 30.0, 90.0])
    V = 200 / 3.6
    H = frf(m.undamped(), f, V, ["body-centre"])[:, 0]
    r = row(m, "body-centre")
    for k, fk in enumerate(f):
        w = 2 * np.pi * fk
        zbar = np.exp(1j * w * m.axle_offsets / V)
        q = np.linalg.solve(m.K - w**2 * m.M, m.R @ zbar)
        assert abs(r @ q - H[k]) <= 1e-10 * abs(r @ q)
