"""Effectivity of the reduced models' error estimates over sweeps that ran the full model too.

    python scripts/estimate_effectivity.py DIR [DIR ...] [--json FILE]

For each sweep folder (``python -m validation.sweep ... --models modal-1,enriched,full``) and each
reduced model and quantity (body bending: one value per point; comfort index and FRF norm: one per
point and speed > 0): the count, the share where the estimate holds (estimate ≥ |actual error|),
and the effectivity estimate / |actual| where |actual| ≥ 0.1 % (median, 95th percentile, least),
then the rows where the estimate fails, with their parameters (docs/model.md §2.10).
``--modes N``: also every mode below 30 Hz (not only body bending) at N Sobol designs of the
paper's vehicle (l, d, kz, K), each reduced model's modes MAC-paired with the full model's.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from validation.sweep import load  # noqa: E402

QUANTITIES = ("body_bending", "comfort", "frf_norm")
SIGNIFICANT = 1e-3  # effectivity only where the actual |error| is at least 0.1 %


def rows_of(table, model: str, quantity: str):
    """(actual |error|, estimate, the rows' frame) of one model and quantity, both present."""
    t = table[(table["model"] == model) & table["error"].isna()]
    if quantity == "body_bending":
        t = t.drop_duplicates("point_key")
    a, e = t[f"{quantity}_rel_error"].abs().to_numpy(float), t[f"{quantity}_error_estimate"].to_numpy(float)
    ok = np.isfinite(a) & np.isfinite(e)
    return a[ok], e[ok], t[ok]


def summary(table, params) -> list[dict]:
    out = []
    for model in ("modal-1", "enriched"):
        for q in QUANTITIES:
            a, e, t = rows_of(table, model, q)
            if not a.size:
                continue
            big = a >= SIGNIFICANT
            eff = e[big] / a[big]
            fail = t[e < a]
            out.append({"model": model, "quantity": q, "rows": int(a.size), "holds": float(np.mean(e >= a)),
                        "significant": int(big.sum()),
                        "effectivity_median": float(np.median(eff)) if eff.size else None,
                        "effectivity_p95": float(np.percentile(eff, 95)) if eff.size else None,
                        "effectivity_min": float(eff.min()) if eff.size else None,
                        "failures": [{**{p: float(r[p]) for p in params}, "speed_kmh": float(r["speed_kmh"]),
                                      "actual": float(abs(r[f"{q}_rel_error"])),
                                      "estimate": float(r[f"{q}_error_estimate"])}
                                     for _, r in fail.head(8).iterrows()]})
    return out


def mode_effectivity(n: int) -> dict:
    """Per reduced model: paired modes below 30 Hz at n designs, the share where the frequency
    estimate holds, the effectivity median where |actual| ≥ 0.1 %, and the failures (label, actual,
    estimate)."""
    from scipy.stats import qmc

    from carriage.parameters import paper_vehicle
    from validation import registry
    from validation.evaluation import Case, evaluate

    rows = []
    for a, b, c, d in qmc.Sobol(4, seed=7).random(n):
        v = paper_vehicle().like_for_like().with_bar_length(3 + 9 * a).with_bar_diameter(0.1 + 0.15 * b) \
            .with_fastening(kz=10 ** (7 + 3 * c), K=[0.5, 1, 2, 5, np.inf][int(d * 5)])
        r = evaluate(Case(v, (registry.modal(1), registry.ENRICHED), estimates=True))
        for m in ("modal-1", "enriched"):
            est = {e.index: e.estimate for e in r.estimates[m].modes}
            rows += [(m, p.label, abs(p.error), est[p.index]) for p in r.comparisons[m].pairs
                     if p.index is not None and est.get(p.index) is not None]
    out = {}
    for m in ("modal-1", "enriched"):
        a = np.array([x[2] for x in rows if x[0] == m])
        e = np.array([x[3] for x in rows if x[0] == m])
        big = a >= SIGNIFICANT
        out[m] = {"pairs": int(a.size), "holds": float(np.mean(e >= a)), "significant": int(big.sum()),
                  "effectivity_median": float(np.median(e[big] / a[big])) if big.any() else None,
                  "failures": [x[1:] for x in rows if x[0] == m and x[3] < x[2]]}
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("dirs", nargs="*")
    p.add_argument("--json", default=None, help="also write the summary as JSON")
    p.add_argument("--modes", type=int, default=0, metavar="N", help="also every mode below 30 Hz at N designs")
    args = p.parse_args(argv)
    doc = {}
    if args.modes:
        doc["modes"] = mode_effectivity(args.modes)
        for m, r in doc["modes"].items():
            print(f"# every mode below 30 Hz, {args.modes} designs, {m}: {r['pairs']} pairs, holds "
                  f"{100 * r['holds']:.2f} %, effectivity median {r['effectivity_median']:.3f} "
                  f"({r['significant']} ≥ 0.1 %); fails: {r['failures']}")
    for d in args.dirs:
        table = load(d)
        params = [c for c in table.columns[: list(table.columns).index("point_key")]]
        doc[d] = {"points": int(table["point_key"].nunique()), "summary": summary(table, params)}
        print(f"# {d}: {doc[d]['points']} points")
        print(f"{'model':9s} {'quantity':13s} {'rows':>5s} {'holds':>7s} {'≥0.1%':>6s} {'eff median':>10s} "
              f"{'p95':>6s} {'min':>6s}")
        for r in doc[d]["summary"]:
            f = (lambda x: f"{x:6.3f}" if x is not None else "     –")
            print(f"{r['model']:9s} {r['quantity']:13s} {r['rows']:5d} {100 * r['holds']:6.2f}% {r['significant']:6d} "
                  f"{f(r['effectivity_median']):>10s} {f(r['effectivity_p95'])} {f(r['effectivity_min'])}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(doc, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
