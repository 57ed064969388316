"""The "fast" LP engine: a numba-compiled dense simplex for quasigrasp's tiny LPs.

The LPs of the analyses have a handful of rows (3 or 6 equilibrium rows, a row per
contact) and a few dozen columns, where HiGHS's per-call set-up (~100 µs) dominates. This
engine runs a dense bounded-variable two-phase primal simplex (:mod:`._simplex`) compiled
by numba and answers in a few microseconds, with duals in the convention of
:mod:`.problem` (``c = A^T y + z``).

* :func:`solve_fast` - one :class:`~.problem.LinearProgram` (engine name ``"fast"``);
  numerical trouble (iteration limit, singular basis) falls back to HiGHS.
* :func:`solve_fast_batch` - many LPs of one shape in a single compiled loop.
* :func:`warm_up` - compile (or load from numba's cache) the kernels ahead of time.

Importing this module compiles nothing. Without numba it still imports, and every solve
is delegated to HiGHS.

Status codes of the batch API (:data:`STATUS_CODES`): ``0`` optimal, ``1`` infeasible,
``2`` unbounded, ``3`` iteration limit, ``4`` singular basis / numerical trouble,
``5`` solved by the HiGHS fallback and not optimal/infeasible/unbounded (error).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _simplex
from ._simplex import (
    HAVE_NUMBA,
    INFEASIBLE,
    ITERATION_LIMIT,
    OPTIMAL,
    SINGULAR,
    UNBOUNDED,
)
from .highs import solve_highs
from .problem import LinearProgram, LPSolution, LPStatus

__all__ = [
    "ERROR",
    "HAVE_NUMBA",
    "INFEASIBLE",
    "ITERATION_LIMIT",
    "OPTIMAL",
    "SINGULAR",
    "STATUS_CODES",
    "UNBOUNDED",
    "BatchResult",
    "solve_fast",
    "solve_fast_basis",
    "solve_fast_batch",
    "warm_up",
]

ERROR = 5
STATUS_CODES: dict[int, str] = {**_simplex.STATUS_NAMES, ERROR: "error (after HiGHS fallback)"}
_TO_STATUS = {OPTIMAL: LPStatus.OPTIMAL, INFEASIBLE: LPStatus.INFEASIBLE,
              UNBOUNDED: LPStatus.UNBOUNDED}
_FROM_STATUS = {LPStatus.OPTIMAL: OPTIMAL, LPStatus.INFEASIBLE: INFEASIBLE,
                LPStatus.UNBOUNDED: UNBOUNDED, LPStatus.ERROR: ERROR}

DEFAULT_BLAND_AFTER = 20  # consecutive degenerate pivots before Bland's rule takes over

FloatArray = NDArray[np.float64]


def _max_iter(m: int, n: int) -> int:
    """Iteration limit of the kernel for an ``m x n`` LP."""
    return 200 + 50 * (m + n)


def _c64(a: ArrayLike) -> FloatArray:
    """C-contiguous, writeable float64 (read-only arrays would compile a second kernel)."""
    arr = np.ascontiguousarray(a, dtype=np.float64)
    return arr if arr.flags.writeable else arr.copy()


def _run_one(problem: LinearProgram, bland_after: int) -> tuple[int, int, FloatArray,
                                                                 FloatArray, FloatArray,
                                                                 NDArray[np.int64]]:
    m, n = problem.A.shape
    return _simplex.solve_one(  # type: ignore[no-any-return]
        _c64(problem.c), _c64(problem.A), _c64(problem.row_lower), _c64(problem.row_upper),
        _c64(problem.col_lower), _c64(problem.col_upper), _max_iter(m, n), bland_after)


def _fallback(problem: LinearProgram, why: str, iterations: int = 0) -> LPSolution:
    s = solve_highs(problem)
    return LPSolution(s.status, s.x, s.row_dual, s.col_dual, s.objective, engine="fast",
                      message=f"{why}; solved by HiGHS fallback" + (
                          f" ({s.message})" if s.message else ""),
                      iterations=iterations + s.iterations)


def solve_fast(problem: LinearProgram, *, bland_after: int = DEFAULT_BLAND_AFTER) -> LPSolution:
    """Solve ``problem`` with the compiled dense simplex; duals as in :mod:`.problem`.

    Returns the optimal ``x``, row duals ``y`` and column duals ``z`` (``c = A^T y + z``),
    or an INFEASIBLE / UNBOUNDED answer. If the kernel hits its iteration limit or a
    singular basis, or numba is not installed, the LP is solved by :func:`solve_highs`
    and ``message`` says so. ``bland_after`` is the number of consecutive degenerate
    pivots after which Bland's anti-cycling rule is used (0: always).

    >>> p = LinearProgram(c=[-1.0, -1.0], A=[[1.0, 2.0]], row_upper=[4.0],
    ...                   col_lower=[0.0, 0.0], col_upper=[3.0, np.inf])
    >>> s = solve_fast(p)
    >>> s.status.value, round(s.objective, 9), s.x.round(9).tolist(), s.row_dual.tolist()
    ('optimal', -3.5, [3.0, 0.5], [-0.5])
    >>> s.kkt_residuals(p).worst() < 1e-12
    True
    """
    if not HAVE_NUMBA:
        return _fallback(problem, "numba is not installed")
    status, it, x, y, z, _ = _run_one(problem, bland_after)
    if status == OPTIMAL:
        return LPSolution(LPStatus.OPTIMAL, x, y, z, float(problem.c @ x), engine="fast",
                          iterations=it)
    if status == INFEASIBLE:
        return LPSolution(LPStatus.INFEASIBLE, x, y, z, np.nan, engine="fast", iterations=it)
    if status == UNBOUNDED:
        return LPSolution(LPStatus.UNBOUNDED, x, y, z, -np.inf, engine="fast", iterations=it)
    return _fallback(problem, f"fast simplex: {STATUS_CODES[status]}", it)


def solve_fast_basis(problem: LinearProgram, *, bland_after: int = DEFAULT_BLAND_AFTER
                     ) -> tuple[LPSolution, NDArray[np.int64] | None]:
    """:func:`solve_fast` plus the final basis of the kernel.

    The basis lists, for each row, the index of its basic variable: ``j < n`` is the
    structural ``x_j``, ``n + i`` the logical (row activity) of row ``i``. It is ``None``
    when the kernel did not end OPTIMAL by itself (fallback, infeasible, unbounded).
    """
    if not HAVE_NUMBA:
        return _fallback(problem, "numba is not installed"), None
    status, it, x, y, z, head = _run_one(problem, bland_after)
    if status == OPTIMAL:
        sol = LPSolution(LPStatus.OPTIMAL, x, y, z, float(problem.c @ x), engine="fast",
                         iterations=it)
        return sol, head
    return solve_fast(problem, bland_after=bland_after), None


class BatchResult(NamedTuple):
    """Answers of :func:`solve_fast_batch`, one entry per LP along the leading axis.

    ``status`` holds the codes of :data:`STATUS_CODES`; ``x`` (B, n), ``row_dual`` (B, m),
    ``col_dual`` (B, n) are NaN unless the status is OPTIMAL; ``objective`` is ``c^T x``,
    ``-inf`` when UNBOUNDED and NaN otherwise.
    """

    status: NDArray[np.int64]
    x: FloatArray
    row_dual: FloatArray
    col_dual: FloatArray
    objective: FloatArray
    iterations: NDArray[np.int64]


def _bounds(value: ArrayLike | None, shape: tuple[int, int], fill: float) -> FloatArray:
    if value is None:
        return np.full(shape, fill)
    return _c64(np.broadcast_to(np.asarray(value, dtype=np.float64), shape))


def solve_fast_batch(
    c: ArrayLike,
    A: ArrayLike,
    row_lower: ArrayLike | None = None,
    row_upper: ArrayLike | None = None,
    col_lower: ArrayLike | None = None,
    col_upper: ArrayLike | None = None,
    *,
    fallback: bool = True,
    bland_after: int = DEFAULT_BLAND_AFTER,
) -> BatchResult:
    """Solve B LPs ``min c_b^T x  s.t.  row_lower_b <= A_b x <= row_upper_b, col bounds``.

    ``c`` is (B, n) and ``A`` is (B, m, n); either may also be given without the batch axis
    (shared by all LPs) as long as the other one fixes B. Bounds broadcast to (B, m) and
    (B, n); missing ones are infinite (free columns, free rows). The whole loop runs
    compiled. With ``fallback`` the LPs with status 3 or 4 are re-solved with HiGHS (in
    Python) and get HiGHS's status (0, 1, 2, or 5 for an error).

    >>> r = solve_fast_batch([[1.0], [2.0]], [[1.0]], row_lower=[[1.0], [3.0]])
    >>> r.status.tolist(), r.objective.tolist(), r.row_dual[:, 0].tolist()
    ([0, 0], [1.0, 6.0], [1.0, 2.0])
    """
    c_arr = np.asarray(c, dtype=np.float64)
    a_arr = np.asarray(A, dtype=np.float64)
    if a_arr.ndim == 2:
        if c_arr.ndim != 2:
            raise ValueError("solve_fast_batch: c must be (B, n) when A is (m, n)")
        a_arr = np.broadcast_to(a_arr, (c_arr.shape[0], *a_arr.shape))
    if a_arr.ndim != 3:
        raise ValueError(f"solve_fast_batch: A must be (B, m, n) or (m, n), got {a_arr.shape}")
    nb, m, n = a_arr.shape
    if c_arr.ndim == 1:
        c_arr = np.broadcast_to(c_arr, (nb, n))
    if c_arr.shape != (nb, n):
        raise ValueError(f"solve_fast_batch: c must be ({nb}, {n}), got {c_arr.shape}")
    c_arr = _c64(c_arr)
    a_arr = _c64(a_arr)
    rl = _bounds(row_lower, (nb, m), -np.inf)
    ru = _bounds(row_upper, (nb, m), np.inf)
    cl = _bounds(col_lower, (nb, n), -np.inf)
    cu = _bounds(col_upper, (nb, n), np.inf)
    status = np.empty(nb, dtype=np.int64)
    iters = np.zeros(nb, dtype=np.int64)
    x = np.empty((nb, n))
    y = np.empty((nb, m))
    z = np.empty((nb, n))
    obj = np.empty(nb)
    if HAVE_NUMBA:
        _simplex.solve_batch(c_arr, a_arr, rl, ru, cl, cu, status, iters, x, y, z, obj,
                             _max_iter(m, n), bland_after)
        trouble = np.flatnonzero(status >= ITERATION_LIMIT)
    else:
        status[:] = SINGULAR
        trouble = np.arange(nb)
    if fallback:
        for b in trouble:
            s = solve_highs(LinearProgram(c_arr[b], a_arr[b], rl[b], ru[b], cl[b], cu[b]))
            status[b] = _FROM_STATUS[s.status]
            iters[b] += s.iterations
            x[b], y[b], z[b], obj[b] = s.x, s.row_dual, s.col_dual, s.objective
    return BatchResult(status, x, y, z, obj, iters)


def warm_up() -> None:
    """Compile (or load from numba's on-disk cache) the kernels on a tiny LP."""
    if not HAVE_NUMBA:
        return
    p = LinearProgram(c=[1.0, 1.0], A=[[1.0, 1.0]], row_lower=[1.0],
                      col_lower=[0.0, 0.0], col_upper=[np.inf, 2.0])
    _run_one(p, DEFAULT_BLAND_AFTER)
    solve_fast_batch(p.c[None], p.A[None], p.row_lower, p.row_upper, p.col_lower,
                     p.col_upper, fallback=False)
