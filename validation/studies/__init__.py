"""The harness's studies, in report order (see :mod:`validation.study`)."""

from __future__ import annotations

from ..study import Study
from . import attribution, enriched, mesh, paper, ride, shapes, time_spectral, truncation, trust

STUDIES: tuple[Study, ...] = (
    Study("modes", "Mode tables: reduced (paper-faithful) vs paper vs full model", paper.modes_study, True, scope="paper"),
    Study("fig3", "Fig. 3 — reference cases, undamped FRF", paper.fig3, True, scope="paper"),
    Study("fig4", "Fig. 4 — new ABB model, undamped FRF per kz", paper.fig4, False, scope="paper"),
    Study("fig5", "Fig. 5 — new ABB model, damped FRF per kz", paper.fig5, True, scope="paper"),
    Study("fig6", "Fig. 6 — damped FRF at body centre for K = kx/k", paper.fig6, False, scope="paper"),
    Study("fig7", "Fig. 7 — damped FRF at body centre for the bar lengths", paper.fig7, False, scope="paper"),
    Study("fig8", "Fig. 8 — rotation of the support sections", paper.fig8, True, scope="paper"),
    Study("ride", "Figs. 9–10 — r.m.s. acceleration and comfort index vs speed; headline comfort values",
          ride.ride_reference, True, cost=3, scope="paper"),
    Study("ride-K", "Fig. 11 — ride values for K = 5, 2, 1, 0.5", ride.ride_K, False, cost=4, scope="paper"),
    Study("ride-length", "Fig. 12 — ride values for the bar lengths, K = 0.5", ride.ride_length, False, cost=3, scope="paper"),
    Study("truncation-ref", "Modal truncation — without ABBs and ABBs–spring model",
          truncation.truncation_reference, True, cost=3),
    Study("truncation-abb", "Modal truncation — new ABB model (K = ∞, each kz)", truncation.truncation_abb, True,
          cost=6, scope="bars"),
    Study("mesh", "Full-model mesh convergence", mesh.mesh_study, True, cost=2),
    Study("attribution", "Attribution of each discrepancy: modelling choice, truncation, discretisation",
          attribution.attribution_study, True, cost=4),
    Study("shapes", "Mode shapes: body bending 1 of the headline cases, reduced vs full, with curvature",
          shapes.shapes_study, True),
    Study("enriched", "Enriched basis: error against DOF, and against the full model",
          enriched.enriched_study, False, cost=3),
    Study("enriched-cases", "Enriched basis against the full model on every case of the paper's studies",
          enriched.enriched_cases_study, True, cost=5),
    Study("trust", "Where the reduced models can be trusted: a small design-space sweep of bar length and diameter",
          trust.trust_study, True, cost=4, scope="bars"),
) + time_spectral.studies()


def by_name(name: str) -> Study:
    for s in STUDIES:
        if s.name == name:
            return s
    raise ValueError(f"study = {name!r} must be one of {[s.name for s in STUDIES]}")
