"""HiGHS (``highspy``) engine: the reference solver, and the fallback of the fast engine.

Presolve is off: these LPs are tiny, and without presolve HiGHS's simplex tells an
infeasible LP from an unbounded one. Every status is checked before a solution is read;
an "infeasible or unbounded" answer is settled with a zero-cost feasibility solve.

One ``highspy.Highs`` object per thread is created (silently) on first use, its options are
set once, and every LP is handed to it as plain arrays. ``passModel`` clears the previous
model, basis, solution and solver state, so an answer never depends on the LP solved before.
Failed runs ("Unknown") are retried cold under other options, which are then set back.

That object runs with ``threads=1``: these LPs gain nothing from HiGHS's task scheduler, and
an explicit count spares HiGHS one of its two reads of the CPU topology (files under
``/sys``) in every ``run``. HiGHS's scheduler belongs to the OS thread: one this object
starts has a single worker, which another HiGHS user of the same thread with the default
``threads=0`` then shares; if another user started one of another size first, this object
falls back to ``threads=0`` (a run with a clashing count fails, and is redone).

Three entry points, from the most general to the fastest:

* :func:`solve_highs` takes a :class:`.LinearProgram` and gives an :class:`.LPSolution`;
* :func:`solve_highs_arrays` takes and gives plain arrays, with the status codes of
  :mod:`._simplex` (0 optimal, 1 infeasible, 2 unbounded, 4 numerical trouble);
* :func:`solve_highs_costs` solves a family of LPs that differ only in their costs, each one
  warm-started from the basis of the one before.
"""

from __future__ import annotations

import os
import sys
import threading

import highspy
import numpy as np
from numpy.typing import ArrayLike

from .problem import FloatArray, LinearProgram, LPSolution, LPStatus

__all__ = [
    "ERROR",
    "INFEASIBLE",
    "OPTIMAL",
    "UNBOUNDED",
    "ArraysResult",
    "solve_highs",
    "solve_highs_arrays",
    "solve_highs_costs",
]

#: status codes of :func:`solve_highs_arrays`: those of :mod:`._simplex` (not imported here,
#: as that module may pull in numba); ERROR is its SINGULAR, "numerical trouble"
OPTIMAL = 0
INFEASIBLE = 1
UNBOUNDED = 2
ERROR = 4

#: ``(status, x, row_dual, col_dual, objective, iterations)``
ArraysResult = tuple[int, FloatArray, FloatArray, FloatArray, float, int]

_MS = highspy.HighsModelStatus
_HS = highspy.HighsStatus
_RETRY = (_MS.kUnknown, _MS.kNotset)
#: a warm run of a cost family ending so is redone cold, with the retries and the settling
_COLD = (_MS.kUnknown, _MS.kNotset, _MS.kUnboundedOrInfeasible)
_COLWISE = int(highspy.MatrixFormat.kColwise)
_MINIMIZE = int(highspy.ObjSense.kMinimize)

#: set once on every thread's Highs object
_BASE_OPTIONS: dict[str, object] = {"output_flag": False, "presolve": "off", "solver": "simplex", "threads": 1}

#: tried in turn while HiGHS answers "Unknown" (seen with the dual simplex on some
#: unbounded LPs; the primal simplex, or presolve, then settles them). The first is the
#: base configuration; the others are applied on top of it and undone afterwards.
_STRATEGIES: tuple[dict[str, object], ...] = (
    {"presolve": "off", "solver": "simplex"},
    {"presolve": "off", "solver": "simplex", "simplex_strategy": 4},
    {"presolve": "on", "solver": "simplex"},
)

_banner_silenced = False
_banner_lock = threading.Lock()


def _new_highs() -> highspy.Highs:
    """A silent Highs object. The first one of a process prints a banner on file descriptor 1
    before any option can be set, which would corrupt ``analyze --json``: swallow it."""
    global _banner_silenced
    with _banner_lock:  # fd 1 is process-wide: one redirection at a time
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


class _Engine:
    """A thread's Highs object, configured once, and the option values to restore after a retry."""

    __slots__ = ("defaults", "h")

    def __init__(self) -> None:
        h = _new_highs()
        for key, value in _BASE_OPTIONS.items():
            h.setOptionValue(key, value)
        self.h = h
        keys = {key for options in _STRATEGIES for key in options}
        self.defaults = {key: h.getOptionValue(key)[1] for key in sorted(keys)}

    def restore(self) -> None:
        for key, value in self.defaults.items():
            self.h.setOptionValue(key, value)

    def run(self) -> highspy.HighsModelStatus:
        """Run on the model passed; on "Unknown"/"Notset", cold re-runs under the other strategies."""
        h = self.h
        status = self._run_once()
        if status not in _RETRY:
            return status
        try:
            for options in _STRATEGIES[1:]:
                h.clearSolver()  # cold, as a fresh object would be, and with only these options
                self.restore()
                for key, value in options.items():
                    h.setOptionValue(key, value)
                status = self._run_once()
                if status not in _RETRY:
                    break
        finally:
            self.restore()
        return status

    def _run_once(self) -> highspy.HighsModelStatus:
        h = self.h
        if h.run() == _HS.kError and h.getModelStatus() == _MS.kNotset and h.getOptionValue("threads")[1] != 0:
            # this thread's task scheduler was started by someone else with another size
            h.setOptionValue("threads", 0)
            h.clearSolver()
            h.run()
        return h.getModelStatus()

    def iterations(self) -> int:
        status, value = self.h.getInfoValue("simplex_iteration_count")
        return int(value) if status == _HS.kOk else int(self.h.getInfo().simplex_iteration_count)


_local = threading.local()


def _engine() -> _Engine:
    try:
        return _local.engine  # type: ignore[no-any-return]
    except AttributeError:
        _local.engine = _Engine()
        return _local.engine  # type: ignore[no-any-return]


#: (start, index) of the column-wise form of a dense (m, n) matrix without zeros, by shape
_dense_patterns: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = {}


def _colwise(a: FloatArray) -> tuple[np.ndarray, np.ndarray, FloatArray]:
    """Column-wise sparse form ``(start, index, value)`` of the dense (m, n) matrix ``a``."""
    m, n = a.shape
    v = a.ravel(order="F")  # column-major (a view when a is Fortran-ordered)
    if v.all():  # no zeros (the usual case): the pattern depends on the shape only
        pattern = _dense_patterns.get((m, n))
        if pattern is None:
            if len(_dense_patterns) >= 256:
                _dense_patterns.clear()
            start = np.arange(n + 1, dtype=np.int32) * np.int32(m)
            index = np.tile(np.arange(m, dtype=np.int32), n)
            start.flags.writeable = index.flags.writeable = False
            pattern = _dense_patterns[(m, n)] = (start, index)
        return pattern[0], pattern[1], v
    k = np.flatnonzero(v)
    start = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(np.count_nonzero(a, axis=0), out=start[1:])
    return start, (k % m).astype(np.int32), v[k]


def _nan_result(status: int, m: int, n: int, objective: float, iterations: int) -> ArraysResult:
    return (status, np.full(n, np.nan), np.full(m, np.nan), np.full(n, np.nan), objective, iterations)


def _answer(e: _Engine, c: FloatArray, m: int, status: highspy.HighsModelStatus) -> tuple[ArraysResult, str]:
    """The result of the run just made on ``e`` (model status ``status``), and a message."""
    n = c.shape[0]
    iters = e.iterations()
    if status == _MS.kOptimal:
        sol = e.h.getSolution()
        x = np.array(sol.col_value, dtype=np.float64)
        y = np.array(sol.row_dual, dtype=np.float64)
        z = np.array(sol.col_dual, dtype=np.float64)
        return (OPTIMAL, x, y, z, float(c @ x), iters), ""
    if status == _MS.kInfeasible:
        return _nan_result(INFEASIBLE, m, n, np.nan, iters), ""
    if status == _MS.kUnbounded:
        return _nan_result(UNBOUNDED, m, n, -np.inf, iters), ""
    if status == _MS.kUnboundedOrInfeasible:  # settle it: is the feasible set empty?
        e.h.changeColsCost(n, np.arange(n, dtype=np.int32), np.zeros(n))
        e.h.clearSolver()
        feas = e.run()
        if feas == _MS.kOptimal:
            return _nan_result(UNBOUNDED, m, n, -np.inf, iters), ""
        if feas == _MS.kInfeasible:
            return _nan_result(INFEASIBLE, m, n, np.nan, iters), ""
    return _nan_result(ERROR, m, n, np.nan, iters), f"HiGHS model status {e.h.modelStatusToString(status)}"


def _prepare(c: ArrayLike, A: ArrayLike, row_lower: ArrayLike, row_upper: ArrayLike, col_lower: ArrayLike,
             col_upper: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The inputs as float64 arrays of consistent shapes (c may be (k, n): a family of costs)."""
    f64 = np.float64
    cv, a = np.asarray(c, dtype=f64), np.asarray(A, dtype=f64)
    rl, ru = np.asarray(row_lower, dtype=f64), np.asarray(row_upper, dtype=f64)
    cl, cu = np.asarray(col_lower, dtype=f64), np.asarray(col_upper, dtype=f64)
    n = cv.shape[-1] if cv.ndim else 1
    if a.ndim != 2 or a.shape[1] != n or rl.ndim != 1 or ru.ndim != 1 or cl.ndim != 1 or cu.ndim != 1:
        if a.ndim != 2 and a.size == 0:
            a = a.reshape(0, n)
        rl, ru, cl, cu = rl.reshape(-1), ru.reshape(-1), cl.reshape(-1), cu.reshape(-1)
    m = a.shape[0]
    if a.ndim != 2 or a.shape[1] != n or rl.shape != (m,) or ru.shape != (m,) or cl.shape != (n,) or cu.shape != (n,):
        raise ValueError(f"HiGHS LP: inconsistent shapes: c {cv.shape}, A {a.shape}, row bounds "
                         f"{rl.shape}/{ru.shape}, column bounds {cl.shape}/{cu.shape}")
    return cv, a, rl, ru, cl, cu


def _contradictory(rl: FloatArray, ru: FloatArray, cl: FloatArray, cu: FloatArray) -> bool:
    return bool((rl > ru).any() or (cl > cu).any())


def _pass(e: _Engine, c: FloatArray, a: FloatArray, rl: FloatArray, ru: FloatArray, cl: FloatArray,
          cu: FloatArray) -> bool:
    """Hand the LP to ``e``'s Highs object (which drops its previous model and solver state)."""
    m, n = a.shape
    start, index, value = _colwise(a)
    status = e.h.passModel(n, m, value.shape[0], _COLWISE, _MINIMIZE, 0.0, c, cl, cu, rl, ru,
                           start, index, value, np.zeros(n, dtype=np.int32))
    return bool(status != _HS.kError)


def _rejected(m: int, n: int, rl: FloatArray, ru: FloatArray, cl: FloatArray, cu: FloatArray
              ) -> tuple[ArraysResult, str]:
    """The answer when HiGHS refuses the model: an upper bound of -inf or a lower bound of +inf
    (which HiGHS rejects) makes an empty feasible set; anything else is an error."""
    if (ru == -np.inf).any() or (rl == np.inf).any() or (cu == -np.inf).any() or (cl == np.inf).any():
        return _nan_result(INFEASIBLE, m, n, np.nan, 0), "contradictory bounds"
    return _nan_result(ERROR, m, n, np.nan, 0), "HiGHS rejected the model"


def _solve_arrays(c: ArrayLike, A: ArrayLike, row_lower: ArrayLike, row_upper: ArrayLike,
                  col_lower: ArrayLike, col_upper: ArrayLike) -> tuple[ArraysResult, str]:
    cv, a, rl, ru, cl, cu = _prepare(c, A, row_lower, row_upper, col_lower, col_upper)
    if cv.ndim != 1:
        cv = cv.reshape(-1)
    m, n = a.shape
    if _contradictory(rl, ru, cl, cu):
        return _nan_result(INFEASIBLE, m, n, np.nan, 0), "contradictory bounds"
    e = _engine()
    if not _pass(e, cv, a, rl, ru, cl, cu):
        return _rejected(m, n, rl, ru, cl, cu)
    return _answer(e, cv, m, e.run())


def solve_highs_arrays(c: ArrayLike, A: ArrayLike, row_lower: ArrayLike, row_upper: ArrayLike,
                       col_lower: ArrayLike, col_upper: ArrayLike) -> ArraysResult:
    """Solve ``min c^T x  s.t.  row_lower <= A x <= row_upper,  col_lower <= x <= col_upper``.

    ``A`` is the dense (m, n) matrix; missing bounds are ``-np.inf``/``np.inf``. Returns
    ``(status, x, row_dual, col_dual, objective, iterations)`` with the status codes of
    :mod:`._simplex`: :data:`OPTIMAL` (0), :data:`INFEASIBLE` (1), :data:`UNBOUNDED` (2) and
    :data:`ERROR` (4, HiGHS gave no answer). Duals follow :mod:`.problem` (``c = A^T y + z``);
    ``x`` and the duals are NaN unless optimal; the objective is ``c^T x``, ``-inf`` when
    unbounded, NaN otherwise. Uses the calling thread's Highs object.

    >>> inf = np.inf
    >>> st, x, y, z, obj, it = solve_highs_arrays([-1.0, -1.0], [[1.0, 2.0]], [-inf], [4.0],
    ...                                           [0.0, 0.0], [3.0, inf])
    >>> st, round(obj, 9), x.round(9).tolist(), y.round(9).tolist(), z.round(9).tolist()
    (0, -3.5, [3.0, 0.5], [-0.5], [-0.5, 0.0])
    >>> solve_highs_arrays([-1.0], [[1.0]], [0.0], [inf], [-inf], [inf])[0]  # unbounded
    2
    """
    return _solve_arrays(c, A, row_lower, row_upper, col_lower, col_upper)[0]


def solve_highs_costs(costs: ArrayLike, A: ArrayLike, row_lower: ArrayLike, row_upper: ArrayLike,
                      col_lower: ArrayLike, col_upper: ArrayLike) -> list[ArraysResult]:
    """Solve the LPs of :func:`solve_highs_arrays` for each row of ``costs`` (k, n), one model.

    The model is passed once; for each cost vector only the costs are changed and HiGHS
    re-runs warm, from the basis of the previous solve. The optimal objectives are those of
    cold solves (the optimal vertex may differ where it is not unique). A run that ends in
    "Unknown" is redone cold with :func:`solve_highs_arrays`'s retries. Infeasibility does not
    depend on the costs: once one LP is infeasible, all the later ones are answered so without
    a run (and 0 iterations).

    >>> inf = np.inf
    >>> out = solve_highs_costs([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]], [[1.0, 1.0]], [1.0], [1.0],
    ...                         [0.0, 0.0], [inf, inf])
    >>> [(st, obj) for st, _, _, _, obj, _ in out]
    [(0, 0.0), (0, 0.0), (0, -1.0)]
    """
    cs, a, rl, ru, cl, cu = _prepare(costs, A, row_lower, row_upper, col_lower, col_upper)
    if cs.ndim != 2:
        raise ValueError(f"solve_highs_costs: costs must be (k, n), got shape {cs.shape}")
    k = cs.shape[0]
    m, n = a.shape
    if k == 0:
        return []
    if _contradictory(rl, ru, cl, cu):
        return [_nan_result(INFEASIBLE, m, n, np.nan, 0) for _ in range(k)]
    e = _engine()
    cols = np.arange(n, dtype=np.int32)
    out: list[ArraysResult] = []
    warm = False  # the engine holds this model, solved to a basis worth starting from
    for i in range(k):
        c = np.ascontiguousarray(cs[i])
        status: highspy.HighsModelStatus | None = None
        if warm:
            e.h.changeColsCost(n, cols, c)
            if e.h.run() != _HS.kError:
                status = e.h.getModelStatus()
        if status is None or status in _COLD:
            if not _pass(e, c, a, rl, ru, cl, cu):
                code = _rejected(m, n, rl, ru, cl, cu)[0][0]
                out.extend(_nan_result(code, m, n, np.nan, 0) for _ in range(k - i))
                return out
            status = e.run()
        result = _answer(e, c, m, status)[0]
        out.append(result)
        if result[0] == INFEASIBLE:  # the feasible set is empty whatever the costs
            out.extend(_nan_result(INFEASIBLE, m, n, np.nan, 0) for _ in range(k - i - 1))
            return out
        # the model holds a basis to start from (after "infeasible or unbounded", that of the
        # zero-cost solve, just as valid)
        warm = result[0] != ERROR
    return out


_STATUS = {OPTIMAL: LPStatus.OPTIMAL, INFEASIBLE: LPStatus.INFEASIBLE, UNBOUNDED: LPStatus.UNBOUNDED,
           ERROR: LPStatus.ERROR}


def solve_highs(problem: LinearProgram) -> LPSolution:
    """Solve ``problem`` with HiGHS's simplex; duals in the convention of :mod:`.problem`.

    >>> p = LinearProgram(c=[-1.0, -1.0], A=[[1.0, 2.0]], row_upper=[4.0],
    ...                   col_lower=[0.0, 0.0], col_upper=[3.0, np.inf])
    >>> s = solve_highs(p)
    >>> s.status.value, round(s.objective, 9)
    ('optimal', -3.5)
    """
    (status, x, y, z, objective, iters), message = _solve_arrays(
        problem.c, problem.A, problem.row_lower, problem.row_upper, problem.col_lower, problem.col_upper)
    return LPSolution(_STATUS[status], x, y, z, objective, engine="highs", message=message, iterations=iters)
