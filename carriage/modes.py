"""Undamped and damped modes of any :class:`~carriage.linear.LinearModel`, with labels.

A mode is labelled by the part that holds most of its kinetic energy (body, bars, a bogie)
and, within a beam, by the rigid or free-free bending shape that holds most of its
vertical-displacement energy ∫ρu² dx; bogie modes by bounce vs pitch energy and by the
relative phase of the two bogies.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from .beam import FreeFreeModes
from .linear import LinearModel
from .validate import positive

_PART_NAMES = {"body": "carriage body", "bars": "bars"}
_PROJECTION_MODES = 12  # free-free bending shapes used to name a beam's deformation


@dataclass(frozen=True)
class Modes:
    """Modes sorted by frequency.

    frequency_hz: (k,) undamped natural frequency (damped modes: |λ|/2π) [Hz];
    damping_ratio: (k,) −Re λ/|λ| (zeros for undamped modes);
    shapes: (n, k) mode shapes (complex for damped modes), each scaled to unit max |entry|;
    labels: (k,) physical names; energy: (k, parts) kinetic-energy shares of ``parts``;
    overdamped: number of real eigenvalue pairs left out (damped modes only).
    """

    frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    labels: tuple[str, ...]
    parts: tuple[str, ...]
    energy: np.ndarray
    overdamped: int = 0

    def __len__(self) -> int:
        return self.frequency_hz.size

    def find(self, label: str) -> int:
        """Index of the lowest mode whose label is ``label``."""
        for i, lab in enumerate(self.labels):
            if lab == label:
                return i
        raise KeyError(f"no mode labelled {label!r}; labels: {self.labels}")

    def as_records(self) -> list[dict]:
        return [
            {"frequency_hz": float(f), "damping_ratio": float(z), "label": lab}
            for f, z, lab in zip(self.frequency_hz, self.damping_ratio, self.labels)
        ]


def undamped_modes(model: LinearModel, below_hz: float | None = None) -> Modes:
    """Solutions of K φ = ω² M φ, sorted by frequency; only those below ``below_hz`` [Hz]
    when given (labelling the hundreds of high modes of a fine mesh costs seconds). Computed
    once per model and ``below_hz`` (:meth:`LinearModel.memo`)."""
    if below_hz is not None:
        below_hz = positive("below_hz", below_hz, "Hz")

    def compute():
        w2, phi = model.eigh()
        freq = np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)
        if below_hz is not None:
            k = int(np.searchsorted(freq, below_hz))
            freq, phi = freq[:k], phi[:, :k]
        return _finish(model, freq, np.zeros_like(freq), phi)

    return model.memo(("undamped modes", below_hz), compute)


def damped_modes(model: LinearModel) -> Modes:
    """Complex modes of the state-space form; one per conjugate pair (Im λ > 0).

    Real eigenvalues are overdamped motions with no frequency (here: stiffness-proportional
    damping on the high modes of a fine mesh, far above the band); they are left out and
    counted in ``Modes.overdamped`` (pairs).
    """
    lam, vec = model.eig()
    n = model.n
    oscillating = lam.imag > 1e-9 * np.maximum(np.abs(lam), 1.0)
    real = np.abs(lam.imag) <= 1e-9 * np.maximum(np.abs(lam), 1.0)
    lam_k, phi = lam[oscillating], vec[:n, oscillating]
    mag = np.abs(lam_k)
    out = _finish(model, mag / (2 * np.pi), -lam_k.real / mag, phi)
    return replace(out, overdamped=int(real.sum()) // 2)


def _finish(model, freq, zeta, phi) -> Modes:
    order = np.argsort(freq, kind="stable")
    freq, zeta, phi = freq[order], zeta[order], phi[:, order]
    # unit max |entry|, largest entry made real positive
    big = phi[np.argmax(np.abs(phi), axis=0), np.arange(phi.shape[1])]
    phi = phi / big[None, :]
    parts, energy = _part_energy(model, phi)
    labels = tuple(_label(model, phi[:, k], parts, energy[k]) for k in range(phi.shape[1]))
    return Modes(freq, zeta, phi, labels, parts, energy)


def _part_energy(model: LinearModel, phi: np.ndarray):
    parts = tuple(model.components)
    e = np.empty((phi.shape[1], len(parts)))
    for j, p in enumerate(parts):
        idx = model.components[p]
        Mp = model.M[np.ix_(idx, idx)]
        sub = phi[idx, :]
        e[:, j] = np.real(np.einsum("ik,ij,jk->k", sub.conj(), Mp, sub))
    total = e.sum(axis=1, keepdims=True)
    return parts, e / np.where(total > 0, total, 1.0)


@lru_cache(maxsize=16)
def _projection(length: float):
    """Quadrature points and weights on a beam of ``length`` [m], the rigid + free-free shapes
    there, and their norms ∫φ² dx (computed once per length)."""
    ff = FreeFreeModes(length, _PROJECTION_MODES)
    xg, wg = np.polynomial.legendre.leggauss(8 * _PROJECTION_MODES + 32)
    x, w = 0.5 * length * (xg + 1.0), 0.5 * length * wg
    basis = np.column_stack([np.ones_like(x), x - 0.5 * length, ff.shape(x)])
    return x, w, basis, w @ basis**2


def _beam_label(model: LinearModel, part: str, phi: np.ndarray) -> str:
    name = _PART_NAMES[part]
    length = model.geometry["lc" if part == "body" else "l"]
    rows = model.body_rows if part == "body" else model.bar_rows
    x, w, basis, norms = _projection(float(length))
    u = rows(x) @ phi
    phase = u[np.argmax(np.abs(u))]
    u = np.real(u * (np.conj(phase) / abs(phase))) if abs(phase) > 0 else np.real(u)
    coef = (w * u) @ basis / norms
    share = coef**2 * norms
    vertical = w @ u**2
    idx = model.components[part]
    kinetic = np.real(phi[idx].conj() @ model.M[np.ix_(idx, idx)] @ phi[idx]) / model.line_density[part]
    if kinetic > 0 and vertical < 0.5 * kinetic:
        return f"{name} axial"
    k = int(np.argmax(share))
    if share[k] < 0.5 * vertical:  # mostly beyond the projection basis
        return f"{name} bending >{_PROJECTION_MODES}"
    return f"{name} " + ("bounce", "pitch")[k] if k < 2 else f"{name} bending {k - 1}"


def _label(model: LinearModel, phi: np.ndarray, parts, energy) -> str:
    part = parts[int(np.argmax(energy))]
    if part in _PART_NAMES:
        return _beam_label(model, part, phi)
    # a bogie: bounce or pitch by energy, phase from the two bogies' dominant coordinate
    z = model.bogie_rows @ phi  # (2 bogies, [bounce, pitch])
    bounce_e = sum(abs(z[i, 0]) ** 2 for i in range(2)) * _bogie_mass(model)
    pitch_e = sum(abs(z[i, 1]) ** 2 for i in range(2)) * _bogie_inertia(model)
    kind = 0 if bounce_e >= pitch_e else 1
    a, b = z[0, kind], z[1, kind]
    phase = "in phase" if np.real(a * np.conj(b)) >= 0 else "anti-phase"
    return f"bogie {('bounce', 'pitch')[kind]} {phase}"


def _bogie_mass(model: LinearModel) -> float:
    r = model.bogie_rows[0, 0]
    return float(r @ model.M @ r)


def _bogie_inertia(model: LinearModel) -> float:
    r = model.bogie_rows[0, 1]
    return float(r @ model.M @ r)
