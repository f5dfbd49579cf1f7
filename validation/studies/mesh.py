"""Full-model mesh convergence: element counts of body and bars refined together."""

from __future__ import annotations

import math

import numpy as np

from carriage.pairing import pair_modes

from .. import cases
from ..checks import at_most
from ..figures import COLOURS, figure, legend, png
from ..study import Context, Figure, Result, Table
from models.mesh import DEFAULT_BAR_ELEMENTS, DEFAULT_BODY_ELEMENTS

def default_mesh() -> tuple[int, int]:
    """(body, bar) elements of the full model's default mesh (models.mesh)."""
    return DEFAULT_BODY_ELEMENTS, DEFAULT_BAR_ELEMENTS


def meshes(quick: bool) -> tuple[tuple[int, int], ...]:
    """Default mesh halved, default, doubled and (full run) quadrupled, body and bars together."""
    b, r = default_mesh()
    out = [(b // 2, max(1, r // 2)), (b, r), (2 * b, 2 * r)]
    return tuple(out if quick else out + [(4 * b, 4 * r)])


def finest() -> tuple[int, int]:
    return meshes(False)[-1]


def mesh_series(ctx: Context, v, meshes):
    """{label: [f per mesh]} for the modes of the finest mesh below 30 Hz, MAC-paired."""
    ref = cases.full(v, *meshes[-1])
    mref = cases.modes(ref)
    series = {}
    for m in meshes:
        model = cases.full(v, *m)
        pairs = pair_modes(model, cases.modes(model), ref, mref, below_hz=30.0,
                           min_mac=ctx.thresholds["pairing"]["min_mac"])
        for p in pairs:
            series.setdefault(p.label, [math.nan] * len(meshes))[meshes.index(m)] = p.freq_a
    return series


def mesh_study(ctx: Context) -> Result:
    res = Result("mesh", "Full-model mesh convergence")
    ms = meshes(ctx.quick)
    default = default_mesh()
    lim = ctx.thresholds["mesh"]["frequency_rel"]
    fig, axes = figure(1, 1, width=7.5, height=4.2)
    ax = axes[0, 0]
    k = 0
    for v in cases.catalogue().vehicles("mesh", ctx.quick):
        name = cases.describe(v)
        series = mesh_series(ctx, v, ms)
        rows = []
        idef = ms.index(default)
        for lab, fs in series.items():
            fs = np.array(fs)
            errs = np.abs(fs / fs[-1] - 1.0)
            d1, d2 = abs(fs[-3] - fs[-2]), abs(fs[-2] - fs[-1])
            order = math.log2(d1 / d2) if d1 > 0 and d2 > 0 else math.nan
            rows.append([lab] + [round(float(x), 5) for x in fs] + [round(100 * float(errs[idef]), 5),
                                                                    None if math.isnan(order) else round(order, 2)])
            res.checks.append(at_most(f"full-model mesh convergence: {name}, {lab}", float(errs[idef]), lim,
                                      f"default {default} vs finest {ms[-1]} (body, bar) elements"))
            if lab.startswith("carriage body bending"):
                ax.loglog([m[0] for m in ms[:-1]], np.maximum(errs[:-1], 1e-9), "-o", ms=3,
                          color=COLOURS[k % len(COLOURS)], label=f"{name}: {lab}")
                k += 1
        res.tables.append(Table(f"Full model, mode frequencies [Hz] vs mesh — {name}",
                                ["mode"] + [f"{b}+{r} el." for b, r in ms] +
                                ["default vs finest [%]", "observed order"], rows))
        res.data[name] = series
    ax.axhline(lim, color="grey", ls=":", label=f"gate {100 * lim:g} %")
    ax.set_xlabel(f"body elements (bar elements refined with them; default {default})")
    ax.set_ylabel("|f / f_finest − 1|")
    ax.set_title(f"Full model: body-bending frequencies vs mesh, against the finest mesh {ms[-1]}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    legend(ax, fontsize=6)
    res.figures.append(Figure("mesh_convergence", "Full-model mesh convergence", png(fig)))
    return res
