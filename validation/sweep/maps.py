"""The sweep's maps as JSON-able data, from its tidy table (one row per point, model and speed).

Columns used: the swept parameters (the columns before ``point_key``, or sweep.json's
``parameters``), ``point_key``, ``model``, ``speed_kmh``, ``body_bending_hz``, ``bar_bending_hz``,
``comfort_index``, ``bar_mass_kg``, the error columns (``*_rel_error``: a reduced model against
the full model) and any estimate column (``*_error_estimate``: a model's own estimate of that
error, e.g. ``body_bending_error_estimate`` beside ``body_bending_rel_error``), ``error`` (rows
with an error message are left out of every value), ``note`` (why a row's null values are null:
the page's tooltip says it). Any of them may be missing, infinite (a
parameter such as K = inf) or constant: nothing here fails on what a sweep can hold.

Conventions: errors are relative (fractions) in the table, drawn as |error| in %; an estimate
*holds* at a row when |estimate| >= |actual error|. Rendering: validation/sweep/report.py.
"""

from __future__ import annotations

import itertools
import math
import re
import shlex

import numpy as np

from carriage import design_rule

PARAMETERS = {"bar_length": ("bar length", "m"), "bar_diameter": ("bar diameter", "m"),
              "kz": ("fastening stiffness kz", "N/m"), "K": ("fastening ratio K", "-")}
ERRORS = {"body_bending_rel_error": "body bending frequency", "comfort_rel_error": "comfort index",
          "frf_norm_rel_error": "FRF norm"}
ERROR_SUFFIX = "_rel_error"
ESTIMATE_SUFFIX = "_error_estimate"
LEVELS = (0.005, 0.01, 0.05)  # |relative error| levels: 0.5 %, 1 %, 5 %
OUTPUTS = {"body_bending_hz": ("body bending", "Hz"), "comfort_index": ("comfort index N", "-")}
"""Per-model values offered on the page (the errors and estimates besides)."""
POINT_OUTPUTS = {"bar_bending_hz": ("bar bending (closed form)", "Hz"), "bar_mass_kg": ("bar mass, both bars", "kg")}
"""Values of a point that no model changes."""
REFERENCE_ORDER = ("full", "fe", "enriched")
"""The model whose values the design map and the Pareto front show: the first of these in the
sweep, else the modal model with most modes, else the first model."""
LOG_SPAN = 100.0
"""A parameter without a sampling scale (a points file, a list) is drawn on a log axis when its
values are positive and span at least this ratio."""
SIGNIFICANT = 7  # digits of the values on the page (the parameters exact)


def failed_rows(table):
    """Rows whose model failed (an ``error`` other than null or "": validation.sweep.outcome)."""
    if "error" not in table.columns:
        return np.zeros(len(table), dtype=bool)
    e = table["error"]
    return (e.notna() & (e.astype(str) != "")).to_numpy()


TEXT_COLUMNS = ("point_key", "model", "error", "note")


def numeric(table):
    """The table with every column but :data:`TEXT_COLUMNS` as floats (a column of nulls read as
    objects, as pandas makes it from None, becomes NaN)."""
    cols = {c: _to_float(table[c]) for c in table.columns if c not in TEXT_COLUMNS and table[c].dtype == object}
    return table.assign(**cols) if cols else table


def _to_float(col):
    import pandas as pd

    return pd.to_numeric(col, errors="coerce").astype(float)


def _ok(table):
    return numeric(table[~failed_rows(table)])


def table_parameters(table, manifest: dict | None = None) -> list[str]:
    """The sweep's parameters: sweep.json's list, else the table's columns before point_key."""
    if manifest and manifest.get("parameters"):
        return [p for p in manifest["parameters"] if p in table.columns]
    cols = list(table.columns)
    return cols[:cols.index("point_key")] if "point_key" in cols else [c for c in PARAMETERS if c in cols]


def swept(table, params=None) -> list[str]:
    """The parameters (default those of :data:`PARAMETERS`) that take more than one value."""
    params = [p for p in PARAMETERS if p in table.columns] if params is None else params
    return [p for p in params if p in table.columns and table[p].nunique() > 1]


def error_columns(table) -> list[str]:
    """Error columns of the table: :data:`ERRORS` first, then any other ``*_rel_error``."""
    cols = [c for c in ERRORS if c in table.columns]
    return cols + sorted(c for c in table.columns if c.endswith(ERROR_SUFFIX) and c not in cols)


def estimate_columns(table) -> list[str]:
    return sorted(c for c in table.columns if c.endswith(ESTIMATE_SUFFIX))


def actual_of(estimate: str, columns) -> str | None:
    """The error column an estimate column estimates: ``X_error_estimate`` -> ``X_rel_error`` or
    ``X_error``, if the table has it."""
    stem = estimate[: -len(ESTIMATE_SUFFIX)]
    return next((c for c in (stem + ERROR_SUFFIX, stem + "_error") if c in columns), None)


def quantity_name(column: str) -> str:
    """'comfort_rel_error' -> 'comfort index'; 'frf_norm_error_estimate' -> 'FRF norm'."""
    if column in ERRORS:
        return ERRORS[column]
    stem = re.sub(f"({ESTIMATE_SUFFIX}|{ERROR_SUFFIX}|_error)$", "", column)
    return next((ERRORS[c] for c in ERRORS if c.startswith(stem + "_")), stem.replace("_", " "))


def reference_model(models) -> str | None:
    """See :data:`REFERENCE_ORDER`."""
    models = [m for m in models if m != "full-time"] or list(models)
    for m in REFERENCE_ORDER:
        if m in models:
            return m
    modal = [m for m in models if re.fullmatch(r"modal-\d+", m)]
    if modal:
        return max(modal, key=lambda m: int(m.split("-")[1]))
    return models[0] if models else None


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
    triangles of the scattered points (x, y) (what matplotlib's tricontour draws). Points with
    a non-finite coordinate or value (K = inf, a failed model) take no part; fewer than three
    points left, or all on one line: no segment."""
    from matplotlib.tri import Triangulation

    x, y, z = (np.asarray(a, dtype=float) for a in (x, y, z))
    keep = np.isfinite(x) & np.isfinite(y) & np.isfinite(z)
    x, y, z = x[keep], y[keep], z[keep]
    if x.size < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return []
    # scaled axes so the triangulation does not depend on the units (m vs N/m)
    u, v = (x - x.min()) / np.ptp(x), (y - y.min()) / np.ptp(y)
    if np.linalg.matrix_rank(np.column_stack([u - u.mean(), v - v.mean()]), tol=1e-9) < 2:
        return []  # collinear: no triangle
    tri = Triangulation(u, v)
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


def _worst_per_point(tm, col):
    """|column| per point of one model's rows, worst (largest) over the speeds."""
    e = tm[["point_key"]].assign(_e=tm[col].abs())
    return e.groupby("point_key")["_e"].max().dropna()


def trust_table(table) -> list[dict]:
    """One row per model and quantity: per point the |relative error| worst over the speeds, and
    over the points its worst, median and the fraction within each of :data:`LEVELS`; an
    estimate column gives its own row (kind "estimate"), with the fraction of rows (point and
    speed) where it holds when the actual error is there too. Models without such columns
    (the full model) give none."""
    t = _ok(table)
    errors, estimates = error_columns(t), estimate_columns(t)
    out = []
    for model in sorted(t["model"].unique()):
        tm = t[t["model"] == model]
        for col in errors + estimates:
            e = _worst_per_point(tm, col).to_numpy(float)
            if not e.size:
                continue
            row = {"model": model, "quantity": quantity_name(col), "column": col,
                   "kind": "estimate" if col in estimates else "actual", "points": int(e.size),
                   "worst": float(e.max()), "median": float(np.median(e)),
                   "within": {f"{lv:g}": float(np.mean(e <= lv)) for lv in LEVELS}, "holds": None}
            actual = actual_of(col, t.columns) if col in estimates else None
            if actual is not None:
                both = tm[[col, actual]].dropna()
                if len(both):
                    row["holds"] = float(np.mean(both[col].abs().to_numpy() >= both[actual].abs().to_numpy()))
            out.append(row)
    return out


def trust_maps(table, params=None) -> list[dict]:
    """Per reduced model, error column and pair of swept parameters: the |relative error| against
    the full model at each point, worst over the speeds, with the level lines of
    :data:`LEVELS` (:func:`contour_segments`; the main report's static figures); then the same of
    each estimate column (``kind`` "estimate": the model's own estimate, drawn without the full
    model)."""
    t = _ok(table)
    params = swept(t) if params is None else list(params)
    out = []
    for model in sorted(m for m in t["model"].unique() if m != "full"):
        tm = t[t["model"] == model]
        for col in (c for c in [*ERRORS, *estimate_columns(tm)] if c in tm.columns and tm[c].notna().any()):
            worst = tm.assign(_e=tm[col].abs()).groupby("point_key").agg(
                {"_e": "max", **{p: "first" for p in params}}).dropna()
            e = worst["_e"].to_numpy(float)
            for px, py in itertools.combinations(params, 2):
                x, y = worst[px].to_numpy(float), worst[py].to_numpy(float)
                out.append({"model": model, "metric": col, "quantity": quantity_name(col),
                            "kind": "estimate" if col.endswith(ESTIMATE_SUFFIX) else "actual", "x": px, "y": py,
                            "x_values": x.tolist(), "y_values": y.tolist(), "abs_error": e.tolist(),
                            "max_abs_error": float(e.max()),
                            "fraction_within": {f"{lv:g}": float(np.mean(e <= lv)) for lv in LEVELS},
                            "contours": {f"{lv:g}": contour_segments(x, y, e, lv) for lv in LEVELS}})
    return out


def _model_at(table, model, speed_kmh):
    t = _ok(table)
    t = t[(t["model"] == model) & np.isclose(t["speed_kmh"], speed_kmh)]
    return t.drop_duplicates("point_key")


def design_maps(table, speed_kmh=None, model: str = "full") -> dict:
    """``model`` (default the full model) over bar_length × bar_diameter at ``speed_kmh``
    (default the highest): comfort index, body bending [Hz], bar/body bending ratio, and the
    rule boundary (ratio = 2)."""
    v = chosen_speed(_ok(table), speed_kmh)
    f = _model_at(table, model, v)
    x, y = f["bar_length"].to_numpy(float), f["bar_diameter"].to_numpy(float)
    ratio = (f["bar_bending_hz"] / f["body_bending_hz"]).to_numpy(float)
    return {"speed_kmh": v, "model": model, "x": "bar_length", "y": "bar_diameter", "x_values": x.tolist(),
            "y_values": y.tolist(), "comfort_index": f["comfort_index"].to_numpy(float).tolist(),
            "body_bending_hz": f["body_bending_hz"].to_numpy(float).tolist(), "ratio": ratio.tolist(),
            "rule_ratio": design_rule.RATIO, "rule_boundary": contour_segments(x, y, ratio, design_rule.RATIO)}


def pareto_front(mass, comfort) -> np.ndarray:
    """Which points are non-dominated: no other point is at most as heavy and at most as
    uncomfortable, one of them strictly (points with a missing value are on no front)."""
    m, n = np.asarray(mass, float), np.asarray(comfort, float)
    ok = np.isfinite(m) & np.isfinite(n)
    front = np.zeros(m.size, dtype=bool)
    for i in np.flatnonzero(ok):
        front[i] = not np.any(ok & (m <= m[i]) & (n <= n[i]) & ((m < m[i]) | (n < n[i])))
    return front


def pareto(table, speed_kmh=None, model: str = "full") -> dict:
    """Bar mass [kg] against ``model``'s comfort index at ``speed_kmh``: the non-dominated
    points (:func:`pareto_front`) and which points meet the design rule."""
    v = chosen_speed(_ok(table), speed_kmh)
    f = _model_at(table, model, v)
    mass, n = f["bar_mass_kg"].to_numpy(float), f["comfort_index"].to_numpy(float)
    rule = (f["bar_bending_hz"] / f["body_bending_hz"]).to_numpy(float) >= design_rule.RATIO
    return {"speed_kmh": v, "model": model, "point_key": f["point_key"].astype(str).tolist(),
            "bar_mass_kg": mass.tolist(), "comfort_index": n.tolist(), "front": pareto_front(mass, n).tolist(),
            "rule_ok": rule.tolist()}


# --- the page's data ------------------------------------------------------------------------------
DEFAULT_TRACK = "ore-b176-low"


def log_scaled(name: str, values, manifest: dict | None = None) -> bool:
    """Whether parameter ``name`` is drawn on a log axis: as sampled (sweep.json's spec of a
    range), else when its finite values are positive and span :data:`LOG_SPAN`."""
    spec = ((manifest or {}).get("spec") or {}).get("parameters", {}).get(name, {})
    if "log" in spec:
        return bool(spec["log"])
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return bool(v.size and v.min() > 0 and v.max() / v.min() >= LOG_SPAN)


def compare_command(params: dict, key: str, vehicle: str | None = None, track: str | None = None) -> str:
    """The command that opens a point's design in depth: ``python -m validation.compare`` with
    the sweep's vehicle file and track and each parameter as ``--set NAME=VALUE`` (the value's
    repr: exact), into ``compare-KEY``."""
    argv = ["python", "-m", "validation.compare"]
    if vehicle:
        argv += ["--vehicle", vehicle]
    if track and track != DEFAULT_TRACK:
        argv += ["--track", track]
    for name, value in params.items():
        argv += ["--set", f"{name}={float(value)!r}"]
    return " ".join(shlex.quote(a) for a in argv + ["--out", f"compare-{key}"])


def encode(values, digits: int | None = SIGNIFICANT) -> list:
    """Numbers for the page's JSON: NaN/None -> null, ±inf -> "inf"/"-inf", else ``digits``
    significant digits (None: exact)."""
    out = []
    for v in np.asarray(values, float).tolist():
        if math.isnan(v):
            out.append(None)
        elif math.isinf(v):
            out.append("inf" if v > 0 else "-inf")
        else:
            out.append(v if digits is None else float(f"{v:.{digits}g}"))
    return out


def _grid(rows, keys, speeds, col):
    """point × speed array of ``col`` (NaN where missing)."""
    g = rows.groupby(["point_key", "speed_kmh"])[col].first().unstack()
    return g.reindex(index=keys, columns=speeds).to_numpy(float)


def _quantity(qid, label, unit, group, *, model=None, speed=False, log=False, column=None):
    return {"id": qid, "label": label, "unit": unit, "group": group, "model": model, "speed": speed,
            "log": log, "column": column}


def _rowmax(a) -> np.ndarray:
    """Largest value of each row, NaN where the row has none (±inf kept)."""
    out = np.full(a.shape[0], np.nan)
    has = ~np.all(np.isnan(a), axis=1)
    if has.any():
        out[has] = np.nanmax(a[has], axis=1)
    return out


def note_reasons(note, columns) -> dict:
    """A row's ``note`` (validation.sweep.point: ``"column: reason; column: reason"``) as
    {column: reason}; only ``columns`` are taken as names (a reason may hold "; " and ": ")."""
    if not isinstance(note, str) or not note:
        return {}
    names = "|".join(re.escape(c) for c in sorted(columns, key=len, reverse=True))
    out = {}
    for part in re.split(f"; (?=(?:{names}): )", note):
        name, sep, reason = part.partition(": ")
        if sep and name in columns:
            out[name] = reason
    return out


def _row_reasons(rows) -> dict:
    """{(point_key, speed_kmh): {column: reason}} of the rows with a note (each note parsed once)."""
    if "note" not in rows.columns:
        return {}
    has = rows[rows["note"].notna() & (rows["note"].astype(str) != "")]
    parsed, cols = {}, set(rows.columns)
    out = {}
    for k, v, n in zip(has["point_key"].astype(str), has["speed_kmh"].astype(float), has["note"].astype(str)):
        if n not in parsed:
            parsed[n] = note_reasons(n, cols)
        out[(k, v)] = parsed[n]
    return out


def _column_notes(why, col, keys, speeds, values, texts) -> list | None:
    """Per point: an index into ``texts`` of the reason ``col`` has no value where ``values``
    (encoded) is null — over ``speeds`` (one, or all: the distinct reasons joined) —, else None;
    None when no point has one. ``texts`` grows with each new reason."""
    out, any_ = [], False
    for k, val in zip(keys, values):
        found = [] if val is not None else list(dict.fromkeys(
            r for r in (why.get((k, float(v)), {}).get(col) for v in speeds) if r))
        if not found:
            out.append(None)
            continue
        text = "; ".join(found)
        if text not in texts:
            texts[text] = len(texts)
        out.append(texts[text])
        any_ = True
    return out if any_ else None


def _model_columns(ok, m, keys, speeds, errors, estimates, columns, quantities, notes=None) -> None:
    """The page's columns of model ``m``: its values, |errors| and |estimates| [%], per point;
    a column that differs between speeds per speed and worst (largest) over them ("worst");
    ``notes`` ({"texts": {reason: index}, "columns": {}}): where a value is null, why
    (:func:`_column_notes`, from the rows' ``note``)."""
    rows = ok[ok["model"] == m]
    why = _row_reasons(rows) if notes is not None else {}
    for col in [c for c in OUTPUTS if c in ok.columns] + errors + estimates:
        if col not in rows.columns or not rows[col].notna().any():
            continue
        a = _grid(rows, keys, speeds, col)
        kind = "estimate" if col in estimates else "error" if col in errors else "value"
        if kind == "value":
            label, unit = f"{OUTPUTS[col][0]}, {m}", OUTPUTS[col][1]
        else:
            a = 100.0 * np.abs(a)
            label = (f"estimated |{quantity_name(col)} error|, {m}" if kind == "estimate"
                     else f"|{quantity_name(col)} error|, {m} vs full")
            unit = "%"
        with np.errstate(invalid="ignore"):  # one value per point: every speed's equals the first's
            static = bool(np.all(np.isnan(a) | (a == np.nan_to_num(_rowmax(a), nan=0.0)[:, None])))
        qid = f"{m}|{col}"
        at = {qid: speeds} if static else {**{f"{qid}|{v:g}": [v] for v in speeds}, f"{qid}|worst": speeds}
        if static:
            columns[qid] = encode(_rowmax(a))
        else:
            for j, v in enumerate(speeds):
                columns[f"{qid}|{v:g}"] = encode(a[:, j])
            columns[f"{qid}|worst"] = encode(_rowmax(a))
        for key, over in at.items() if why else ():
            n = _column_notes(why, col, keys, over, columns[key], notes["texts"])
            if n is not None:
                notes["columns"][key] = n
        group = {"value": "outputs", "error": "errors", "estimate": "estimates"}[kind]
        quantities.append(_quantity(qid, label, unit, group, model=m, speed=not static, log=kind != "value",
                                    column=col))


def _failures(table, keys) -> list:
    """Per point: None, or "model: message; ..." of its failed rows."""
    bad = table[failed_rows(table)]
    msgs = {}
    for k, m, e in zip(bad["point_key"].astype(str), bad["model"], bad["error"]):
        msgs.setdefault(k, {}).setdefault(f"{m}: {e}", None)
    return ["; ".join(msgs[k]) if k in msgs else None for k in keys]


def _parameter_quantities(first, params, manifest, columns, quantities) -> list[str]:
    """The parameters' columns (exact values) and quantities; returns those that vary."""
    from .spec import parameter_names as units

    unit_of = units()
    varying = [p for p in params if first[p].nunique(dropna=False) > 1]
    for p in params:
        name = PARAMETERS.get(p, (p, ""))[0]
        columns[f"param|{p}"] = encode(first[p], None)
        q = _quantity(f"param|{p}", name, unit_of.get(p, ""), "parameters", log=log_scaled(p, first[p], manifest),
                      column=p)
        q["constant"] = p not in varying
        q["name"] = p
        quantities.append(q)
    return varying


def _point_quantities(ok, keys, ref, columns, quantities) -> None:
    """Values of a point no model changes, and the design rule's ratio with ``ref``'s body bending."""
    per_point = ok.groupby("point_key")
    for col, (name, unit) in POINT_OUTPUTS.items():
        if col in ok.columns and ok[col].notna().any():
            columns[f"point|{col}"] = encode(per_point[col].first().reindex(keys))
            quantities.append(_quantity(f"point|{col}", name, unit, "outputs", column=col))
    if ref is not None and {"bar_bending_hz", "body_bending_hz"} <= set(ok.columns):
        body = ok[ok["model"] == ref].groupby("point_key")["body_bending_hz"].first().reindex(keys)
        ratio = per_point["bar_bending_hz"].first().reindex(keys).to_numpy(float) / body.to_numpy(float)
        if np.isfinite(ratio).any():
            columns["rule|ratio"] = encode(ratio)
            quantities.append(_quantity("rule|ratio", f"bar bending / body bending ({ref})", "-", "outputs",
                                        column="ratio"))


def _views(quantities, varying, ref, columns, first) -> dict:
    """Default axes of the design map, the Pareto front and the estimate-against-actual view."""
    ids = {q["id"] for q in quantities}
    pars = [f"param|{p}" for p in varying] or [q["id"] for q in quantities if q["group"] == "parameters"]
    comfort = f"{ref}|comfort_index" if f"{ref}|comfort_index" in ids else None
    if {"bar_length", "bar_diameter"} <= set(varying):
        dx, dy = "param|bar_length", "param|bar_diameter"
    else:
        dx, dy = (pars + [comfort or pars[0]])[:2] if pars else (None, None)
    boundary = None
    if dx and dy and dx.startswith("param|") and dy.startswith("param|") and len(varying) == 2 and "rule|ratio" in ids:
        ratio = np.array([np.nan if v is None else float(v) for v in columns["rule|ratio"]])
        boundary = contour_segments(first[dx[6:]], first[dy[6:]], ratio, design_rule.RATIO)
    pairs = [{"model": q["model"], "quantity": quantity_name(q["column"]), "estimate": q["id"],
              "actual": f"{q['model']}|{actual_of(q['column'], [x['column'] for x in quantities])}"}
             for q in quantities if q["group"] == "estimates"]
    pairs = [p for p in pairs if p["actual"] in ids]
    return {"explorer": {"x": pars[0] if pars else None, "y": pars[1] if len(pars) > 1 else comfort,
                         "colour": next((q["id"] for q in quantities if q["group"] == "errors"),
                                        next((q["id"] for q in quantities if q["group"] == "estimates"), comfort))},
            "design": {"x": dx, "y": dy, "colour": comfort, "boundary": boundary},
            "pareto": {"x": "point|bar_mass_kg", "y": comfort} if comfort and "point|bar_mass_kg" in ids else None,
            "estimates": pairs}


def page_data(table, manifest: dict | None = None, *, vehicle: str | None = None, track: str | None = None) -> dict:
    """Everything the sweep page shows, JSON-able, from whatever rows exist: per point its
    parameters (exact), key, failures and the compare command; per quantity its values (7
    significant digits; errors and estimates as |value| in %), per speed where they differ
    between speeds; where a value is null in a row that did not fail, why (``notes``: ``texts``, and
    per column key with one, per point an index into them or null); the trust table; the views'
    defaults (:func:`_views`)."""
    manifest = manifest or {}
    table = numeric(table)
    params = table_parameters(table, manifest)
    keys = list(dict.fromkeys(table["point_key"].astype(str)))
    first = table.assign(point_key=table["point_key"].astype(str)).drop_duplicates("point_key")
    first = first.set_index("point_key").reindex(keys)
    ok = _ok(table).assign(point_key=lambda t: t["point_key"].astype(str))
    speeds = sorted(float(s) for s in table["speed_kmh"].dropna().unique())
    present = list(dict.fromkeys(table["model"]))
    models = [m for m in manifest.get("models", []) if m in present] or present
    ref = reference_model([m for m in models if m in set(ok["model"])] or models)
    columns, quantities = {}, []
    varying = _parameter_quantities(first, params, manifest, columns, quantities)
    _point_quantities(ok, keys, ref, columns, quantities)
    errors, estimates = error_columns(table), estimate_columns(table)
    notes = {"texts": {}, "columns": {}}
    for m in models:
        _model_columns(ok, m, keys, speeds, errors, estimates, columns, quantities, notes)
    failures = _failures(table, keys)
    return {"parameters": params, "varying": varying, "models": models, "reference": ref, "speeds": speeds,
            "rule_ratio": design_rule.RATIO, "levels": list(LEVELS), "full": "full" in models,
            "points": {"key": keys, "failed": failures,
                       "command": [compare_command(dict(zip(params, values)), k, vehicle, track)
                                   for k, values in zip(keys, first[params].to_numpy(float).tolist())]},
            "n_points": len(keys), "n_failed": sum(f is not None for f in failures),
            "n_failed_rows": int(failed_rows(table).sum()),
            "quantities": quantities, "columns": columns, "trust": trust_table(table),
            "notes": {"texts": list(notes["texts"]), "columns": notes["columns"]},
            "views": _views(quantities, varying, ref, columns, first)}
