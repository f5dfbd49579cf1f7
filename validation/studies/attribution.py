"""Attribution of each difference between the paper's model and the full model.

For every mode below 30 Hz (paired by MAC with the full model's), the frequency difference
f_full − f_paper is split along a chain of models, each aligning one choice:

    paper-faithful (table values, Jc as printed, 1 mode, Euler–Bernoulli beams)
    → Jc = mc lc²/12                              modelling choice: Jc
    → modal values integrated from the shapes      modelling choice: table vs integrated
    → the vehicle's beams (Timoshenko where it     modelling choice: Euler–Bernoulli → Timoshenko
      gives shear stiffness; none: the same model)
    → N = 20 modes                                 truncation (1 → 20)
    → N = 80 modes                                 truncation (20 → 80)
    → N → ∞ (Richardson, observed order)           truncation (80 → ∞, estimated)
    → full model, finest mesh, body axially rigid  remainder (unexplained physics)
    → body axial stiffness as in the full model    modelling choice: body axial stiffness
    → default mesh                                 discretisation

Each step is the difference of two consecutive models of the chain, so the parts telescope:
they add up to f_full − f_paper (to round-off; ``closure_hz`` states it). Each difference is
classed by its largest share. :func:`attribute` does it for one vehicle (the study and
``python -m validation.compare`` use it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from models.builder import BODY_AXIAL_STIFFNESS

from ..catalogue import describe
from ..evaluation import BAND_HZ, BENDING, Case, CaseResult, evaluate
from ..figures import COLOURS, figure, legend, png
from ..registry import FULL, PAPER, ModelCache, ModelSpec, modal
from ..study import Context, Figure, Table
from .common import richardson
from .mesh import default_mesh, finest, full_mesh

SHEAR = "Euler–Bernoulli → Timoshenko"
# (step, from, to) along the chain; "inf" is the Richardson limit of l20, l40, l80
CHAIN = (("Jc", "paper", "jc"), ("table vs integrated", "jc", "l1"), (SHEAR, "l1", "t1"), ("truncation 1→20", "t1", "l20"),
         ("truncation 20→80", "l20", "l80"), ("truncation 80→∞ (est.)", "l80", "inf"),
         ("remainder", "inf", "ideal"), ("body axial stiffness", "ideal", "fine"),
         ("discretisation", "fine", "full"))
STEPS = tuple(step for step, _, _ in CHAIN)
MODELS = {"paper": "paper-faithful reduced model (table values, Jc as printed, 1 body mode, Euler–Bernoulli)",
          "jc": "the same with Jc = mc lc²/12", "l1": "like-for-like reduced, 1 mode (integrated modal values), "
                                                        "Euler–Bernoulli beams",
          "t1": "the same with the vehicle's beams (Timoshenko where it gives shear stiffness)",
          "l20": "like-for-like reduced, 20 modes", "l40": "like-for-like reduced, 40 modes",
          "l80": "like-for-like reduced, 80 modes", "inf": "reduced, N → ∞ (Richardson from N = 20, 40, 80)",
          "ideal": "full model, finest mesh, body axial stiffness ×100",
          "fine": "full model, finest mesh", "full": "full model, default mesh"}
CLASS = {"Jc": "modelling choice", "table vs integrated": "modelling choice", SHEAR: "modelling choice",
         "body axial stiffness":
         "modelling choice", "truncation 1→20": "truncation", "truncation 20→80": "truncation",
         "truncation 80→∞ (est.)": "truncation", "discretisation": "discretisation", "remainder": "unexplained"}
AGREE = 1e-4  # |full − paper| below this fraction of f: nothing to attribute
RIGID_AXIAL_FACTOR = 100.0  # body axial stiffness ×100: "axially rigid" for the remainder


def chain_specs(vehicle=None) -> dict[str, ModelSpec]:
    """The models of the chain (keys of :data:`MODELS` but "inf" and "full") for ``vehicle``: its
    finest mesh is the mesh study's about the vehicle's own default (a Timoshenko body has its own)."""
    fine = full_mesh(*finest(vehicle), default_mesh(vehicle))
    return {"paper": PAPER.euler_bernoulli(), "jc": ModelSpec("modal", 1, modal_values=None, jc="uniform",
                                                             beam="euler-bernoulli"),
            "l1": modal(1).euler_bernoulli(), "t1": modal(1), "l20": modal(20), "l40": modal(40), "l80": modal(80),
            "ideal": fine.with_options(body_axial_stiffness=RIGID_AXIAL_FACTOR * BODY_AXIAL_STIFFNESS), "fine": fine}


@dataclass(frozen=True)
class Step:
    step: str
    cls: str
    start: str
    end: str
    from_hz: float
    to_hz: float
    delta_hz: float
    cumulative_hz: float


@dataclass(frozen=True)
class AttributionRow:
    """One full-model mode: its frequency in every model of the chain [Hz] (``chain``), the parts
    {step: Δf [Hz]}, the steps, total f_full − f_paper and the closure Σ parts − total [Hz], the
    class of its largest share, the models paired by label (MAC below the limit), whether the
    truncation error shrinks monotonically with N, and the observed Richardson order."""

    label: str
    chain: dict
    parts: dict
    steps: tuple[Step, ...]
    total_hz: float
    closure_hz: float
    cls: str
    largest: str
    paired_by_label: tuple[str, ...]
    truncation_shrinks: bool
    order: float

    @property
    def paper_hz(self) -> float:
        return self.chain["paper"]

    @property
    def full_hz(self) -> float:
        return self.chain["full"]

    def as_dict(self) -> dict:
        """The JSON form (docs/results_schema.md)."""
        return {"label": self.label, "paper_hz": self.paper_hz, "full_hz": self.full_hz,
                "reduced20_hz": self.chain.get("l20"), "reduced80_hz": self.chain.get("l80"),
                "reduced_inf_hz": self.chain.get("inf"), "order": self.order, "chain": self.chain, "parts": self.parts,
                "steps": [{"step": s.step, "class": s.cls, "from": s.start, "to": s.end, "from_hz": s.from_hz,
                           "to_hz": s.to_hz, "delta_hz": s.delta_hz, "cumulative_hz": s.cumulative_hz}
                          for s in self.steps],
                "total_hz": self.total_hz, "closure_hz": self.closure_hz, "class": self.cls, "largest": self.largest,
                "paired_by_label": list(self.paired_by_label), "truncation_shrinks": self.truncation_shrinks}


@dataclass(frozen=True)
class Dropped:
    label: str
    full_hz: float
    absent_in: tuple[str, ...]


@dataclass(frozen=True)
class Attribution:
    vehicle: str
    variant: str
    rows: tuple[AttributionRow, ...]
    dropped: tuple[Dropped, ...]
    pitch_inertia_estimate: float | None = None  # −½·2m h²/Jc of the bars' longitudinal inertia

    def row(self, label: str) -> AttributionRow | None:
        return next((r for r in self.rows if r.label == label), None)


def _frequency(r: CaseResult, key: str, spec: ModelSpec, j: int, label: str):
    """(f [Hz] of chain model ``key`` for the reference's mode j, paired by label?) or None."""
    pair = r.comparisons[spec.name].pairs[j]
    if pair.hz is not None:
        return pair.hz, False
    md = r.results[spec.name].modes  # no MAC partner: the mode of the same label, flagged
    return (float(md.frequency_hz[md.labels.index(label)]), True) if label in md.labels else None


def _row(r: CaseResult, specs: dict, j: int) -> AttributionRow | Dropped:
    pair0 = next(iter(r.comparisons.values())).pairs[j]
    label, ff = pair0.label, pair0.reference_hz
    g, by_label = {}, []
    for key, spec in specs.items():
        got = _frequency(r, key, spec, j, label)
        if got is not None:
            g[key] = got[0]
            if got[1]:
                by_label.append(key)
    if len(g) < len(specs):  # not in every model of the chain (e.g. absent at N = 1): said, not hidden
        return Dropped(label, ff, tuple(k for k in specs if k not in g))
    g["inf"], order = richardson(g["l20"], g["l40"], g["l80"])
    g["full"] = ff
    parts = {step: g[b] - g[a] for step, a, b in CHAIN}
    total, acc, steps = ff - g["paper"], 0.0, []
    for step, a, b in CHAIN:
        acc += parts[step]
        steps.append(Step(step, CLASS[step], a, b, g[a], g[b], parts[step], acc))
    big = max(parts, key=lambda k: abs(parts[k]))
    cls = CLASS[big] if abs(total) > AGREE * ff else f"agree (|Δ| ≤ {100 * AGREE:g} %)"
    trunc = [abs(g[k] - ff) for k in ("t1", "l20", "l40", "l80")]
    return AttributionRow(label, {k: g[k] for k in MODELS}, parts, tuple(steps), total, sum(parts.values()) - total,
                          cls, big, tuple(by_label), bool(all(a >= b for a, b in zip(trunc, trunc[1:]))), order)


def attribute(v, *, min_mac: float, models: ModelCache | None = None, labels=None) -> Attribution:
    """The attribution of f_full − f_paper for every full-model mode below 30 Hz (only those
    labelled ``labels`` when given) of vehicle ``v``; modes are paired by MAC (``min_mac``)."""
    specs = chain_specs(v)
    r = evaluate(Case(v, tuple(dict.fromkeys(specs.values())), reference=FULL, min_mac=min_mac, band_hz=BAND_HZ),
                 models)
    rows, dropped = [], []
    for j, p in enumerate(next(iter(r.comparisons.values())).pairs):
        if labels is not None and p.label not in labels:
            continue
        out = _row(r, specs, j)
        (dropped if isinstance(out, Dropped) else rows).append(out)
    est = None
    if v.variant.has_bar_dofs:  # the bars h below the body axis move longitudinally by h·θ in pitch
        est = -0.5 * 2 * v.bars.m * v.bars.h ** 2 / v.carriage.Jc_uniform
    return Attribution(describe(v), v.variant.value, tuple(rows), tuple(dropped), est)


@dataclass(frozen=True)
class AttributionData:
    vehicles: tuple[Attribution, ...]


def compute(ctx: Context) -> AttributionData:
    return AttributionData(tuple(attribute(v, min_mac=ctx.min_mac, models=ctx.models)
                                 for v in ctx.catalogue.vehicles("attribution", ctx.quick)))


def findings(d: AttributionData) -> list:
    out = []
    for a in d.vehicles:
        r = a.row(BENDING)
        if r is not None:
            mostly = "" if r.cls.startswith("agree") else "mostly "
            out.append(f"{a.vehicle}: body bending full − paper = {r.total_hz:+.3f} Hz, of which "
                       + ", ".join(f"{s} {r.parts[s]:+.3f}" for s in STEPS) + f" Hz — {mostly}{r.cls}.")
        pitch = a.row("carriage body pitch")
        if pitch is not None and a.pitch_inertia_estimate is not None:
            out.append(f"{a.vehicle}: body pitch remainder (full − reduced N→∞) "
                       f"{100 * pitch.parts['remainder'] / pitch.full_hz:+.3f} %; the bars' longitudinal inertia "
                       f"2m h², absent from the reduced model, predicts −½·2m h²/Jc = "
                       f"{100 * a.pitch_inertia_estimate:+.3f} %.")
        if a.dropped:
            out.append(f"{a.vehicle}: not attributed (absent from part of the chain) — " + "; ".join(
                f"{x.label} ({x.full_hz:.3f} Hz; none in: {', '.join(x.absent_in)})" for x in a.dropped)
                + ". See the truncation study for these modes.")
    return out


def tables(d: AttributionData) -> list:
    out = []
    for a in d.vehicles:
        rows = [[r.label, round(r.paper_hz, 4), round(r.full_hz, 4), round(r.total_hz, 4)]
                + [round(r.parts[s], 4) for s in STEPS]
                + [r.cls + ("" if r.cls.startswith("agree") else f" ({r.largest})"),
                   "yes" if r.truncation_shrinks else "no", ", ".join(r.paired_by_label) or "—"] for r in a.rows]
        out.append(Table(f"Frequency differences full − paper-faithful, split by cause [Hz] — {a.vehicle}",
                         ["mode", "paper-faithful", "full", "full − paper"] + list(STEPS)
                         + ["class (largest share)", "truncation error shrinks with N", "paired by label (MAC < limit)"],
                         rows, note="Steps: Jc → mc lc²/12; table → integrated modal values; Euler–Bernoulli → the vehicle's beams "
                                    "(Timoshenko where it gives shear stiffness, else 0); 1 → 20 → 80 modes; 80 → ∞ "
                                    "by Richardson extrapolation with the observed order; remainder: full model (finest "
                                    "mesh, body axial stiffness ×100) − reduced N→∞; body axial stiffness back to the "
                                    "full model's; finest → default mesh. Where a model's mode has no MAC partner, the "
                                    "mode of the same label is used (listed in the last column: the shapes differ, not "
                                    "only the frequency)."))
    return out


def figures(d: AttributionData) -> list:
    bars = [(a.vehicle, r.parts, r.total_hz) for a in d.vehicles for r in [a.row(BENDING)] if r is not None]
    if not bars:
        return []
    fig, axes = figure(2, 1, width=9.0, height=3.8)
    x, w = np.arange(len(bars)), 0.8 / len(STEPS)
    for ax, scale in zip(axes[:, 0], ("linear", "symlog")):
        for k, s in enumerate(STEPS):
            ax.bar(x + (k - len(STEPS) / 2 + 0.5) * w, [b[1][s] for b in bars], w, color=COLOURS[k % len(COLOURS)],
                   label=f"{s} ({CLASS[s]})")
        ax.plot(x, [b[2] for b in bars], "k_", ms=30, mew=2, label="total: full − paper-faithful")
        ax.set_xticks(x, [b[0] for b in bars], fontsize=7, rotation=10)
        ax.set_ylabel("frequency difference [Hz]")
        ax.axhline(0, color="k", lw=0.5)
        ax.grid(True, axis="y", alpha=0.3)
        if scale == "symlog":
            ax.set_yscale("symlog", linthresh=1e-4)
            ax.set_title("the same on a symmetric-log scale (linear within ±0.1 mHz): the small shares", fontsize=9)
        else:
            ax.set_title("Body bending frequency: full model − paper-faithful reduced model, split by cause", fontsize=9)
            legend(ax, fontsize=6, ncol=2)
    return [Figure("attribution_bending", "Attribution of the body-bending frequency difference", png(fig))]
