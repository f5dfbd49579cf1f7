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


def test_render_page_and_trust_section(tmp_path):
    path = report.render(synthetic(), tmp_path, {"vehicle": "synthetic"})
    text = path.read_text()
    assert text.count("data:image/png;base64,") == len(list((tmp_path / "figures").glob("*.png"))) >= 4
    assert "<script" not in text and "src='figures" not in text  # self-contained
    html_, figs = report.trust_section(synthetic())
    assert "enriched" in html_ and figs and all(b[:8] == b"\x89PNG\r\n\x1a\n" for _, b in figs)
