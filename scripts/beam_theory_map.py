"""Where is an Euler–Bernoulli body enough? The trust map of ``full-eb`` against ``full`` from a
sweep over the body's shear stiffness and rotary inertia (docs/model.md §8.5).

    python -m validation.sweep --param "body.shear_stiffness=4.5311e8:4.5311e10:1.77828:log" \\
        --param "body.rotary_inertia=3.22:3297:2.37841:log" --models modal-1,enriched,full-eb,full \\
        --speeds 250 --out sweep_shear
    python scripts/beam_theory_map.py sweep_shear --png docs/images/beam_theory_map.png

The axes are the dimensionless s = EI/(κGA lc²) and the section's radius of gyration
r = √(ρI/ρ) [m]; the colour is |comfort index error| of the Euler–Bernoulli full model at the
sweep's (first) speed, with the 0.5 %, 1 % and 5 % contours.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("sweep", type=Path, help="a sweep folder over body.shear_stiffness and body.rotary_inertia")
    p.add_argument("--png", type=Path, default=Path("beam_theory_map.png"))
    p.add_argument("--vehicle", default=None, help="the sweep's vehicle file (default: the paper's)")
    args = p.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from carriage.vehicle_file import PAPER_FILE, load_vehicle
    from validation.sweep import load

    c = load_vehicle(args.vehicle or PAPER_FILE)[0].carriage
    table = load(args.sweep)
    e = table[(table.model == "full-eb") & table.error.isna()]
    if e.empty or not {"body.shear_stiffness", "body.rotary_inertia"} <= set(e.columns):
        raise SystemExit("error: the sweep needs model full-eb and parameters body.shear_stiffness, body.rotary_inertia")
    e = e[e.speed_kmh == e.speed_kmh.min()]
    s = c.EcIc / (e["body.shear_stiffness"].to_numpy() * c.lc**2)
    r = np.sqrt(e["body.rotary_inertia"].to_numpy() / c.rho_c)
    z = 100 * np.abs(e.comfort_rel_error.to_numpy())
    fig, ax = plt.subplots(figsize=(6.4, 4.6), layout="constrained")
    sc = ax.scatter(s, r, c=z, cmap="viridis", norm=matplotlib.colors.LogNorm(), s=60)
    cs = ax.tricontour(np.log10(s), np.log10(r), np.log10(z), levels=np.log10([0.5, 1.0, 5.0]), colors="k")
    cs.remove()  # drawn again in the data coordinates of the log axes
    for level, segs, style in zip((0.5, 1.0, 5.0), cs.allsegs, (":", "--", "-")):
        for k, seg in enumerate(segs):
            ax.plot(10 ** seg[:, 0], 10 ** seg[:, 1], "k", ls=style, label=f"|error| = {level:g} %" if k == 0 else None)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("shear parameter s = EI/(κGA lc²) [-]")
    ax.set_ylabel("section radius of gyration r = √(ρI/ρ) [m]")
    ax.set_title(f"Comfort index at {e.speed_kmh.iloc[0]:g} km/h: Euler–Bernoulli full model\n"
                 "against the Timoshenko one (full-eb vs full)", fontsize=10)
    fig.colorbar(sc, ax=ax, label="|comfort index error| [%]")
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    args.png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.png, dpi=110)
    print(f"wrote {args.png}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
