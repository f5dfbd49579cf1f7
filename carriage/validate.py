"""Input checks shared by every package: a ValueError naming the parameter and its range.

Every check runs before any work, and its message names the parameter, the value given, the
unit and the allowed range, e.g. ``speed_kmh = -5.0 km/h must be a finite number in [0, ∞)``;
values are shown as plain numbers (:func:`show`: a numpy scalar as ``1.5``, not
``np.float64(1.5)``; a huge integer shortened). :func:`parse_float` reads a number a user
wrote (a CLI option, a CSV cell), :func:`read_text` a user's text file.
"""

from __future__ import annotations

import codecs
import math
import numbers
from pathlib import Path

import numpy as np

INFINITY_WORDS = ("inf", "+inf", "infinity", "+infinity", "∞", "+∞")
"""How a user writes +∞ (any case); "-inf" etc. is −∞."""


def show(value) -> str:
    """``value`` as a message shows it: numbers plain (``1.5``, ``5``, ``inf``; numpy scalars as
    Python's), an integer of more than 20 digits shortened, anything else as repr (shortened)."""
    if isinstance(value, (bool, np.bool_)):
        return repr(bool(value))
    if isinstance(value, numbers.Integral):
        if abs(int(value)) >= 10**4000:  # str() of an int of more than 4300 digits raises
            return f"{'-' if value < 0 else ''}(an integer of ~{int(abs(int(value)).bit_length() * 0.30103)} digits)"
        text = str(int(value))
        digits = text.lstrip("-")
        return text if len(digits) <= 20 else f"{text[:len(text) - len(digits)]}{digits[:6]}…({len(digits)} digits)"
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return _short(value)


def parse_float(text: str) -> float:
    """The number a user wrote: a decimal literal, or inf / infinity / ∞ (any case, signed); the
    Unicode minus − (U+2212) reads as '-'. ValueError, with the reason as its message ("is not a
    number", "is beyond the largest float ..."), for anything else: 'nan', and a literal that
    overflows (1e400 is refused, not read as inf)."""
    t = str(text).strip().replace("\u2212", "-")
    if t.lower().lstrip("-") in INFINITY_WORDS:
        return -math.inf if t.startswith("-") else math.inf
    try:
        v = float(t)
    except ValueError:
        raise ValueError("is not a number") from None
    if math.isnan(v):
        raise ValueError("is not a number (nan)")
    if math.isinf(v):
        raise ValueError(f"is beyond the largest float ({np.finfo(float).max:.3g}); write inf for infinity")
    return v


_BOMS = ((codecs.BOM_UTF32_LE, "utf-32"), (codecs.BOM_UTF32_BE, "utf-32"), (codecs.BOM_UTF8, "utf-8-sig"),
         (codecs.BOM_UTF16_LE, "utf-16"), (codecs.BOM_UTF16_BE, "utf-16"))


def read_text(path, what: str) -> str:
    """The text of a user's file, named ``what`` in messages (e.g. "--points 'p.csv'"): UTF-8
    (with or without a byte-order mark, which is dropped), or UTF-16/UTF-32 with their byte-order
    mark (as spreadsheets save "Unicode text"), read as such. ValueError naming the file for a
    file that cannot be read, and for any other encoding: UTF-16 without a byte-order mark (NUL
    bytes between the characters), or bytes that are not UTF-8 (e.g. Latin-1 or Windows-1252:
    save it as UTF-8)."""
    try:
        raw = Path(path).read_bytes()
    except OSError as e:
        raise ValueError(f"{what} cannot be read: {e.strerror}") from None
    encoding = next((enc for bom, enc in _BOMS if raw.startswith(bom)), None)
    if encoding is None and raw[:64].count(0) >= max(1, len(raw[:64]) // 4):
        half = "LE" if raw[1:2] == b"\0" else "BE"
        raise ValueError(f"{what} looks like UTF-16-{half} without a byte-order mark (NUL bytes between the "
                         "characters): save it as UTF-8")
    try:
        return raw.decode(encoding or "utf-8")
    except UnicodeDecodeError as e:
        if encoding is not None:
            raise ValueError(f"{what} starts with a {encoding.upper()} byte-order mark but is not valid "
                             f"{encoding.upper()} (byte {e.start})") from None
        line = raw[:e.start].count(b"\n") + 1
        raise ValueError(f"{what} is not UTF-8: byte 0x{raw[e.start]:02x} on line {line} (Latin-1 or "
                         "Windows-1252?): save it as UTF-8") from None


def _interval(low: float, high: float, low_inclusive: bool, high_inclusive: bool) -> str:
    lo = ("[" if low_inclusive else "(") + ("−∞" if low == -math.inf else f"{low:g}")
    hi = ("∞" if high == math.inf else f"{high:g}") + ("]" if high_inclusive else ")")
    return f"{lo}, {hi}"


def number(name: str, value, unit: str = "", *, low: float = 0.0, high: float = math.inf,
           low_inclusive: bool = False, high_inclusive: bool = False) -> float:
    """``value`` as a float if it is a real, finite number in the interval; else ValueError.

    The default interval is (0, ∞): a positive number. Strings, booleans and complex numbers
    are refused (``"34000"`` is a typo in a script, not a mass).
    """
    ok = isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
    try:
        v = float(value) if ok else math.nan
    except OverflowError:  # an integer beyond the largest float
        ok, v = False, math.nan
    infinite_ok = high == math.inf and high_inclusive  # e.g. a stiffness ratio K ∈ (0, ∞]
    ok = ok and (math.isfinite(v) or (infinite_ok and v == math.inf))
    ok = ok and (v >= low if low_inclusive else v > low) and (v <= high if high_inclusive else v < high)
    if not ok:
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {show(value)}{u} must be a {'' if infinite_ok else 'finite '}number in "
                         f"{_interval(low, high, low_inclusive, high_inclusive)}")
    return v


def positive(name: str, value, unit: str = "") -> float:
    """A finite number > 0."""
    return number(name, value, unit)


def non_negative(name: str, value, unit: str = "") -> float:
    """A finite number >= 0."""
    return number(name, value, unit, low_inclusive=True)


def integer(name: str, value, low: int, high: int | None = None) -> int:
    """``value`` as an int if it is a whole number in [low, high] (high None: no upper bound)."""
    try:
        ok = (not isinstance(value, (bool, np.bool_, str)) and int(value) == value and value >= low
              and (high is None or value <= high))
    except (TypeError, ValueError, OverflowError):  # nan, inf, non-numbers
        ok = False
    if not ok:
        rng = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} = {show(value)} must be an integer {rng}")
    return int(value)


def array(name: str, value, unit: str = "", *, low: float = 0.0, low_inclusive: bool = True,
          high: float = math.inf, high_inclusive: bool = True, ndim: int = 1,
          nonempty: bool = True) -> np.ndarray:
    """A float array of ``ndim`` dimensions (scalars promoted for ndim 1), every entry finite and
    in [low, high] (by default [low, ∞)): e.g. frequencies [Hz] or speeds [km/h]. Complex,
    boolean and string entries are refused (never silently converted). The message names the
    first offending entry."""
    u = f" {unit}" if unit else ""
    rng = _interval(low, high, low_inclusive, high_inclusive and high != math.inf)
    try:
        raw = np.asarray(value)
        ok = raw.dtype.kind in "iuf" or (raw.dtype.kind == "O" and all(
            isinstance(x, numbers.Real) and not isinstance(x, bool) for x in raw.ravel()))
        a = raw.astype(float) if ok else None
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise ValueError(f"{name} = {_short(value)} must be an array of real numbers in {rng}") from None
    if ndim == 1:
        a = np.atleast_1d(a)
    if a.ndim != ndim or (nonempty and a.size == 0):
        raise ValueError(f"{name} must be a {'non-empty ' if nonempty else ''}{ndim}-D array, "
                         f"not of shape {a.shape}")
    with np.errstate(invalid="ignore"):
        bad = (~np.isfinite(a) | ~(a >= low if low_inclusive else a > low)
               | ~(a <= high if high_inclusive else a < high))
    if np.any(bad):
        i = tuple(int(k) for k in np.argwhere(bad)[0])
        where = f"[{', '.join(map(str, i))}]" if a.ndim else ""
        raise ValueError(f"{name}{where} = {float(a[i])!r}{u} must be a finite number in {rng}")
    return a


def _short(value) -> str:
    """repr of a value, at most 60 characters (an int of 400 digits as show() gives it);
    a NumPy scalar as the plain number."""
    if isinstance(value, np.generic) and isinstance(value.item(), (int, float)):
        value = value.item()
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**60:
        return show(value)
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
