"""The reference model of the reduced models' error estimates (docs/model.md §2.10).

A reduced model's error against the full model is estimated without the full model, from a
richer reduced model of the same vehicle (a hierarchical estimate): the enriched basis with
every body correction shape of the attachment loads (:func:`reduced.enriched.body_loads`),
at least :data:`BODY_MODES` free-free body modes and :data:`BAR_MODES` clamped bar modes
(26 DOF for the new ABB model, against the full model's ~140), plus the one physical
difference from the full model that the reduced models leave out and that is not small: the
bars' longitudinal inertia (:func:`bar_axial_mass`). The estimate itself (the comparison of
a model with this reference) is carriage.error_estimate's.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from carriage.linear import LinearModel
from carriage.parameters import Vehicle

from .assembly import assemble
from .enriched import bar_craig_bampton, body_candidates

BODY_MODES = 4
"""Free-free body modes of the reference (the body's fourth is at ~60 Hz, twice the band)."""
BAR_MODES = 4
"""Clamped–clamped bar modes of the reference."""


def bar_axial_mass(vehicle: Vehicle, model: LinearModel) -> np.ndarray:
    """(n, n) [kg …]: the bars' longitudinal inertia on ``model``'s coordinates.

    The supports' lower ends, h below the body's axis at l1 and l2, move along x by
    u1,2 = h φc'(l1,2) (sign immaterial: the energy is quadratic). Quasi-statically (the bars'
    axial modes lie in the kHz) the bar pair translates by ū = (u1 + u2)/2 and stretches by
    s = (u1 − u2) K/(K + 2) (the rod in series with its two fastenings kx = K k each; s = u1 − u2
    for K = ∞); a rod of mass 2m with a linear axial field has kinetic energy
    ½ (2m/3)(b1² + b1 b2 + b2²) ω² with end displacements b1,2 = ū ± s/2, hence
    ΔM = 2m gᵀg + (2m/12) dᵀd, g = h(φ'(l1) + φ'(l2))/2, d = h(φ'(l1) − φ'(l2)) K/(K + 2).
    Zero without bar coordinates (the ABBs–spring bars have no mass)."""
    n = model.n
    if not vehicle.variant.has_bar_dofs:
        return np.zeros((n, n))
    b = vehicle.bars
    s1, s2 = model.beam_rows("body", np.array([b.l1, b.l2]), order=1)
    K = vehicle.fastening.K
    share = 1.0 if math.isinf(K) else K / (K + 2.0)
    g = 0.5 * b.h * (s1 + s2)
    d = b.h * (s1 - s2) * share
    return 2.0 * b.m * np.outer(g, g) + (2.0 * b.m / 12.0) * np.outer(d, d)


def reference_model(vehicle: Vehicle, body_modes: int = BODY_MODES, bar_modes: int = BAR_MODES) -> LinearModel:
    """The estimates' reference model of ``vehicle`` (its own modelling choices): the enriched
    basis with max(body_modes, BODY_MODES) body modes, max(bar_modes, BAR_MODES) bar modes and
    every correction shape, with the bars' longitudinal inertia added to M."""
    if not isinstance(vehicle, Vehicle):
        raise ValueError(f"vehicle = {vehicle!r} must be a carriage.parameters.Vehicle")
    nb, nr = max(int(body_modes), BODY_MODES), max(int(bar_modes), BAR_MODES)
    # every correction shape kept: the enriched pool itself, no selection needed
    bars = bar_craig_bampton(vehicle, nr) if vehicle.variant.has_bar_dofs else None
    base = assemble(vehicle, body_candidates(vehicle, nb), bars)
    dM = bar_axial_mass(vehicle, base)
    M = base.M + dM
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        # after some hundred modes the correction shapes left over are round-off of their
        # orthogonalisation (the paper's vehicle: from ~150 body modes), scaled up to unit mass
        raise ValueError(f"body_modes = {body_modes!r}, bar_modes = {bar_modes!r}: the estimates' reference with "
                         f"{nb} body and {nr} bar modes is not resolved (its mass matrix is not positive definite): "
                         "no error estimate for so many modes") from None
    return replace(base, M=M, name=f"estimate reference ({base.n} DOF)", info={**base.info, "axial_mass": dM})
