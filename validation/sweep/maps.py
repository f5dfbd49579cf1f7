"""The sweep's maps as JSON-able data, from its tidy table (one row per point, model and speed).

Columns used: the swept parameters (any of :data:`PARAMETERS`), ``point_key``, ``model``
("modal-1", "modal-20", "enriched", "full"), ``speed_kmh``, ``body_bending_hz``,
``bar_bending_hz``, ``comfort_index``, ``bar_mass_kg``, ``body_bending_rel_error``,
``comfort_rel_error`` (and ``frf_norm_rel_error`` if present), ``error`` (rows with an error
message are left out). Rendering is validation/sweep/report.py.
"""

from __future__ import annotations

import itertools

import numpy as np

from carriage import design_rule

PARAMETERS = {"bar_length": ("bar length", "m"), "bar_diameter": ("bar diameter", "m"),
              "kz": ("fastening stiffness kz", "N/m"), "K": ("fastening ratio K", "-")}
ERRORS = {"body_bending_rel_error": "body bending frequency", "comfort_rel_error": "comfort index",
          "frf_norm_rel_error": "FRF norm"}
LEVELS = (0.005, 0.01, 0.05)  # |relative error| contours: 0.5 %, 1 %, 5 %


def _ok(table):
    if "error" in table.columns:
        table = table[table["error"].isna()]
    return table


def swept(table) -> list[str]:
    """The parameters of :data:`PARAMETERS` that take more than one value in the table."""
    return [p for p in PARAMETERS if p in table.columns and table[p].nunique() > 1]


def chosen_speed(table, speed_kmh=None) -> float:
    """``speed_kmh`` if the table has it, else the highest speed [km/h]; ValueError otherwise."""
    speeds = np.sort(table["speed_kmh"].unique())
    if speed_kmh is None:
        return float(speeds[-1])
    if not np.any(np.isclose(speeds, speed_kmh)):
        raise ValueError(f"speed_kmh = {speed_kmh!r} km/h is not among the sweep's speeds {speeds.tolist()}")
    return float(speeds[np.argmin(np.abs(speeds - speed_kmh))])


def contour_segments(x, y, z, level: float) -> list[list[list[float]]]:
    """Segments [[x0, y0], [x1, y1]] of the level line z = level, linear on the Delaunay
    triangles of the scattered points (x, y) (what matplotlib's tricontour draws)."""
    from matplotlib.tri import Triangulation

    x, y, z = (np.asarray(a, dtype=float) for a in (x, y, z))
    if x.size < 3:
        return []
    # scaled axes so the triangulation does not depend on the units (m vs N/m)
    tri = Triangulation((x - x.min()) / (np.ptp(x) or 1.0), (y - y.min()) / (np.ptp(y) or 1.0))
    out = []
    for t in tri.triangles:
        pts = []
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            da, db = z[a] - level, z[b] - level
            if (da < 0) != (db < 0) and da != db:
                s = da / (da - db)
                pts.append([float(x[a] + s * (x[b] - x[a])), float(y[a] + s * (y[b] - y[a]))])
        if len(pts) == 2:
            out.append(pts)
    return out


def trust_maps(table, params=None) -> list[dict]:
    """Per reduced model, error column and pair of swept parameters: the |relative error| against
    the full model at each point, worst over the speeds, and the fraction of points within each
    of :data:`LEVELS`, with the level lines (:func:`contour_segments`)."""
    t = _ok(table)
    params = swept(t) if params is None else list(params)
    out = []
    for model in sorted(m for m in t["model"].unique() if m != "full"):
        tm = t[t["model"] == model]
        for col in (c for c in ERRORS if c in tm.columns and tm[c].notna().any()):
            worst = tm.assign(_e=tm[col].abs()).groupby("point_key").agg(
                {"_e": "max", **{p: "first" for p in params}}).dropna()
            e = worst["_e"].to_numpy(float)
            for px, py in itertools.combinations(params, 2):
                x, y = worst[px].to_numpy(float), worst[py].to_numpy(float)
                out.append({"model": model, "metric": col, "quantity": ERRORS[col], "x": px, "y": py,
                            "x_values": x.tolist(), "y_values": y.tolist(), "abs_error": e.tolist(),
                            "max_abs_error": float(e.max()),
                            "fraction_within": {f"{lv:g}": float(np.mean(e <= lv)) for lv in LEVELS},
                            "contours": {f"{lv:g}": contour_segments(x, y, e, lv) for lv in LEVELS}})
    return out


def _full_at(table, speed_kmh):
    t = _ok(table)
    t = t[(t["model"] == "full") & np.isclose(t["speed_kmh"], speed_kmh)]
    return t.drop_duplicates("point_key")


def design_maps(table, speed_kmh=None) -> dict:
    """Full model over bar_length × bar_diameter at ``speed_kmh`` (default the highest): comfort
    index, body bending [Hz], bar/body bending ratio, and the rule boundary (ratio = 2)."""
    v = chosen_speed(_ok(table), speed_kmh)
    f = _full_at(table, v)
    x, y = f["bar_length"].to_numpy(float), f["bar_diameter"].to_numpy(float)
    ratio = (f["bar_bending_hz"] / f["body_bending_hz"]).to_numpy(float)
    return {"speed_kmh": v, "x": "bar_length", "y": "bar_diameter", "x_values": x.tolist(), "y_values": y.tolist(),
            "comfort_index": f["comfort_index"].to_numpy(float).tolist(),
            "body_bending_hz": f["body_bending_hz"].to_numpy(float).tolist(), "ratio": ratio.tolist(),
            "rule_ratio": design_rule.RATIO, "rule_boundary": contour_segments(x, y, ratio, design_rule.RATIO)}


def pareto(table, speed_kmh=None) -> dict:
    """Bar mass [kg] against the full model's comfort index at ``speed_kmh``: the non-dominated
    points (no other point is at most as heavy and at most as uncomfortable, one strictly),
    and which points meet the design rule."""
    v = chosen_speed(_ok(table), speed_kmh)
    f = _full_at(table, v)
    mass, n = f["bar_mass_kg"].to_numpy(float), f["comfort_index"].to_numpy(float)
    rule = (f["bar_bending_hz"] / f["body_bending_hz"]).to_numpy(float) >= design_rule.RATIO
    front = np.array([not np.any((mass <= mass[i]) & (n <= n[i]) & ((mass < mass[i]) | (n < n[i])))
                      for i in range(mass.size)], dtype=bool)
    return {"speed_kmh": v, "point_key": f["point_key"].astype(str).tolist(), "bar_mass_kg": mass.tolist(),
            "comfort_index": n.tolist(), "front": front.tolist(), "rule_ok": rule.tolist()}


def compute(table, speed_kmh=None) -> dict:
    """Everything the sweep page shows, JSON-able."""
    t = _ok(table)
    out = {"parameters": swept(t), "points": int(t["point_key"].nunique()),
           "failed_rows": int(len(table) - len(t)), "trust": trust_maps(t)}
    if {"bar_length", "bar_diameter"} <= set(t.columns) and (t["model"] == "full").any():
        out["design"] = design_maps(t, speed_kmh)
        out["pareto"] = pareto(t, speed_kmh)
    return out
