"""``python -m validation.compare``: why two models differ, for one case.

:func:`compute` (numbers, a JSON-able dict, :mod:`.compute`) apart from the rendering
(:mod:`.render`: figures and the self-contained compare.html); :func:`render_files` gives
every output file's bytes and :func:`write` puts them into a folder atomically
(:mod:`.cli`, the command line).
"""

from .cli import main, render_files, write
from .compute import compute

__all__ = ["compute", "render_files", "write", "main"]
