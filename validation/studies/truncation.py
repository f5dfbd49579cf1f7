"""Item 3: modal truncation — the like-for-like reduced model with more and more bending
modes (body and bars alike) against the full model, for each variant."""

from __future__ import annotations

import numpy as np

from carriage.modes import undamped_modes
from carriage.parameters import Variant
from carriage.pairing import pair_modes, unpaired

from .. import cases
from ..checks import at_most, missing
from ..figures import COLOURS, figure, legend, png
from ..study import Context, Figure, Result, Table
from .common import RICHARDSON_ORDERS, peak, richardson

MODE_COUNTS = (1, 2, 3, 5, 10, 20)  # the sequence of docs/model.md §7.5
EXTENDED = (40, 80)  # beyond it: the convergence rate and the "converged" model
CHECK_N = 160  # modes only: a second Richardson estimate from N = 40, 80, 160
BAND = (0.5, 30.0)  # [Hz] of the FRF error metrics


def frf_metrics(f, H, Href) -> dict:
    """Peak-frequency shift [Hz], peak-amplitude ratio and relative 2-norm over the grid.

    The peak is the reference's largest one in 0.5–30 Hz; the model's is its largest within a
    factor 1.5 of that frequency (the same resonance, not a different one that happens to be
    higher).
    """
    fr, ar = peak(f, Href, BAND)
    fp, ap = peak(f, H, (max(BAND[0], fr / 1.5), min(BAND[1], 1.5 * fr)))
    norm = float(np.linalg.norm(H - Href) / np.linalg.norm(Href))
    return {"peak_shift_hz": fp - fr, "peak_ratio": ap / ar, "rel_norm": norm, "peak_hz": fp, "ref_peak_hz": fr}


def ride_errors(rv, rref) -> dict:
    """Max over speeds > 0 of |relative error| of r.m.s. and comfort index, per point."""
    pos = rref.speed_kmh > 0
    e_rms = np.abs(rv.rms_acceleration[pos] / rref.rms_acceleration[pos] - 1.0)
    e_n = np.abs(rv.comfort_index[pos] / rref.comfort_index[pos] - 1.0)
    return {"rms_max_rel": e_rms.max(axis=0).tolist(), "comfort_max_rel": e_n.max(axis=0).tolist(),
            "comfort_rel_by_speed": (rv.comfort_index[pos, 0] / rref.comfort_index[pos, 0] - 1.0).tolist()}


def convergence(ctx: Context, v) -> dict:
    """Every error of every reduced model of ``v`` against the reference (the full model)."""
    th = ctx.thresholds
    ref = cases.full(v)
    mref = cases.modes(ref)
    points = ["body-centre", "bogie1"] + (["bar-centre"] if v.variant is Variant.ABB else [])
    f = cases.metric_grid()
    Href = cases.frf(ref, f, points, acceleration=True)
    speeds = cases.truncation_speeds(ctx.quick)
    rref = cases.ride(ref, speeds)
    entries = []
    for key in ("paper",) + MODE_COUNTS + EXTENDED:
        model = cases.paper(v) if key == "paper" else cases.reduced(v, key)
        md = cases.modes(model)
        pairs = pair_modes(model, md, ref, mref, below_hz=30.0, min_mac=th["pairing"]["min_mac"])
        H = cases.frf(model, f, points, acceleration=True)
        e = {"modes": key, "n_dof": model.n,
             "pairs": [{"label": p.label, "ref_hz": p.freq_b, "hz": p.freq_a, "rel": p.rel_error, "mac": p.mac}
                       for p in pairs],
             "unpaired": [mref.labels[j] for j in unpaired(pairs, mref, 30.0)],
             "frf": {pt: frf_metrics(f, H[:, k], Href[:, k]) for k, pt in enumerate(points)},
             "ride": ride_errors(cases.ride(model, speeds), rref)}
        entries.append(e)
    model = cases.reduced(v, CHECK_N)  # modes only (its FRF and ride values are not needed)
    check = pair_modes(model, undamped_modes(model, below_hz=60.0), ref, mref, below_hz=30.0,
                       min_mac=th["pairing"]["min_mac"])
    return {"check_hz": {p.label: p.freq_a for p in check},
            "vehicle": cases.describe(v), "variant": v.variant.value, "reference": "full model",
            "points": points, "entries": entries}


def _series(conv, label):
    xs, ys = [], []
    for e in conv["entries"]:
        if e["modes"] == "paper":
            continue
        for p in e["pairs"]:
            if p["label"] == label:
                xs.append(e["modes"])
                ys.append(abs(p["rel"]))
    return xs, ys


def _figure(conv) -> bytes:
    fig, axes = figure(2, 2, width=6.0, height=4.2)
    ents = [e for e in conv["entries"] if e["modes"] != "paper"]
    paper = conv["entries"][0]
    ns = [e["modes"] for e in ents]
    ref = conv["reference"]
    ax = axes[0, 0]
    labels = sorted({p["label"] for e in ents for p in e["pairs"]}, key=lambda s: (not s.startswith("carriage"), s))
    for i, lab in enumerate(labels):
        x, y = _series(conv, lab)
        y = np.maximum(y, 1e-7)
        ax.loglog(x, y, "-o", ms=3, color=COLOURS[i % len(COLOURS)], label=lab)
    ax.axhline(0.005, color="grey", ls=":", label="0.5 %")
    ax.set_xlabel("bending modes per beam N")
    ax.set_ylabel("|f_reduced / f_ref − 1|")
    ax.set_title(f"Mode frequency error vs {ref}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    legend(ax, fontsize=6)
    ax = axes[0, 1]
    for k, pt in enumerate(conv["points"]):
        ax.loglog(ns, [e["frf"][pt]["rel_norm"] for e in ents], "-o", ms=3, color=COLOURS[k], label=pt)
        ax.loglog([1], [paper["frf"][pt]["rel_norm"]], "*", ms=9, color=COLOURS[k], label=f"{pt}, paper-faithful")
    ax.set_xlabel("bending modes per beam N")
    ax.set_ylabel("‖H − H_ref‖ / ‖H_ref‖ (0.5–30 Hz)")
    ax.set_title("Damped acceleration FRF, relative error norm (200 km/h)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    legend(ax)
    ax = axes[1, 0]
    for k, pt in enumerate(conv["points"]):
        ax.semilogx(ns, [e["frf"][pt]["peak_shift_hz"] for e in ents], "-o", ms=3, color=COLOURS[k],
                    label=f"{pt}: peak shift")
    ax.set_xlabel("bending modes per beam N")
    ax.set_ylabel("peak-frequency shift f_peak − f_peak,ref [Hz]")
    ax2 = ax.twinx()
    for k, pt in enumerate(conv["points"]):
        ax2.semilogx(ns, [e["frf"][pt]["peak_ratio"] for e in ents], "--s", ms=3, color=COLOURS[k],
                     label=f"{pt}: amplitude ratio")
    ax2.set_ylabel("peak-amplitude ratio (dashed)")
    ax.set_title("Largest FRF peak in 0.5–30 Hz:\nfrequency shift (solid), amplitude ratio (dashed)", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    legend(ax, loc="upper right")
    ax = axes[1, 1]
    for k, pt in enumerate(cases.RIDE_POINTS):
        ax.loglog(ns, np.maximum([e["ride"]["comfort_max_rel"][k] for e in ents], 1e-7), "-o", ms=3,
                  color=COLOURS[k], label=f"comfort index, {pt}")
        ax.loglog(ns, np.maximum([e["ride"]["rms_max_rel"][k] for e in ents], 1e-7), "--s", ms=3,
                  color=COLOURS[k], label=f"r.m.s. acceleration, {pt}")
    ax.set_title("Ride values: max relative error over 20–250 km/h", fontsize=9)
    ax.set_xlabel("bending modes per beam N")
    ax.set_ylabel("max |relative error|")
    ax.grid(True, which="both", alpha=0.3)
    legend(ax, fontsize=6)
    fig.suptitle(f"Modal truncation, {conv['vehicle']}: like-for-like reduced model with N modes vs {ref}", fontsize=10)
    return png(fig)


def _tables(conv) -> list[Table]:
    ents = conv["entries"]
    keys = [e["modes"] for e in ents]
    labels = []
    for e in ents:
        for p in e["pairs"]:
            if p["label"] not in labels:
                labels.append(p["label"])
    ref_hz = {p["label"]: p["ref_hz"] for e in ents for p in e["pairs"]}
    rows = []
    for lab in labels:
        row = [lab, round(ref_hz[lab], 4)]
        for e in ents:
            p = next((p for p in e["pairs"] if p["label"] == lab), None)
            row.append(None if p is None else round(100 * p["rel"], 3))
        rows.append(row)
    t1 = Table(f"Mode frequency error [%] vs {conv['reference']} — {conv['vehicle']}",
               ["mode", "reference [Hz]"] + [f"N={k}" if k != "paper" else "paper-faithful" for k in keys], rows,
               note="Paired by MAC on shared physical outputs; blank: no partner with MAC ≥ the pairing limit.")
    rows = []
    for e in ents:
        r = [e["modes"], e["n_dof"]]
        for pt in conv["points"]:
            m = e["frf"][pt]
            r += [round(m["peak_shift_hz"], 4), round(m["peak_ratio"], 4), round(m["rel_norm"], 4)]
        r += [round(100 * x, 3) for x in e["ride"]["comfort_max_rel"]]
        rows.append(r)
    cols = ["N", "DOF"]
    for pt in conv["points"]:
        cols += [f"{pt}: peak shift [Hz]", f"{pt}: peak ratio", f"{pt}: rel. norm"]
    cols += [f"comfort max err [%], {pt}" for pt in cases.RIDE_POINTS]
    t2 = Table(f"FRF and ride errors vs {conv['reference']} — {conv['vehicle']}", cols, rows)
    return [t1, t2]


def extrapolated(conv) -> dict:
    """{label: (f∞, observed order, reference f)} for modes paired at N = 20, 40 and 80."""
    by = {e["modes"]: {p["label"]: p for p in e["pairs"]} for e in conv["entries"]}
    out = {}
    for lab, p80 in by[80].items():
        if lab in by[20] and lab in by[40]:
            finf, order = richardson(by[20][lab]["hz"], by[40][lab]["hz"], p80["hz"])
            out[lab] = (finf, order, p80["ref_hz"])
    return out


def _checks(ctx, conv) -> list:
    th = ctx.thresholds
    name = conv["vehicle"]
    nmax = th["converged"]["body_modes"]
    out = []
    e = next(e for e in conv["entries"] if e["modes"] == nmax)
    if conv["variant"] == "none":
        lim = th["none"]["frequency_rel"]
        for p in e["pairs"]:
            if p["ref_hz"] < th["none"]["below_hz"]:
                out.append(at_most(f"full vs reduced without ABBs: {p['label']}", abs(p["rel"]), lim,
                                   f"N = {nmax}, MAC {p['mac']:.3f}"))
    lim = th["converged"]["frequency_rel"]
    ext = extrapolated(conv)
    agree = th["converged"]["extrapolation_agreement_rel"]
    for lab, (finf, order, ref) in ext.items():
        hz = {e["modes"]: p["hz"] for e in conv["entries"] for p in e["pairs"] if p["label"] == lab}
        if lab in conv.get("check_hz", {}) and 40 in hz and 80 in hz:
            finf2, order2 = richardson(hz[40], hz[80], conv["check_hz"][lab])
            out.append(at_most(f"converged reduced: {name}, {lab}, Richardson estimates from N = 20/40/80 and "
                               f"40/80/{CHECK_N} agree", abs(finf2 - finf) / ref, agree,
                               f"f∞ {finf:.5f} vs {finf2:.5f} Hz (orders {order:.2f}, {order2:.2f})"))
        else:
            out.append(missing(f"converged reduced: {name}, {lab}, Richardson estimates agree", agree,
                               f"mode not paired at N = 40, 80 and {CHECK_N}"))
        lo, hi = RICHARDSON_ORDERS
        how = (f"Richardson from N = 20, 40, 80, observed order {order:.2f}" if lo <= order <= hi else
               f"N = 80 value, not extrapolated (observed order {order:.2f} outside [{lo:g}, {hi:g}])")
        out.append(at_most(f"converged reduced (N→∞) vs full below 30 Hz: {name}, {lab}", abs(finf / ref - 1.0), lim,
                           how))
    for p in e["pairs"]:  # paired at N = 80 but not at 20 and 40: cannot be extrapolated, never dropped
        if p["label"] not in ext:
            out.append(missing(f"converged reduced (N→∞) vs full below 30 Hz: {name}, {p['label']}", lim,
                               "paired at N = 80 but not at N = 20 and 40: no extrapolation"))
    out.append(at_most(f"converged reduced vs full: {name}, full-model modes below 30 Hz without a MAC partner",
                       len(e["unpaired"]), 0, ", ".join(e["unpaired"])))
    lim = th["converged"]["frf_rel_norm"]
    out.append(at_most(f"converged reduced (N={nmax}) vs full: {name}, acceleration FRF at body centre, "
                       "relative norm 0.5–30 Hz", e["frf"]["body-centre"]["rel_norm"], lim))
    return out


def _study(ctx: Context, vehicles, name: str) -> Result:
    res = Result(name, name)
    for v in vehicles:
        conv = convergence(ctx, v)
        tag = conv["vehicle"].replace(" ", "_").replace("=", "").replace("–", "-").replace("∞", "inf")
        res.figures.append(Figure(f"truncation_{tag}", f"Modal truncation convergence — {conv['vehicle']}",
                                  _figure(conv)))
        res.tables += _tables(conv)
        res.checks += _checks(ctx, conv)
        res.data[conv["vehicle"]] = conv
        bend = [(e["modes"], p["rel"]) for e in conv["entries"] for p in e["pairs"]
                if p["label"] == "carriage body bending 1"]
        if bend:
            d = dict(bend)

            def pct(key):
                return f"{100 * d[key]:+.2f} %" if key in d else "no MAC partner"

            res.findings.append(
                f"{conv['vehicle']}: body bending error vs {conv['reference']}: paper-faithful {pct('paper')}, "
                f"N=1 {pct(1)}, N=20 {pct(20)}, N=80 {pct(80)}.")
        frf = {e["modes"]: e["frf"] for e in conv["entries"] if e.get("frf")}
        if 80 in frf and "bar-centre" in frf[80]:
            r = {n: frf[n]["bar-centre"]["rel_norm"] for n in (20, 80) if n in frf}
            lim = ctx.thresholds["converged"]["frf_rel_norm"]
            verdict = ("not converged by the modal series even at N = 80" if r[80] > lim else
                       "converging slowly")
            res.findings.append(
                f"{conv['vehicle']}: bar-centre acceleration FRF {verdict} — relative norm 0.5–30 Hz vs "
                f"{conv['reference']} {r.get(20, float('nan')):.2f} at N = 20, {r[80]:.2f} at N = 80 (the bars' "
                f"lightly damped bounce, ζ = 0.0025, turns a small frequency error into a large FRF error; "
                f"reported, not gated).")
    return res


def truncation_reference(ctx: Context) -> Result:
    """Without ABBs and the ABBs–spring model."""
    return _study(ctx, cases.catalogue().vehicles("truncation-ref", ctx.quick), "truncation-ref")


def truncation_abb(ctx: Context) -> Result:
    """The new ABB model at each kz (the paper's vehicle: K = ∞)."""
    return _study(ctx, cases.catalogue().vehicles("truncation-abb", ctx.quick), "truncation-abb")
