"""Figure helpers: matplotlib figures drawn on their own Agg canvas (no pyplot, no global
backend) and rendered to PNG bytes, one house style.

Line style tells the model (solid: paper-faithful reduced, dashed: full model, dotted:
converged reduced), colour tells the case.
"""

from __future__ import annotations

import io

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

PAPER = dict(ls="-", lw=1.3)
FULL = dict(ls="--", lw=1.3)
CONVERGED = dict(ls=":", lw=1.5)
COLOURS = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
DPI = 90


def figure(nrows: int = 1, ncols: int = 1, *, width: float = 6.4, height: float = 3.6, dpi: float | None = None,
           layout: str = "constrained"):
    """(fig, axes array) sized per panel [inch], on an Agg canvas of its own."""
    fig = Figure(figsize=(width * ncols, height * nrows), layout=layout, **({} if dpi is None else {"dpi": dpi}))
    FigureCanvasAgg(fig)
    return fig, fig.subplots(nrows, ncols, squeeze=False)


def png(fig) -> bytes:
    """The figure as PNG bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight")
    return buf.getvalue()


def frf_axes(ax, title: str, *, acceleration: bool = False, log_x: bool = True):
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|acceleration FRF| [(m/s²)/m]" if acceleration else "|displacement FRF| [m/m]")
    ax.set_yscale("log")
    if log_x:
        ax.set_xscale("log")
    ax.set_xlim(0.5, 100.0)
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)


def legend(ax, **kw):
    h, lab = ax.get_legend_handles_labels()
    if h:
        ax.legend(**{"fontsize": 7, **kw})


# The three models of a comparison: paper-sized reduced (solid), enriched basis (dotted), full (dashed)
MODEL_STYLE = {"paper": dict(color=COLOURS[0], ls="-", lw=1.4), "enriched": dict(color=COLOURS[2], ls=":", lw=1.8),
               "full": dict(color=COLOURS[3], ls="--", lw=1.4)}
MODEL_SHORT = {"paper": "paper-sized", "enriched": "enriched", "full": "full"}


def mark_attachments(ax, geometry, part: str = "body"):
    """Vertical lines at the suspension points lc1, lc2 (dash-dotted) and the bar supports l1,
    l2 (dotted) along the body, or at the bar ends (at the supports) along the bars."""
    g = geometry
    if part == "body":
        for k, lab in (("lc2", "suspensions lc1, lc2"), ("lc1", None)):
            ax.axvline(g[k], color="0.45", lw=0.8, ls="-.", label=lab)
        if "l1" in g:
            for k, lab in (("l2", "bar supports l1, l2"), ("l1", None)):
                ax.axvline(g[k], color="0.2", lw=0.8, ls=(0, (1, 1)), label=lab)
    else:
        for x, lab in ((0.0, "bar ends (at the supports)"), (g["l"], None)):
            ax.axvline(x, color="0.2", lw=0.8, ls=(0, (1, 1)), label=lab)
