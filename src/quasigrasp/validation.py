"""Argument checking shared by every entry point.

Every function here raises :class:`GraspInputError` (a :class:`ValueError`) whose message
starts with the name of the offending field, so the command line can print it as one line.

>>> as_vector([1, 2], "external_wrench", length=3)
Traceback (most recent call last):
...
quasigrasp.validation.GraspInputError: external_wrench: expected 3 numbers, got 2
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from itertools import chain
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "GraspInputError",
    "as_matrix",
    "as_number",
    "as_positive_number",
    "as_vector",
    "check_keys",
    "clip",
    "largest_magnitude",
]

#: the most characters of the input echoed in one error message
MAX_ECHO = 200


def clip(text: Any, limit: int = MAX_ECHO) -> str:
    """``text`` (a str, else its repr) cut to at most ``limit`` characters, for echoing input.

    >>> clip("k" * 1000)[-12:], len(clip("k" * 1000))
    ('kkk... (cut)', 200)
    """
    s = text if isinstance(text, str) else repr(text)
    if len(s) <= limit:
        return s
    tail = "... (cut)"
    return s[: limit - len(tail)] + tail


FloatArray = NDArray[np.float64]


class GraspInputError(ValueError):
    """Bad input: the message names the field, e.g. ``contacts[2].normal: is zero``."""

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")


#: the largest magnitude accepted anywhere: products and squares of inputs must stay finite
MAX_MAGNITUDE = 1e150


def largest_magnitude(arr: NDArray[np.float64]) -> float:
    """``max |a_i|`` of a float array (0 when empty), NaN or inf when an entry is: numpy's max and
    min propagate NaN, and their SIMD passes beat a compiled loop, whose NaN-aware maximum does not
    vectorise (22 µs against 8 µs for the 18,750 numbers of 625 planar 10-contact W).

    >>> largest_magnitude(np.array([1.0, -3.0])), largest_magnitude(np.zeros(0))
    (3.0, 0.0)
    """
    return max(float(arr.max()), -float(arr.min())) if arr.size else 0.0


def _contains_bool(value: Any, depth: int = 0) -> bool:
    """True when a (nested) list/tuple holds a bool or numpy bool: JSON's true is not 1."""
    if depth > 32:  # no array here is that deep; a YAML list that contains itself is infinitely so
        raise RecursionError
    if isinstance(value, list | tuple):
        return any(isinstance(v, bool | np.bool_) or _contains_bool(v, depth + 1) for v in value)
    return False


#: the exact types of plain Python numbers (``type(True)`` is bool, not int: booleans are not here)
_PLAIN_NUMBERS = frozenset((float, int))
_FLOATS = frozenset((float,))
_LISTS = frozenset((list,))
#: below this a float converted from a Python int came from an int64 (what np.asarray makes of ints)
_INT64_SAFE = 9223372036854774784.0  # the largest double below 2**63


def _check_magnitude(arr: FloatArray, field: str) -> FloatArray:
    if arr.size and float(np.max(np.abs(arr))) > MAX_MAGNITUDE:
        raise GraspInputError(field, f"contains a number of magnitude above {MAX_MAGNITUDE:g}")
    return arr


def _check_finite(arr: FloatArray, field: str) -> FloatArray:
    """``arr`` (float64) when finite with no magnitude above MAX_MAGNITUDE; one reduction when it is."""
    if arr.size and not np.abs(arr).max() <= MAX_MAGNITUDE:  # nan propagates through max: not <=
        if not np.isfinite(arr).all():
            raise GraspInputError(field, "contains a non-finite number (nan or inf)")
        raise GraspInputError(field, f"contains a number of magnitude above {MAX_MAGNITUDE:g}")
    return arr


def _to_float_array(value: Any, field: str) -> FloatArray:
    # fast path for float arrays: the checks below reduce to a copy and one finiteness check
    if type(value) is np.ndarray and value.dtype.kind == "f":
        return _check_finite(value.astype(np.float64), field)
    plain_rows = False
    if type(value) is list and value:
        kinds = set(map(type, value))
        # fast path for the common case, a flat list of plain numbers (a point, a normal); it
        # made batch parsing of 10,000 grasps 3x faster than the general checks below
        if kinds <= _PLAIN_NUMBERS:
            try:
                finite = all(map(math.isfinite, value))
            except OverflowError:  # an integer beyond float range: the general path says so
                finite = True
            else:
                if finite:
                    return _check_magnitude(np.array(value, dtype=np.float64), field)
            if not finite:
                raise GraspInputError(field, "contains a non-finite number (nan or inf)")
        else:
            # a list of rows of plain numbers (a type scan at C speed, not _contains_bool's walk)
            # holds no string, mapping or boolean
            plain_rows = kinds == {list} and _PLAIN_NUMBERS.issuperset(map(type, chain.from_iterable(value)))
    if not plain_rows:
        if isinstance(value, str | bytes | Mapping):
            raise GraspInputError(field, f"expected numbers, got {type(value).__name__}")
        try:
            has_bool = isinstance(value, bool) or _contains_bool(value)
        except RecursionError:
            raise GraspInputError(field, "is nested too deeply (or refers to itself)") from None
        if has_bool:
            raise GraspInputError(field, "expected numbers, got a boolean")
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError, OverflowError) as exc:  # ragged lists, huge integers
        raise GraspInputError(field, f"expected a rectangular array of numbers ({exc})") from None
    if arr.dtype == object or arr.dtype.kind not in "biufc":
        raise GraspInputError(field, "expected a rectangular array of numbers")
    if arr.dtype.kind == "b":
        raise GraspInputError(field, "expected numbers, got booleans")
    if arr.dtype.kind == "c":
        raise GraspInputError(field, "expected real numbers, got complex ones")
    try:
        arr = arr.astype(np.float64)
    except OverflowError:
        raise GraspInputError(field, f"contains a number of magnitude above {MAX_MAGNITUDE:g}") from None
    return _check_finite(arr, field)


class NotPlain(Exception):
    """Raised by :func:`plain_float_rows` and :func:`plain_float_vector` for input that is not
    plain (or not fine): the caller's fast path steps aside for its checking path, which gives the
    verdict and names the problem. Never escapes the library."""


def plain_float_rows(
    values: tuple[Any, ...], cols: int, bound: float = MAX_MAGNITUDE
) -> tuple[FloatArray, tuple[list[list[float]], ...] | None]:
    """``(stack, floats)``: the matrices ``values`` stacked into one new ``(len(values), n, cols)``
    float64 array, and ``values`` themselves when they are lists of Python floats only (else
    None; ``stack.tolist()`` gives them). :class:`NotPlain` unless each is *plain* and all are fine.

    Plain: all C-ordered float ndarrays of shape ``(n, cols)``, or all lists of ``n`` lists of ``cols``
    plain Python floats and ints; fine: ``n >= 1``, every entry finite with magnitude at most ``bound``
    (<= MAX_MAGNITUDE). Then each slice equals what :func:`as_matrix` returns for that value; on
    NotPlain, :func:`as_matrix` gives the verdict (and names the problem). One vectorised check
    for all the matrices: the fast path of the constructors (``Grasp.planar``).

    >>> stack, floats = plain_float_rows(([[0, 1]], [[2.5, 3]]), 2)
    >>> stack.tolist(), floats
    ([[[0.0, 1.0]], [[2.5, 3.0]]], None)
    >>> plain_float_rows(([[0, 1]], [[True, 3]]), 2)
    Traceback (most recent call last):
    ...
    quasigrasp.validation.NotPlain
    """
    floats = None
    first = values[0]
    kind = type(first)
    try:
        if kind is np.ndarray:
            shape = first.shape
            for v in values:
                # (C order: as_matrix keeps an array's memory order, and so does the stack)
                if type(v) is not kind or v.shape != shape or v.dtype.kind != "f" or not v.flags.c_contiguous:
                    raise NotPlain
            if len(shape) != 2 or not shape[0] or shape[1] != cols:
                raise NotPlain
            arr = np.array(values, dtype=np.float64)
        elif kind is list:
            n = len(first)
            for v in values:
                if type(v) is not kind or len(v) != n:
                    raise NotPlain
            rows = [*chain.from_iterable(values)]
            # rows: lists only (a dict of float keys would pass the scan below), of cols numbers
            if not n or not _LISTS.issuperset(map(type, rows)) or not {cols}.issuperset(map(len, rows)):
                raise NotPlain
            flat = [*chain.from_iterable(rows)]
            if _FLOATS.issuperset(map(type, flat)):
                floats = values
            elif _PLAIN_NUMBERS.issuperset(map(type, flat)):
                # as_matrix takes rows of ints through int64 (larger ones: uint64 or refused)
                bound = min(bound, _INT64_SAFE)
            else:
                raise NotPlain
            arr = np.array(flat, dtype=np.float64).reshape(len(values), n, cols)
        else:
            raise NotPlain
    except (ValueError, TypeError, OverflowError):
        raise NotPlain from None
    # every entry finite, of magnitude <= bound (nan compares false); counting is cheaper than a
    # max reduction on small arrays, and comparisons never warn
    if np.count_nonzero(np.abs(arr) <= bound) != arr.size:
        raise NotPlain
    return arr, floats


def plain_float_vector(value: Any, length: int, bound: float = MAX_MAGNITUDE) -> FloatArray:
    """``value`` as a new float64 array of ``length`` entries; :class:`NotPlain` unless it is a
    float ndarray of that shape or a list of that many plain Python floats and ints, all finite
    with magnitude at most ``bound`` (<= MAX_MAGNITUDE). Then it equals what :func:`as_vector`
    returns; on NotPlain, :func:`as_vector` gives the verdict.

    >>> plain_float_vector([0, -9.81, 0], 3).tolist()
    [0.0, -9.81, 0.0]
    >>> plain_float_vector([0, float("nan"), 0], 3)
    Traceback (most recent call last):
    ...
    quasigrasp.validation.NotPlain
    """
    if type(value) is np.ndarray:
        if value.dtype.kind != "f" or value.shape != (length,):
            raise NotPlain
        arr = value.astype(np.float64)
        if length > 8:
            if np.count_nonzero(np.abs(arr) <= bound) != length:
                raise NotPlain
            return arr
        items = arr.tolist()  # a few numbers: cheaper in Python
    elif type(value) is list and len(value) == length and _PLAIN_NUMBERS.issuperset(map(type, value)):
        items = value
        arr = None
    else:
        raise NotPlain
    for v in items:  # exact comparisons, also for ints; nan compares false
        if not -bound <= v <= bound:
            raise NotPlain
    return np.array(items, dtype=np.float64) if arr is None else arr


def as_vector(value: Any, field: str, length: int | None = None) -> FloatArray:
    """A finite 1-D float array, optionally of a given length."""
    arr = _to_float_array(value, field)
    if arr.ndim != 1:
        raise GraspInputError(field, f"expected a list of numbers, got an array of shape {arr.shape}")
    if length is not None and arr.shape[0] != length:
        raise GraspInputError(field, f"expected {length} numbers, got {arr.shape[0]}")
    return arr


def as_matrix(
    value: Any, field: str, rows: int | None = None, cols: int | None = None
) -> FloatArray:
    """A finite 2-D float array, optionally with a given number of rows and columns."""
    arr = _to_float_array(value, field)
    if arr.ndim != 2:
        raise GraspInputError(field, f"expected a matrix (list of rows), got shape {arr.shape}")
    if rows is not None and arr.shape[0] != rows:
        raise GraspInputError(field, f"expected {rows} rows, got {arr.shape[0]}")
    if cols is not None and arr.shape[1] != cols:
        raise GraspInputError(field, f"expected {cols} columns, got {arr.shape[1]}")
    return arr


def as_number(value: Any, field: str) -> float:
    """A finite number of magnitude at most ``MAX_MAGNITUDE`` (booleans are not numbers).

    >>> as_number(True, "time")
    Traceback (most recent call last):
    ...
    quasigrasp.validation.GraspInputError: time: expected a number, got bool
    """
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise GraspInputError(field, f"expected a number, got {type(value).__name__}")
    try:
        x = float(value)
    except OverflowError:
        raise GraspInputError(field, "is not finite") from None
    if not math.isfinite(x):
        raise GraspInputError(field, "is not finite")
    if abs(x) > MAX_MAGNITUDE:
        raise GraspInputError(field, f"has magnitude above {MAX_MAGNITUDE:g}")
    return x


def as_positive_number(value: Any, field: str) -> float:
    """A finite number > 0."""
    x = as_number(value, field)
    if x <= 0.0:
        raise GraspInputError(field, f"must be positive, got {x:g}")
    return x


def check_keys(
    mapping: Any, field: str, allowed: set[str], required: set[str] = frozenset()  # type: ignore[assignment]
) -> Mapping[str, Any]:
    """A mapping with no unknown keys and all required ones. An unknown key is named as given, or
    quoted when it is empty, blank or not printable (one line, never an empty field name).

    >>> check_keys({"": 1}, "", {"a"})
    Traceback (most recent call last):
    quasigrasp.validation.GraspInputError: '': unknown key (allowed: a)
    >>> check_keys({"x\\ny": 1}, "hand", {"a"})
    Traceback (most recent call last):
    quasigrasp.validation.GraspInputError: hand.'x\\ny': unknown key (allowed: a)
    """
    if not isinstance(mapping, Mapping):
        raise GraspInputError(field or "grasp", f"expected an object, got {type(mapping).__name__}")
    for key in mapping:
        if not isinstance(key, str):
            raise GraspInputError(field or "grasp", f"keys must be strings, got {clip(repr(key))}")
        if key not in allowed:
            hint = ", ".join(sorted(allowed))
            shown = clip(key if key.isprintable() and key.strip() else repr(key))  # "" or "a\nb": quoted, one line
            name = f"{field}.{shown}" if field else shown
            raise GraspInputError(name, f"unknown key (allowed: {hint})")
    for key in sorted(required):
        if key not in mapping:
            raise GraspInputError(f"{field}.{key}" if field else key, "is required")
    return mapping
