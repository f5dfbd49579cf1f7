"""One question, one answer: for the same case the harness's report (run_all's headline and
enriched-cases studies), a sweep point, the comparison page and the design optimiser report the
same body bending frequencies, FRF error and comfort-index error — they are one case evaluation
(validation.evaluation), asked four ways.

The case: the paper's vehicle, new ABB model, kz = 1 GN/m, K = ∞, l = 5.28 m (its file's
design point); the enriched basis against the full model; the FRF error at 200 km/h, the
comfort error at 250 km/h."""

from __future__ import annotations

import math

import pytest

from carriage.parameters import paper_vehicle
from validation import design
from validation.checks import load_thresholds
from validation.compare.compute import headline as compare_headline
from validation.studies import by_name
from validation.study import Context, run
from validation.sweep.point import evaluate as sweep_point, make_tasks
from validation.sweep.spec import default_vehicle_text

pytestmark = pytest.mark.slow  # the full model of the case is built by each route: ~30 s
CASE = "ABB kz=1e+09 K=∞ l=5.28"
# Equal vehicles through equal calls: round-off only (measured: identical to the last bit but
# for 1e-15). The design route builds its vehicle with with_bar_length(5.28), which puts the rear
# support 1 ulp lower (10.559999999999999 m); the enriched basis's static corrections amplify that
# to 1e-11 of its matrices, and the comfort index moves by 3e-9 relative: the errors (differences
# of two nearly equal values) then differ by 3.1e-9 absolute (measured), the frequencies by 1e-12.
EXACT, ROUND_OFF, ERROR_ROUND_OFF = 1e-12, 1e-9, 2e-8


@pytest.fixture(scope="module")
def routes():
    ctx = Context(quick=True, thresholds=load_thresholds())
    head = {r.variant: r for r in run(by_name("headline"), ctx).data.rows}[CASE]
    gate = {r.case: r for r in run(by_name("enriched-cases"), ctx).data.rows}[CASE]
    out = {"run_all": {"enriched_hz": head.body_bending_hz["enriched"], "full_hz": head.body_bending_hz["full"],
                       "frf_200": gate.enriched.frf, "comfort_250": head.comfort_error["enriched"][1]}}
    rows = sweep_point(make_tasks([{"kz": 1e9}], default_vehicle_text(), "ore-b176-low", ("enriched", "full"),
                                  (200.0, 250.0))[0])
    by = {(r["model"], r["speed_kmh"]): r for r in rows}
    out["sweep"] = {"enriched_hz": by["enriched", 250.0]["body_bending_hz"], "full_hz": by["full", 250.0]["body_bending_hz"],
                    "frf_200": by["enriched", 200.0]["frf_norm_rel_error"],
                    "comfort_250": by["enriched", 250.0]["comfort_rel_error"]}
    c = compare_headline(paper_vehicle(), ctx.catalogue.track, ctx.min_mac)
    out["compare"] = {"enriched_hz": c["body_bending_hz"]["enriched"], "full_hz": c["body_bending_hz"]["full"],
                      "frf_200": c["frf_error"]["enriched"], "comfort_250": c["comfort_error"]["enriched"][1]}
    base = paper_vehicle()
    e = design.evaluate(base, 5.28, 0.17, None, [250.0])
    full, err = design.confirm(base, e, [250.0], ctx.catalogue.track, kz_bounded=False)
    out["design"] = {"enriched_hz": e.body_bending_hz, "full_hz": full.body_bending_hz, "frf_200": err["frf_norm"],
                     "comfort_250": err["comfort_index"][0]}
    return out


@pytest.mark.parametrize("route, tol", [("sweep", EXACT), ("compare", EXACT), ("design", ROUND_OFF)])
@pytest.mark.parametrize("quantity", ["enriched_hz", "full_hz", "frf_200", "comfort_250"])
def test_the_same_case_gives_the_same_numbers_by_every_route(routes, route, tol, quantity):
    ref, got = routes["run_all"][quantity], routes[route][quantity]
    assert ref is not None and got is not None and math.isfinite(ref)
    absolute = ERROR_ROUND_OFF if route == "design" and not quantity.endswith("_hz") else 0.0
    assert got == pytest.approx(ref, rel=tol, abs=absolute), (route, quantity, got, ref, got - ref)


def test_the_numbers_are_the_cases_own(routes):
    """Not a coincidence of defaults: the case's body bending (README: 9.999 Hz full model) and a
    nonzero error of each kind."""
    r = routes["run_all"]
    assert r["full_hz"] == pytest.approx(9.9987, abs=5e-4) and r["enriched_hz"] > r["full_hz"]
    assert 0 < r["frf_200"] < 0.02 and r["comfort_250"] != 0
