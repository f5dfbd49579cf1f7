"""Exudyn's console output (warnings, solver messages) goes to standard error, never standard
output, so that ``--json`` and CSV on standard output stay parseable.

Exudyn 1.13 prints through Python's ``sys.stdout`` (its ``print``); its own switches either
silence everything (``exudyn.SetWriteToConsole(False)``, deprecated) or write to a file
(``exudyn.SetWriteToFile``), and neither sends the warnings to standard error. So around
every Exudyn call ``sys.stdout`` is pointed at ``sys.stderr`` and, for anything written by
the C++ side to file descriptor 1, descriptor 1 at descriptor 2.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import os
import sys

try:
    _libc = ctypes.CDLL(None)
except OSError:  # pragma: no cover - no C library to flush
    _libc = None


def _flush_c() -> None:
    if _libc is not None:
        _libc.fflush(None)


@contextlib.contextmanager
def to_stderr():
    """Within the block, Python's and the C library's standard output go to standard error."""
    with contextlib.suppress(Exception):
        sys.stdout.flush()
    _flush_c()
    saved = None
    try:
        saved = os.dup(1)
        os.dup2(2, 1)
    except OSError:  # no descriptors 1/2 (embedded interpreter): Python-level redirection only
        saved = None
    try:
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        _flush_c()
        with contextlib.suppress(Exception):
            sys.stderr.flush()
        if saved is not None:
            os.dup2(saved, 1)
            os.close(saved)


def quiet_stdout(func):
    """Decorator: :func:`to_stderr` around ``func``."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with to_stderr():
            return func(*args, **kwargs)

    return wrapper
