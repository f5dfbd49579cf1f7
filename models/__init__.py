"""Full flexible multibody model of the carriage in Exudyn (no modal truncation).

API
- ``build_linear(vehicle, body_elements=None, bar_elements=None, *, gravity=False)`` ->
  :class:`carriage.linear.LinearModel` from Exudyn's own linearisation (models.linearise).
- ``simulate(vehicle, profile, *, speed_kmh, duration_s, step_s=DEFAULT_STEP, body_elements=None,
  bar_elements=None, initial="rest"|"steady-state", fade=1.0, progress=False)`` ->
  :class:`Simulation` (models.timedomain); :class:`HarmonicProfile` for harmonic tracks.
- ``python -m models modes [--variant …] [--body-elements N] [--bar-elements N]``.

Model (details and the reasons in models/builder.py): body and bar pair as ANCF cable
elements (bars: 2ρ, 2EI, 2EA), supports as points h below the body axis that follow the
section rotation, fastenings 2kx, 2kz (Cartesian) and 2kθ (torsional) per end, K = ∞ as an
exact linear constraint; ABBs–spring as a spring 2k along the line between the supports'
lower ends; rigid bogies; wheelsets prescribed; longitudinal rigid motions of body (at its
centre), bogies and wheelsets held, as in the paper's model. It is a uniform beam: the
vehicle's ``modal_values`` and ``jc`` choices do not enter (compare with
``vehicle.like_for_like()`` in the reduced model).

Defaults and their studies (benchmarks/bench_full.py; numbers for the paper's vehicle)
- Mesh: DEFAULT_BODY_ELEMENTS = 24 (graded: nodes at lc2, l2, lc/2, l1, lc1),
  DEFAULT_BAR_ELEMENTS = 8. Free-free body, bending 1–3 against the closed form:
  +0.0001 %, +0.0010 %, +0.0032 % (12 elements: +0.060 % on mode 3). With the bars, against
  96 + 32 elements: body bending 1 10.30328 vs 10.30325 Hz (spring), 9.99874 vs 9.99871 Hz
  (abb); bars bounce 22.4839 vs 22.4828 Hz, bars pitch 60.175 vs 60.155 Hz (0.03 %; 4 bar
  elements would give 60.45 Hz, 0.5 % off).
- Body axial stiffness BODY_AXIAL_STIFFNESS = 1e13 N, standing for the paper's axially
  rigid body: body bending 1 (spring) 9.871 / 10.251 / 10.298 / 10.3033 / 10.3038 /
  10.3038 Hz for EA = 1e10 … 1e15 N — 0.005 % below the rigid limit at 1e13 N; a real body
  (EA ~ 1e10–1e11 N) would lower body bending 1 by 0.5 % (10.251 Hz at EA = 1e11 N) to
  4.2 % (9.871 Hz at 1e10 N), i.e. lose 2.4 % to 20 % of the stiffening the bars add
  (8.149 → 10.303 Hz). Larger EA only costs round-off (eigenvalues' relative error ~ 1e-16 λmax/λ, 1e-7 at 1e13 N).
- Structural damping: bendingDamping = η·EI with η = cmc/kmc (body), cm/km (bars), the
  reduced model's c_n = η k_n: ζ = 0.015 on the body's first free-free bending mode
  (0.0025 on the bars'), growing ∝ frequency above (body: 0.041 at 22 Hz, 0.081 at 43 Hz,
  0.13 at 71 Hz, 0.20 at 107 Hz). No axial damping (the reduced model has none).
- Gravity left out. Linearising about the static equilibrium under gravity instead (all
  parts stress-free when undeformed) moves every mode below 12 Hz by < 0.06 % (body pitch),
  but the bar modes by +1.0 % (bounce) and +0.37 % (pitch): the body's sag stretches the
  bars (tension ≈ 2k·h·Δθ, MN), a string stiffening that depends on how the bars are
  mounted in reality, absent from the paper's linear model.

Converged results (like-for-like, undamped, Hz): without ABBs 1.1732 / 1.5226 / 6.6550 /
6.7044 / 8.1490 (bending) / 9.5462 / 9.5513 (one-mode reduced model: within 0.03 %);
ABBs–spring body bending 10.303 Hz and new ABB model (kz = 1e9, K = ∞) 9.999 Hz, where the
one-mode reduced model gives 14.10 and 13.52 Hz: the bars load the body through concentrated
moments at the supports, which a modal series resolves slowly (reduced model with 10, 30,
60 body modes: +2.6 %, +0.84 %, +0.41 % above the full model, ~1/N). With the bars the
full model also differs by the bars' longitudinal inertia, which the paper's bars lack
(K = ∞, reduced model with 30 body + 10 bar modes): body pitch 1.5199 vs 1.5209 Hz
(−0.07 % = −½·2m h²/Jc), body bending 2 21.831 vs the reduced plateau 21.898 Hz (−0.3 %).
"""

from .linearise import build_linear
from .mesh import DEFAULT_BAR_ELEMENTS, DEFAULT_BODY_ELEMENTS
from .timedomain import DEFAULT_STEP, HarmonicProfile, Simulation, simulate

__all__ = ["build_linear", "simulate", "Simulation", "HarmonicProfile", "DEFAULT_STEP",
           "DEFAULT_BODY_ELEMENTS", "DEFAULT_BAR_ELEMENTS"]
