"""What the numerics can resolve and how much work a call may ask for: one place, checked
before any model is built or any array allocated (ValueError naming the parameter, the value
and the allowed range).

Fastening stiffness (:func:`check_fastening`, called by ``reduced.build``/``reduced.assemble``
and by the full model's builder, i.e. ``models.build_linear`` and ``models.simulate``).

A very stiff fastening spring does not make a model stiffer in the modes the harness reports —
they tend to the rigid (K = ∞, kz → ∞) limit — but it adds a mode of its own whose eigenvalue
λ_f = k_f / m_f (spring over the mass it moves) can be many orders above theirs. The symmetric
eigen-solution (LAPACK, scipy.linalg.eigh) is backward stable: each computed eigenvalue is
exact for a matrix perturbed by ~ε‖M^{-1/2} K M^{-1/2}‖ = ε λ_max, ε = 2.2e-16, so the
lowest mode of interest ω₀² gets a relative frequency error

    δf/f ≈ ½ C ε λ_max / ω₀²,

and the FRF and ride values built from those modes inherit it. Measured on the full model
(body bounce and pitch against the trend of smaller K, kz; 8, 32 and 64 bar elements): the
error is round-off noise of either sign, C = 0.4 … 11; C = 16 is used. Measured before this
check: K = 1e12 gave body pitch 4.04 Hz instead of 1.52 Hz, kz = 1e17 moved body bounce by 13 %.

- ω₀²: the lower of the body's rigid bounce 2k_s/mc and pitch 2k_s ac²/Jc, with k_s the
  secondary 2kzc in series with the primary 4kzb of one bogie (1.19 and 1.48 Hz for the
  paper's vehicle; the models give 1.14 and 1.52 Hz).
- λ_f = 2(kx + kz) t + 2kθ r with t = dᵀM⁻¹d and r = d'ᵀM⁻¹d' the inverse apparent mass and
  rotary inertia of the fastening's two ends (d, d': its relative displacement and rotation
  rows; the Rayleigh bound of a rank-one spring). The reduced model passes them exactly from
  its bases (:func:`basis_inverse_mass`); the full model passes the estimate of its meshes
  (:func:`mesh_inverse_mass`): at each end one element of mass m_e and length s, t = 1/m_e,
  r = 12/(m_e s²) — the rotational term dominates on fine meshes (it grows as N³: the measured
  error at kz = 1e14 N/m was 3e-6 with 8 bar elements and 5e-5 with 32). Without them, the
  finest meshes accepted (MAX_BODY_ELEMENTS, MAX_BAR_ELEMENTS) are assumed.
  The longitudinal and the vertical terms are bounded separately, so together they reach 2e-5.
- a basis that is itself stiffer: a reduced model with many bending modes has a largest
  eigenvalue λ_own of its own (bar bending mode 160: ~4e12 rad²/s²); a fastening below it
  changes nothing, so the reduced model bounds λ_f by max(λ_allowed, λ_own) (without it 160
  modes could not take the paper's kz = 1e10 N/m).
- tolerance: δf/f ≤ ROUND_OFF_TOLERANCE = 1e-5 (0.001 %), fifty times below the mesh gate
  (0.05 %), a hundred times below the 0.1 % to the rigid limit that the usable range reaches.

For the paper's vehicle on the finest meshes accepted this gives K ≤ 4.0e3 and kz ≤ 1.2e11 N/m
(rounded down to two figures; on the default mesh K ≤ 3.4e4, kz ≤ 2.2e13 N/m; the one-mode
reduced model K ≤ 4.0e4). Measured just above the finest-mesh limits, at K = 5e3 and kz = 1.5e11 N/m
(full model, 8/32/64 bar elements): body bounce and pitch
within 2e-6 of K = ∞ and of the rigid fastening (extrapolated from kz = 1e9, 1e10 N/m); body
bending within 2.2e-5 of K = ∞ (ke = k K/(2 + K); the one-mode reduced model 1.3e-4) and 4e-6
of the rigid fastening (150 times the paper's 1 GN/m). K = inf is the exact rigid limit (a
constraint in the full model).
"""

from __future__ import annotations

import math

import numpy as np

ROUND_OFF = 2.0**-52
"""Unit round-off of double precision."""
ROUND_OFF_TOLERANCE = 1e-5
"""Allowed relative frequency error from round-off (see the module docstring)."""
ROUND_OFF_FACTOR = 16.0
"""C of δf/f ≈ ½ C ε λ_max/ω₀² (measured 0.4 … 11)."""

MAX_BODY_ELEMENTS = 300
"""Full model: body elements. ~4 coordinates per node: 300 + 64 elements make ~1500
coordinates, whose damped modes (a dense eigen-solution of the 3000-state matrix, 0.3 GB) take
about a minute on one core; the converged default is 24, the mesh study's finest 96."""
MAX_BAR_ELEMENTS = 64
"""Full model: bar elements (default 8, mesh study's finest 32); the fastening limits above are
computed for this finest mesh."""
MAX_MODES = 200
"""Reduced model: bending modes (or FE modes) per beam. 200 + 200 make a 408-coordinate model
whose damped modes (dense eigen-solution of 816 states) take a few seconds; 400 + 400 took 36 s
of CPU. The truncation study uses at most 160."""
MAX_FREQUENCY_HZ = 1e5
"""Highest frequency of an FRF or ride band [Hz]: three decades above the 100 Hz band of the
harness and above every mode of the models (the full model's stiff axial modes are at 1–2 kHz);
ω⁴ |H|² stays far from overflow."""
MAX_FREQUENCIES = 1_000_000
"""Points of one FRF grid: (points × outputs) complex values, 16 MB a point column, and one
solve or modal sum per point (~10 s at a million)."""
MAX_SPEED_KMH = 1000.0
"""Highest vehicle speed [km/h]: above every railway (the record is 603 km/h, maglev)."""
MAX_SPEEDS = 10_000
"""Speeds of one ride sweep (each costs one pass over the frequency grid, up to 2e6 points)."""
MAX_TIME_STEPS = 2_000_000
"""Steps of one time-domain run: the histories (four inputs, eight sensors, times) take
~0.5 GB, and Exudyn runs ~7600 steps/s on this model (measured, one core): ~4.5 min."""


def _bounce_pitch_omega2(vehicle) -> float:
    """ω₀² [rad²/s²]: the lower of the rigid body's bounce and pitch on its suspensions."""
    c = vehicle.carriage
    ks = 1.0 / (1.0 / (2 * c.kzc) + 1.0 / (4 * c.kzb))  # one bogie: secondary in series with primary
    return min(2 * ks / c.mc, 2 * ks * c.ac**2 / vehicle.Jc)


def mesh_inverse_mass(vehicle, body_elements=None, bar_elements=None) -> tuple[float, float]:
    """(t [1/kg], r [1/(kg m²)]) of the full model's fastening: one element of each beam at each
    end (module docstring); None: the finest mesh accepted."""
    c, b = vehicle.carriage, vehicle.bars
    out = [0.0, 0.0]
    for n, length, rho in ((body_elements or MAX_BODY_ELEMENTS, c.lc, c.rho_c),
                           (bar_elements or MAX_BAR_ELEMENTS, b.l, 2 * b.rho)):
        s = length / n
        m_e = rho * s
        out[0] += 1.0 / m_e
        out[1] += 12.0 / (m_e * s**2)
    return out[0], out[1]


def basis_inverse_mass(vehicle, body, bars) -> tuple[float, float]:
    """(t, r) of the reduced model's fastening, exactly, from the bases (:class:`reduced.basis.Basis`):
    the larger over the two fastenings of dᵀM⁻¹d for the displacement and rotation rows."""
    b = vehicle.bars
    Mb, Mr = np.asarray(body.mass_matrix(), dtype=float), np.asarray(bars.mass_matrix(), dtype=float)
    t = r = 0.0
    for xs, xb in ((b.l1, b.l), (b.l2, 0.0)):
        t_ = sum(float(d @ np.linalg.solve(M, d)) for d, M in ((body.shape([xs])[0], Mb), (bars.shape([xb])[0], Mr)))
        r_ = sum(float(d @ np.linalg.solve(M, d)) for d, M in ((body.slope([xs])[0], Mb), (bars.slope([xb])[0], Mr)))
        t, r = max(t, t_), max(r, r_)
    return t, r


def basis_eigenvalue(*bases) -> float:
    """λ_own [rad²/s²]: the largest eigenvalue of the bases' own (K, M) (module docstring)."""
    lam = 0.0
    for b in bases:
        K, M = np.asarray(b.stiffness_matrix(), dtype=float), np.asarray(b.mass_matrix(), dtype=float)
        if K.size and np.any(K):
            lam = max(lam, float(np.max(np.linalg.eigvals(np.linalg.solve(M, K)).real)))
    return lam


def fastening_limits(vehicle, inverse_mass=None, own_eigenvalue: float = 0.0) -> dict[str, float]:
    """{"kz": largest kz [N/m], "K": largest finite K = kx/k} that the models resolve (module
    docstring), rounded down to two figures. inverse_mass: (t, r) of the discretisation, None: the
    finest meshes accepted; own_eigenvalue: λ_own of a basis [rad²/s²]."""
    t, r = mesh_inverse_mass(vehicle) if inverse_mass is None else inverse_mass
    lam_max = 2 * ROUND_OFF_TOLERANCE * _bounce_pitch_omega2(vehicle) / (ROUND_OFF_FACTOR * ROUND_OFF)
    lam_max = max(lam_max, own_eigenvalue)
    per_kz = 2.0 * t + 2.0 * vehicle.b**2 / 3.0 * r  # λ_f per unit kz: 2kz t + 2kθ r, kθ = kz b²/3
    return {"kz": _sig(lam_max / per_kz), "K": _sig(lam_max / (2.0 * vehicle.bars.k * t))}


def _sig(x: float) -> float:
    """x rounded down to two significant figures (a bound stated as printed is accepted)."""
    e = math.floor(math.log10(x)) - 1
    return math.floor(x / 10**e) * 10**e


def check_fastening(vehicle, inverse_mass=None, own_eigenvalue: float = 0.0) -> None:
    """ValueError unless the new ABB model's fastening kz and K are within what the models resolve
    (:func:`fastening_limits`, arguments as there); other variants have no fastening."""
    if not vehicle.variant.has_bar_dofs:
        return
    lim = fastening_limits(vehicle, inverse_mass, own_eigenvalue)
    kz_max, K_max = lim["kz"], lim["K"]
    f = vehicle.fastening
    if f.kz > kz_max:
        raise ValueError(
            f"fastening vertical stiffness kz = {f.kz!r} N/m is beyond what the models resolve: kz must be "
            f"in (0, {kz_max:.2g}] N/m (at {kz_max:.2g} N/m the fastening is vertically rigid to 0.01 %; "
            "larger values only add round-off, see carriage/limits.py)")
    if math.isfinite(f.K) and f.K > K_max:
        raise ValueError(
            f"fastening stiffness ratio K = kx/k = {f.K!r} is beyond what the models resolve: K must be in "
            f"(0, {K_max:.2g}] or inf; use K = inf for a longitudinally rigid fastening (the exact limit; "
            f"K = {K_max:.2g} is within 0.02 % of it)")
