"""Linear model of the full system from Exudyn's own linearisation.

``mbs.ComputeLinearizedSystem()`` gives M, K, D over all ODE2 coordinates (constraints
left out). The constraints are then applied exactly: held coordinates (longitudinal rigid
motions, wheelset x) are deleted, the K = ∞ bar-end x coordinates are eliminated through
x_bar = x_body + h·y'_body (Timoshenko body: x_body + h·ψ_body; q_all = T q), and the wheelset y coordinates become the inputs:
P = −Tᵀ D[:, wheelset y], R = −Tᵀ K[:, wheelset y], so that M q̈ + C q̇ + K q = P ż + R z.
"""

from __future__ import annotations

import numpy as np
import exudyn as exu

from carriage.linear import LinearModel
from carriage.parameters import Vehicle

from .builder import FullSystem, axle_offsets, build_system
from .console import quiet_stdout
from .shape import HermiteRows, TimoshenkoRows

# Static solve with gravity: the weights are O(1e5) N; the residual's round-off floor is
# set by the body's axial force EA·(|r'| − 1) with EA = 1e13 N, about 0.4 N. An absolute
# 1 N is a displacement error below 1e-6 m through the softest spring (2kzc = 1.2 MN/m),
# negligible for the linearisation point. Full Newton: the modified Newton's outdated
# Jacobian diverges on the stiff axial terms.
_STATIC_RELATIVE_TOLERANCE = 1e-8
_STATIC_ABSOLUTE_TOLERANCE = 1.0
# A Timoshenko body has more, shorter elements: the floor grows with their count (measured
# 1.7–2.4 N on 144 elements, 14 N on 576 with the bars), so 0.1 N per body element: on 576
# elements 58 N, 5e-5 m through the softest spring — still negligible for the linearisation point.
_STATIC_ABSOLUTE_PER_TIMOSHENKO_ELEMENT = 0.1
# Asymmetry of M, K, C before symmetrisation (see :func:`asymmetry`): round-off, measured
# 1.4e-16–4e-16 in all variants with and without gravity (absolute: 7e-4–1e-3 N/m on K,
# cancellation in the EA = 1e13 N axial terms). A follower stiffness of the gravity preloads
# (weights 1e4–1e5 N, bar tension ~1 MN, over lever arms ~1 m: 1e4–1e6 N/m) would be at
# least 1e-9 of its pair's scale (≤ max|K| ≈ 1e13 N/m), far above the bound; so the same
# bound holds with gravity.
ASYMMETRY_BOUND = 1e-12


def static_equilibrium(fs: FullSystem) -> None:
    """Solve the static equilibrium under gravity and make it the initial state."""
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.staticSolver.newton.relativeTolerance = _STATIC_RELATIVE_TOLERANCE
    s.staticSolver.newton.absoluteTolerance = (_STATIC_ABSOLUTE_PER_TIMOSHENKO_ELEMENT * (fs.body_x.size - 1)
                                               if fs.timoshenko else _STATIC_ABSOLUTE_TOLERANCE)
    s.staticSolver.newton.maxIterations = 30
    s.staticSolver.newton.useModifiedNewton = False
    s.staticSolver.numberOfLoadSteps = 1
    s.staticSolver.adaptiveStep = False
    s.staticSolver.verboseMode = 0
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    if not fs.mbs.SolveStatic(s, updateInitialValues=True):
        raise RuntimeError("static equilibrium under gravity did not converge")


def reduction(fs: FullSystem):
    """(free, T): indices of the model's coordinates among all ODE2 ones, and the map
    q_all = T q for the non-input part (held coordinates zero, K = ∞ slaves eliminated)."""
    n = fs.n_ode2
    removed = set(fs.held) | set(int(i) for i in fs.wheelset_y) | set(fs.slaves)
    free = np.array([i for i in range(n) if i not in removed])
    col = {int(i): k for k, i in enumerate(free)}
    T = np.zeros((n, free.size))
    T[free, np.arange(free.size)] = 1.0
    held = set(fs.held)
    for s, masters in fs.slaves.items():
        for m, f in masters.items():
            if m not in held:  # a held master (a support at the body centre: its x) is zero
                T[s, col[m]] += f
    return free, T


def asymmetry(A) -> float:
    """max |A_ij − A_ji| / s_ij with the pair's scale s_ij = √|A_ii A_jj| (max|A| where that
    is zero): a follower stiffness in a soft pair is not hidden by the stiff axial entries."""
    A = np.asarray(A, dtype=float)
    d = np.sqrt(np.abs(np.diag(A)))
    s = np.outer(d, d)
    s[s == 0] = np.abs(A).max() or 1.0
    return float(np.max(np.abs(A - A.T) / s))


def _element_names(fs: FullSystem) -> str:
    """The beams' element kinds for the model's name: "ANCF", "Timoshenko/ANCF" (body/bars), …"""
    body = "Timoshenko" if fs.timoshenko else "ANCF"
    bars = "Timoshenko" if fs.timoshenko_bars else "ANCF"
    return body if body == bars else f"{body}/{bars}"


def _row_maps(fs: FullSystem, pos: dict, n: int):
    """(body rows, bar rows or None) over the model's n coordinates (``pos``: global index → model
    index): Hermite rows of ANCF nodes [x, y, x', y'], linear rows of Timoshenko nodes [x, y, ψ]."""

    def local(node_q, free_columns):
        """node_q in the model's coordinates; the columns other than y and y' (or ψ) — never used
        by the vertical rows, and possibly held or eliminated — set to −1."""
        out = -np.ones_like(node_q)
        for k in free_columns:  # y and y' (ψ) are always free coordinates
            out[:, k] = [pos[int(i)] for i in node_q[:, k]]
        return out

    def rows(x, node_q, timoshenko, name):
        if timoshenko:
            return TimoshenkoRows(x.copy(), local(node_q, (1, 2)), n, name)
        return HermiteRows(x.copy(), local(node_q, (1, 3)), n, name)

    body = rows(fs.body_x, fs.body_q, fs.timoshenko, "body position xc")
    bars = None if fs.bar_q is None else rows(fs.bar_x, fs.bar_q, fs.timoshenko_bars, "bar position x")
    return body, bars


def linearise(fs: FullSystem) -> LinearModel:
    """The LinearModel of an assembled :class:`FullSystem` at its initial state."""
    if fs.wheelset_loads:
        raise ValueError("linearise: the system's wheelsets are forces (models.builder wheelsets='force'), "
                         "it has no wheelset inputs; build it with wheelsets='constraint'")
    v, c = fs.vehicle, fs.vehicle.carriage
    sparse = exu.SimulationSettings()  # sparse Jacobians: the same matrices bit for bit, faster on fine
    sparse.linearSolver.solverType = exu.LinearSolverType.EigenSparse  # meshes, and no >1000-unknowns warning
    Mf, Kf, Df = fs.mbs.ComputeLinearizedSystem(sparse)
    free, T = reduction(fs)
    ws = fs.wheelset_y
    coupling = np.abs(Mf[np.ix_(free, ws)]).max()
    if coupling > 0:
        raise AssertionError(f"wheelset mass coupling {coupling} (the wheelsets must be separate mass points)")
    M, K, C = (T.T @ A @ T for A in (Mf, Kf, Df))
    # symmetrise only round-off: every force is conservative or a symmetric damper (Cartesian
    # connectors in the global frame, the ABB spring along its line), with gravity too
    asym = {"M": asymmetry(M), "K": asymmetry(K), "C": asymmetry(C)}
    bad = {k: a for k, a in asym.items() if not a < ASYMMETRY_BOUND}
    if bad:
        raise AssertionError(f"linearised matrices not symmetric to round-off: {bad} (bound {ASYMMETRY_BOUND})")
    M, K, C = (0.5 * (A + A.T) for A in (M, K, C))
    P, R = -T.T @ Df[:, ws], -T.T @ Kf[:, ws]
    n_all = fs.n_ode2
    pos = {int(i): k for k, i in enumerate(free)}

    def remap(idx):
        return np.array([pos[int(i)] for i in np.ravel(idx) if int(i) in pos])

    n = free.size
    body_rows, bar_rows = _row_maps(fs, pos, n)

    components = {"body": remap(fs.body_q), "bogie1": remap(fs.bogie_q[0]), "bogie2": remap(fs.bogie_q[1])}
    if fs.bar_q is not None:
        components["bars"] = remap(fs.bar_q)
    bogie_rows = np.zeros((2, 2, free.size))
    for i in range(2):
        bogie_rows[i, 0, pos[int(fs.bogie_q[i, 1])]] = 1.0
        bogie_rows[i, 1, pos[int(fs.bogie_q[i, 2])]] = 1.0

    labels_all = [""] * n_all
    for part, xs, q in (("body", fs.body_x, fs.body_q), ("bars", fs.bar_x, fs.bar_q)):
        if q is None:
            continue
        names = ("x", "y", "ψ") if q.shape[1] == 3 else ("x", "y", "x'", "y'")
        for x, row in zip(xs, q):
            for name, i in zip(names, row):
                labels_all[int(i)] = f"{part} {name}({x:.4g})"
    for i in range(2):
        for name, j in zip(("xb", "zb", "θb"), fs.bogie_q[i]):
            labels_all[int(j)] = f"{name}{i + 1}"
    nb = fs.body_x.size - 1
    nr = 0 if fs.bar_x is None else fs.bar_x.size - 1
    return LinearModel(
        M=M, C=C, K=K, P=P, R=R,
        dof_labels=tuple(labels_all[i] for i in free),
        axle_offsets=axle_offsets(v),
        body_rows=body_rows,
        bar_rows=bar_rows,
        components=components,
        bogie_rows=bogie_rows,
        geometry=v.geometry,
        line_density={"body": c.rho_c, **({"bars": 2 * v.bars.rho} if fs.bar_q is not None else {})},
        name=f"full ({v.variant.value}, {nb}+{nr} {_element_names(fs)} elements)",
        info={
            "body_elements": nb, "bar_elements": nr, "body_nodes": fs.body_x.copy(),
            "bar_nodes": None if fs.bar_x is None else fs.bar_x.copy(),
            "gravity": fs.gravity, "free_coordinates": free, "T": T, "asymmetry": asym,
            **fs.info,
        },
        row_order=2,
    )


@quiet_stdout
def build_linear(vehicle: Vehicle, body_elements=None, bar_elements=None, *, gravity: bool = False,
                 body_axial_stiffness: float | None = None) -> LinearModel:
    """The full model's LinearModel (None element counts: the documented defaults).

    gravity=False: no gravity, linearised about the undeformed reference (default).
    gravity=True: linearised about the static equilibrium under gravity, every element and
    spring stress-free in the undeformed reference (so the bars carry the preload that the
    body's sag gives them).
    """
    kw = {} if body_axial_stiffness is None else {"body_axial_stiffness": body_axial_stiffness}
    fs = build_system(vehicle, body_elements, bar_elements, gravity=bool(gravity), **kw)
    if gravity:
        static_equilibrium(fs)
    return linearise(fs)
