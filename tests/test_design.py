"""python -m validation.design: the lightest bars meeting a comfort target and the design rule,
checked by evaluating the answer and its lighter neighbours independently."""

from __future__ import annotations

import math

import pytest

import models
import reduced
from carriage.cli import run
from carriage.modes import undamped_modes
from carriage.parameters import paper_vehicle
from carriage.ride import spectral_ride
from validation import design

BETA1 = 4.730040744862704


def _independent(l, d, full=False):
    """(mass [kg], N at 250 km/h, bar/body bending ratio) of the paper's vehicle with solid steel
    bars of length l, diameter d (line density 178.18 (d/0.17)² kg/m, typed here)."""
    v = paper_vehicle("abb").like_for_like().with_bar_length(l).with_bar_diameter(d)
    m = models.build_linear(v) if full else reduced.build(v, basis="enriched")
    md = undamped_modes(m, below_hz=60)
    body = md.frequency_hz[md.find("carriage body bending 1")]
    rho = 178.18 * (d / 0.17) ** 2
    EI = 210e9 * math.pi * d**4 / 64
    bar = (BETA1 / l) ** 2 * math.sqrt(EI / rho) / (2 * math.pi)
    N = spectral_ride(m, "body-centre", [250.0]).comfort_index[0, 0]
    return 2 * rho * l, N, bar / body


@pytest.mark.slow
def test_lightest_bars_meet_the_constraints_and_lighter_ones_do_not():
    target = 0.60
    out = design.lightest_bars(paper_vehicle(), target, [250.0], length_bounds=(3.0, 12.0),
                               diameter_bounds=(0.10, 0.25))
    e = out["enriched"]
    mass, N, ratio = _independent(e.length_m, e.diameter_m)
    assert mass == pytest.approx(e.mass_kg, rel=1e-12)
    # the margin is the enriched model's error estimate: N / (1 − ε_N) ≤ target, ratio (1 − ε_b) ≥ 2
    eps_n, eps_b = e.comfort_estimate[0], e.bending_estimate
    assert 1e-4 < eps_n < 0.01 and 1e-4 < eps_b < 0.01
    assert N / (1 - eps_n) <= target and ratio * (1 - eps_b) >= 2.0  # feasible, by the independent evaluation
    # optimal to the optimiser's tolerance: every lighter neighbour (±1 % in l and d) is infeasible
    # with the same margin (the estimate changes by < 1e-5 over the neighbourhood)
    for dl in (-0.01, 0.0, 0.01):
        for dd in (-0.01, 0.0, 0.01):
            l, d = e.length_m * (1 + dl), e.diameter_m * (1 + dd)
            m_, N_, r_ = _independent(l, d)
            if m_ < mass * (1 - 1e-9):
                assert N_ / (1 - eps_n) > target * (1 - 1e-4) or r_ * (1 - eps_b) < 2.0, (l, d, m_, N_, r_)
    # the full model's verdict is the full model's own values at the optimum
    f_mass, f_N, f_ratio = _independent(e.length_m, e.diameter_m, full=True)
    assert out["full"].comfort_index[0] == pytest.approx(f_N, rel=1e-9)
    assert out["confirmed"] == (f_N <= target and f_ratio >= 2.0)
    assert out["confirmed"]  # with the estimate as margin the full model confirms the design
    lines = design.verdict_text(out, target)
    assert "confirms the design" in lines[1] and "estimated" in lines[0]


def test_bad_input_is_refused_before_any_work(capsys, monkeypatch):
    monkeypatch.setattr(design, "evaluate", lambda *a, **k: pytest.fail("a model was built"))
    for argv, words in ((["--target", "0"], "--target (comfort index N) = 0.0"),
                        (["--target", "0.6", "--length-bounds", "8:4"], "--length-bounds = 8:4 m must be LO:HI"),
                        (["--target", "0.6", "--length-bounds", "3:25"], "--length-bounds high = 25 m must be below 19"),
                        (["--target", "0.6", "--diameter-bounds", "0.1:x"], "--diameter-bounds = '0.1:x'"),
                        (["--target", "0.6", "--speeds", "-5"], "--speeds = '-5': value = -5 km/h")):
        assert run(design.main, argv) == 2
        err = capsys.readouterr().err
        assert words in err, (words, err)
