"""Sweep maps and page (validation/sweep/maps.py, report.py) on a synthetic table whose answers
are known in closed form."""

import numpy as np
import pandas as pd
import pytest

from validation.sweep import maps, report

L = np.linspace(4.0, 8.0, 9)
D = np.linspace(0.03, 0.08, 6)
SPEEDS = [100.0, 200.0]


def synthetic():
    """comfort error of "enriched" = 0.01 (l − 4)/4 at 200 km/h (half that at 100): its 0.5 %
    contour is the line l = 6 m. Body bending 10 Hz; bar bending 400 d Hz: the rule (ratio 2)
    holds for d ≥ 0.05 m. Bar mass ∝ l d²; comfort N = 1 + 1/(l d) (lighter is worse)."""
    rows = []
    for i, (l, d) in enumerate((l, d) for l in L for d in D):
        for model in ("enriched", "full"):
            for v in SPEEDS:
                full = model == "full"
                rows.append(dict(bar_length=l, bar_diameter=d, kz=1e9, K=np.inf, point_key=f"p{i}", model=model,
                                 speed_kmh=v, body_bending_hz=10.0, bar_bending_hz=400.0 * d,
                                 rms_acceleration=0.1, comfort_index=1 + 1 / (l * d), bar_mass_kg=7850 * l * d**2,
                                 body_bending_rel_error=None if full else -0.001,
                                 comfort_rel_error=None if full else 0.01 * (l - 4) / 4 * v / 200.0,
                                 seconds=0.1, error=None))
    rows.append(dict(rows[-1], point_key="bad", error="failed", comfort_index=np.nan))
    return pd.DataFrame(rows)


def test_trust_map_contour_where_the_formula_puts_it():
    t = maps.trust_maps(synthetic())
    m = next(m for m in t if m["metric"] == "comfort_rel_error")
    assert (m["x"], m["y"]) == ("bar_length", "bar_diameter")
    # worst over speeds: 200 km/h's value
    np.testing.assert_allclose(m["abs_error"], 0.01 * (np.asarray(m["x_values"]) - 4) / 4, rtol=1e-12)
    seg = np.array(m["contours"]["0.005"]).reshape(-1, 2)
    assert seg.size and np.allclose(seg[:, 0], 6.0, atol=1e-12)  # linear in l: exact on the triangles
    assert seg[:, 1].min() == pytest.approx(0.03) and seg[:, 1].max() == pytest.approx(0.08)
    assert m["fraction_within"]["0.005"] == pytest.approx(5 / 9)  # l = 4, 4.5, …, 6 of 9 lengths
    b = next(m for m in t if m["metric"] == "body_bending_rel_error")
    assert b["max_abs_error"] == pytest.approx(0.001) and b["contours"]["0.005"] == []


def test_design_rule_boundary_and_pareto():
    tab = synthetic()
    d = maps.design_maps(tab)
    assert d["speed_kmh"] == 200.0 and len(d["x_values"]) == L.size * D.size  # the failed row left out
    seg = np.array(d["rule_boundary"]).reshape(-1, 2)
    assert seg.size and np.allclose(seg[:, 1], 0.05, atol=1e-12)  # 400 d / 10 = 2
    p = maps.pareto(tab)
    m, n, front = np.array(p["bar_mass_kg"]), np.array(p["comfort_index"]), np.array(p["front"])
    # brute force by hand: i is dominated iff some j is no heavier and no worse, one strictly
    expect = [not any(m[j] <= m[i] and n[j] <= n[i] and (m[j] < m[i] or n[j] < n[i]) for j in range(m.size))
              for i in range(m.size)]
    assert front.tolist() == expect and 0 < front.sum() < m.size
    np.testing.assert_array_equal(p["rule_ok"], 400 * np.array(d["y_values"]) / 10 >= 2)
    with pytest.raises(ValueError, match="speed_kmh = 150"):
        maps.design_maps(tab, 150.0)


def test_trust_section_for_the_main_report():
    html_, figs = report.trust_section(synthetic())
    assert "enriched" in html_ and figs and all(b[:8] == b"\x89PNG\r\n\x1a\n" for _, b in figs)
    assert html_.count("<tr>") == 1 + 2  # the header, then one row per model and quantity


def test_trust_table_one_row_per_model_and_quantity():
    """Worst, median and the shares within 0.5 / 1 / 5 % of the per-point worst |error|, from the
    formula: comfort error 0.01 (l − 4)/4 at 200 km/h over 9 lengths × 6 diameters (median
    0.005: the 5th length), body bending 0.001 everywhere; kz swept too, which must not repeat a
    row per pair of parameters."""
    tab = synthetic()
    tab["kz"] = np.where(tab.index % 2, 1e8, 1e9)  # a third swept parameter
    rows = maps.trust_table(tab)
    assert [(r["model"], r["quantity"]) for r in rows] == [("enriched", "body bending frequency"),
                                                          ("enriched", "comfort index")]
    bb, c = rows
    assert bb["points"] == c["points"] == L.size * D.size  # the failed point left out
    assert bb["worst"] == pytest.approx(0.001) and bb["median"] == pytest.approx(0.001)
    assert bb["within"] == {"0.005": 1.0, "0.01": 1.0, "0.05": 1.0}
    assert c["worst"] == pytest.approx(0.01) and c["median"] == pytest.approx(0.005)
    assert c["within"]["0.005"] == pytest.approx(5 / 9) and c["within"]["0.01"] == 1.0


def test_contours_take_no_infinite_point():
    """K = inf in a points file made the triangulation fail (qhull) after every point was
    computed: the infinite point is left out, the others give the same line."""
    x, y = np.array([0.0, 1.0, 0.0, 1.0, 0.5]), np.array([0.0, 0.0, 1.0, 1.0, 0.5])
    z = x  # the level line x = 0.25
    clean = maps.contour_segments(x, y, z, 0.25)
    assert clean and np.allclose(np.array(clean).reshape(-1, 2)[:, 0], 0.25)
    with_inf = maps.contour_segments(np.append(x, np.inf), np.append(y, 0.3), np.append(z, 0.7), 0.25)
    assert with_inf == clean
    assert maps.contour_segments([1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [0.0, 1.0, 2.0], 0.5) == []  # on one line
    t = synthetic()
    t.loc[t.index % 3 == 0, "K"] = 5.0  # K swept, inf and finite: every pair with K drawn
    assert {(m["x"], m["y"]) for m in maps.trust_maps(t)} == {("bar_length", "bar_diameter"), ("bar_length", "K"),
                                                              ("bar_diameter", "K")}


def test_trust_maps_of_estimates_without_the_full_model():
    """A sweep of reduced models only: no actual errors, but each model's own estimate gives its
    maps (kind "estimate"), contour where the formula puts it (estimate 0.02 (l − 4)/4: 0.5 % at
    l = 5 m), and the report's figure says it is an estimate."""
    tab = synthetic()
    tab = tab[tab["model"] == "enriched"].drop(columns=["body_bending_rel_error", "comfort_rel_error"])
    tab["comfort_error_estimate"] = 0.02 * (tab["bar_length"] - 4) / 4
    t = maps.trust_maps(tab)
    assert [m["kind"] for m in t] == ["estimate"] and t[0]["quantity"] == "comfort index"
    seg = np.array(t[0]["contours"]["0.005"]).reshape(-1, 2)
    assert seg.size and np.allclose(seg[:, 0], 5.0, atol=1e-12)
    html_, figs = report.trust_section(tab)
    assert "(estimate)" in html_ and len(figs) == 1


def test_page_data_says_why_a_value_is_missing():
    """The rows' ``note`` ("column: reason; column: reason", validation.sweep.point) reaches the
    page per quantity key and point, only where the page's value is null: enriched's body
    bending error (one value per point) is null at p3 with a reason; its comfort error (per speed)
    is null at p5 at 100 km/h only (the worst over the speeds has 200 km/h's value, so no
    reason), and at p7 at both speeds with two reasons (the worst joins them); a reason holding
    "; " and ": " stays whole; p0's null without a note has none; a note naming a column whose
    value is there (p3's comfort) shows nothing."""
    import json

    t = synthetic()
    t["note"] = None
    enr = t["model"] == "enriched"
    at = lambda key, v=None: enr & (t["point_key"] == key) & (True if v is None else t["speed_kmh"] == v)  # noqa: E731
    bend = "no MAC partner of the full model's carriage body bending 1 (9.4 Hz) in this model"
    msg = "no error estimate: LinAlgError: singular matrix; the model's answers stand"
    t.loc[at("p3"), "body_bending_rel_error"] = None
    t.loc[at("p3"), "note"] = f"body_bending_rel_error: {bend}; comfort_rel_error: stale"
    t.loc[at("p5", 100.0), "comfort_rel_error"] = None
    t.loc[at("p5", 100.0), "note"] = "comfort_rel_error: the full model's comfort index is 0: no ratio"
    t.loc[at("p7"), "comfort_rel_error"] = None
    t.loc[at("p7", 100.0), "note"] = "comfort_rel_error: first"
    t.loc[at("p7", 200.0), "note"] = f"comfort_rel_error: {msg}"
    t.loc[at("p0"), "body_bending_rel_error"] = None
    d = maps.page_data(t)
    json.dumps(d, allow_nan=False)
    keys, texts, cols = d["points"]["key"], d["notes"]["texts"], d["notes"]["columns"]
    why = {c: {keys[i]: texts[n] for i, n in enumerate(v) if n is not None} for c, v in cols.items()}
    assert why == {"enriched|body_bending_rel_error": {"p3": bend},
                   "enriched|comfort_rel_error|100": {"p5": "the full model's comfort index is 0: no ratio",
                                                      "p7": "first"},
                   "enriched|comfort_rel_error|200": {"p7": msg},
                   "enriched|comfort_rel_error|worst": {"p7": f"first; {msg}"}}
    for c, v in cols.items():  # a reason only where the value is null
        assert all(n is None or d["columns"][c][i] is None for i, n in enumerate(v)), c
    assert d["columns"]["enriched|comfort_rel_error|worst"][keys.index("p5")] is not None
    assert maps.page_data(synthetic())["notes"] == {"texts": [], "columns": {}}  # a table from before notes


def test_note_reasons_split_at_column_names_only():
    cols = ["comfort_rel_error", "comfort_error_estimate", "frf_norm_rel_error"]
    note = "comfort_error_estimate: no error estimate: ValueError: a; b: c; frf_norm_rel_error: x"
    assert maps.note_reasons(note, cols) == {"comfort_error_estimate": "no error estimate: ValueError: a; b: c",
                                             "frf_norm_rel_error": "x"}
    assert maps.note_reasons(None, cols) == {} and maps.note_reasons(float("nan"), cols) == {}
