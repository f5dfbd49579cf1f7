"""Output folders of the commands (run_all, compare, sweep): a folder is the command's own, or it
is refused before any work.

A command writes only into a new folder, an empty one, or one holding its own earlier output,
recognised by the marker file :data:`MARKER` that the command writes: it names the command and
every file it wrote. A folder holding anything else — a file the marker does not list, another
command's output, a folder without a marker — is refused, naming what is in the way; nothing a
command did not write is ever deleted. :func:`replace` builds the new output in a temporary
folder beside the target and swaps it in (carriage.atomic.replace_folder): readers see the
whole old output or the whole new one, and an interrupted run leaves the old one. A lock file
beside the folder (.NAME.lock) refuses a second command writing into the same folder.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
import tempfile
from pathlib import Path

from carriage import atomic

MARKER = ".abb-output.json"


def _marker(out: Path) -> dict | None:
    try:
        doc = json.loads((out / MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) and isinstance(doc.get("files"), list) else None


def _entries(out: Path) -> list[str]:
    """Every file and link below ``out`` (relative, posix), and every empty folder."""
    found = []
    for root, dirs, files in os.walk(out, followlinks=False):
        rel = Path(root).relative_to(out)
        found += [(rel / f).as_posix() for f in files]
        found += [(rel / d).as_posix() for d in dirs if os.path.islink(Path(root) / d)]
        if not dirs and not files and Path(root) != out:
            found.append(rel.as_posix() + "/")
    return sorted(found)


def _writable(folder: Path, text: str, option: str) -> None:
    """ValueError unless a folder can be created in ``folder`` (tried: permissions alone do not
    tell, e.g. for root or on /proc)."""
    try:
        probe = tempfile.mkdtemp(prefix=".write-probe-", dir=folder)
    except OSError as e:
        raise ValueError(f"{option} = {text!r}: cannot write into {str(folder)!r} ({e.strerror})") from None
    os.rmdir(probe)


def check(text, command: str, option: str = "--out", owns=None) -> Path:
    """The absolute output folder of ``command`` for the option's value ``text``; ValueError,
    before any work, unless it is new, empty, or ``command``'s own earlier output (its marker, and
    nothing the marker does not list; ``owns(relative path)``: a test for files the command writes
    as it goes, e.g. the sweep's part files)."""
    if not isinstance(text, (str, os.PathLike)) or not str(text).strip():
        raise ValueError(f"{option} must name a folder, not an empty string" if isinstance(text, str) else
                         f"{option} must name a folder, not {text!r}")
    out = Path(text).absolute()
    if out.name in ("", ".", ".."):
        raise ValueError(f"{option} = {str(text)!r} must name a folder by its name (not a root or '..')")
    if out.is_symlink() or (out.exists() and not out.is_dir()):
        raise ValueError(f"{option} = {str(text)!r} exists and is not a folder")
    if out.exists():
        _claim_existing(out, str(text), command, option, owns)
    ancestor = out.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ValueError(f"{option} = {str(text)!r}: {str(ancestor)!r} is not a folder")
    _writable(out if out.exists() else ancestor, str(text), option)
    return out


def _claim_existing(out: Path, text: str, command: str, option: str, owns) -> None:
    entries = _entries(out)
    if not entries:
        return
    marker = _marker(out)
    if marker is None:
        raise ValueError(f"{option} = {text!r} holds files that no {command} wrote ({_few(entries)}): choose a new "
                         "or empty folder, or an earlier output folder of this command")
    if marker.get("command") != command:
        raise ValueError(f"{option} = {text!r} holds the output of {marker.get('command')!r}, not of {command}: "
                         "choose another folder")
    listed = set(marker["files"]) | {MARKER}
    foreign = [e for e in entries if e not in listed and not (owns and owns(e))]
    if foreign:
        raise ValueError(f"{option} = {text!r} holds files that {command} did not write ({_few(foreign)}): move them "
                         "away, or choose another folder (nothing a command did not write is deleted)")


def _few(names) -> str:
    return ", ".join(names[:3]) + (", …" if len(names) > 3 else "")


def mark(out: Path, command: str, files) -> None:
    """Write ``out``'s marker: ``command`` wrote ``files`` (relative paths)."""
    atomic.write_json(Path(out) / MARKER, {"command": command, "files": sorted(set(files))})


@contextlib.contextmanager
def lock(out: Path, command: str):
    """Hold the lock file beside ``out`` (fcntl.flock); ValueError if another command holds it.
    Temporary folders a killed run left beside ``out`` are removed (the lock makes them ours)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    path = out.parent / f".{out.name}.lock"
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise ValueError(f"{str(out)!r} is being written by another {command} (lock {str(path)!r} is held): wait for "
                         "it to finish, or choose another folder") from None
    try:
        for stale in out.parent.glob(f".{out.name}.new-*"):
            shutil.rmtree(stale, ignore_errors=True)
        yield
    finally:
        os.close(fd)


def replace(out: Path, files: dict[str, bytes], command: str) -> None:
    """Make ``out`` hold exactly ``files`` ({relative path: bytes}) and the marker: built in a
    temporary folder beside it, then swapped in whole (call :func:`check` first)."""
    out = Path(out)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.new-", dir=out.parent))
    try:
        os.chmod(tmp, 0o777 & ~atomic.umask())
        for rel, data in files.items():
            atomic.write_bytes(tmp / rel, data)
        mark(tmp, command, files)
        atomic.replace_folder(tmp, out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
