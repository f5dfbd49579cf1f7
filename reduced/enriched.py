"""Enriched bases: free-free modes plus static correction shapes for the attachment loads.

Free-free bending modes converge slowly when a beam is loaded through concentrated forces
and moments (the ABBs' axial spring acts as a moment pair at the supports). The enriched
body basis adds, to rigid bounce, rigid pitch and the first free-free modes, *residual-
flexibility* (attachment) shapes of the loads at the secondary suspensions, the traction-rod
points and the bar supports: the closed-form static deflection of the free beam under a unit
force or moment with inertia relief, minus what the kept modes already hold (MacNeal–Rubin).
Of the pool of such shapes (one per load), the combinations kept are those the vehicle
uses: the leading singular directions of their strain-energy-weighted participation in the
vehicle's modes below 30 Hz, computed with the whole pool (:func:`select_corrections`).
The bars, held at both ends, get a Craig–Bampton basis: the interface shapes (cubics in x:
rigid modes plus two) and clamped–clamped modes.

Every added shape is made mass-orthogonal to the rigid modes and to the shapes before it,
and each group is diagonalised (K φ = λ M φ within the group), so the mass matrix is
diagonal: rigid bounce and pitch stay the first two coordinates (the vehicle's Jc applies
to pitch), and the matrices are as well conditioned as a modal basis's. Damping is
Kelvin–Voigt, η × stiffness, η = cmc/kmc (body) or cm/km (bars), as in the modal basis.
Lengths in m, ρ in kg/m, EI in N m².
"""

from __future__ import annotations

import math
from functools import lru_cache
from itertools import pairwise

import numpy as np
import scipy.linalg as sla

from carriage.beam import FreeFreeModes, free_free_roots
from carriage.validate import integer, positive

from .assembly import assemble
from .basis import MatrixBasis
from .feshapes import FEShapes

LOAD_KINDS = ("force", "moment")
DEFAULT_BAND_HZ = 30.0  # the selection's band: modes below it must be right (docs/model.md §7.5)


# --- raw shape functions -----------------------------------------------------------------
def static_shape(length: float, kind: str, a: float, x, order: int = 0) -> np.ndarray:
    """Deflection (``order`` 0), slope (1) or curvature (2) × EI of the free beam under a
    unit force or moment at ``a``, balanced by rigid-body inertia (inertia relief), (len(x),).

    EI w'''' = δ(x−a) − 1/L − 12 (a − L/2)(x − L/2)/L³ (force); −δ'(x−a) − 12 (x − L/2)/L³
    (moment, conjugate to the slope w'). Fixed here by w(0) = w'(0) = 0; the rigid part is
    removed later by mass-orthogonalisation.
    """
    L = float(length)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    r = np.clip(x - a, 0.0, None)
    if kind == "force":
        c0, c1 = -1.0 / L, -12.0 * (a - 0.5 * L) / L**3
        point = (r**3 / 6, r**2 / 2, r)[order]
    elif kind == "moment":
        c0, c1 = 0.0, -12.0 / L**3
        point = (-(r**2) / 2, -r, -(x > a).astype(float))[order]
    else:
        raise ValueError(f"load kind = {kind!r} must be one of {LOAD_KINDS}")
    uniform = (x**4 / 24, x**3 / 6, x**2 / 2)[order]
    linear = (x**5 / 120 - L * x**4 / 48, x**4 / 24 - L * x**3 / 12, x**3 / 6 - L * x**2 / 4)[order]
    return point + c0 * uniform + c1 * linear


def static_shapes(length: float, loads, x, order: int = 0) -> np.ndarray:
    """:func:`static_shape` of every (kind, a) of ``loads`` at once, (len(x), len(loads))."""
    L = float(length)
    x = np.atleast_1d(np.asarray(x, dtype=float))[:, None]
    for kind, _ in loads:
        if kind not in LOAD_KINDS:
            raise ValueError(f"load kind = {kind!r} must be one of {LOAD_KINDS}")
    force = np.array([kind == "force" for kind, _ in loads])
    a = np.array([float(p) for _, p in loads])
    r = np.clip(x - a, 0.0, None)
    point = np.where(force, (r**3 / 6, r**2 / 2, r)[order], (-(r**2) / 2, -r, -(x > a).astype(float))[order])
    c0 = np.where(force, -1.0 / L, 0.0)
    c1 = np.where(force, -12.0 * (a - 0.5 * L) / L**3, -12.0 / L**3)
    uniform = (x**4 / 24, x**3 / 6, x**2 / 2)[order]
    linear = (x**5 / 120 - L * x**4 / 48, x**4 / 24 - L * x**3 / 12, x**3 / 6 - L * x**2 / 4)[order]
    return point + c0 * uniform + c1 * linear


def clamped_modes(length: float, n: int, x, order: int = 0) -> np.ndarray:
    """Clamped–clamped bending modes (order-th derivative), (len(x), n).

    φ = cosh βx − cos βx − σ (sinh βx − sin βx), σ = (cosh βl − cos βl)/(sinh βl − sin βl),
    βl the roots of cos βl cosh βl = 1; hyperbolic parts in decaying exponentials.
    """
    bl = free_free_roots(n)
    beta = bl / length
    x = np.atleast_1d(np.asarray(x, dtype=float))[:, None]
    den = np.sinh(bl) - np.sin(bl)
    one_minus_sigma = (np.cos(bl) - np.sin(bl) - np.exp(-bl)) / den  # 1 − σ without cancellation
    sigma = 1.0 - one_minus_sigma
    bx = beta * x
    s, c = np.sin(bx), np.cos(bx)
    # cosh − σ sinh = ½[(1−σ) e^{βx} + (1+σ) e^{−βx}], sinh − σ cosh = ½[(1−σ) e^{βx} − (1+σ) e^{−βx}]
    g, d = 0.5 * one_minus_sigma * np.exp(bx), 0.5 * (1.0 + sigma) * np.exp(-bx)
    hyp = (g + d, g - d, g + d, g - d)[order]
    trig = (-c + sigma * s, s + sigma * c, c - sigma * s, -s - sigma * c)[order]
    return beta**order * (hyp + trig)


class RawShapes:
    """Columns of raw functions on [0, l]: rigid 1 and x − l/2, then ``free_modes``
    free-free modes, ``clamped`` clamped–clamped modes, (``cubic``) (x/l)² and (x/l)³, and
    the static shapes of ``loads`` ((kind, position) pairs), in that order."""

    def __init__(self, length, free_modes=0, clamped=0, cubic=False, loads=()):
        self.length = float(length)
        self.ff = FreeFreeModes(length, free_modes) if free_modes else None
        self.n_clamped = int(clamped)
        self.cubic = bool(cubic)
        self.loads = tuple((str(k), float(a)) for k, a in loads)
        for kind, a in self.loads:
            if kind not in LOAD_KINDS or not 0.0 <= a <= self.length:
                raise ValueError(f"load ({kind!r}, {a!r}) must be a kind in {LOAD_KINDS} at a "
                                 f"position in [0, {self.length}] m")
        n_ff = self.ff.n if self.ff is not None else 0
        edges = np.cumsum([2, n_ff, self.n_clamped, 2 * self.cubic, len(self.loads)])
        self.slices = {name: slice(a, b) for name, a, b in
                       zip(("free", "clamped", "cubic", "loads"), edges[:-1], edges[1:])}
        self.width = int(edges[-1])

    def columns(self, name: str) -> np.ndarray:
        """(width, k) selection of the raw columns of one family."""
        return np.eye(self.width)[:, self.slices[name]]

    @property
    def wavenumber(self) -> float:
        """The highest mode's wavenumber [1/m] (free-free α_n or clamped β_n; 0 without modes)."""
        k = [self.ff.alpha[-1]] if self.ff is not None else []
        if self.n_clamped:
            k.append(free_free_roots(self.n_clamped)[-1] / self.length)
        return float(max(k, default=0.0))

    def matrices(self, rho: float, EI: float):
        """(M, K) of the raw columns, ∫ρ ΦᵀΦ dx and ∫EI Φ''ᵀΦ'' dx, by Gauss–Legendre quadrature
        split at the loads' kinks and fine enough for the highest mode (:func:`_quadrature`)."""
        xq, wq = _quadrature(self.length, [a for _, a in self.loads], wavenumber=self.wavenumber)
        F0, F2 = self(xq, 0), self(xq, 2)
        return rho * (F0.T * wq) @ F0, EI * (F2.T * wq) @ F2

    def __call__(self, x, order: int) -> np.ndarray:
        L = self.length
        x = np.atleast_1d(np.asarray(x, dtype=float))
        one, zero = np.ones_like(x), np.zeros_like(x)
        cols = [(one, zero, zero)[order][:, None], (x - 0.5 * L, one, zero)[order][:, None]]
        if self.ff is not None:
            cols.append(self.ff._eval(x, order))
        if self.n_clamped:
            cols.append(clamped_modes(L, self.n_clamped, x, order))
        if self.cubic:
            u = x / L
            cols.append(np.column_stack([(u**2, 2 * u / L, 2 * one / L**2)[order],
                                         (u**3, 3 * u**2 / L, 6 * u / L**2)[order]]))
        if self.loads:  # scaled by 1/L³: O(1) columns
            cols.append(static_shapes(L, self.loads, x, order) / L**3)
        return np.hstack(cols)


@lru_cache(maxsize=4)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Points and weights of the n-point Gauss–Legendre rule on [−1, 1] (read-only arrays)."""
    xg, wg = np.polynomial.legendre.leggauss(n)
    xg.setflags(write=False)
    wg.setflags(write=False)
    return xg, wg


PANEL_PHASE = 24.0
"""[rad] the most a quadrature panel spans of the highest mode's phase αx: products of two modes
then turn through at most 48 rad (7.6 periods) on a panel, which its 48 Gauss points integrate to
round-off. With one panel per interval some tens of modes were not resolved: the estimates'
reference of the paper's vehicle with 80 body and bar modes had body pitch at 0.64 Hz (1.52 Hz)."""


def _quadrature(length: float, breaks, per_interval: int = 48, wavenumber: float = 0.0):
    """Gauss–Legendre points and weights on [0, l], split at the breakpoints (kinks), each interval
    into panels spanning at most PANEL_PHASE of the phase αx of a mode of ``wavenumber`` α [1/m]
    (one panel per interval for the few modes of the usual bases)."""
    knots = np.unique(np.clip(np.concatenate([[0.0, length], np.asarray(breaks, float)]), 0, length))
    xg, wg = gauss_legendre(per_interval)
    xs, ws = [], []
    for a, b in zip(knots[:-1], knots[1:]):
        if b - a > 1e-12 * length:
            for p, q in pairwise(np.linspace(a, b, max(1, math.ceil(wavenumber * (b - a) / PANEL_PHASE)) + 1)):
                xs.append(p + 0.5 * (q - p) * (xg + 1))
                ws.append(0.5 * (q - p) * wg)
    return np.concatenate(xs), np.concatenate(ws)


def _group_ritz(T: np.ndarray, M: np.ndarray, K: np.ndarray, rtol: float = 1e-10) -> np.ndarray:
    """Columns spanning T's range, M-orthonormal and K-diagonal, by ascending K/M ratio.

    Directions with mass below rtol × the largest (linearly dependent ones) are dropped.
    """
    s, U = np.linalg.eigh(T.T @ M @ T)
    keep = s > rtol * s.max()
    W = T @ (U[:, keep] / np.sqrt(s[keep]))
    _, V = np.linalg.eigh(W.T @ K @ W)
    return W @ V


class EnrichedBasis(MatrixBasis):
    """Rigid bounce and pitch plus groups of added shapes of a uniform beam.

    groups: list of (kind, T) with T (raw.width, k) combinations of the raw columns; each
    group is made mass-orthogonal to everything before it, then diagonalised within itself
    (linearly dependent directions dropped), every coordinate scaled to modal mass ρl.
    pitch_inertia [kg m²] replaces ρl³/12; eta [s]: damping = η × stiffness; scale
    {coordinate: (mass factor, stiffness factor)} multiplies diagonal entries (table values
    of a mode: table over integrated value, whatever the shape's normalisation).
    Interface :class:`reduced.basis.Basis`.
    """

    def __init__(self, raw: RawShapes, rho: float, EI: float, groups, *, pitch_inertia=None,
                 eta=0.0, prefix="", scale=None):
        positive("line density rho", rho, "kg/m")
        positive("bending stiffness EI", EI, "N m²")
        self.raw, self.rho, self.EI, self.eta, self.prefix = raw, float(rho), float(EI), float(eta), prefix
        L = raw.length
        Mraw, Kraw = raw.matrices(rho, EI)
        cols, kinds = [np.eye(raw.width)[:, :2]], ["bounce", "pitch"]
        for name, T in groups:
            prev = np.hstack(cols)
            T = T - prev @ np.linalg.solve(prev.T @ Mraw @ prev, prev.T @ Mraw @ T)
            if T.shape[1] == 0:
                continue
            G = _group_ritz(T, Mraw, Kraw) * np.sqrt(rho * L)
            cols.append(G)
            kinds += [f"{name} {i + 1}" for i in range(G.shape[1])]
        self.T = np.hstack(cols)
        self._kinds = tuple(kinds)
        M = self.T.T @ Mraw @ self.T
        K = self.T.T @ Kraw @ self.T
        K[:2, :] = K[:, :2] = 0.0  # rigid modes: strain-free exactly
        self._M = np.diag(np.diag(M))  # mass-orthogonal by construction: drop round-off
        self._K = 0.5 * (K + K.T)
        if pitch_inertia is not None:
            self._M[1, 1] = float(pitch_inertia)
        for i, (fm, fk) in (scale or {}).items():
            self._M[i, i] *= fm
            self._K[i, i] *= fk
        self.selection = None  # set by the vehicle builders: how the corrections were chosen

    @property
    def length(self) -> float:
        return self.raw.length

    @property
    def size(self) -> int:
        return self.T.shape[1]

    @property
    def kinds(self) -> tuple[str, ...]:
        return self._kinds

    @property
    def labels(self) -> tuple[str, ...]:
        p = self.prefix
        return (f"z{p}", f"θ{p}") + tuple(f"T{p}{i + 1}" for i in range(self.size - 2))

    def _check_x(self, x):
        x = np.atleast_1d(np.asarray(x, dtype=float))
        L = self.length
        if np.any(~np.isfinite(x)) or np.any(x < -1e-9 * L) or np.any(x > L * (1 + 1e-9)):
            raise ValueError(f"positions x must lie on the beam, [0, {L}] m")
        return x

    def _eval(self, x, order: int) -> np.ndarray:
        return self.raw(self._check_x(x), order) @ self.T


# --- the vehicle's bases ------------------------------------------------------------------
def body_loads(vehicle) -> tuple[tuple[str, float], ...]:
    """Loads on the body, (kind, xc): force and moment at lc1, lc2 (secondary suspension,
    traction rods); with bars, moment at l1, l2 (ABB axial spring, fastening rotation); with
    bar coordinates, force at l1, l2 (fastening vertical)."""
    c = vehicle.carriage
    loads = [("force", c.lc1), ("force", c.lc2), ("moment", c.lc1), ("moment", c.lc2)]
    if vehicle.variant.value != "none":
        b = vehicle.bars
        loads += [("moment", b.l1), ("moment", b.l2)]
        if vehicle.variant.has_bar_dofs:
            loads += [("force", b.l1), ("force", b.l2)]
    return tuple(loads)


def body_candidates(vehicle, modes: int = 2) -> EnrichedBasis:
    """The body's rigid modes, ``modes`` free-free modes and the residual-flexibility shapes
    of every load of :func:`body_loads` (the pool the corrections are chosen from)."""
    modes = integer("body free-free modes", modes, 1)
    c = vehicle.carriage
    if c.shear_stiffness is None:
        raw = RawShapes(c.lc, free_modes=modes, loads=body_loads(vehicle))
    else:  # the Timoshenko body: its modes and static shapes (with shear deflection) on a fine mesh
        raw = FEShapes(c.lc, c.rho_c, c.EcIc, c.shear_stiffness, c.rotary_inertia, free_modes=modes,
                       loads=body_loads(vehicle))
    return _body(vehicle, raw, raw.columns("loads"))


def _body(vehicle, raw, corrections) -> EnrichedBasis:
    c = vehicle.carriage
    scale = None
    if vehicle.modal_values == "table":  # the tables' first mode, as in the modal basis
        m, k, _ = vehicle.body_modal(1)
        ff = vehicle.body_modes(1)
        scale = {2: (m[0] / ff.modal_mass(c.rho_c)[0], k[0] / ff.modal_stiffness(c.EcIc)[0])}
    groups = [("bending", raw.columns("free")), ("correction", corrections)]
    return EnrichedBasis(raw, c.rho_c, c.EcIc, groups, pitch_inertia=vehicle.Jc,
                         eta=vehicle.body_eta, prefix="c", scale=scale)


def bar_craig_bampton(vehicle, clamped: int = 2) -> EnrichedBasis:
    """Craig–Bampton basis of the bar pair, the two ends as interface: rigid modes, the two
    further interface shapes (static deflections under end loads: the cubics) and
    ``clamped`` clamped–clamped modes. Twice one bar's mass and stiffness; modal values are
    integrated (the tables hold free-free values)."""
    clamped = integer("bar clamped modes", clamped, 0)
    b = vehicle.bars
    if b.shear_stiffness is None:
        raw = RawShapes(b.l, clamped=clamped, cubic=True)
    else:  # Timoshenko bars: clamped modes and the four end shapes (two beyond the rigid ones) on a mesh
        raw = FEShapes(b.l, 2 * b.rho, 2 * b.EI, 2 * b.shear_stiffness, 2 * (b.rotary_inertia or 0.0),
                       clamped=clamped, interface=True)
    groups = [("clamped", raw.columns("clamped")), ("correction", raw.columns("cubic"))]
    return EnrichedBasis(raw, 2 * b.rho, 2 * b.EI, groups, pitch_inertia=2 * b.J, eta=vehicle.bar_eta)


def select_corrections(vehicle, candidates: EnrichedBasis, bars, count: int,
                       band_hz: float = DEFAULT_BAND_HZ):
    """The ``count`` combinations of the candidate corrections that the vehicle uses most.

    The vehicle is assembled with the full pool (``candidates``, ``bars``); in each of its
    undamped modes below ``band_hz`` (mass-normalised) the correction coordinates are
    weighted by √(stiffness) so that their squares are strain energy; the leading left
    singular vectors of that (corrections × modes) array are the kept directions.
    Returns (T (raw.width, count) raw-column combinations, singular values / largest).
    """
    model = assemble(vehicle, candidates, bars)
    w2, phi = sla.eigh(model.K, model.M)
    keep = np.sqrt(np.clip(w2, 0.0, None)) < 2 * np.pi * band_hz
    kinds = candidates.kinds
    ic = np.array([i for i, k in enumerate(kinds) if k.startswith("correction")], dtype=int)
    count = integer("corrections", count, 0, ic.size)
    kappa = np.diag(candidates.stiffness_matrix())[ic]
    Y = np.sqrt(kappa)[:, None] * phi[ic][:, keep]
    U, S, _ = np.linalg.svd(Y, full_matrices=False)
    D = U[:, :count] / np.sqrt(kappa)[:, None]
    return candidates.T[:, ic] @ D, S / (S[0] if S.size and S[0] > 0 else 1.0)


def enriched_counts(vehicle, body_modes=None, bar_modes=None, corrections=None) -> tuple[int, int, int]:
    """Validated (body_modes, bar_modes, corrections) of :func:`enriched_bases`, defaults
    filled in; ValueError naming the parameter. Checked for every variant (bar_modes too)
    before any work; corrections at most one per load of :func:`body_loads`."""
    nm = integer("body_modes", 2 if body_modes is None else body_modes, 1)
    nc = integer("bar_modes", 2 if bar_modes is None else bar_modes, 0)
    default = 2 if vehicle.variant.has_bar_dofs else 1
    r = integer("corrections", default if corrections is None else corrections, 0, len(body_loads(vehicle)))
    return nm, nc, r


def enriched_bases(vehicle, body_modes=None, bar_modes=None, corrections=None,
                   band_hz: float = DEFAULT_BAND_HZ):
    """(body, bars) enriched bases of ``vehicle`` (bars None without bar coordinates).

    body_modes: free-free body modes (default 2: those below 30 Hz); bar_modes: clamped
    bar modes (default 2); corrections: body correction shapes (default 1 without bar
    coordinates, 2 with). Sizes by default: 9 DOF without bar coordinates, 16 with.
    """
    nm, nc, r = enriched_counts(vehicle, body_modes, bar_modes, corrections)
    positive("band_hz", band_hz, "Hz")
    bars = bar_craig_bampton(vehicle, nc) if vehicle.variant.has_bar_dofs else None
    pool = body_candidates(vehicle, nm)
    T, weights = select_corrections(vehicle, pool, bars, r, band_hz)
    body = _body(vehicle, pool.raw, T)
    body.selection = {"loads": pool.raw.loads, "weights": weights, "band_hz": float(band_hz)}
    return body, bars
