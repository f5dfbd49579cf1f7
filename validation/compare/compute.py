"""The numbers of the comparison page, as one JSON-able dict (no figures, no HTML).

For one vehicle: the paper-faithful reduced model, the enriched basis and the full model
(validation.registry: "paper", "enriched", "full"), evaluated as one case against the full
model (validation.evaluation): MAC-paired modes and MAC matrices, mode shapes along body and bars
(carriage.shapes), the curvature of body bending 1 at the supports, FRFs, ride values against
speed, the headline numbers (the run_all headline's case, validation.studies.headline) and the
attribution of the body-bending-1 frequency difference (validation.studies.attribution).
Frequencies Hz, lengths m, speeds km/h, accelerations m/s², errors as fractions.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from carriage.frf import track_frf
from carriage.modes import damped_modes
from carriage.pairing import mac_matrix, observation_rows, pair_modes
from carriage.parameters import Variant, Vehicle
from carriage.shapes import UNITS, beam_grid, mode_shape, support_curvature
from carriage.track import OREB176
from carriage.validate import number

from ..catalogue import describe
from ..evaluation import BENDING, FRF_SPEED_KMH, PAIR_MARGIN, Case, CaseResult, evaluate, shipped_min_mac
from ..registry import ENRICHED, FULL, PAPER, ModelCache
from ..study import as_json
from ..studies import headline as headline_study
from ..studies.attribution import MODELS as CHAIN_MODELS
from ..studies.attribution import attribute

SCHEMA_VERSION = 2
MODEL_KEYS = ("paper", "enriched", "full")
MODEL_NAMES = {"paper": "paper-sized reduced model (1 body + 1 bar mode, the vehicle's choices)",
               "enriched": "enriched basis (like-for-like)", "full": "full model (Exudyn, like-for-like)"}
DEFAULT_BELOW_HZ = 30.0
MAX_BELOW_HZ = 100.0  # the FRF band's upper end
FRF_BAND_HZ = (0.5, 100.0)
FRF_POINTS = 1500  # log-spaced: 0.08 Hz at 22 Hz, within the bars' half-power width 0.11 Hz
RIDE_SPEEDS_KMH = tuple(np.arange(0.0, 251.0, 10.0))


def check_below_hz(below_hz) -> float:
    """--below-hz [Hz] in (0, MAX_BELOW_HZ]; ValueError naming it otherwise."""
    return number("--below-hz", below_hz, "Hz", high=MAX_BELOW_HZ, high_inclusive=True)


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


def _shape_record(model, modes, index, body_x, bar_x):
    s = mode_shape(model, modes, index, body_x=body_x, bar_x=bar_x if model.has_bars else None)
    d = s.as_dict()
    d["body"].pop("x_m")
    if d["bars"] is not None:
        d["bars"].pop("x_m")
    return s, d


def compute(v: Vehicle, *, below_hz: float = DEFAULT_BELOW_HZ, min_mac: float | None = None, track=OREB176("low"),
            progress=None, models: ModelCache | None = None) -> dict:
    """Every number of the page for vehicle ``v`` (see the module docstring); modes below
    ``below_hz`` [Hz] are tabulated and drawn; ``min_mac`` defaults to the thresholds'; ride
    values on ``track``. ``progress(message)`` is told of each stage."""
    below_hz = check_below_hz(below_hz)
    min_mac = shipped_min_mac() if min_mac is None else min_mac
    say = progress or (lambda msg: None)
    cache = ModelCache() if models is None else models
    say("building the models and pairing the modes")
    r = evaluate(Case(v, (PAPER, ENRICHED), reference=FULL, track=track, speeds_kmh=RIDE_SPEEDS_KMH, band_hz=below_hz,
                      min_mac=min_mac, name=describe(v)), cache)
    out = {"schema_version": SCHEMA_VERSION, "case": _case(v, r, below_hz, min_mac),
           "models": {k: {"name": r.results[k].model.name, "description": MODEL_NAMES[k], "dof": r.results[k].n_dof}
                      for k in MODEL_KEYS}}
    out["modes"] = _mode_table(r, below_hz, min_mac)
    out["unpaired"] = {k: [row["label"] for row in out["modes"] if row[k] is None] for k in ("paper", "enriched")}
    out["mac"] = {k: _mac(r.results[k].model, r.results[k].modes, r.reference.model, r.reference.modes, below_hz)
                  for k in ("paper", "enriched")}
    say("mode shapes")
    out.update(_shapes(v, r, out["modes"], cache))
    say("FRFs")
    out["frf"] = _frf(r)
    say("ride values")
    out["ride"] = {"speeds_kmh": list(RIDE_SPEEDS_KMH), "point": "body-centre",
                   "models": {k: {"rms_acceleration": r.results[k].ride.rms_acceleration[:, 0].tolist(),
                                  "comfort_index": r.results[k].ride.comfort_index[:, 0].tolist()} for k in MODEL_KEYS}}
    out["headline"] = headline(v, track, min_mac, cache)
    say("attribution of the body-bending difference (finest meshes, up to 80 modes)")
    att = attribute(v, min_mac=min_mac, models=cache, labels=(BENDING,))
    out["attribution"] = {"label": BENDING, "models": CHAIN_MODELS,
                          "row": as_json(att.rows[0]) if att.rows else None, "dropped": as_json(att.dropped)}
    return as_json(out)


def _case(v, r: CaseResult, below_hz, min_mac) -> dict:
    return {"vehicle": describe(v), "variant": v.variant.value, "modal_values": v.modal_values, "jc": v.jc,
            "below_hz": below_hz, "min_mac": min_mac, "geometry": dict(r.reference.model.geometry),
            "bar_depth_m": v.bars.h if v.variant is not Variant.NONE else None}


def _mode_table(r: CaseResult, below_hz, min_mac) -> list:
    """Per full-model mode below the band: its partner in each reduced model, with damping ratios."""
    zeta = {k: _damping(r.results[k].model, r.results[k].modes, damped_modes(r.results[k].model), below_hz, min_mac)
            for k in MODEL_KEYS}
    table = []
    for j, p0 in enumerate(r.comparisons["paper"].pairs):
        jf = p0.reference_index
        row = {"label": p0.label, "full": {"index": jf, "frequency_hz": p0.reference_hz,
                                           "damping_ratio": zeta["full"].get(jf)}}
        for k in ("paper", "enriched"):
            p = r.comparisons[k].pairs[j]
            row[k] = None if p.hz is None else {
                "index": p.index, "label": r.results[k].modes.labels[p.index], "frequency_hz": p.hz,
                "damping_ratio": zeta[k].get(p.index), "error": p.error, "mac": p.mac}
        table.append(row)
    return table


def _shapes(v, r: CaseResult, table, cache) -> dict:
    full = r.reference.model
    body_x = beam_grid(full, "body")
    bar_x = beam_grid(full, "bars") if full.has_bars else None
    shapes, still = [], []
    for row in table:
        rec, got = {"label": row["label"], "models": {}}, {}
        for k in MODEL_KEYS:
            if row[k] is None:
                continue
            try:
                s, d = _shape_record(r.results[k].model, r.results[k].modes, row[k]["index"], body_x, bar_x)
            except ValueError:  # a mode of the bogies alone (e.g. bogie pitch without traction rods)
                continue
            got[k], rec["models"][k] = s, d
        if "full" not in got:
            still.append(row["label"])
            continue
        rec["difference"] = {}
        for k in ("paper", "enriched"):
            if k in got:
                diff = {"body": (got[k].body.displacement - got["full"].body.displacement).tolist()}
                if got[k].bars is not None and got["full"].bars is not None:
                    diff["bars"] = (got[k].bars.displacement - got["full"].bars.displacement).tolist()
                rec["difference"][k] = diff
        shapes.append(rec)
    bending = {k: row[k]["index"] for row in table if row["label"] == BENDING for k in MODEL_KEYS if row[k]}
    return {"grid": {"body_x_m": body_x.tolist(), "bar_x_m": None if bar_x is None else bar_x.tolist(), "units": UNITS},
            "shapes": shapes, "shapes_not_moving_the_beams": still,
            "curvature": _bending_curvature(v, r, bending, body_x),
            "animation": _animation(v, r, bending, body_x, bar_x, cache)}


def _frf(r: CaseResult) -> dict:
    f = np.geomspace(*FRF_BAND_HZ, FRF_POINTS)
    points = ["body-centre", "bogie1", "bogie2"] + (["bar-centre"] if r.reference.model.has_bars else [])
    frf = {"speed_kmh": FRF_SPEED_KMH, "freq_hz": f.tolist(), "points": points, "unit": "m/m", "models": {}}
    for k in MODEL_KEYS:
        H = track_frf(r.results[k].model, f, points, speed_kmh=FRF_SPEED_KMH)
        frf["models"][k] = {"abs": H.magnitude.T.tolist(), "phase_deg": H.phase_deg.T.tolist()}
    return frf


def headline(v, track, min_mac, cache=None) -> dict:
    """Body bending 1 [Hz] and the comfort index at the headline speeds per model, with their
    errors against the full model (the case of the run_all headline), and the FRF errors at the
    paper's speed."""
    r = evaluate(headline_study.case(v, track, min_mac), cache)
    frf = evaluate(Case(v, (PAPER, ENRICHED), reference=FULL, frf_speeds_kmh=(FRF_SPEED_KMH,), min_mac=min_mac,
                        estimates=True), cache)
    reduced_keys = ("paper", "enriched")
    return {"body_bending_hz": {k: r.body_bending_hz(k) for k in MODEL_KEYS},
            "body_bending_error": {k: r.comparisons[k].body_bending_error for k in ("paper", "enriched")},
            "speeds_kmh": list(r.case.speeds_kmh),
            "comfort_index": {k: r.results[k].ride.comfort_index[:, 0].tolist() for k in MODEL_KEYS},
            "comfort_error": {k: r.comparisons[k].comfort_error[:, 0].tolist() for k in ("paper", "enriched")},
            "frf_speed_kmh": FRF_SPEED_KMH,
            "frf_error": {k: float(frf.comparisons[k].frf_error[0, 0]) for k in ("paper", "enriched")},
            # each reduced model's own estimates of those errors, made without the full model (docs/model.md §2.10)
            "body_bending_estimate": {k: r.estimates[k].body_bending for k in reduced_keys},
            "comfort_estimate": {k: r.estimates[k].comfort_error[:, 0].tolist() for k in reduced_keys},
            "frf_estimate": {k: float(frf.estimates[k].frf_error[0, 0]) for k in reduced_keys}}


def _bending_curvature(v, r: CaseResult, bending: dict, body_x) -> dict:
    """Curvature of body bending 1 (each model's MAC partner of the full model's) along the body."""
    rec = {"label": BENDING, "models": {}}
    for k, i in bending.items():
        m, md = r.results[k].model, r.results[k].modes
        s = mode_shape(m, md, i, body_x=body_x)
        out = {"frequency_hz": s.frequency_hz, "curvature": s.body.curvature.tolist()}
        if v.variant is not Variant.NONE:
            out["supports"] = support_curvature(m, md.shapes[:, i], s.factor)
        rec["models"][k] = out
    return rec


def _animation(v, r: CaseResult, bending: dict, body_x, bar_x, cache) -> dict:
    """Body bending 1 of the paper's model and the full model, of this vehicle and of the same
    vehicle without ABBs: body (and bars) displacement along x, scaled as in carriage.shapes."""
    rec = {"label": BENDING, "with_bars": {}, "without_bars": None}
    for k in ("paper", "full"):
        if k in bending:
            m, md = r.results[k].model, r.results[k].modes
            s = mode_shape(m, md, bending[k], body_x=body_x, bar_x=bar_x if m.has_bars else None)
            rec["with_bars"][k] = {"frequency_hz": s.frequency_hz, "body": s.body.displacement.tolist(),
                                   "bars": None if s.bars is None else s.bars.displacement.tolist()}
    if v.variant is not Variant.NONE:
        plain = evaluate(Case(replace(v, variant=Variant.NONE), (PAPER,), reference=FULL,
                              min_mac=r.case.min_mac), cache)
        pair = plain.comparisons["paper"].pair(BENDING)
        rec["without_bars"] = {}
        for k, i in (("paper", None if pair is None else pair.index), ("full", None if pair is None else
                                                                        pair.reference_index)):
            if i is not None:
                m, md = plain.results[k].model, plain.results[k].modes
                s = mode_shape(m, md, i, body_x=body_x)
                rec["without_bars"][k] = {"frequency_hz": s.frequency_hz, "body": s.body.displacement.tolist()}
    return rec
