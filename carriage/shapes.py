"""Mode shapes of any :class:`~carriage.linear.LinearModel` along its beams.

For a mode φ (a column of :class:`~carriage.modes.Modes`), the vertical displacement, slope
and curvature along the body (xc ∈ [0, lc]) and, with bar coordinates, along the bars
(x ∈ [0, l]) come from :meth:`LinearModel.beam_rows` (order 0, 1, 2): analytic derivatives of
the reduced model's bases, and of the full model's cubic Hermite (ANCF) elements — whose
curvature is linear within an element and jumps at the nodes. With the bars attached, the
full model's body curvature jumps at the supports (the bars act through concentrated
moments there); a smooth free-free mode cannot draw such a jump.

Every shape is scaled the same way, whatever the model, so that shapes of two models can be
overlaid and subtracted (:func:`normalise`): complex (damped) shapes rotated to real by their
largest sampled displacement, then unit max |displacement| over the sampled points of the
beams (body and bars), sign so that the body centre moves up (where it is at a node: the
body's front end, then the bar centre, then the bars' front end). Displacement is then
dimensionless, slope in 1/m, curvature in 1/m².
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .linear import LinearModel
from .modes import Modes
from .validate import integer

QUANTITIES = ("displacement", "slope", "curvature")
UNITS = {"displacement": "-", "slope": "1/m", "curvature": "1/m²"}  # of a shape of unit max |displacement|
SIDE = 1e-9  # one-sided values are taken SIDE × the beam's length beside a point
SIGN_FRACTION = 0.05  # a sign reference must move by at least this fraction of the max


def beam_grid(model: LinearModel, part: str = "body", points: int = 133, breaks=None) -> np.ndarray:
    """Positions [m] along ``part`` ("body": xc, "bars": x): ``points`` uniform ones and every
    break, each interior break twice (SIDE × length before and after it), so that a jump of
    the curvature there is drawn as one. Breaks (None): the attachment points of the
    geometry (suspensions lc1, lc2, supports l1, l2 and the centre for the body; the centre
    for the bars) and the model's mesh nodes when it states them (``info["body_nodes"]``,
    ``info["bar_nodes"]``)."""
    points = integer("points", points, 2)
    if part not in ("body", "bars"):
        raise ValueError(f"part = {part!r} must be 'body' or 'bars'")
    g = model.geometry
    if part == "bars" and not model.has_bars:
        raise ValueError(f"part = 'bars' needs bar coordinates; {model.name} has none")
    length = float(g["lc"] if part == "body" else g["l"])
    if breaks is None:
        keys = ("lc1", "lc2", "l1", "l2") if part == "body" else ()
        breaks = [g[k] for k in keys if k in g] + [0.5 * length]
        nodes = model.info.get("body_nodes" if part == "body" else "bar_nodes")
        if nodes is not None:
            breaks += list(np.asarray(nodes, dtype=float))
    b = np.asarray(breaks, dtype=float).ravel()
    if not np.all(np.isfinite(b)) or np.any(b < 0) or np.any(b > length):
        raise ValueError(f"breaks = {breaks!r} must lie on the {part}, in [0, {length:g}] m")
    d = SIDE * length
    inner = np.unique(b[(b > d) & (b < length - d)])
    u = np.linspace(0.0, length, points)
    if inner.size:  # uniform points within 2 SIDE of a break would crowd its two sides
        u = u[np.all(np.abs(u[:, None] - inner[None, :]) > 2 * d, axis=1)]
    return np.sort(np.concatenate([u, inner - d, inner + d]))


@dataclass(frozen=True)
class BeamShape:
    """One beam's shape: positions x (m,) [m] and displacement [-], slope [1/m], curvature
    [1/m²] there (each (m,)), scaled as described in the module's docstring."""

    part: str
    x: np.ndarray
    displacement: np.ndarray
    slope: np.ndarray
    curvature: np.ndarray

    def quantity(self, name: str) -> np.ndarray:
        if name not in QUANTITIES:
            raise ValueError(f"quantity = {name!r} must be one of {QUANTITIES}")
        return getattr(self, name)

    def as_dict(self) -> dict:
        return {"part": self.part, "x_m": self.x.tolist(),
                **{q: getattr(self, q).tolist() for q in QUANTITIES}}


@dataclass(frozen=True)
class ModeShape:
    """A mode of ``model`` along its beams: label, frequency [Hz], damping ratio, body and
    bars (None without bar coordinates) as :class:`BeamShape`, and ``factor``, the complex
    number that scaled the mode (shape = Re(factor · rows @ φ))."""

    model: str
    label: str
    frequency_hz: float
    damping_ratio: float
    body: BeamShape
    bars: BeamShape | None
    factor: complex

    def as_dict(self) -> dict:
        return {"model": self.model, "label": self.label, "frequency_hz": self.frequency_hz,
                "damping_ratio": self.damping_ratio, "body": self.body.as_dict(),
                "bars": None if self.bars is None else self.bars.as_dict()}


def _samples(model: LinearModel, phi: np.ndarray, body_x, bar_x, order: int = 0):
    body = model.beam_rows("body", body_x, order) @ phi
    bars = None if bar_x is None else model.beam_rows("bars", bar_x, order) @ phi
    return body, bars


def normalise(model: LinearModel, phi, body_x=None, bar_x=None) -> complex:
    """The factor c that scales mode φ (n,) of ``model`` for display: Re(c · rows @ φ) is real
    when φ is (rotated by the phase of the largest sampled displacement), has unit max
    |displacement| over the samples of body and bars, and moves the body centre up (at a node
    of the body centre: the body's front end xc = lc, then the bar centre, then the bars'
    front end — the first that moves by SIGN_FRACTION of the max)."""
    phi = np.asarray(phi)
    if phi.shape != (model.n,):
        raise ValueError(f"mode shape of shape {phi.shape} must be ({model.n},): one value per coordinate")
    body_x = beam_grid(model, "body") if body_x is None else np.asarray(body_x, dtype=float)
    if bar_x is None and model.has_bars:
        bar_x = beam_grid(model, "bars")
    u_body, u_bars = _samples(model, phi, body_x, bar_x)
    u = u_body if u_bars is None else np.concatenate([u_body, u_bars])
    big = u[np.argmax(np.abs(u))]
    if big == 0:
        raise ValueError(f"the mode does not move {model.name}'s beams: no shape to scale")
    c = np.conj(big) / abs(big)
    c /= np.max(np.abs(np.real(c * u)))
    g = model.geometry
    refs = [("body", 0.5 * g["lc"]), ("body", g["lc"])]
    if model.has_bars:
        refs += [("bars", 0.5 * g["l"]), ("bars", g["l"])]
    for part, x in refs:
        r = np.real(c * (model.beam_rows(part, [x]) @ phi)[0])
        if abs(r) >= SIGN_FRACTION:
            return complex(c if r > 0 else -c)
    return complex(c)


def mode_shape(model: LinearModel, modes: Modes, index: int, *, body_x=None, bar_x=None) -> ModeShape:
    """Mode ``index`` of ``modes`` (undamped or damped modes of ``model``) along the beams, on
    the grids body_x, bar_x [m] (None: :func:`beam_grid`), scaled by :func:`normalise`."""
    index = integer("mode index", index, 0, len(modes) - 1)
    body_x = beam_grid(model, "body") if body_x is None else np.asarray(body_x, dtype=float)
    if model.has_bars:
        bar_x = beam_grid(model, "bars") if bar_x is None else np.asarray(bar_x, dtype=float)
    else:
        bar_x = None
    phi = modes.shapes[:, index]
    c = normalise(model, phi, body_x, bar_x)
    parts = {}
    for part, x in (("body", body_x), ("bars", bar_x)):
        if x is None:
            parts[part] = None
            continue
        q = [np.real(c * (model.beam_rows(part, x, order) @ phi)) for order in range(3)]
        parts[part] = BeamShape(part, x, *q)
    return ModeShape(model.name, modes.labels[index], float(modes.frequency_hz[index]),
                     float(modes.damping_ratio[index]), parts["body"], parts["bars"], c)


def mode_shapes(model: LinearModel, modes: Modes, indices=None, **grids) -> list[ModeShape]:
    """:func:`mode_shape` of each of ``indices`` (None: every mode of ``modes``)."""
    indices = range(len(modes)) if indices is None else indices
    return [mode_shape(model, modes, i, **grids) for i in indices]


def one_sided(model: LinearModel, phi, part: str, x, order: int = 2, factor: complex = 1.0):
    """(before, after): Re(factor · rows @ φ) of ``order`` (2: curvature) SIDE × length before
    and after each position x [m] along ``part`` (clipped to the beam) — equal where the
    quantity is continuous, different where it jumps (the full model's curvature at a node
    that carries a concentrated moment)."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    length = model.geometry["lc" if part == "body" else "l"]
    d = SIDE * length
    phi = np.asarray(phi)
    before = np.real(factor * (model.beam_rows(part, np.clip(x - d, 0, length), order) @ phi))
    after = np.real(factor * (model.beam_rows(part, np.clip(x + d, 0, length), order) @ phi))
    return before, after


def support_curvature(model: LinearModel, phi, factor: complex = 1.0) -> dict:
    """Body curvature [1/m² per unit of φ's scale] just inside and just outside the bar
    supports l1, l2 (the span between them is inside), and the ratio outside / inside at each.
    ValueError for a model without supports (variant without ABBs)."""
    g = model.geometry
    if "l1" not in g:
        raise ValueError(f"{model.name} has no bar supports (geometry without l1, l2)")
    before, after = one_sided(model, phi, "body", [g["l2"], g["l1"]], 2, factor)
    inside = np.array([after[0], before[1]])  # l2: after it is inside; l1: before it
    outside = np.array([before[0], after[1]])
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = outside / inside
    return {"positions_m": [g["l2"], g["l1"]], "inside": inside.tolist(), "outside": outside.tolist(),
            "ratio_outside_inside": ratio.tolist()}
