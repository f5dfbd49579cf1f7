"""Issue 6 in the report: the enriched basis (free-free modes + static corrections) against
the modal basis — error against number of DOF, and the enriched model against the full model."""

from __future__ import annotations

from carriage.parameters import Variant, paper_vehicle

from .. import cases
from carriage.pairing import pair_modes, unpaired
from ..figures import png
from ..study import Context, Figure, Result, Table
from .common import try_full
from .truncation import frf_metrics


def _vehicles(quick):
    return [cases.abb(1e9)] if quick else [paper_vehicle(Variant.SPRING), cases.abb(1e9), cases.abb(1e7, 0.5)]


def enriched_study(ctx: Context) -> Result:
    res = Result("enriched", "Enriched basis")
    try:
        import reduced
        from reduced.convergence import dof_error_curve, plot_dof_error
    except ImportError as e:
        res.missing.append(f"the enriched basis (reduced.enriched / reduced.convergence) is not available: {e}")
        return res
    f = cases.metric_grid()
    for v in _vehicles(ctx.quick):
        name = cases.describe(v)
        curves = dof_error_curve(v.like_for_like(), comfort=not ctx.quick, progress=False)
        data = png(plot_dof_error(curves, name))
        tag = name.replace(" ", "_").replace("=", "").replace("–", "-").replace("∞", "inf")
        res.figures.append(Figure(f"enriched_dof_error_{tag}", f"Error against DOF, modal vs enriched basis — {name}",
                                  data, "reference: reduced.convergence's Hermite-FE model (axially rigid)"))
        full, why = try_full(v)
        if full is None:
            res.missing.append(why)
            continue
        mf = cases.modes(full)
        Hf = cases.frf(full, f, ["body-centre"], acceleration=True)[:, 0]
        rows = []
        for label, model in [("modal, paper-faithful", cases.paper(v))] + [
                (f"enriched +{r} corrections", reduced.build(v.like_for_like(), basis="enriched", corrections=r))
                for r in (0, 1, 2, 3)] + [("modal, N = 20", cases.reduced(v, 20))]:
            pairs = pair_modes(model, cases.modes(model), full, mf, below_hz=30.0,
                               min_mac=ctx.thresholds["pairing"]["min_mac"])
            bend = next((p for p in pairs if p.label == "carriage body bending 1"), None)
            worst = max((abs(p.rel_error) for p in pairs), default=float("nan"))
            m = frf_metrics(f, cases.frf(model, f, ["body-centre"], acceleration=True)[:, 0], Hf)
            rows.append([label, model.n, None if bend is None else round(bend.freq_a, 4),
                         None if bend is None else round(100 * bend.rel_error, 3), round(100 * worst, 3),
                         len(unpaired(pairs, mf, 30.0)), round(m["rel_norm"], 4)])
        res.tables.append(Table(f"Enriched and modal bases against the full model — {name}",
                                ["model", "DOF", "body bending [Hz]", "error [%]", "worst mode < 30 Hz [%]",
                                 "full modes < 30 Hz unpaired", "body-centre acc. FRF rel. norm"], rows))
        res.data[name] = rows
        enr = [r for r in rows if r[0].startswith("enriched") and r[3] is not None]
        if enr:
            best = min(enr, key=lambda r: (abs(r[3]), r[1]))
            res.findings.append(
                f"{name}: enriched basis, {best[0]} ({best[1]} DOF): body bending {best[2]:.4f} Hz, "
                f"{best[3]:+.3f} % from the full model (modal N = 20, {rows[-1][1]} DOF: {rows[-1][3]:+.3f} %; "
                f"paper-faithful: {rows[0][3]:+.3f} %).")
    return res
