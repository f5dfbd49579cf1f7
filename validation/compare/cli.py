"""``python -m validation.compare [vehicle options] [--below-hz F] --out DIR [--json]``.

One case, three models — the paper-sized reduced model, the enriched basis and the full
model — compared in DIR/compare.html (self-contained), DIR/figures/*.png (+ one GIF) and
DIR/compare.json: MAC-paired modes, mode shapes of body and bars, curvature of body bending 1,
FRFs, ride values against speed and the attribution of the body-bending-1 difference.
``--json`` prints compare.json to stdout (Exudyn's console output goes to stderr). Bad input
exits 2 before any work; DIR is written whole or not at all.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from carriage import atomic
from carriage.cli import add_vehicle_arguments, vehicle_from_args

from .compute import DEFAULT_BELOW_HZ, MAX_BELOW_HZ, check_below_hz, compute
from .render import figures, page


def render_files(data: dict) -> dict[str, bytes]:
    """{path relative to DIR: bytes}: figures/…, compare.json, compare.html."""
    figs = figures(data)
    files = {f"figures/{name}": b for name, b in figs.items()}
    files["compare.json"] = (json.dumps(data, indent=1, allow_nan=False) + "\n").encode("utf-8")
    files["compare.html"] = page(data, figs).encode("utf-8")
    return files


def check_out(text: str) -> Path:
    """--out DIR: a folder (new or existing) in an existing, writable folder."""
    if not text:
        raise ValueError("--out must name a folder, not an empty string")
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out = {text!r} exists and is not a folder")
    parent = out.resolve().parent
    if not parent.is_dir():
        raise ValueError(f"--out = {text!r}: folder {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK) or (out.exists() and not os.access(out, os.W_OK)):
        raise ValueError(f"--out = {text!r} is not writable")
    return out


def write(out: Path, files: dict[str, bytes]) -> None:
    """Write ``files`` into ``out``: a new folder is built beside it and renamed into place (it
    appears whole); into an existing one each file is replaced atomically, figures first and
    compare.html last, and figures of an earlier run that this one did not write are removed."""
    out = Path(out)
    if not out.exists():
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.resolve().parent))
        try:
            os.chmod(tmp, 0o777 & ~atomic._umask())
            for rel, data in files.items():
                atomic.write_bytes(tmp / rel, data)
            os.rename(tmp, out)
            return
        except FileExistsError:  # created meanwhile by someone else: write into it instead
            pass
        except OSError as e:
            if not out.exists():
                raise
            del e
        finally:
            if tmp.exists():
                shutil.rmtree(tmp, ignore_errors=True)
    order = sorted(files, key=lambda r: (r == "compare.html", r == "compare.json", r))
    for rel in order:
        atomic.write_bytes(out / rel, files[rel])
    written = {Path(r).name for r in files if r.startswith("figures/")}
    for old in list((out / "figures").glob("*.png")) + list((out / "figures").glob("*.gif")):
        if old.name not in written:
            old.unlink()


@contextlib.contextmanager
def stdout_to_stderr():
    """Send everything written to stdout — sys.stdout and file descriptor 1 (Exudyn's console
    output) — to stderr."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def parse_args(argv=None):
    p = argparse.ArgumentParser(prog="python -m validation.compare", description=__doc__.split("\n\n")[1])
    add_vehicle_arguments(p)
    p.add_argument("--below-hz", type=float, default=DEFAULT_BELOW_HZ, metavar="F",
                   help=f"modes below F Hz are tabulated and drawn (default {DEFAULT_BELOW_HZ:g}; at most "
                        f"{MAX_BELOW_HZ:g}, the FRF band's end)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (compare.html, compare.json, figures/)")
    p.add_argument("--json", action="store_true", help="also print compare.json to stdout")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    vehicle = vehicle_from_args(args)  # every check before any work
    below = check_below_hz(args.below_hz)
    out = check_out(args.out)
    t0 = time.perf_counter()

    def say(msg):
        print(f"[{time.perf_counter() - t0:6.1f} s] {msg}", file=sys.stderr, flush=True)

    with stdout_to_stderr():
        data = compute(vehicle, below_hz=below, progress=say)
        say("figures and page")
        files = render_files(data)
        write(out, files)
    say(f"wrote {out / 'compare.html'}, {out / 'compare.json'} and {sum(r.startswith('figures/') for r in files)} "
        f"figures")
    if args.json:
        sys.stdout.write(files["compare.json"].decode("utf-8"))
        sys.stdout.flush()
    return 0
