"""The internal LP interface: one problem type, one solution type, any engine.

Every LP of quasigrasp is written as

    minimise    c^T x
    subject to  row_lower <= A x <= row_upper
                col_lower <= x   <= col_upper

with ``-inf``/``+inf`` for missing bounds (HiGHS's form). A solution carries the primal
``x``, the row duals ``y`` and the column duals (reduced costs) ``z`` with the convention

    c = A^T y + z,
    y_i >= 0 where row i is at its lower bound, y_i <= 0 at its upper bound, 0 if slack;
    z_j likewise for the bounds of x_j.

so that the dual objective is ``sum(y_i * active bound_i) + sum(z_j * active bound_j)``.
:meth:`LPSolution.kkt_residuals` checks all of it against the problem, so any engine's
answer can be verified.

>>> p = LinearProgram(c=[1.0], A=[[1.0]], row_lower=[2.0], row_upper=[np.inf])
>>> from quasigrasp.lp import solve
>>> s = solve(p)
>>> s.status, float(s.x[0]), float(s.row_dual[0])
(<LPStatus.OPTIMAL: 'optimal'>, 2.0, 1.0)
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["KKTResiduals", "LPSolution", "LPStatus", "LinearProgram"]

FloatArray = NDArray[np.float64]


class LPStatus(enum.StrEnum):
    """Outcome of an LP solve (answers, not errors)."""

    OPTIMAL = "optimal"
    INFEASIBLE = "infeasible"
    UNBOUNDED = "unbounded"
    ERROR = "error"


def _vec(value: ArrayLike | None, n: int, fill: float) -> FloatArray:
    if value is None:
        return np.full(n, fill)
    arr = np.asarray(value, dtype=np.float64).reshape(-1)
    if arr.shape[0] != n:
        raise ValueError(f"expected {n} bounds, got {arr.shape[0]}")
    return arr


@dataclass(frozen=True)
class LinearProgram:
    """``min c^T x  s.t.  row_lower <= A x <= row_upper,  col_lower <= x <= col_upper``.

    Column bounds default to free variables; row bounds to ``-inf``/``+inf``.
    """

    c: FloatArray
    A: FloatArray
    row_lower: FloatArray = field(default=None)  # type: ignore[assignment]
    row_upper: FloatArray = field(default=None)  # type: ignore[assignment]
    col_lower: FloatArray = field(default=None)  # type: ignore[assignment]
    col_upper: FloatArray = field(default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        c = np.asarray(self.c, dtype=np.float64).reshape(-1)
        a = np.asarray(self.A, dtype=np.float64)
        if a.size == 0:
            a = a.reshape(0, c.shape[0])
        if a.ndim != 2 or a.shape[1] != c.shape[0]:
            raise ValueError(f"A must be (m, {c.shape[0]}), got {a.shape}")
        m, n = a.shape
        object.__setattr__(self, "c", c)
        object.__setattr__(self, "A", a)
        object.__setattr__(self, "row_lower", _vec(self.row_lower, m, -np.inf))
        object.__setattr__(self, "row_upper", _vec(self.row_upper, m, np.inf))
        object.__setattr__(self, "col_lower", _vec(self.col_lower, n, -np.inf))
        object.__setattr__(self, "col_upper", _vec(self.col_upper, n, np.inf))
        for name in ("c", "A", "row_lower", "row_upper", "col_lower", "col_upper"):
            arr = getattr(self, name)
            if np.any(np.isnan(arr)):
                raise ValueError(f"{name} contains nan")
        if np.any(self.row_lower > self.row_upper) or np.any(self.col_lower > self.col_upper):
            # contradictory bounds are legal input: the LP is simply infeasible
            pass

    @property
    def num_rows(self) -> int:
        return int(self.A.shape[0])

    @property
    def num_cols(self) -> int:
        return int(self.A.shape[1])


@dataclass(frozen=True)
class KKTResiduals:
    """How far a solution is from satisfying the optimality conditions (all >= 0)."""

    primal: float  # worst bound violation of x and A x
    dual: float  # || c - A^T y - z ||_inf
    dual_sign: float  # worst wrong-signed or wrongly nonzero multiplier (times slack)
    gap: float  # |primal objective - dual objective|

    def worst(self) -> float:
        return max(self.primal, self.dual, self.dual_sign, self.gap)


def _multiplier_value(mult: FloatArray, lower: FloatArray, upper: FloatArray) -> float:
    """sum of mult_i * bound_i, picking the bound each multiplier's sign refers to."""
    total = 0.0
    for m, lo, up in zip(mult, lower, upper, strict=True):
        if m > 0:
            total += m * lo if np.isfinite(lo) else np.inf * m
        elif m < 0:
            total += m * up if np.isfinite(up) else np.inf * -m
    return total


@dataclass(frozen=True)
class LPSolution:
    """An engine's answer. ``x``, duals and objective are meaningful when OPTIMAL."""

    status: LPStatus
    x: FloatArray
    row_dual: FloatArray
    col_dual: FloatArray
    objective: float
    engine: str = ""
    message: str = ""
    iterations: int = 0

    @property
    def optimal(self) -> bool:
        return self.status is LPStatus.OPTIMAL

    def dual_objective(self, problem: LinearProgram) -> float:
        return _multiplier_value(self.row_dual, problem.row_lower, problem.row_upper) + (
            _multiplier_value(self.col_dual, problem.col_lower, problem.col_upper)
        )

    def kkt_residuals(self, problem: LinearProgram) -> KKTResiduals:
        """Primal feasibility, dual feasibility, complementary slackness, duality gap."""
        x, y, z = self.x, self.row_dual, self.col_dual
        ax = problem.A @ x
        primal = max(
            0.0,
            float(np.max(problem.row_lower - ax, initial=0.0)),
            float(np.max(ax - problem.row_upper, initial=0.0)),
            float(np.max(problem.col_lower - x, initial=0.0)),
            float(np.max(x - problem.col_upper, initial=0.0)),
        )
        dual = float(np.max(np.abs(problem.c - problem.A.T @ y - z), initial=0.0))

        def sign_err(mult: FloatArray, val: FloatArray, lo: FloatArray, up: FloatArray) -> float:
            worst = 0.0
            for m, v, a, b in zip(mult, val, lo, up, strict=True):
                if m > 0:
                    worst = max(worst, m * (v - a) if np.isfinite(a) else np.inf)
                elif m < 0:
                    worst = max(worst, -m * (b - v) if np.isfinite(b) else np.inf)
            return worst

        dual_sign = max(
            sign_err(y, ax, problem.row_lower, problem.row_upper),
            sign_err(z, x, problem.col_lower, problem.col_upper),
        )
        gap = abs(float(problem.c @ x) - self.dual_objective(problem))
        return KKTResiduals(primal, dual, dual_sign, gap)
