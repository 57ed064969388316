"""Dense linear algebra of the core: rank, null spaces, least squares, NNLS, least distance.

Written in the subset of Python that numba compiles (see :mod:`.jit`), without LAPACK: the
SVD is the one-sided Jacobi method of :func:`svd_rows` (a LAPACK call through numba
costs more than the whole rank test of a grasp, and each wrapper seconds of compilation).

* :func:`svd_rows` - the one-sided Jacobi SVD the others use;
* :func:`numerical_rank` - singular values above ``rtol * sigma_max``;
* :func:`null_space_basis` - an orthonormal basis of the null space;
* :func:`lstsq_min_norm` - the least-norm least-squares solution (numpy's ``lstsq`` cut-off);
* :func:`nnls` - ``argmin ||A x - b||, x >= 0`` (Lawson & Hanson, *Solving Least Squares
  Problems*, ch. 23), written here because ``import scipy.optimize`` alone costs 0.56 s;
* :func:`least_distance` - ``argmin ||w||  s.t.  E w >= f`` through NNLS (ch. 23);
* :func:`least_norm_on_face` - ``argmin ||R x||  s.t.  A_eq x = b_eq,  A_in x >= b_in``: the
  tie-break of an indeterminate velocity (least kinetic energy with ``R^T R`` the mass
  matrix, or least norm), for any square nonsingular ``R``.

>>> import numpy as np
>>> int(interpreted(numerical_rank)(np.array([[1.0, 2.0], [2.0, 4.0]]), 1e-9))
1
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .jit import interpreted, jit

__all__ = [
    "apply_reflection",
    "conditioning_class",
    "full_column_rank_lstsq",
    "full_rank_min_norm",
    "full_rank_min_norm_into",
    "full_rank_proved",
    "full_rank_solve",
    "gram_full_rank_proved",
    "interpreted",
    "least_distance",
    "least_norm_on_face",
    "lower_factor",
    "lower_proved",
    "lstsq_min_norm",
    "nnls",
    "null_space_basis",
    "numerical_rank",
    "proved_by_inverse",
    "reflect_rows_into",
    "row_norms",
    "rows_full_rank_proved",
    "rows_into",
    "svd_rows",
    "tall_min_norm",
    "transposed",
    "zero_force_column",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
_EPS = float(np.finfo(np.float64).eps)


def svd_rows_lapack(x: FloatArray, vt: FloatArray) -> FloatArray:
    """:func:`svd_rows` by LAPACK (numpy's SVD): what the interpreted core calls, where a
    Python loop would cost a hundred times more.

    >>> s = svd_rows_lapack(np.array([[3.0, 0.0, 0.0], [0.0, 4.0, 0.0]]), np.empty((2, 2)))
    >>> sorted(s.tolist())
    [3.0, 4.0]
    """
    k = x.shape[0]
    if k == 0:
        return np.zeros(0)
    # x^T = U S V^T: x^T v_j = s_j u_j; V (k x k) needs full matrices only when x^T is wide (m < k),
    # and a full U would be m x m for the m contacts of a wide W
    _, s, vh = np.linalg.svd(x.T, full_matrices=x.shape[1] < k)
    vt[:, :] = vh
    out = np.zeros(k)
    out[: s.size] = s
    return out


@jit(library=svd_rows_lapack)
def svd_rows(x: FloatArray, vt: FloatArray) -> FloatArray:
    """The singular values of ``x`` (k x m, not changed), and into ``vt`` (k x k) the orthogonal
    matrix whose rows make ``vt x`` have mutually orthogonal rows of norms ``s`` (returned
    unsorted, row j of ``vt`` with ``s[j]``). For ``x = A^T``: ``A v_j = s_j u_j`` with
    ``v_j = vt[j]``, an SVD of A.

    Rows longer than their count (m > k) are first reduced to a k x k lower-triangular factor
    with the same Gram matrix by Householder reflections; then the one-sided Jacobi method
    (Hestenes) rotates pairs of rows until they are orthogonal to ``eps * m`` relative (rows
    below ``eps`` of the whole matrix count as zero). Written here, not taken from LAPACK,
    because numba's LAPACK SVD costs about 3 us a call on the 3 x n and 6 x n matrices of a
    grasp, several times this (``benchmarks/per_call.py``).

    >>> s = interpreted(svd_rows)(np.array([[3.0, 0.0, 0.0], [0.0, 4.0, 0.0]]), np.empty((2, 2)))
    >>> sorted(s.tolist())
    [3.0, 4.0]
    """
    k, m = x.shape
    y = lower_factor(x) if m > k else x.copy()
    n = y.shape[1]
    for r in range(k):
        for i in range(k):
            vt[r, i] = 1.0 if r == i else 0.0
    total = 0.0
    for r in range(k):
        for i in range(n):
            total += y[r, i] * y[r, i]
    floor = (_EPS * _EPS) * total
    tol = _EPS * max(m, 1)
    for _sweep in range(60):
        rotated = False
        for p in range(k - 1):
            for q in range(p + 1, k):
                alpha = 0.0
                beta = 0.0
                gamma = 0.0
                for i in range(n):
                    yp = y[p, i]
                    yq = y[q, i]
                    alpha += yp * yp
                    beta += yq * yq
                    gamma += yp * yq
                if gamma == 0.0 or alpha <= floor or beta <= floor or abs(gamma) <= tol * np.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                if abs(zeta) > 1e150:  # zeta * zeta would overflow: t = 1 / (2 zeta) to first order
                    t = 0.5 / zeta
                else:
                    t = (1.0 if zeta >= 0.0 else -1.0) / (abs(zeta) + np.sqrt(1.0 + zeta * zeta))
                c = 1.0 / np.sqrt(1.0 + t * t)
                s = c * t
                for i in range(n):
                    yp = y[p, i]
                    yq = y[q, i]
                    y[p, i] = c * yp - s * yq
                    y[q, i] = s * yp + c * yq
                for i in range(k):
                    vp = vt[p, i]
                    vq = vt[q, i]
                    vt[p, i] = c * vp - s * vq
                    vt[q, i] = s * vp + c * vq
        if not rotated:
            break
    return row_norms(y)


@jit(inline=True)
def reflect_rows_into(x: FloatArray, work: FloatArray, vecs: FloatArray, betas: FloatArray) -> None:
    """Householder reflections from the right, ``x H_1 .. H_k = [L 0]``, for a wide ``x`` (k x m,
    m > k): ``work`` (k x m) receives ``x H_1 .. H_k``, whose first k columns hold L in their lower
    triangle (the entries above it are roundoff, not L); ``H_j = I - betas[j] v v^T`` with v the
    first ``m - j`` entries of ``vecs[j]`` on the coordinates ``j ..`` (``betas[j] = 0``: no
    reflection). So ``x = [L 0] H_k .. H_1``, and L has the singular values of x."""
    k, m = x.shape
    for r in range(k):
        for i in range(m):
            work[r, i] = x[r, i]
    for j in range(k):
        betas[j] = 0.0
        norm = 0.0
        for i in range(j, m):
            norm += work[j, i] * work[j, i]
        norm = np.sqrt(norm)
        if norm == 0.0:
            continue
        alpha = -norm if work[j, j] >= 0.0 else norm
        size = m - j
        for i in range(size):
            vecs[j, i] = work[j, j + i]
        vecs[j, 0] -= alpha
        vv = 0.0
        for i in range(size):
            vv += vecs[j, i] * vecs[j, i]
        if vv == 0.0:
            continue
        beta = 2.0 / vv
        betas[j] = beta
        for r in range(j, k):
            f = 0.0
            for i in range(size):
                f += work[r, j + i] * vecs[j, i]
            f *= beta
            for i in range(size):
                work[r, j + i] -= f * vecs[j, i]


@jit(inline=True)
def apply_reflection(vecs: FloatArray, betas: FloatArray, j: int, v: FloatArray) -> None:
    """``v <- H_j v`` for a reflection of :func:`reflect_rows_into` (``H_j = I - betas[j] u u^T``,
    u the first ``v.size - j`` entries of ``vecs[j]`` on the coordinates ``j ..``)."""
    beta = betas[j]
    if beta == 0.0:
        return
    size = v.size - j
    f = 0.0
    for i in range(size):
        f += vecs[j, i] * v[j + i]
    f *= beta
    for i in range(size):
        v[j + i] -= f * vecs[j, i]


@jit(inline=True)
def lower_factor(x: FloatArray) -> FloatArray:
    """The k x k lower-triangular L with ``L L^T = x x^T`` for a wide ``x`` (k x m, m > k), by
    Householder reflections from the right: ``x = [L 0] H_k .. H_1`` (:func:`reflect_rows_into`;
    :func:`svd_rows` starts from it; its singular values are those of ``x``).

    >>> x = np.array([[1.0, 0.0, 1.0], [0.0, 2.0, 0.0]])
    >>> low = interpreted(lower_factor)(x)
    >>> bool(np.allclose(low @ low.T, x @ x.T)), float(low[0, 1])
    (True, 0.0)
    """
    k, m = x.shape
    work = np.empty((k, m))
    reflect_rows_into(x, work, np.empty((k, m)), np.empty(k))
    y = np.zeros((k, k))
    for r in range(k):
        for i in range(r + 1):
            y[r, i] = work[r, i]
    return y


@jit(inline=True)
def lower_proved(low: FloatArray, k: int, rtol: float, inv: FloatArray) -> bool:
    """Is the lower triangle of ``low[:k, :k]`` (a triangular L; the entries above it are ignored)
    proved to have every singular value above ``rtol * sigma_max``? The test of
    :func:`full_rank_proved`, ``||L||_F ||L^-1||_F < 1 / (2 rtol)``, with ``L^-1`` (into the lower
    triangle of ``inv``) by substitution: no pivoting, a sixth of the Gauss-Jordan elimination's
    work, and as accurate (relative error about ``k cond eps`` either way, far inside the factor 2).

    >>> bool(interpreted(lower_proved)(np.array([[2.0, 0.0], [1.0, 1.0]]), 2, 1e-9, np.empty((2, 2))))
    True
    """
    norm_a = 0.0
    for i in range(k):
        if low[i, i] == 0.0:
            return False
        for t in range(i + 1):
            norm_a += low[i, t] * low[i, t]
    norm_inv = 0.0
    for j in range(k):
        inv[j, j] = 1.0 / low[j, j]
        norm_inv += inv[j, j] * inv[j, j]
        for i in range(j + 1, k):
            s = 0.0
            for t in range(j, i):
                s += low[i, t] * inv[t, j]
            inv[i, j] = -s / low[i, i]
            norm_inv += inv[i, j] * inv[i, j]
    return np.sqrt(norm_a * norm_inv) * 2.0 * rtol < 1.0


def full_rank_min_norm_unproved(w: FloatArray, g: FloatArray, rtol: float, x: FloatArray, work: FloatArray,
                                vecs: FloatArray, betas: FloatArray, inv: FloatArray) -> bool:
    """:func:`full_rank_min_norm_into` interpreted: never proved, so LAPACK's SVD decides (as
    :func:`full_rank_proved_by_svd`)."""
    return False


@jit
def full_rank_min_norm(w: FloatArray, g: FloatArray, rtol: float, x: FloatArray) -> bool:
    """:func:`full_rank_min_norm_into` with buffers of its own (compiled; interpreted it is never
    proved: LAPACK decides)."""
    k, m = w.shape
    return full_rank_min_norm_into(w, g, rtol, x, np.empty((k, m)), np.empty((k, m)), np.empty(k), np.empty((k, k)))


@jit(library=full_rank_min_norm_unproved)
def full_rank_min_norm_into(w: FloatArray, g: FloatArray, rtol: float, x: FloatArray, work: FloatArray,
                            vecs: FloatArray, betas: FloatArray, inv: FloatArray) -> bool:
    """Is the wide W (k x m, k < m) proved to have full row rank, every singular value above
    ``rtol * sigma_max``, without an SVD? Then ``x = W^+ g`` and True.

    W's singular values are those of its triangular factor L (``W = [L 0] Q`` with Q orthogonal, by
    Householder reflections: :func:`reflect_rows_into`), and :func:`lower_proved` proves them above
    ``rtol * sigma_max`` from L and its inverse (a k x k substitution). Then nothing is cut off and
    ``W^+ g = Q^T [L^-1 g; 0]`` (the sum of :func:`wide_min_norm` over every singular value): the
    least-norm solution by the QR factorisation, backward stable (``W x = g`` to about ``eps cond``;
    tested against LAPACK). False means only "not proved": the SVD then decides, so the rank never
    depends on this shortcut. Interpreted, it is never proved (LAPACK's SVD is cheaper there than
    Python loops). The buffers (the batch's, allocated once a chunk): ``work`` and ``vecs`` k x m,
    ``betas`` k, ``inv`` k x k.
    """
    k, m = w.shape
    reflect_rows_into(w, work, vecs, betas)
    if not lower_proved(work, k, rtol, inv):
        return False
    for i in range(k):  # [L^-1 g; 0] by forward substitution
        s = g[i]
        for t in range(i):
            s -= work[i, t] * x[t]
        x[i] = s / work[i, i]
    for t in range(k, m):
        x[t] = 0.0
    for j in range(k - 1, -1, -1):  # Q^T = H_1 .. H_k, the last reflection first
        apply_reflection(vecs, betas, j, x)
    return True


def full_column_rank_lstsq_unproved(w: FloatArray, g: FloatArray, rtol: float, x: FloatArray) -> bool:
    """:func:`full_column_rank_lstsq` interpreted: never proved (LAPACK's SVD decides)."""
    return False


@jit(library=full_column_rank_lstsq_unproved)
def full_column_rank_lstsq(w: FloatArray, g: FloatArray, rtol: float, x: FloatArray) -> bool:
    """Is the tall W (k x m, k > m: fewer contacts than wrench components) proved to have full
    column rank, every singular value above ``rtol * sigma_max``, without an SVD? Then ``x = W^+ g``
    (its least-squares solution) and True. :func:`full_rank_min_norm_into` on ``W^T``:
    ``W^T = [L 0] Q`` (:func:`reflect_rows_into`), L proved by :func:`lower_proved`, and
    ``L^T x = (Q g)[:m]`` by back substitution. False means only "not proved" (the SVD decides);
    interpreted, never proved."""
    k, m = w.shape
    wt = transposed(w)
    work = np.empty((m, k))
    vecs = np.empty((m, k))
    betas = np.empty(m)
    reflect_rows_into(wt, work, vecs, betas)
    if not lower_proved(work, m, rtol, np.empty((m, m))):
        return False
    qg = g.copy()
    for j in range(m):  # Q g = H_m .. H_1 g, the first reflection first
        apply_reflection(vecs, betas, j, qg)
    for i in range(m - 1, -1, -1):  # L^T x = (Q g)[:m]
        s = qg[i]
        for t in range(i + 1, m):
            s -= work[t, i] * x[t]
        x[i] = s / work[i, i]
    return True


@jit
def row_norms(x: FloatArray) -> FloatArray:
    """The Euclidean norm of each row of ``x``."""
    out = np.empty(x.shape[0])
    for j in range(x.shape[0]):
        s = 0.0
        for i in range(x.shape[1]):
            s += x[j, i] * x[j, i]
        out[j] = np.sqrt(s)
    return out


def zero_force_column_numpy(w: FloatArray, nf: int) -> int:
    """:func:`zero_force_column` by numpy (what the interpreted core calls)."""
    zero = np.flatnonzero(~w[:, :nf].any(axis=1))
    return int(zero[0]) if zero.size else -1


@jit(library=zero_force_column_numpy)
def zero_force_column(w: FloatArray, nf: int) -> int:
    """The first column of a stack of wrench matrices ``w`` (B, n_q, n_c) whose force part (its first
    ``nf`` rows) is zero, as the flat index ``k * n_c + i`` of grasp k's column i (-1 if none): a
    zero normal, which the batch kernels refuse. One pass (numpy's ``any`` over an axis took
    several times as long).

    >>> w = np.ones((2, 3, 2)); w[1, :2, 1] = 0.0
    >>> interpreted(zero_force_column)(w, 2), zero_force_column_numpy(w, 2)
    (3, 3)
    """
    nb, _, n_c = w.shape
    for k in range(nb):
        for i in range(n_c):
            zero = True
            for r in range(nf):
                zero = zero and w[k, r, i] == 0.0
            if zero:
                return k * n_c + i
    return -1


@jit
def transposed(a: FloatArray) -> FloatArray:
    """A C-contiguous copy of ``a^T``."""
    m, n = a.shape
    out = np.empty((n, m))
    for i in range(m):
        for j in range(n):
            out[j, i] = a[i, j]
    return out


def full_rank_proved_by_svd(a: FloatArray, rtol: float) -> bool:
    """:func:`full_rank_proved` interpreted: never proved, so LAPACK's SVD decides (a Python
    elimination would cost more than the SVD it saves)."""
    return False


def full_rank_proved_by_svd_of_rows(w: FloatArray, mask: BoolArray, n: int, rtol: float) -> bool:
    """:func:`rows_full_rank_proved` interpreted: never proved (as :func:`full_rank_proved_by_svd`)."""
    return False


def full_rank_solve_unproved(a: FloatArray, b: FloatArray, rtol: float, x: FloatArray) -> bool:
    """:func:`full_rank_solve` interpreted: never proved (as :func:`full_rank_proved_by_svd`)."""
    return False


@jit(library=full_rank_solve_unproved)
def full_rank_solve(a: FloatArray, b: FloatArray, rtol: float, x: FloatArray) -> bool:
    """Is the square ``a`` proved to have full numerical rank (:func:`full_rank_proved`)? Then
    ``x = a^-1 b``, by the inverse the proof made (:func:`proved_by_inverse`), and True; False means
    only "not proved" (the SVD decides; interpreted, never proved)."""
    n = a.shape[0]
    work = np.empty((n, 2 * n))
    for i in range(n):
        for k in range(n):
            work[i, k] = a[i, k]
    if not proved_by_inverse(work, n, rtol):
        return False
    for i in range(n):
        s = 0.0
        for k in range(n):
            s += work[i, n + k] * b[k]
        x[i] = s
    return True


@jit(library=full_rank_proved_by_svd, inline=True)
def full_rank_proved(a: FloatArray, rtol: float) -> bool:
    """Is the square matrix ``a`` proved to have full numerical rank (every singular value above
    ``rtol * sigma_max``) without an SVD? ``cond_F = ||a||_F ||a^-1||_F`` bounds the condition
    number from both sides, ``cond_2 <= cond_F <= n cond_2``, so ``cond_F < 1 / (2 rtol)``
    proves ``sigma_min > rtol * sigma_max`` with a factor 2 to spare for the roundoff of the
    inverse (relative ``n cond eps``, below 1e-6 there). False means only "not proved": the
    SVD then decides, so the rank never depends on this shortcut. ``a^-1`` by Gauss-Jordan
    elimination with partial pivoting: a tenth of the Jacobi SVD's cost on a 3 x 3 matrix.

    >>> proved = interpreted(full_rank_proved)
    >>> bool(proved(np.eye(3), 1e-9)), bool(proved(np.diag([1.0, 1.0, 1e-10]), 1e-9))
    (True, False)
    """
    n = a.shape[0]
    work = np.empty((n, 2 * n))
    for i in range(n):
        for k in range(n):
            work[i, k] = a[i, k]
    return proved_by_inverse(work, n, rtol)


@jit(library=full_rank_proved_by_svd_of_rows, inline=True)
def rows_full_rank_proved(w: FloatArray, mask: BoolArray, n: int, rtol: float) -> bool:
    """:func:`full_rank_proved` of the n x n matrix whose rows are the columns of ``w`` in ``mask``
    (``W[:, mask]^T``, n of them), without making that matrix: its rows go straight into the
    elimination's buffer (the same numbers in the same order, so the same answer).

    >>> w = np.array([[1.0, 0.0, 2.0], [0.0, 0.0, 1.0]])
    >>> bool(interpreted(rows_full_rank_proved)(w, np.array([True, False, True]), 2, 1e-9))
    True
    """
    work = np.empty((n, 2 * n))
    rows_into(w, mask, work)
    return proved_by_inverse(work, n, rtol)


@jit(inline=True)
def rows_into(w: FloatArray, mask: BoolArray, out: FloatArray) -> int:
    """``W[:, mask]^T`` (the columns of ``w`` in ``mask``, as rows) into the first rows and columns
    of ``out``; their number."""
    n_q, n_c = w.shape
    r = 0
    for j in range(n_c):
        if mask[j]:
            for k in range(n_q):
                out[r, k] = w[k, j]
            r += 1
    return r


@jit(inline=True)
def proved_by_inverse(work: FloatArray, n: int, rtol: float) -> bool:
    """:func:`full_rank_proved`'s test in place: ``work`` (n x 2n) holds the square matrix in its
    left half, and its inverse, by Gauss-Jordan elimination with partial pivoting, replaces it
    (one buffer for the callers that build the matrix themselves: the Gram matrix of
    :func:`gram_full_rank_proved`)."""
    norm_a = 0.0
    for i in range(n):
        for k in range(n):
            v = work[i, k]
            work[i, n + k] = 0.0
            norm_a += v * v
        work[i, n + i] = 1.0
    for col in range(n):
        piv = col
        best = abs(work[col, col])
        for i in range(col + 1, n):
            if abs(work[i, col]) > best:
                best = abs(work[i, col])
                piv = i
        if best == 0.0:
            return False
        if piv != col:
            for k in range(2 * n):
                t = work[col, k]
                work[col, k] = work[piv, k]
                work[piv, k] = t
        inv = 1.0 / work[col, col]
        for k in range(2 * n):
            work[col, k] *= inv
        for i in range(n):
            if i != col:
                f = work[i, col]
                if f != 0.0:
                    for k in range(2 * n):
                        work[i, k] -= f * work[col, k]
    norm_inv = 0.0
    for i in range(n):
        for k in range(n):
            norm_inv += work[i, n + k] * work[i, n + k]
    return np.sqrt(norm_a * norm_inv) * 2.0 * rtol < 1.0


@jit
def numerical_rank(a: FloatArray, rtol: float) -> int:
    """Rank: singular values above ``rtol * sigma_max`` (0 for an empty or zero matrix), by
    :func:`svd_rows` on the shorter side of ``a`` (a square matrix first by
    :func:`full_rank_proved`)."""
    m, n = a.shape
    if m == 0 or n == 0:
        return 0
    if m == n and full_rank_proved(a, rtol):
        return n
    k = min(m, n)
    return rank_of_singular_values(svd_rows(a if m <= n else transposed(a), np.empty((k, k))), rtol)


@jit(inline=True)
def rank_of_singular_values(s: FloatArray, rtol: float) -> int:
    """The number of singular values ``s`` above ``rtol`` times the largest (0 if all are 0):
    :func:`numerical_rank`'s rule."""
    top = 0.0
    for v in s:
        top = max(top, v)
    if top == 0.0:
        return 0
    r = 0
    for v in s:
        if v > rtol * top:
            r += 1
    return r


def gram_full_rank_unproved(a: FloatArray, rtol: float) -> bool:
    """:func:`gram_full_rank_proved` interpreted: never proved, so LAPACK's SVD decides (the Gram
    matrix in Python loops would cost more than the SVD it saves)."""
    return False


@jit(library=gram_full_rank_unproved, inline=True)
def gram_full_rank_proved(a: FloatArray, rtol: float) -> bool:
    """Is every singular value of ``a`` proved above ``rtol`` times the largest, without an SVD?
    The Cholesky factor L of the Gram matrix of the shorter side (``L L^T = a a^T``: the singular
    values of ``a``) proved by :func:`lower_proved`; False means only "not proved" (also where the
    factorisation breaks down). The Gram matrix's roundoff (up to ``k n eps`` relative to ``s_max^2``,
    k and n the shorter and the longer side) hides the singular values below about
    ``sqrt(k n eps) s_max``: an ``rtol`` that small is never proved (``rtol^2 <= 2 k n eps``; the
    motion core asks for 1e-6, which a 6-row W can have proved up to 375 columns).

    The interpreted core calls :func:`gram_full_rank_unproved` instead, which never proves
    (LAPACK's SVD then decides; :func:`conditioning_class` gives the same classes either way); its
    own body, run as Python, proves as the compiled one does:

    >>> bool(interpreted(gram_full_rank_proved)(np.eye(3), 1e-6)), gram_full_rank_unproved(np.eye(3), 1e-6)
    (True, False)
    """
    m, n = a.shape
    k = min(m, n)
    if rtol * rtol <= 2.0 * k * max(m, n) * _EPS:
        return False
    low = np.empty((k, k))  # the Gram matrix's lower triangle, then its Cholesky factor in place
    for i in range(k):
        for j in range(i + 1):
            s = 0.0
            if m <= n:
                for t in range(n):
                    s += a[i, t] * a[j, t]
            else:
                for t in range(m):
                    s += a[t, i] * a[t, j]
            low[i, j] = s
    for j in range(k):
        d = low[j, j]
        for t in range(j):
            d -= low[j, t] * low[j, t]
        if not d > 0.0:
            return False
        d = np.sqrt(d)
        low[j, j] = d
        for i in range(j + 1, k):
            s = low[i, j]
            for t in range(j):
                s -= low[i, t] * low[j, t]
            low[i, j] = s / d
    return lower_proved(low, k, rtol, np.empty((k, k)))


@jit
def conditioning_class(a: FloatArray, low: float, mid: float, high: float) -> tuple[int, FloatArray]:
    """Where the singular values of ``a`` lie, relative to the largest: ``(1, a)`` when one is in
    ``[mid, high)`` (ill-conditioned); else ``(2, a_r)`` when some are in ``(low, mid)``, with
    ``a_r`` the matrix without those components (the rank-deficient matrix the rank rule,
    ``mid``, already sees); else ``(0, a)`` (values at most ``low`` are exact zeros). Class 0 is
    first proved without an SVD (:func:`gram_full_rank_proved`: every singular value above
    ``high`` times the largest); otherwise :func:`svd_rows` decides.

    >>> cls = interpreted(conditioning_class)
    >>> [int(cls(np.diag([1.0, d, 1.0]), 1e-12, 1e-9, 1e-6)[0]) for d in (1.0, 1e-7, 1e-10, 0.0)]
    [0, 1, 2, 0]
    >>> cls(np.diag([1.0, 1e-10, 1.0]), 1e-12, 1e-9, 1e-6)[1].diagonal().tolist()
    [1.0, 0.0, 1.0]
    """
    m, n = a.shape
    k = min(m, n)
    if k == 0:
        return 0, a
    if gram_full_rank_proved(a, high):
        return 0, a
    vt = np.empty((k, k))
    sv = svd_rows(a if m <= n else transposed(a), vt)
    top = sv.max()
    small = False
    for v in sv:
        if mid * top <= v < high * top:
            return 1, a
        if low * top < v < mid * top:
            small = True
    if not small:
        return 0, a
    out = a.copy()
    for j in range(k):
        if low * top < sv[j] < mid * top:
            if m <= n:  # a = sum_j vt[j]^T (vt[j] a): drop the j-th term
                for t in range(n):
                    r = 0.0
                    for i in range(m):
                        r += vt[j, i] * a[i, t]
                    for i in range(m):
                        out[i, t] -= vt[j, i] * r
            else:  # a^T = sum_j vt[j]^T (vt[j] a^T): a = sum_j (a vt[j]^T) vt[j]
                for i in range(m):
                    r = 0.0
                    for t in range(n):
                        r += a[i, t] * vt[j, t]
                    for t in range(n):
                        out[i, t] -= r * vt[j, t]
    return 2, out


@jit
def null_space_basis(a: FloatArray, rtol: float) -> FloatArray:
    """Orthonormal basis (columns) of the null space of ``a`` (identity when ``a`` has no rows):
    the right singular vectors whose singular values are at most ``rtol * sigma_max``, each
    signed so that its largest entry is positive."""
    rows, cols = a.shape
    if rows == 0:
        return np.eye(cols)
    if cols == 0:
        return np.zeros((0, 0))
    vt = np.empty((cols, cols))
    s = svd_rows(transposed(a), vt)
    top = s.max()
    k = 0
    for j in range(cols):
        if not s[j] > rtol * top:
            k += 1
    out = np.empty((cols, k))
    k = 0
    for j in range(cols):
        if not s[j] > rtol * top:
            big = 0
            for i in range(cols):
                if abs(vt[j, i]) > abs(vt[j, big]):
                    big = i
            sign = 1.0 if vt[j, big] >= 0.0 else -1.0
            for i in range(cols):
                out[i, k] = sign * vt[j, i]
            k += 1
    return out


@jit
def matvec(a: FloatArray, v: FloatArray) -> FloatArray:
    """``a @ v``."""
    out = np.zeros(a.shape[0])
    for i in range(a.shape[0]):
        s = 0.0
        for j in range(a.shape[1]):
            s += a[i, j] * v[j]
        out[i] = s
    return out


@jit
def rmatvec(a: FloatArray, v: FloatArray) -> FloatArray:
    """``a^T @ v``."""
    out = np.zeros(a.shape[1])
    for i in range(a.shape[0]):
        vi = v[i]
        for j in range(a.shape[1]):
            out[j] += a[i, j] * vi
    return out


@jit
def matmul(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a @ b``."""
    out = np.zeros((a.shape[0], b.shape[1]))
    for i in range(a.shape[0]):
        for k in range(a.shape[1]):
            f = a[i, k]
            if f != 0.0:
                for j in range(b.shape[1]):
                    out[i, j] += f * b[k, j]
    return out


@jit
def lstsq_min_norm(a: FloatArray, b: FloatArray, cutoff: float) -> FloatArray:
    """Least-norm least-squares solution of ``a x = b`` through the SVD of
    :func:`svd_rows` on the shorter side of ``a`` (for a wide 3 x n_c W, an SVD of its 3 rows,
    not of n_c rows: a tenth of the cost), singular values at most ``cutoff * sigma_max``
    dropped (``cutoff <= 0``: numpy's ``lstsq`` default, ``eps * max(m, n)``)."""
    m, n = a.shape
    x = np.zeros(n)
    if m == 0 or n == 0:
        return x
    if m < n:  # wide (a grasp's W): the SVD of a's m rows
        vm = np.empty((m, m))
        return wide_min_norm(a, b, cutoff, svd_rows(a, vm), vm)
    vt = np.empty((n, n))
    return tall_min_norm(a, b, cutoff, svd_rows(transposed(a), vt), vt)


@jit
def tall_min_norm(a: FloatArray, b: FloatArray, cutoff: float, s: FloatArray, vt: FloatArray) -> FloatArray:
    """:func:`lstsq_min_norm` of a tall or square ``a`` (m >= n) given ``s = svd_rows(a^T, vt)``
    (``a v_j = s_j u_j``, ``v_j = vt[j]``): x is the sum over the kept j of
    ``v_j (v_j^T a^T b) / s_j^2``."""
    m, n = a.shape
    x = np.zeros(n)
    atb = rmatvec(a, b)
    cut = (cutoff if cutoff > 0.0 else _EPS * max(m, n)) * s.max()
    for j in range(n):
        if s[j] > cut:
            f = 0.0  # u_j^T b / s_j = v_j^T a^T b / s_j^2
            for i in range(n):
                f += vt[j, i] * atb[i]
            f /= s[j] * s[j]
            for i in range(n):
                x[i] += vt[j, i] * f
    return x


@jit
def wide_min_norm(a: FloatArray, b: FloatArray, cutoff: float, sm: FloatArray, vm: FloatArray) -> FloatArray:
    """:func:`lstsq_min_norm` of a wide ``a`` (m < n) given ``sm = svd_rows(a, vm)``: with
    ``a = V S U^T``, ``(vt a)[j] = s_j u_j^T``, x is the sum over the kept j of
    ``(vt a)[j] (v_j^T b) / s_j^2``."""
    m, n = a.shape
    x = np.zeros(n)
    top = 0.0
    for v in sm:
        top = max(top, v)
    cut = (cutoff if cutoff > 0.0 else _EPS * max(m, n)) * top
    for j in range(m):
        if sm[j] > cut:
            f = 0.0
            for i in range(m):
                f += vm[j, i] * b[i]
            f /= sm[j] * sm[j]
            for t in range(n):
                r = 0.0
                for i in range(m):
                    r += vm[j, i] * a[i, t]
                x[t] += r * f
    return x


@jit
def nnls(a: FloatArray, b: FloatArray, limit: int) -> tuple[FloatArray, bool]:
    """``argmin ||a x - b||  s.t.  x >= 0`` (Lawson & Hanson's active-set NNLS, ch. 23);
    ``(x, converged)``, at most ``limit`` outer iterations."""
    m, n = a.shape
    x = np.zeros(n)
    passive = np.zeros(n, dtype=np.bool_)
    norm1 = 0.0
    for j in range(n):
        s = 0.0
        for i in range(m):
            s += abs(a[i, j])
        norm1 = max(norm1, s)
    tol = 10.0 * _EPS * norm1 * max(m, n)
    w = rmatvec(a, b - matvec(a, x))
    it = 0
    inner = 0
    while it < limit:
        j = -1
        best = -np.inf
        for t in range(n):
            if not passive[t] and w[t] > best:
                best = w[t]
                j = t
        if j < 0 or best <= tol:
            break
        it += 1
        passive[j] = True
        while True:
            inner += 1
            if inner > 10 * limit:
                return x, False
            k = 0
            for t in range(n):
                if passive[t]:
                    k += 1
            idx = np.empty(k, dtype=np.int64)
            k = 0
            for t in range(n):
                if passive[t]:
                    idx[k] = t
                    k += 1
            sub = np.empty((m, k))
            for i in range(m):
                for q in range(k):
                    sub[i, q] = a[i, idx[q]]
            sol = lstsq_min_norm(sub, b, 0.0)
            zv = np.zeros(n)
            allpos = True
            for q in range(k):
                zv[idx[q]] = sol[q]
                if sol[q] <= tol:
                    allpos = False
            if allpos:
                x = zv
                break
            alpha = np.inf
            for q in range(k):
                t = idx[q]
                if zv[t] <= tol:
                    alpha = min(alpha, x[t] / (x[t] - zv[t]))
            x = x + alpha * (zv - x)
            anyp = False
            for t in range(n):
                if passive[t] and abs(x[t]) <= tol:
                    passive[t] = False
                if not passive[t]:
                    x[t] = 0.0
                else:
                    anyp = True
            if not anyp:
                break
        w = rmatvec(a, b - matvec(a, x))
    return x, True


@jit
def least_distance(e: FloatArray, f: FloatArray, degenerate: float) -> tuple[FloatArray, bool]:
    """``argmin ||w||  s.t.  e w >= f`` through NNLS (Lawson & Hanson ch. 23);
    ``(w, feasible)``: infeasible when the NNLS residual's last entry is below ``degenerate``."""
    m, k = e.shape
    allneg = True
    fmax = 0.0
    for i in range(m):
        if f[i] > 0.0:
            allneg = False
        fmax = max(fmax, abs(f[i]))
    if m == 0 or allneg:
        return np.zeros(k), True
    scale = max(1.0, fmax)
    mat = np.empty((k + 1, m))
    for i in range(m):
        for j in range(k):
            mat[j, i] = e[i, j]
        mat[k, i] = f[i] / scale
    rhs = np.zeros(k + 1)
    rhs[k] = 1.0
    u, ok = nnls(mat, rhs, 50 * (k + m + 1))
    if not ok:
        return np.zeros(k), False
    r = matvec(mat, u) - rhs
    if abs(r[k]) < degenerate:
        return np.zeros(k), False
    return -r[:k] / r[k] * scale, True


@jit
def least_norm_on_face(a_eq: FloatArray, b_eq: FloatArray, a_in: FloatArray, b_in: FloatArray,
                       r_factor: FloatArray, rtol: float, feasibility: float, degenerate: float
                       ) -> tuple[FloatArray, bool]:
    """``argmin ||R x||  s.t.  a_eq x = b_eq,  a_in x >= b_in``; ``(x, found)``.

    ``R`` (``r_factor``) is square and nonsingular (a Cholesky factor of the metric). The
    equalities are eliminated through a null-space basis N: ``x = x0 + N z``; with
    ``R N = U S V^T`` and ``w = S V^T z + U^T R x0`` the program becomes the least-distance
    program ``min ||w||  s.t.  G w >= h``. ``feasibility`` (relative) is how far an
    inequality may be violated when the face is a single point.
    """
    n = r_factor.shape[0]
    if a_eq.shape[0]:
        x0 = lstsq_min_norm(a_eq, b_eq, 0.0)
        basis = null_space_basis(a_eq, rtol)
    else:
        x0 = np.zeros(n)
        basis = np.eye(n)
    k = basis.shape[1]
    if k == 0:
        ax = matvec(a_in, x0)
        for i in range(a_in.shape[0]):
            if ax[i] < b_in[i] - feasibility * (1.0 + abs(b_in[i])):
                return x0, False
        return x0, True
    rb = matmul(r_factor, basis)  # R N = U S V^T (svd_rows): R N v_j = s_j u_j
    vt = np.empty((k, k))
    ss = svd_rows(transposed(rb), vt)
    t = rmatvec(rb, matvec(r_factor, x0))
    c0 = np.empty(k)  # U^T R x0: u_j^T R x0 = v_j^T (R N)^T R x0 / s_j
    for j in range(k):
        f = 0.0
        for i in range(k):
            f += vt[j, i] * t[i]
        c0[j] = f / ss[j]
    u_inv = np.empty((k, k))  # V S^-1: z = u_inv (w - c0)
    for i in range(k):
        for j in range(k):
            u_inv[i, j] = vt[j, i] / ss[j]
    gm = matmul(matmul(a_in, basis), u_inv)
    h = b_in - matvec(a_in, x0) + matvec(gm, c0)
    wv, ok = least_distance(gm, h, degenerate)
    if not ok:
        return x0, False
    return x0 + matvec(basis, matvec(u_inv, wv - c0)), True
