"""``python -m validation.compare``: why two models differ, for one case.

:func:`compute` (numbers, a JSON-able dict) apart from :func:`render` (figures and the
self-contained compare.html); :func:`write` puts them into a folder atomically. See
:mod:`validation.compare.cli` for the command line.
"""

from .compute import compute
from .render import figures, page
from .cli import main, render, write

__all__ = ["compute", "figures", "page", "render", "write", "main"]
