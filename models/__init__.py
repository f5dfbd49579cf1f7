"""Full flexible multibody model of the carriage in Exudyn (no modal truncation).

API
- ``build_linear(vehicle, body_elements=None, bar_elements=None, *, gravity=False)`` ->
  :class:`carriage.linear.LinearModel` from Exudyn's own linearisation (models.linearise).
- ``simulate(vehicle, profile, *, speed_kmh, duration_s, step_s=DEFAULT_STEP, body_elements=None,
  bar_elements=None, initial="rest"|"steady-state", fade=1.0, progress=False,
  integration="fast"|"reference")`` -> :class:`Simulation` (models.timedomain);
  :class:`HarmonicProfile` for harmonic tracks.
- ``python -m models modes [--variant …] [--body-elements N] [--bar-elements N]``.

Model (details and the reasons in models/builder.py): body and bar pair as ANCF cable
elements (bars: 2ρ, 2EI, 2EA); a body with shear (``Carriage.shear_stiffness`` with its
``rotary_inertia``) as Timoshenko elements (ObjectBeamGeometricallyExact2D, nodes [x, y, ψ]),
bars with shear likewise, supports as points h below the body axis that follow the
section rotation, fastenings 2kx, 2kz (Cartesian) and 2kθ (torsional) per end, K = ∞ as an
exact linear constraint; ABBs–spring as a spring 2k along the line between the supports'
lower ends; rigid bogies; wheelsets prescribed; longitudinal rigid motions of body (at its
centre), bogies and wheelsets held, as in the paper's model. It is a uniform beam: the
vehicle's ``modal_values`` and ``jc`` choices do not enter (compare with
``vehicle.like_for_like()`` in the reduced model).

Defaults (models.mesh, models.builder): a graded mesh of 24 body (a Timoshenko body: 144) and 8
bar elements (bars with shear: 96) with a node at every attachment point; body axial stiffness
BODY_AXIAL_STIFFNESS = 1e13 N for the paper's axially rigid body; structural damping bendingDamping = η·EI with the reduced model's η; no
gravity. Their measured influence is in docs/model.md §3.8 (mesh, axial stiffness, damping,
gravity), the differences from the reduced model in §3.11 and the converged results in §3.12;
validation.full_defaults computes them.
"""

from .linearise import build_linear
from .mesh import DEFAULT_BAR_ELEMENTS, DEFAULT_BODY_ELEMENTS, DEFAULT_TIMOSHENKO_BODY_ELEMENTS
from .timedomain import DEFAULT_STEP, HarmonicProfile, Simulation, simulate

__all__ = ["build_linear", "simulate", "Simulation", "HarmonicProfile", "DEFAULT_STEP",
           "DEFAULT_BODY_ELEMENTS", "DEFAULT_TIMOSHENKO_BODY_ELEMENTS", "DEFAULT_BAR_ELEMENTS"]
