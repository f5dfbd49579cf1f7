"""Any carriage, not only the paper's: the shipped second vehicle and random valid vehicles.

Without bars the full model and the converged reduced model are two discretisations of the
same beam on springs: they must agree on every mode below 12 Hz (and the full model's free-free
body on the closed form); with bars the enriched basis must stay within its gates
(docs/model.md §7.5) against the full model.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import models
import reduced
from carriage.modes import undamped_modes
from carriage.pairing import pair_modes
from carriage.parameters import Carriage, Vehicle
from carriage.vehicle_file import VEHICLES, load_vehicle, with_variant
from validation.full_defaults import free_free_body
from validation.convergence import error_case, errors
from validation.evaluation import evaluate
from validation.registry import ENRICHED

BETA = (4.730040744862704, 7.853204624095838, 10.995607838001671)  # roots of cos x cosh x = 1
# Both routes converged: the full model's 24 cubic elements give h⁴ errors (free-free body
# bending 1–3 measured 1.3e-6, 9.8e-6, 3.2e-5 on the regional vehicle), the modal series without
# bars converges fast (N = 80). Measured full vs reduced below 12 Hz: ≤ 1.3e-6 (regional), ≤ 8.7e-6
# over 25 random vehicles; 5e-5 leaves a factor 6, two orders below the 0.5 % gate.
AGREE = 5e-5
FREE_FREE = (1e-5, 5e-5, 1.5e-4)  # per mode, ~4× the measured h⁴ error


def _no_bars_agree(v: Vehicle):
    full, red = models.build_linear(v), reduced.build(v, 80)
    mf, mr = undamped_modes(full, below_hz=20), undamped_modes(red, below_hz=20)
    pairs = pair_modes(red, mr, full, mf, below_hz=12.0, min_mac=0.8)
    assert len({p.j for p in pairs}) == int(np.sum(mf.frequency_hz < 12.0)), "a full-model mode without partner"
    worst = max(abs(p.rel_error) for p in pairs)
    assert worst <= AGREE, (worst, [(p.label, p.rel_error) for p in pairs])


def _free_free(v: Vehicle):
    c = v.carriage
    f, _ = free_free_body(v)
    exact = [(b / c.lc) ** 2 * math.sqrt(c.EcIc / c.rho_c) / (2 * math.pi) for b in BETA]
    err = np.abs(np.sort(f)[3:6] / exact - 1)
    assert np.all(err <= FREE_FREE), err


@pytest.fixture(scope="module")
def regional():
    return load_vehicle(VEHICLES / "regional.toml")[0]


def test_regional_without_bars(regional):
    v = with_variant(regional, "none").like_for_like()
    _no_bars_agree(v)
    _free_free(v)


@pytest.mark.parametrize("variant", ["spring", "abb"])
def test_regional_with_bars_enriched_within_its_gates(regional, variant):
    """Measured: spring 0.027 % / 0.20 % / 0.28 %, abb 0.30 % / 0.088 % / 0.085 % (modes, FRF,
    comfort) against the gates 0.5 / 2 / 1 %."""
    v = with_variant(regional, variant).like_for_like()
    e = errors(evaluate(error_case(v, (ENRICHED,), min_mac=0.8)), "enriched")
    assert e.unpaired == 0
    assert e.frequency <= 0.005 and e.frf <= 0.02 and e.comfort <= 0.01, e


@st.composite
def carriages(draw):
    """Valid carriages 14–30 m long around the paper's values (×0.6–1.6), with or without
    traction rods, no tabulated values, damping as a ratio."""
    lc = draw(st.floats(14.0, 30.0))

    def f():
        return draw(st.floats(0.6, 1.6))

    lc2, lc1 = lc * draw(st.floats(0.1, 0.2)), lc * (1 - draw(st.floats(0.1, 0.2)))
    ab = min(draw(st.floats(0.9, 1.5)), 0.9 * lc2, 0.9 * (lc - lc1))
    rods = draw(st.booleans())
    return Carriage(mc=34000 * f() * lc / 26.4, Jc=None, EcIc=3.158e9 * f(), lc=lc, lc1=lc1, lc2=lc2,
                    mb=3200 * f(), Jb=2048 * f(), ab=ab, kzc=0.6e6 * f(), czc=17.14e3 * f(), kzb=1.1e6 * f(),
                    czb=13e3 * f(), kxc=2e6 * f() if rods else 0.0, cxc=25e3 * f() if rods else 0.0,
                    mmc=None, kmc=None, cmc=None, zeta=0.015 * f())


@pytest.mark.slow
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(carriages())
def test_random_vehicles_without_bars(c):
    v = Vehicle(variant="none", carriage=c, bars=None, modal_values="integrated", jc="uniform")
    _no_bars_agree(v)
    _free_free(v)
