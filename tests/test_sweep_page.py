"""The sweep page's data and its HTML (validation/sweep/maps.py page_data, report.py render) on
synthetic tables whose answers are typed here: whatever rows a sweep holds (∞, a constant
column, one point, failed points, no full model, estimate columns) give a page, self-contained,
with each value where the table has it. The browser side: tests/test_browser.py."""

import json
import math
import re
import shlex

import numpy as np
import pandas as pd
import pytest

from validation.compare.cli import parse_set
from validation.sweep import maps, report

SPEEDS = (160.0, 250.0)
DIGITS = 5e-7  # the page keeps 7 significant digits of each value: at most half a unit of the 7th off


def table(points, *, models=("modal-1", "full"), failed=(), estimates=False):
    """Rows of ``points`` (dicts of parameters): body bending 10 + l Hz (full), 1 % higher in
    modal-1; comfort N = v/100 + d (full), modal-1's error 0.2 l/v (v in km/h); bar bending
    40 Hz, bar mass 100 l d². With ``estimates``: modal-1's body_bending_error_estimate 0.012
    and comfort_error_estimate 0.006."""
    rows = []
    for i, p in enumerate(points):
        l, d = p.get("bar_length", 6.0), p.get("bar_diameter", 0.15)
        for m in models:
            for v in SPEEDS:
                full = m == "full"
                body = (10 + l) * (1.0 if full else 1.01)
                r = dict(p, point_key=f"k{i:03d}", model=m, speed_kmh=v, body_bending_hz=body, bar_bending_hz=40.0,
                         bar_mode_hz=None, rms_acceleration=0.1, comfort_index=v / 100 + d, bar_mass_kg=100 * l * d * d,
                         body_bending_rel_error=None if full else 0.01, frf_norm_rel_error=None,
                         comfort_rel_error=None if full else 0.2 * l / v, seconds=0.1, error=None)
                if "full" not in models:
                    r.update(body_bending_rel_error=None, comfort_rel_error=None)
                if estimates:
                    r.update(body_bending_error_estimate=None if full else 0.012,
                             comfort_error_estimate=None if full else 0.006)
                if (i, m) in failed:
                    r.update(error="RuntimeError: singular (test)", body_bending_hz=None, comfort_index=None,
                             body_bending_rel_error=None, comfort_rel_error=None)
                rows.append(r)
    return pd.DataFrame(rows)


GRID = [{"bar_length": l, "bar_diameter": d, "K": k} for l in (5.0, 7.0, 9.0) for d in (0.1, 0.2)
        for k in (2.0, math.inf)]


def _embedded(path) -> dict:
    text = path.read_text(encoding="utf-8")
    m = re.search(r'<script type="application/json" id="sweep-data">(.*?)</script>', text, re.S)
    return json.loads(m.group(1))


def test_values_of_a_point_where_the_table_has_them():
    d = maps.page_data(table(GRID))
    assert d["parameters"] == ["bar_length", "bar_diameter", "K"] and d["n_points"] == 12
    c = d["columns"]
    assert c["param|K"] == [2.0, "inf"] * 6  # exact, ∞ kept as such
    np.testing.assert_allclose(c["full|body_bending_hz"], [10 + p["bar_length"] for p in GRID], rtol=DIGITS)
    # modal-1's comfort error differs between the speeds: one column per speed and the worst
    for v in SPEEDS:
        np.testing.assert_allclose(c[f"modal-1|comfort_rel_error|{v:g}"], [20 * p["bar_length"] / v for p in GRID],
                                   rtol=DIGITS)
    np.testing.assert_allclose(c["modal-1|comfort_rel_error|worst"], [20 * p["bar_length"] / 160 for p in GRID],
                               rtol=DIGITS)
    np.testing.assert_allclose(c["modal-1|body_bending_rel_error"], 1.0)  # the same at each speed: one column, in %
    np.testing.assert_allclose(c["rule|ratio"], [40 / (10 + p["bar_length"]) for p in GRID], rtol=DIGITS)
    q = {x["id"]: x for x in d["quantities"]}
    assert q["modal-1|comfort_rel_error"]["speed"] and not q["modal-1|body_bending_rel_error"]["speed"]
    assert q["modal-1|comfort_rel_error"]["unit"] == "%" and q["modal-1|comfort_rel_error"]["log"]
    assert d["views"]["design"]["x"] == "param|bar_length" and d["views"]["design"]["y"] == "param|bar_diameter"
    assert d["views"]["pareto"] == {"x": "point|bar_mass_kg", "y": "full|comfort_index"}


def test_log_axes_as_sampled():
    """sweep.json's spec says which parameters were sampled on a log scale; without it (a points
    file) a positive parameter spanning 100× is drawn on a log axis."""
    pts = [{"kz": kz, "bar_length": l} for kz, l in zip((1e7, 1e8, 1e9, 1e10), (5.0, 6.0, 7.0, 8.0))]
    q = {x["id"]: x for x in maps.page_data(table(pts))["quantities"]}
    assert q["param|kz"]["log"] and not q["param|bar_length"]["log"]
    spec = {"parameters": ["kz", "bar_length"], "spec": {"parameters": {"kz": {"lo": 1e7, "hi": 1e10, "log": False},
                                                                        "bar_length": {"lo": 5, "hi": 8, "log": True}}}}
    q = {x["id"]: x for x in maps.page_data(table(pts), spec)["quantities"]}
    assert not q["param|kz"]["log"] and q["param|bar_length"]["log"]


def test_the_command_gives_back_each_parameter_exactly():
    """Values whose short decimal forms differ from their sums (0.1 + 0.2), tiny, huge, ∞ and a
    vehicle-file key: the --set values of the command are the point's floats, bit for bit."""
    p = {"bar_length": 0.1 + 0.2 + 6, "kz": 3e-7 * 1e16, "K": math.inf, "body.bending_stiffness": 3.158e9 / 3}
    cmd = maps.compare_command(p, "abc", vehicle="my vehicles/x.toml", track="ore-b176-high")
    argv = shlex.split(cmd)
    assert argv[:3] == ["python", "-m", "validation.compare"] and argv[-2:] == ["--out", "compare-abc"]
    assert argv[argv.index("--vehicle") + 1] == "my vehicles/x.toml" and "ore-b176-high" in argv
    sets = [argv[i + 1] for i, a in enumerate(argv) if a == "--set"]
    assert parse_set(sets) == p
    assert "--track" not in maps.compare_command(p, "abc", track="ore-b176-low")  # the default


def test_estimates_against_actual_errors():
    """modal-1 estimates 1.2 % for a 1 % body-bending error (holds everywhere) and 0.6 % for a
    comfort error of 0.2 l/v, which holds where l ≤ 0.03 v: at 160 km/h for none of 5, 7, 9 m,
    at 250 km/h for 5 and 7 m (8 of the 12 points): one row each, with the share of the rows."""
    d = maps.page_data(table(GRID, estimates=True))
    pairs = {(p["model"], p["quantity"]): p for p in d["views"]["estimates"]}
    assert set(pairs) == {("modal-1", "body bending frequency"), ("modal-1", "comfort index")}
    assert pairs[("modal-1", "comfort index")]["actual"] == "modal-1|comfort_rel_error"
    rows = {(r["quantity"], r["kind"]): r for r in d["trust"]}
    assert rows[("body bending frequency", "estimate")]["holds"] == 1.0
    assert rows[("comfort index", "estimate")]["holds"] == pytest.approx(8 / 24)
    assert rows[("comfort index", "actual")]["holds"] is None
    q = {x["id"]: x for x in d["quantities"]}
    assert q["modal-1|comfort_error_estimate"]["label"].startswith("estimated")


def test_without_the_full_model_the_estimates_are_said_to_be_estimates(tmp_path):
    t = table(GRID, models=("modal-1", "enriched"), estimates=True)
    d = maps.page_data(t)
    assert not d["full"] and d["views"]["estimates"] == []  # nothing to check them against
    assert [(r["model"], r["kind"]) for r in d["trust"]] == [("enriched", "estimate")] * 2 + [("modal-1", "estimate")] * 2
    assert d["reference"] == "enriched"  # the design map's model
    text = report.render(t, tmp_path).read_text(encoding="utf-8")
    assert "No full model in this sweep: the errors shown are the models&#39; own estimates" in text


EDGE_CASES = {
    "infinite K": lambda: table(GRID),
    "one point": lambda: table(GRID[:1]),
    "a constant column": lambda: table([dict(p, K=5.0) for p in GRID]),
    "only K, all infinite but one": lambda: table([{"K": math.inf}, {"K": 3.0}]),
    "failed points": lambda: table(GRID, failed={(0, "full"), (1, "modal-1"), (2, "full"), (2, "modal-1")}),
    "every point failed": lambda: table(GRID[:3], failed={(i, m) for i in range(3) for m in ("modal-1", "full")}),
    "no full model": lambda: table(GRID, models=("modal-1",)),
    "a vehicle-file key": lambda: table([{"body.bending_stiffness": b} for b in (2e9, 3e9, 4e9)]),
}


@pytest.mark.parametrize("case", EDGE_CASES)
def test_every_table_gives_a_page(tmp_path, case):
    t = EDGE_CASES[case]()
    path = report.render(t, tmp_path, {"vehicle": "synthetic"})
    text = path.read_text(encoding="utf-8")
    d = _embedded(path)
    assert d["n_points"] == t["point_key"].nunique()
    assert json.loads((tmp_path / "sweep_maps.json").read_text())["n_points"] == d["n_points"]
    # self-contained: BokehJS inline, nothing loaded from anywhere
    assert "Bokeh.Plotting" in text and not re.search(r"<(script|img|link|iframe)[^>]*\b(src|href)=", text)
    failed = t[t["error"].notna()]["point_key"].nunique()
    assert d["n_failed"] == failed and (("point(s) where a model failed" in text) == bool(failed))


def test_the_page_of_a_thousand_points_stays_small(tmp_path):
    """1024 points of 3 models at 2 speeds, every value present: the page stays under 5 MB (BokehJS
    is ~1.4 MB of it)."""
    rng = np.random.default_rng(0)
    pts = [{"bar_length": float(a), "bar_diameter": float(b), "kz": float(c), "K": float(k)}
           for a, b, c, k in zip(rng.uniform(3, 12, 1024), rng.uniform(0.1, 0.25, 1024), 10 ** rng.uniform(7, 10, 1024),
                                 10 ** rng.uniform(-0.3, 2, 1024))]
    path = report.render(table(pts, models=("modal-1", "enriched", "full"), estimates=True), tmp_path)
    assert path.stat().st_size < 5e6, path.stat().st_size
