"""Item 4: attribution of each difference between the paper's model and the full model.

For every mode below 30 Hz (paired by MAC with the full model's), the frequency difference
f_full − f_paper is split along a chain of models, each aligning one choice:

    paper-faithful (table values, Jc as printed, 1 mode)
    → Jc = mc lc²/12                              modelling choice: Jc
    → modal values integrated from the shapes      modelling choice: table vs integrated
    → N = 20 modes                                 truncation (1 → 20)
    → N = 80 modes                                 truncation (20 → 80)
    → N → ∞ (Richardson, observed order)           truncation (80 → ∞, estimated)
    → full model, finest mesh, body axially rigid  remainder (unexplained physics)
    → body axial stiffness as in the full model    modelling choice: body axial stiffness
    → default mesh                                 discretisation

Each step is the difference of two consecutive models of the chain, so the parts telescope:
they add up to f_full − f_paper (to round-off; ``closure_hz`` states it). Each difference is
classed by its largest share. :func:`attribute_case` does it for one vehicle (the study and
``python -m validation.compare`` use it).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from carriage.parameters import Variant
from carriage.pairing import pair_modes
from models import build_linear
from models.builder import BODY_AXIAL_STIFFNESS

from .. import cases
from ..figures import COLOURS, figure, legend, png
from ..study import Context, Figure, Result, Table
from .common import richardson
from .mesh import finest

# (step, from, to) along the chain; "inf" is the Richardson limit of l20, l40, l80
CHAIN = (("Jc", "paper", "jc"), ("table vs integrated", "jc", "l1"), ("truncation 1→20", "l1", "l20"),
         ("truncation 20→80", "l20", "l80"), ("truncation 80→∞ (est.)", "l80", "inf"),
         ("remainder", "inf", "ideal"), ("body axial stiffness", "ideal", "fine"),
         ("discretisation", "fine", "full"))
STEPS = tuple(step for step, _, _ in CHAIN)
MODELS = {"paper": "paper-faithful reduced model (table values, Jc as printed, 1 body mode)",
          "jc": "the same with Jc = mc lc²/12", "l1": "like-for-like reduced, 1 mode (integrated modal values)",
          "l20": "like-for-like reduced, 20 modes", "l40": "like-for-like reduced, 40 modes",
          "l80": "like-for-like reduced, 80 modes", "inf": "reduced, N → ∞ (Richardson from N = 20, 40, 80)",
          "ideal": "full model, finest mesh, body axial stiffness ×100",
          "fine": "full model, finest mesh", "full": "full model, default mesh"}
CLASS = {"Jc": "modelling choice", "table vs integrated": "modelling choice", "body axial stiffness":
         "modelling choice", "truncation 1→20": "truncation", "truncation 20→80": "truncation",
         "truncation 80→∞ (est.)": "truncation", "discretisation": "discretisation", "remainder": "unexplained"}
AGREE = 1e-4  # |full − paper| below this fraction of f: nothing to attribute
RIGID_AXIAL_FACTOR = 100.0  # body axial stiffness ×100: "axially rigid" for the remainder
BAND_HZ = 30.0


def _freqs(model, ref, mref, min_mac):
    pairs = pair_modes(model, cases.modes(model), ref, mref, below_hz=BAND_HZ, min_mac=min_mac)
    return {p.j: p.freq_a for p in pairs}


def chain_models(v) -> dict:
    """The models of the chain (keys of :data:`MODELS` but "inf" and "full"), for vehicle ``v``."""
    fine = finest()
    return {
        "paper": cases.paper(v),
        "jc": cases._reduced.build(replace(v, jc="uniform"), 1, 1),
        "l1": cases.reduced(v, 1),
        "l20": cases.reduced(v, 20),
        "l40": cases.reduced(v, 40),
        "l80": cases.reduced(v, 80),
        "ideal": build_linear(v.like_for_like(), *fine, body_axial_stiffness=RIGID_AXIAL_FACTOR * BODY_AXIAL_STIFFNESS),
        "fine": cases.full(v, *fine),
    }


def attribute_case(v, *, min_mac: float, labels=None) -> dict:
    """The attribution of f_full − f_paper for every full-model mode below 30 Hz (only those
    labelled ``labels`` when given) of vehicle ``v``; modes are paired by MAC (``min_mac``).

    Returns {"vehicle", "variant", "rows", "dropped"}; a row: label, paper_hz, full_hz,
    reduced20_hz, reduced80_hz, reduced_inf_hz, order (observed in N), "chain" (frequency of
    every model of :data:`MODELS` [Hz]), "parts" {step: Δf [Hz]}, "steps" (step, from, to,
    their frequencies, Δf, cumulative), total_hz, closure_hz (Σ parts − total), class,
    largest, paired_by_label, truncation_shrinks. "dropped": modes absent from part of the chain.
    """
    full = cases.full(v)
    mref = cases.modes(full)
    chain = chain_models(v)
    f = {k: _freqs(m, full, mref, min_mac) for k, m in chain.items()}
    rows, dropped = [], []
    for j in range(len(mref)):
        if mref.frequency_hz[j] >= BAND_HZ:
            break
        if labels is not None and mref.labels[j] not in labels:
            continue
        g, by_label = {}, []
        for k, m in chain.items():
            if j in f[k]:
                g[k] = f[k][j]
                continue
            md = cases.modes(m)  # no MAC partner: fall back to the mode of the same label
            if mref.labels[j] in md.labels:
                g[k] = float(md.frequency_hz[md.find(mref.labels[j])])
                by_label.append(k)
        if len(g) < len(chain):  # not in every model of the chain (e.g. absent at N = 1): said, not hidden
            dropped.append({"label": mref.labels[j], "full_hz": float(mref.frequency_hz[j]),
                            "absent_in": [k for k in chain if k not in g]})
            continue
        ff = float(mref.frequency_hz[j])
        g["inf"], order = richardson(g["l20"], g["l40"], g["l80"])
        g["full"] = ff
        parts = {step: g[b] - g[a] for step, a, b in CHAIN}
        total = ff - g["paper"]
        steps, acc = [], 0.0
        for step, a, b in CHAIN:
            acc += parts[step]
            steps.append({"step": step, "class": CLASS[step], "from": a, "to": b, "from_hz": g[a], "to_hz": g[b],
                          "delta_hz": parts[step], "cumulative_hz": acc})
        big = max(parts, key=lambda k: abs(parts[k]))
        cls = CLASS[big] if abs(total) > AGREE * ff else f"agree (|Δ| ≤ {100 * AGREE:g} %)"
        trunc_err = [abs(g[k] - ff) for k in ("l1", "l20", "l40", "l80")]
        rows.append({"label": mref.labels[j], "paper_hz": g["paper"], "full_hz": ff, "reduced20_hz": g["l20"],
                     "reduced80_hz": g["l80"], "reduced_inf_hz": g["inf"], "order": order,
                     "chain": {k: g[k] for k in MODELS}, "parts": parts, "steps": steps, "total_hz": total,
                     "closure_hz": sum(parts.values()) - total, "class": cls, "largest": big,
                     "paired_by_label": by_label,
                     "truncation_shrinks": bool(all(a >= b for a, b in zip(trunc_err, trunc_err[1:])))})
    return {"vehicle": cases.describe(v), "variant": v.variant.value, "rows": rows, "dropped": dropped}


def attribute(ctx: Context, v) -> dict:
    """:func:`attribute_case` with the thresholds' MAC limit."""
    return attribute_case(v, min_mac=ctx.thresholds["pairing"]["min_mac"])


def attribution_study(ctx: Context) -> Result:
    res = Result("attribution", "Attribution of discrepancies")
    res.data["bending"] = []
    bars = []
    for v in cases.catalogue().vehicles("attribution", ctx.quick):
        a = attribute(ctx, v)
        name = a["vehicle"]
        red1 = cases.modes(cases.paper(v))
        red80 = cases.modes(cases.reduced(v, 80))
        head = {"variant": name, "paper_hz": float(red1.frequency_hz[red1.find("carriage body bending 1")]),
                "converged_hz": float(red80.frequency_hz[red80.find("carriage body bending 1")]),
                "converged_modes": 80, "full_hz": None}
        table = []
        for r in a["rows"]:
            table.append([r["label"], round(r["paper_hz"], 4), round(r["full_hz"], 4),
                          round(r["full_hz"] - r["paper_hz"], 4)] +
                         [round(r["parts"][s], 4) for s in STEPS] + [
                             r["class"] + ("" if r["class"].startswith("agree") else f" ({r['largest']})"),
                                                                     "yes" if r["truncation_shrinks"] else "no",
                                                                     ", ".join(r["paired_by_label"]) or "—"])
            if r["label"] == "carriage body bending 1":
                head["full_hz"] = r["full_hz"]
                head["reduced20_hz"] = r["reduced20_hz"]
                head["reduced_inf_hz"] = r["reduced_inf_hz"]
                head["truncation_order"] = r["order"]
                head["parts"] = r["parts"]
                bars.append((name, r["parts"], r["full_hz"] - r["paper_hz"]))
                res.findings.append(
                    f"{name}: body bending full − paper = {r['full_hz'] - r['paper_hz']:+.3f} Hz, of which "
                    + ", ".join(f"{s} {r['parts'][s]:+.3f}" for s in STEPS) + f" Hz — {'mostly ' if not r['class'].startswith('agree') else ''}{r['class']}.")
            if r["label"] == "carriage body pitch" and v.variant is Variant.ABB:
                # the bars h below the body axis move longitudinally by h·θ in pitch: inertia
                # 2m h² that the reduced model (vertical bar motion only) does not have
                est = -0.5 * 2 * v.bars.m * v.bars.h**2 / v.carriage.Jc_uniform
                res.findings.append(
                    f"{name}: body pitch remainder (full − reduced N→∞) {100 * r['parts']['remainder'] / r['full_hz']:+.3f} %"
                    f"; the bars' longitudinal inertia 2m h², absent from the reduced model, predicts "
                    f"−½·2m h²/Jc = {100 * est:+.3f} %.")
        res.tables.append(Table(f"Frequency differences full − paper-faithful, split by cause [Hz] — {name}",
                                ["mode", "paper-faithful", "full", "full − paper"] + list(STEPS) +
                                ["class (largest share)", "truncation error shrinks with N",
                                 "paired by label (MAC < limit)"], table,
                                note="Steps: Jc → mc lc²/12; table → integrated modal values; 1 → 20 → 80 "
                                     "modes; 80 → ∞ by Richardson extrapolation with the observed order; remainder: "
                                     "full model (finest mesh, body axial stiffness ×100) − reduced N→∞; body "
                                     "axial stiffness back to the full model's; finest → default mesh. Where a "
                                     "model's mode has no MAC partner, the mode of the same label is used "
                                     "(listed in the last column: the shapes differ, not only the frequency)."))
        if a["dropped"]:
            res.findings.append(
                f"{name}: not attributed (absent from part of the chain) — " + "; ".join(
                    f"{d['label']} ({d['full_hz']:.3f} Hz; none in: {', '.join(d['absent_in'])})" for d in a["dropped"])
                + ". See the truncation study for these modes.")
        res.data[name] = a
        res.data["bending"].append(head)
    if bars:
        fig, axes = figure(2, 1, width=9.0, height=3.8)
        x = np.arange(len(bars))
        w = 0.8 / len(STEPS)
        for ax, scale in zip(axes[:, 0], ("linear", "symlog")):
            for k, s in enumerate(STEPS):
                ax.bar(x + (k - len(STEPS) / 2 + 0.5) * w, [b[1][s] for b in bars], w,
                       color=COLOURS[k % len(COLOURS)], label=f"{s} ({CLASS[s]})")
            ax.plot(x, [b[2] for b in bars], "k_", ms=30, mew=2, label="total: full − paper-faithful")
            ax.set_xticks(x, [b[0] for b in bars], fontsize=7, rotation=10)
            ax.set_ylabel("frequency difference [Hz]")
            ax.axhline(0, color="k", lw=0.5)
            ax.grid(True, axis="y", alpha=0.3)
            if scale == "symlog":
                ax.set_yscale("symlog", linthresh=1e-4)
                ax.set_title("the same on a symmetric-log scale (linear within ±0.1 mHz): the small shares", fontsize=9)
            else:
                ax.set_title("Body bending frequency: full model − paper-faithful reduced model, split by cause",
                             fontsize=9)
                legend(ax, fontsize=6, ncol=2)
        res.figures.append(Figure("attribution_bending", "Attribution of the body-bending frequency difference",
                                  png(fig)))
    return res
