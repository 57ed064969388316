"""The core's one LP call: ``min c^T x  s.t.  rl <= A x <= ru,  cl <= x <= cu``.

:func:`lp_solve` fills ``x``, the row duals ``y`` and the column duals ``z`` (``c = A^T y + z``,
the convention of :mod:`quasigrasp.lp.problem`) and returns a status code. Compiled, it is the
dense bounded-variable simplex of :mod:`quasigrasp.lp._simplex` in a preallocated workspace
(:func:`workspace`); interpreted (:func:`quasigrasp.core.jit.interpreted`), every call to it
is bound to HiGHS (:func:`lp_solve_highs`), which ignores the workspace.

Status codes: ``OPTIMAL`` 0, ``INFEASIBLE`` 1, ``UNBOUNDED`` 2, ``ITERATION_LIMIT`` 3,
``SINGULAR`` 4 (numerical trouble: the caller falls back to HiGHS).

>>> import numpy as np
>>> x, y, z = np.empty(2), np.empty(1), np.empty(2)
>>> c = np.array([-1.0, -1.0]); A = np.array([[1.0, 2.0]])
>>> st = interpreted(lp_solve)(c, A, np.array([-np.inf]), np.array([4.0]), np.zeros(2),
...                            np.array([3.0, np.inf]), x, y, z, interpreted(workspace)(1, 2))
>>> st, x.round(9).tolist()
(0, [3.0, 0.5])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..lp._simplex import INFEASIBLE, ITERATION_LIMIT, OPTIMAL, SINGULAR, UNBOUNDED, _core
from ..tolerances import DEFAULT_TOLERANCES
from .jit import interpreted, jit

__all__ = [
    "INFEASIBLE",
    "ITERATION_LIMIT",
    "OPTIMAL",
    "SINGULAR",
    "UNBOUNDED",
    "interpreted",
    "lp_solve",
    "lp_solve_highs",
    "lp_solve_new",
    "workspace",
]

#: consecutive degenerate pivots before Bland's rule takes over (see :mod:`quasigrasp.lp._simplex`)
BLAND_AFTER = DEFAULT_TOLERANCES.bland_after
#: the simplex's iteration limit is ``ITER_BASE + ITER_PER_VARIABLE * (m + n)``
ITER_BASE = DEFAULT_TOLERANCES.iteration_base
ITER_PER_VARIABLE = DEFAULT_TOLERANCES.iterations_per_variable


@jit
def workspace(m_max: int, n_max: int) -> tuple[Any, ...]:
    """Workspace of :func:`lp_solve` for LPs of up to ``m_max`` rows and ``n_max`` columns."""
    nt = m_max + n_max
    return (np.empty(m_max, dtype=np.int64), np.empty(nt, dtype=np.int64), np.empty(nt), np.empty(nt),
            np.empty(nt), np.empty(nt), np.empty((m_max, m_max)), np.empty((m_max, 2 * m_max)),
            np.empty(m_max), np.empty(m_max), np.empty(m_max), np.empty(m_max), np.empty((n_max, m_max)))


@jit
def lp_solve(c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray, cu: np.ndarray,
             x: np.ndarray, y: np.ndarray, z: np.ndarray, ws: tuple[Any, ...]) -> int:
    """Solve one LP into ``x``, ``y``, ``z``; its status code (see the module docstring)."""
    head, state, lo, up, val, cost, binv, work, cb, yy, alpha, rhs, at = ws
    m, n = A.shape
    if m > head.shape[0] or n + m > state.shape[0] or n > at.shape[0]:
        ws2 = workspace(m, n)
        head, state, lo, up, val, cost, binv, work, cb, yy, alpha, rhs, at = ws2
    nt = m + n
    st, _ = _core(c, A, rl, ru, cl, cu, x, y, z, head[:m], state[:nt], lo[:nt], up[:nt], val[:nt],
                  cost[:nt], binv[:m, :m], work[:m, : 2 * m], cb[:m], yy[:m], alpha[:m], rhs[:m],
                  at[:n, :m], ITER_BASE + ITER_PER_VARIABLE * (m + n), BLAND_AFTER)
    return st


@jit
def lp_solve_new(c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray, cu: np.ndarray
                 ) -> tuple[int, np.ndarray]:
    """:func:`lp_solve` with its own workspace and outputs; ``(status, x)`` (duals dropped)."""
    m, n = A.shape
    x = np.empty(n)
    st = lp_solve(c, A, rl, ru, cl, cu, x, np.empty(m), np.empty(n), workspace(m, n))
    return st, x


def lp_solve_highs(c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray, cu: np.ndarray,
                   x: np.ndarray, y: np.ndarray, z: np.ndarray, ws: object = None) -> int:
    """:func:`lp_solve` by HiGHS (the workspace is ignored): what the interpreted core calls."""
    from ..lp.highs import solve_highs_arrays

    st, xx, yy, zz, _, _ = solve_highs_arrays(c, A, rl, ru, cl, cu)
    x[:] = xx
    y[:] = yy
    z[:] = zz
    return int(st)
