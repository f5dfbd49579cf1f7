"""The comparison page from the numbers of :func:`validation.compare.compute.compute`:
figures (PNG, one animated GIF) and a self-contained compare.html (images embedded as
base64). Nothing here computes a model; everything drawn is in the dict."""

from __future__ import annotations

import base64
import html
import os
import re
import tempfile

import numpy as np

from ..figures import COLOURS, MODEL_SHORT as SHORT, MODEL_STYLE as STYLE, figure, legend, png
from ..figures import mark_attachments as _marks
from ..report import CSS, html_table
SECTIONS = (("summary", "The answer for this case"), ("models", "The three models"),
            ("modes", "Modes, MAC-paired with the full model"), ("shapes", "Mode shapes along body and bars"),
            ("curvature", "Curvature of body bending 1"), ("animation", "Body bending 1, animated"),
            ("frf", "Frequency responses"), ("ride", "Ride values against speed"),
            ("attribution", "Why body bending 1 differs: attribution"))
GIF_FRAMES = 16
GIF_FPS = 10


def slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_")


def _mac_figure(d) -> bytes:
    fig, axes = figure(1, 2, width=6.2, height=5.0)
    im = None
    for ax, k in zip(axes[0], ("paper", "enriched")):
        m = d["mac"][k]
        a = np.array(m["mac"], dtype=float) if m["mac"] else np.zeros((0, 0))
        im = ax.imshow(a, vmin=0, vmax=1, cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(m["columns"])), [f"{c['label']} {c['frequency_hz']:.2f} Hz" for c in m["columns"]],
                      rotation=70, fontsize=6, ha="right")
        ax.set_yticks(range(len(m["rows"])), [f"{r['label']} {r['frequency_hz']:.2f} Hz" for r in m["rows"]],
                      fontsize=6)
        ax.set_xlabel("full-model mode (frequency [Hz])")
        ax.set_ylabel(f"{SHORT[k]} model mode (frequency [Hz])")
        ax.set_title(f"MAC: {SHORT[k]} model vs full model (shared outputs)", fontsize=9)
    if im is not None:
        fig.colorbar(im, ax=axes[0].tolist(), shrink=0.8, label="MAC [-] (legend: colour)")
    return png(fig)


def _shape_figure(d, rec) -> bytes:
    g = d["case"]["geometry"]
    has_bars = any(m["bars"] is not None for m in rec["models"].values())
    nrow = 2 if has_bars else 1
    fig, axes = figure(nrow, 2, width=6.0, height=3.0)
    parts = [("body", np.array(d["grid"]["body_x_m"]), "xc [m] from the body's rear end")]
    if has_bars:
        parts.append(("bars", np.array(d["grid"]["bar_x_m"]), "x [m] from the bars' rear end"))
    for r, (part, x, xlabel) in enumerate(parts):
        ax, dx = axes[r]
        for k, m in rec["models"].items():
            if m[part] is None:
                continue
            ax.plot(x, m[part]["displacement"], label=f"{SHORT[k]} {m['frequency_hz']:.3f} Hz", **STYLE[k])
        for k, diff in rec["difference"].items():
            if part in diff:
                dx.plot(x, diff[part], label=f"{SHORT[k]} − full", **STYLE[k])
        for a in (ax, dx):
            _marks(a, g, part)
            a.set_xlabel(xlabel)
            a.grid(alpha=0.3)
            a.axhline(0, color="k", lw=0.4)
        ax.set_ylabel(f"{part} displacement [-] (unit max)")
        dx.set_ylabel("shape difference [-]")
        ax.set_title(f"{rec['label']}: {part} shape, all models", fontsize=9)
        dx.set_title(f"{rec['label']}: {part} shape minus the full model's", fontsize=9)
        legend(ax, fontsize=6)
        legend(dx, fontsize=6)
    return png(fig)


def _curvature_figure(d) -> bytes:
    c = d["curvature"]
    g = d["case"]["geometry"]
    x = np.array(d["grid"]["body_x_m"])
    fig, axes = figure(1, 1, width=9.0, height=3.8)
    ax = axes[0, 0]
    for k, m in c["models"].items():
        lab = f"{SHORT[k]} {m['frequency_hz']:.3f} Hz"
        if "supports" in m:
            r = m["supports"]["ratio_outside_inside"]
            lab += f"; |κ| outside/inside the supports {abs(r[0]):.2f}, {abs(r[1]):.2f}"
        ax.plot(x, m["curvature"], label=lab, **STYLE[k])
    _marks(ax, g)
    ax.axhline(0, color="k", lw=0.4)
    ax.set_xlabel("xc [m] from the body's rear end")
    ax.set_ylabel("curvature [1/m²] (shape of unit max displacement)")
    ax.set_title(f"{c['label']}: body curvature, paper-sized vs enriched vs full model "
                 "(the full model's jumps at the supports are the bars' concentrated moments)", fontsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    return png(fig)


def _frf_figure(d) -> bytes:
    fr = d["frf"]
    f = np.array(fr["freq_hz"])
    pts = fr["points"]
    fig, axes = figure(2, len(pts), width=4.2, height=3.2)
    names = {"body-centre": "body centre", "bogie1": "above bogie 1", "bogie2": "above bogie 2",
             "bar-centre": "bar centre"}
    for j, p in enumerate(pts):
        for k, m in fr["models"].items():
            H = np.array(m["abs"][j])
            axes[0, j].plot(f, H, label=SHORT[k], **STYLE[k])
            axes[1, j].plot(f, (2 * np.pi * f) ** 2 * H, label=SHORT[k], **STYLE[k])
        for i, (q, unit) in enumerate((("displacement", "[m/m]"), ("acceleration", "[(m/s²)/m]"))):
            ax = axes[i, j]
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlim(*f[[0, -1]])
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(f"|{q} FRF| {unit}")
            ax.set_title(f"{names.get(p, p)}: damped {q} FRF, {fr['speed_kmh']:g} km/h", fontsize=8)
            ax.grid(True, which="both", alpha=0.3)
            legend(ax, fontsize=6)
    return png(fig)


def _ride_figure(d) -> bytes:
    r = d["ride"]
    v = np.array(r["speeds_kmh"])
    fig, axes = figure(1, 2, width=5.4, height=3.6)
    for ax, q, lab in zip(axes[0], ("rms_acceleration", "comfort_index"),
                          ("r.m.s. acceleration [m/s²]", "comfort index N [-]")):
        for k, m in r["models"].items():
            ax.plot(v, m[q], label=SHORT[k], **STYLE[k])
        ax.set_xlabel("speed [km/h]")
        ax.set_ylabel(lab)
        ax.set_xlim(v[0], v[-1])
        ax.grid(alpha=0.3)
        ax.set_title(f"{lab.split(' [')[0]} at the body centre, ORE B176 low: all models", fontsize=8)
        legend(ax, fontsize=7)
    return png(fig)


def _attribution_figure(d) -> bytes:
    a = d["attribution"]["row"]
    fig, axes = figure(1, 1, width=9.0, height=3.8)
    ax = axes[0, 0]
    steps = a["steps"]
    x = np.arange(len(steps) + 2)
    ax.bar(0, a["paper_hz"], color="0.6", label="paper-sized model")
    for i, s in enumerate(steps, 1):
        lo = s["from_hz"] if s["delta_hz"] >= 0 else s["to_hz"]
        ax.bar(i, abs(s["delta_hz"]), bottom=lo, color=COLOURS[(i - 1) % len(COLOURS)],
               label=f"{s['step']} ({s['class']}): {s['delta_hz']:+.4f} Hz")
    ax.bar(len(steps) + 1, a["full_hz"], color="0.3", label="full model")
    lo = min(a["paper_hz"], a["full_hz"])
    hi = max(a["paper_hz"], a["full_hz"])
    pad = 0.25 * (hi - lo) + 1e-3 * hi
    ax.set_ylim(lo - pad, hi + pad)
    ax.set_xticks(x, ["paper"] + [s["step"] for s in steps] + ["full"], rotation=20, fontsize=7, ha="right")
    ax.set_ylabel("body bending 1 frequency [Hz]")
    ax.set_title("Body bending 1: paper-sized model → full model, one choice at a time (the steps telescope)",
                 fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    legend(ax, fontsize=6, loc="upper right" if a["total_hz"] < 0 else "upper left")
    return png(fig)


def _gif(d) -> bytes:
    """Animated GIF: body bending 1 with bars (solid) and without (dashed), the paper-sized
    model (left) and the full model (right)."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    an = d["animation"]
    g = d["case"]["geometry"]
    x = np.array(d["grid"]["body_x_m"])
    xb = None if d["grid"]["bar_x_m"] is None else np.array(d["grid"]["bar_x_m"]) + g.get("l2", 0.0)
    keys = [k for k in ("paper", "full") if k in an["with_bars"]]
    fig, axes = figure(1, len(keys), width=5.4, height=3.2, dpi=75)
    bars = xb is not None and any(an["with_bars"][k]["bars"] is not None for k in keys)
    amp, drop = 0.35, (0.8 if bars else 0.0)  # drawn amplitude [-] and the bars' drawn depth below the body
    lines = []
    for ax, k in zip(axes[0], keys):
        w = an["with_bars"][k]
        lb, = ax.plot(x, 0 * x, color=COLOURS[3 if k == "full" else 0], lw=2,
                      label=f"with bars: {w['frequency_hz']:.2f} Hz")
        items = [(lb, np.array(w["body"]), 0.0)]
        if w["bars"] is not None and xb is not None:
            lr, = ax.plot(xb, 0 * xb - drop, color="0.3", lw=1.5, label="the bars (drawn below)")
            items.append((lr, np.array(w["bars"]), -drop))
        if an["without_bars"] and k in an["without_bars"]:
            o = an["without_bars"][k]
            lo, = ax.plot(x, 0 * x, color="0.5", lw=1.2, ls="--", label=f"without ABBs: {o['frequency_hz']:.2f} Hz")
            items.append((lo, np.array(o["body"]), 0.0))
        lines.append(items)
        _marks(ax, g)
        ax.set_xlim(0, g["lc"])
        ax.set_ylim(-drop - 1.5 * amp, 1.5 * amp)
        ax.set_xlabel("xc [m] from the body's rear end")
        ax.set_ylabel("displacement [-] (scaled)")
        ax.set_title(f"{an['label']}: {SHORT[k]} model", fontsize=9)
        ax.legend(fontsize=6, loc="lower right")

    def frame(i):
        s = np.sin(2 * np.pi * i / GIF_FRAMES)
        out = []
        for items in lines:
            for line, u, y0 in items:
                line.set_ydata(y0 + amp * s * u)
                out.append(line)
        return out

    fig.canvas.draw()  # lay out once, then keep it: constrained layout per frame costs ~4×
    fig.set_layout_engine("none")
    anim = FuncAnimation(fig, frame, frames=GIF_FRAMES, blit=False)
    fd, tmp = tempfile.mkstemp(suffix=".gif")
    os.close(fd)
    try:
        anim.save(tmp, writer=PillowWriter(fps=GIF_FPS))
        with open(tmp, "rb") as f:
            data = f.read()
    finally:
        os.unlink(tmp)
    return data


def figures(d) -> dict[str, bytes]:
    """{file name: bytes} of every figure of the page (PNG and one GIF), in page order."""
    out = {"mac.png": _mac_figure(d)}
    for i, rec in enumerate(d["shapes"], 1):
        out[f"shape_{i:02d}_{slug(rec['label'])}.png"] = _shape_figure(d, rec)
    if d["curvature"]["models"]:
        out["curvature_bending1.png"] = _curvature_figure(d)
    if d["animation"]["with_bars"]:
        out["bending1.gif"] = _gif(d)
    out["frf.png"] = _frf_figure(d)
    out["ride.png"] = _ride_figure(d)
    if d["attribution"]["row"] is not None:
        out["attribution.png"] = _attribution_figure(d)
    return out


def _img(name: str, data: bytes, alt: str, caption: str = "") -> str:
    mime = "image/gif" if name.endswith(".gif") else "image/png"
    b64 = base64.b64encode(data).decode("ascii")
    cap = f"<figcaption>{html.escape(caption or alt)}</figcaption>"
    return f"<figure><img alt='{html.escape(alt)}' src='data:{mime};base64,{b64}'>{cap}</figure>"


def _f(x, spec=".4f"):
    return None if x is None else format(x, spec)


def _pct(x, spec="+.3f"):
    return None if x is None else format(100 * x, spec)


def _summary(d) -> list[str]:
    """The answer for this case: the headline numbers, the attribution's largest part, the curvature."""
    h = d["headline"]
    p = [f"<h2 id='summary'>{SECTIONS[0][1]}</h2>"]
    rows = []
    for k in ("paper", "enriched", "full"):
        f = h["body_bending_hz"].get(k)
        err = h["body_bending_error"].get(k) if k != "full" else None
        est = (h.get("body_bending_estimate") or {}).get(k)
        N = h["comfort_index"][k]
        Ne = h["comfort_error"].get(k, [None] * len(N)) if k != "full" else [None] * len(N)
        Ns = (h.get("comfort_estimate") or {}).get(k) or [None] * len(N)
        rows.append([f"{SHORT[k]}: {d['models'][k]['name']}", d["models"][k]["dof"], _f(f), _pct(err), _pct(est, ".3f")] +
                    [x for n, e, s in zip(N, Ne, Ns) for x in (_f(n, ".3f"), _pct(e, "+.2f"), _pct(s, ".2f"))] +
                    [_pct(h["frf_error"].get(k), ".2f"), _pct((h.get("frf_estimate") or {}).get(k), ".2f")])
    p.append(html_table("", ["model", "DOF", "body bending 1 [Hz]", "vs full, actual [%]", "estimated [%]"] +
                        [x for s in h["speeds_kmh"] for x in (f"comfort index N, {s:g} km/h", "vs full, actual [%]",
                                                               "estimated [%]")] +
                        [f"body-centre FRF vs full, relative norm 0.5–30 Hz, {h['frf_speed_kmh']:g} km/h, actual [%]",
                         "estimated [%]"], rows))
    p.append("<p class='note'>actual: the error against the full model; estimated: the reduced model's own "
             "estimate of its |error|, made without the full model (a richer reduced reference with the bars' "
             "longitudinal inertia, plus a floor for what that reference misses; docs/model.md §2.10).</p>")
    att = d["attribution"]["row"]
    if att is not None:
        big = max(att["steps"], key=lambda s: abs(s["delta_hz"]))
        p.append(f"<p>Body bending 1: full − paper-sized = {att['total_hz']:+.4f} Hz; the largest part is "
                 f"<b>{html.escape(big['step'])}</b> ({html.escape(big['class'])}, {big['delta_hz']:+.4f} Hz). "
                 f"<a href='#attribution'>The whole attribution</a>.</p>")
    sup = {k: m["supports"]["ratio_outside_inside"][0] for k, m in d["curvature"]["models"].items() if "supports" in m}
    if "full" in sup:
        p.append("<p>Why: the full model's body curvature in bending 1 jumps at the bar supports (|κ| outside / "
                 f"inside {abs(sup['full']):.2f}×" + "".join(f", {SHORT[k]} {abs(v):.2f}×" for k, v in sup.items()
                                                              if k != "full") +
                 "): the bars act on the body through concentrated moments, which one smooth free-free mode "
                 "cannot draw. <a href='#curvature'>The curvature</a>.</p>")
    return p


def _modes(d, figs) -> list[str]:
    p = [f"<h2 id='modes'>{SECTIONS[2][1]}</h2>"]
    rows = []
    for r in d["modes"]:
        row = [r["label"], _f(r["full"]["frequency_hz"]), _f(r["full"]["damping_ratio"])]
        for k in ("paper", "enriched"):
            m = r[k]
            row += [None, None, None, None] if m is None else [
                _f(m["frequency_hz"]), _f(m["damping_ratio"]), _pct(m["error"]), _f(m["mac"], ".3f")]
        rows.append(row)
    cols = ["mode (full model's label)", "full [Hz]", "full ζ"]
    for k in ("paper", "enriched"):
        cols += [f"{SHORT[k]} [Hz]", f"{SHORT[k]} ζ", f"{SHORT[k]} vs full [%]", f"{SHORT[k]} MAC"]
    p.append("<div id='mode-table'>" + html_table(
        "", cols, rows, note="Frequencies of the undamped modes; damping ratios ζ of the damped mode paired "
                             "with each (MAC within the model); '—': no partner with MAC ≥ the limit.") + "</div>")
    p.append(_img("mac.png", figs["mac.png"], "MAC matrices of the reduced models against the full model"))
    p.append(f"<h2 id='shapes'>{SECTIONS[3][1]}</h2>")
    p.append("<p class='note'>Every shape scaled alike: rotated to real, unit max |displacement| over body "
             "and bars, the body centre moving up (carriage.shapes). Dash-dotted: suspensions lc1, lc2; "
             "dotted: bar supports l1, l2.</p>")
    for i, rec in enumerate(d["shapes"], 1):
        name = f"shape_{i:02d}_{slug(rec['label'])}.png"
        p.append(f"<h3 id='shape-{i:02d}'>{html.escape(rec['label'])}</h3>")
        p.append(_img(name, figs[name], f"Mode shape: {rec['label']}, all models, and the difference"))
    return p


def _curvature(d, figs) -> list[str]:
    p = [f"<h2 id='curvature'>{SECTIONS[4][1]}</h2>"]
    if "curvature_bending1.png" not in figs:
        return p + ["<p class='missing'>No model has a mode paired with the full model's body bending 1.</p>"]
    rows = []
    for k, m in d["curvature"]["models"].items():
        s = m.get("supports")
        rows.append([SHORT[k], _f(m["frequency_hz"])] + ([None] * 4 if s is None else [
            _f(s["inside"][0], ".5f"), _f(s["outside"][0], ".5f"), _f(s["ratio_outside_inside"][0], ".3f"),
            _f(s["ratio_outside_inside"][1], ".3f")]))
    p.append(html_table("", ["model", "frequency [Hz]", "κ inside at l2 [1/m²]", "κ outside at l2 [1/m²]",
                             "ratio outside/inside at l2", "ratio at l1"], rows,
                        note="Curvature just inside and just outside the bar supports (span between them is "
                             "inside). A smooth free-free mode gives a ratio of 1; the full model's jump is the "
                             "bars' concentrated moment."))
    p.append(_img("curvature_bending1.png", figs["curvature_bending1.png"], "Curvature of body bending 1"))
    return p


def _responses(figs) -> list[str]:
    p = [f"<h2 id='animation'>{SECTIONS[5][1]}</h2>"]
    if "bending1.gif" in figs:
        p.append(_img("bending1.gif", figs["bending1.gif"], "Animation of body bending 1, with and without bars",
                      "Body bending 1 of the paper-sized model (left) and the full model (right): with the bars "
                      "(solid; the bars drawn below the body) and the same vehicle without ABBs (dashed)."))
    p.append(f"<h2 id='frf'>{SECTIONS[6][1]}</h2>")
    p.append(_img("frf.png", figs["frf.png"], "Damped FRFs at the body centre, above the bogies and at the bar centre"))
    p.append(f"<h2 id='ride'>{SECTIONS[7][1]}</h2>")
    p.append(_img("ride.png", figs["ride.png"], "Ride values against speed at the body centre"))
    return p


def _attribution(d, figs) -> list[str]:
    p = [f"<h2 id='attribution'>{SECTIONS[8][1]}</h2>"]
    att = d["attribution"]["row"]
    if att is None:
        return p + ["<p class='missing'>Body bending 1 is not in every model of the chain: " +
                    html.escape(str(d["attribution"]["dropped"])) + "</p>"]
    models = d["attribution"]["models"]
    rows = [[s["step"], s["class"], models[s["from"]], models[s["to"]], _f(s["from_hz"]), _f(s["to_hz"]),
             _f(s["delta_hz"], "+.5f"), _f(s["cumulative_hz"], "+.5f")] for s in att["steps"]]
    p.append(html_table("", ["step", "kind", "from", "to", "from [Hz]", "to [Hz]", "Δf [Hz]", "cumulative [Hz]"], rows))
    closure = att["closure_hz"]
    rel = abs(closure) / abs(att["total_hz"]) if att["total_hz"] else 0.0
    p.append(f"<p id='closure'>Each step is the difference of two consecutive models, so the parts telescope: "
             f"Σ Δf = {sum(s['delta_hz'] for s in att['steps']):+.6f} Hz against full − paper-sized = "
             f"{att['total_hz']:+.6f} Hz; closure error {closure:.2e} Hz ({rel:.1e} of the difference). "
             + ("" if att["order"] is None else f"Truncation converges at the observed order {att['order']:.2f} in N.")
             + "</p>")
    p.append(_img("attribution.png", figs["attribution.png"], "Attribution of the body-bending-1 difference"))
    return p


def page(d, figs: dict[str, bytes]) -> str:
    """compare.html as one string; every image a data: URI."""
    case = d["case"]
    title = f"Why the models differ — {case['vehicle']}"
    p = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
         f"<style>{CSS}</style></head><body>", f"<h1>{html.escape(title)}</h1>",
         f"<p class='note'>Vehicle: {html.escape(case['vehicle'])} (modal values {case['modal_values']}, "
         f"Jc {case['jc']}); modes below {case['below_hz']:g} Hz; MAC pairing limit {case['min_mac']:g}. "
         f"Produced by <code>python -m validation.compare</code>. The models: docs/model.md §2 (reduced), §3 "
         f"(full), the attribution's steps §3.11 and §7.5.</p>"]
    p += _summary(d)
    p.append("<nav><h2 id='contents'>Contents</h2><ol>" + "".join(
        f"<li><a href='#{sid}'>{html.escape(t)}</a></li>" for sid, t in SECTIONS) + "</ol></nav>")
    p.append(f"<h2 id='models'>{SECTIONS[1][1]}</h2>")
    p.append(html_table("", ["key", "model", "DOF", "what it is"],
                        [[k, m["name"], m["dof"], m["description"]] for k, m in d["models"].items()]))
    p += _modes(d, figs) + _curvature(d, figs) + _responses(figs) + _attribution(d, figs)
    p.append("</body></html>\n")
    return "".join(p)
