"""HiGHS (``highspy``) engine: the reference solver, and the fallback of the fast engine.

Presolve is off: these LPs are tiny, and without presolve HiGHS's simplex tells an
infeasible LP from an unbounded one. Every status is checked before a solution is read;
an "infeasible or unbounded" answer is settled with a zero-cost feasibility solve.
"""

from __future__ import annotations

import os
import sys

import highspy
import numpy as np

from .problem import LinearProgram, LPSolution, LPStatus

__all__ = ["solve_highs"]

_INF = highspy.kHighsInf


def _to_highs(problem: LinearProgram, cost: np.ndarray) -> highspy.HighsLp:
    lp = highspy.HighsLp()
    m, n = problem.A.shape
    lp.num_col_ = n
    lp.num_row_ = m
    lp.col_cost_ = cost
    lp.col_lower_ = np.where(np.isfinite(problem.col_lower), problem.col_lower, -_INF)
    lp.col_upper_ = np.where(np.isfinite(problem.col_upper), problem.col_upper, _INF)
    lp.row_lower_ = np.where(np.isfinite(problem.row_lower), problem.row_lower, -_INF)
    lp.row_upper_ = np.where(np.isfinite(problem.row_upper), problem.row_upper, _INF)
    a = problem.A
    mask = a != 0.0
    counts = mask.sum(axis=0)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
    _, cols = np.nonzero(mask.T)  # column-major order
    lp.a_matrix_.index_ = cols.astype(np.int32)
    lp.a_matrix_.value_ = a.T[mask.T]
    return lp


_banner_silenced = False


def _new_highs() -> highspy.Highs:
    """A silent Highs object. The first one of a process prints a banner on file descriptor 1
    before any option can be set, which would corrupt ``analyze --json``: swallow it."""
    global _banner_silenced
    if _banner_silenced:
        return highspy.Highs()
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no stdout at all
        _banner_silenced = True
        return highspy.Highs()
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        h = highspy.Highs()
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)
    _banner_silenced = True
    return h


#: tried in turn while HiGHS answers "Unknown" (seen with the dual simplex on some
#: unbounded LPs; the primal simplex, or presolve, then settles them)
_STRATEGIES: tuple[dict[str, object], ...] = (
    {"presolve": "off", "solver": "simplex"},
    {"presolve": "off", "solver": "simplex", "simplex_strategy": 4},
    {"presolve": "on", "solver": "simplex"},
)


def _run(problem: LinearProgram, cost: np.ndarray) -> tuple[highspy.Highs, highspy.HighsModelStatus]:
    model = _to_highs(problem, cost)
    for options in _STRATEGIES:
        h = _new_highs()
        h.setOptionValue("output_flag", False)
        for key, value in options.items():
            h.setOptionValue(key, value)
        h.passModel(model)
        h.run()
        status = h.getModelStatus()
        if status not in (highspy.HighsModelStatus.kUnknown, highspy.HighsModelStatus.kNotset):
            break
    return h, status


def solve_highs(problem: LinearProgram) -> LPSolution:
    """Solve ``problem`` with HiGHS's simplex; duals in the convention of :mod:`.problem`.

    >>> p = LinearProgram(c=[-1.0, -1.0], A=[[1.0, 2.0]], row_upper=[4.0],
    ...                   col_lower=[0.0, 0.0], col_upper=[3.0, np.inf])
    >>> s = solve_highs(p)
    >>> s.status.value, round(s.objective, 9)
    ('optimal', -3.5)
    """
    m, n = problem.A.shape
    empty = LPSolution(LPStatus.ERROR, np.full(n, np.nan), np.full(m, np.nan),
                       np.full(n, np.nan), np.nan, engine="highs")
    if np.any(problem.row_lower > problem.row_upper) or np.any(problem.col_lower > problem.col_upper):
        return LPSolution(LPStatus.INFEASIBLE, empty.x, empty.row_dual, empty.col_dual, np.nan,
                          engine="highs", message="contradictory bounds")
    h, status = _run(problem, problem.c)
    ms = highspy.HighsModelStatus
    iters = int(h.getInfo().simplex_iteration_count)
    if status == ms.kOptimal:
        sol = h.getSolution()
        x = np.asarray(sol.col_value, dtype=np.float64)
        y = np.asarray(sol.row_dual, dtype=np.float64)
        z = np.asarray(sol.col_dual, dtype=np.float64)
        return LPSolution(LPStatus.OPTIMAL, x, y, z, float(problem.c @ x), engine="highs",
                          iterations=iters)
    if status == ms.kInfeasible:
        return LPSolution(LPStatus.INFEASIBLE, empty.x, empty.row_dual, empty.col_dual, np.nan,
                          engine="highs", iterations=iters)
    if status == ms.kUnbounded:
        return LPSolution(LPStatus.UNBOUNDED, empty.x, empty.row_dual, empty.col_dual, -np.inf,
                          engine="highs", iterations=iters)
    if status == ms.kUnboundedOrInfeasible:
        _, feas = _run(problem, np.zeros(n))
        if feas == ms.kOptimal:
            return LPSolution(LPStatus.UNBOUNDED, empty.x, empty.row_dual, empty.col_dual, -np.inf,
                              engine="highs", iterations=iters)
        if feas == ms.kInfeasible:
            return LPSolution(LPStatus.INFEASIBLE, empty.x, empty.row_dual, empty.col_dual, np.nan,
                              engine="highs", iterations=iters)
    return LPSolution(LPStatus.ERROR, empty.x, empty.row_dual, empty.col_dual, np.nan,
                      engine="highs", message=f"HiGHS model status {h.modelStatusToString(status)}",
                      iterations=iters)
