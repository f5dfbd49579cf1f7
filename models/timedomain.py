"""Time-domain simulation of the full model on a track profile.

Axle j sees the track at ξ = V t + axle_offsets[j], the profile sampled once (vectorised) on
the step grid; its wheelset's vertical motion is prescribed (``wheelsets``): by default as the
force k z + c ż its primary suspension passes to the bogie, ż the integrator's own derivative
of the prescribed samples (:func:`prescribed_velocity`), so that the run is the constrained
one's up to Newton's stopping point with 8 coordinates and 8 constraints fewer; or through each
wheelset's CoordinateConstraint. The samples are set before every step by a Python pre-step
function or read by Exudyn symbolic functions (INPUTS). No gravity (as :func:`build_linear` by default): displacements are
about the reference state. ``integration`` (INTEGRATIONS): the fast run (default) or the
earlier one; docs/model.md §3.10 has what a step costs and why.

Integrator: Exudyn's implicit generalized-α (index 3), spectral radius SPECTRAL_RADIUS.
Step DEFAULT_STEP = 0.25 ms, justified for content to 100 Hz as follows. In steady state the
method (trapezoidal rule for ρ∞ → 1) reproduces the FRF at the warped frequency
ω̃ = (2/h) tan(ωh/2) ≈ ω(1 + (ωh)²/12), the wheelset velocity being the method's own
derivative of the prescribed positions; measured: the Exudyn response equals the linear
model's FRF at ω̃ to 0.01 % at 50 Hz (benchmarks/bench_full.py, tests). At h = 0.25 ms the
warp is 0.05 % at 50 Hz and 0.2 % at 100 Hz; the response error is that shift times the
FRF's slope: 0.06 % at 20 Hz, 0.6 % at 50 Hz, 0.3–1.1 % at 90 Hz (against the unwarped FRF;
second order in h: ×4 at 0.5 ms). Numerical damping at ρ∞ = 0.9 is negligible (ρ∞ = 1 or
0.9 change the 50 Hz error by 0.01 %); ρ∞ < 1 damps the undamped stiff axial modes
(1–2 kHz, ωh ≈ 2–3). For tighter accuracy at high frequency pass a smaller ``step``.

Initial conditions:
- initial="rest": the vehicle starts at rest in the reference state and the profile is
  faded in by a raised-cosine window over ``fade`` seconds (z_j(t) = w(t)·elevation); the
  transient of the fade dies with the modes' own damping (time constant 1/(ζω): 1.5 s for
  the body bounce, 0.6 s for its first bending mode, 2.8 s for the bars' bounce with
  ζ = 0.0025 at 22.5 Hz). fade = 0 is a step input: the wheelsets start on the profile
  (displaced, and moving at V·slope) under a vehicle at rest in the reference state.
- initial="steady-state": for a harmonic profile (attributes amplitude, wavelength and
  optionally phase), the run starts on the linear model's steady-state solution (positions
  and velocities of the same mesh's LinearModel at t = 0), so that a harmonic test needs no
  long run-in. It tests the nonlinear time integration against the linear FRF, not the
  linear model against itself: any mismatch shows as a transient and a changed amplitude.
"""

from __future__ import annotations

import math
import sys
import time
from array import array
from dataclasses import dataclass, field

import numpy as np
import exudyn as exu
import exudyn.itemInterface as ei

from carriage.limits import MAX_TIME_STEPS
from carriage.linear import POINTS, resolve_point
from carriage.parameters import Vehicle
from carriage.validate import non_negative, number, positive

from .builder import WHEELSET_INPUTS, FullSystem, axle_offsets, build_system
from .console import quiet_stdout
from .linearise import linearise, reduction

DEFAULT_STEP = 2.5e-4  # [s]; see the module docstring
SPECTRAL_RADIUS = 0.9
INPUTS = ("pre-step", "symbolic")
"""simulate's ``inputs``, how the sampled profile reaches the prescribed wheelsets (``wheelsets``,
models.builder.WHEELSET_INPUTS: as the four primary loads k z + c ż at the bogie points, or as
the four wheelset constraints' offsets): "pre-step" sets them before every step in a Python
pre-step function; "symbolic" gives each an Exudyn symbolic function, the samples as a tree of
IfThenElse on t evaluated in C++, with no Python in the step loop. Both impose the same samples
(tests). The tree (depth log2 of the number of steps) is evaluated at every residual, twice a
step per load and four times per constraint, and was measured slower than the pre-step
function it replaces (docs/model.md §3.10)."""
INTEGRATIONS = ("fast", "reference")
"""simulate's ``integration``: "fast" (default) builds the K = ∞ fastening as a joint on global
x between the support's lower end and the bar end (models.builder "x-joint": no memory allocation
a step, cheaper than the prismatic joint), the fastenings' rotational springs on the nodes'
rotation coordinates (models.builder "coordinate": the same linearisation, no rigid markers on
ANCF elements), the ANCF elements with reduced-order Gauss integration (exact for the
linearised model), reuses the Jacobian (modified Newton), computing a new one
within any step whose first iteration did not converge, and stops Newton at 30 N (see _NEWTON_ABSOLUTE_FAST);
"reference" is the earlier run: the coordinate-vector constraint, torsional springs, full
integration, full Newton, the wheelsets as constraints (kept to measure the gain in benchmarks/bench_timedomain.py)."""
# Newton: with the exact (for small motion constant) Jacobian one iteration solves a step
# to round-off (1.2 iterations a step measured); the residual's round-off floor is ~0.1 N
# with the body's EA = 1e13 N, so the default absolute 1e-10 cannot be met: absolute 1 N
# (5e-4 of the primary spring force for 1 mm of track) and relative 1e-6 decide only when
# to stop; the accuracy reached is shown by the tests (FRF at the warped frequency, 1e-4).
_NEWTON_RELATIVE = 1e-6
_NEWTON_ABSOLUTE = 1.0
# "fast": absolute 30 N (1.5 % of the primary spring force for 1 mm of track, 2kzb·1 mm ≈ 2 kN).
# Its effect on the ride values (ABB vehicle, random track, 5 s + 10 s record at 2⁻¹⁰ s; largest
# change of the comfort index 6 aw and the r.m.s. at the four points against Newton stopped at
# 1 N): 0.0002 / 0.0007 / 0.0016 / 0.011 % at 10 / 30 / 100 / 300 N (paper's vehicle, 250 km/h;
# at 30 N ≤ 0.0009 % at 100 and 160 km/h, 0.0011 % on the regional vehicle), against the step's
# 0.18 %; work 0.91 / 0.45 / 0.41 / 0.39 / 0.40 s at 1 / 10 / 30 / 100 / 300 N. 100 N would be
# 4 % faster, but the history follows the reference integration less closely (r.m.s. difference
# of a bogie's acceleration 2.9e-4 against 3.4e-5 at 30 N, 2 s from rest; tests), so 30 N stays.
# Why a second iteration at all: the reused Jacobian is exact only where it was computed. The
# body's EA = 1e13 N acts along its current axis, so the tangent turns with the body's pitch and
# slopes (~1e-4 rad on a track): once the body has turned, a step's first update leaves ~30 N
# (1.4e-3 of the initial residual) instead of the 0.15 N round-off. Exudyn's solver then takes
# a new Jacobian (about 150 µs, ~5 steps' work) for the step's second iteration
# (newton.maxModifiedNewtonIterations = 0); without it 1.41 iterations a step (at 30 N).
_NEWTON_ABSOLUTE_FAST = 30.0
_PROGRESS_SECONDS = 2.0


@dataclass(frozen=True, eq=False)
class HarmonicProfile:
    """z(ξ) = amplitude·cos(2π ξ/wavelength + phase) [m], ξ [m]."""

    amplitude: float
    wavelength: float
    phase: float = 0.0

    def __post_init__(self):
        for name in ("amplitude", "wavelength"):
            positive(f"profile {name}", getattr(self, name), "m")
        number("profile phase", self.phase, "rad", low=-math.inf)

    def elevation(self, xi):
        return self.amplitude * np.cos(2 * np.pi * np.asarray(xi, dtype=float) / self.wavelength + self.phase)

    def slope(self, xi):
        k = 2 * np.pi / self.wavelength
        return -self.amplitude * k * np.sin(k * np.asarray(xi, dtype=float) + self.phase)


@dataclass(frozen=True, eq=False)
class Simulation:
    """Time histories: t (nt,) [s]; displacement, acceleration: point name -> (nt,) [m],
    [m/s²] (vertical, points of carriage.linear.POINTS); inputs (nt, 4) wheelset
    displacements [m] requested (the sampled, faded profile); wheelset_displacement (nt, 4)
    the wheelsets' vertical displacements [m] that Exudyn imposed (node sensors; with
    wheelsets="force" there are no wheelset nodes and it is ``inputs``); wheelset_velocity (nt, 4)
    [m/s] the prescribed wheelsets' velocities (node sensors, or :func:`prescribed_velocity` with
    wheelsets="force"); info: step, wall time, ratio of simulated to wall time, …"""

    t: np.ndarray
    displacement: dict
    acceleration: dict
    inputs: np.ndarray
    wheelset_displacement: np.ndarray
    wheelset_velocity: np.ndarray
    info: dict = field(default_factory=dict)


def _fade(t, T):
    """Raised-cosine window 0 → 1 over [0, T] and its time derivative."""
    if T <= 0:
        return np.ones_like(t), np.zeros_like(t)
    s = np.clip(t / T, 0.0, 1.0)
    w = 0.5 * (1 - np.cos(np.pi * s))
    dw = np.where((t > 0) & (t < T), 0.5 * np.pi / T * np.sin(np.pi * s), 0.0)
    return w, dw


def _newmark(rho_inf: float = SPECTRAL_RADIUS) -> tuple[float, float]:
    """Newmark β, γ of generalized-α at spectral radius ρ∞ (Chung–Hulbert: α_m = (2ρ∞ − 1)/(ρ∞ + 1),
    α_f = ρ∞/(ρ∞ + 1), γ = ½ + α_f − α_m, β = ¼(γ + ½)²), as Exudyn's solver sets them (tests)."""
    am, af = (2 * rho_inf - 1) / (rho_inf + 1), rho_inf / (rho_inf + 1)
    gamma = 0.5 + af - am
    return 0.25 * (gamma + 0.5) ** 2, gamma


def prescribed_velocity(z, zd0, h: float, rho_inf: float = SPECTRAL_RADIUS) -> np.ndarray:
    """Velocities [m/s] (nt, m) that Exudyn's generalized-α gives coordinates prescribed to the
    samples z (nt, m) [m] on steps h [s], starting at zd0 (m,) [m/s] with algorithmic
    acceleration 0: from q_{n+1} = q_n + h v_n + h²((½ − β) ā_n + β ā_{n+1}) and
    v_{n+1} = v_n + h((1 − γ) ā_n + γ ā_{n+1}), a linear recursion in (v, ā) driven by
    z_{n+1} − z_n, run as an IIR filter (scipy.signal.lfilter) plus the free response of the
    start. What the prescribed wheelsets' velocity is in the constrained run (tests: Exudyn's
    wheelset sensors to round-off)."""
    from scipy import signal

    z = np.asarray(z, dtype=float)
    zd0 = np.asarray(zd0, dtype=float)
    beta, gamma = _newmark(rho_inf)
    # x = [v, ā]: x_{n+1} = A x_n + B d_n, d_n = z_{n+1} − z_n
    A = np.array([[1.0 - gamma / beta, h * (1.0 - gamma - gamma * (0.5 - beta) / beta)],
                  [-1.0 / (h * beta), -(0.5 - beta) / beta]])
    B = np.array([[gamma / (h * beta)], [1.0 / (h * h * beta)]])
    C = np.array([[1.0, 0.0]])
    num, den = signal.ss2tf(A, B, C, [[0.0]])
    d = np.vstack([np.diff(z, axis=0), np.zeros((1, z.shape[1]))])  # y[n] = C x_n, x_0 = 0
    forced = signal.lfilter(num[0], den, d, axis=0)
    # the start x_0 = [zd0, 0]: its free response C A^n x_0 is zd0 · g_n, g_0 = 1 and, for n ≥ 1,
    # g_n the impulse response of (A, A e_1, C)
    impulse = np.zeros(z.shape[0])
    impulse[0] = 1.0
    num_free, den_free = signal.ss2tf(A, A[:, :1], C, [[0.0]])
    g = signal.lfilter(num_free[0], den_free, impulse)
    g[0] = 1.0
    return forced + g[:, None] * zd0[None, :]


def _point_elements(fs: FullSystem):
    """(name, elements, element index i, local position s in [0, L], node x, node numbers, whether
    Timoshenko elements) of the output points (carriage.linear.POINTS that exist)."""
    v = fs.vehicle
    out = []
    for name in POINTS:
        if name == "bar-centre" and fs.bar_x is None:
            continue
        where, x, _ = resolve_point(name, v.geometry, fs.bar_x is not None)
        if where == "body":
            nodes, elements, numbers, timo = fs.body_x, fs.body_elements, fs.body_nodes, fs.timoshenko
        else:
            nodes, elements, numbers, timo = fs.bar_x, fs.bar_elements, fs.bar_nodes, fs.timoshenko_bars
        i = min(int(np.searchsorted(nodes, x, side="right")) - 1, nodes.size - 2)
        out.append((name, elements, i, float(x - nodes[i]), nodes, numbers, timo))
    return out


def _check_simulate(profile, speed_kmh, duration_s, step_s, initial, fade, integration="fast"):
    """simulate's arguments, before any work: (V [m/s], T [s], h [s], fade [s])."""
    if integration not in INTEGRATIONS:
        raise ValueError(f"integration = {integration!r} must be one of {INTEGRATIONS}")
    V = positive("speed_kmh", speed_kmh, "km/h") / 3.6
    T = positive("duration_s", duration_s, "s")
    h = positive("step_s", step_s, "s")
    if h > T:
        raise ValueError(f"step_s = {step_s!r} s must not exceed duration_s = {duration_s!r} s")
    if T / h > MAX_TIME_STEPS:
        raise ValueError(f"duration_s / step_s = {T:g} s / {h:g} s = {T / h:.3g} steps exceeds the limit of "
                         f"{MAX_TIME_STEPS} steps (carriage.limits.MAX_TIME_STEPS: memory and time)")
    if initial not in ("rest", "steady-state"):
        raise ValueError(f"initial = {initial!r} must be 'rest' or 'steady-state'")
    if not (hasattr(profile, "elevation") and hasattr(profile, "slope")):
        raise ValueError(f"profile = {profile!r} must have elevation(xi) and slope(xi) methods")
    if initial == "steady-state" and not (hasattr(profile, "amplitude") and hasattr(profile, "wavelength")):
        raise ValueError("initial = 'steady-state' needs a harmonic profile (amplitude, wavelength, phase)")
    if initial == "rest":
        fade = non_negative("fade", fade, "s")
    return V, T, h, fade


def _wheelset_inputs(vehicle, profile, V, h, nsteps, initial, fade):
    """Step grid t (nsteps+1,) [s], wheelset elevations z (nsteps+1, 4) [m] (faded for
    initial="rest") and their velocities at t = 0 [m/s]."""
    t = np.arange(nsteps + 1) * h
    offs = axle_offsets(vehicle)
    xi = V * t[:, None] + offs[None, :]
    z = np.asarray(profile.elevation(xi), dtype=float).reshape(xi.shape)
    zd0 = V * np.asarray(profile.slope(offs), dtype=float).reshape(offs.shape)  # at t = 0
    if initial == "rest":
        w, dw = _fade(t, fade)
        zd0 = w[0] * zd0 + dw[0] * z[0]
        z = w[:, None] * z
    if not np.all(np.isfinite(z)) or not np.all(np.isfinite(zd0)):
        raise ValueError("profile gave non-finite elevation or slope")
    return t, z, zd0


def _add_sensors(fs: FullSystem):
    """Displacement and acceleration sensors at the output points ({(name, "d"|"a"): [(sensor,
    weight), …]}, the point's value the weighted sum) and the wheelsets' displacement sensors (what
    Exudyn imposes, to check against the profile: [displacement sensors, velocity sensors], empty
    with wheelsets as forces). An ANCF element's point is one body sensor; a
    Timoshenko element has no acceleration output, so its point is read from its two nodes with the
    element's linear interpolation weights (one node where the point is a node)."""
    mbs = fs.mbs
    sensors = {}
    for name, elements, i, s, nodes_x, node_numbers, timoshenko in _point_elements(fs):
        L = float(nodes_x[i + 1] - nodes_x[i])
        for kind, ovt in (("d", exu.OutputVariableType.Displacement), ("a", exu.OutputVariableType.Acceleration)):
            if not timoshenko:
                sensors[(name, kind)] = [(mbs.AddSensor(ei.SensorBody(
                    bodyNumber=elements[i], localPosition=[s, 0.0, 0.0], storeInternal=True,
                    writeToFile=False, outputVariableType=ovt)), 1.0)]
                continue
            xi = s / L
            parts = [(node_numbers[i + k], w) for k, w in ((0, 1.0 - xi), (1, xi)) if abs(w) > 1e-12]
            sensors[(name, kind)] = [(mbs.AddSensor(ei.SensorNode(
                nodeNumber=nd, storeInternal=True, writeToFile=False, outputVariableType=ovt)), w) for nd, w in parts]
    ws_sensors = [[mbs.AddSensor(ei.SensorNode(nodeNumber=nw, storeInternal=True, writeToFile=False,
                                               outputVariableType=ovt)) for nw in fs.wheelset_nodes]
                  for ovt in (exu.OutputVariableType.Displacement, exu.OutputVariableType.Velocity)]
    return sensors, ws_sensors


def _set_initial_state(fs: FullSystem, q0, v0, z0, zd0, F0):
    """Initial ODE2 coordinates q0 and velocities v0 (None: at rest), wheelsets on the profile
    (z0, zd0) or their loads F0; wheelset constraint offsets z0."""
    mbs, n = fs.mbs, fs.n_ode2
    q0 = np.zeros(n) if q0 is None else np.array(q0, dtype=float)
    v0 = np.zeros(n) if v0 is None else np.array(v0, dtype=float)
    if fs.wheelset_constraints:  # constrained wheelsets start on the profile
        q0[fs.wheelset_y], v0[fs.wheelset_y] = z0, zd0
    for j, oc in enumerate(fs.wheelset_constraints):
        mbs.SetObjectParameter(oc, "offset", float(z0[j]))
    for j, load in enumerate(fs.wheelset_loads):
        mbs.SetLoadParameter(load, "loadVector", [0.0, float(F0[j]), 0.0])
    mbs.systemData.SetODE2Coordinates(q0.tolist(), configuration=exu.ConfigurationType.Initial)
    mbs.systemData.SetODE2Coordinates_t(v0.tolist(), configuration=exu.ConfigurationType.Initial)


def _steady_state_start(fs: FullSystem, profile, V, build):
    """(q(0), q̇(0)) of fs on the linear steady state of a harmonic profile: the LinearModel of
    fs, or with wheelsets as forces of its constrained twin (``build(wheelsets="constraint")``,
    the same items with the wheelset nodes), whose coordinates less the wheelsets' are fs's."""
    twin = fs if not fs.wheelset_loads else build(wheelsets="constraint")
    lin = linearise(twin)
    qr, vr = _steady_state_initial(lin, profile, V)
    _, Tm = reduction(twin)
    q, v = Tm @ qr, Tm @ vr
    if twin is fs:
        return q, v
    keep = np.setdiff1d(np.arange(twin.n_ode2), twin.wheelset_q.ravel())
    ref = np.asarray(fs.mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Reference))
    ref_twin = np.asarray(twin.mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Reference))
    if keep.size != fs.n_ode2 or np.any(ref_twin[keep] != ref):
        raise AssertionError("the constrained twin's coordinates less the wheelsets' are not the system's")
    return q[keep], v[keep]


def _pre_step_inputs(fs: FullSystem, z, F, h, T, wall0, progress):
    """The Python pre-step function: at step k = t/h (t is the step's end), the four primary
    loads [0, F[k], 0] (wheelsets as forces) or the four wheelset constraints' offsets z[k]."""
    nsteps, inv_h = z.shape[0] - 1, 1.0 / h
    state = {"next": wall0 + _PROGRESS_SECONDS}

    def report(tt):
        now = time.perf_counter()
        if now >= state["next"]:
            state["next"] = now + _PROGRESS_SECONDS
            print(f"models.simulate: t = {tt:.3f} / {T:.3f} s ({100 * tt / T:.0f} %), "
                  f"wall {now - wall0:.1f} s", file=sys.stderr, flush=True)

    if fs.wheelset_loads:
        i0, i1, i2, i3 = fs.wheelset_loads
        flat = array("d", np.ascontiguousarray(F, dtype=float).ravel())  # indexing gives Python floats, fast
        set_load = fs.mbs.SetLoadParameter

        def pre_step(mbs_, tt):
            b = 4 * min(int(tt * inv_h + 0.5), nsteps)  # tt ≥ 0: round(tt/h)
            set_load(i0, "loadVector", [0.0, flat[b], 0.0])
            set_load(i1, "loadVector", [0.0, flat[b + 1], 0.0])
            set_load(i2, "loadVector", [0.0, flat[b + 2], 0.0])
            set_load(i3, "loadVector", [0.0, flat[b + 3], 0.0])
            if progress:
                report(tt)
            return True

        return pre_step
    c0, c1, c2, c3 = fs.wheelset_constraints
    flat = array("d", np.ascontiguousarray(z, dtype=float).ravel())
    set_parameter = fs.mbs.SetObjectParameter

    def pre_step(mbs_, tt):
        b = 4 * min(int(tt * inv_h + 0.5), nsteps)
        set_parameter(c0, "offset", flat[b])
        set_parameter(c1, "offset", flat[b + 1])
        set_parameter(c2, "offset", flat[b + 2])
        set_parameter(c3, "offset", flat[b + 3])
        if progress:
            report(tt)
        return True

    return pre_step


def _table_trees(esym, t, columns, h):
    """For each sample column (n,), the symbolic column[k] at t = k h [s]: a balanced tree of
    IfThenElse on t against the half steps (Exudyn's symbolic vectors take constant indices
    only), depth ⌈log2 n⌉. Built bottom-up, level by level (pairs of neighbours, an odd last
    node carried up), the comparisons shared by all columns: about 0.4 µs per node."""
    first = list(range(columns[0].size))  # the first sample of each node of the level
    levels = []
    while len(first) > 1:
        pairs = len(first) // 2
        levels.append((pairs, first[1:2 * pairs:2]))
        first = first[0:2 * pairs:2] + first[2 * pairs:]
    thresholds = sorted({k for _, right in levels for k in right})
    below = dict(zip(thresholds, map(t.__lt__, [(k - 0.5) * h for k in thresholds])))
    conditions = [[below[k] for k in right] for _, right in levels]
    trees = []
    for column in columns:
        nodes = list(map(esym.Real, np.asarray(column, dtype=float).tolist()))
        for (pairs, _), below_k in zip(levels, conditions):
            merged = list(map(esym.IfThenElse, below_k, nodes[0:2 * pairs:2], nodes[1:2 * pairs:2]))
            nodes = merged + nodes[2 * pairs:]
        trees.append(nodes[0])
    return trees


def _symbolic_inputs(fs: FullSystem, z, F, h):
    """Each wheelset load's [0, F[k, j], 0] or constraint's offset z[k, j] (k = t/h) as an Exudyn
    symbolic user function, evaluated in C++ (no Python in the step loop). Exudyn records the
    first item's function (its arguments, the trees built over its t); the others share those
    arguments, so the trees share their comparisons. Returns the functions (keep them alive
    while the system runs)."""
    from exudyn.advancedUtilities import ConvertFunctionToSymbolic

    esym = exu.symbolic
    loads = bool(fs.wheelset_loads)
    items, values = (fs.wheelset_loads, F) if loads else (fs.wheelset_constraints, z)
    name = "loadVectorUserFunction" if loads else "offsetUserFunction"
    trees = []

    def returned(tree):
        return esym.Vector([esym.Real(0.0), tree, esym.Real(0.0)]) if loads else tree

    def record(t):  # every item's tree, over the first item's recorded t
        trees.extend(_table_trees(esym, t, [values[:, j] for j in range(values.shape[1])], h))
        return returned(trees[0])

    def first_load(mbs, t, loadVector):  # the signatures Exudyn records symbolically
        return record(t)

    def first_offset(mbs, t, itemNumber, lOffset):
        return record(t)

    recorded = ConvertFunctionToSymbolic(fs.mbs, first_load if loads else first_offset, name, items[0])
    keep = []
    for j, item in enumerate(items):
        f = esym.UserFunction()
        f.SetUserFunctionFromDict(fs.mbs, dict(recorded, returnValue=returned(trees[j])), name, item, "None")
        if loads:
            fs.mbs.SetLoadParameter(item, name, f)
        else:
            fs.mbs.SetObjectParameter(item, name, f)
        keep.append(f)
    return keep + trees


def _settings(nsteps, h, integration="reference"):
    """Exudyn settings of the run: generalized-α, fixed step h, sensors stored every step;
    "fast": the Jacobian reused (modified Newton; a new one for a step's second iteration, see
    _NEWTON_ABSOLUTE_FAST), so a step costs two residuals (Exudyn's initial one and the one
    after the update) and one solve."""
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.timeIntegration.numberOfSteps = nsteps
    s.timeIntegration.endTime = nsteps * h
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.newton.relativeTolerance = _NEWTON_RELATIVE
    s.timeIntegration.newton.absoluteTolerance = _NEWTON_ABSOLUTE
    if integration == "fast":
        s.timeIntegration.newton.useModifiedNewton = True
        s.timeIntegration.newton.maxModifiedNewtonIterations = 0  # a new Jacobian when the first iteration is not enough
        s.timeIntegration.newton.absoluteTolerance = _NEWTON_ABSOLUTE_FAST
        s.linearSolver.reuseAnalyzedPattern = True  # the sparsity is fixed: refactorisations skip the analysis
    s.timeIntegration.generalizedAlpha.spectralRadius = SPECTRAL_RADIUS
    s.timeIntegration.generalizedAlpha.computeInitialAccelerations = True
    s.timeIntegration.adaptiveStep = False
    s.timeIntegration.automaticStepSize = False
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    # half a step: every step is stored once (a period of exactly h loses a sample to
    # round-off in Exudyn's accumulated time after ~1e5 steps)
    s.solution.sensors.writePeriod = 0.5 * h
    return s


def _read_sensors(mbs, sensors, ws_sensors, t, h):
    """(displacement, acceleration, [wheelset displacement, wheelset velocity] (nt, 4) each, None
    without wheelset nodes) from the stored sensor data, checked to lie on the step grid t."""
    disp, acc = {}, {}
    tt = None
    for (name, kind), parts in sensors.items():
        value = 0.0
        for sn, w in parts:
            data = np.asarray(mbs.GetSensorStoredData(sn))
            if tt is not None and (data.shape[0] != tt.size or np.max(np.abs(data[:, 0] - tt)) > 0):
                raise RuntimeError("output sensor times differ from each other")
            tt = data[:, 0]
            value = value + w * data[:, 2]
        (disp if kind == "d" else acc)[name] = np.array(value, dtype=float)
    if tt.size != t.size or np.max(np.abs(tt - t)) > 1e-6 * h:
        raise RuntimeError(f"sensor times do not match the step grid ({tt.size} vs {t.size} samples)")
    ws = []
    for group in ws_sensors:
        data = [np.asarray(mbs.GetSensorStoredData(sn)) for sn in group]
        for d in data:
            if d.shape[0] != tt.size or np.max(np.abs(d[:, 0] - tt)) > 0:
                raise RuntimeError("wheelset sensor times differ from the output sensors'")
        ws.append(np.column_stack([d[:, 2] for d in data]) if data else None)
    return disp, acc, ws


@quiet_stdout
def simulate(vehicle: Vehicle, profile, *, speed_kmh: float, duration_s: float, step_s: float = DEFAULT_STEP,
             body_elements=None, bar_elements=None, initial: str = "rest", fade: float = 1.0,
             progress: bool = False, integration: str = "fast", inputs: str = "pre-step",
             wheelsets: str | None = None) -> Simulation:
    """Run the full model over ``duration_s`` [s] at ``speed_kmh`` [km/h] on ``profile``.

    profile: any object with vectorised elevation(ξ) [m] and slope(ξ) [m/m].
    initial: "rest" (profile faded in over ``fade`` s; fade = 0 is a step input) or
    "steady-state" (harmonic profiles only; see the module docstring). progress: report to stderr.
    integration: one of INTEGRATIONS. inputs: one of INPUTS ("symbolic" reports no progress).
    wheelsets: one of models.builder.WHEELSET_INPUTS, the prescribed wheelsets as forces or as
    constraints (None: "force" for the fast integration, "constraint" for the reference).
    """
    if inputs not in INPUTS:
        raise ValueError(f"inputs = {inputs!r} must be one of {INPUTS}")
    if wheelsets is None:
        wheelsets = "force" if integration == "fast" else "constraint"
    if wheelsets not in WHEELSET_INPUTS:
        raise ValueError(f"wheelsets = {wheelsets!r} must be one of {WHEELSET_INPUTS}")
    V, T, h, fade = _check_simulate(profile, speed_kmh, duration_s, step_s, initial, fade, integration)
    fast = integration == "fast"

    def build(wheelsets):
        return build_system(vehicle, body_elements, bar_elements, reduced_integration=fast,
                            k_infinity_joint="x-joint" if fast else "coordinate-vector", wheelsets=wheelsets,
                            rotation_spring="coordinate" if fast else "torsional")

    fs = build(wheelsets)
    mbs = fs.mbs
    nsteps = int(round(T / h))
    t, z, zd0 = _wheelset_inputs(vehicle, profile, V, h, nsteps, initial, fade)
    zd = prescribed_velocity(z, zd0, h) if wheelsets == "force" else None
    F = fs.primary[0] * z + fs.primary[1] * zd if wheelsets == "force" else None
    q0, v0 = _steady_state_start(fs, profile, V, build) if initial == "steady-state" else (None, None)
    sensors, ws_sensors = _add_sensors(fs)
    keep = _symbolic_inputs(fs, z, F, h) if inputs == "symbolic" else None
    mbs.Assemble()  # with the sensors; initial values are set afterwards (Assemble resets them)
    _set_initial_state(fs, q0, v0, z[0], zd0, None if F is None else F[0])

    wall0 = time.perf_counter()
    if keep is None:
        mbs.SetPreStepUserFunction(_pre_step_inputs(fs, z, F, h, T, wall0, progress))
    ok = mbs.SolveDynamic(_settings(nsteps, h, integration), solverType=exu.DynamicSolverType.GeneralizedAlpha,
                          storeSolver=True)
    wall = time.perf_counter() - wall0
    if not ok:
        raise RuntimeError("time integration failed")
    solver = mbs.sys["dynamicSolver"]
    it = solver.it
    disp, acc, (ws, ws_v) = _read_sensors(mbs, sensors, ws_sensors, t, h)
    if progress:
        print(f"models.simulate: done, {T:.3f} s simulated in {wall:.1f} s wall", file=sys.stderr, flush=True)
    return Simulation(
        t=t, displacement=disp, acceleration=acc, inputs=z, wheelset_displacement=z.copy() if ws is None else ws,
        wheelset_velocity=zd if ws_v is None else ws_v,
        info={"step": h, "integration": integration, "inputs": inputs, "wheelsets": wheelsets, "wall_time": wall, "realtime_ratio": T / wall, "initial": initial,
              "newton_iterations": int(it.newtonStepsCount), "jacobians": int(it.newtonJacobiCount),
              "fade": fade if initial == "rest" else 0.0, "spectral_radius": SPECTRAL_RADIUS,
              "newmark_beta_gamma": (float(solver.newmarkBeta), float(solver.newmarkGamma)),
              "body_elements": fs.body_x.size - 1,
              "bar_elements": None if fs.bar_x is None else fs.bar_x.size - 1},
    )


def warped_frequency(omega, step: float = DEFAULT_STEP):
    """ω̃ = (2/h) tan(ωh/2) [rad/s]: the frequency whose FRF the integrator reproduces."""
    return 2.0 / step * np.tan(0.5 * np.asarray(omega, dtype=float) * step)


def _steady_state_initial(lin, profile, V):
    """q(0), q̇(0) of the linear steady state for z(ξ) = Z cos(2πξ/Λ + φ)."""
    w = 2 * np.pi * V / profile.wavelength
    zbar = profile.amplitude * np.exp(1j * (w * lin.axle_offsets / V + getattr(profile, "phase", 0.0)))
    D = -(w**2) * lin.M + 1j * w * lin.C + lin.K
    qbar = np.linalg.solve(D, (1j * w * lin.P + lin.R) @ zbar)
    return qbar.real, (1j * w * qbar).real
