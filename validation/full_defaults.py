"""Studies behind the full model's defaults: mesh convergence, body axial stiffness, gravity.

Each returns plain records (dicts) for tables; benchmarks/bench_full.py prints them and the
tests check their conclusions. Frequencies in Hz.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from carriage.modes import undamped_modes

from models.builder import BODY_AXIAL_STIFFNESS, build_free_body
from models import build_linear

TRACKED = ("carriage body bending 1", "carriage body bending 2", "bars bounce", "bars pitch")


def free_free_body(vehicle, body_elements=None, n: int = 3, *, body_axial_stiffness=BODY_AXIAL_STIFFNESS):
    """The free-free body of the full model on its mesh: (frequencies (3 + n,), exact bending (n,)).

    The first three frequencies are the rigid-body modes (x, y, pitch); the exact values are the
    vehicle's own free–free bending frequencies: p_n = α_n² √(EI/ρ) of the uniform
    Euler–Bernoulli beam, or the Timoshenko beam's (carriage.timoshenko) where the body has shear.
    """
    c = vehicle.carriage
    _, mbs, _, _ = build_free_body(vehicle, body_elements, body_axial_stiffness=body_axial_stiffness)
    M, K, _ = mbs.ComputeLinearizedSystem()
    w2 = sla.eigh(K, M, eigvals_only=True)
    f = np.sqrt(np.abs(w2)) / (2 * np.pi)
    exact = vehicle.body_modes(n).frequencies(c.rho_c, c.EcIc) / (2 * np.pi)
    # the body's axial modes are far above (> 1 kHz): the lowest 3 + n are rigid and bending
    return f[: 3 + n], exact


def low_modes(model, fmax: float = 130.0):
    """carriage.modes' labelled undamped modes, only those below ``fmax`` [Hz] (labelling
    the hundreds of axial and high bending modes of a fine mesh costs seconds)."""
    return undamped_modes(model, below_hz=fmax)


def tracked_frequencies(model, labels=TRACKED) -> dict:
    """Frequency of the lowest mode with each label (labels absent from the model are skipped)."""
    modes = low_modes(model)
    out = {}
    for lab in labels:
        try:
            out[lab] = float(modes.frequency_hz[modes.find(lab)])
        except KeyError:
            pass
    return out


def mesh_study(vehicle, body_elements=(6, 12, 24, 48, 96), bar_elements=(2, 4, 8, 16, 32), labels=TRACKED):
    """Tracked frequencies against the mesh: body elements varied at the finest bar mesh and
    bar elements at the finest body mesh. Records: {"body_elements", "bar_elements", label: f}."""
    recs = []
    nr_fine, nb_fine = max(bar_elements), max(body_elements)
    for nb in body_elements:
        recs.append({"body_elements": nb, "bar_elements": nr_fine,
                     **tracked_frequencies(build_linear(vehicle, nb, nr_fine), labels)})
    if vehicle.variant.has_bar_dofs:
        for nr in bar_elements:
            if nr == nr_fine:
                continue
            recs.append({"body_elements": nb_fine, "bar_elements": nr,
                         **tracked_frequencies(build_linear(vehicle, nb_fine, nr), labels)})
    return recs


def axial_stiffness_study(vehicle, values=(1e10, 1e11, 1e12, 1e13, 1e14, 1e15), labels=TRACKED):
    """Tracked frequencies against the body's axial stiffness EA [N], default mesh."""
    return [{"body_axial_stiffness": ea, **tracked_frequencies(build_linear(vehicle, body_axial_stiffness=ea), labels)}
            for ea in values]


def gravity_study(vehicle, fmax: float = 130.0):
    """Undamped frequencies below ``fmax`` without gravity and linearised about the static
    equilibrium under gravity: (labels, f without, f with). Modes are paired by order."""
    a = low_modes(build_linear(vehicle), fmax)
    b = low_modes(build_linear(vehicle, gravity=True), 2 * fmax)
    k = int(np.sum(a.frequency_hz < fmax))
    return a.labels[:k], a.frequency_hz[:k], b.frequency_hz[:k]
