"""Plain-text tables for the command line."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

__all__ = ["fmt", "fmt_vec", "table"]


def fmt(value: Any, digits: int = 4) -> str:
    """A number (or None/bool/str) as short text.

    >>> fmt(0.29791301), fmt(None), fmt(9.6e-05), fmt(True)
    ('0.2979', '-', '9.60e-05', 'yes')
    """
    if value is None:
        return "-"
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        x = float(value)
        if np.isnan(x):
            return "nan"
        if np.isinf(x):
            return "inf" if x > 0 else "-inf"
        if x == 0.0:
            return "0"
        if abs(x) < 10 ** (-digits) or abs(x) >= 10 ** (digits + 2):
            return f"{x:.{max(1, digits - 2)}e}"
        return f"{x:.{digits}f}".rstrip("0").rstrip(".")
    return str(value)


def fmt_vec(values: Iterable[Any] | None, digits: int = 4) -> str:
    """A vector as ``[a, b, c]`` text."""
    if values is None:
        return "-"
    return "[" + ", ".join(fmt(float(v), digits) for v in values) + "]"


def table(headers: Sequence[str], rows: Iterable[Sequence[Any]], title: str | None = None) -> str:
    """A fixed-width text table.

    >>> print(table(["a", "b"], [[1, 2.5]]))
    a  b
    -  ---
    1  2.5
    """
    text_rows = [[v if isinstance(v, str) else fmt(v) for v in row] for row in rows]
    widths = [len(h) for h in headers]
    for row in text_rows:
        for i, cell in enumerate(row):
            widths[i] = max(widths[i], len(cell))
    lines = []
    if title:
        lines.append(title)
    lines.append("  ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True)).rstrip())
    lines.append("  ".join("-" * w for w in widths).rstrip())
    for row in text_rows:
        lines.append("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
    return "\n".join(lines)
