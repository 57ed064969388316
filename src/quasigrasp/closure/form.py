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
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core import closure as core
from ..core.jit import interpreted, resolve_engine, run_core
from ..exact.certificates import FormClosureCertificate
from ..exact.hint import BORDERLINE_FACTOR, near, with_hint
from ..grasp import Grasp, as_grasp
from ..lp import LinearProgram
from ..results import ClosureStatus, Result
from ..tolerances import DEFAULT_TOLERANCES, Tolerances
from ..validation import GraspInputError, as_matrix, as_vector
from .size import engine_for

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
class FormClosureResult(Result):
    """Outcome of the form-closure test.

    ``status`` closed (form closure) or open; ``measure`` is d (0 when there is no form
    closure); ``lp_measure`` the LP's optimum as solved (positive for rank-deficient grasps
    that the LP alone would pass); ``null_intensities`` the optimal c_{n,null};
    ``certificate`` an unprevented twist when there is no form closure (None otherwise);
    ``message`` why. ``borderline`` (floating point): the answer is within tolerance of the
    boundary (d or the unprevented twist's margin near the tolerance, or a rank decided by it):
    run with ``exact=True``. With ``exact=True``: ``exact_measure`` is d as a Fraction (the float
    fields are the floats of the exact values) and ``exact_certificate`` the
    :class:`~quasigrasp.exact.certificates.FormClosureCertificate`.
    """

    status: ClosureStatus
    form_closure: bool
    measure: float
    lp_measure: float
    null_intensities: FloatArray
    rank: int
    full_rank: bool
    certificate: FloatArray | None
    message: str
    borderline: bool = False
    exact: bool = False
    exact_measure: Fraction | None = None
    exact_certificate: FormClosureCertificate | None = None


def form_closure_lp(w: FloatArray, normalization: Normalization | None = None) -> LinearProgram:
    """The LP (25)–(28) as printed, in the engine's form; variables ``(c_1..c_nc, d)``
    (:func:`quasigrasp.core.closure.measure_lp`; the box as the rows ``+-c >= -1``)."""
    n_c = w.shape[1]
    if normalization is None:
        a, h = np.vstack([np.eye(n_c), -np.eye(n_c)]), -np.ones(2 * n_c)
    else:
        a, h = normalization.A, normalization.h
    return LinearProgram(*interpreted(core.measure_lp)(w, np.ones(n_c, dtype=np.bool_), a, h, False, False))


def unprevented_twist(w: FloatArray, engine: str = "auto", rtol: float = 1e-9) -> FloatArray | None:
    """A unit twist z != 0 with ``W^T z >= 0`` (Theorem 1), or None if only z = 0 exists
    (:func:`quasigrasp.core.closure.unprevented_twist`).

    For full-rank W this is the LP  max 1^T s  s.t.  W^T z = s,  0 <= s <= 1;  for
    rank-deficient W any vector of the left null space serves. The twist is in the
    coordinates of ``w``.

    >>> unprevented_twist(np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]))
    array([0., 0., 1.])
    """
    tols = (DEFAULT_TOLERANCES if rtol == DEFAULT_TOLERANCES.rank else Tolerances(rank=rtol)).as_array()
    return _unprevented_twist(np.ascontiguousarray(w, dtype=np.float64), tols, resolve_engine(engine))


def _unprevented_twist(w: FloatArray, tols: FloatArray, engine: str) -> FloatArray | None:
    out = np.zeros(w.shape[0])
    st, found = run_core(core.unprevented_twist, engine, w, tols, out)
    if st != 0:
        raise RuntimeError(f"certificate LP: status {st}")
    return out + 0.0 if found else None


def form_closure(
    grasp: Grasp,
    normalization: tuple[ArrayLike, ArrayLike] | Normalization | None = None,
    engine: str = "auto",
    *,
    exact: bool = False,
) -> FormClosureResult:
    """The form-closure test and measure d of eq (25)–(28).

    ``normalization`` is the paper's (28) as ``(A, h)`` with ``A c >= h``; by default the
    box ``-1 <= c <= 1`` ("a cube with edges of length 2"), which reproduces Table I. A thin
    layer over :func:`quasigrasp.core.closure.form_closure_box` (the batch kernels run the same).

    ``exact=True`` decides it in exact rational arithmetic on the grasp's numbers as given
    (:mod:`quasigrasp.exact`): ``exact_measure`` is d as a Fraction and ``exact_certificate``
    a certificate that :func:`quasigrasp.check_certificate` verifies.

    >>> import math
    >>> a = 1.2
    >>> W = [[0, 0, 1, -math.cos(a)], [1, 1, 0, -math.sin(a)], [-1, 0, 1.75, 0]]
    >>> r = form_closure(Grasp.from_matrices(W, [0, 0, 0]))
    >>> r.form_closure, round(r.measure, 3)
    (True, 0.298)
    """
    grasp = as_grasp(grasp)
    engine = engine_for(engine, grasp.n_c)
    normalization = Normalization.coerce(normalization, grasp.n_c)
    floating = _float_form_closure(grasp, normalization, engine)
    return _exact_form_closure(grasp, normalization, engine, floating) if exact else floating


def _float_form_closure(grasp: Grasp, normalization: Normalization | None, engine: str) -> FormClosureResult:
    tol = grasp.tolerances
    ng = grasp.normalized()
    w = ng.wrench_matrix
    n_q, n_c = w.shape
    tols = tol.as_array()
    c_null = np.zeros(n_c)
    if normalization is None:
        st, closed, d, rank = run_core(core.form_closure_single, engine, w, tols, True, c_null)
    else:
        st, closed, d, rank = run_core(core.form_closure_rows, engine, w, normalization.A, normalization.h, tols,
                                       c_null)
        if st == 2:
            raise GraspInputError("normalization", "(A, h) does not bound the LP (28)")
    if st != 0:
        raise RuntimeError(f"form-closure LP: status {st}")
    rank = int(rank)
    full_rank = rank == n_q
    c_null = np.where(np.abs(c_null) < tol.roundoff, 0.0, c_null) + 0.0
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
        z = _unprevented_twist(w, tols, engine)
        if z is None:  # d within tolerance of 0 on both sides: the grasp is on the boundary
            certificate = None
            reason += " (on the boundary: no unprevented twist above tolerance either)"
            borderline = True
        else:
            phys = ng.twist_direction_to_physical(z)
            certificate = phys / np.linalg.norm(phys)
            # W^T z >= 0 (= 0 when rank-deficient) holds up to roundoff on a sound certificate;
            # an entry above roundoff but within tolerance of 0 (of either sign) is a knife edge
            # (a rank deficiency forced by n_c < n_q is no edge)
            entries = np.abs(w.T @ z)
            edge = (entries > tol.twist_roundoff) & (entries <= BORDERLINE_FACTOR * tol.rank)
            borderline = bool(edge.any()) and (full_rank or n_c >= n_q)
        if full_rank and tol.twist_roundoff < d <= BORDERLINE_FACTOR * tol.positive:
            borderline = True  # a positive measure below the tolerance
    if closed:
        borderline = near(d, tol.positive)
    return FormClosureResult(
        status=ClosureStatus.CLOSED if closed else ClosureStatus.OPEN,
        form_closure=bool(closed),
        measure=float(d) if closed else 0.0,
        lp_measure=float(d),
        null_intensities=c_null,
        rank=rank,
        full_rank=bool(full_rank),
        certificate=certificate,
        message=with_hint(reason, borderline),
        borderline=borderline,
    )


def _exact_form_closure(grasp: Grasp, normalization: Normalization | None, engine: str,
                        floating: FormClosureResult) -> FormClosureResult:
    """:func:`form_closure` with ``exact=True`` (:func:`quasigrasp.exact.closure.exact_form_closure`)."""
    from ..exact.closure import exact_form_closure
    from ..exact.data import exact_problem

    problem = exact_problem(grasp)
    n_q = problem.n_q
    norm = None if normalization is None else ([[Fraction(v) for v in row] for row in normalization.A.tolist()],
                                               [Fraction(v) for v in normalization.h.tolist()])
    try:
        ex = exact_form_closure(problem, norm, engine)
    except ValueError:
        raise GraspInputError("normalization", "(A, h) does not bound the LP (28)") from None
    if ex.closed:
        reason = "the contacts admit strictly positive null-space intensities and W_n has full rank (exact)"
    elif ex.rank < n_q:
        reason = f"W_n has rank {ex.rank} < n_q = {n_q} (exact): the contacts cannot resist every wrench"
    else:
        reason = "no strictly positive intensities in the null space of W_n (d = 0 exactly)"
    if floating.form_closure != ex.closed:
        reason += f"; the floating-point test, deciding by tolerances, says {floating.status.value}"
    twist = None
    if ex.twist is not None:
        z = np.array([float(v) for v in ex.twist])
        twist = z / np.linalg.norm(z)
    measure = ex.lp_measure if ex.closed else Fraction(0)
    return FormClosureResult(
        status=ClosureStatus.CLOSED if ex.closed else ClosureStatus.OPEN,
        form_closure=ex.closed,
        measure=float(measure),
        lp_measure=float(ex.lp_measure),
        null_intensities=np.array([float(v) for v in ex.intensities]) + 0.0,
        rank=ex.rank,
        full_rank=ex.rank == n_q,
        certificate=twist,
        message=reason,
        exact=True,
        exact_measure=measure,
        exact_certificate=ex.certificate,
    )
