"""Modal truncation: the like-for-like reduced model with more and more bending modes (body and
bars alike) against the full model, for each variant — one case evaluation per vehicle."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..catalogue import RIDE_POINTS, describe, tag, truncation_speeds
from ..checks import at_most, missing
from ..evaluation import BENDING, FRF_SPEED_KMH, Case, Comparison, ModePair, evaluate, metric_grid
from ..figures import COLOURS, figure, legend, png
from ..registry import FE, FULL, PAPER, modal
from ..study import Context, Figure, Table
from .common import RICHARDSON_ORDERS, peak, richardson

MODE_COUNTS = (1, 2, 3, 5, 10, 20)  # the sequence of docs/model.md §7.5
EXTENDED = (40, 80)  # beyond it: the convergence rate and the "converged" model
CHECK_N = 160  # modes only: a second Richardson estimate from N = 40, 80, 160
# A shear-deformable beam's modal series is not yet in its asymptotic 1/N regime at N ≤ 160 (the
# paper's vehicle at s = 5e-3 with ρI: observed orders 0.97 from 20/40/80 and 0.78 from 40/80/160,
# against 1.03 and 1.02 for its Euler–Bernoulli body), so a second extrapolation cannot confirm the
# first there; the truncation-free fe basis (Timoshenko elements, independent of the modal series)
# is the second estimate instead.
BAND = (0.5, 30.0)  # [Hz] of the FRF peak metrics


@dataclass(frozen=True)
class FrfMetrics:
    """Acceleration FRF against the reference's: peak-frequency shift [Hz], peak-amplitude ratio,
    relative 2-norm on the metric grid, and both peaks [Hz]."""

    peak_shift_hz: float
    peak_ratio: float
    rel_norm: float
    peak_hz: float
    ref_peak_hz: float


@dataclass(frozen=True)
class RideErrors:
    """Max over the speeds of |relative error| of r.m.s. acceleration and comfort index per ride
    point, and the comfort index's signed error per speed at the body centre."""

    rms_max_rel: tuple[float, ...]
    comfort_max_rel: tuple[float, ...]
    comfort_rel_by_speed: tuple[float, ...]


@dataclass(frozen=True)
class Entry:
    """One reduced model: "paper" or N modes per beam; its DOF, MAC pairs with the reference's
    modes below 30 Hz (partner None: unpaired), FRF metrics per point, ride errors."""

    modes: object
    n_dof: int
    pairs: tuple[ModePair, ...]
    frf: dict
    ride: RideErrors

    @property
    def unpaired(self) -> tuple[str, ...]:
        return tuple(p.label for p in self.pairs if p.hz is None)

    def pair(self, label: str) -> ModePair | None:
        return next((p for p in self.pairs if p.label == label and p.hz is not None), None)


@dataclass(frozen=True)
class Convergence:
    """One vehicle's truncation series against ``reference``; ``check_hz``: the second estimate's
    partner frequencies [Hz] by label (modes only) — the N = CHECK_N model's, or with a
    shear-deformable beam (``check_by_fe``) the fe basis's."""

    vehicle: str
    variant: str
    reference: str
    points: tuple[str, ...]
    ride_points: tuple[str, ...]
    entries: tuple[Entry, ...]
    check_hz: dict = field(default_factory=dict)
    check_by_fe: bool = False

    def entry(self, modes) -> Entry:
        return next(e for e in self.entries if e.modes == modes)


@dataclass(frozen=True)
class TruncationData:
    vehicles: tuple[Convergence, ...]
    converged_modes: int


def frf_metrics(f, H, Href) -> dict:
    """Peak-frequency shift [Hz], peak-amplitude ratio and relative 2-norm over the grid (dict of
    :class:`FrfMetrics`' fields). The peak is the reference's largest one in 0.5–30 Hz; the
    model's is its largest within a factor 1.5 of that frequency (the same resonance, not a
    different one that happens to be higher)."""
    fr, ar = peak(f, Href, BAND)
    fp, ap = peak(f, H, (max(BAND[0], fr / 1.5), min(BAND[1], 1.5 * fr)))
    norm = float(np.linalg.norm(H - Href) / np.linalg.norm(Href))
    return {"peak_shift_hz": fp - fr, "peak_ratio": ap / ar, "rel_norm": norm, "peak_hz": fp, "ref_peak_hz": fr}


def ride_errors(c: Comparison) -> RideErrors:
    """The worst |error| over the speeds > 0 per ride point (V = 0 is NaN: every model gives 0)."""
    e_rms, e_n = np.abs(c.rms_error), np.abs(c.comfort_error)
    return RideErrors(tuple(np.nanmax(e_rms, axis=0).tolist()), tuple(np.nanmax(e_n, axis=0).tolist()),
                      tuple(c.comfort_error[:, 0].tolist()))


def convergence(ctx: Context, v) -> Convergence:
    """Every error of every reduced model of ``v`` against the full model."""
    points = ("body-centre", "bogie1") + (("bar-centre",) if v.variant.has_bar_dofs else ())
    specs = (PAPER,) + tuple(modal(n) for n in MODE_COUNTS + EXTENDED)
    r = evaluate(Case(v, specs, reference=FULL, track=ctx.catalogue.track,
                      speeds_kmh=tuple(truncation_speeds(ctx.quick)), ride_points=RIDE_POINTS,
                      frf_speeds_kmh=(FRF_SPEED_KMH,), frf_points=points, min_mac=ctx.min_mac), ctx.models)
    f = metric_grid()
    acc = -((2 * np.pi * f) ** 2)[:, None]
    h_ref = acc * r.reference.frf[0]
    entries = []
    for spec in specs:
        c, h = r.comparisons[spec.name], acc * r.results[spec.name].frf[0]
        frf = {pt: FrfMetrics(**frf_metrics(f, h[:, k], h_ref[:, k])) for k, pt in enumerate(points)}
        entries.append(Entry("paper" if spec == PAPER else spec.modes, r.results[spec.name].n_dof, c.pairs, frf,
                             ride_errors(c)))
    second = FE if v.has_shear else modal(CHECK_N)
    check = evaluate(Case(v, (second,), reference=FULL, min_mac=ctx.min_mac), ctx.models)
    check_hz = {p.label: p.hz for p in check.comparisons[second.name].pairs if p.hz is not None}
    return Convergence(describe(v), v.variant.value, "full model", points, RIDE_POINTS, tuple(entries), check_hz,
                       v.has_shear)


def compute(vehicles_of: str):
    def study(ctx: Context) -> TruncationData:
        vs = ctx.catalogue.vehicles(vehicles_of, ctx.quick)
        return TruncationData(tuple(convergence(ctx, v) for v in vs), ctx.thresholds["converged"]["body_modes"])

    study.__name__ = study.__qualname__ = f"truncation_{vehicles_of.replace('-', '_')}"
    return study


def extrapolated(conv: Convergence) -> dict:
    """{label: (f∞, observed order, reference f)} for modes paired at N = 20, 40 and 80."""
    out = {}
    e20, e40, e80 = conv.entry(20), conv.entry(40), conv.entry(80)
    for p80 in e80.pairs:
        p20, p40 = e20.pair(p80.label), e40.pair(p80.label)
        if p80.hz is not None and p20 is not None and p40 is not None:
            finf, order = richardson(p20.hz, p40.hz, p80.hz)
            out[p80.label] = (finf, order, p80.reference_hz)
    return out


def _vehicle_checks(conv: Convergence, th: dict, nmax: int) -> list:
    name, out = conv.vehicle, []
    e = conv.entry(nmax)
    if conv.variant == "none":
        lim = th["none"]["frequency_rel"]
        for p in e.pairs:
            if p.hz is not None and p.reference_hz < th["none"]["below_hz"]:
                out.append(at_most(f"full vs reduced without ABBs: {p.label}", abs(p.error), lim,
                                   f"N = {nmax}, MAC {p.mac:.3f}"))
    lim, agree = th["converged"]["frequency_rel"], th["converged"]["extrapolation_agreement_rel"]
    ext = extrapolated(conv)
    for lab, (finf, order, ref) in ext.items():
        p40, p80 = conv.entry(40).pair(lab), conv.entry(80).pair(lab)
        if conv.check_by_fe and lab in conv.check_hz:
            out.append(at_most(f"converged reduced: {name}, {lab}, Richardson estimate from N = 20/40/80 and the "
                               "truncation-free fe basis agree", abs(conv.check_hz[lab] - finf) / ref, agree,
                               f"f∞ {finf:.5f} vs fe {conv.check_hz[lab]:.5f} Hz (order {order:.2f}; a "
                               "shear-deformable beam's modal series is pre-asymptotic at N ≤ 160)"))
        elif lab in conv.check_hz and p40 is not None and p80 is not None and not conv.check_by_fe:
            finf2, order2 = richardson(p40.hz, p80.hz, conv.check_hz[lab])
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
    for p in e.pairs:  # paired at N = 80 but not at 20 and 40: cannot be extrapolated, never dropped
        if p.hz is not None and p.label not in ext:
            out.append(missing(f"converged reduced (N→∞) vs full below 30 Hz: {name}, {p.label}", lim,
                               "paired at N = 80 but not at N = 20 and 40: no extrapolation"))
    out.append(at_most(f"converged reduced vs full: {name}, full-model modes below 30 Hz without a MAC partner",
                       len(e.unpaired), 0, ", ".join(e.unpaired)))
    out.append(at_most(f"converged reduced (N={nmax}) vs full: {name}, acceleration FRF at body centre, "
                       "relative norm 0.5–30 Hz", e.frf["body-centre"].rel_norm, th["converged"]["frf_rel_norm"]))
    return out


def checks(d: TruncationData, th: dict) -> list:
    return [c for conv in d.vehicles for c in _vehicle_checks(conv, th, d.converged_modes)]


def findings(d: TruncationData) -> list:
    out = []
    for conv in d.vehicles:
        bend = {e.modes: e.pair(BENDING) for e in conv.entries}

        def pct(key):
            return f"{100 * bend[key].error:+.2f} %" if bend.get(key) is not None else "no MAC partner"

        if any(p is not None for p in bend.values()):
            out.append(f"{conv.vehicle}: body bending error vs {conv.reference}: paper-faithful {pct('paper')}, "
                       f"N=1 {pct(1)}, N=20 {pct(20)}, N=80 {pct(80)}.")
        if "bar-centre" in conv.points:
            r = {n: conv.entry(n).frf["bar-centre"].rel_norm for n in (20, 80)}
            out.append(f"{conv.vehicle}: bar-centre acceleration FRF — relative norm 0.5–30 Hz vs {conv.reference} "
                       f"{r[20]:.2f} at N = 20, {r[80]:.2f} at N = 80 (the bars' lightly damped bounce, ζ = 0.0025, "
                       "turns a small frequency error into a large FRF error; reported, not gated).")
    return out


def _series(conv: Convergence, label):
    pts = [(e.modes, abs(e.pair(label).error)) for e in conv.entries if e.modes != "paper" and e.pair(label)]
    return [n for n, _ in pts], [y for _, y in pts]


def _figure(conv: Convergence) -> bytes:
    fig, axes = figure(2, 2, width=6.0, height=4.2)
    ents = [e for e in conv.entries if e.modes != "paper"]
    paper, ns, ref = conv.entry("paper"), [e.modes for e in ents], conv.reference
    ax = axes[0, 0]
    labels = sorted({p.label for e in ents for p in e.pairs if p.hz is not None},
                    key=lambda s: (not s.startswith("carriage"), s))
    for i, lab in enumerate(labels):
        x, y = _series(conv, lab)
        ax.loglog(x, np.maximum(y, 1e-7), "-o", ms=3, color=COLOURS[i % len(COLOURS)], label=lab)
    ax.axhline(0.005, color="grey", ls=":", label="0.5 %")
    ax.set_xlabel("bending modes per beam N")
    ax.set_ylabel("|f_reduced / f_ref − 1|")
    ax.set_title(f"Mode frequency error vs {ref}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    legend(ax, fontsize=6)
    ax = axes[0, 1]
    for k, pt in enumerate(conv.points):
        ax.loglog(ns, [e.frf[pt].rel_norm for e in ents], "-o", ms=3, color=COLOURS[k], label=pt)
        ax.loglog([1], [paper.frf[pt].rel_norm], "*", ms=9, color=COLOURS[k], label=f"{pt}, paper-faithful")
    ax.set_xlabel("bending modes per beam N")
    ax.set_ylabel("‖H − H_ref‖ / ‖H_ref‖ (0.5–30 Hz)")
    ax.set_title(f"Damped acceleration FRF, relative error norm ({FRF_SPEED_KMH:g} km/h)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    legend(ax)
    ax = axes[1, 0]
    ax2 = ax.twinx()
    for k, pt in enumerate(conv.points):
        ax.semilogx(ns, [e.frf[pt].peak_shift_hz for e in ents], "-o", ms=3, color=COLOURS[k], label=f"{pt}: peak shift")
        ax2.semilogx(ns, [e.frf[pt].peak_ratio for e in ents], "--s", ms=3, color=COLOURS[k],
                     label=f"{pt}: amplitude ratio")
    ax.set_xlabel("bending modes per beam N")
    ax.set_ylabel("peak-frequency shift f_peak − f_peak,ref [Hz]")
    ax2.set_ylabel("peak-amplitude ratio (dashed)")
    ax.set_title("Largest FRF peak in 0.5–30 Hz:\nfrequency shift (solid), amplitude ratio (dashed)", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    legend(ax, loc="upper right")
    ax = axes[1, 1]
    for k, pt in enumerate(conv.ride_points):
        ax.loglog(ns, np.maximum([e.ride.comfort_max_rel[k] for e in ents], 1e-7), "-o", ms=3, color=COLOURS[k],
                  label=f"comfort index, {pt}")
        ax.loglog(ns, np.maximum([e.ride.rms_max_rel[k] for e in ents], 1e-7), "--s", ms=3, color=COLOURS[k],
                  label=f"r.m.s. acceleration, {pt}")
    ax.set_title("Ride values: max relative error over the speeds", fontsize=9)
    ax.set_xlabel("bending modes per beam N")
    ax.set_ylabel("max |relative error|")
    ax.grid(True, which="both", alpha=0.3)
    legend(ax, fontsize=6)
    fig.suptitle(f"Modal truncation, {conv.vehicle}: like-for-like reduced model with N modes vs {ref}", fontsize=10)
    return png(fig)


def figures(d: TruncationData) -> list:
    return [Figure(f"truncation_{tag(conv.vehicle)}", f"Modal truncation convergence — {conv.vehicle}", _figure(conv))
            for conv in d.vehicles]


def _tables(conv: Convergence) -> list:
    keys = [e.modes for e in conv.entries]
    labels = list(dict.fromkeys(p.label for e in conv.entries for p in e.pairs if p.hz is not None))
    ref_hz = {p.label: p.reference_hz for e in conv.entries for p in e.pairs}
    rows = [[lab, round(ref_hz[lab], 4)] + [None if e.pair(lab) is None else round(100 * e.pair(lab).error, 3)
                                            for e in conv.entries] for lab in labels]
    t1 = Table(f"Mode frequency error [%] vs {conv.reference} — {conv.vehicle}",
               ["mode", "reference [Hz]"] + [f"N={k}" if k != "paper" else "paper-faithful" for k in keys], rows,
               note="Paired by MAC on shared physical outputs; blank: no partner with MAC ≥ the pairing limit.")
    rows = []
    for e in conv.entries:
        r = [e.modes, e.n_dof]
        for pt in conv.points:
            m = e.frf[pt]
            r += [round(m.peak_shift_hz, 4), round(m.peak_ratio, 4), round(m.rel_norm, 4)]
        rows.append(r + [round(100 * x, 3) for x in e.ride.comfort_max_rel])
    cols = ["N", "DOF"]
    for pt in conv.points:
        cols += [f"{pt}: peak shift [Hz]", f"{pt}: peak ratio", f"{pt}: rel. norm"]
    cols += [f"comfort max err [%], {pt}" for pt in conv.ride_points]
    return [t1, Table(f"FRF and ride errors vs {conv.reference} — {conv.vehicle}", cols, rows)]


def tables(d: TruncationData) -> list:
    return [t for conv in d.vehicles for t in _tables(conv)]
