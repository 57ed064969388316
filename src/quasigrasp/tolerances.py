"""The one tolerance policy of quasigrasp.

Every analysis works on a *normalised* copy of the grasp (see
:meth:`quasigrasp.grasp.Grasp.normalized`): moments are taken about the contacts' centroid
and divided by a characteristic length ``L`` of the grasp (the largest distance of a
contact or the centre of mass from that centroid), wrenches by a force scale ``F`` and the
hand's normal velocities by a velocity scale ``V``. A grasp given in millimetres and kilonewtons and the
same grasp in metres and newtons therefore give the same normalised problem, and the
absolute tolerances below apply to numbers of order one.

=====================  =======================================================================
``rank``               singular values below ``rank * sigma_max`` (of the normalised W_n) count
                       as zero: rank, null spaces, linear independence of contacts.
``feasibility``        a constraint violated by at most this (normalised) is satisfied;
                       a slack at most this is *tight* (a maintained contact).
``positive``           a quantity above this is positive: the form-closure measure d, a wrench
                       intensity c_i, a null-space intensity. Table I's d = 9.6e-5 at
                       alpha = 1.5707 is well above it.
``optimality``         objective differences below this (relative to 1 + |objective|) are ties.
=====================  =======================================================================

>>> DEFAULT_TOLERANCES.positive
1e-09
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DEFAULT_TOLERANCES", "Tolerances"]


@dataclass(frozen=True, slots=True)
class Tolerances:
    """Absolute tolerances on the normalised problem (see the module docstring)."""

    rank: float = 1e-9
    feasibility: float = 1e-9
    positive: float = 1e-9
    optimality: float = 1e-9

    def __post_init__(self) -> None:
        for name in ("rank", "feasibility", "positive", "optimality"):
            value = getattr(self, name)
            if not (isinstance(value, float | int) and 0.0 < float(value) < 1.0):
                raise ValueError(f"tolerances.{name} must be a number in (0, 1), got {value!r}")


DEFAULT_TOLERANCES = Tolerances()
