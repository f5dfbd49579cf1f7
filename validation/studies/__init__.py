"""The harness's studies, in report order (see :mod:`validation.study`)."""

from __future__ import annotations

from ..catalogue import CONVERGENCE_SPEEDS_KMH, ride_speeds, truncation_speeds
from ..evaluation import HEADLINE_SPEEDS_KMH
from ..study import Study
from . import (attribution, beam_theory, enriched, headline, mesh, paper_frf, paper_modes, ride, shapes, support_rotation,
               time_spectral, truncation, trust)

STUDIES: tuple[Study, ...] = (
    Study("headline", "The answer: body bending 1 and the comfort index of the paper's model, the enriched basis "
                      "and the full model", headline.compute, figures=headline.figures, in_quick=True, cost=2,
          speeds=lambda quick: HEADLINE_SPEEDS_KMH),
    Study("modes", "Mode tables: reduced (paper-faithful) vs paper vs full model", paper_modes.compute,
          paper_modes.checks, tables=paper_modes.tables, findings=paper_modes.findings, in_quick=True, scope="paper"),
    *(Study(name, title, func, figures=paper_frf.figures, findings=paper_frf.findings, in_quick=quick, scope="paper")
      for name, title, func, quick in (
          ("fig3", "Fig. 3 — reference cases, undamped FRF", paper_frf.fig3, True),
          ("fig4", "Fig. 4 — new ABB model, undamped FRF per kz", paper_frf.fig4, False),
          ("fig5", "Fig. 5 — new ABB model, damped FRF per kz", paper_frf.fig5, True),
          ("fig6", "Fig. 6 — damped FRF at body centre for K = kx/k", paper_frf.fig6, False),
          ("fig7", "Fig. 7 — damped FRF at body centre for the bar lengths", paper_frf.fig7, False))),
    Study("fig8", "Fig. 8 — rotation of the support sections", support_rotation.compute,
          figures=support_rotation.figures, tables=support_rotation.tables, findings=support_rotation.findings,
          in_quick=True, scope="paper"),
    Study("ride", "Figs. 9–10 — r.m.s. acceleration and comfort index vs speed; headline comfort values",
          ride.compute_reference, ride.checks, ride.figures, ride.tables, in_quick=True, cost=3, scope="paper",
          speeds=lambda quick: (*ride_speeds(quick), *HEADLINE_SPEEDS_KMH)),
    Study("ride-K", "Fig. 11 — ride values for K = 5, 2, 1, 0.5", ride.compute_K, figures=ride.figures, cost=4,
          scope="paper", speeds=ride_speeds),
    Study("ride-length", "Fig. 12 — ride values for the bar lengths, K = 0.5", ride.compute_length,
          figures=ride.figures, cost=3, scope="paper", speeds=ride_speeds),
    Study("truncation-ref", "Modal truncation — without ABBs and ABBs–spring model", truncation.compute("truncation-ref"),
          truncation.checks, truncation.figures, truncation.tables, truncation.findings, in_quick=True, cost=3,
          speeds=truncation_speeds),
    Study("truncation-abb", "Modal truncation — new ABB model (K = ∞, each kz)", truncation.compute("truncation-abb"),
          truncation.checks, truncation.figures, truncation.tables, truncation.findings, in_quick=True, cost=6,
          scope="bars", speeds=truncation_speeds),
    Study("mesh", "Full-model mesh convergence", mesh.compute, mesh.checks, mesh.figures, mesh.tables, in_quick=True,
          cost=2),
    Study("attribution", "Attribution of each discrepancy: modelling choice, truncation, discretisation",
          attribution.compute, figures=attribution.figures, tables=attribution.tables, findings=attribution.findings,
          in_quick=True, cost=4),
    Study("beam-theory", "Is Euler–Bernoulli enough? A shear-deformable (Timoshenko) body", beam_theory.compute,
          beam_theory.checks, beam_theory.figures, beam_theory.tables, beam_theory.findings, in_quick=True, cost=3,
          speeds=lambda quick: HEADLINE_SPEEDS_KMH),
    Study("shapes", "Mode shapes: body bending 1 of the headline cases, reduced vs full, with curvature",
          shapes.compute, figures=shapes.figures, tables=shapes.tables, findings=shapes.findings, in_quick=True),
    Study("enriched", "Enriched basis: error against DOF, and against the full model", enriched.compute,
          figures=enriched.figures, tables=enriched.tables, findings=enriched.findings, cost=3,
          speeds=lambda quick: () if quick else CONVERGENCE_SPEEDS_KMH),
    Study("enriched-cases", "Enriched basis against the full model on every case of the paper's studies",
          enriched.compute_cases, enriched.cases_checks, tables=enriched.cases_tables,
          findings=enriched.cases_findings, in_quick=True, cost=5, speeds=lambda quick: CONVERGENCE_SPEEDS_KMH),
    Study("trust", "Where the reduced models can be trusted: a small design-space sweep of bar length and diameter",
          trust.compute, figures=trust.figures, tables=trust.tables, findings=trust.findings, in_quick=True, cost=4,
          scope="bars", speeds=lambda quick: trust.SPEEDS_KMH),
) + time_spectral.studies()


def by_name(name: str) -> Study:
    for s in STUDIES:
        if s.name == name:
            return s
    raise ValueError(f"study = {name!r} must be one of {[s.name for s in STUDIES]}")
