"""Residual eigenvalue bounds against the hierarchical estimate, measured (docs/model.md §2.10).

    python scripts/residual_bounds.py [--points N]

A reduced model's body bending eigenpair (θ, q) is lifted into the vehicle's truncation-free FE
space (the `fe` basis: nodal w, w' of each beam's shapes, the bogie coordinates as they are),
x = V q, and its residual r = K x − ρ M x (ρ = xᵀKx / xᵀMx) gives the Krylov–Bogoliubov bound
|λ − ρ| ≤ ‖r‖_{M⁻¹}/‖x‖_M and the Kato–Temple bound ‖r‖²_{M⁻¹}/(δ ‖x‖²_M), δ the distance from ρ
to the nearest other FE eigenvalue (here the exact one, the bound's best case). Printed per
point (new ABB model, K = 5): the actual relative frequency error of the reduced model against
the FE model (its mode nearest the estimates' reference's MAC partner), the two
bounds as relative frequency errors (|Δλ|/(2θ)) and the hierarchical estimate's part |e_h|.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np
import scipy.linalg as sla
from scipy.stats import qmc

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import reduced  # noqa: E402
from carriage import error_estimate as ee  # noqa: E402
from carriage.modes import undamped_modes  # noqa: E402
from carriage.parameters import paper_vehicle  # noqa: E402
from reduced.bases import make_bases  # noqa: E402
from reduced.estimator import reference_model  # noqa: E402

BENDING = "carriage body bending 1"


def lift(basis, fe_basis) -> np.ndarray:
    """(fe size, basis size): a beam basis's shapes in the FE basis's coordinates (nodal interpolation)."""
    x = fe_basis.nodes
    nodal = np.empty((2 * x.size, basis.size))
    nodal[0::2], nodal[1::2] = basis.shape(x), basis.slope(x)
    return np.linalg.solve(fe_basis.vectors, nodal)


def bounds(v, basis: str):
    body, bars = make_bases(v, basis)
    fb, fr = make_bases(v, "fe")
    red, fe = reduced.assemble(v, body, bars), reduced.assemble(v, fb, fr)
    V = sla.block_diag(lift(body, fb), lift(bars, fr), np.eye(4))
    md = undamped_modes(red, 45.0)
    i = md.find(BENDING)
    x = V @ np.real(md.shapes[:, i])
    rho = (x @ fe.K @ x) / (x @ fe.M @ x)
    r = fe.K @ x - rho * fe.M @ x
    rn2, xn2 = r @ np.linalg.solve(fe.M, r), x @ fe.M @ x
    lam = sla.eigh(fe.K, fe.M, eigvals_only=True)
    ref = reference_model(v)
    est = ee.mode_estimates(red, md, ref, undamped_modes(ref, 45.0), 30.0)
    eh = next(e for e in est if e.index == i)
    # the FE mode the reduced one approximates: the FE frequency nearest the reference's MAC partner
    fe_hz = np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi)
    ref_hz = fe_hz[np.argmin(np.abs(fe_hz - eh.reference_hz))]
    target = (2 * np.pi * ref_hz) ** 2
    j = int(np.argmin(np.abs(lam - target)))
    delta = np.min(np.abs(np.delete(lam, j) - rho))
    theta = (2 * np.pi * md.frequency_hz[i]) ** 2
    kb, kt = np.sqrt(rn2 / xn2) / (2 * theta), rn2 / (delta * xn2) / (2 * theta)
    return md.frequency_hz[i] / ref_hz - 1, kb, kt, eh.hz / eh.reference_hz - 1


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--points", type=int, default=8, help="Sobol points (a power of 2)")
    args = p.parse_args(argv)
    u = qmc.Sobol(3, seed=5).random(args.points)
    print(f"{'l [m]':>6} {'d [m]':>6} {'kz':>8}  basis     actual vs fe    KB bound    KT bound   hierarchical |e_h|")
    for a, b, c in u:
        v = paper_vehicle().like_for_like().with_bar_length(3 + 9 * a).with_bar_diameter(0.1 + 0.15 * b) \
            .with_fastening(kz=10 ** (7 + 3 * c), K=5.0)
        for basis in ("modal", "enriched"):
            act, kb, kt, eh = bounds(v, basis)
            print(f"{v.bars.l:6.2f} {v.bars.d:6.3f} {v.fastening.kz:8.2g}  {basis:8s} {act:+11.3e} {kb:11.3e} "
                  f"{kt:11.3e} {abs(eh):11.3e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
