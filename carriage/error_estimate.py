"""A-posteriori error estimates of a model against a richer reference model (docs/model.md §2.10).

Hierarchical estimate: a quantity Q of the estimated model against the same quantity of the
reference (reduced.estimator.reference_model: a richer basis plus the bars' longitudinal
inertia) gives e_h = Q / Q_ref − 1; the error against the full model is
Q / Q_full − 1 = e_h + δ + e_h δ with δ = Q_ref / Q_full − 1, what the reference itself
misses. δ is bounded by a floor (body axial flexibility, mesh, the reference's own
truncation) plus the first-order size of the bars' longitudinal-inertia term ``a`` (the
term the reference adds; what of it the first-order treatment misses is of its own size):

    estimate = |e_h| + (1 + |e_h|) (floor + factor · a)

Every estimate is relative and positive. ``a`` of a mode is ½ φᵀΔMφ / φᵀMφ in the reference
(ΔM in its ``info["axial_mass"]``); the FRF and comfort estimates take ``a`` of the reference's
body bending mode (the mode the bars' inertia moves most; the largest of the paired modes' when
body bending has no partner), 0 without bars.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .linear import LinearModel
from .modes import Modes
from .pairing import BAND_HZ, MIN_MAC, PAIR_MARGIN, assign_modes

FLOORS = {"frequency": (1e-4, 1.0), "comfort": (1e-4, 1.0), "frf": (1e-3, 2.0)}
"""(floor, factor) of δ per quantity: the reference against the full model on a calibration
sample (16 Sobol points of the design space, seed 3, paper's vehicle) stayed below
(2.5e-5 … 2.5e-4) for the frequency of body bending, 2.7e-4 for the comfort index and 1.4e-3
for the FRF norm, each below floor + factor · a at every point (docs/model.md §2.10)."""
BENDING = "carriage body bending 1"
ESTIMATED_BASES = ("modal", "enriched")
"""The bases whose models carry an estimate: the truncated ones (``fe`` is the truncation-free
reference itself)."""


def combine(e_h, quantity: str, axial=0.0):
    """|e_h| + (1 + |e_h|)(floor + factor · axial) of :data:`FLOORS` [quantity]; NaN stays NaN."""
    floor, factor = FLOORS[quantity]
    e = np.abs(np.asarray(e_h, dtype=float))
    return e + (1.0 + e) * (floor + factor * float(axial))


def axial_share(reference: LinearModel, shape: np.ndarray) -> float:
    """½ φᵀΔMφ / φᵀMφ of a reference mode shape: the relative frequency shift the bars'
    longitudinal inertia makes to first order (0 when the reference holds no such term)."""
    dM = reference.info.get("axial_mass")
    if dM is None:
        return 0.0
    phi = np.real(shape)
    return 0.5 * float(phi @ dM @ phi) / float(phi @ reference.M @ phi)


@dataclass(frozen=True)
class ModeEstimate:
    """A mode of the estimated model (``index`` in its modes, ``hz``, ``label``) and its partner in
    the reference by the MAC assignment (``reference_hz``, ``mac``; ``paired``: MAC ≥ the minimum,
    the same physical mode). A mode whose shape the reference does not hold (MAC below the
    minimum) keeps the estimate from its assigned partner: the frequency error of a mode that
    has mixed with another is at least that large. None: no partner at all."""

    index: int
    label: str
    hz: float
    reference_hz: float | None
    mac: float | None
    paired: bool
    axial: float
    estimate: float | None

    def as_dict(self) -> dict:
        return {"label": self.label, "frequency_hz": self.hz, "reference_hz": self.reference_hz,
                "mac": self.mac, "paired": self.paired, "error_estimate": self.estimate}


def mode_estimates(model: LinearModel, modes: Modes, reference: LinearModel, ref_modes: Modes,
                   below_hz: float = BAND_HZ, min_mac: float = MIN_MAC) -> list[ModeEstimate]:
    """A :class:`ModeEstimate` for every mode of ``model`` below ``below_hz`` [Hz], assigned by MAC
    to the reference's modes below PAIR_MARGIN × below_hz (carriage.pairing)."""
    got = {p.j: p for p in assign_modes(reference, ref_modes, model, modes, below_hz=below_hz, margin=PAIR_MARGIN)}
    out = []
    for j in np.flatnonzero(modes.frequency_hz < below_hz):
        p = got.get(int(j))
        hz = float(modes.frequency_hz[j])
        if p is None or not (p.freq_a > 0 and math.isfinite(p.freq_a)):  # no partner, or a rigid-body one
            out.append(ModeEstimate(int(j), modes.labels[j], hz, None if p is None else p.freq_a,
                                    None if p is None else p.mac, False, math.nan, None))
            continue
        a = axial_share(reference, ref_modes.shapes[:, p.i])
        out.append(ModeEstimate(int(j), modes.labels[j], hz, p.freq_a, p.mac, p.mac >= min_mac, a,
                                float(combine(hz / p.freq_a - 1.0, "frequency", a))))
    return out


def reference_modes(reference: LinearModel, below_hz: float) -> Modes:
    """The reference's undamped modes below ``below_hz`` [Hz], unlabelled (the pairing takes the
    estimated model's labels; naming the reference's modes would cost more than the rest of it)."""
    w2, phi = reference.eigh()
    freq = np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)
    k = int(np.searchsorted(freq, below_hz))
    return Modes(freq[:k], np.zeros(k), phi[:, :k], ("",) * k, (), np.zeros((k, 0)))


def largest_axial(estimates) -> float:
    """The largest ``a`` of the paired modes of :func:`mode_estimates` (0 if none)."""
    return max((m.axial for m in estimates if m.estimate is not None), default=0.0)


def bending(estimates, index: int | None = None) -> ModeEstimate | None:
    """Body bending 1 among :func:`mode_estimates`: the mode at ``index`` of the model's modes
    (the one the full model's pairing names), else the one labelled BENDING; None without it."""
    if index is None:
        index = next((m.index for m in estimates if m.label == BENDING), None)
    return next((m for m in estimates if m.index == index), None)


def bending_axial(estimates, index: int | None = None) -> float:
    """``a`` of the FRF and comfort estimates: body bending 1's (:func:`bending`), the largest of
    the paired modes' when body bending has no estimate (module docstring)."""
    bend = bending(estimates, index)
    return largest_axial(estimates) if bend is None or bend.estimate is None else bend.axial


def frf_estimate(h: np.ndarray, h_ref: np.ndarray, axial: float = 0.0, weight: np.ndarray | None = None) -> np.ndarray:
    """Estimate of ‖H − H_full‖₂ / ‖H_full‖₂ over the frequency axis (axis −2 of (…, nf, p)) from
    the reference's FRF on the same grid: (…, p)."""
    w = 1.0 if weight is None else np.asarray(weight)[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        e = np.linalg.norm(w * (h - h_ref), axis=-2) / np.linalg.norm(w * h_ref, axis=-2)
    return combine(e, "frf", axial)


def comfort_estimate(n: np.ndarray, n_ref: np.ndarray, axial: float = 0.0) -> np.ndarray:
    """Estimate of |N / N_full − 1| from the reference's comfort index (NaN where N_ref = 0)."""
    n, n_ref = np.asarray(n, float), np.asarray(n_ref, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        e = np.where(n_ref > 0, n / np.where(n_ref > 0, n_ref, 1.0) - 1.0, np.nan)
    return combine(e, "comfort", axial)
