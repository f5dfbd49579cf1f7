"""Full-model mesh convergence: element counts of body and bars refined together, each mesh's
modes below 30 Hz MAC-paired with the finest mesh's; about each vehicle's own default mesh (a body
or bars with shear: the Timoshenko defaults, models.mesh.default_body_elements / default_bar_elements)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from models.mesh import DEFAULT_BAR_ELEMENTS, DEFAULT_BODY_ELEMENTS, default_bar_elements, default_body_elements

from ..catalogue import describe
from ..checks import at_most
from ..evaluation import Case, evaluate
from ..figures import COLOURS, figure, legend, png
from ..registry import FULL, ModelSpec
from ..study import Context, Figure, Table

DEFAULT_MESH = (DEFAULT_BODY_ELEMENTS, DEFAULT_BAR_ELEMENTS)


def default_mesh(vehicle=None) -> tuple[int, int]:
    """The full model's default (body, bar) elements for ``vehicle`` (None: the Euler–Bernoulli body's)."""
    return DEFAULT_MESH if vehicle is None else (default_body_elements(vehicle), default_bar_elements(vehicle))


def meshes(quick: bool, default: tuple[int, int] = DEFAULT_MESH) -> tuple[tuple[int, int], ...]:
    """Default mesh halved, default, doubled and (full run) quadrupled, body and bars together."""
    b, r = default
    out = [(b // 2, max(1, r // 2)), (b, r), (2 * b, 2 * r)]
    return tuple(out if quick else out + [(4 * b, 4 * r)])


def finest(vehicle=None) -> tuple[int, int]:
    """The finest mesh of the full run's study about ``vehicle``'s default mesh (None: the
    Euler–Bernoulli body's)."""
    return meshes(False, default_mesh(vehicle))[-1]


def full_mesh(body_elements: int, bar_elements: int, default: tuple[int, int] = DEFAULT_MESH) -> ModelSpec:
    """The full model on a mesh of (body, bar) elements (the vehicle's default mesh ``default``:
    :data:`FULL` itself)."""
    if (body_elements, bar_elements) == default:
        return FULL
    return FULL.with_options(body_elements=body_elements, bar_elements=bar_elements)


@dataclass(frozen=True)
class MeshSeries:
    """One vehicle: per mode label of the finest mesh below 30 Hz, its frequency [Hz] on each mesh
    (NaN: no partner on that mesh)."""

    vehicle: str
    meshes: tuple[tuple[int, int], ...]
    series: dict
    default: tuple[int, int] = DEFAULT_MESH

    def errors(self, label: str) -> np.ndarray:
        fs = np.array(self.series[label])
        return np.abs(fs / fs[-1] - 1.0)


@dataclass(frozen=True)
class MeshData:
    vehicles: tuple[MeshSeries, ...]
    default: tuple[int, int]
    gate: float  # the gate's limit [-], drawn on the figure


def mesh_series(ctx: Context, v, ms, default: tuple[int, int] = DEFAULT_MESH) -> MeshSeries:
    ref = full_mesh(*ms[-1], default)
    others = tuple(full_mesh(*m, default) for m in ms[:-1])
    r = evaluate(Case(v, others, reference=ref, min_mac=ctx.min_mac), ctx.models)
    series = {}
    for j, p in enumerate(r.comparisons[others[0].name].pairs):  # the finest mesh's modes below 30 Hz
        series[p.label] = [r.comparisons[s.name].pairs[j].hz for s in others] + [p.reference_hz]
        series[p.label] = [math.nan if f is None else f for f in series[p.label]]
    return MeshSeries(describe(v), tuple(ms), series, default)


def compute(ctx: Context) -> MeshData:
    series = []
    for v in ctx.catalogue.vehicles("mesh", ctx.quick):
        default = default_mesh(v)
        series.append(mesh_series(ctx, v, meshes(ctx.quick, default), default))
    return MeshData(tuple(series), DEFAULT_MESH, ctx.thresholds["mesh"]["frequency_rel"])


def checks(d: MeshData, th: dict) -> list:
    lim = th["mesh"]["frequency_rel"]
    out = []
    for s in d.vehicles:
        i = s.meshes.index(s.default)
        for lab in s.series:
            out.append(at_most(f"full-model mesh convergence: {s.vehicle}, {lab}", float(s.errors(lab)[i]), lim,
                               f"default {s.default} vs finest {s.meshes[-1]} (body, bar) elements"))
    return out


def tables(d: MeshData) -> list:
    out = []
    for s in d.vehicles:
        i = s.meshes.index(s.default)
        rows = []
        for lab, fs in s.series.items():
            d1, d2 = abs(fs[-3] - fs[-2]), abs(fs[-2] - fs[-1])
            order = math.log2(d1 / d2) if d1 > 0 and d2 > 0 else math.nan
            rows.append([lab] + [round(float(x), 5) for x in fs] +
                        [round(100 * float(s.errors(lab)[i]), 5), None if math.isnan(order) else round(order, 2)])
        out.append(Table(f"Full model, mode frequencies [Hz] vs mesh — {s.vehicle}",
                         ["mode"] + [f"{b}+{r} el." for b, r in s.meshes] + ["default vs finest [%]", "observed order"],
                         rows))
    return out


def figures(d: MeshData) -> list:
    fig, axes = figure(1, 1, width=7.5, height=4.2)
    ax, k = axes[0, 0], 0
    for s in d.vehicles:
        for lab in s.series:
            if lab.startswith("carriage body bending"):
                ax.loglog([m[0] for m in s.meshes[:-1]], np.maximum(s.errors(lab)[:-1], 1e-9), "-o", ms=3,
                          color=COLOURS[k % len(COLOURS)], label=f"{s.vehicle}: {lab}")
                k += 1
    finest_mesh = d.vehicles[0].meshes[-1] if d.vehicles else finest()
    ax.axhline(d.gate, color="grey", ls=":", label=f"gate {100 * d.gate:g} %")
    defaults = sorted({s.default for s in d.vehicles}) or [d.default]
    ax.set_xlabel(f"body elements (bar elements refined with them; default {', '.join(map(str, defaults))})")
    ax.set_ylabel("|f / f_finest − 1|")
    ax.set_title(f"Full model: body-bending frequencies vs mesh, against the finest mesh {finest_mesh}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    legend(ax, fontsize=6)
    return [Figure("mesh_convergence", "Full-model mesh convergence", png(fig))]
