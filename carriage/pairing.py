"""Pairing modes across models by the modal assurance criterion (MAC).

Shapes are compared on shared physical outputs, never on coordinates: vertical
displacements at points along the body, along the bars (when both models have them) and at
the two ends of each bogie's wheelbase. Any two :class:`~carriage.linear.LinearModel`
objects of the same vehicle can therefore be compared, whatever their coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from .linear import LinearModel
from .modes import Modes

BAND_HZ = 30.0
"""The harness's mode band [Hz]: modes are compared (and given error estimates) below it."""
PAIR_MARGIN = 1.5
"""A compared model's candidate partners lie below PAIR_MARGIN × band."""
MIN_MAC = 0.8
"""A mode and its partner are the same physical mode at MAC ≥ this: the gate's value
(validation/thresholds.toml [pairing] min_mac, which the harness reads; a test keeps them equal)."""
BODY_POINTS = 27  # points along the body: resolves bending shapes up to ~10 half-waves
BAR_POINTS = 9


def observation_rows(model: LinearModel, with_bars: bool = True) -> np.ndarray:
    """(p, n) rows of the shared outputs [m]: body points, bar points, bogie wheelbase ends."""
    g = model.geometry
    rows = [model.body_rows(np.linspace(0.0, g["lc"], BODY_POINTS))]
    if with_bars:
        if not model.has_bars:
            raise ValueError(f"with_bars = True but model {model.name!r} has no bar coordinates")
        rows.append(model.bar_rows(np.linspace(0.0, g["l"], BAR_POINTS)))
    off = np.asarray(model.axle_offsets, dtype=float)
    ab = 0.5 * (off[0] - off[1])
    br = model.bogie_rows  # (2, [bounce, pitch], n)
    for i in range(2):
        rows.append(np.stack([br[i, 0] + ab * br[i, 1], br[i, 0] - ab * br[i, 1]]))
    return np.vstack(rows)


def mac_matrix(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """MAC_ij = |a_iᴴ b_j|² / (|a_i|² |b_j|²) of the columns of A (p, ka) and B (p, kb)."""
    A = np.asarray(A)
    B = np.asarray(B)
    num = np.abs(A.conj().T @ B) ** 2
    na = np.real(np.sum(A.conj() * A, axis=0))
    nb = np.real(np.sum(B.conj() * B, axis=0))
    den = np.outer(na, nb)
    return np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)


@dataclass(frozen=True)
class Pair:
    """Mode ``i`` of model A paired with mode ``j`` of model B."""

    i: int
    j: int
    mac: float
    label: str
    freq_a: float
    freq_b: float

    @property
    def rel_error(self) -> float:
        """f_a / f_b − 1 (B is the reference)."""
        return self.freq_a / self.freq_b - 1.0


def assign_modes(model_a: LinearModel, modes_a: Modes, model_b: LinearModel, modes_b: Modes, *, below_hz: float,
                 margin: float = 1.5) -> list[Pair]:
    """The assignment of modes of A to the modes of B below ``below_hz`` that maximises the total
    MAC (Hungarian method), candidates of A below margin·below_hz, whatever the MAC of each pair
    (:func:`pair_modes` keeps the pairs that are the same physical mode). Labels are B's; sorted
    by B's frequency."""
    if not below_hz > 0:
        raise ValueError(f"below_hz = {below_hz!r} must be > 0 Hz")
    bars = model_a.has_bars and model_b.has_bars
    ia = np.flatnonzero(modes_a.frequency_hz < margin * below_hz)
    ib = np.flatnonzero(modes_b.frequency_hz < below_hz)
    if ia.size == 0 or ib.size == 0:
        return []
    A = observation_rows(model_a, bars) @ modes_a.shapes[:, ia]
    B = observation_rows(model_b, bars) @ modes_b.shapes[:, ib]
    mac = mac_matrix(A, B)
    r, c = linear_sum_assignment(-mac)
    pairs = [Pair(int(ia[a]), int(ib[b]), float(mac[a, b]), modes_b.labels[ib[b]],
                  float(modes_a.frequency_hz[ia[a]]), float(modes_b.frequency_hz[ib[b]])) for a, b in zip(r, c)]
    return sorted(pairs, key=lambda p: p.freq_b)


def pair_modes(
    model_a: LinearModel,
    modes_a: Modes,
    model_b: LinearModel,
    modes_b: Modes,
    *,
    below_hz: float,
    min_mac: float,
    margin: float = 1.5,
) -> list[Pair]:
    """Pair the modes of B below ``below_hz`` with modes of A, by MAC.

    Candidates of A lie below margin·below_hz; the assignment maximises total MAC
    (Hungarian method, :func:`assign_modes`), and a pair is kept only with MAC ≥ ``min_mac``.
    Labels are B's. Returned sorted by B's frequency.
    """
    if not 0.0 < min_mac <= 1.0:
        raise ValueError(f"min_mac = {min_mac!r} must be in (0, 1]")
    return [p for p in assign_modes(model_a, modes_a, model_b, modes_b, below_hz=below_hz, margin=margin)
            if p.mac >= min_mac]


def unpaired(pairs: list[Pair], modes_b: Modes, below_hz: float) -> list[int]:
    """Indices of B's modes below ``below_hz`` that found no partner."""
    got = {p.j for p in pairs}
    return [int(j) for j in np.flatnonzero(modes_b.frequency_hz < below_hz) if j not in got]
