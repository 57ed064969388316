"""Plain-text tables for the command line."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .normalization import drop_roundoff
from .tolerances import DEFAULT_TOLERANCES

__all__ = ["falling_rows", "fmt", "fmt_vec", "render_friction", "round_off", "table"]


def fmt(value: Any, digits: int = 4) -> str:
    """A number (or None/bool/str) as short text; roundoff (at most the policy's ``roundoff``,
    1e-12, in size) is printed as 0.

    >>> fmt(0.29791301), fmt(None), fmt(9.6e-05), fmt(True), fmt(-7.523e-37)
    ('0.2979', '-', '9.60e-05', 'yes', '0')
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
        if abs(x) <= DEFAULT_TOLERANCES.roundoff:
            return "0"
        if abs(x) < 10 ** (-digits) or abs(x) >= 10 ** (digits + 2):
            return f"{x:.{max(1, digits - 2)}e}"
        return f"{x:.{digits}f}".rstrip("0").rstrip(".")
    return str(value)


def fmt_vec(values: Iterable[Any] | None, digits: int = 4) -> str:
    """A vector as ``[a, b, c]`` text, entries below the policy's ``roundoff`` times its largest
    (at least 1) printed as 0 (:func:`round_off`).

    >>> fmt_vec([2.0, 3e-15, -0.5])
    '[2, 0, -0.5]'
    """
    if values is None:
        return "-"
    return "[" + ", ".join(fmt(float(v), digits) for v in round_off(list(values))) + "]"


def round_off(values: Any) -> np.ndarray:
    """``values`` (a vector) with the entries below the policy's ``roundoff`` times the largest
    (at least 1) set to exactly 0, as reports print them.

    >>> round_off([0.5, -7.523e-37, 0.0]).tolist(), round_off([float("inf"), 1e-13]).tolist()
    ([0.5, 0.0, 0.0], [inf, 0.0])
    """
    a = np.array(values, dtype=np.float64).ravel()
    finite = np.isfinite(a)
    if finite.all():
        return drop_roundoff(a, rtol=DEFAULT_TOLERANCES.roundoff)
    scale = max(1.0, float(np.max(np.abs(a[finite]), initial=0.0)))  # inf and nan set no scale
    a[finite & (np.abs(a) <= DEFAULT_TOLERANCES.roundoff * scale)] = 0.0
    return a + 0.0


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


def falling_rows(motion: Any) -> list[list[str]]:
    """Rows for the motion table of ``analyze``: the start of the fall of an unstable grasp
    (``MotionResult.falling_acceleration``), empty when there is none."""
    fall = getattr(motion, "falling_acceleration", None)
    if fall is None:
        return []
    return [
        ["falling acceleration (Gauss)", fmt_vec(fall.acceleration)],
        ["falling direction (unit kinetic energy)", fmt_vec(fall.direction)],
        ["contacts that stay / break", f"{list(fall.staying_contacts)} / {list(fall.breaking_contacts)}"],
        ["forces at the start of the fall", fmt_vec(fall.contact_forces)],
    ]


def render_friction(friction: Any) -> str:
    """The ``friction`` section of ``analyze`` (a :class:`quasigrasp.friction.summary.FrictionAnalysis`)."""
    cl, q, b = friction.closure, friction.quality, friction.bound
    cone = cl.cone if cl.edges is None else f"{cl.cone} ({cl.edges} edges)"
    rows = [
        ["mu per contact", fmt_vec(friction.mu)],
        ["cone model", cone],
        ["force closure with friction", cl.force_closure],
        ["measure d", cl.measure],
        ["min_friction (least common mu)", cl.min_friction],
        ["Ferrari-Canny epsilon (L1)", q.epsilon],
        ["hull volume", q.volume],
        ["worst wrench direction", fmt_vec(q.worst_direction)],
        ["torque scale", q.torque_scale],
    ]
    if b is not None:
        rows.append(["friction bound mu_bar", b.mu_bar if b.mu_bar is not None else b.binding])
        if b.mu_bar is not None:
            rows.append(["limited by", b.binding])
            if b.contact_modes is not None:
                rows.append(["contact modes with friction", ", ".join(b.contact_modes)])
    rows.append(["why (closure)", cl.message])
    rows.append(["why (quality)", q.message])
    return table(["friction (Coulomb cones)", ""], rows)
