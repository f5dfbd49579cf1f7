"""The paper's mode tables: the paper-faithful reduced model against the paper's reported
frequencies (docs/model.md §7.4), with the full model's MAC partner of each mode beside it."""

from __future__ import annotations

from dataclasses import dataclass

from carriage.modes import undamped_modes
from carriage.reference import PAPER_FREQUENCIES_HZ

from ..catalogue import KZ_VALUES, describe
from ..checks import at_most, missing
from ..evaluation import BAND_HZ, Case, evaluate
from ..registry import FULL, PAPER
from ..study import Context, Table

# The paper prints one value per nearly degenerate bogie pair; it is the in-phase member's
# (6.656 vs 6.66 Hz, while the anti-phase one is 6.705 Hz).
PAPER_LABEL = {"carriage body bounce": "carriage body bounce", "carriage body pitch": "carriage body pitch",
               "bogie bounce in phase": "bogie bounce", "bogie pitch in phase": "bogie pitch",
               "carriage body bending 1": "carriage body bending 1"}


@dataclass(frozen=True)
class ModeRow:
    """A mode of the paper-faithful model below 30 Hz [Hz], the paper's value (None: not
    reported) and the full model's MAC partner (None: none) with its MAC."""

    label: str
    reduced_hz: float
    paper_hz: float | None
    full_hz: float | None
    mac: float | None


@dataclass(frozen=True)
class VariantModes:
    vehicle: str
    rows: tuple[ModeRow, ...]
    unmatched: tuple[tuple[str, float], ...]  # the paper's (label, Hz) no mode of the model carries


@dataclass(frozen=True)
class ModesData:
    variants: tuple[VariantModes, ...]


def compute(ctx: Context) -> ModesData:
    cat = ctx.catalogue
    vehicles = [cat.variant("none"), cat.variant("spring")]
    vehicles += [cat.abb(kz) for kz in (KZ_VALUES[2:3] if ctx.quick else KZ_VALUES)]
    return ModesData(tuple(_variant(ctx, v) for v in vehicles))


def _variant(ctx: Context, v) -> VariantModes:
    md = undamped_modes(ctx.models(PAPER, v))
    top = float(md.frequency_hz.max())
    band = 1.2 * top if top < BAND_HZ else BAND_HZ  # every mode of a small model, with a margin
    r = evaluate(Case(v, (FULL,), reference=PAPER, band_hz=band, min_mac=ctx.min_mac, name=describe(v)), ctx.models)
    ref = PAPER_FREQUENCIES_HZ.get(v.variant.value, {})
    rows = tuple(ModeRow(p.label, p.reference_hz, ref.get(PAPER_LABEL.get(p.label, "")), p.hz, p.mac)
                 for p in r.comparisons["full"].pairs if p.reference_hz <= BAND_HZ)
    found = {PAPER_LABEL.get(row.label) for row in rows}
    return VariantModes(describe(v), rows, tuple((lab, f) for lab, f in ref.items() if lab not in found))


def checks(data: ModesData, th: dict) -> list:
    tol, half = th["paper"]["frequency_rel"], th["paper"]["printed_half_unit_hz"]
    out = []
    for var in data.variants:
        for r in var.rows:
            if r.paper_hz is None:
                continue
            out.append(at_most(f"reduced vs paper: {var.vehicle}, {r.label}", abs(r.reduced_hz / r.paper_hz - 1), tol,
                               "relative frequency error"))
            out.append(at_most(f"reduced vs paper to the printed digits: {var.vehicle}, {r.label}",
                               abs(r.reduced_hz - r.paper_hz), half, f"|f − f_paper| [Hz]: {r.reduced_hz:.4f} vs "
                                                                     f"{r.paper_hz}"))
        for label, _ in var.unmatched:  # a paper value without a mode of ours fails, never vanishes
            out.append(missing(f"reduced vs paper: {var.vehicle}, {label}", tol,
                               f"no mode of the reduced model is labelled as the paper's {label!r}"))
    return out


def tables(data: ModesData) -> list:
    out = []
    for var in data.variants:
        rows = [[r.label, round(r.reduced_hz, 4), r.paper_hz,
                 None if r.paper_hz is None else round(100 * (r.reduced_hz / r.paper_hz - 1), 3),
                 None if r.full_hz is None else round(r.full_hz, 4), None if r.mac is None else round(r.mac, 3),
                 None if r.full_hz is None else round(100 * (r.full_hz / r.reduced_hz - 1), 3)] for r in var.rows]
        out.append(Table(f"Undamped modes below 30 Hz — {var.vehicle}",
                         ["mode", "reduced, paper-faithful [Hz]", "paper [Hz]", "Δ vs paper [%]", "full model [Hz]",
                          "MAC", "full − reduced [%]"], rows))
    return out


def findings(data: ModesData) -> list:
    rel = [abs(r.reduced_hz / r.paper_hz - 1) for v in data.variants for r in v.rows if r.paper_hz is not None]
    hz = [abs(r.reduced_hz - r.paper_hz) for v in data.variants for r in v.rows if r.paper_hz is not None]
    if not rel:
        return []
    return [f"Paper-faithful reduced model reproduces the paper's reported frequencies to {100 * max(rel):.2f} % at "
            f"worst ({len(rel)} values), i.e. to {max(hz):.4f} Hz: within the rounding of the paper's two printed "
            "decimals."]
