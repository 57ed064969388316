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

from ..lp._simplex import (
    INFEASIBLE,
    ITERATION_LIMIT,
    OPTIMAL,
    SINGULAR,
    UNBOUNDED,
    _core,
    forget_warm_start,
    simplex_floats,
    simplex_workspace,
    start_from_last_basis,
    start_from_last_basis_same_matrix,
)
from ..tolerances import DEFAULT_TOLERANCES
from .jit import interpreted, jit

__all__ = [
    "INFEASIBLE",
    "ITERATION_LIMIT",
    "N_SPARE",
    "OPTIMAL",
    "SINGULAR",
    "UNBOUNDED",
    "WS_C",
    "WS_CL",
    "WS_CU",
    "WS_RL",
    "WS_RU",
    "WS_X",
    "WS_Y",
    "WS_Z",
    "interpreted",
    "lp_buffers",
    "lp_solve",
    "lp_solve_highs",
    "lp_solve_new",
    "spare",
    "warm_start",
    "warm_start_same_matrix",
    "workspace",
]

#: consecutive degenerate pivots before Bland's rule takes over (see :mod:`quasigrasp.lp._simplex`)
BLAND_AFTER = DEFAULT_TOLERANCES.bland_after
#: the simplex's iteration limit is ``ITER_BASE + ITER_PER_VARIABLE * (m + n)``
ITER_BASE = DEFAULT_TOLERANCES.iteration_base
ITER_PER_VARIABLE = DEFAULT_TOLERANCES.iterations_per_variable


#: the spare buffers of a :func:`workspace` (:func:`spare`): room for one LP's data and solution
#: (c, rl, ru, cl, cu, x, y, z), which a caller may fill instead of allocating them
WS_C, WS_RL, WS_RU, WS_CL, WS_CU, WS_X, WS_Y, WS_Z = range(8)
N_SPARE = 8


@jit
def workspace(m_max: int, n_max: int) -> tuple[Any, ...]:
    """Workspace of :func:`lp_solve` for LPs of up to ``m_max`` rows and ``n_max`` columns: the
    simplex's two arrays (:func:`quasigrasp.lp._simplex.simplex_workspace`), the float one
    followed by ``N_SPARE`` spare buffers of ``m_max + n_max`` entries (:func:`spare`)."""
    return simplex_workspace(m_max, n_max, N_SPARE * (m_max + n_max))


@jit
def spare(ws: tuple[Any, ...], k: int) -> np.ndarray:
    """Spare buffer ``k`` (``WS_C`` .. ``WS_Z``) of a :func:`workspace`, ``m_max + n_max`` long
    (longer than the LP: the simplex reads only its first n or m entries)."""
    iw, fw = ws
    nt = iw[0] + iw[1]
    o = simplex_floats(iw[0], iw[1]) + k * nt
    return fw[o: o + nt]


@jit(inline=True)
def lp_buffers(ws: tuple[Any, ...], m: int, n: int) -> tuple[np.ndarray, ...]:
    """``(c, rl, ru, cl, cu, x, y, z)`` for an LP of ``m`` rows and ``n`` columns: the spare buffers
    of ``ws`` (:func:`spare`) when the LP fits it, else new arrays. For a core function that
    solves its LPs in the caller's workspace without allocating; it must not call another user of
    the spares while it still needs them."""
    iw = ws[0]
    if m <= iw[0] and n <= iw[1]:
        return (spare(ws, WS_C), spare(ws, WS_RL), spare(ws, WS_RU), spare(ws, WS_CL), spare(ws, WS_CU),
                spare(ws, WS_X), spare(ws, WS_Y), spare(ws, WS_Z))
    t = m + n
    return (np.empty(t), np.empty(t), np.empty(t), np.empty(t), np.empty(t), np.empty(t), np.empty(t),
            np.empty(t))


def lp_solve_highs(c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray, cu: np.ndarray,
                   x: np.ndarray, y: np.ndarray, z: np.ndarray, ws: object = None) -> int:
    """:func:`lp_solve` by HiGHS: what the interpreted core calls. When HiGHS gives up (model
    status "unknown" on a nearly degenerate LP: ``SINGULAR``) the dense simplex itself, run as
    plain Python, settles the LP."""
    from ..lp.highs import solve_highs_arrays

    m, n = A.shape
    if isinstance(ws, tuple):
        interpreted(forget_warm_start)(ws[0])  # HiGHS starts afresh: the request is spent
    st, xx, yy, zz, _, _ = solve_highs_arrays(c[:n], A, rl[:m], ru[:m], cl[:n], cu[:n])
    if st == SINGULAR:
        space = ws if isinstance(ws, tuple) else interpreted(workspace)(m, n)
        return int(interpreted(lp_solve)(c, A, rl, ru, cl, cu, x, y, z, space))
    x[:n] = xx
    y[:m] = yy
    z[:n] = zz
    return int(st)


@jit(library=lp_solve_highs, lp_call=True)
def lp_solve(c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray, cu: np.ndarray,
             x: np.ndarray, y: np.ndarray, z: np.ndarray, ws: tuple[Any, ...]) -> int:
    """Solve one LP into ``x``, ``y``, ``z``; its status code (see the module docstring). The
    vectors may be longer than the LP (``A``'s shape is the LP's)."""
    m, n = A.shape
    iw, fw = ws
    if m > iw[0] or n > iw[1]:
        forget_warm_start(iw)
        iw, fw = workspace(m, n)
    st, _ = _core(c, A, rl, ru, cl, cu, x, y, z, iw, fw, ITER_BASE + ITER_PER_VARIABLE * (m + n), BLAND_AFTER)
    return st


@jit(inline=True)
def warm_start(ws: tuple[Any, ...]) -> None:
    """The next :func:`lp_solve` in ``ws`` starts from the final basis of the last one, when it
    has the same shape (a family of LPs that differ in costs or bounds); HiGHS, which solves each
    LP afresh, ignores it. The answer's rules do not change, only where the simplex starts."""
    start_from_last_basis(ws[0])


@jit(inline=True)
def warm_start_same_matrix(ws: tuple[Any, ...]) -> None:
    """:func:`warm_start` for an LP on the very matrix (the same array, unchanged) of the last
    :func:`lp_solve` in ``ws``: the simplex keeps that basis's inverse instead of recomputing it
    (:func:`quasigrasp.lp._simplex.start_from_last_basis_same_matrix`). The families of the
    closure and motion cores (the support's rounds, LP (37) after the box LP, the force ranges)
    change only costs and bounds."""
    start_from_last_basis_same_matrix(ws[0])


@jit
def lp_solve_new(c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray, cu: np.ndarray
                 ) -> tuple[int, np.ndarray]:
    """:func:`lp_solve` with its own workspace and outputs; ``(status, x)`` (duals dropped)."""
    m, n = A.shape
    x = np.empty(n)
    st = lp_solve(c, A, rl, ru, cl, cu, x, np.empty(m), np.empty(n), workspace(m, n))
    return st, x
