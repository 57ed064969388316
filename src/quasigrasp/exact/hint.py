"""The borderline hint of the floating-point results (exact mode tells the two sides apart).

A floating-point answer decided by a tolerance cannot tell "on the boundary" from "just
inside": a result whose deciding quantity lies within :data:`BORDERLINE_FACTOR` times its
tolerance of the boundary (or, for an indeterminate velocity, always: Theorem 5's degeneracy holds
only on exactly degenerate geometry) says ``borderline=True`` and its message ends with
:data:`HINT`.

>>> near(5e-7, 1e-9), near(0.0, 1e-9), near(2e-6, 1e-9)
(True, False, False)
"""

from __future__ import annotations

from ..tolerances import DEFAULT_TOLERANCES

__all__ = ["BORDERLINE_FACTOR", "HINT", "near", "with_hint"]

#: how many tolerances away from a boundary an answer still counts as borderline
BORDERLINE_FACTOR = 1000.0
HINT = "borderline: run with exact=True"


def near(value: float, tol: float, zero_counts: bool = False) -> bool:
    """Is ``|value|`` within ``BORDERLINE_FACTOR * tol`` of 0 (an exact 0 only with ``zero_counts``)?
    A value at roundoff level (``|value| <= DEFAULT_TOLERANCES.roundoff``, the values are of the
    normalised problem) counts as an exact 0: whether an engine leaves 1.9e-16 or 0.0 there must
    not change the answer."""
    v = abs(float(value))
    if v <= DEFAULT_TOLERANCES.roundoff:
        return zero_counts
    return v <= BORDERLINE_FACTOR * tol


def with_hint(message: str, borderline: bool) -> str:
    """``message`` with the hint appended when ``borderline``."""
    if not borderline:
        return message
    return f"{message} ({HINT})" if message else HINT
