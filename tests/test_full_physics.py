"""The full (Exudyn) model's physics against routes that share none of its code.

Reference: the reduced model's point-spring assembly (reduced.assemble) on Hermite-FE bases
of body and bars with every FE mode kept (reduced.febeam, 0.5 m elements): its own beam
elements, its own assembly of springs, dampers and Kelvin–Voigt damping (c = η k), the
axially rigid limit of the full model. One physical difference remains and is added here
in closed form: the full model's bars have longitudinal inertia, the reduced model's none.
The support's lower end moves along x by h × (section rotation); the bar's axial field is
linear between its ends (quasi-static: the full model's first bars-axial mode is at 222 Hz
for K = 5, 133 Hz for K = 0.5), so the bar pair adds the consistent mass of one linear element,
(2m/6)[[2, 1], [1, 2]], on its end displacements u2 (rear), u1 (front). With fastenings in
series (kx, bar, kx) the ends follow the supports' s2, s1 statically as
u2 = s2 + (s1 − s2)/(2 + K), u1 = s1 − (s1 − s2)/(2 + K) (K = ∞: u = s).

Without that term the reference is off by what the inertia does (new ABB model, kz = 1 GN/m,
K = ∞, measured): body pitch −0.068 % in frequency (= −½·2m h²/Jc), body bending 2 −0.31 %,
the damped displacement FRF above bogie 1 0.45 % in norm; with it every difference below
drops to the full model's discretisation choices (see the tolerances).

Mode and FRF comparisons at V = 200 km/h over 0.5–30 Hz; damped modes paired by MAC on
shared physical outputs (carriage.pairing). Parameters like for like (integrated modal
values, Jc = mc lc²/12), which is what the uniform-beam full model is.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache

import numpy as np
import pytest

import models
import reduced
from carriage.frf import track_frf
from carriage.modes import damped_modes
from carriage.pairing import pair_modes
from carriage.parameters import paper_vehicle
from reduced.febeam import bar_fe, body_fe

SPEED_KMH = 200.0
BAND_HZ = 30.0
FRF_HZ = np.linspace(0.5, BAND_HZ, 2951)  # 0.01 Hz: ~11 points per half-power width of the bars' bounce
REFERENCE_ELEMENT = 0.5  # [m]; 0.25 m moves every compared difference by ≤ 1.3e-5 (FRF at the bar centre 8e-5)


# --- local adapters of the public API (one place to follow its changes) ------------------
def _full(vehicle):
    return models.build_linear(vehicle)


def _assemble(vehicle, body, bars):
    return reduced.assemble(vehicle, body, bars)


def _frf(model, points):
    """Damped displacement FRF to a unit harmonic track, (nf, p) [m/m]."""
    return track_frf(model, FRF_HZ, points, speed_kmh=SPEED_KMH, method="modal").response


# --- vehicles, reference ----------------------------------------------------------------
def _vehicle(variant, K=math.inf, kz=1e9):
    if variant == "abb":
        return paper_vehicle("abb", kz=kz, K=K).like_for_like()
    return paper_vehicle(variant).like_for_like()


def _reference(vehicle):
    """FE-basis reduced model plus the bars' longitudinal inertia (module docstring)."""
    body = body_fe(vehicle, REFERENCE_ELEMENT)
    bars = bar_fe(vehicle, REFERENCE_ELEMENT) if vehicle.variant.has_bar_dofs else None
    m = _assemble(vehicle, body, bars)
    if bars is None:
        return m
    b, K = vehicle.bars, vehicle.fastening.K
    # body coordinates come first in the reduced model's q
    s2, s1 = np.zeros(m.n), np.zeros(m.n)
    s2[: body.size] = b.h * body.slope([b.l2])[0]
    s1[: body.size] = b.h * body.slope([b.l1])[0]
    share = 0.0 if math.isinf(K) else 1.0 / (2.0 + K)
    u2, u1 = s2 + share * (s1 - s2), s1 - share * (s1 - s2)
    extra = (2 * b.m / 6.0) * (2 * np.outer(u2, u2) + np.outer(u2, u1) + np.outer(u1, u2) + 2 * np.outer(u1, u1))
    return replace(m, M=m.M + extra, name=m.name + " + bars' longitudinal inertia")


CASES = {  # id: (variant, K, kz [N/m])
    "none": ("none", math.inf, 1e9),
    "spring": ("spring", math.inf, 1e9),
    "abb-K=inf": ("abb", math.inf, 1e9),
    "abb-K=5": ("abb", 5.0, 1e9),
    "abb-soft-K=inf": ("abb", math.inf, 1e7),
    "abb-soft-K=5": ("abb", 5.0, 1e7),
    "abb-soft-K=0.5": ("abb", 0.5, 1e7),
}


@lru_cache(maxsize=None)
def _pair(case):
    """(full, reference, damped modes of each) of a case."""
    v = _vehicle(*CASES[case])
    full, ref = _full(v), _reference(v)
    return full, ref, damped_modes(full), damped_modes(ref)


# --- tolerances ----------------------------------------------------------------------------
# What the comparison leaves (measured over CASES) is the full model's two documented choices,
# the body's axial stiffness 1e13 N (body bending 1 −0.005 %) and its 8-element bar mesh
# (bars bounce +0.004 %): with EA = 1e15 N and 96 + 32 elements every frequency and damping
# ratio agrees to < 2e-5 and every FRF to < 1.1e-4. And one of the reference's own: at K = 0.5
# the bar ends' quasi-static following misses ~(22 / 133 Hz)² of the inertia's 0.3 % on
# body bending 2 (−5.3e-5 measured).
FREQUENCY_TOL = 2e-4  # measured max 5.3e-5 (body bending 1, EA; bending 2 at K = 0.5)
DAMPING_TOL = 1e-3  # measured max 4.0e-4 (bars bounce at kz = 10 MN/m: EA and bar mesh); ≤ 7e-5 at 1 GN/m
MAC_DEFECT_TOL = 1e-7  # 1 − MAC, measured max 7.9e-9 (quadratic in the shape error: 3.5x on the shape)
FRF_TOL = {  # ‖H − H_ref‖ / ‖H_ref‖ on FRF_HZ
    "body-centre": 5e-4,  # measured max 1.35e-4 (spring: body bending 1's EA shift)
    "bogie1": 2e-4,  # measured max 4.3e-5
    "bar-centre": 1.5e-3,  # measured max 4.3e-4 (bars bounce ζ = 0.0025 magnifies its 4e-5 mesh shift; 5.2e-4 on a 0.25 m reference)
}


@pytest.mark.parametrize("case", list(CASES))
def test_damped_modes_match_fe_reference(case):
    """Every damped mode below 30 Hz of the reference has a full-model partner with the same
    frequency [Hz], damping ratio and shape, and the full model has no other mode there."""
    full, ref, a, b = _pair(case)
    n_ref = int(np.sum(b.frequency_hz < BAND_HZ))
    assert int(np.sum(a.frequency_hz < BAND_HZ)) == n_ref, (a.frequency_hz[a.frequency_hz < BAND_HZ], b.frequency_hz[:n_ref])
    pairs = pair_modes(full, a, ref, b, below_hz=BAND_HZ, min_mac=0.5, margin=1.5)
    assert len(pairs) == n_ref >= 8
    df = np.array([p.freq_a / p.freq_b - 1.0 for p in pairs])
    dz = np.array([a.damping_ratio[p.i] / b.damping_ratio[p.j] - 1.0 for p in pairs])
    dmac = np.array([1.0 - p.mac for p in pairs])
    table = "\n".join(f"  {p.label:26s} {p.freq_b:8.4f} Hz  ζ {b.damping_ratio[p.j]:.5f}  df {x:+.2e}  dζ {y:+.2e}  "
                      f"1-MAC {m:.1e}" for p, x, y, m in zip(pairs, df, dz, dmac))
    assert np.all(np.abs(df) < FREQUENCY_TOL), f"{case}: frequency (full / reference - 1)\n{table}"
    assert np.all(np.abs(dz) < DAMPING_TOL), f"{case}: damping ratio (full / reference - 1)\n{table}"
    assert np.all(dmac < MAC_DEFECT_TOL), f"{case}: mode shape (1 - MAC)\n{table}"


@pytest.mark.parametrize("case", list(CASES))
def test_damped_frf_matches_fe_reference(case):
    """Damped displacement FRFs [m/m] at the body centre, above bogie 1 and (with bars) at the
    bar centre: relative L2 difference over 0.5–30 Hz at 200 km/h."""
    full, ref, _, _ = _pair(case)
    points = ["body-centre", "bogie1"] + (["bar-centre"] if full.has_bars else [])
    hf, hr = _frf(full, points), _frf(ref, points)
    for k, p in enumerate(points):
        err = np.linalg.norm(hf[:, k] - hr[:, k]) / np.linalg.norm(hr[:, k])
        assert err < FRF_TOL[p], f"{case}, {p}: FRF differs by {100 * err:.4f} % (tolerance {100 * FRF_TOL[p]:g} %)"


def test_bar_damping_ratio_closed_form():
    """On very soft fastenings (kz = 0.1 MN/m) the bars' first bending mode is the free-free
    one, its strain energy nearly all in the bars' bending: stiffness-proportional damping
    c = η_bar k then gives ζ = η_bar ω/2 × (bending share of the strain energy), and by
    Rayleigh's quotient that share is ω_ff²/ω², so ζ = η_bar ω_ff²/(2ω), with
    ω_ff = (4.730041/l)² √(EI/ρ) of one bar and η_bar = cm/km. Measured within 1.4e-4 (the
    8-element bar mesh); the body's factor η_body = cmc/kmc on the bars would give 21×."""
    v = _vehicle("abb", math.inf, 1e5)
    b = v.bars
    modes = damped_modes(_full(v))
    i = modes.find("bars bending 1")
    w = 2 * math.pi * modes.frequency_hz[i]
    w_ff = (4.730040744862704 / b.l) ** 2 * math.sqrt(b.EI / b.rho)
    assert 0.0 < w / w_ff - 1.0 < 0.03  # the fastenings stiffen it a little: +1.4 % measured
    expected = (b.cm / b.km) * w_ff**2 / (2 * w)
    assert modes.damping_ratio[i] == pytest.approx(expected, rel=1e-3)
