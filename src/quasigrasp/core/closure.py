"""Form closure and strong force closure on arrays (Section III), for one normalised W_n.

* :func:`squeezable_support` - the contacts some ``c >= 0`` with ``W c = 0`` makes positive
  (the largest support of the nonnegative null vectors: the intensities that can grow without
  bound), by a short sequence of n_q-row LPs;
* :func:`form_closure_box` - the LP (25)–(28) with the paper's box ``-1 <= c <= 1`` (in an
  exact n_q-row rewriting) and the rank check: the measure d;
* :func:`strong_force_one` - Theorem 3 (no form closure, equilibrium of ``c_row = -W^+ g``,
  every contact with ``c_row < 0`` squeezable) and the printed LP (37).

Status codes are those of :mod:`.lp` (0 optimal), and 9 (``NUMERICAL_TROUBLE``) for trouble.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..tolerances import DEFAULT_TOLERANCES, EQUILIBRIUM, FEASIBILITY, LP_MARGIN, NO_LENGTH, PINV_CUTOFF, POSITIVE, RANK
from .jit import borrowed, interpreted, jit, prange
from .linalg import (
    full_column_rank_lstsq,
    full_rank_min_norm_into,
    full_rank_solve,
    lstsq_min_norm,
    matvec,
    null_space_basis,
    numerical_rank,
    rank_of_singular_values,
    svd_rows,
    tall_min_norm,
    transposed,
    wide_min_norm,
)
from .lp import (
    INFEASIBLE,
    OPTIMAL,
    UNBOUNDED,
    lp_buffers,
    lp_solve,
    lp_solve_new,
    warm_start_same_matrix,
    workspace,
)
from .scaling import scale_problem

__all__ = [
    "LARGE_N_C",
    "closure_rank_and_min_norm",
    "closure_rank_and_min_norm_into",
    "closure_scratch",
    "closure_workspace",
    "form_closure_batch",
    "form_closure_box",
    "form_closure_chunk",
    "form_closure_of",
    "form_closure_record",
    "form_closure_rows",
    "form_closure_single",
    "interpreted",
    "measure_lp",
    "null_rows_infeasible",
    "squeezable_single",
    "squeezable_support",
    "strong_force_batch",
    "strong_force_chunk",
    "strong_force_one",
    "strong_force_record",
    "strong_force_single",
    "thin_qr",
    "unprevented_twist",
    "unprevented_twist_lp",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
_EPS = float(np.finfo(np.float64).eps)

#: above this many contacts the closure core works on the n_q x n_q factor R of ``W^T = Q R``
#: (:func:`thin_qr`) for ranks, ``W^+`` and left null spaces, and poses the certificate LP with
#: n_q rows: no array of n_c x n_c (or n_c^2 entries) anywhere. At or below it the answers are
#: those of the SVD of W itself, as always.
LARGE_N_C = 256


def thin_qr_numpy(a: FloatArray, q: FloatArray, r: FloatArray) -> None:
    """:func:`thin_qr` by LAPACK (numpy's QR): what the interpreted core calls."""
    qq, rr = np.linalg.qr(a, mode="reduced")
    q[:, :] = qq
    r[:, :] = rr


@jit(library=thin_qr_numpy)
def thin_qr(a: FloatArray, q: FloatArray, r: FloatArray) -> None:
    """``a = q r`` for a tall ``a`` (m x k, m >= k): ``q`` (m x k) with orthonormal (or zero)
    columns and ``r`` (k x k) upper triangular, by classical Gram-Schmidt with one
    reorthogonalisation ("twice is enough"). The singular values of ``r`` are those of ``a``."""
    m, k = a.shape
    for i in range(k):
        for j in range(k):
            r[i, j] = 0.0
    for j in range(k):
        for t in range(m):
            q[t, j] = a[t, j]
        for _ in range(2):
            for i in range(j):
                s = 0.0
                for t in range(m):
                    s += q[t, i] * q[t, j]
                r[i, j] += s
                for t in range(m):
                    q[t, j] -= s * q[t, i]
        nrm = 0.0
        for t in range(m):
            nrm += q[t, j] ** 2
        nrm = np.sqrt(nrm)
        r[j, j] = nrm
        for t in range(m):
            q[t, j] = q[t, j] / nrm if nrm > 0.0 else 0.0


@jit
def wide_factor(w: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(Q, R)`` with ``W^T = Q R`` (:func:`thin_qr`): ``W = R^T Q^T``."""
    n_q, n_c = w.shape
    q = np.empty((n_c, n_q))
    r = np.empty((n_q, n_q))
    thin_qr(transposed(w), q, r)
    return q, r


@jit
def closure_rank(w: FloatArray, rtol: float) -> int:
    """:func:`numerical_rank` of W; above :data:`LARGE_N_C` contacts that of R (same singular values)."""
    n_q, n_c = w.shape
    if n_c <= LARGE_N_C or n_c <= n_q:
        return numerical_rank(w, rtol)
    return numerical_rank(wide_factor(w)[1], rtol)


@jit
def closure_min_norm(w: FloatArray, g: FloatArray, cutoff: float) -> FloatArray:
    """``W^+ g`` (:func:`lstsq_min_norm`); above :data:`LARGE_N_C` contacts as ``Q (R^T)^+ g``
    (``W^+ = Q (R^T)^+``, the same singular values cut off)."""
    n_q, n_c = w.shape
    if n_c <= LARGE_N_C or n_c <= n_q:
        return lstsq_min_norm(w, g, cutoff)
    q, r = wide_factor(w)
    return matvec(q, lstsq_min_norm(transposed(r), g, cutoff))


@jit
def closure_rank_and_min_norm(w: FloatArray, g: FloatArray, rtol: float, cutoff: float) -> tuple[int, FloatArray]:
    """``(closure_rank(w, rtol), closure_min_norm(w, g, cutoff))`` (:func:`closure_rank_and_min_norm_into`
    with buffers of its own)."""
    n_q, n_c = w.shape
    x = np.empty(n_c)
    rank = closure_rank_and_min_norm_into(w, g, rtol, cutoff, x, np.empty((n_q, n_c)), np.empty((n_q, n_c)),
                                          np.empty(n_q), np.empty((n_q, n_q)))
    return rank, x


@jit
def closure_rank_and_min_norm_into(w: FloatArray, g: FloatArray, rtol: float, cutoff: float, x: FloatArray,
                                   work: FloatArray, vecs: FloatArray, betas: FloatArray, inv: FloatArray) -> int:
    """``closure_rank(w, rtol)``, and ``closure_min_norm(w, g, cutoff)`` into ``x``, from one
    factorisation of W's rows when W is wide (n_q < n_c <= :data:`LARGE_N_C`, a grasp's usual
    shape), where both take the same; ``work, vecs, betas, inv``: the buffers of
    :func:`~quasigrasp.core.linalg.full_rank_min_norm_into` (:func:`closure_scratch`)."""
    n_q, n_c = w.shape
    # full rank proved without the SVD (the usual grasp): every singular value kept (the proof's
    # bound is the larger of the rank's and the cut-off's), the same x
    bound = max(rtol, cutoff if cutoff > 0.0 else _EPS * max(n_q, n_c))
    if n_q < n_c <= LARGE_N_C:
        if full_rank_min_norm_into(w, g, bound, x, work, vecs, betas, inv):
            return n_q
        vm = np.empty((n_q, n_q))
        sm = svd_rows(w, vm)
        x[:] = wide_min_norm(w, g, cutoff, sm, vm)
        return rank_of_singular_values(sm, rtol)
    if n_c <= n_q:  # few contacts: a proof first (square: Gauss-Jordan; tall: Householder QR), else one SVD
        if n_c == n_q:
            if full_rank_solve(w, g, bound, x):  # W^+ g = W^-1 g
                return n_q
        elif full_column_rank_lstsq(w, g, bound, x):  # tall, its columns proved independent
            return n_c
        vt = np.empty((n_c, n_c))
        sv = svd_rows(transposed(w), vt)
        x[:] = tall_min_norm(w, g, cutoff, sv, vt)
        return rank_of_singular_values(sv, rtol)
    x[:] = closure_min_norm(w, g, cutoff)
    return closure_rank(w, rtol)


@jit
def closure_scratch(n_q: int, n_c: int) -> tuple[Any, ...]:
    """The arrays one grasp of the strong force closure core works in, allocated once per batch
    chunk (and borrowed, :func:`strong_force_chunk`: no allocation and no reference counts per grasp):
    ``(W_n, g_n, row scales, [W_n, W_n 1], W_n^+ g_n, and the buffers of
    :func:`~quasigrasp.core.linalg.full_rank_min_norm_into`: k x m, k x m, k, k x k)``."""
    return (np.empty((n_q, n_c)), np.empty(n_q), np.empty(n_q), np.empty((n_q, n_c + 1)), np.empty(n_c),
            np.empty((n_q, n_c)), np.empty((n_q, n_c)), np.empty(n_q), np.empty((n_q, n_q)))


@jit
def closure_workspace(n_q: int, n_c: int) -> tuple[Any, ...]:
    """The workspace of the closure LPs: every one of them has the n_q rows ``W c = 0`` and at
    most n_c + 1 columns (O(n_q n_c) memory)."""
    return workspace(n_q + 1, n_c + 1)


@jit
def null_box_lp(w: FloatArray) -> tuple[FloatArray, ...]:
    """The LPs over the nonnegative null vectors in the box, ``W c = 0,  0 <= c <= 1`` (the
    paper's (22), (28)), their cost still zero: ``(W, 0 rows, lower, upper, cost, x, y, z)``."""
    n_q, n_c = w.shape
    return (np.ascontiguousarray(w), np.zeros(n_q), np.zeros(n_c), np.ones(n_c), np.zeros(n_c), np.empty(n_c),
            np.empty(n_q), np.empty(n_c))


@jit
def squeezable_support(w: FloatArray, tol_pos: float, ws: tuple[Any, ...], support: BoolArray, max_rounds: int) -> int:
    """The contacts some c >= 0 with ``W c = 0`` makes positive (the largest support), into
    ``support``; the status (0 optimal, else trouble).

    The reference (:func:`quasigrasp.closure.squeezable_contacts`) solves one LP with n_q + n_c
    rows; here a sequence of LPs with only the n_q rows ``W c = 0`` does it
    (:func:`squeezable_rounds`). With ``max_rounds`` the support may be incomplete (a quick
    test: nothing found means no contact is squeezable).
    """
    return squeezable_rounds(box_matrix(w), tol_pos, ws, support, max_rounds, False)


@jit
def squeezable_rounds(a: FloatArray, tol_pos: float, ws: tuple[Any, ...], support: BoolArray, max_rounds: int,
                      warm: bool) -> int:
    """:func:`squeezable_support` on the matrix ``a = [W, W 1]`` of :func:`box_matrix` (its last
    column, the box LP's r, held at 0): maximise the sum of the intensities not yet known to be
    squeezable, ``0 <= c <= 1``; every positive one is added; stop when that maximum is 0. Each
    round adds at least one contact; every round after the first starts from the basis the last
    one ended in (only the costs change), and so does the first with ``warm`` (the box LP of
    :func:`box_measure_of` just solved in ``ws``: only r's bound changes).
    """
    n_q, nv = a.shape
    n_c = nv - 1
    for j in range(n_c):
        support[j] = False
    cost, zero, _, lo, hi, x, y, z = lp_buffers(ws, n_q, nv)
    for k in range(n_q):
        zero[k] = 0.0
    for j in range(nv):
        cost[j], lo[j], hi[j] = 0.0, 0.0, 1.0
    hi[n_c] = 0.0
    for _ in range(min(max_rounds, n_c + 1)):
        remaining = 0
        for j in range(n_c):
            cost[j] = 0.0 if support[j] else -1.0
            remaining += 0 if support[j] else 1
        if remaining == 0:
            return OPTIMAL
        if warm:
            warm_start_same_matrix(ws)
        st = lp_solve(cost, a, zero, zero, lo, hi, x, y, z, ws)
        if st != OPTIMAL:
            return st
        warm = True
        added = 0
        for j in range(n_c):
            if not support[j] and x[j] > tol_pos:
                support[j] = True
                added += 1
        if added == 0:
            return OPTIMAL
    return OPTIMAL


@jit
def squeezable_single(w: FloatArray, tol_pos: float, support: BoolArray) -> int:
    """:func:`squeezable_support` (complete) with its own workspace."""
    n_q, n_c = w.shape
    return squeezable_support(w, tol_pos, workspace(n_q + 1, n_c + 1), support, n_c + 1)


@jit
def form_closure_box(w: FloatArray, tols: FloatArray, ws: tuple[Any, ...], support: BoolArray, complete: bool,
                     always_solve: bool, c_null: FloatArray, rank: int = -1) -> tuple[int, bool, float, int]:
    """LP (25)–(28) with the box ``-1 <= c <= 1``, and the rank check; ``(status, closed, d, rank)``.

    Form closure needs rank n_q and d > 0 (every contact squeezable). ``d`` is the LP's
    optimum (0 when the LP is skipped: rank-deficient W without ``always_solve``, or, with
    ``complete``, a contact that cannot be squeezed). ``complete``: first find the whole
    squeezable support into ``support`` (strong force closure needs it). ``c_null`` receives
    the optimal intensities (zero when the LP is skipped). ``rank``: W's numerical rank when the
    caller has it (:func:`closure_rank_and_min_norm`), -1 to compute it here.

    The LP (25)–(28) with the box has n_q + n_c rows. With ``c = (r 1 + v) / (1 + r)`` it is
    the same as ``max r  s.t.  W v + (W 1) r = 0,  0 <= v <= 1,  r >= 0`` (n_q rows only):
    ``c_i >= r / (1 + r) = d`` and ``c_i <= 1`` exactly when v is in the box, and d grows
    with r; ``W 1 = 0`` (r unbounded) is d = 1.
    """
    return form_closure_of(box_matrix(w), w, tols, ws, support, complete, always_solve, c_null, rank)


@jit
def form_closure_of(a: FloatArray, w: FloatArray, tols: FloatArray, ws: tuple[Any, ...], support: BoolArray,
                    complete: bool, always_solve: bool, c_null: FloatArray, rank: int = -1
                    ) -> tuple[int, bool, float, int]:
    """:func:`form_closure_box` given ``a = [W, W 1]`` (:func:`box_matrix`): every LP it solves is
    posed on ``a``, so the workspace ends with a basis of that shape (the caller's next LP on ``a``
    can start from it, :func:`strong_force_one`)."""
    n_q, n_c = w.shape
    if rank < 0:
        rank = closure_rank(w, tols[RANK])
    full_rank = rank == n_q
    if complete:
        for j in range(n_c):
            c_null[j] = 0.0
            support[j] = False
        d = 0.0
        if full_rank or always_solve:
            # The box LP first: d > 0 proves every contact squeezable (c_i >= d), and then its d is
            # the measure; otherwise the rounds find the support, starting from the box LP's basis.
            st, d = box_measure_of(a, ws, c_null)
            if st != OPTIMAL:
                return st, False, np.nan, rank
            if d > tols[POSITIVE]:
                for j in range(n_c):
                    support[j] = True
                return OPTIMAL, full_rank, d, rank
            st = squeezable_rounds(a, tols[POSITIVE], ws, support, n_c + 1, True)
        else:  # rank-deficient: no form closure, only the support (no box LP)
            st = squeezable_rounds(a, tols[POSITIVE], ws, support, n_c + 1, False)
        if st != OPTIMAL:
            for j in range(n_c):
                c_null[j] = 0.0
            return st, False, np.nan, rank
        every = True
        for j in range(n_c):
            every = every and support[j]
        if (full_rank or always_solve) and every:
            return OPTIMAL, False, d, rank  # every contact squeezable, but d within tolerance of 0
        for j in range(n_c):
            c_null[j] = 0.0
        return OPTIMAL, False, 0.0, rank
    for j in range(n_c):
        c_null[j] = 0.0
    if not full_rank and not always_solve:
        return OPTIMAL, False, 0.0, rank
    st, d = box_measure_of(a, ws, c_null)
    if st != OPTIMAL:
        return st, False, np.nan, rank
    return OPTIMAL, full_rank and d > tols[POSITIVE], d, rank


@jit(inline=True)
def with_row_sums_into(m: FloatArray, a: FloatArray, row: int) -> None:
    """Rows ``row ..`` of ``a``: ``[M, M 1]`` (``M`` and its row sums, the column of ``d`` in the
    rewritings ``c = v + d 1`` of (25)-(28))."""
    k, n = m.shape
    for i in range(k):
        s = 0.0
        for j in range(n):
            a[row + i, j] = m[i, j]
            s += m[i, j]
        a[row + i, n] = s


@jit
def box_matrix(w: FloatArray) -> FloatArray:
    """``[W, W 1]``: the matrix of the box LP's n_q-row form (:func:`form_closure_box`)."""
    n_q, n_c = w.shape
    a = np.empty((n_q, n_c + 1))
    with_row_sums_into(w, a, 0)
    return a


@jit
def box_measure(w: FloatArray, ws: tuple[Any, ...], c_null: FloatArray) -> tuple[int, float]:
    """The LP (25)-(28) with the box in its n_q-row form (:func:`form_closure_box`):
    ``(status, d)``, the optimal intensities into ``c_null``."""
    return box_measure_of(box_matrix(w), ws, c_null)


@jit
def box_measure_of(a: FloatArray, ws: tuple[Any, ...], c_null: FloatArray) -> tuple[int, float]:
    """:func:`box_measure` given ``a = [W, W 1]`` (:func:`box_matrix`): ``max r  s.t.
    W v + (W 1) r = 0,  0 <= v <= 1,  r >= 0``, ``d = r / (1 + r)``."""
    n_q, nv = a.shape
    n_c = nv - 1
    cost, zero, _, cl, cu, x, y, z = lp_buffers(ws, n_q, nv)
    for k in range(n_q):
        zero[k] = 0.0
    for j in range(nv):
        cost[j], cl[j], cu[j] = 0.0, 0.0, 1.0
    cost[n_c], cu[n_c] = -1.0, np.inf
    st = lp_solve(cost, a, zero, zero, cl, cu, x, y, z, ws)
    if st == UNBOUNDED:
        d = 1.0
        for j in range(n_c):
            c_null[j] = 1.0
    elif st != OPTIMAL:
        return st, np.nan
    else:
        r = max(0.0, x[n_c])
        d = r / (1.0 + r)
        for j in range(n_c):
            c_null[j] = (r + x[j]) / (1.0 + r)
    return OPTIMAL, d


@jit
def measure_lp(w: FloatArray, on: BoolArray, a_norm: FloatArray, h_norm: FloatArray, box: bool, nonnegative: bool
               ) -> tuple[FloatArray, ...]:
    """The measure LPs of Section III, variables ``(c, d)``: ``max d  s.t.  W c = 0 (22),
    c_i - d >= 0 for i in on (26),  d >= 0 (27)``, the normalisation (28) as the box
    ``c <= 1`` or the rows ``A c >= h``, and ``c >= 0`` when ``nonnegative``.

    Form closure as printed is ``on`` = every contact, rows, c free
    (:func:`form_closure_rows`); the two-stage measure of strong force closure is ``on`` = the
    squeezable contacts, ``c >= 0`` (:func:`two_stage_measure`).
    """
    n_q, n_c = w.shape
    k = 0
    for j in range(n_c):
        if on[j]:
            k += 1
    kr = 0 if box else a_norm.shape[0]
    rows = n_q + k + kr
    a = np.zeros((rows, n_c + 1))
    rl = np.zeros(rows)
    ru = np.zeros(rows)
    for i in range(n_q):
        for j in range(n_c):
            a[i, j] = w[i, j]
    r = n_q
    for j in range(n_c):
        if on[j]:
            a[r, j] = 1.0
            a[r, n_c] = -1.0
            ru[r] = np.inf
            r += 1
    for i in range(kr):
        for j in range(n_c):
            a[r + i, j] = a_norm[i, j]
        rl[r + i] = h_norm[i]
        ru[r + i] = np.inf
    cost = np.zeros(n_c + 1)
    cost[n_c] = -1.0
    cl = np.full(n_c + 1, 0.0 if nonnegative else -np.inf)
    cl[n_c] = 0.0
    cu = np.full(n_c + 1, np.inf)
    if box:
        for j in range(n_c):
            cu[j] = 1.0
    return cost, a, rl, ru, cl, cu


@jit
def form_closure_rows(w: FloatArray, a_norm: FloatArray, h_norm: FloatArray, tols: FloatArray,
                      c_null: FloatArray) -> tuple[int, bool, float, int]:
    """:func:`form_closure_box` with the normalisation (28) ``A c >= h`` of the user (the LP as
    printed, :func:`measure_lp`); ``(status, closed, d, rank)``, status
    ``UNBOUNDED`` when (A, h) does not bound the LP."""
    n_q, n_c = w.shape
    rank = closure_rank(w, tols[RANK])
    if n_c > LARGE_N_C:
        st, x = lp_solve_new(*shifted_rows_lp(w, a_norm, h_norm))
        if st == OPTIMAL:
            for j in range(n_c):
                x[j] += x[n_c]  # c = v + d 1
    else:
        st, x = lp_solve_new(*measure_lp(w, np.ones(n_c, dtype=np.bool_), a_norm, h_norm, False, False))
    if st != OPTIMAL:
        return st, False, np.nan, rank
    for j in range(n_c):
        c_null[j] = x[j]
    d = max(0.0, x[n_c])
    return OPTIMAL, rank == n_q and d > tols[POSITIVE], d, rank


@jit
def shifted_rows_lp(w: FloatArray, a_norm: FloatArray, h_norm: FloatArray) -> tuple[FloatArray, ...]:
    """The LP of :func:`form_closure_rows` without the n_c rows (26): with ``c = v + d 1`` it is
    ``max d  s.t.  W v + (W 1) d = 0,  A v + (A 1) d >= h,  v >= 0,  d >= 0`` (variables
    ``(v, d)``; n_q + rows(A) rows), the same optimum d."""
    n_q, n_c = w.shape
    kr = a_norm.shape[0]
    rows = n_q + kr
    a = np.zeros((rows, n_c + 1))
    rl = np.zeros(rows)
    ru = np.zeros(rows)
    with_row_sums_into(w, a, 0)
    with_row_sums_into(a_norm, a, n_q)
    for i in range(kr):
        rl[n_q + i] = h_norm[i]
        ru[n_q + i] = np.inf
    cost = np.zeros(n_c + 1)
    cost[n_c] = -1.0
    return cost, a, rl, ru, np.zeros(n_c + 1), np.full(n_c + 1, np.inf)


@jit
def unprevented_twist_dual_lp(w: FloatArray) -> tuple[FloatArray, ...]:
    """:func:`unprevented_twist_lp` with n_q rows, for many contacts: its dual
    ``min 1^T u+  s.t.  W (u+ - u-) = W 1,  u+, u- >= 0`` (variables ``(u+, u-)``; feasible at
    ``u+ = 1`` and bounded below by 0). Its row duals y satisfy ``0 <= W^T y <= 1`` and
    maximise ``1^T W^T y``: they are the twist z of :func:`unprevented_twist_lp`."""
    n_q, n_c = w.shape
    a = np.zeros((n_q, 2 * n_c))
    b = np.zeros(n_q)
    for i in range(n_q):
        s = 0.0
        for j in range(n_c):
            a[i, j] = w[i, j]
            a[i, n_c + j] = -w[i, j]
            s += w[i, j]
        b[i] = s
    cost = np.zeros(2 * n_c)
    for j in range(n_c):
        cost[j] = 1.0
    return cost, a, b, b.copy(), np.zeros(2 * n_c), np.full(2 * n_c, np.inf)


@jit
def unprevented_twist_lp(w: FloatArray) -> tuple[FloatArray, ...]:
    """Theorem 1's certificate for a full-rank W without form closure: ``max 1^T s  s.t.
    W^T z - s = 0,  0 <= s <= 1`` (variables (z, s)); a positive optimum gives a twist z != 0
    with ``W^T z >= 0`` that the contacts do not prevent."""
    n_q, n_c = w.shape
    a = np.zeros((n_c, n_q + n_c))
    for i in range(n_c):
        for k in range(n_q):
            a[i, k] = w[k, i]
        a[i, n_q + i] = -1.0
    cost = np.zeros(n_q + n_c)
    cl = np.full(n_q + n_c, -np.inf)
    cu = np.full(n_q + n_c, np.inf)
    for i in range(n_c):
        cost[n_q + i] = -1.0
        cl[n_q + i] = 0.0
        cu[n_q + i] = 1.0
    return cost, a, np.zeros(n_c), np.zeros(n_c), cl, cu


@jit(inline=True)
def _unit_into(z: FloatArray, n_q: int, out: FloatArray) -> bool:
    """Into ``out``: the first n_q entries of ``z`` scaled to unit length; False when they are 0."""
    norm = 0.0
    for k in range(n_q):
        norm += z[k] ** 2
    if norm == 0.0:
        return False
    for k in range(n_q):
        out[k] = z[k] / np.sqrt(norm)
    return True


@jit
def unprevented_twist(w: FloatArray, tols: FloatArray, out: FloatArray) -> tuple[int, bool]:
    """Into ``out``: a unit twist z != 0 with ``W^T z >= 0`` (Theorem 1) when one exists beyond
    tolerance; ``(status, found)``. Rank-deficient W: a vector of the left null space; else
    :func:`unprevented_twist_lp`."""
    n_q, n_c = w.shape
    large = n_c > LARGE_N_C and n_c > n_q
    if large:
        left = null_space_basis(wide_factor(w)[1], tols[RANK])  # W^T z = Q R z = 0 iff R z = 0
    else:
        left = null_space_basis(np.ascontiguousarray(w.T), tols[RANK])
    if left.shape[1] > 0:
        return OPTIMAL, _unit_into(left[:, 0].copy(), n_q, out)
    if large:
        cost, a, rl, ru, cl, cu = unprevented_twist_dual_lp(w)
        xd = np.empty(2 * n_c)
        yd = np.empty(n_q)
        st = lp_solve(cost, a, rl, ru, cl, cu, xd, yd, np.empty(2 * n_c), workspace(n_q, 2 * n_c))
        if st != OPTIMAL:
            return st, False
        total = 0.0
        for i in range(n_c):
            s = 0.0
            for k in range(n_q):
                s += w[k, i] * yd[k]
            total += s
        return OPTIMAL, total > tols[RANK] and _unit_into(yd, n_q, out)
    st, x = lp_solve_new(*unprevented_twist_lp(w))
    if st != OPTIMAL:
        return st, False
    total = 0.0
    for i in range(n_c):
        total += x[n_q + i]
    return OPTIMAL, total > tols[RANK] and _unit_into(x, n_q, out)


# entries of strong_force_one's ``flags`` output
FLAG_FORM_CLOSURE, FLAG_EQUILIBRIUM, FLAG_LP_FEASIBLE, FLAG_STRONG = range(4)


@jit(inline=True)
def null_rows_infeasible(a: FloatArray, y: FloatArray, lo: FloatArray, hi: FloatArray, margin: float) -> bool:
    """Is ``{x : a x = 0,  lo <= x <= hi}`` proved empty even with every row and bound relaxed by
    ``margin`` (``|a x| <= margin``, ``lo - margin <= x <= hi + margin``), by the multipliers ``y``
    (any vector; an LP's row duals on ``a`` make a good one)? Farkas: with ``v = -a^T y``, every such x
    has ``sum_j v_j x_j = -y^T a x <= ||y||_1 margin``, and at least ``sum_j v_j (lo_j - margin)``
    over ``v_j > 0`` plus ``v_j (hi_j + margin)`` over ``v_j <= 0``; when that lower bound exceeds
    twice the upper one (plus ``margin``, for the roundoff of v), no x is left. A NaN in ``a`` or ``y``
    proves nothing (False); ``lo`` and ``hi`` must be numbers (infinite bounds prove nothing).

    >>> a = np.array([[1.0, 1.0]])  # x_1 + x_2 = 0 with x_1 >= 0.5, x_2 >= 0: empty
    >>> lo, hi = np.array([0.5, 0.0]), np.array([1.0, 1.0])
    >>> bool(interpreted(null_rows_infeasible)(a, np.array([-1.0]), lo, hi, 1e-5))
    True
    >>> bool(interpreted(null_rows_infeasible)(a, np.array([-1.0]), np.zeros(2), hi, 1e-5))  # x = 0 is in it
    False
    """
    n_q, nv = a.shape
    ynorm = 0.0
    for k in range(n_q):
        ynorm += abs(y[k])
    low = 0.0
    for j in range(nv):
        v = 0.0
        for k in range(n_q):
            v -= a[k, j] * y[k]
        low += v * (lo[j] - margin) if v > 0.0 else v * (hi[j] + margin)
    return low > 2.0 * ynorm * margin + margin


@jit
def strong_force_one(w: FloatArray, g: FloatArray, force_scale: float, tols: FloatArray, ws: tuple[Any, ...],
                     scratch: tuple[Any, ...], c_row: FloatArray, support: BoolArray, c_null: FloatArray,
                     flags: BoolArray) -> tuple[int, float, float]:
    """Theorem 3 and the LP (37) of one normalised grasp; ``(status, objective, d)``, d the
    form-closure measure of :func:`form_closure_box` (0 without form closure), which it decides
    first: the batch asks for both and gets them from one call.

    ``c_row = -W^+ g`` (:func:`closure_rank_and_min_norm`, numpy's ``pinv`` cut-off), normalised; ``support`` the
    squeezable contacts; ``c_null`` the optimum of the printed LP (37)
    ``max 1^T c_null  s.t.  W c_null = 0,  max(0, -F c_row) <= c_null <= 1``, which takes c_row
    in the grasp's units (``F`` the force scale; a large g_ext can make it infeasible: then
    ``flags[FLAG_LP_FEASIBLE]`` is False and the objective NaN, while Theorem 3 still decides);
    ``flags`` also say form closure, equilibrium and strong force closure. ``scratch``: from
    :func:`closure_scratch` (its last six arrays are used here).
    """
    n_q, n_c = w.shape
    _, _, _, a, x, work, vecs, betas, inv = scratch
    for k in range(flags.size):
        flags[k] = False
    rank = closure_rank_and_min_norm_into(w, g, tols[RANK], tols[PINV_CUTOFF], x, work, vecs, betas, inv)
    with_row_sums_into(w, a, 0)  # [W, W 1] (box_matrix)
    st, closed, d, _ = form_closure_of(a, w, tols, ws, support, True, False, c_null, rank)
    if st != OPTIMAL:
        return st, np.nan, np.nan
    d = d if closed else 0.0
    residual = 0.0
    for k in range(n_q):
        v = g[k]
        for j in range(n_c):
            v -= w[k, j] * x[j]
        residual = max(residual, abs(v))
    for j in range(n_c):
        c_row[j] = -x[j]
    in_eq = residual <= max(tols[FEASIBILITY], tols[EQUILIBRIUM])
    any_squeeze = False
    covered = True
    for j in range(n_c):
        any_squeeze = any_squeeze or support[j]
        if c_row[j] < -tols[POSITIVE] and not support[j]:
            covered = False
    # (37) on a = [W, W 1] with the last column held at 0: the same LP, started from the basis the
    # box LP or the rounds ended in (only costs and bounds change); its data in the workspace's spares,
    # free again: form_closure_of is done with them (their y still holds the duals of its last LP on a)
    c37, z0, _, lo, hi, x37, y37, z37 = lp_buffers(ws, n_q, n_c + 1)
    for j in range(n_c):
        c37[j] = -1.0
        lo[j] = max(0.0, -force_scale * c_row[j])
        hi[j] = 1.0
    c37[n_c], lo[n_c], hi[n_c] = 0.0, 0.0, 0.0
    for k in range(n_q):
        z0[k] = 0.0
    if null_rows_infeasible(a, y37, lo, hi, tols[LP_MARGIN]):
        # the last LP's duals prove (37) infeasible (where no contact is squeezable, the rounds' always
        # do unless c_row >= 0): as solving it would find, without the pivots
        st37 = INFEASIBLE
        for j in range(n_c + 1):
            x37[j] = np.nan
    else:
        warm_start_same_matrix(ws)
        st37 = lp_solve(c37, a, z0, z0, lo, hi, x37, y37, z37, ws)
    for j in range(n_c):  # within the simplex's primal tolerance of its bounds: on them (NaN stays NaN)
        c_null[j] = min(max(x37[j], lo[j]), hi[j]) if st37 == OPTIMAL else x37[j]
    if st37 == OPTIMAL:
        objective = 0.0
        for j in range(n_c):
            objective += c_null[j]
        if abs(objective) <= tols[POSITIVE]:
            objective = 0.0
    elif st37 == INFEASIBLE:
        objective = np.nan
    else:
        return st37, np.nan, np.nan
    flags[FLAG_FORM_CLOSURE] = closed
    flags[FLAG_EQUILIBRIUM] = in_eq
    flags[FLAG_LP_FEASIBLE] = st37 == OPTIMAL
    flags[FLAG_STRONG] = (not closed) and in_eq and any_squeeze and covered
    return OPTIMAL, objective, d


@jit
def two_stage_measure(w: FloatArray, support: BoolArray, a_norm: FloatArray, h_norm: FloatArray, box: bool,
                      c_out: FloatArray) -> tuple[int, float]:
    """Stage 2 of the quantitative strong-force-closure test: ``max d  s.t.  W c = 0,
    c_i >= d (i in support),  c >= 0`` and the normalisation (28): the box ``c <= 1`` or the
    rows ``A c >= h`` (:func:`measure_lp`); ``(status, d)`` with the optimal c in ``c_out``."""
    n_c = w.shape[1]
    for j in range(n_c):
        c_out[j] = 0.0
    if not support.any():
        return OPTIMAL, 0.0
    if box and n_c > LARGE_N_C and support.all():  # c >= d >= 0 on every contact: the form-closure LP
        return box_measure(w, closure_workspace(w.shape[0], n_c), c_out)
    st, x = lp_solve_new(*measure_lp(w, support, a_norm, h_norm, box, True))
    if st != OPTIMAL:
        return st, np.nan
    for j in range(n_c):
        c_out[j] = x[j]
    return OPTIMAL, max(0.0, x[n_c])


@jit
def max_null_intensities(w: FloatArray, out: FloatArray) -> int:
    """The paper's brute force after Table II: for each contact i, ``max c_i  s.t.  W c = 0,
    0 <= c <= 1`` into ``out``; the status (one workspace for the whole family)."""
    n_q, n_c = w.shape
    ws = workspace(n_q, n_c)
    wc, zero, lo, hi, cost, x, y, z = null_box_lp(w)
    for i in range(n_c):
        cost[i] = -1.0
        if i:
            warm_start_same_matrix(ws)  # the last contact's basis: only the cost changed
        st = lp_solve(cost, wc, zero, zero, lo, hi, x, y, z, ws)
        cost[i] = 0.0
        if st != OPTIMAL:
            return st
        out[i] = max(0.0, x[i])
    return OPTIMAL


@jit
def strong_force_single(w: FloatArray, g: FloatArray, force_scale: float, tols: FloatArray, c_row: FloatArray,
                        support: BoolArray, c_null: FloatArray, flags: BoolArray) -> tuple[int, float, float]:
    """:func:`strong_force_one` with its own workspace and scratch."""
    n_q, n_c = w.shape
    return strong_force_one(w, g, force_scale, tols, closure_workspace(n_q, n_c), closure_scratch(n_q, n_c), c_row,
                            support, c_null, flags)


@jit
def form_closure_single(w: FloatArray, tols: FloatArray, always_solve: bool, c_null: FloatArray
                        ) -> tuple[int, bool, float, int]:
    """:func:`form_closure_box` (measure only) with its own workspace."""
    n_q, n_c = w.shape
    support = np.empty(n_c, dtype=np.bool_)
    return form_closure_box(w, tols, closure_workspace(n_q, n_c), support, False, always_solve,
                            c_null)


@jit
def form_closure_record(w: FloatArray, length: float, tols: FloatArray, ws: tuple[Any, ...], support: BoolArray,
                        c_null: FloatArray) -> tuple[int, bool, float]:
    """One grasp of :func:`form_closure_batch` from its *physical* W: normalise
    (:func:`quasigrasp.core.scaling.scale_problem`; ``length <= 0``: matrix form), then
    :func:`form_closure_box`; ``(status, closed, d)`` with d = 0 without closure."""
    n_q, n_c = w.shape
    wn = np.empty((n_q, n_c))
    rows = np.empty(n_q)
    scale_problem(w, np.zeros(n_q), np.zeros(0), length, tols[NO_LENGTH], wn, np.empty(n_q), np.empty(0), rows)
    st, closed, d, _ = form_closure_box(wn, tols, ws, support, False, False, c_null)
    return st, closed, d if closed else 0.0


@jit(parallel=True)
def form_closure_batch(w: FloatArray, length: FloatArray, tols: FloatArray, nchunks: int, status: NDArray[np.int8],
                       closed: BoolArray, measure: FloatArray) -> None:
    """:func:`form_closure_record` for a stack of physical W, ``prange`` over chunks."""
    _, n_q, n_c = w.shape
    for ch in prange(nchunks):
        ws = closure_workspace(n_q, n_c)
        support = np.empty(n_c, dtype=np.bool_)
        c_null = np.empty(n_c)
        form_closure_chunk(w, length, tols, ch, nchunks, ws, support, c_null, status, closed, measure)


@jit
def form_closure_chunk(w: FloatArray, length: FloatArray, tols: FloatArray, first: int, step: int,
                       ws: tuple[Any, ...], support: BoolArray, c_null: FloatArray, status: NDArray[np.int8],
                       closed: BoolArray, measure: FloatArray) -> None:
    """The grasps ``first, first + step, ...`` of :func:`form_closure_batch` in one workspace, every
    array borrowed (as :func:`strong_force_chunk`)."""
    nb = w.shape[0]
    w, length, tols, support, c_null = borrowed(w), borrowed(length), borrowed(tols), borrowed(support), \
        borrowed(c_null)
    status, closed, measure = borrowed(status), borrowed(closed), borrowed(measure)
    ws = (borrowed(ws[0]), borrowed(ws[1]))
    for i in range(first, nb, step):
        status[i], closed[i], measure[i] = form_closure_record(w[i], length[i], tols, ws, support, c_null)


@jit
def strong_force_record(w: FloatArray, g: FloatArray, length: float, tols: FloatArray, ws: tuple[Any, ...],
                        scratch: tuple[Any, ...], c_row: FloatArray, support: BoolArray, c_null: FloatArray,
                        flags: BoolArray) -> tuple[int, float, float]:
    """One grasp of :func:`strong_force_batch` from its *physical* W and g: normalise (into the
    first three arrays of ``scratch``, :func:`closure_scratch`), then :func:`strong_force_one`;
    ``(status, objective, d)``, the flags in ``flags``."""
    wn, gn, rows = scratch[0], scratch[1], scratch[2]
    _, force, _ = scale_problem(w, g, g[:0], length, tols[NO_LENGTH], wn, gn, rows[:0], rows)  # (no b)
    return strong_force_one(wn, gn, force, tols, ws, scratch, c_row, support, c_null, flags)


@jit(parallel=True)
def strong_force_batch(w: FloatArray, g: FloatArray, length: FloatArray, tols: FloatArray, nchunks: int,
                       status: NDArray[np.int8], sfc: BoolArray, objective: FloatArray, closed: BoolArray,
                       measure: FloatArray) -> None:
    """:func:`strong_force_record` for a stack of physical grasps, ``prange`` over chunks; form
    closure and its measure too (as :func:`form_closure_batch` gives them)."""
    _, n_q, n_c = w.shape
    for ch in prange(nchunks):
        ws = closure_workspace(n_q, n_c)
        scratch = closure_scratch(n_q, n_c)
        support = np.empty(n_c, dtype=np.bool_)
        c_row = np.empty(n_c)
        c_null = np.empty(n_c)
        flags = np.empty(4, dtype=np.bool_)
        strong_force_chunk(w, g, length, tols, ch, nchunks, ws, scratch, c_row, support, c_null, flags, status, sfc,
                           objective, closed, measure)


@jit
def strong_force_chunk(w: FloatArray, g: FloatArray, length: FloatArray, tols: FloatArray, first: int, step: int,
                       ws: tuple[Any, ...], scratch: tuple[Any, ...], c_row: FloatArray, support: BoolArray,
                       c_null: FloatArray, flags: BoolArray, status: NDArray[np.int8], sfc: BoolArray,
                       objective: FloatArray, closed: BoolArray, measure: FloatArray) -> None:
    """The grasps ``first, first + step, ...`` of :func:`strong_force_batch` in one workspace, every
    array borrowed (:func:`quasigrasp.core.jit.borrowed`: no reference counts per grasp; they are
    this call's arguments, alive until it returns)."""
    nb = w.shape[0]
    w, g, length, tols = borrowed(w), borrowed(g), borrowed(length), borrowed(tols)
    c_row, support, c_null, flags = borrowed(c_row), borrowed(support), borrowed(c_null), borrowed(flags)
    status, sfc, objective = borrowed(status), borrowed(sfc), borrowed(objective)
    closed, measure = borrowed(closed), borrowed(measure)
    ws = (borrowed(ws[0]), borrowed(ws[1]))
    s0, s1, s2, s3, s4, s5, s6, s7, s8 = scratch
    scratch = (borrowed(s0), borrowed(s1), borrowed(s2), borrowed(s3), borrowed(s4), borrowed(s5), borrowed(s6),
               borrowed(s7), borrowed(s8))
    for i in range(first, nb, step):
        st, o, d = strong_force_record(w[i], g[i], length[i], tols, ws, scratch, c_row, support, c_null, flags)
        status[i] = st
        sfc[i] = flags[FLAG_STRONG]
        objective[i] = o
        closed[i] = flags[FLAG_FORM_CLOSURE]
        measure[i] = d


def warm_up() -> None:
    """Compile (or load) the closure entry points on a tiny grasp."""
    w = np.array([[0.0, 0.0, 1.0, -1.0], [1.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 1.0, 0.0]])
    g = np.array([0.0, -1.0, 0.0])
    tols = DEFAULT_TOLERANCES.as_array()
    form_closure_single(w, tols, True, np.empty(4))
    two_stage_measure(w, np.ones(4, dtype=np.bool_), np.zeros((0, 4)), np.zeros(0), True, np.empty(4))
    max_null_intensities(w, np.empty(4))
    squeezable_single(w, DEFAULT_TOLERANCES.positive, np.empty(4, dtype=np.bool_))
    form_closure_rows(w, -np.eye(4), -np.ones(4), tols, np.empty(4))
    unprevented_twist(w, tols, np.empty(3))
    strong_force_single(w, g, 1.0, tols, np.empty(4), np.empty(4, dtype=np.bool_), np.empty(4),
                        np.empty(4, dtype=np.bool_))
    form_closure_batch(w[None], np.zeros(1), tols, 1, np.empty(1, dtype=np.int8), np.empty(1, dtype=np.bool_),
                       np.empty(1))
    strong_force_batch(w[None], g[None], np.zeros(1), tols, 1, np.empty(1, dtype=np.int8),
                       np.empty(1, dtype=np.bool_), np.empty(1), np.empty(1, dtype=np.bool_), np.empty(1))
