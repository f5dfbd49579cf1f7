"""Body bending 1 along the body, for the headline cases: displacement and curvature of the
paper-sized reduced model, the enriched basis and the full model (carriage.shapes).

With the bars, the full model's curvature jumps at the supports — the bars act on the body
through concentrated moments there — which the paper's one smooth free-free mode cannot
draw: this is why its body-bending frequency is too high (the attribution study's
truncation share). ``python -m validation.compare`` shows the same for any one case.
"""

from __future__ import annotations

import reduced
from carriage.parameters import Variant, paper_vehicle
from carriage.shapes import beam_grid, mode_shape, support_curvature

from .. import cases
from ..figures import MODEL_SHORT, MODEL_STYLE, figure, legend, mark_attachments, png
from ..study import Context, Figure, Result, Table

LABEL = "carriage body bending 1"


def headline_vehicles():
    """The README's three headline cases: without ABBs, ABBs–spring, new ABB model kz = 1 GN/m, K = ∞."""
    return [paper_vehicle(Variant.NONE), paper_vehicle(Variant.SPRING), cases.abb(1e9)]


def bending_shapes(v) -> dict:
    """{model key: ModeShape of body bending 1} of the paper-sized, enriched and full models of
    ``v`` on the full model's body grid (both sides of every node and attachment point)."""
    ms = {"paper": cases.paper(v), "enriched": reduced.build(v.like_for_like(), basis="enriched"),
          "full": cases.full(v)}
    x = beam_grid(ms["full"], "body")
    out = {}
    for k, m in ms.items():
        md = cases.modes(m)
        i = md.find(LABEL)
        s = mode_shape(m, md, i, body_x=x)
        sup = support_curvature(m, md.shapes[:, i], s.factor) if v.variant is not Variant.NONE else None
        out[k] = (s, sup)
    return out


def shapes_study(ctx: Context) -> Result:
    res = Result("shapes", "Mode shapes: body bending 1, reduced vs full, with curvature")
    vs = headline_vehicles()
    fig, axes = figure(len(vs), 2, width=6.2, height=3.6)
    rows = []
    ratios = {}
    for r, v in enumerate(vs):
        name = cases.describe(v)
        got = bending_shapes(v)
        g = v.geometry
        rec = {}
        for k, (s, sup) in got.items():
            lab = f"{MODEL_SHORT[k]} {s.frequency_hz:.3f} Hz"
            axes[r, 0].plot(s.body.x, s.body.displacement, label=lab, **MODEL_STYLE[k])
            if sup is not None:
                lab += f"; |κ| out/in at the supports {abs(sup['ratio_outside_inside'][0]):.2f}"
            axes[r, 1].plot(s.body.x, s.body.curvature, label=lab, **MODEL_STYLE[k])
            ratio = None if sup is None else sup["ratio_outside_inside"]
            rec[k] = {"frequency_hz": s.frequency_hz, "ratio_outside_inside": ratio}
            rows.append([name, MODEL_SHORT[k], round(s.frequency_hz, 4)] +
                        ([None, None] if ratio is None else [round(ratio[0], 3), round(ratio[1], 3)]))
        res.data[name] = rec
        if "l1" in g:
            ratios[name] = rec
        for c, (q, unit) in enumerate((("displacement", "[-] (unit max)"), ("curvature", "[1/m²]"))):
            ax = axes[r, c]
            mark_attachments(ax, g)
            ax.axhline(0, color="k", lw=0.4)
            ax.set_xlabel("xc [m] from the body's rear end")
            ax.set_ylabel(f"{q} {unit}")
            ax.set_title(f"{name}: body bending 1, {q} — paper-sized vs enriched vs full", fontsize=8)
            ax.grid(alpha=0.3)
            legend(ax, fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)
    res.figures.append(Figure("shapes_bending1", "Body bending 1 of the headline cases: shape and curvature",
                              png(fig), "Scaled alike (carriage.shapes): unit max |displacement|, body centre up. "
                                        "Dash-dotted: suspensions; dotted: bar supports."))
    res.tables.append(Table("Body bending 1: frequency and the curvature jump at the bar supports",
                            ["case", "model", "frequency [Hz]", "|κ| outside / inside at l2", "at l1"], rows,
                            note="Curvature just outside over just inside the span between the supports: 1 for a "
                                 "smooth shape; the full model's jump is the bars' concentrated moment."))
    if ratios:
        def each(k, spec):
            return ", ".join(f"{format(abs(d[k]['ratio_outside_inside'][0]), spec)}×" for d in ratios.values())

        res.findings.append(
            f"Why: with the bars, the body curvature of bending 1 jumps at the supports — |κ| outside / inside "
            f"({', '.join(ratios)}): full model {each('full', '.1f')}, enriched basis {each('enriched', '.1f')}, "
            f"the paper's one smooth mode {each('paper', '.2f')} — the bars act through concentrated moments, "
            "which one free-free mode cannot draw.")
    return res
