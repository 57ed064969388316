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

A warm start (:func:`start_from_last_basis`, for a family of LPs of one shape that differ in
their costs or bounds: the rounds of the squeezable support, one cost per contact) begins
instead at the last basis the workspace solved, refactorised for the new matrix; the
nonbasic variables go to their new bounds, and the phase-1 costs of the loop restore
feasibility if the new bounds broke it. A basis singular for the new matrix starts cold.
When the caller's matrix is the very one the last LP was solved on
(:func:`start_from_last_basis_same_matrix`), its ``B^{-1}`` is kept instead of recomputed (the
Gauss-Jordan elimination was most of a warm start's cost: 0.36 us at m = 6, n = 12): it is only
kept when the last solve ended optimal or infeasible (its ``B^{-1}`` then passed the accuracy check
below), the matrix is at the same address, and a probe ``B^{-1} (B 1) = 1`` holds (a matrix whose
numbers changed in place fails it); it is checked again, as always, before the next LP's optimum
or infeasibility is declared.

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
    "basis_of",
    "forget_warm_start",
    "simplex_floats",
    "simplex_workspace",
    "solve_batch",
    "solve_one",
    "start_from_last_basis",
    "start_from_last_basis_same_matrix",
    "warm_up",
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


#: entries of a workspace's integer array before the basis: its m_max and n_max, the warm-start
#: request (:func:`start_from_last_basis`: 1; :func:`start_from_last_basis_same_matrix`: 2), the
#: shape (m, n) of the LP whose final basis the workspace holds (-1: none), whether that basis's
#: ``B^{-1}`` is accurate (1: the solve ended optimal or infeasible), the pivots since it was last
#: refactorised, and the address of the matrix it was solved on
_HEADER = 8


@jit
def simplex_workspace(m_max: int, n_max: int, extra: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """The simplex's working arrays for LPs of up to ``m_max`` rows and ``n_max`` columns, as
    two arrays (integers, floats), plus ``extra`` floats at the end of the float array for the
    caller. Two arrays, not thirteen: every array a compiled call is passed costs an atomic
    reference count up and down, at each level of calls (see :func:`quasigrasp.core.jit.jit`)."""
    nt = m_max + n_max
    iw = np.empty(_HEADER + m_max + nt, dtype=np.int64)
    iw[0] = m_max
    iw[1] = n_max
    iw[2] = 0
    iw[3] = -1
    iw[4] = -1
    iw[5] = 0
    iw[6] = 0
    iw[7] = 0
    return iw, np.empty(simplex_floats(m_max, n_max) + extra)


@jit(inline=True)
def simplex_floats(m_max: int, n_max: int) -> int:
    """The length of the simplex's part of a workspace's float array."""
    return 4 * (m_max + n_max) + 3 * m_max * m_max + 4 * m_max + n_max


@jit(inline=True)
def _offsets(iw: np.ndarray) -> tuple[int, int, int, int, int, int, int, int, int, int, int, int, int]:
    """Where the working arrays start in a workspace ``(iw, fw)``: ``head`` and ``state`` in
    ``iw``; ``lo, up, val, cost`` (``m + n`` each), ``binv`` (m x m, row-major), ``work``
    (m x 2m), ``cb, y, alpha, rhs`` (m each) and ``dj`` (n, the structurals' reduced costs) in
    ``fw`` (m, n: the LP's size; each array has room for ``m_max``, ``n_max``). The simplex
    indexes these two arrays, not views of them: each view would cost an atomic reference count."""
    m_max = iw[0]
    n_max = iw[1]
    nt_max = m_max + n_max
    o_binv = 4 * nt_max
    o_work = o_binv + m_max * m_max
    o_cb = o_work + 2 * m_max * m_max
    return (_HEADER, _HEADER + m_max, 0, nt_max, 2 * nt_max, 3 * nt_max, o_binv, o_work, o_cb, o_cb + m_max,
            o_cb + 2 * m_max, o_cb + 3 * m_max, o_cb + 4 * m_max)


@jit(inline=True)
def start_from_last_basis(iw: np.ndarray) -> None:
    """Make the next solve in this workspace start from the final basis of the last one (if it
    had the same shape; else it starts cold): a warm start. Only the start changes, not the
    answer's rules: the next LP is solved to the same tolerances."""
    iw[2] = 1


@jit(inline=True)
def start_from_last_basis_same_matrix(iw: np.ndarray) -> None:
    """:func:`start_from_last_basis` for an LP on the very matrix of the last solve (the same
    array, unchanged: only costs and bounds differ): its basis inverse is kept, not recomputed,
    when it is still accurate (see the module docstring); otherwise this is
    :func:`start_from_last_basis`."""
    iw[2] = 2


@jit(inline=True)
def forget_warm_start(iw: np.ndarray) -> None:
    """Withdraw a warm-start request (:func:`start_from_last_basis`) that no solve of this
    workspace will consume (the LP went to a bigger workspace, or to HiGHS)."""
    iw[2] = 0


@jit
def basis_of(iw: np.ndarray, m: int) -> np.ndarray:
    """The final basis of the last LP solved in the workspace (a copy)."""
    return iw[_HEADER: _HEADER + m].copy()


@jit(inline=True)
def _refactor(A: np.ndarray, iw: np.ndarray, fw: np.ndarray) -> bool:
    """Invert the basis matrix (columns ``head`` of ``[A -I]``) into ``binv``; False if singular."""
    o_head, _o_state, _o_lo, _o_up, _o_val, _o_cost, o_binv, o_work, _o_cb, _o_y, _o_alpha, _o_rhs, _o_dj = _offsets(iw)
    m, n = A.shape
    for i in range(m):
        for k in range(2 * m):
            fw[o_work + i * (2 * m) + k] = 0.0
        fw[o_work + i * (2 * m) + (m + i)] = 1.0
    for r in range(m):
        j = iw[o_head + r]
        if j < n:
            for i in range(m):
                fw[o_work + i * (2 * m) + r] = A[i, j]
        else:
            fw[o_work + (j - n) * (2 * m) + r] = -1.0
    for col in range(m):
        piv = col
        best = abs(fw[o_work + col * (2 * m) + col])
        for i in range(col + 1, m):
            v = abs(fw[o_work + i * (2 * m) + col])
            if v > best:
                best = v
                piv = i
        if best < TOL_SINGULAR:
            return False
        if piv != col:
            for k in range(2 * m):
                t = fw[o_work + col * (2 * m) + k]
                fw[o_work + col * (2 * m) + k] = fw[o_work + piv * (2 * m) + k]
                fw[o_work + piv * (2 * m) + k] = t
        inv = 1.0 / fw[o_work + col * (2 * m) + col]
        for k in range(2 * m):
            fw[o_work + col * (2 * m) + k] *= inv
        for i in range(m):
            if i != col:
                f = fw[o_work + i * (2 * m) + col]
                if f != 0.0:
                    for k in range(2 * m):
                        fw[o_work + i * (2 * m) + k] -= f * fw[o_work + col * (2 * m) + k]
    for i in range(m):
        for k in range(m):
            fw[o_binv + i * m + k] = fw[o_work + i * (2 * m) + (m + k)]
    return True


@jit(inline=True)
def _basic_values(A: np.ndarray, iw: np.ndarray, fw: np.ndarray) -> None:
    """Recompute the basic values ``x_B = -B^{-1} N x_N`` from the nonbasic ones."""
    o_head, o_state, _o_lo, _o_up, o_val, _o_cost, o_binv, _o_work, _o_cb, _o_y, _o_alpha, o_rhs, _o_dj = _offsets(iw)
    m, n = A.shape
    for i in range(m):
        fw[o_rhs + i] = 0.0
    for j in range(n):
        if iw[o_state + j] != _BASIC:
            v = fw[o_val + j]
            if v != 0.0:
                for i in range(m):
                    fw[o_rhs + i] -= A[i, j] * v
    for i in range(m):
        if iw[o_state + (n + i)] != _BASIC:
            fw[o_rhs + i] += fw[o_val + (n + i)]
    for r in range(m):
        s = 0.0
        for i in range(m):
            s += fw[o_binv + r * m + i] * fw[o_rhs + i]
        fw[o_val + (iw[o_head + r])] = s


@jit(inline=True)
def _inverse_fits(A: np.ndarray, iw: np.ndarray, fw: np.ndarray) -> bool:
    """Does the kept ``B^{-1}`` still invert the basis matrix of ``A`` (columns ``head`` of
    ``[A -I]``)? A probe, ``B^{-1} (B 1) = 1`` to ``TOL_ACCURATE`` (relative), in O(m^2): a basis
    inverse of an array whose numbers changed since fails it, and is refactorised instead of
    trusted."""
    o_head, _o_state, _o_lo, _o_up, _o_val, _o_cost, o_binv, _o_work, _o_cb, _o_y, o_alpha, _o_rhs, _o_dj = _offsets(iw)
    m, n = A.shape
    for i in range(m):
        fw[o_alpha + i] = 0.0
    for r in range(m):
        j = iw[o_head + r]
        if j < n:
            for i in range(m):
                fw[o_alpha + i] += A[i, j]
        else:
            fw[o_alpha + (j - n)] -= 1.0
    scale = 1.0
    for r in range(m):
        for i in range(m):
            scale = max(scale, abs(fw[o_binv + r * m + i]))
    for r in range(m):
        s = -1.0
        for i in range(m):
            s += fw[o_binv + r * m + i] * fw[o_alpha + i]
        if not abs(s) <= TOL_ACCURATE * scale * m:
            return False
    return True


@jit(inline=True)
def _accurate(A: np.ndarray, iw: np.ndarray, fw: np.ndarray, n: int, m: int) -> bool:
    """Whether the current values and ``y`` satisfy ``[A -I] (x, s) = 0`` and
    ``B^T y = c_B`` to ``TOL_ACCURATE`` (relative): then the optimality (or infeasibility) certificate
    is exact enough without refactorising the updated ``B^{-1}``. (The workspace arrays may be
    larger than the LP: ``n`` and ``m`` are its size.)"""
    o_head, _o_state, _o_lo, _o_up, o_val, _o_cost, _o_binv, _o_work, o_cb, o_y, _o_alpha, _o_rhs, _o_dj = _offsets(iw)
    scale = 1.0
    for j in range(n + m):
        v = abs(fw[o_val + j])
        if v > scale:
            scale = v
    for i in range(m):
        s = -fw[o_val + (n + i)]
        for j in range(n):
            s += A[i, j] * fw[o_val + j]
        if abs(s) > TOL_ACCURATE * scale:
            return False
    ymax = 1.0
    for i in range(m):
        if abs(fw[o_y + i]) > ymax:
            ymax = abs(fw[o_y + i])
    for r in range(m):
        j = iw[o_head + r]
        if j < n:
            d = fw[o_cb + r]
            for i in range(m):
                d -= A[i, j] * fw[o_y + i]
        else:
            d = fw[o_cb + r] + fw[o_y + (j - n)]
        if abs(d) > TOL_ACCURATE * ymax:
            return False
    return True


@jit(inline=True)
def _ratio(v: float, lo: float, up: float, dlt: float, phase1: bool, slack: float, clip: bool) -> tuple[float, bool]:
    """The step at which a basic variable at ``v``, changing at rate ``dlt`` per unit step of the
    entering one, reaches the bound it moves to: ``(step, the bound is the upper one)``, ``inf``
    when it never does. In phase 1 a variable outside its bounds moves to the bound it violates
    (it may become feasible, not cross it). ``slack`` relaxes the bound (Harris's first pass; 0
    for the exact ratio); ``clip``: a feasible variable's distance is at least 0."""
    if phase1 and v < lo - TOL_PRIMAL:
        return ((lo - v + slack) / dlt, False) if dlt > 0.0 else (np.inf, False)
    if phase1 and v > up + TOL_PRIMAL:
        return ((v - up + slack) / -dlt, True) if dlt < 0.0 else (np.inf, False)
    if dlt < 0.0:
        if lo == -np.inf:
            return np.inf, False
        d = v - lo + slack
        return (max(d, 0.0) if clip else d) / -dlt, False
    if up == np.inf:
        return np.inf, False
    d = up - v + slack
    return (max(d, 0.0) if clip else d) / dlt, True


@jit(inline=True)
def _singular(iw: np.ndarray, it: int) -> tuple[int, int]:
    """``(SINGULAR, it)``, the workspace's basis marked unusable for a warm start."""
    iw[3] = -1
    iw[5] = 0
    return SINGULAR, it


@jit(inline=True)
def _kept(iw: np.ndarray, status: int, it: int, since_refactor: int) -> tuple[int, int]:
    """``(status, it)`` of an LP whose ``B^{-1}`` passed the accuracy check (optimal or infeasible):
    marked reusable by a warm start on the same matrix, with the pivots since its refactorisation."""
    iw[5] = 1
    iw[6] = since_refactor
    return status, it


@jit(inline=True)
def _core(
    c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
    cu: np.ndarray, x_out: np.ndarray, y_out: np.ndarray, z_out: np.ndarray,
    iw: np.ndarray, fw: np.ndarray, max_iter: int, bland_after: int,
) -> tuple[int, int]:
    """Solve one LP in the workspace ``(iw, fw)`` of :func:`simplex_workspace`; returns
    ``(status, iterations)``.

    On OPTIMAL ``x_out``, ``y_out``, ``z_out`` hold the primal solution, the row duals and
    the column duals; the basis ``head`` (variable index per row, logical ``i`` is ``n + i``)
    and the variable states stay in ``iw`` (:func:`basis_of`). Otherwise the outputs are NaN.
    """
    m, n = A.shape
    nt = n + m
    o_head, o_state, o_lo, o_up, o_val, o_cost, o_binv, _o_work, o_cb, o_y, o_alpha, _o_rhs, o_dj = _offsets(iw)
    request = iw[2]
    warm = request >= 1 and iw[3] == m and iw[4] == n
    address = A.ctypes.data
    keep = warm and request == 2 and iw[5] == 1 and iw[7] == address  # B^{-1} of this matrix, accurate
    iw[2] = 0
    for j in range(n):
        x_out[j] = np.nan
        z_out[j] = np.nan
    for i in range(m):
        y_out[i] = np.nan
    # contradictory bounds: infeasible, no pivoting needed (the workspace's B^{-1} is then not
    # vouched for: the caller may have changed the matrix since it was computed)
    for j in range(n):
        if cl[j] > cu[j]:
            iw[5] = 0
            return INFEASIBLE, 0
    for i in range(m):
        if rl[i] > ru[i]:
            iw[5] = 0
            return INFEASIBLE, 0
    cmax = 0.0
    for j in range(n):
        fw[o_lo + j] = cl[j]
        fw[o_up + j] = cu[j]
        fw[o_cost + j] = c[j]
        if abs(c[j]) > cmax:
            cmax = abs(c[j])
    rows_fixed = True  # equality rows only (every LP of the motion and closure cores): no logical can enter
    for i in range(m):
        fw[o_lo + (n + i)] = rl[i]
        fw[o_up + (n + i)] = ru[i]
        fw[o_cost + (n + i)] = 0.0
        rows_fixed = rows_fixed and rl[i] == ru[i]
    if warm:  # the last basis; every nonbasic variable at its new bound (at its upper one if it was)
        for j in range(nt):
            st = iw[o_state + j]
            if st == _BASIC:
                continue
            if st == _AT_UPPER and fw[o_up + j] < np.inf:
                fw[o_val + j] = fw[o_up + j]
            elif fw[o_lo + j] > -np.inf:
                iw[o_state + j] = _AT_LOWER
                fw[o_val + j] = fw[o_lo + j]
            elif fw[o_up + j] < np.inf:
                iw[o_state + j] = _AT_UPPER
                fw[o_val + j] = fw[o_up + j]
            else:
                iw[o_state + j] = _FREE
                fw[o_val + j] = 0.0
        if keep:
            keep = _inverse_fits(A, iw, fw)  # a probe: B^{-1} (B 1) = 1, else it is refactorised
        if not keep:
            warm = _refactor(A, iw, fw)
    if not warm:  # the all-logical basis, every structural at a finite bound (or 0 if free)
        for j in range(n):
            if cl[j] > -np.inf:
                iw[o_state + j] = _AT_LOWER
                fw[o_val + j] = cl[j]
            elif cu[j] < np.inf:
                iw[o_state + j] = _AT_UPPER
                fw[o_val + j] = cu[j]
            else:
                iw[o_state + j] = _FREE
                fw[o_val + j] = 0.0
        for i in range(m):
            iw[o_state + (n + i)] = _BASIC
            iw[o_head + i] = n + i
            for k in range(m):
                fw[o_binv + i * m + k] = 0.0
            fw[o_binv + i * m + i] = -1.0
    iw[3] = m  # the workspace now holds a basis of an LP of this shape
    iw[4] = n
    iw[5] = 0  # (its B^{-1} reusable again only once this solve ends optimal or infeasible)
    iw[7] = address
    _basic_values(A, iw, fw)
    tol_d2 = TOL_DUAL * (1.0 + cmax)
    fresh = not keep  # a kept B^{-1} is checked again before an optimum is declared
    since_refactor = iw[6] if keep else 0
    degenerate = 0
    it = 0
    while True:
        # ---- phase and basic costs
        phase1 = False
        for r in range(m):
            j = iw[o_head + r]
            v = fw[o_val + j]
            if v < fw[o_lo + j] - TOL_PRIMAL:
                fw[o_cb + r] = -1.0
                phase1 = True
            elif v > fw[o_up + j] + TOL_PRIMAL:
                fw[o_cb + r] = 1.0
                phase1 = True
            else:
                fw[o_cb + r] = 0.0
        if not phase1:
            for r in range(m):
                fw[o_cb + r] = fw[o_cost + (iw[o_head + r])]
        tol_d = TOL_DUAL if phase1 else tol_d2
        # ---- y = B^{-T} c_B
        for i in range(m):
            fw[o_y + i] = 0.0
        for r in range(m):
            f = fw[o_cb + r]
            if f != 0.0:
                for i in range(m):
                    fw[o_y + i] += f * fw[o_binv + r * m + i]
        # ---- pricing
        bland = degenerate >= bland_after
        q = -1
        qdir = 0.0
        if bland:
            for j in range(nt):
                st = iw[o_state + j]
                if st == _BASIC or fw[o_lo + j] == fw[o_up + j]:
                    continue
                if j < n:
                    d = 0.0 if phase1 else fw[o_cost + j]
                    for i in range(m):
                        d -= A[i, j] * fw[o_y + i]
                else:
                    d = fw[o_y + (j - n)]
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
                q = j
                qdir = dr
                break
        else:
            # Dantzig's rule without branches in the loop (their mispredictions were most of its
            # time): each column's score is its reduced cost's violation in its improving
            # direction (0 when it cannot enter); the first largest score above tol_d enters
            best = tol_d
            qd = 0.0
            for j in range(n):  # the structurals' reduced costs c_j - A_j^T y, row by row of A (contiguous)
                fw[o_dj + j] = 0.0 if phase1 else fw[o_cost + j]
            for i in range(m):
                yi = fw[o_y + i]
                for j in range(n):
                    fw[o_dj + j] -= A[i, j] * yi
            for j in range(n if rows_fixed else nt):  # a fixed logical's score is 0: it never enters
                st = iw[o_state + j]
                d = fw[o_dj + j] if j < n else fw[o_y + (j - n)]
                sc = -d if st == _AT_LOWER else (d if st == _AT_UPPER else abs(d))
                sc = 0.0 if (st == _BASIC or fw[o_lo + j] == fw[o_up + j]) else sc
                better = sc > best
                best = sc if better else best
                q = j if better else q
                qd = d if better else qd
            if q >= 0:
                st = iw[o_state + q]
                qdir = 1.0 if st == _AT_LOWER else (-1.0 if st == _AT_UPPER else (-1.0 if qd > 0.0 else 1.0))
        if q < 0:
            if not fresh and _accurate(A, iw, fw, n, m):
                fresh = True  # the updated inverse is still accurate: no refactorisation
            if not fresh:
                if not _refactor(A, iw, fw):
                    return _singular(iw, it)
                _basic_values(A, iw, fw)
                fresh = True
                since_refactor = 0
                continue
            if phase1:
                return _kept(iw, INFEASIBLE, it, since_refactor)
            break
        if it >= max_iter:
            return ITERATION_LIMIT, it
        it += 1
        # ---- alpha = B^{-1} M_q ; basic values change at rate -qdir * alpha per unit step
        if q < n:
            for r in range(m):
                s = 0.0
                for i in range(m):
                    s += fw[o_binv + r * m + i] * A[i, q]
                fw[o_alpha + r] = s
        else:
            for r in range(m):
                fw[o_alpha + r] = -fw[o_binv + r * m + (q - n)]
        rng = fw[o_up + q] - fw[o_lo + q]  # inf for free or one-sided variables
        leave = -1
        to_upper = False
        step = 0.0
        if bland:
            tmin = np.inf
            for r in range(m):
                dlt = -qdir * fw[o_alpha + r]
                if abs(dlt) <= TOL_PIVOT:
                    continue
                j = iw[o_head + r]
                ratio, hit_up = _ratio(fw[o_val + j], fw[o_lo + j], fw[o_up + j], dlt, phase1, 0.0, True)
                if ratio == np.inf:
                    continue
                eps = TOL_ACCURATE * (1.0 + ratio)
                if leave < 0 or ratio < tmin - eps or (ratio <= tmin + eps and j < iw[o_head + leave]):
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
                dlt = -qdir * fw[o_alpha + r]
                if abs(dlt) <= TOL_PIVOT:
                    continue
                j = iw[o_head + r]
                t, _ = _ratio(fw[o_val + j], fw[o_lo + j], fw[o_up + j], dlt, phase1, TOL_HARRIS, False)
                if t < tmax:
                    tmax = t
            if rng <= tmax:
                step = rng  # bound flip (also covers rng == inf == tmax: unbounded)
            else:
                # pass 2: among the rows whose exact ratio is within tmax, the largest pivot
                bestpiv = 0.0
                for r in range(m):
                    dlt = -qdir * fw[o_alpha + r]
                    adl = abs(dlt)
                    if adl <= TOL_PIVOT:
                        continue
                    j = iw[o_head + r]
                    ratio, hit_up = _ratio(fw[o_val + j], fw[o_lo + j], fw[o_up + j], dlt, phase1, 0.0, False)
                    if ratio <= tmax and adl > bestpiv:
                        bestpiv = adl
                        leave = r
                        to_upper = hit_up
                        step = ratio
                if leave < 0:
                    return _singular(iw, it)
                if step < 0.0:
                    step = 0.0
        if step == np.inf:
            if phase1:
                return _singular(iw, it)
            return UNBOUNDED, it
        # ---- move
        if step != 0.0:
            fw[o_val + q] += qdir * step
            for r in range(m):
                fw[o_val + (iw[o_head + r])] -= qdir * step * fw[o_alpha + r]
        if step <= TOL_DEGENERATE:
            degenerate += 1
        else:
            degenerate = 0
        fresh = False
        if leave < 0:
            iw[o_state + q] = _AT_UPPER if qdir > 0.0 else _AT_LOWER
            fw[o_val + q] = fw[o_up + q] if qdir > 0.0 else fw[o_lo + q]
            continue
        p = iw[o_head + leave]
        if to_upper:
            iw[o_state + p] = _AT_UPPER
            fw[o_val + p] = fw[o_up + p]
        else:
            iw[o_state + p] = _AT_LOWER
            fw[o_val + p] = fw[o_lo + p]
        iw[o_state + q] = _BASIC
        iw[o_head + leave] = q
        # ---- B^{-1} update (pivot on fw[o_alpha + leave])
        inv = 1.0 / fw[o_alpha + leave]
        for k in range(m):
            fw[o_binv + leave * m + k] *= inv
        for r in range(m):
            if r != leave:
                f = fw[o_alpha + r]
                if f != 0.0:
                    for k in range(m):
                        fw[o_binv + r * m + k] -= f * fw[o_binv + leave * m + k]
        since_refactor += 1
        if since_refactor >= REFACTOR_EVERY:
            if not _refactor(A, iw, fw):
                return _singular(iw, it)
            _basic_values(A, iw, fw)
            since_refactor = 0
            fresh = True
    # ---- optimal: extract x, y, z with exact complementarity and clean signs
    for j in range(n):
        x_out[j] = fw[o_val + j]
    for i in range(m):
        yi = fw[o_y + i]
        st = iw[o_state + (n + i)]
        wrong = (st == _AT_LOWER and yi < 0.0) or (st == _AT_UPPER and yi > 0.0)
        if st == _BASIC or st == _FREE or (wrong and fw[o_lo + (n + i)] < fw[o_up + (n + i)]):  # noqa: SIM109
            yi = 0.0
        y_out[i] = yi
    for j in range(n):
        st = iw[o_state + j]
        if st == _BASIC:
            z_out[j] = 0.0
            continue
        d = c[j]
        for i in range(m):
            d -= A[i, j] * y_out[i]
        wrong = (st == _AT_LOWER and d < 0.0) or (st == _AT_UPPER and d > 0.0)
        if st == _FREE or (wrong and fw[o_lo + j] < fw[o_up + j]):
            d = 0.0
        z_out[j] = d
    return _kept(iw, OPTIMAL, it, since_refactor)


@jit
def solve_one(
    c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
    cu: np.ndarray, max_iter: int, bland_after: int,
) -> tuple[int, int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Solve one LP; returns ``(status, iterations, x, row_dual, col_dual, basis)``."""
    m, n = A.shape
    x = np.empty(n)
    yo = np.empty(m)
    z = np.empty(n)
    iw, fw = simplex_workspace(m, n)
    status, it = _core(c, A, rl, ru, cl, cu, x, yo, z, iw, fw, max_iter, bland_after)
    return status, it, x, yo, z, basis_of(iw, m)


@jit
def solve_batch(
    c: np.ndarray, A: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
    cu: np.ndarray, status: np.ndarray, iters: np.ndarray, x: np.ndarray, yo: np.ndarray,
    z: np.ndarray, obj: np.ndarray, max_iter: int, bland_after: int,
) -> None:
    """Solve ``c.shape[0]`` LPs of one shape into the given output arrays (one workspace)."""
    nb, m, n = A.shape
    iw, fw = simplex_workspace(m, n)
    for b in range(nb):
        st, it = _core(c[b], A[b], rl[b], ru[b], cl[b], cu[b], x[b], yo[b], z[b], iw, fw, max_iter, bland_after)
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


def warm_up() -> None:
    """Compile (or load) the fast LP engine's kernels (one LP, a batch of LPs) on a tiny LP."""
    c, a = np.array([1.0, 1.0]), np.array([[1.0, 1.0]])
    lo, up, cl, cu = np.array([1.0]), np.array([np.inf]), np.zeros(2), np.array([np.inf, 2.0])
    solve_one(c, a, lo, up, cl, cu, 100, 20)
    x, y, z = np.empty((1, 2)), np.empty((1, 1)), np.empty((1, 2))
    solve_batch(c[None], a[None], lo[None], up[None], cl[None], cu[None], np.empty(1, dtype=np.int64),
                np.zeros(1, dtype=np.int64), x, y, z, np.empty(1), 100, 20)
