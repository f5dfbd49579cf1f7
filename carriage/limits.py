"""What the numerics can resolve and how much work a call may ask for: one place, checked
before any model is built or any array allocated (ValueError naming the parameter, the value
and the allowed range).

Every vehicle key (:func:`check_vehicle`, called by Vehicle() itself, so by every vehicle file,
``with_…`` method and sweep point, and again by ``reduced.assemble`` and the full model's
builder): the reported modes must be resolved to ROUND_OFF_TOLERANCE given the largest
eigenvalue and damping rate the full model carries on its default mesh, δ = ½ C_e ε Λ/ω₀² +
C_d ε max Γᵢ√Λᵢ/ω₀² from closed-form bounds (:func:`spectrum`, :func:`resolution`); a key's
range is where that holds with the others at their values (:func:`numeric_range`). The
criterion, its assumptions and the measured constants: docs/model.md §3.13.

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
from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np

ROUND_OFF = 2.0**-52
"""Unit round-off of double precision."""
ROUND_OFF_TOLERANCE = 1e-5
"""Allowed relative frequency error from round-off (see the module docstring)."""
ROUND_OFF_FACTOR = 16.0
"""C of δf/f ≈ ½ C ε λ_max/ω₀² (measured 0.4 … 11)."""

MAX_BODY_ELEMENTS = 100
"""Full model: body elements, the finest mesh whose damped modes, FRF and ride values stay within
ROUND_OFF_TOLERANCE (docs/model.md §3.13); the converged default is 24, the mesh study's finest 96."""
MAX_TIMOSHENKO_BODY_ELEMENTS = 600
"""Full model with a shear-deformable body: its Timoshenko (linear) elements. Round-off allows more
(damped modes below 30 Hz against the same matrices' damped modes in the undamped modal basis,
paper's vehicle with s = 5e-3, ρI = ρ·1.2², none / new ABB: 144 elements 5.8e-7 / 2.7e-7, 288
1.5e-7 / 3.7e-7, 576 1.3e-6 / 7.5e-7, 800 2.2e-6 / 3.3e-6 — all within ROUND_OFF_TOLERANCE); the
limit is work: the dense damped eigen-solution takes ~15 s at 576 elements (the mesh study's
finest, 4 × the default 144) and ~40 s at 800 (benchmarks/bench_timoshenko_mesh.py)."""
MAX_BAR_ELEMENTS = 64
MAX_TIMOSHENKO_BAR_ELEMENTS = 400
"""Full model with shear-deformable bars: their Timoshenko elements (the mesh study's finest is
4 × the default 96; the work of such a model is set by the body's elements, see
MAX_TIMOSHENKO_BODY_ELEMENTS)."""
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
    end (module docstring); None: the finest mesh accepted. A Timoshenko beam's section rotation
    is its own coordinate: its element contributes 1/(ρI s), the inverse of its sections' rotary
    inertia, instead of the Hermite element's 12/(m_e s²)."""
    c, b = vehicle.carriage, vehicle.bars
    timoshenko = c.shear_stiffness is not None and c.rotary_inertia is not None
    timoshenko_bars = b.shear_stiffness is not None and b.rotary_inertia is not None
    finest_body = MAX_TIMOSHENKO_BODY_ELEMENTS if timoshenko else MAX_BODY_ELEMENTS
    finest_bars = MAX_TIMOSHENKO_BAR_ELEMENTS if timoshenko_bars else MAX_BAR_ELEMENTS
    out = [0.0, 0.0]
    for n, length, rho, rho_i in ((body_elements or finest_body, c.lc, c.rho_c, c.rotary_inertia if timoshenko else None),
                                  (bar_elements or finest_bars, b.l, 2 * b.rho,
                                   2 * b.rotary_inertia if timoshenko_bars else None)):
        s = length / n
        m_e = rho * s
        out[0] += 1.0 / m_e
        out[1] += 12.0 / (m_e * s**2) if rho_i is None else 1.0 / (rho_i * s)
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


def fastening_limits(vehicle, inverse_mass=None, own_eigenvalue: float = 0.0, omega2=None) -> dict[str, float]:
    """{"kz": largest kz [N/m], "K": largest finite K = kx/k} that the models resolve (module
    docstring), rounded down to two figures. inverse_mass: (t, r) of the discretisation, None: the
    finest meshes accepted; own_eigenvalue: λ_own of a basis [rad²/s²]; omega2: ω₀² [rad²/s²] if
    known (None: computed)."""
    t, r = mesh_inverse_mass(vehicle) if inverse_mass is None else inverse_mass
    w2 = _bounce_pitch_omega2(vehicle) if omega2 is None else omega2
    lam_max = 2 * ROUND_OFF_TOLERANCE * w2 / (ROUND_OFF_FACTOR * ROUND_OFF)
    lam_max = max(lam_max, own_eigenvalue)
    per_kz = 2.0 * t + 2.0 * vehicle.b**2 / 3.0 * r  # λ_f per unit kz: 2kz t + 2kθ r, kθ = kz b²/3
    return {"kz": _sig(lam_max / per_kz), "K": _sig(lam_max / (2.0 * vehicle.bars.k * t))}


def _sig(x: float) -> float:
    """x rounded down to two significant figures (a bound stated as printed is accepted)."""
    e = math.floor(math.log10(x)) - 1
    return math.floor(x / 10**e) * 10**e


def check_fastening(vehicle, inverse_mass=None, own_eigenvalue: float = 0.0, omega2=None) -> None:
    """NumericRangeError (a ValueError) unless the new ABB model's fastening kz and K are within
    what the models resolve (:func:`fastening_limits`, arguments as there); other variants have
    no fastening."""
    if not vehicle.variant.has_bar_dofs:
        return
    lim = fastening_limits(vehicle, inverse_mass, own_eigenvalue, omega2)
    kz_max, K_max = lim["kz"], lim["K"]
    f = vehicle.fastening
    if f.kz > kz_max:
        why = (f"at {kz_max:.2g} N/m the fastening is vertically rigid to 0.01 %; larger values only add "
               "round-off, see carriage/limits.py")
        raise NumericRangeError(
            f"fastening vertical stiffness kz = {plain(f.kz)} N/m is beyond what the models resolve: kz must be "
            f"in (0, {kz_max:.2g}] N/m ({why})", "kz", reason=why, value=f.kz, range=(0.0, kz_max))
    if math.isfinite(f.K) and f.K > K_max:
        why = (f"use K = inf for a longitudinally rigid fastening (the exact limit; K = {K_max:.2g} is within "
               "0.02 % of it)")
        raise NumericRangeError(
            f"fastening stiffness ratio K = kx/k = {plain(f.K)} is beyond what the models resolve: K must be in "
            f"(0, {K_max:.2g}] or inf; {why}", "K", reason=why, value=f.K, range=(0.0, K_max))


# --- every vehicle key: the numerical range (docs/model.md §3.13) -----------------------------
ELEMENT_BENDING = 8400.0
"""λ_max ρ s⁴/EI of one Hermite-cubic beam element (free, consistent mass): the bound on the
bending eigenvalues of any mesh whose shortest element is s (the element eigenvalue bound)."""
ELEMENT_AXIAL = 90.0 + 2.0 * math.sqrt(1605.0)
"""λ_max ρ s²/EA (= 170.12) of one ANCF cable element's axial motion (cubic Hermite in x)."""
NODE_INVERSE_MASS = 16.0
"""m_e (M_e⁻¹)_ww of a Hermite element at its node: the bound on the inverse mass a point spring
on a mesh node sees (the bound of the element containing the node)."""
NODE_INVERSE_ROTARY = 1200.0
"""m_e s² (M_e⁻¹)_θθ of a Hermite element at its node (a point spring on a section rotation)."""
EIGEN_FACTOR = 0.1
"""C_e of the symmetric eigen-solution's term ½ C_e ε Λ/ω₀² (about twice the largest measured,
docs/model.md §3.13)."""
DAMPED_FACTOR = 5e-4
"""C_d of the state-space eigen-solution's term C_d ε Γ√Λ/ω₀² (about 1.5 times the largest
measured, docs/model.md §3.13)."""
RANGE_MESH = (24, 8)
"""(body, bar) elements of the full model the vehicle's ranges assume: its default mesh
(models.mesh.DEFAULT_BODY_ELEMENTS, DEFAULT_BAR_ELEMENTS; tests keep them equal). Finer meshes
are not covered (docs/model.md §3.13); the fastening is checked on the mesh a model is built on."""
RANGE_MESH_TIMOSHENKO = (144, 96)
"""(body, bar) elements the ranges assume for a body (bars) with shear: the full model's default
Timoshenko meshes (models.mesh.DEFAULT_TIMOSHENKO_BODY_ELEMENTS, DEFAULT_TIMOSHENKO_BAR_ELEMENTS;
tests keep them equal)."""
TIMOSHENKO_BENDING = 12.0
"""λ_max ρI s²/EI of one Timoshenko (linear, consistent-mass) element's section rotations under
bending: the antisymmetric ψ of a free element (measured on Exudyn's element: exact)."""
TIMOSHENKO_SHEAR = 12.0
"""λ_max ρ s²/κGA of its translations under (one-point) shear; with TIMOSHENKO_SHEAR_ROTARY the
rank-one shear term's eigenvalue κGA s bᵀM⁻¹b = 12 κGA/(ρ s²) + κGA/ρI (measured: exact)."""
TIMOSHENKO_SHEAR_ROTARY = 1.0
"""λ ρI/κGA of the shear term's section-rotation part (the thickness-shear cut-off)."""
TIMOSHENKO_AXIAL = 12.0
"""λ_max ρ s²/EA of one linear element's axial motion."""
TIMOSHENKO_DAMPED_WEIGHT = 80.0
"""C_d of a Timoshenko body's shear damping (η κGA on its stiff shear modes, Γ = η·12 κGA/(ρ s²))
over DAMPED_FACTOR: its C_d = 0.04, 1.5 times the largest measured (0.006–0.028: the paper's
vehicle, none and new ABB, s = 1e-7 and 1e-6, ρI = ρ·(0.01 m)² and ρ·(1.2 m)², 144 body
elements; state-space eig against the damped modes in the undamped modal basis)."""
TIMOSHENKO_NODE_INVERSE_MASS = 4.0
"""m_e (M_e⁻¹)_ww of a linear element at its node (consistent mass ρs/6·[[2, 1], [1, 2]])."""
TIMOSHENKO_NODE_INVERSE_ROTARY = 4.0
"""ρI s (M_e⁻¹)_ψψ of a linear element at its node (a point spring on a section rotation)."""
FULL_MODEL_BODY_AXIAL_STIFFNESS = 1.0e13
"""[N] models.builder.BODY_AXIAL_STIFFNESS, the full model's axially rigid body (tests keep them
equal): its axial elements are among the model's stiffest parts."""
_BETA1 = 4.730040744862704  # first root of cos βl cosh βl = 1


class NumericRangeError(ValueError):
    """A value outside the numerical range: ``field`` the parameter it names (a field, "kz", "K" or
    a model option), ``value`` and ``range`` ((lo, hi), None: no value alone helps) in its units,
    ``numbers`` (:func:`vehicle_numbers`) and ``resolution`` (:class:`Resolution`) it was found
    with, ``reason`` why."""

    def __init__(self, message: str, field: str, numbers: dict | None = None, reason: str = "", *,
                 value=None, range=None, resolution=None):
        super().__init__(message)
        self.field, self.numbers, self.reason = field, numbers, reason
        self.value, self.range, self.resolution = value, range, resolution


class Term(NamedTuple):
    """One closed-form estimate: value [rad²/s² for eigenvalues, 1/s for damping rates], what it
    is, the fields it depends on (the first is the one it is named after) and, for a damping
    rate, the largest eigenvalue of the parts it acts on [rad²/s²] and its weight (C_d of its kind
    over DAMPED_FACTOR)."""

    value: float
    name: str
    fields: tuple[str, ...]
    stiffness: float = 0.0
    weight: float = 1.0  # a damping rate's factor over DAMPED_FACTOR (TIMOSHENKO_DAMPED_WEIGHT)


def vehicle_numbers(vehicle) -> dict:
    """The vehicle's numbers as one flat dict of Carriage/Bars/Fastening fields (SI, per spring)
    plus ``variant``, ``table`` (tabulated first modes used) and ``uniform_jc`` (Jc = mc lc²/12)."""
    c, b, f = vehicle.carriage, vehicle.bars, vehicle.fastening

    def num(x):
        return None if x is None else float(x)

    p = {k: num(getattr(c, k)) for k in ("mc", "EcIc", "lc", "lc1", "lc2", "mb", "Jb", "ab", "hc", "hb", "kzc", "czc",
                                         "kxc", "cxc", "kzb", "czb", "mmc", "kmc", "cmc", "zeta",
                                         "shear_stiffness", "rotary_inertia")}
    p.update(Jc=num(c.Jc), uniform_jc=vehicle.jc == "uniform" or c.Jc is None, variant=vehicle.variant.value,
             table=vehicle.modal_values == "table", kz=float(f.kz), K=float(f.K), bars=b is not None)
    if b is not None:
        p.update({f"bar_{k}": num(getattr(b, k)) for k in ("E", "d", "rho", "l1", "l2", "h", "mm", "km", "cm", "zeta",
                                                                  "shear_stiffness", "rotary_inertia")})
    return p


def _segments(p) -> tuple[list[float], list[tuple[str, str]]]:
    """The body's attachment points (sorted and merged as models.mesh.body_breakpoints) and, per
    segment between them, the fields of its two ends."""
    pts = [(0.0, ""), (p["lc2"], "lc2"), (0.5 * p["lc"], "lc"), (p["lc1"], "lc1"), (p["lc"], "lc")]
    if p["bars"]:
        pts += [(p["bar_l2"], "bar_l2"), (p["bar_l1"], "bar_l1")]
    pts.sort(key=lambda t: t[0])
    keep = [pts[0]]
    for x, name in pts[1:]:
        if x - keep[-1][0] > 1e-9 * p["lc"]:
            keep.append((x, name))
    return [t[0] for t in keep], [(keep[i][1], keep[i + 1][1]) for i in range(len(keep) - 1)]


def _shortest_body_element(p, n: int):
    """(s [m], fields): a lower bound of the full model's shortest body element on models.mesh's
    graded mesh of n elements — a segment L between attachment points gets at most ⌊n L/lc⌋ + 1
    of them —, and the fields of the segment's ends where one element spans it."""
    x, ends = _segments(p)
    best = (math.inf, ())
    for (a, b), e in zip(zip(x[:-1], x[1:]), ends):
        L = b - a
        s = L / (math.floor(n * L / p["lc"]) + 1.0)
        if s < best[0]:
            best = (s, tuple(f for f in e if f) if L < p["lc"] / n else ())
    return best


def _eta(c_table, k_table, zeta, p1_squared):
    """Kelvin–Voigt factor η [s] as Vehicle.body_eta/bar_eta: c/k of the table, or 2ζ/p1."""
    return c_table / k_table if c_table is not None else 2.0 * zeta / math.sqrt(p1_squared)


def _value(f) -> float:
    """f() as a float; inf where it overflows, divides by zero or has no real value."""
    try:
        v = float(f())
    except (ArithmeticError, ValueError):
        return math.inf
    return v if v == v else math.inf


def range_mesh(p: dict) -> tuple[int, int]:
    """(body, bar) elements the ranges of the vehicle ``p`` (:func:`vehicle_numbers`) assume: the
    full model's default mesh — :data:`RANGE_MESH`, with the Timoshenko defaults of
    :data:`RANGE_MESH_TIMOSHENKO` for a body (bars) with shear and rotary inertia (shear alone the
    full model refuses; :func:`spectrum` then bounds the Hermite mesh with the shear term)."""
    body = p.get("shear_stiffness") is not None and p.get("rotary_inertia") is not None
    bars = p.get("bar_shear_stiffness") is not None and p.get("bar_rotary_inertia") is not None
    return (RANGE_MESH_TIMOSHENKO[0] if body else RANGE_MESH[0], RANGE_MESH_TIMOSHENKO[1] if bars else RANGE_MESH[1])


def _body_bending_1(g, rho) -> Term:
    """The body's first free–free bending eigenvalue [rad²/s²]: Euler–Bernoulli's (β₁/lc)⁴ EI/ρ;
    with shear the Dunkerley-type estimate 1/ω² = 1/ω_EB² + ρ lc²/(π² κGA) + ρI lc²/(π² EI) (for the
    paper's body with s = 5e-3 and ρI = ρ·1.2²: 6.86 Hz against the closed form's 7.43 Hz, an
    estimate from below; exact in the Euler–Bernoulli limit), which falls with κGA or 1/ρI."""
    V = _value
    eb = V(lambda: (_BETA1 / g["lc"]) ** 4 * g["EcIc"] / rho)
    if g.get("shear_stiffness") is None:
        return Term(eb, "body bending 1", ("EcIc", "mc", "lc"))
    kga, rho_i = g["shear_stiffness"], g["rotary_inertia"] or 0.0
    est = V(lambda: 1.0 / (1.0 / eb + rho * g["lc"] ** 2 / (math.pi**2 * kga)
                           + rho_i * g["lc"] ** 2 / (math.pi**2 * g["EcIc"])))
    return Term(est, "body bending 1 (Timoshenko estimate)", ("shear_stiffness", "rotary_inertia", "EcIc", "mc"))


def _bar_bending_1(g) -> Term:
    """The shear-deformable bars' first free–free bending eigenvalue [rad²/s²], estimated from
    below as the body's (:func:`_body_bending_1`): on their fastenings the bars are stiffer, so a
    bar section whose bending falls out of the range with shear is refused."""
    V = _value
    l = g["bar_l1"] - g["bar_l2"]
    EI = V(lambda: g["bar_E"] * math.pi * g["bar_d"] ** 4 / 64.0)
    rho, kga, rho_i = g["bar_rho"], g["bar_shear_stiffness"], g.get("bar_rotary_inertia") or 0.0
    est = V(lambda: 1.0 / (rho / ((_BETA1 / l) ** 4 * EI) + rho * l * l / (math.pi**2 * kga)
                           + rho_i * l * l / (math.pi**2 * EI)))
    return Term(est, "bar bending 1 (Timoshenko estimate)", ("bar_shear_stiffness", "bar_rotary_inertia", "bar_d"))


def _body_elements(g, rho, s, near, body_axial_stiffness):
    """(w [1/kg], r [1/(kg m²)], bending bound [rad²/s²], axial bound [rad²/s²], bending Term) of the
    full model's body elements of shortest length s: a node's inverse mass and rotary inertia and
    the element eigenvalue bounds — Hermite (ANCF) elements, or with shear and rotary inertia the
    Timoshenko elements, 12 EI/(ρI s²) + 12 κGA/(ρ s²) + κGA/ρI (the sum of the bending and the
    shear bounds, a Rayleigh bound; measured 0.67–0.77 of it on 144 elements). Shear without
    rotary inertia (a reduced-model body; the full model refuses it): the Hermite terms and the
    shear term 12 κGA/(ρ s²)."""
    V = _value
    kga, rho_i, EI = g.get("shear_stiffness"), g.get("rotary_inertia"), g["EcIc"]
    if kga is None or rho_i is None:
        w = V(lambda: NODE_INVERSE_MASS / (rho * s))  # a body node's inverse mass [1/kg]
        r = V(lambda: NODE_INVERSE_ROTARY / (rho * s * s * s))  # and inverse rotary inertia [1/(kg m²)]
        bend = V(lambda: ELEMENT_BENDING * EI / (rho * s * s * s * s))
        axial = V(lambda: ELEMENT_AXIAL * body_axial_stiffness / (rho * s * s))
        if kga is None:
            return w, r, bend, axial, Term(bend, "body bending elements", near + ("EcIc", "mc", "lc"))
        bend = V(lambda: bend + TIMOSHENKO_SHEAR * kga / (rho * s * s))
        return w, r, bend, axial, Term(bend, "body bending and shear elements",
                                       ("shear_stiffness",) + near + ("EcIc", "mc", "lc"))
    w = V(lambda: TIMOSHENKO_NODE_INVERSE_MASS / (rho * s))
    r = V(lambda: TIMOSHENKO_NODE_INVERSE_ROTARY / (rho_i * s))
    bending = V(lambda: TIMOSHENKO_BENDING * EI / (rho_i * s * s))
    shear = V(lambda: kga * (TIMOSHENKO_SHEAR / (rho * s * s) + TIMOSHENKO_SHEAR_ROTARY / rho_i))
    axial = V(lambda: TIMOSHENKO_AXIAL * body_axial_stiffness / (rho * s * s))
    first = ("shear_stiffness", "rotary_inertia") if not shear < bending else ("rotary_inertia", "EcIc")
    fields = tuple(dict.fromkeys(first + near + ("shear_stiffness", "rotary_inertia", "EcIc", "mc", "lc")))
    return w, r, V(lambda: bending + shear), axial, Term(V(lambda: bending + shear), "body Timoshenko elements", fields)


def spectrum(p: dict, mesh=None, body_axial_stiffness: float = FULL_MODEL_BODY_AXIAL_STIFFNESS):
    """(stiff, damping, low): lists of :class:`Term` — closed-form bounds of the eigenvalues the
    models carry [rad²/s²] and of their damping rates [1/s] (the full model on ``mesh``, (body,
    bar) element counts; None: :data:`RANGE_MESH`), and the closed forms of the lowest modes the
    harness reports [rad²/s²] (docs/model.md §3.13). ``p``: :func:`vehicle_numbers`."""
    nb, nr = range_mesh(p) if mesh is None else mesh
    g = p
    V = _value
    ks = V(lambda: 1.0 / (1.0 / (2 * g["kzc"]) + 1.0 / (4 * g["kzb"])))  # one bogie: secondary, primary in series
    rho = V(lambda: g["mc"] / g["lc"])
    p1c = V(lambda: g["kmc"] / g["mmc"] if g["table"] else (_BETA1 / g["lc"]) ** 4 * g["EcIc"] / rho)
    mass = g["mc"]
    inertia = V(lambda: g["mc"] * g["lc"] ** 2 / 12.0 + (g["rotary_inertia"] or 0.0) * g["lc"]) if g["uniform_jc"] \
        else g["Jc"]
    if p["bars"] and p["variant"] == "abb":  # the bar pair moves with the body in bounce and pitch
        l, off = g["bar_l1"] - g["bar_l2"], 0.5 * (g["bar_l1"] + g["bar_l2"] - g["lc1"] - g["lc2"])
        m_bars = V(lambda: 2 * g["bar_rho"] * l)
        mass, inertia = V(lambda: mass + m_bars), V(lambda: inertia + m_bars * (off * off + l * l / 12 + g["bar_h"] ** 2))
    low = [Term(V(lambda: 2 * ks / mass), "body bounce", ("mc", "kzc", "kzb", "bar_rho")),
           Term(V(lambda: 2 * ks * (0.5 * (g["lc1"] - g["lc2"])) ** 2 / inertia), "body pitch",
                ("Jc", "kzc", "kzb", "bar_rho")),
           Term(V(lambda: (2 * g["kzc"] + 4 * g["kzb"]) / g["mb"]), "bogie bounce", ("mb", "kzb", "kzc")),
           Term(V(lambda: (4 * g["kzb"] * g["ab"] * g["ab"] + 2 * g["kxc"] * g["hb"] * g["hb"]) / g["Jb"]),
                "bogie pitch", ("Jb", "ab", "kzb")),
           _body_bending_1(g, rho)]
    if g["table"]:  # the reduced model's, from the table (the full model's is the beam's own)
        low.append(Term(p1c, "body bending 1 (table)", ("kmc", "mmc")))
    if p["bars"] and p["variant"] == "abb" and g.get("bar_shear_stiffness") is not None:
        low.append(_bar_bending_1(g))
    s, near = _shortest_body_element(p, nb)
    w, r, bend, axial, bend_term = _body_elements(g, rho, s, near, body_axial_stiffness)
    rod = V(lambda: w + r * g["hc"] * g["hc"] + g["hb"] * g["hb"] / g["Jb"])
    secondary = V(lambda: 2 * g["kzc"] * (w + 1.0 / g["mb"]))
    rods = V(lambda: 2 * g["kxc"] * rod)
    stiff = [*low, bend_term,
             Term(axial, "body axial elements", near + ("mc", "lc")),
             Term(secondary, "secondary springs", ("kzc",)),
             Term(rods, "traction rods", ("kxc", "hc", "hb"))]
    eta_c = V(lambda: _eta(g["cmc"], g["kmc"], g["zeta"], p1c))
    bogie = max(low[2].value, low[3].value)
    shear_first = ("shear_stiffness", "rotary_inertia") if g.get("shear_stiffness") is not None else ()
    damp = [Term(V(lambda: eta_c * bend), "body structural damping",
                 shear_first + ("cmc" if g["cmc"] is not None else "zeta", "EcIc") + near, bend),
            Term(V(lambda: 2 * g["czc"] * (w + 1.0 / g["mb"])), "secondary dampers", ("czc",),
                 max(bend, secondary, bogie)),
            Term(V(lambda: 4 * g["czb"] * max(1.0 / g["mb"], g["ab"] * g["ab"] / g["Jb"])), "primary dampers", ("czb",),
                 bogie),
            Term(V(lambda: 2 * g["cxc"] * rod), "traction-rod dampers", ("cxc", "hc", "hb"),
                 max(bend, axial, rods, bogie))]
    if g.get("shear_stiffness") is not None and g.get("rotary_inertia") is not None:
        shear_t = V(lambda: TIMOSHENKO_SHEAR * g["shear_stiffness"] / (rho * s * s))
        damp.append(Term(V(lambda: eta_c * shear_t), "body shear damping (Timoshenko elements)",
                         ("shear_stiffness", "cmc" if g["cmc"] is not None else "zeta") + near, shear_t,
                         TIMOSHENKO_DAMPED_WEIGHT))
    if p["bars"] and p["variant"] != "none":
        _bar_terms(g, nr, (w, r), stiff, damp)
    if p["bars"] and not _bar_sizes_in_range(g):  # every variant computes the bars' own modal values
        stiff.append(Term(math.inf, "the bars' bending or axial stiffness", ("bar_d", "bar_E", "bar_rho")))
    if not (s > 0 and _geometry_valid(g)):  # a range's search stays where parameters.py accepts
        stiff.append(Term(math.inf, "the geometry (docs/vehicle_file.md)", near or ("lc",)))
    return stiff, damp, low


def _bar_sizes_in_range(g) -> bool:
    """The bars' EI [N m²], EA [N] and free-free bending 1 (β₁/l)⁴ EI/ρ [rad²/s²] within
    FLOAT_RANGE: every variant of a vehicle with bars computes them (Vehicle.bar_modal)."""
    V = _value
    EA = V(lambda: g["bar_E"] * math.pi * g["bar_d"] * g["bar_d"] / 4.0)
    EI = V(lambda: EA * g["bar_d"] * g["bar_d"] / 16.0)
    p1 = V(lambda: (_BETA1 / (g["bar_l1"] - g["bar_l2"])) ** 4 * EI / g["bar_rho"])
    lo, hi = FLOAT_RANGE
    return all(lo <= x <= hi for x in (EA, EI, p1))


def _geometry_valid(g) -> bool:
    """The geometric rules of carriage.parameters: suspensions on the body, axles under it, bar
    supports strictly between the suspensions."""
    ok = 0 < g["lc2"] < g["lc1"] < g["lc"] and g["lc2"] - g["ab"] > 0 and g["lc1"] + g["ab"] < g["lc"]
    ok = ok and 2 * g["ab"] < g["lc1"] - g["lc2"]
    return ok and (not g["bars"] or g["lc2"] < g["bar_l2"] < g["bar_l1"] < g["lc1"])


def _bar_terms(g, nr: int, inverse, stiff, damp) -> None:
    """Append the bars' terms (either bar variant; nr bar elements) to stiff and damp."""
    V = _value
    w, r = inverse
    l = g["bar_l1"] - g["bar_l2"]
    EA = V(lambda: g["bar_E"] * math.pi * g["bar_d"] * g["bar_d"] / 4.0)
    if g["variant"] == "spring":  # a spring 2k between the supports' lower ends, h below the axis
        stiff.append(Term(V(lambda: 2 * EA / l * 2 * (w + r * g["bar_h"] * g["bar_h"])), "ABB spring",
                          ("bar_E", "bar_d", "bar_h")))
        return
    EI = V(lambda: EA * g["bar_d"] * g["bar_d"] / 16.0)
    rho, s = g["bar_rho"], l / nr
    p1 = V(lambda: g["bar_km"] / g["bar_mm"] if g["table"] else (_BETA1 / l) ** 4 * EI / rho)
    kga, rho_i = g.get("bar_shear_stiffness"), g.get("bar_rotary_inertia")
    shear_first = ("bar_shear_stiffness", "bar_rotary_inertia") if kga is not None else ()
    if kga is not None and rho_i is not None:  # Timoshenko bars (the pair's 2ρ … 2ρI: the same ratios)
        bend = V(lambda: TIMOSHENKO_BENDING * EI / (rho_i * s * s) + kga * (TIMOSHENKO_SHEAR / (rho * s * s)
                                                                           + TIMOSHENKO_SHEAR_ROTARY / rho_i))
        axial = V(lambda: TIMOSHENKO_AXIAL * EA / (rho * s * s))
        shear_t = V(lambda: TIMOSHENKO_SHEAR * kga / (rho * s * s))
    else:
        bend = V(lambda: ELEMENT_BENDING * EI / (rho * s * s * s * s) + (0.0 if kga is None else
                                                                         TIMOSHENKO_SHEAR * kga / (rho * s * s)))
        axial, shear_t = V(lambda: ELEMENT_AXIAL * EA / (rho * s * s)), None
    stiff += [Term(bend, "bar bending elements", shear_first + ("bar_E", "bar_d", "bar_l1", "bar_l2", "bar_rho")),
              Term(axial, "bar axial elements", ("bar_E", "bar_rho", "bar_d"))]
    if g["table"]:
        stiff.append(Term(p1, "bar bending 1 (table)", ("bar_km", "bar_mm")))
    if math.isinf(g["K"]):  # bar ends tied to the supports: the end element's EA/s on a body node
        stiff.append(Term(V(lambda: 2 * EA / s * (w + r * g["bar_h"] * g["bar_h"])), "bar ends on the supports",
                          ("bar_h", "bar_E", "bar_d")))
    eta = V(lambda: _eta(g["bar_cm"], g["bar_km"], g["bar_zeta"], p1))
    damp.append(Term(V(lambda: eta * bend), "bar structural damping",
                     shear_first + ("bar_cm" if g["bar_cm"] is not None else "bar_zeta", "bar_E", "bar_d"), bend))
    if shear_t is not None:
        damp.append(Term(V(lambda: eta * shear_t), "bar shear damping (Timoshenko elements)",
                         ("bar_shear_stiffness", "bar_cm" if g["bar_cm"] is not None else "bar_zeta"), shear_t,
                         TIMOSHENKO_DAMPED_WEIGHT))


FLOAT_RANGE = (1e-100, 1e100)
"""The lowest reported mode (rad²/s²) must lie above the first, every eigenvalue and damping rate
estimate below the second: any product of two of them — the models square frequencies and
multiply matrices — then stays a normal double (1e±308)."""


@dataclass(frozen=True)
class Resolution:
    """δ: the estimated relative round-off of the reported modes (:func:`resolution`); lam, gamma,
    low: the largest eigenvalue, the largest damping rate and the lowest reported mode (Terms);
    eigen, damped: the two parts of δ."""

    delta: float
    eigen: float
    damped: float
    lam: Term
    gamma: Term
    low: Term
    mesh: tuple = RANGE_MESH

    @property
    def dominant(self) -> Term:
        """The term that sets δ: the lowest mode if it is outside FLOAT_RANGE, else the larger part's."""
        if not FLOAT_RANGE[0] <= self.low.value:
            return self.low
        return self.lam if self.eigen >= self.damped else self.gamma

    def reason(self) -> str:
        """Why δ is too large, for a message."""
        lo, hi = FLOAT_RANGE
        if not math.isfinite(self.delta) or not lo <= self.low.value:
            bad = self.lam  # resolution() puts the term out of range here
            return (f"{bad.name} ({bad.value:.3g} in SI units) is outside the floating-point range the models "
                    f"compute in, [{lo:g}, {hi:g}] (carriage/limits.py)")
        f0 = math.sqrt(self.low.value) / (2 * math.pi)
        return (f"its full model ({self.mesh[0]}+{self.mesh[1]} elements) carries eigenvalues up to "
                f"{self.lam.value:.3g} rad²/s² ({self.lam.name}) and damping rates of {self.gamma.value:.3g} 1/s "
                f"({self.gamma.name}, on eigenvalues up to {self.gamma.stiffness:.3g} rad²/s²) against its lowest "
                f"reported mode, {self.low.name} at ~{f0:.3g} Hz: the "
                f"eigen-solutions' round-off would reach δf/f ≈ {self.delta:.2g} > {ROUND_OFF_TOLERANCE:g} "
                "(carriage/limits.py, docs/model.md §3.13)")


def resolution(p: dict, mesh=None, body_axial_stiffness: float = FULL_MODEL_BODY_AXIAL_STIFFNESS) -> Resolution:
    """δ = ½ C_e ε Λ/ω₀² + C_d ε max Γ_i √Λ_i/ω₀² of the vehicle ``p`` (:func:`vehicle_numbers`) on
    ``mesh`` (:func:`spectrum`): Λ the largest eigenvalue, Γ_i a damping rate and Λ_i the largest
    eigenvalue of the parts it acts on, ω₀² the lowest reported mode; inf if an estimate is not
    finite or outside :data:`FLOAT_RANGE`."""
    try:
        stiff, damp, low = spectrum(p, mesh, body_axial_stiffness)
    except (ArithmeticError, ValueError, TypeError):  # e.g. a geometry the mesh cannot represent
        return Resolution(math.inf, math.inf, math.inf, Term(math.inf, "a term", ()), Term(0.0, "", ()),
                          Term(0.0, "", ()))
    lam = max(stiff, key=lambda t: _key(t.value))
    gamma = max(damp, key=lambda t: _key(_product(t)))
    w0 = min(low, key=lambda t: -_key(-t.value))  # a nan lowest mode is the one reported
    lo, hi = FLOAT_RANGE
    if not (lam.value <= hi and gamma.value <= hi and lo <= w0.value):  # nan fails too
        bad = w0 if not lo <= w0.value else lam if not lam.value <= hi else gamma
        return Resolution(math.inf, math.inf, 0.0, bad, gamma, w0)
    w2 = float(w0.value)
    eigen = 0.5 * EIGEN_FACTOR * ROUND_OFF * float(lam.value) / w2
    damped = DAMPED_FACTOR * ROUND_OFF * _product(gamma) / w2
    return Resolution(eigen + damped, eigen, damped, lam, gamma, w0, range_mesh(p) if mesh is None else tuple(mesh))


def _product(t: Term) -> float:
    """Γ √Λ of a damping term [rad²/s²], times its weight (inf where it overflows)."""
    return _value(lambda: t.weight * t.value * math.sqrt(t.stiffness))


def _key(v) -> float:
    """Sort key that ranks nan above everything (a nan term must be the one reported)."""
    v = float(v)
    return math.inf if v != v else v


def numeric_range(p: dict, apply, x: float, *, domain=(0.0, math.inf), linear: bool = False,
                  resolved=None) -> tuple[float, float] | None:
    """(lo, hi): the values x' of one parameter at which the vehicle is resolved, the others as in
    ``p``: from the resolved value nearest ``x`` (on a grid: by 0.02 decade within two decades of
    x, else by ½ decade over the domain; ``linear``: 400 steps over ``domain``), walked outward
    (by 0.01 decade for two decades, then ½) until unresolved, the edge refined by bisection; an edge that reaches a log domain's end is
    that end. None if no value is resolved. apply(p, x') -> numbers; resolved(numbers) -> bool
    (default: :func:`resolution` on :data:`RANGE_MESH` within ROUND_OFF_TOLERANCE)."""
    ok = resolved or (lambda q: resolution(q).delta <= ROUND_OFF_TOLERANCE)
    lo_d, hi_d = domain
    if linear:
        a, b, at, conv = lo_d, hi_d, x, float
        grids, steps = [np.linspace(a, b, 401)[1:-1]], (lambda k: (b - a) / 400)
    else:
        a = math.log10(lo_d) if lo_d > 0 else -300.0
        b = math.log10(hi_d) if math.isfinite(hi_d) else 300.0
        at, conv = (math.log10(x) if x > 0 else a), (lambda t: 10.0 ** float(t))
        near = at + np.linspace(-2.0, 2.0, 201)
        grids, steps = [near[(near > a) & (near < b)], np.linspace(a, b, int(2 * (b - a)) + 1)[1:-1]], \
            (lambda k: 0.01 if k < 200 else 0.5)
    good = lambda t: _safe(ok, apply, p, conv(t))  # noqa: E731
    seed = None
    for u in grids:
        seed = next((float(t) for t in sorted(u, key=lambda t: abs(t - at)) if good(t)), None)
        if seed is not None:
            break
    if seed is None:
        return None

    def walk(direction, bound):
        t, k = seed, 0
        while True:
            nxt = t + direction * steps(k)
            if (nxt - bound) * direction >= 0:  # the domain's end: resolved up to it?
                if not linear and good(bound - direction * 1e-9):
                    return conv(bound) if math.isfinite(conv(bound)) else math.inf
                nxt = bound
            if nxt == bound or not good(nxt):
                inside, outside = t, nxt
                for _ in range(36):  # to 1e-11 of the step
                    mid = 0.5 * (inside + outside)
                    inside, outside = (mid, outside) if good(mid) else (inside, mid)
                return conv(inside)
            t, k = nxt, k + 1

    low, high = walk(-1.0, a), walk(1.0, b)
    if not linear:
        low = lo_d if low <= 10.0**a * (1 + 1e-6) and lo_d == 0 else low
        high = hi_d if high >= 10.0**b * (1 - 1e-6) else high
    return low, high


def _safe(ok, apply, p, x) -> bool:
    try:
        return bool(ok(apply(p, x)))
    except (ArithmeticError, ValueError, TypeError):
        return False


FIELDS = {
    "mc": ("mc", "kg"), "Jc": ("Jc", "kg m²"), "EcIc": ("EcIc", "N m²"), "lc": ("lc", "m"), "lc1": ("lc1", "m"),
    "lc2": ("lc2", "m"), "mb": ("mb", "kg"), "Jb": ("Jb", "kg m²"), "ab": ("ab", "m"), "hc": ("hc", "m"),
    "hb": ("hb", "m"), "kzc": ("kzc", "N/m"), "czc": ("czc", "N s/m"), "kxc": ("kxc", "N/m"), "cxc": ("cxc", "N s/m"),
    "kzb": ("kzb", "N/m"), "czb": ("czb", "N s/m"), "mmc": ("mmc", "kg"), "kmc": ("kmc", "N/m"), "cmc": ("cmc", "N s/m"),
    "zeta": ("zeta", ""), "bar_E": ("E", "Pa"), "bar_d": ("d", "m"), "bar_rho": ("rho", "kg/m"), "bar_l1": ("l1", "m"),
    "bar_l2": ("l2", "m"), "bar_h": ("h", "m"), "bar_mm": ("mm", "kg"), "bar_km": ("km", "N/m"), "bar_cm": ("cm", "N s/m"),
    "bar_zeta": ("bar zeta", ""), "shear_stiffness": ("body shear_stiffness κGA", "N"),
    "rotary_inertia": ("body rotary_inertia ρI", "kg m"), "bar_shear_stiffness": ("bar shear_stiffness κGA", "N"),
    "bar_rotary_inertia": ("bar rotary_inertia ρI", "kg m"),
}
"""Field of :func:`vehicle_numbers` → (its name in messages, the Carriage/Bars field; unit)."""
NON_NEGATIVE = ("hc", "hb", "kxc", "cxc")
POSITIONS = ("lc1", "lc2", "bar_l1", "bar_l2")


class Knob(NamedTuple):
    """A parameter as the user gives it: its name (a field, an option or a vehicle-file key), unit,
    value, how it sets the numbers (apply(numbers, value) -> numbers), its static domain, whether
    positions (a linear grid) and whether 0 is allowed."""

    name: str
    unit: str
    value: float
    apply: Callable
    domain: tuple[float, float] = (0.0, math.inf)
    linear: bool = False
    zero_allowed: bool = False


def field_knob(p: dict, field: str) -> Knob | None:
    """The :class:`Knob` of a field of :func:`vehicle_numbers` as the Python API names it; the
    supports of bars symmetric about the body centre as one, "bar length l". None: not a number."""
    if field in ("bar_l1", "bar_l2") and abs(p["bar_l1"] + p["bar_l2"] - p["lc"]) <= 1e-9 * p["lc"]:
        mid = 0.5 * p["lc"]
        return Knob("bar length l", "m", p["bar_l1"] - p["bar_l2"],
                    lambda q, x: {**q, "bar_l1": mid + 0.5 * x, "bar_l2": mid - 0.5 * x}, (0.0, p["lc"]), True)
    value = p.get(field)
    if field not in FIELDS or not isinstance(value, (int, float)) or isinstance(value, bool):
        return None
    name, unit = FIELDS[field]
    domain = (0.0, p["lc"]) if field in POSITIONS else (0.0, 1.0) if field in ("zeta", "bar_zeta") else (0.0, math.inf)
    return Knob(name, unit, value, lambda q, x: {**q, field: x}, domain, field in POSITIONS, field in NON_NEGATIVE)


def format_range(lo: float, hi: float, unit: str = "", digits: int = 3, *, zero_allowed: bool = False,
                 high_open: bool = False) -> str:
    """"[lo, hi] unit" rounded inward to ``digits`` figures (a bound as printed is accepted); an
    open end at 0 (closed if ``zero_allowed``), at ∞, or at hi if ``high_open``, is written so."""
    def r(x, up):
        e = math.floor(math.log10(abs(x))) - digits + 1
        q = x / 10.0**e
        return (math.ceil(q - 1e-9) if up else math.floor(q + 1e-9)) * 10.0**e
    a = ("[0" if zero_allowed else "(0") if lo == 0 else f"[{r(lo, True):.{digits}g}"
    b = "∞)" if not math.isfinite(hi) else f"{hi:g})" if high_open else f"{r(hi, False):.{digits}g}]"
    return f"{a}, {b}" + (f" {unit}" if unit else "")


def plain(x) -> str:
    """A number as plain text, never np.float64(...)."""
    return repr(int(x)) if isinstance(x, (int, np.integer)) and not isinstance(x, bool) else repr(float(x))


def refusal(p: dict, res: Resolution, knob_of) -> NumericRangeError:
    """The error for an unresolved vehicle ``p``: the first parameter (knob_of(field) -> Knob or
    None) of the dominant term, then of the lowest mode, then of the others, whose range — the
    others fixed — is not empty, with that range."""
    fields = dict.fromkeys(res.dominant.fields + res.low.fields + res.lam.fields + res.gamma.fields)
    tried, found = [], None
    for f in fields:
        k = knob_of(f)
        if k is None or any(k.name == t.name for t in tried):
            continue
        tried.append(k)
        rng = numeric_range(p, k.apply, k.value, domain=k.domain, linear=k.linear)
        if rng is not None:
            found = (k, rng)
            break
    k, rng = found or ((tried[0] if tried else Knob("the vehicle", "", math.nan, None)), None)
    u, why = (f" {k.unit}" if k.unit else ""), res.reason()
    if rng is None:
        text = f"{k.name} = {plain(k.value)}{u} cannot be resolved with the other values of this vehicle: {why}"
    else:
        shown = format_range(*rng, k.unit, zero_allowed=k.zero_allowed,
                             high_open=not k.linear and math.isfinite(k.domain[1]) and rng[1] == k.domain[1])
        text = f"{k.name} = {plain(k.value)}{u} must be in {shown} for this vehicle: {why}"
    return NumericRangeError(text, k.name, p, reason=why, value=k.value, range=rng, resolution=res)


def check_vehicle(vehicle) -> None:
    """NumericRangeError (a ValueError) unless the models resolve ``vehicle``: δ ≤
    ROUND_OFF_TOLERANCE (:func:`resolution`) on :data:`RANGE_MESH`, and its fastening within
    :func:`check_fastening` there (docs/model.md §3.13)."""
    p = vehicle_numbers(vehicle)
    res = resolution(p)
    if not res.delta <= ROUND_OFF_TOLERANCE:
        raise refusal(p, res, lambda f: field_knob(p, f))
    if vehicle.variant.has_bar_dofs:
        check_fastening(vehicle, mesh_inverse_mass(vehicle, *range_mesh(p)))
