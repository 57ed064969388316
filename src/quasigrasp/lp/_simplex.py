"""Numba kernels of the fast LP engine: a dense bounded-variable primal simplex.

The LP ``min c^T x  s.t.  rl <= A x <= ru,  cl <= x <= cu`` is solved in the form

    [A  -I] [x; s] = 0,   cl <= x <= cu,   rl <= s <= ru

(``s`` are the *logical* variables, one per row; column ``n + i`` of the working matrix is
``-e_i``). The initial basis is the all-logical one (``B = -I``); every other variable sits
at a finite bound or, if free, at zero. One loop does both phases: at each iteration the
basic variables that violate a bound by more than ``TOL_PRIMAL`` get the phase-1 cost
(-1 below, +1 above; the sum of infeasibilities is minimised), otherwise the true cost is
used. Pricing is Dantzig's rule; the ratio test is Harris's two-pass test with a pivot
tolerance. After ``bland_after`` consecutive degenerate pivots the kernel switches to
Bland's rule (smallest eligible index enters, textbook ratio test with smallest-index
tie-break) until a pivot makes progress: this prevents cycling (Beale's example).

``B^{-1}`` is kept explicitly (m is tiny), updated by the product-form rank-one update and
recomputed by Gauss-Jordan elimination with partial pivoting every ``REFACTOR_EVERY``
pivots and before optimality/infeasibility is declared.

Duals: ``y = B^{-T} c_B`` is the row dual and the reduced cost of logical ``i`` is ``y_i``;
the reduced costs of the structurals are ``z = c - A^T y``. These are exactly the
conventions of :mod:`.problem` (``c = A^T y + z``, ``y_i >= 0`` at a row's lower bound).

Status codes of the kernels (see :data:`STATUS_NAMES`): 0 optimal, 1 infeasible,
2 unbounded, 3 iteration limit, 4 singular basis / numerical trouble.

The kernels are core functions (:mod:`quasigrasp.core.jit`): importing this module compiles
nothing, and they are compiled with the rest of the core on the first compiled call.
"""

from __future__ import annotations

import numpy as np

from ..core.jit import HAVE_NUMBA, jit
from ..tolerances import SIMPLEX_TOLERANCES

__all__ = [
    "HAVE_NUMBA",
    "INFEASIBLE",
    "ITERATION_LIMIT",
    "OPTIMAL",
    "SINGULAR",
    "STATUS_NAMES",
    "UNBOUNDED",
    "solve_batch",
    "solve_one",
]

OPTIMAL = 0
INFEASIBLE = 1
UNBOUNDED = 2
ITERATION_LIMIT = 3
SINGULAR = 4
STATUS_NAMES = {
    OPTIMAL: "optimal",
    INFEASIBLE: "infeasible",
    UNBOUNDED: "unbounded",
    ITERATION_LIMIT: "iteration limit",
    SINGULAR: "singular basis",
}

# the roles of these are documented in quasigrasp.tolerances.SimplexTolerances
TOL_PRIMAL = SIMPLEX_TOLERANCES.primal
TOL_HARRIS = SIMPLEX_TOLERANCES.harris
TOL_DUAL = SIMPLEX_TOLERANCES.dual
TOL_PIVOT = SIMPLEX_TOLERANCES.pivot
TOL_SINGULAR = SIMPLEX_TOLERANCES.singular
TOL_DEGENERATE = SIMPLEX_TOLERANCES.degenerate
TOL_ACCURATE = SIMPLEX_TOLERANCES.accurate
REFACTOR_EVERY = SIMPLEX_TOLERANCES.refactor

# nonbasic states
_AT_LOWER = 0
_AT_UPPER = 1
_FREE = 2
_BASIC = 3


@jit
def _refactor(A: np.ndarray, head: np.ndarray, binv: np.ndarray, work: np.ndarray) -> bool:
    """Invert the basis matrix (columns ``head`` of ``[A -I]``) into ``binv``; False if singular."""
    m, n = A.shape
    for i in range(m):
        for k in range(2 * m):
            work[i, k] = 0.0
        work[i, m + i] = 1.0
    for r in range(m):
        j = head[r]
        if j < n:
            for i in range(m):
                work[i, r] = A[i, j]
        else:
            work[j - n, r] = -1.0
    for col in range(m):
        piv = col
        best = abs(work[col, col])
        for i in range(col + 1, m):
            v = abs(work[i, col])
            if v > best:
                best = v
                piv = i
        if best < TOL_SINGULAR:
            return False
        if piv != col:
            for k in range(2 * m):
                t = work[col, k]
                work[col, k] = work[piv, k]
                work[piv, k] = t
        inv = 1.0 / work[col, col]
        for k in range(2 * m):
            work[col, k] *= inv
        for i in range(m):
            if i != col:
                f = work[i, col]
                if f != 0.0:
                    for k in range(2 * m):
                        work[i, k] -= f * work[col, k]
    for i in range(m):
        for k in range(m):
            binv[i, k] = work[i, m + k]
    return True


@jit
def _basic_values(
    A: np.ndarray, head: np.ndarray, state: np.ndarray, val: np.ndarray, binv: np.ndarray,
    rhs: np.ndarray,
) -> None:
    """Recompute the basic values ``x_B = -B^{-1} N x_N`` from the nonbasic ones."""
    m, n = A.shape
    for i in range(m):
        rhs[i] = 0.0
    for j in range(n):
        if state[j] != _BASIC:
            v = val[j]
            if v != 0.0:
                for i in range(m):
                    rhs[i] -= A[i, j] * v
    for i in range(m):
        if state[n + i] != _BASIC:
            rhs[i] += val[n + i]
    for r in range(m):
        s = 0.0
        for i in range(m):
            s += binv[r, i] * rhs[i]
        val[head[r]] = s


@jit
def _accurate(
    at: np.ndarray, head: np.ndarray, val: np.ndarray, cb: np.ndarray, y: np.ndarray, n: int, m: int,
) -> bool:
    """Whether the current values and ``y`` satisfy ``[A -I] (x, s) = 0`` and
    ``B^T y = c_B`` to ``TOL_ACCURATE`` (relative): then the optimality (or infeasibility) certificate
    is exact enough without refactorising the updated ``B^{-1}``. (The workspace arrays may be
    larger than the LP: ``n`` and ``m`` are its size.)"""
    scale = 1.0
    for j in range(n + m):
        v = abs(val[j])
        if v > scale:
            scale = v
    for i in range(m):
        s = -val[n + i]
        for j in range(n):
            s += at[j, i] * val[j]
        if abs(s) > TOL_ACCURATE * scale:
            return False
    ymax = 1.0
    for i in range(m):
        if abs(y[i]) > ymax:
            ymax = abs(y[i])
    for r in range(m):
        j = head[r]
        if j < n:
            d = cb[r]
            for i in range(m):
                d -= at[j, i] * y[i]
        else:
            d = cb[r] + y[j - n]
        if abs(d) > TOL_ACCURATE * ymax:
            return False
    return True


@jit
def _core(
    c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
    cu: np.ndarray, x_out: np.ndarray, y_out: np.ndarray, z_out: np.ndarray,
    head: np.ndarray, state: np.ndarray, lo: np.ndarray, up: np.ndarray, val: np.ndarray,
    cost: np.ndarray, binv: np.ndarray, work: np.ndarray, cb: np.ndarray, y: np.ndarray,
    alpha: np.ndarray, rhs: np.ndarray, at: np.ndarray, max_iter: int, bland_after: int,
) -> tuple[int, int]:
    """Solve one LP with preallocated workspace; returns ``(status, iterations)``.

    On OPTIMAL ``x_out``, ``y_out``, ``z_out`` hold the primal solution, the row duals and
    the column duals; ``head`` the final basis (variable index per row, logical ``i`` is
    ``n + i``) and ``state`` the variable states. Otherwise the outputs are NaN.
    """
    m, n = A.shape
    nt = n + m
    for j in range(n):
        x_out[j] = np.nan
        z_out[j] = np.nan
    for i in range(m):
        y_out[i] = np.nan
    # contradictory bounds: infeasible, no pivoting needed
    for j in range(n):
        if cl[j] > cu[j]:
            return INFEASIBLE, 0
    for i in range(m):
        if rl[i] > ru[i]:
            return INFEASIBLE, 0
    cmax = 0.0
    for j in range(n):
        for i in range(m):
            at[j, i] = A[i, j]  # A^T: contiguous columns for pricing and alpha
        lo[j] = cl[j]
        up[j] = cu[j]
        cost[j] = c[j]
        if abs(c[j]) > cmax:
            cmax = abs(c[j])
        if cl[j] > -np.inf:
            state[j] = _AT_LOWER
            val[j] = cl[j]
        elif cu[j] < np.inf:
            state[j] = _AT_UPPER
            val[j] = cu[j]
        else:
            state[j] = _FREE
            val[j] = 0.0
    for i in range(m):
        lo[n + i] = rl[i]
        up[n + i] = ru[i]
        cost[n + i] = 0.0
        state[n + i] = _BASIC
        head[i] = n + i
        for k in range(m):
            binv[i, k] = 0.0
        binv[i, i] = -1.0
    _basic_values(A, head, state, val, binv, rhs)
    tol_d2 = TOL_DUAL * (1.0 + cmax)
    fresh = True
    since_refactor = 0
    degenerate = 0
    it = 0
    while True:
        # ---- phase and basic costs
        phase1 = False
        for r in range(m):
            j = head[r]
            v = val[j]
            if v < lo[j] - TOL_PRIMAL:
                cb[r] = -1.0
                phase1 = True
            elif v > up[j] + TOL_PRIMAL:
                cb[r] = 1.0
                phase1 = True
            else:
                cb[r] = 0.0
        if not phase1:
            for r in range(m):
                cb[r] = cost[head[r]]
        tol_d = TOL_DUAL if phase1 else tol_d2
        # ---- y = B^{-T} c_B
        for i in range(m):
            y[i] = 0.0
        for r in range(m):
            f = cb[r]
            if f != 0.0:
                for i in range(m):
                    y[i] += f * binv[r, i]
        # ---- pricing
        bland = degenerate >= bland_after
        q = -1
        qdir = 0.0
        best = 0.0
        for j in range(nt):
            st = state[j]
            if st == _BASIC or lo[j] == up[j]:
                continue
            if j < n:
                d = 0.0 if phase1 else cost[j]
                for i in range(m):
                    d -= at[j, i] * y[i]
            else:
                d = y[j - n]
            if st == _AT_LOWER:
                if d >= -tol_d:
                    continue
                dr = 1.0
            elif st == _AT_UPPER:
                if d <= tol_d:
                    continue
                dr = -1.0
            else:
                if abs(d) <= tol_d:
                    continue
                dr = -1.0 if d > 0.0 else 1.0
            if bland:
                q = j
                qdir = dr
                break
            if abs(d) > best:
                best = abs(d)
                q = j
                qdir = dr
        if q < 0:
            if not fresh and _accurate(at, head, val, cb, y, n, m):
                fresh = True  # the updated inverse is still accurate: no refactorisation
            if not fresh:
                if not _refactor(A, head, binv, work):
                    return SINGULAR, it
                _basic_values(A, head, state, val, binv, rhs)
                fresh = True
                since_refactor = 0
                continue
            if phase1:
                return INFEASIBLE, it
            break
        if it >= max_iter:
            return ITERATION_LIMIT, it
        it += 1
        # ---- alpha = B^{-1} M_q ; basic values change at rate -qdir * alpha per unit step
        if q < n:
            for r in range(m):
                s = 0.0
                for i in range(m):
                    s += binv[r, i] * at[q, i]
                alpha[r] = s
        else:
            for r in range(m):
                alpha[r] = -binv[r, q - n]
        rng = up[q] - lo[q]  # inf for free or one-sided variables
        leave = -1
        to_upper = False
        step = 0.0
        if bland:
            tmin = np.inf
            for r in range(m):
                dlt = -qdir * alpha[r]
                if abs(dlt) <= TOL_PIVOT:
                    continue
                j = head[r]
                v = val[j]
                ratio = np.inf
                hit_up = False
                if phase1 and v < lo[j] - TOL_PRIMAL:
                    if dlt > 0.0:
                        ratio = (lo[j] - v) / dlt
                elif phase1 and v > up[j] + TOL_PRIMAL:
                    if dlt < 0.0:
                        ratio = (v - up[j]) / -dlt
                        hit_up = True
                elif dlt < 0.0:
                    if lo[j] > -np.inf:
                        ratio = max(v - lo[j], 0.0) / -dlt
                elif up[j] < np.inf:
                    ratio = max(up[j] - v, 0.0) / dlt
                    hit_up = True
                if ratio == np.inf:
                    continue
                eps = TOL_ACCURATE * (1.0 + ratio)
                if leave < 0 or ratio < tmin - eps or (ratio <= tmin + eps and j < head[leave]):
                    if ratio < tmin:
                        tmin = ratio
                    leave = r
                    to_upper = hit_up
            if rng <= tmin:
                leave = -1
                step = rng
            else:
                step = tmin
        else:
            # Harris pass 1: largest step keeping every basic within its relaxed bounds
            tmax = rng
            for r in range(m):
                dlt = -qdir * alpha[r]
                if abs(dlt) <= TOL_PIVOT:
                    continue
                j = head[r]
                v = val[j]
                if phase1 and v < lo[j] - TOL_PRIMAL:
                    if dlt > 0.0:
                        t = (lo[j] - v + TOL_HARRIS) / dlt
                        if t < tmax:
                            tmax = t
                elif phase1 and v > up[j] + TOL_PRIMAL:
                    if dlt < 0.0:
                        t = (v - up[j] + TOL_HARRIS) / -dlt
                        if t < tmax:
                            tmax = t
                elif dlt < 0.0:
                    if lo[j] > -np.inf:
                        t = (v - lo[j] + TOL_HARRIS) / -dlt
                        if t < tmax:
                            tmax = t
                elif up[j] < np.inf:
                    t = (up[j] - v + TOL_HARRIS) / dlt
                    if t < tmax:
                        tmax = t
            if rng <= tmax:
                step = rng  # bound flip (also covers rng == inf == tmax: unbounded)
            else:
                # pass 2: among the rows whose exact ratio is within tmax, the largest pivot
                bestpiv = 0.0
                for r in range(m):
                    dlt = -qdir * alpha[r]
                    adl = abs(dlt)
                    if adl <= TOL_PIVOT:
                        continue
                    j = head[r]
                    v = val[j]
                    ratio = np.inf
                    hit_up = False
                    if phase1 and v < lo[j] - TOL_PRIMAL:
                        if dlt > 0.0:
                            ratio = (lo[j] - v) / dlt
                    elif phase1 and v > up[j] + TOL_PRIMAL:
                        if dlt < 0.0:
                            ratio = (v - up[j]) / -dlt
                            hit_up = True
                    elif dlt < 0.0:
                        if lo[j] > -np.inf:
                            ratio = (v - lo[j]) / -dlt
                    elif up[j] < np.inf:
                        ratio = (up[j] - v) / dlt
                        hit_up = True
                    if ratio <= tmax and adl > bestpiv:
                        bestpiv = adl
                        leave = r
                        to_upper = hit_up
                        step = ratio
                if leave < 0:
                    return SINGULAR, it
                if step < 0.0:
                    step = 0.0
        if step == np.inf:
            if phase1:
                return SINGULAR, it
            return UNBOUNDED, it
        # ---- move
        if step != 0.0:
            val[q] += qdir * step
            for r in range(m):
                val[head[r]] -= qdir * step * alpha[r]
        if step <= TOL_DEGENERATE:
            degenerate += 1
        else:
            degenerate = 0
        fresh = False
        if leave < 0:
            state[q] = _AT_UPPER if qdir > 0.0 else _AT_LOWER
            val[q] = up[q] if qdir > 0.0 else lo[q]
            continue
        p = head[leave]
        if to_upper:
            state[p] = _AT_UPPER
            val[p] = up[p]
        else:
            state[p] = _AT_LOWER
            val[p] = lo[p]
        state[q] = _BASIC
        head[leave] = q
        # ---- B^{-1} update (pivot on alpha[leave])
        inv = 1.0 / alpha[leave]
        for k in range(m):
            binv[leave, k] *= inv
        for r in range(m):
            if r != leave:
                f = alpha[r]
                if f != 0.0:
                    for k in range(m):
                        binv[r, k] -= f * binv[leave, k]
        since_refactor += 1
        if since_refactor >= REFACTOR_EVERY:
            if not _refactor(A, head, binv, work):
                return SINGULAR, it
            _basic_values(A, head, state, val, binv, rhs)
            since_refactor = 0
            fresh = True
    # ---- optimal: extract x, y, z with exact complementarity and clean signs
    for j in range(n):
        x_out[j] = val[j]
    for i in range(m):
        yi = y[i]
        st = state[n + i]
        wrong = (st == _AT_LOWER and yi < 0.0) or (st == _AT_UPPER and yi > 0.0)
        if st == _BASIC or st == _FREE or (wrong and lo[n + i] < up[n + i]):  # noqa: SIM109
            yi = 0.0
        y_out[i] = yi
    for j in range(n):
        st = state[j]
        if st == _BASIC:
            z_out[j] = 0.0
            continue
        d = c[j]
        for i in range(m):
            d -= A[i, j] * y_out[i]
        wrong = (st == _AT_LOWER and d < 0.0) or (st == _AT_UPPER and d > 0.0)
        if st == _FREE or (wrong and lo[j] < up[j]):
            d = 0.0
        z_out[j] = d
    return OPTIMAL, it


@jit
def solve_one(
    c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
    cu: np.ndarray, max_iter: int, bland_after: int,
) -> tuple[int, int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Solve one LP; returns ``(status, iterations, x, row_dual, col_dual, basis)``."""
    m, n = A.shape
    nt = n + m
    x = np.empty(n)
    yo = np.empty(m)
    z = np.empty(n)
    head = np.empty(m, dtype=np.int64)
    state = np.empty(nt, dtype=np.int64)
    lo = np.empty(nt)
    up = np.empty(nt)
    val = np.empty(nt)
    cost = np.empty(nt)
    binv = np.empty((m, m))
    work = np.empty((m, 2 * m))
    cb = np.empty(m)
    y = np.empty(m)
    alpha = np.empty(m)
    rhs = np.empty(m)
    at = np.empty((n, m))
    status, it = _core(c, A, rl, ru, cl, cu, x, yo, z, head, state, lo, up, val, cost, binv,
                       work, cb, y, alpha, rhs, at, max_iter, bland_after)
    return status, it, x, yo, z, head


@jit
def solve_batch(
    c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
    cu: np.ndarray, status: np.ndarray, iters: np.ndarray, x: np.ndarray, yo: np.ndarray,
    z: np.ndarray, obj: np.ndarray, max_iter: int, bland_after: int,
) -> None:
    """Solve ``c.shape[0]`` LPs of one shape into the given output arrays (one workspace)."""
    nb, m, n = A.shape
    nt = n + m
    head = np.empty(m, dtype=np.int64)
    state = np.empty(nt, dtype=np.int64)
    lo = np.empty(nt)
    up = np.empty(nt)
    val = np.empty(nt)
    cost = np.empty(nt)
    binv = np.empty((m, m))
    work = np.empty((m, 2 * m))
    cb = np.empty(m)
    y = np.empty(m)
    alpha = np.empty(m)
    rhs = np.empty(m)
    at = np.empty((n, m))
    for b in range(nb):
        st, it = _core(c[b], A[b], rl[b], ru[b], cl[b], cu[b], x[b], yo[b], z[b], head, state,
                       lo, up, val, cost, binv, work, cb, y, alpha, rhs, at, max_iter,
                       bland_after)
        status[b] = st
        iters[b] = it
        if st == OPTIMAL:
            s = 0.0
            for j in range(n):
                s += c[b, j] * x[b, j]
            obj[b] = s
        elif st == UNBOUNDED:
            obj[b] = -np.inf
        else:
            obj[b] = np.nan
