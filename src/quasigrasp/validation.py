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
from pathlib import Path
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
    "writable_output_path",
]

FloatArray = NDArray[np.float64]


class GraspInputError(ValueError):
    """Bad input: the message names the field, e.g. ``contacts[2].normal: is zero``."""

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")


#: the largest magnitude accepted anywhere: products and squares of inputs must stay finite
MAX_MAGNITUDE = 1e150


def _contains_bool(value: Any, depth: int = 0) -> bool:
    """True when a (nested) list/tuple holds a bool or numpy bool: JSON's true is not 1."""
    if depth > 32:  # no array here is that deep; a YAML list that contains itself is infinitely so
        raise RecursionError
    if isinstance(value, list | tuple):
        return any(isinstance(v, bool | np.bool_) or _contains_bool(v, depth + 1) for v in value)
    return False


def _check_magnitude(arr: FloatArray, field: str) -> FloatArray:
    if arr.size and float(np.max(np.abs(arr))) > MAX_MAGNITUDE:
        raise GraspInputError(field, f"contains a number of magnitude above {MAX_MAGNITUDE:g}")
    return arr


def _to_float_array(value: Any, field: str) -> FloatArray:
    # fast path for the common case, a flat list of plain numbers (a point, a normal); it
    # made batch parsing of 10,000 grasps 3x faster than the general checks below
    if type(value) is list and value and all(type(v) is float or type(v) is int for v in value):
        try:
            finite = all(math.isfinite(v) for v in value)
        except OverflowError:  # an integer beyond float range: the general path says so
            finite = True
        else:
            if finite:
                return _check_magnitude(np.array(value, dtype=np.float64), field)
        if not finite:
            raise GraspInputError(field, "contains a non-finite number (nan or inf)")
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
    if not np.all(np.isfinite(arr)):
        raise GraspInputError(field, "contains a non-finite number (nan or inf)")
    return _check_magnitude(arr, field)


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
    """A mapping with no unknown keys and all required ones."""
    if not isinstance(mapping, Mapping):
        raise GraspInputError(field or "grasp", f"expected an object, got {type(mapping).__name__}")
    for key in mapping:
        if not isinstance(key, str):
            raise GraspInputError(field or "grasp", f"keys must be strings, got {key!r}")
        if key not in allowed:
            hint = ", ".join(sorted(allowed))
            name = f"{field}.{key}" if field else key
            raise GraspInputError(name, f"unknown key (allowed: {hint})")
    for key in sorted(required):
        if key not in mapping:
            raise GraspInputError(f"{field}.{key}" if field else key, "is required")
    return mapping


def writable_output_path(path: Any, field: str, suffixes: tuple[str, ...]) -> Path:
    """An output file path with one of ``suffixes`` whose directory exists and is writable,
    checked before any work is done; else GraspInputError naming ``field``.

    >>> writable_output_path("out.jpg", "--gif", (".gif",))
    Traceback (most recent call last):
    ...
    quasigrasp.validation.GraspInputError: --gif: unsupported suffix '.jpg' (use .gif)
    """
    p = Path(str(path))
    if p.suffix.lower() not in suffixes:
        shown = repr(p.suffix) if p.suffix else "none"
        raise GraspInputError(field, f"unsupported suffix {shown} (use {', '.join(suffixes)})")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise GraspInputError(field, f"directory {str(parent)!r} does not exist")
    existed = p.exists()
    try:  # really try: permissions say little for root or on special file systems
        with open(p, "ab"):
            pass
    except OSError as exc:
        raise GraspInputError(field, f"{p} cannot be written ({exc.strerror or exc.__class__.__name__})") from None
    if not existed:
        p.unlink(missing_ok=True)
    return p
