"""The enriched basis in the report: the enriched basis (free-free modes + static corrections) against
the modal basis — error against number of DOF, and the enriched model against the full model."""

from __future__ import annotations

import math

import reduced
from carriage.parameters import Variant
from carriage.pairing import pair_modes, unpaired
from reduced.convergence import TOLERANCE, dof_error_curve, errors, plot_dof_error

from .. import cases
from ..checks import at_most
from ..figures import png
from ..study import Context, Figure, Result, Table
from .ride import HEADLINE_SPEEDS
from .truncation import frf_metrics


def enriched_study(ctx: Context) -> Result:
    res = Result("enriched", "Enriched basis")
    f = cases.metric_grid()
    for v in cases.catalogue().vehicles("enriched", ctx.quick):
        name = cases.describe(v)
        full = cases.full(v)
        against = "the full model"
        curves = dof_error_curve(v.like_for_like(), comfort=not ctx.quick, progress=False, ref=full,
                                 track=cases.catalogue().track)
        tag = name.replace(" ", "_").replace("=", "").replace("–", "-").replace("∞", "inf")
        res.figures.append(Figure(f"enriched_dof_error_{tag}", f"Error against DOF, modal vs enriched basis — {name}",
                                  png(plot_dof_error(curves, name, against)),
                                  f"reference: {against}; the dashed lines are the enriched basis's accuracy "
                                  "targets"))
        mf = cases.modes(full)
        Hf = cases.frf(full, f, ["body-centre"], acceleration=True)[:, 0]
        rows = []
        for label, model in [("modal, paper-faithful", cases.paper(v))] + [
                (f"enriched +{r} corrections", reduced.build(v.like_for_like(), basis="enriched", corrections=r))
                for r in (0, 1, 2, 3)] + [("modal, N = 20", cases.reduced(v, 20))]:
            pairs = pair_modes(model, cases.modes(model), full, mf, below_hz=30.0,
                               min_mac=ctx.thresholds["pairing"]["min_mac"])
            bend = next((p for p in pairs if p.label == "carriage body bending 1"), None)
            worst = max((abs(p.rel_error) for p in pairs), default=float("nan"))
            m = frf_metrics(f, cases.frf(model, f, ["body-centre"], acceleration=True)[:, 0], Hf)
            rows.append([label, model.n, None if bend is None else round(bend.freq_a, 4),
                         None if bend is None else round(100 * bend.rel_error, 3), round(100 * worst, 3),
                         len(unpaired(pairs, mf, 30.0)), round(m["rel_norm"], 4)])
        res.tables.append(Table(f"Enriched and modal bases against the full model — {name}",
                                ["model", "DOF", "body bending [Hz]", "error [%]", "worst mode < 30 Hz [%]",
                                 "full modes < 30 Hz unpaired", "body-centre acc. FRF rel. norm"], rows))
        res.data[name] = rows
        default = reduced.build(v.like_for_like(), basis="enriched")
        enr = [r for r in rows if r[0].startswith("enriched") and r[1] == default.n and r[3] is not None]
        if enr:
            d = enr[0]
            res.findings.append(
                f"{name}: enriched basis at its default size ({d[0]}, {d[1]} DOF): body bending {d[2]:.4f} Hz, "
                f"{d[3]:+.3f} % from the full model (modal N = 20, {rows[-1][1]} DOF: {rows[-1][3]:+.3f} %; "
                f"paper-faithful: {rows[0][3]:+.3f} %).")
    return res




def enriched_cases_study(ctx: Context) -> Result:
    """The enriched-basis gate (docs/model.md §7.5): the enriched basis at its default size against
    the full model on every case of §7.2 (like-for-like vehicles); the paper-sized modal basis beside it."""
    res = Result("enriched-cases", "Enriched basis against the full model, every case")
    th = ctx.thresholds["enriched"]
    chosen = cases.catalogue().enriched_cases(ctx.quick)
    rows, worst, worst_acc = [], {"frequency": 0.0, "frf": 0.0, "comfort": 0.0}, 0.0
    headline = []
    for name, v in chosen:
        full = cases.full(v)
        mac = ctx.thresholds["pairing"]["min_mac"]
        track = cases.catalogue().track
        model = reduced.build(v, basis="enriched")
        enr = errors(model, full, min_mac=mac, track=track)
        if _is_headline(v):
            headline.append(_headline(v, model, full, mac))
        plain = errors(reduced.build(v, basis="modal"), full, min_mac=mac, track=track)
        for key in worst:
            worst[key] = max(worst[key], enr[key])
            res.checks.append(at_most(f"enriched vs full, {name}: {_WHAT[key]}", enr[key], th[f"{key}_rel"],
                                      f"{enr['n_dof']} DOF; paper-sized modal basis ({plain['n_dof']} DOF): "
                                      f"{plain[key]:.4g}"))
        res.checks.append(at_most(f"enriched vs full, {name}: full-model modes < 30 Hz left unpaired",
                                  enr["unpaired"], 0))
        worst_acc = max(worst_acc, enr["frf_acceleration"])
        rows.append([name, enr["n_dof"], *(round(100 * enr[k], 4) for k in worst),
                     round(100 * enr["frf_acceleration"], 3), enr["unpaired"],
                     plain["n_dof"], *(_pct(plain[k]) for k in worst), _pct(plain["frf_acceleration"])])
        if v.variant is Variant.NONE:
            # "no worse than the plain one": against the modal basis of the same size
            same = errors(reduced.build(v, basis="modal", body_modes=enr["n_dof"] - 6), full, min_mac=mac,
                          track=track)
            for key in worst:
                res.checks.append(at_most(
                    f"without ABBs: enriched minus same-size modal basis, {_WHAT[key]}",
                    enr[key] - same[key], th["no_worse_abs"],
                    f"enriched {enr[key]:.4g}, modal with {same['n_dof']} DOF {same[key]:.4g}"))
    res.tables.append(Table(
        "Enriched basis (default size) and the paper-sized modal basis against the full model",
        ["case", "enriched DOF", "worst mode < 30 Hz [%]", "body-centre displacement FRF [%]",
         "comfort index [%]", "acceleration FRF (not gated) [%]", "unpaired", "modal DOF",
         "modal: worst mode [%]", "modal: displacement FRF [%]", "modal: comfort [%]",
         "modal: acceleration FRF [%]"], rows,
        note=f"Accuracy targets (docs/model.md §7.5): {100 * TOLERANCE['frequency']:g} % (modes), {100 * TOLERANCE['frf']:g} % "
             f"(relative norm of the paper's displacement FRF, 0.5–30 Hz, 200 km/h; its norm is dominated by "
             f"the rigid-body range, so the acceleration FRF's norm, which weights the bending range, is shown "
             f"beside it), {100 * TOLERANCE['comfort']:g} % (comfort index, 10–250 km/h). 'inf': a full-model "
             "mode below 30 Hz has no partner in the model. Part of what remains is the bars' longitudinal "
             "inertia, which only the full model has (body bending 2: ~0.3 %)."))
    res.data = {"rows": rows, "worst": worst, "worst_acceleration_frf": worst_acc, "headline": headline}
    if rows:
        sizes = sorted({r[1] for r in rows})
        res.findings.append(
            f"Enriched basis at its default size ({' or '.join(map(str, sizes))} DOF) on {len(rows)} cases against "
            f"the full model: worst mode below 30 Hz {100 * worst['frequency']:.3f} %, body-centre displacement "
            f"FRF {100 * worst['frf']:.3f} %, comfort index {100 * worst['comfort']:.3f} % (gates 0.5 / 2 / 1 %); "
            f"acceleration FRF, not gated: up to {100 * worst_acc:.2f} %.")
    return res


def _is_headline(v) -> bool:
    """The variants of the report's headline table: both references and the new ABB model with
    K = ∞ at the vehicle's bar length (each kz)."""
    return v.variant is not Variant.ABB or (math.isinf(v.fastening.K)
                                           and math.isclose(v.bars.l, cases.catalogue().vehicle.bars.l))


def _headline(v, model, full, min_mac) -> dict:
    """The enriched basis's headline numbers: body bending 1 [Hz] (MAC-paired with the full
    model's) and the comfort index at the body centre at the headline speeds (as the ride study)."""
    pairs = pair_modes(model, cases.modes(model), full, cases.modes(full), below_hz=30.0, min_mac=min_mac)
    bend = next((p.freq_a for p in pairs if p.label == "carriage body bending 1"), None)
    N = cases.ride(model, HEADLINE_SPEEDS, ("body-centre",)).comfort_index[:, 0]
    return {"variant": cases.describe(v), "dof": model.n, "body_bending_hz": bend,
            "speeds_kmh": list(HEADLINE_SPEEDS), "comfort_index": N.tolist()}


_WHAT = {"frequency": "worst mode < 30 Hz, relative", "frf": "body-centre FRF relative norm",
         "comfort": "comfort index, max relative error over speed"}


def _pct(x: float):
    return round(100 * x, 4) if x != float("inf") else "inf"
