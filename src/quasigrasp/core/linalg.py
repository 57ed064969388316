"""Dense linear algebra of the core: rank, null spaces, least squares, NNLS, least distance.

Written in the subset of Python that numba compiles (see :mod:`.jit`); only numba's SVD of
its LAPACK wrappers is used (each wrapper costs seconds of compilation).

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

__all__ = ["interpreted", "least_distance", "least_norm_on_face", "lstsq_min_norm", "nnls", "null_space_basis",
           "numerical_rank"]

FloatArray = NDArray[np.float64]
_EPS = float(np.finfo(np.float64).eps)


@jit
def numerical_rank(a: FloatArray, rtol: float) -> int:
    """Rank by SVD: singular values above ``rtol * sigma_max`` (0 for an empty or zero matrix)."""
    if a.shape[0] == 0 or a.shape[1] == 0:
        return 0
    s = np.linalg.svd(np.ascontiguousarray(a), full_matrices=False)[1]
    if s[0] == 0.0:
        return 0
    r = 0
    for v in s:
        if v > rtol * s[0]:
            r += 1
    return r


@jit
def null_space_basis(a: FloatArray, rtol: float) -> FloatArray:
    """Orthonormal basis (columns) of the null space of ``a`` (identity when ``a`` has no rows)."""
    rows, cols = a.shape
    if rows == 0:
        return np.eye(cols)
    if cols == 0:
        return np.zeros((0, 0))
    _, s, vt = np.linalg.svd(np.ascontiguousarray(a), full_matrices=True)
    r = 0
    if s.size and s[0] > 0.0:
        for v in s:
            if v > rtol * s[0]:
                r += 1
    return np.ascontiguousarray(vt[r:].T)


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
    """Least-norm least-squares solution of ``a x = b`` by SVD, singular values below
    ``cutoff * sigma_max`` dropped (``cutoff <= 0``: numpy's ``lstsq`` default,
    ``eps * max(m, n)``)."""
    m, n = a.shape
    x = np.zeros(n)
    if m == 0 or n == 0:
        return x
    u, s, vt = np.linalg.svd(np.ascontiguousarray(a), full_matrices=False)
    cut = (cutoff if cutoff > 0.0 else _EPS * max(m, n)) * s[0]
    for r in range(s.size):
        if s[r] > cut:
            f = 0.0
            for i in range(m):
                f += u[i, r] * b[i]
            f /= s[r]
            for j in range(n):
                x[j] += vt[r, j] * f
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
    rb = matmul(r_factor, basis)
    uu, ss, vt = np.linalg.svd(rb, full_matrices=False)
    c0 = rmatvec(uu, matvec(r_factor, x0))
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
