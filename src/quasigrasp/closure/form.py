"""Form closure: the paper's linear program (25)–(28) and its measure d (Section III-A).

    max d   s.t.   W_n c = 0            (22)
                   c - d 1 >= 0         (26)
                   d >= 0               (27)
                   A c >= h             (28)   default: the box -1 <= c <= 1

A grasp has form closure when d > 0 *and* W_n has full row rank n_q: the LP alone is
fooled by rank-deficient grasps (two opposing fingers have a positive null vector, yet the
object slides sideways), which are reported as no form closure with measure 0.

Without form closure a certificate is returned: a nonzero twist with ``W_n^T q_dot >= 0``
that the contacts do not prevent (Theorem 1, relations (19)–(20)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..grasp import Grasp, as_grasp, null_space, numerical_rank
from ..lp import LinearProgram, LPStatus, solve
from ..validation import GraspInputError, as_matrix, as_vector

__all__ = ["FormClosureResult", "Normalization", "form_closure", "unprevented_twist"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Normalization:
    """The bounding constraints (28): ``A c >= h``, feasible at ``c = 0`` (so ``h <= 0``)."""

    A: FloatArray
    h: FloatArray

    @classmethod
    def coerce(cls, value: Normalization | tuple[ArrayLike, ArrayLike] | None, n_c: int) -> Normalization | None:
        """None (the default box), a Normalization, or a pair (A, h), checked for n_c contacts."""
        if value is None:
            return None
        if isinstance(value, Normalization):
            return cls.of(value.A, value.h, n_c)  # re-checked: a Normalization can be built from anything
        if not isinstance(value, tuple | list) or len(value) != 2:
            raise GraspInputError("normalization", "expected a pair (A, h)")
        return cls.of(value[0], value[1], n_c)

    @classmethod
    def of(cls, A: ArrayLike, h: ArrayLike, n_c: int) -> Normalization:
        a = as_matrix(A, "normalization.A", cols=n_c)
        hv = as_vector(h, "normalization.h", length=a.shape[0])
        if np.any(hv > 0):
            raise GraspInputError("normalization.h", "must be <= 0 so that c = 0 is feasible (28)")
        return cls(a, hv)


@dataclass(frozen=True)
class FormClosureResult:
    """Outcome of the form-closure test.

    ``measure`` is d (0 when there is no form closure); ``lp_measure`` the LP's optimum as
    solved (positive for rank-deficient grasps that the LP alone would pass);
    ``null_intensities`` the optimal c_{n,null}; ``certificate`` an unprevented twist when
    there is no form closure (None otherwise).
    """

    form_closure: bool
    measure: float
    lp_measure: float
    null_intensities: FloatArray
    rank: int
    full_rank: bool
    certificate: FloatArray | None
    reason: str

    def to_dict(self) -> dict[str, object]:
        return {
            "form_closure": self.form_closure,
            "measure": self.measure,
            "lp_measure": self.lp_measure,
            "null_intensities": self.null_intensities.tolist(),
            "rank": self.rank,
            "full_rank": self.full_rank,
            "certificate": None if self.certificate is None else self.certificate.tolist(),
            "reason": self.reason,
        }


def form_closure_lp(w: FloatArray, normalization: Normalization | None = None) -> LinearProgram:
    """The LP (25)–(28) in the engine's form; variables ``(c_1..c_nc, d)``."""
    n_q, n_c = w.shape
    cost = np.zeros(n_c + 1)
    cost[-1] = -1.0  # maximise d
    rows = [np.hstack([w, np.zeros((n_q, 1))]), np.hstack([np.eye(n_c), -np.ones((n_c, 1))])]
    lower = [np.zeros(n_q), np.zeros(n_c)]
    upper = [np.zeros(n_q), np.full(n_c, np.inf)]
    col_lower = np.concatenate([np.full(n_c, -np.inf), [0.0]])
    col_upper = np.full(n_c + 1, np.inf)
    if normalization is None:
        col_lower[:n_c] = -1.0
        col_upper[:n_c] = 1.0
    else:
        k = normalization.A.shape[0]
        rows.append(np.hstack([normalization.A, np.zeros((k, 1))]))
        lower.append(normalization.h)
        upper.append(np.full(k, np.inf))
    return LinearProgram(cost, np.vstack(rows), np.concatenate(lower), np.concatenate(upper),
                         col_lower, col_upper)


def unprevented_twist(w: FloatArray, engine: str = "highs", rtol: float = 1e-9) -> FloatArray | None:
    """A unit twist z != 0 with ``W^T z >= 0`` (Theorem 1), or None if only z = 0 exists.

    For full-rank W this is the LP  max 1^T s  s.t.  W^T z = s,  0 <= s <= 1;  for
    rank-deficient W any vector of the left null space serves. The twist is in the
    coordinates of ``w``.

    >>> unprevented_twist(np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]))
    array([0., 0., 1.])
    """
    n_q, n_c = w.shape
    left = null_space(w.T, rtol)
    if left.shape[1] > 0:
        z = left[:, 0]
        return z / np.linalg.norm(z)
    cost = np.concatenate([np.zeros(n_q), -np.ones(n_c)])
    a = np.hstack([w.T, -np.eye(n_c)])
    col_lower = np.concatenate([np.full(n_q, -np.inf), np.zeros(n_c)])
    col_upper = np.concatenate([np.full(n_q, np.inf), np.ones(n_c)])
    sol = solve(LinearProgram(cost, a, np.zeros(n_c), np.zeros(n_c), col_lower, col_upper), engine)
    if sol.status is not LPStatus.OPTIMAL:
        raise RuntimeError(f"certificate LP: solver returned {sol.status.value} {sol.message}")
    if -sol.objective <= rtol:
        return None
    z = sol.x[:n_q]
    return z / np.linalg.norm(z)


def form_closure(
    grasp: Grasp,
    normalization: tuple[ArrayLike, ArrayLike] | Normalization | None = None,
    engine: str = "highs",
) -> FormClosureResult:
    """The form-closure test and measure d of eq (25)–(28).

    ``normalization`` is the paper's (28) as ``(A, h)`` with ``A c >= h``; by default the
    box ``-1 <= c <= 1`` ("a cube with edges of length 2"), which reproduces Table I.

    >>> import math
    >>> a = 1.2
    >>> W = [[0, 0, 1, -math.cos(a)], [1, 1, 0, -math.sin(a)], [-1, 0, 1.75, 0]]
    >>> r = form_closure(Grasp.from_matrices(W, [0, 0, 0]))
    >>> r.form_closure, round(r.measure, 3)
    (True, 0.298)
    """
    grasp = as_grasp(grasp)
    tol = grasp.tolerances
    ng = grasp.normalized()
    w = ng.wrench_matrix
    n_q, n_c = w.shape
    normalization = Normalization.coerce(normalization, n_c)
    rank = numerical_rank(w, tol.rank)
    sol = solve(form_closure_lp(w, normalization), engine)
    if sol.status is LPStatus.UNBOUNDED:
        raise GraspInputError("normalization", "(A, h) does not bound the LP (28)")
    if sol.status is not LPStatus.OPTIMAL:
        raise RuntimeError(f"form-closure LP: solver returned {sol.status.value} {sol.message}")
    d = max(0.0, float(sol.x[-1]))
    c_null = np.where(np.abs(sol.x[:n_c]) < 1e-12, 0.0, sol.x[:n_c]) + 0.0
    full_rank = rank == n_q
    closed = full_rank and d > tol.positive
    if closed:
        reason = "the contacts admit strictly positive null-space intensities and W_n has full rank"
        certificate = None
    else:
        if not full_rank:
            reason = f"W_n has rank {rank} < n_q = {n_q}: the contacts cannot resist every wrench"
        elif n_c <= n_q:
            reason = f"{n_c} contacts <= n_q = {n_q}: W_n has no strictly positive null vector"
        else:
            reason = "no strictly positive intensities in the null space of W_n (d = 0)"
        z = unprevented_twist(w, engine, tol.rank)
        if z is None:  # d within tolerance of 0 on both sides: the grasp is on the boundary
            certificate = None
            reason += " (on the boundary: no unprevented twist above tolerance either)"
        else:
            phys = ng.twist_direction_to_physical(z)
            certificate = phys / np.linalg.norm(phys)
    return FormClosureResult(
        form_closure=closed,
        measure=d if closed else 0.0,
        lp_measure=d,
        null_intensities=c_null,
        rank=rank,
        full_rank=full_rank,
        certificate=certificate,
        reason=reason,
    )
