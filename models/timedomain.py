"""Time-domain simulation of the full model on a track profile.

Axle j sees the track at ξ = V t + axle_offsets[j]; its wheelset's vertical coordinate is
prescribed through its CoordinateConstraint, whose offset follows the profile sampled once
(vectorised) on the step grid: set before every step by a pre-step function, or (``inputs=
"symbolic"``) read by an Exudyn symbolic function (INPUTS). No gravity (as :func:`build_linear`
by default): displacements are about the reference state. ``integration`` (INTEGRATIONS): the
fast run (default) or the earlier one; docs/model.md §3.10 has what a step costs and why.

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

from .builder import FullSystem, axle_offsets, build_system
from .console import quiet_stdout
from .linearise import linearise, reduction

DEFAULT_STEP = 2.5e-4  # [s]; see the module docstring
SPECTRAL_RADIUS = 0.9
INPUTS = ("pre-step", "symbolic")
"""simulate's ``inputs``: "pre-step" (default) sets the four wheelset constraint offsets from the
sampled profile in a Python pre-step function; "symbolic" gives each constraint an Exudyn
symbolic offset function, the sampled profile as a tree of IfThenElse on k = round(t/h),
evaluated in C++ with no Python in the step loop. Both impose the same samples (tests); the
symbolic tree is evaluated at every residual, not once a step, and measured slower (ABB, 2⁻¹¹ s:
~13 µs a step more than a constant offset, the pre-step ~5 µs), so the pre-step stays the default
(with "symbolic" there is no pre-step, so the fast integration's Jacobian is not refreshed)."""
INTEGRATIONS = ("fast", "reference")
"""simulate's ``integration``: "fast" (default) builds the K = ∞ fastening as a joint on global
x between the support's lower end and the bar end (models.builder "x-joint": no memory allocation
a step, cheaper than the prismatic joint), the ANCF elements with reduced-order Gauss
integration (exact for the linearised model), reuses the Jacobian (modified Newton), computing a new one
after a step that needed two iterations, and stops Newton at 30 N (see _NEWTON_ABSOLUTE_FAST);
"reference" is the earlier run: the coordinate-vector constraint, full integration, full
Newton (kept to measure the gain in benchmarks/bench_timedomain.py). Both set the four wheelset
offsets from the sampled profile in a pre-step function."""
# Newton: with the exact (for small motion constant) Jacobian one iteration solves a step
# to round-off (1.2 iterations a step measured); the residual's round-off floor is ~0.1 N
# with the body's EA = 1e13 N, so the default absolute 1e-10 cannot be met: absolute 1 N
# (5e-4 of the primary spring force for 1 mm of track) and relative 1e-6 decide only when
# to stop; the accuracy reached is shown by the tests (FRF at the warped frequency, 1e-4).
_NEWTON_RELATIVE = 1e-6
_NEWTON_ABSOLUTE = 1.0
# "fast": absolute 30 N (1.5 % of the primary spring force for 1 mm of track, 2kzb·1 mm ≈ 2 kN):
# 1.7 → ~1.1 iterations a step, 20 % less work; measured against the linear model integrated by
# the same rule (validation.timedomain.trapezoidal_response, 2⁻¹⁰ s, 250 km/h, 15 s): 0.047 /
# 0.020 / 0.015 / 0.195 % (body centre, bogies, bar centre) at 30 N, 0.042 / 0.018 / 0.013 /
# 0.192 % at 1 N; 100 N degrades them (0.056 / 0.041 / 0.020 / 0.209 %).
# Why a second iteration at all: the reused Jacobian is exact only where it was computed. The
# body's EA = 1e13 N acts along its current axis, so the tangent turns with the body's pitch and
# slopes (~1e-4 rad on a track): once the body has turned, a step's first update leaves ~30 N
# (1.4e-3 of the initial residual) instead of the 0.15 N round-off. The pre-step function then
# asks for a new Jacobian (about 200 µs, ~13 iterations' work) after any step that needed two:
# 1.41 → 1.01 iterations a step (151 Jacobians in 15 s), 10 % less wall time, and the history
# closer to the linear one (0.040 / 0.017 / 0.013 / 0.181 %); a refresh every N steps instead
# measured 0.68 s (N = 20), 0.62 s (N = 100), 0.64 s (N = 200) against 0.58 s.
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
    the wheelsets' vertical displacements [m] that Exudyn imposed (node sensors); info:
    step, wall time, ratio of simulated to wall time, …"""

    t: np.ndarray
    displacement: dict
    acceleration: dict
    inputs: np.ndarray
    wheelset_displacement: np.ndarray
    info: dict = field(default_factory=dict)


def _fade(t, T):
    """Raised-cosine window 0 → 1 over [0, T] and its time derivative."""
    if T <= 0:
        return np.ones_like(t), np.zeros_like(t)
    s = np.clip(t / T, 0.0, 1.0)
    w = 0.5 * (1 - np.cos(np.pi * s))
    dw = np.where((t > 0) & (t < T), 0.5 * np.pi / T * np.sin(np.pi * s), 0.0)
    return w, dw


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
    Exudyn imposes, to check against the profile). An ANCF element's point is one body sensor; a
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
    ws_sensors = [mbs.AddSensor(ei.SensorNode(
        nodeNumber=nw, storeInternal=True, writeToFile=False,
        outputVariableType=exu.OutputVariableType.Displacement)) for nw in fs.wheelset_nodes]
    return sensors, ws_sensors


def _set_initial_state(fs: FullSystem, lin, profile, V, z0, zd0):
    """Initial ODE2 coordinates and velocities: wheelsets on the profile, the rest at rest
    (lin None) or on the linear steady state; wheelset constraint offsets z0."""
    mbs, n = fs.mbs, fs.n_ode2
    q0, v0 = np.zeros(n), np.zeros(n)
    q0[fs.wheelset_y], v0[fs.wheelset_y] = z0, zd0
    if lin is not None:
        q0_, v0_ = _steady_state_initial(lin, profile, V)
        _, Tm = reduction(fs)
        q0 += Tm @ q0_
        v0 += Tm @ v0_
    for j, oc in enumerate(fs.wheelset_constraints):
        mbs.SetObjectParameter(oc, "offset", float(z0[j]))
    mbs.systemData.SetODE2Coordinates(q0.tolist(), configuration=exu.ConfigurationType.Initial)
    mbs.systemData.SetODE2Coordinates_t(v0.tolist(), configuration=exu.ConfigurationType.Initial)


def _pre_step_offsets(fs: FullSystem, z, h, T, wall0, progress, refresh_jacobian=False):
    """The Python pre-step function: the four constraint offsets of step k = t/h from z.

    refresh_jacobian: when the step just finished needed more than one Newton iteration, ask
    Exudyn's solver (stored by SolveDynamic in mbs.sys["dynamicSolver"]) for a new Jacobian at
    the next step's first iteration (see _NEWTON_ABSOLUTE_FAST)."""
    nsteps = z.shape[0] - 1
    state = {"next": wall0 + _PROGRESS_SECONDS, "solver": None}
    c0, c1, c2, c3 = fs.wheelset_constraints
    flat = array("d", np.ascontiguousarray(z, dtype=float).ravel())  # indexing gives Python floats, fast
    set_parameter = fs.mbs.SetObjectParameter

    def pre_step(mbs_, tt):
        b = 4 * min(int(round(tt / h)), nsteps)
        set_parameter(c0, "offset", flat[b])
        set_parameter(c1, "offset", flat[b + 1])
        set_parameter(c2, "offset", flat[b + 2])
        set_parameter(c3, "offset", flat[b + 3])
        if refresh_jacobian:
            solver = state["solver"] or mbs_.sys["dynamicSolver"]
            state["solver"] = solver
            if solver.it.newtonSteps > 1:
                solver.conv.jacobianUpdateRequested = True
        if progress:
            now = time.perf_counter()
            if now >= state["next"]:
                state["next"] = now + _PROGRESS_SECONDS
                print(f"models.simulate: t = {tt:.3f} / {T:.3f} s ({100 * tt / T:.0f} %), "
                      f"wall {now - wall0:.1f} s", file=sys.stderr, flush=True)
        return True

    return pre_step


def _table_tree(esym, k, values, lo, hi):
    """Symbolic values[k] for a symbolic index k in [lo, hi): a balanced tree of IfThenElse
    (Exudyn's symbolic vectors take constant indices only), depth log2(hi − lo)."""
    if hi - lo == 1:
        return esym.Real(float(values[lo]))
    mid = (lo + hi) // 2
    return esym.IfThenElse(k < mid - 0.5, _table_tree(esym, k, values, lo, mid), _table_tree(esym, k, values, mid, hi))


def _symbolic_offsets(fs: FullSystem, z, h):
    """Each wheelset constraint's offset as an Exudyn symbolic user function z[round(t/h), j],
    evaluated in C++ (no Python in the step loop). Returns the functions (keep them alive)."""
    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    esym = exu.symbolic
    keep = []
    for j, oc in enumerate(fs.wheelset_constraints):
        column = np.ascontiguousarray(z[:, j])

        def offset(mbs, t, itemNumber, lOffset):  # the signature Exudyn records symbolically
            k = esym.round(t * (1.0 / h))
            return _table_tree(esym, k, column, 0, column.size)

        f = CreateSymbolicUserFunction(fs.mbs, offset, "offsetUserFunction", oc)
        fs.mbs.SetObjectParameter(oc, "offsetUserFunction", f)
        keep.append(f)
    return keep


def _settings(nsteps, h, integration="reference"):
    """Exudyn settings of the run: generalized-α, fixed step h, sensors stored every step;
    "fast": the Jacobian reused (modified Newton; the pre-step function asks for a new one when
    a step needed two iterations, see _NEWTON_ABSOLUTE_FAST), so a step costs two residuals
    (Exudyn's initial one and the one after the update) and one solve."""
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.timeIntegration.numberOfSteps = nsteps
    s.timeIntegration.endTime = nsteps * h
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.newton.relativeTolerance = _NEWTON_RELATIVE
    s.timeIntegration.newton.absoluteTolerance = _NEWTON_ABSOLUTE
    if integration == "fast":
        s.timeIntegration.newton.useModifiedNewton = True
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
    """(displacement, acceleration, wheelset displacement (nt, 4)) from the stored sensor data,
    checked to lie on the step grid t."""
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
    ws = [np.asarray(mbs.GetSensorStoredData(sn)) for sn in ws_sensors]
    for data in ws:
        if data.shape[0] != tt.size or np.max(np.abs(data[:, 0] - tt)) > 0:
            raise RuntimeError("wheelset sensor times differ from the output sensors'")
    if tt.size != t.size or np.max(np.abs(tt - t)) > 1e-6 * h:
        raise RuntimeError(f"sensor times do not match the step grid ({tt.size} vs {t.size} samples)")
    return disp, acc, np.column_stack([data[:, 2] for data in ws])


@quiet_stdout
def simulate(vehicle: Vehicle, profile, *, speed_kmh: float, duration_s: float, step_s: float = DEFAULT_STEP,
             body_elements=None, bar_elements=None, initial: str = "rest", fade: float = 1.0,
             progress: bool = False, integration: str = "fast", inputs: str = "pre-step") -> Simulation:
    """Run the full model over ``duration_s`` [s] at ``speed_kmh`` [km/h] on ``profile``.

    profile: any object with vectorised elevation(ξ) [m] and slope(ξ) [m/m].
    initial: "rest" (profile faded in over ``fade`` s; fade = 0 is a step input) or
    "steady-state" (harmonic profiles only; see the module docstring). progress: report to stderr.
    integration: one of INTEGRATIONS. inputs: one of INPUTS (how the wheelset offsets follow the
    track; "symbolic" reports no progress).
    """
    if inputs not in INPUTS:
        raise ValueError(f"inputs = {inputs!r} must be one of {INPUTS}")
    V, T, h, fade = _check_simulate(profile, speed_kmh, duration_s, step_s, initial, fade, integration)
    fast = integration == "fast"
    fs = build_system(vehicle, body_elements, bar_elements, reduced_integration=fast,
                      k_infinity_joint="x-joint" if fast else "coordinate-vector")
    mbs = fs.mbs
    lin = linearise(fs) if initial == "steady-state" else None
    nsteps = int(round(T / h))
    t, z, zd0 = _wheelset_inputs(vehicle, profile, V, h, nsteps, initial, fade)
    sensors, ws_sensors = _add_sensors(fs)
    keep = _symbolic_offsets(fs, z, h) if inputs == "symbolic" else None
    mbs.Assemble()  # with the sensors; initial values are set afterwards (Assemble resets them)
    _set_initial_state(fs, lin, profile, V, z[0], zd0)

    wall0 = time.perf_counter()
    if keep is None:
        mbs.SetPreStepUserFunction(_pre_step_offsets(fs, z, h, T, wall0, progress, refresh_jacobian=fast))
    ok = mbs.SolveDynamic(_settings(nsteps, h, integration), solverType=exu.DynamicSolverType.GeneralizedAlpha,
                          storeSolver=True)
    wall = time.perf_counter() - wall0
    if not ok:
        raise RuntimeError("time integration failed")
    it = mbs.sys["dynamicSolver"].it
    disp, acc, ws = _read_sensors(mbs, sensors, ws_sensors, t, h)
    if progress:
        print(f"models.simulate: done, {T:.3f} s simulated in {wall:.1f} s wall", file=sys.stderr, flush=True)
    return Simulation(
        t=t, displacement=disp, acceleration=acc, inputs=z, wheelset_displacement=ws,
        info={"step": h, "integration": integration, "inputs": inputs, "wall_time": wall, "realtime_ratio": T / wall, "initial": initial,
              "newton_iterations": int(it.newtonStepsCount), "jacobians": int(it.newtonJacobiCount),
              "fade": fade if initial == "rest" else 0.0, "spectral_radius": SPECTRAL_RADIUS,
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
