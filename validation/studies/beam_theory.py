"""Is Euler–Bernoulli enough? The body made shear-deformable (Timoshenko), step by step.

The body's shear parameter s = EI/(κGA lc²) is stepped over :data:`S_GRID`, with the sections'
rotary inertia left out (shear alone) and with ρI = ρ r² for a radius of gyration
:data:`GYRATION_M` of the section (illustrative: a carbody box about 3.5 m deep; the vehicle's
own ρI, when its file gives one, replaces it). For each s the truncation-free reduced model
(``fe``, Timoshenko elements) is compared with the same model with Euler–Bernoulli beams
(``fe-eb``): the shift of every MAC-paired mode below 30 Hz, of the free–free body's first three
bending frequencies, and of the comfort index at the headline speeds. The value of s at which
body bending 1 moves by :data:`FREQUENCY_ENOUGH` and the comfort index by :data:`COMFORT_ENOUGH`
is found by root-finding in log s on the same model. The check: the full model (Exudyn's planar
Timoshenko beam) against the ``fe`` basis, without bars, at s = :data:`CHECK_S` with rotary
inertia — the two Timoshenko bodies must agree to the mesh gate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from ..catalogue import describe
from ..checks import at_most
from ..evaluation import BENDING, HEADLINE_SPEEDS_KMH, Case, evaluate
from ..figures import COLOURS, figure, legend, png
from ..registry import FE, FULL
from ..study import Context, Figure, Table

S_GRID = (1e-4, 3e-4, 1e-3, 2e-3, 5e-3, 1e-2)
S_GRID_QUICK = (1e-3, 5e-3)
GYRATION_M = 1.2
FREQUENCY_ENOUGH = 0.005  # Euler–Bernoulli is enough while body bending 1 moves less than this
COMFORT_ENOUGH = 0.01  # … and the comfort index less than this
CHECK_S = 5e-3
SECTIONS = ("shear only", "shear and rotary inertia")


def with_shear(v, s: float, rotary: bool):
    """Vehicle ``v`` (like-for-like) with a body of shear parameter s and, if ``rotary``, the
    sections' rotary inertia (the vehicle's own ρI, else ρ·GYRATION_M²)."""
    c = v.carriage
    rho_I = (c.rotary_inertia or c.rho_c * GYRATION_M**2) if rotary else None
    body = replace(c, shear_stiffness=c.EcIc / (s * c.lc**2), rotary_inertia=rho_I)
    return replace(v.euler_bernoulli(), carriage=body, modal_values="integrated", jc="uniform")


@dataclass(frozen=True)
class BeamRow:
    """One s [-] and section kind: relative shift of each paired mode below 30 Hz {label: Δf/f}
    (body bending 1: each model's own mode of that label, paired or not), of the free–free body's
    bending 1–3, and of the comfort index at each headline speed."""

    s: float
    section: str
    modes: dict
    free_free: tuple[float, ...]
    comfort: tuple[float, ...]


@dataclass(frozen=True)
class BeamVehicle:
    vehicle: str
    rows: tuple[BeamRow, ...]
    enough: dict  # {section: {"frequency": …, "comfort": …}} of :func:`_enough`


@dataclass(frozen=True)
class CheckRow:
    label: str
    fe_hz: float
    full_hz: float


@dataclass(frozen=True)
class BeamTheoryData:
    vehicles: tuple[BeamVehicle, ...]
    speeds_kmh: tuple[float, ...]
    check_vehicle: str
    check: tuple[CheckRow, ...]
    check_s: float


def _shifts(ctx: Context, v, s: float, rotary: bool) -> BeamRow:
    vt = with_shear(v, s, rotary)
    r = evaluate(Case(vt, (FE,), reference=FE.euler_bernoulli(), speeds_kmh=HEADLINE_SPEEDS_KMH,
                      min_mac=ctx.min_mac), ctx.models)
    comp = r.comparisons[FE.name]
    modes = {p.label: (p.hz / p.reference_hz - 1.0 if p.hz is not None else math.nan) for p in comp.pairs}
    # body bending 1 by label in each model: near a bogie mode the lower Timoshenko frequency can mix
    # the shapes below the MAC limit, but each model still has its own first body-bending mode
    own_hz, eb_hz = r.results[FE.name].labelled_bending_hz, r.reference.labelled_bending_hz
    modes[BENDING] = math.nan if own_hz is None or eb_hz is None else own_hz / eb_hz - 1.0
    shift = vt.body_bending_hz(3) / vt.body_bending_hz(3, euler_bernoulli=True) - 1.0
    return BeamRow(s, SECTIONS[rotary], modes, tuple(shift.tolist()),
                   tuple(float(x) for x in comp.comfort_error[:, 0]))


S_RANGE = (1e-5, 5e-2)  # where the s of "Euler–Bernoulli is enough" is looked for


def _enough(row_at, quantity: str, limit: float) -> dict:
    """Where |shift| of body bending 1 (``quantity`` "frequency") or of the comfort index at the
    highest headline speed ("comfort") reaches ``limit`` over s in :data:`S_RANGE`: {"s": the s
    (None if not reached inside the range), "at_low", "at_high": the shifts at the range's ends}
    — with rotary inertia the shift at the low end is the rotary inertia's alone. ``row_at(log s)``:
    the :class:`BeamRow` there (memoised by the caller: both quantities and the root-finder's
    repeated ends share its rows)."""
    def shift(log_s):
        row = row_at(log_s)
        return row.modes.get(BENDING, math.nan) if quantity == "frequency" else row.comfort[-1]

    a, b = math.log(S_RANGE[0]), math.log(S_RANGE[1])
    xa, xb = shift(a), shift(b)
    out = {"s": None, "at_low": xa, "at_high": xb}
    if np.isfinite(xa) and np.isfinite(xb) and abs(xa) < limit < abs(xb):
        out["s"] = float(math.exp(brentq(lambda x: abs(shift(x)) - limit, a, b, xtol=1e-2)))
    return out


def _where_enough(ctx: Context, v, rotary: bool) -> dict:
    """{"frequency", "comfort"}: :func:`_enough` of both quantities, on one memo of rows."""
    row_at = lru_cache(maxsize=None)(lambda log_s: _shifts(ctx, v, math.exp(log_s), rotary))
    return {"frequency": _enough(row_at, "frequency", FREQUENCY_ENOUGH),
            "comfort": _enough(row_at, "comfort", COMFORT_ENOUGH)}


def compute(ctx: Context) -> BeamTheoryData:
    grid = S_GRID_QUICK if ctx.quick else S_GRID
    out = []
    for v in ctx.catalogue.vehicles("beam-theory", ctx.quick):
        sections = (True,) if ctx.quick else (False, True)
        rows = tuple(_shifts(ctx, v, s, rotary) for rotary in sections for s in grid)
        enough = {} if ctx.quick else {SECTIONS[rotary]: _where_enough(ctx, v, rotary) for rotary in (False, True)}
        out.append(BeamVehicle(describe(v), rows, enough))
    none = with_shear(ctx.catalogue.variant("none").like_for_like(), CHECK_S, True)
    r = evaluate(Case(none, (FE,), reference=FULL, min_mac=ctx.min_mac), ctx.models)
    check = tuple(CheckRow(p.label, math.nan if p.hz is None else float(p.hz), float(p.reference_hz))
                  for p in r.comparisons[FE.name].pairs)  # an unpaired mode (NaN) fails its check
    return BeamTheoryData(tuple(out), HEADLINE_SPEEDS_KMH, describe(none), check, CHECK_S)


def checks(d: BeamTheoryData, thresholds) -> list:
    limit = float(thresholds["mesh"]["frequency_rel"])
    return [at_most(f"Timoshenko body ({d.check_vehicle}, s = {d.check_s:g}): full vs fe, {c.label}",
                    abs(c.fe_hz / c.full_hz - 1.0), limit) for c in d.check]


def _pct(x) -> str:
    return "—" if x is None or not np.isfinite(x) else f"{100 * x:+.3f}"


def tables(d: BeamTheoryData) -> list:
    out = []
    for bv in d.vehicles:
        labels = list(dict.fromkeys(k for r in bv.rows for k in r.modes))
        rows = [[r.section, r.s] + [_pct(r.modes.get(k)) for k in labels] + [_pct(x) for x in r.free_free]
                + [_pct(x) for x in r.comfort] for r in bv.rows]
        out.append(Table(f"Timoshenko body against Euler–Bernoulli: relative shifts [%] — {bv.vehicle}",
                         ["section", "s = EI/(κGA lc²)"] + [f"{k} (coupled)" for k in labels]
                         + [f"free–free bending {i + 1}" for i in range(3)]
                         + [f"comfort index at {v:g} km/h" for v in d.speeds_kmh], rows,
                         note=f"Truncation-free reduced model (fe) with Timoshenko elements against the same with "
                              f"Euler–Bernoulli elements; rotary inertia ρI = ρ·({GYRATION_M:g} m)² unless the vehicle "
                              "gives its own. Modes paired by MAC."))
    out.append(Table(f"Timoshenko body, full model against the fe basis ({d.check_vehicle}, s = {d.check_s:g}, "
                     "with rotary inertia) [Hz]", ["mode", "fe", "full", "fe/full − 1 [%]"],
                     [[c.label, round(c.fe_hz, 5), round(c.full_hz, 5), _pct(c.fe_hz / c.full_hz - 1.0)]
                      for c in d.check]))
    return out


def _said(e: dict, what: str, limit: float) -> str:
    lo, hi = S_RANGE
    if e["s"] is not None:
        return f"{what} moves by {100 * limit:g} % at s = {e['s']:.3g}: Euler–Bernoulli is enough below it"
    if abs(e["at_low"]) >= limit:
        return (f"{what} moves by {100 * e['at_low']:+.2f} % already at s = {lo:g}: Euler–Bernoulli is not "
                f"enough at any s (the rotary inertia alone)")
    return f"{what} moves less than {100 * limit:g} % up to s = {hi:g}"


def findings(d: BeamTheoryData) -> list:
    return [f"{bv.vehicle}, {section}: " + _said(e["frequency"], "body bending 1", FREQUENCY_ENOUGH) + "; "
            + _said(e["comfort"], f"the comfort index at {d.speeds_kmh[-1]:g} km/h", COMFORT_ENOUGH) + "."
            for bv in d.vehicles for section, e in bv.enough.items()]


def figures(d: BeamTheoryData) -> list:
    if not d.vehicles:
        return []
    fig, axes = figure(1, 2, width=9.0, height=3.8)
    for ax, what in zip(axes[0], ("frequency", "comfort")):
        k = 0
        for bv in d.vehicles:
            for section in SECTIONS:
                rows = [r for r in bv.rows if r.section == section]
                y = [abs(r.modes.get(BENDING, math.nan)) if what == "frequency" else abs(r.comfort[-1]) for r in rows]
                ax.loglog([r.s for r in rows], [100 * v for v in y], "-o", ms=3, color=COLOURS[k % len(COLOURS)],
                          label=f"{bv.vehicle}, {section}")
                k += 1
        limit = FREQUENCY_ENOUGH if what == "frequency" else COMFORT_ENOUGH
        ax.axhline(100 * limit, color="k", ls="--", lw=0.8, label=f"Euler–Bernoulli enough: {100 * limit:g} %")
        ax.set_xlabel("shear parameter s = EI/(κGA lc²) [-]")
        ax.set_ylabel("|shift| from Euler–Bernoulli [%]")
        ax.set_title("body bending 1, coupled" if what == "frequency"
                     else f"comfort index at {d.speeds_kmh[-1]:g} km/h, body centre", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        legend(ax, fontsize=6)
    fig.suptitle("Timoshenko against Euler–Bernoulli body (truncation-free reduced model)", fontsize=10)
    return [Figure("beam_theory", "Is Euler–Bernoulli enough? Shift of bending and comfort with shear", png(fig))]
