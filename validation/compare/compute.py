"""The numbers of the comparison page, as one JSON-able dict (no figures, no HTML).

For one vehicle: the paper-sized reduced model (``reduced.build(v)``), the enriched basis
(``reduced.build(v.like_for_like(), basis="enriched")``) and the full model
(``models.build_linear(v.like_for_like())``): MAC-paired modes and MAC matrices, mode shapes
along body and bars (carriage.shapes), the curvature of body bending 1 at the supports,
FRFs, ride values against speed, and the attribution of the body-bending-1 frequency
difference (validation.studies.attribution.attribute_case). Frequencies Hz, lengths m,
speeds km/h, accelerations m/s², errors as fractions.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

import reduced
from carriage.frf import track_frf
from carriage.modes import damped_modes
from carriage.pairing import mac_matrix, observation_rows, pair_modes
from carriage.parameters import Variant, Vehicle
from carriage.shapes import UNITS, beam_grid, mode_shape, support_curvature
from carriage.validate import number

from .. import cases
from ..report import jsonable
from ..studies.attribution import MODELS as CHAIN_MODELS
from ..studies.attribution import attribute_case

SCHEMA_VERSION = 1
MODEL_KEYS = ("paper", "enriched", "full")
MODEL_NAMES = {"paper": "paper-sized reduced model (1 body + 1 bar mode, the vehicle's choices)",
               "enriched": "enriched basis (like-for-like)", "full": "full model (Exudyn, like-for-like)"}
BENDING = "carriage body bending 1"
DEFAULT_BELOW_HZ = 30.0
MAX_BELOW_HZ = 100.0  # the FRF band's upper end
FRF_SPEED_KMH = 200.0
FRF_BAND_HZ = (0.5, 100.0)
FRF_POINTS = 1500  # log-spaced: 0.08 Hz at 22 Hz, within the bars' half-power width 0.11 Hz
RIDE_SPEEDS_KMH = np.arange(0.0, 251.0, 10.0)
HEADLINE_SPEEDS_KMH = (178.0, 250.0)
PAIR_MARGIN = 1.5  # candidates of a model below 1.5 × below_hz (carriage.pairing.pair_modes)


def check_below_hz(below_hz) -> float:
    """--below-hz [Hz] in (0, MAX_BELOW_HZ]; ValueError naming it otherwise."""
    return number("--below-hz", below_hz, "Hz", high=MAX_BELOW_HZ, high_inclusive=True)


def build_models(v: Vehicle) -> dict:
    """{key: LinearModel} of :data:`MODEL_KEYS` for vehicle ``v`` (cached where the harness caches)."""
    return {"paper": cases.paper(v), "enriched": reduced.build(v.like_for_like(), basis="enriched"),
            "full": cases.full(v)}


def _damping(model, und, dam, below_hz, min_mac) -> dict:
    """{undamped mode index: damping ratio of its damped partner (MAC-paired within the model)}."""
    pairs = pair_modes(model, dam, model, und, below_hz=PAIR_MARGIN * below_hz, min_mac=min_mac)
    return {p.j: float(dam.damping_ratio[p.i]) for p in pairs}


def _mac(model, modes, full, mfull, below_hz) -> dict:
    bars = model.has_bars and full.has_bars
    ia = np.flatnonzero(modes.frequency_hz < PAIR_MARGIN * below_hz)
    ib = np.flatnonzero(mfull.frequency_hz < below_hz)
    A = observation_rows(model, bars) @ modes.shapes[:, ia]
    B = observation_rows(full, bars) @ mfull.shapes[:, ib]
    return {"rows": [{"label": modes.labels[i], "frequency_hz": float(modes.frequency_hz[i])} for i in ia],
            "columns": [{"label": mfull.labels[j], "frequency_hz": float(mfull.frequency_hz[j])} for j in ib],
            "mac": mac_matrix(A, B).tolist()}


def _counterpart_without_bars(v: Vehicle) -> Vehicle | None:
    return None if v.variant is Variant.NONE else replace(v, variant=Variant.NONE)


def _shape_record(model, modes, index, body_x, bar_x):
    s = mode_shape(model, modes, index, body_x=body_x, bar_x=bar_x if model.has_bars else None)
    d = s.as_dict()
    d["body"].pop("x_m")
    if d["bars"] is not None:
        d["bars"].pop("x_m")
    return s, d


def compute(v: Vehicle, *, below_hz: float = DEFAULT_BELOW_HZ, min_mac: float | None = None,
            progress=None) -> dict:
    """Every number of the page for vehicle ``v`` (see the module docstring); modes below
    ``below_hz`` [Hz] are tabulated and drawn; ``min_mac`` defaults to the thresholds'.
    ``progress(message)`` is told of each stage."""
    below_hz = check_below_hz(below_hz)
    if min_mac is None:
        from ..checks import load_thresholds

        min_mac = load_thresholds()["pairing"]["min_mac"]
    say = progress or (lambda msg: None)
    say("building the models")
    ms = build_models(v)
    full = ms["full"]
    und = {k: cases.modes(m) for k, m in ms.items()}
    dam = {k: damped_modes(m) for k, m in ms.items()}
    zeta = {k: _damping(ms[k], und[k], dam[k], below_hz, min_mac) for k in ms}
    g = dict(full.geometry)
    out: dict = {
        "schema_version": SCHEMA_VERSION,
        "case": {"vehicle": cases.describe(v), "variant": v.variant.value, "modal_values": v.modal_values,
                 "jc": v.jc, "below_hz": below_hz, "min_mac": min_mac, "geometry": g,
                 "bar_depth_m": v.bars.h if v.variant is not Variant.NONE else None},
        "models": {k: {"name": m.name, "description": MODEL_NAMES[k], "dof": m.n} for k, m in ms.items()},
    }

    say("pairing the modes")
    pairs = {k: {p.j: p for p in pair_modes(ms[k], und[k], full, und["full"], below_hz=below_hz, min_mac=min_mac)}
             for k in ("paper", "enriched")}
    table = []
    mf = und["full"]
    for j in np.flatnonzero(mf.frequency_hz < below_hz):
        row = {"label": mf.labels[j], "full": {"index": int(j), "frequency_hz": float(mf.frequency_hz[j]),
                                               "damping_ratio": zeta["full"].get(int(j))}}
        for k in ("paper", "enriched"):
            p = pairs[k].get(int(j))
            row[k] = None if p is None else {
                "index": p.i, "label": und[k].labels[p.i], "frequency_hz": p.freq_a,
                "damping_ratio": zeta[k].get(p.i), "error": p.rel_error, "mac": p.mac}
        table.append(row)
    out["modes"] = table
    out["unpaired"] = {k: [r["label"] for r in table if r[k] is None] for k in ("paper", "enriched")}
    out["mac"] = {k: _mac(ms[k], und[k], full, mf, below_hz) for k in ("paper", "enriched")}

    say("mode shapes")
    body_x = beam_grid(full, "body")
    bar_x = beam_grid(full, "bars") if full.has_bars else None
    out["grid"] = {"body_x_m": body_x.tolist(), "bar_x_m": None if bar_x is None else bar_x.tolist(),
                   "units": UNITS}
    shapes, still = [], []
    for row in table:
        rec = {"label": row["label"], "models": {}}
        got = {}
        for k in MODEL_KEYS:
            if row[k] is None:
                continue
            try:
                s, d = _shape_record(ms[k], und[k], row[k]["index"], body_x, bar_x)
            except ValueError:  # a mode of the bogies alone (e.g. bogie pitch without traction rods)
                continue
            got[k] = s
            rec["models"][k] = d
        if "full" not in got:
            still.append(row["label"])
            continue
        rec["difference"] = {}
        for k in ("paper", "enriched"):
            if k not in got:
                continue
            diff = {"body": (got[k].body.displacement - got["full"].body.displacement).tolist()}
            if got[k].bars is not None and got["full"].bars is not None:
                diff["bars"] = (got[k].bars.displacement - got["full"].bars.displacement).tolist()
            rec["difference"][k] = diff
        shapes.append(rec)
    out["shapes"] = shapes
    out["shapes_not_moving_the_beams"] = still

    say("curvature of body bending 1")
    out["curvature"] = _bending_curvature(v, ms, und, body_x)
    out["animation"] = _animation(v, ms, und, body_x, bar_x)

    say("FRFs")
    f = np.geomspace(*FRF_BAND_HZ, FRF_POINTS)
    points = ["body-centre", "bogie1", "bogie2"] + (["bar-centre"] if full.has_bars else [])
    frf = {"speed_kmh": FRF_SPEED_KMH, "freq_hz": f.tolist(), "points": points, "unit": "m/m", "models": {}}
    for k, m in ms.items():
        H = track_frf(m, f, points, speed_kmh=FRF_SPEED_KMH)
        frf["models"][k] = {"abs": H.magnitude.T.tolist(), "phase_deg": H.phase_deg.T.tolist()}
    out["frf"] = frf

    say("ride values")
    ride = {"speeds_kmh": RIDE_SPEEDS_KMH.tolist(), "point": "body-centre", "models": {}, "headline": {}}
    for k, m in ms.items():
        r = cases.ride(m, RIDE_SPEEDS_KMH, ("body-centre",))
        ride["models"][k] = {"rms_acceleration": r.rms_acceleration[:, 0].tolist(),
                             "comfort_index": r.comfort_index[:, 0].tolist()}
        h = cases.ride(m, HEADLINE_SPEEDS_KMH, ("body-centre",))
        ride["headline"][k] = {"speeds_kmh": list(HEADLINE_SPEEDS_KMH), "comfort_index": h.comfort_index[:, 0].tolist()}
    out["ride"] = ride

    say("attribution of the body-bending difference (finest meshes, up to 80 modes)")
    att = attribute_case(v, min_mac=min_mac, labels=(BENDING,))
    row = att["rows"][0] if att["rows"] else None
    out["attribution"] = {"label": BENDING, "models": CHAIN_MODELS, "row": row, "dropped": att["dropped"]}
    out["headline"] = _headline(out)
    return jsonable(out)


def _bending(ms, und):
    """{key: index of body bending 1} in each model that has it."""
    return {k: und[k].find(BENDING) for k in ms if BENDING in und[k].labels}


def _bending_curvature(v, ms, und, body_x) -> dict:
    rec = {"label": BENDING, "models": {}}
    for k, i in _bending(ms, und).items():
        s = mode_shape(ms[k], und[k], i, body_x=body_x)
        m = {"frequency_hz": s.frequency_hz, "curvature": s.body.curvature.tolist()}
        if v.variant is not Variant.NONE:
            m["supports"] = support_curvature(ms[k], und[k].shapes[:, i], s.factor)
        rec["models"][k] = m
    return rec


def _animation(v, ms, und, body_x, bar_x) -> dict:
    """Body bending 1 of the paper's model and the full model, of this vehicle and of the same
    vehicle without ABBs: body (and bars) displacement along x, scaled as in carriage.shapes."""
    rec = {"label": BENDING, "with_bars": {}, "without_bars": None}
    for k, i in _bending(ms, und).items():
        if k == "enriched":
            continue
        s = mode_shape(ms[k], und[k], i, body_x=body_x, bar_x=bar_x if ms[k].has_bars else None)
        rec["with_bars"][k] = {"frequency_hz": s.frequency_hz, "body": s.body.displacement.tolist(),
                               "bars": None if s.bars is None else s.bars.displacement.tolist()}
    plain = _counterpart_without_bars(v)
    if plain is not None:
        rec["without_bars"] = {}
        for k, m in (("paper", cases.paper(plain)), ("full", cases.full(plain))):
            md = cases.modes(m)
            s = mode_shape(m, md, md.find(BENDING), body_x=body_x)
            rec["without_bars"][k] = {"frequency_hz": s.frequency_hz, "body": s.body.displacement.tolist()}
    return rec


def _headline(out) -> dict:
    """Body bending 1 [Hz] and comfort index at 178 / 250 km/h per model, with errors vs full."""
    bend = {}
    for row in out["modes"]:
        if row["label"] == BENDING:
            bend = {k: (None if row[k] is None else row[k]["frequency_hz"]) for k in MODEL_KEYS}
            break
    h = {"body_bending_hz": bend, "comfort_index": {k: out["ride"]["headline"][k]["comfort_index"] for k in MODEL_KEYS},
         "speeds_kmh": list(HEADLINE_SPEEDS_KMH)}
    ff = bend.get("full")
    h["body_bending_error"] = {k: (None if bend.get(k) is None or not ff else bend[k] / ff - 1) for k in ("paper", "enriched")}
    nf = h["comfort_index"]["full"]
    h["comfort_error"] = {k: [a / b - 1 if b else math.nan for a, b in zip(h["comfort_index"][k], nf)]
                          for k in ("paper", "enriched")}
    return h
