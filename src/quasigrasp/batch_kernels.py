"""Batch analysis of many grasps of one shape, the whole pipeline compiled with numba.

For B grasps with the same ``n_q`` (3 planar, 6 spatial) and ``n_c``, given as stacked
physical arrays ``W`` (B, n_q, n_c), ``g`` (B, n_q) and ``b`` (B, n_c):

* :func:`predict_motion_batch` - the velocity formulation (13), (3') and the status of
  :func:`quasigrasp.motion.velocity.predict_motion` (Theorems 2, 4, 5), per grasp;
* :func:`form_closure_batch` - the form-closure test and measure d of (25)–(28) with the box;
* :func:`strong_force_closure_batch` - Theorem 3 and the objective of the LP (37)–(39);
* :func:`normalize_arrays` - the normalisation of :meth:`quasigrasp.grasp.Grasp.normalized`
  (matrix form), vectorised over the batch.

Every grasp is normalised exactly as ``Grasp.normalized()`` does, then one compiled loop
(numba, ``prange`` over chunks of grasps, one LP workspace per chunk) runs per grasp the LP
with the dense simplex of :mod:`quasigrasp.lp._simplex`, the tight set T (slack tolerance
``feasibility * (1 + |W^T| |q| + |b|)``), the positive duals P (``c_i > positive``), the SVD
rank of W_T, the auxiliary cone LP on Z = T \\ P (``max 1^T s  s.t.  W_P^T d = 0,
W_Z^T d - s = 0, 0 <= s <= 1``) and, for indeterminate grasps, the least-norm optimal q_dot
(null space of W_P^T by SVD, then a least-distance program by Lawson & Hanson's NNLS, as
:func:`quasigrasp.motion.least_norm.least_norm_on_face` does, with SVDs for its least
squares). The answers are those of the reference functions with HiGHS; a grasp on which
the compiled path meets numerical trouble (simplex iteration limit or singular basis, failed
least-distance step) gets status 9 in the kernel and is then analysed by the reference
function in Python (``MotionBatch.fallback``).

Motion status codes (:data:`MOTION_STATUS_NAMES`): ``0`` first_order_stable,
``1`` indeterminate, ``2`` unstable, ``3`` infeasible, ``9`` numerical trouble (only left in
the result when the reference fallback failed too).

The kernels compile lazily on their first call (or load from numba's on-disk cache,
``cache=True``); :func:`warm_up` does it ahead of time. They are closures over a hash of
:mod:`quasigrasp.lp._simplex`'s source: numba's cache only watches the file of the cached
function, and the hash in the closure makes an edit of the simplex invalidate it too.

>>> import numpy as np
>>> W = np.array([[[0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, -0.5]]])  # floor + wall
>>> r = predict_motion_batch(W, np.array([[-0.5, -1.0, -0.5]]), np.zeros((1, 3)))
>>> int(r.status[0]), r.contact_forces[0].round(6).tolist()
(0, [0.25, 0.75, 0.5])
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .lp import _simplex
from .lp._simplex import HAVE_NUMBA, INFEASIBLE, OPTIMAL, UNBOUNDED, _core, njit
from .normalization import NormalizedArrays, normalize_arrays
from .tolerances import DEFAULT_TOLERANCES, Tolerances
from .validation import MAX_MAGNITUDE, GraspInputError

try:  # pragma: no cover - depends on the environment
    import numba
    from numba import prange
except ImportError:  # pragma: no cover
    numba = None
    prange = range

__all__ = [
    "FIRST_ORDER_STABLE",
    "INDETERMINATE",
    "INFEASIBLE_MOTION",
    "MOTION_STATUS_NAMES",
    "NUMERICAL_TROUBLE",
    "UNSTABLE",
    "MotionBatch",
    "NormalizedArrays",
    "form_closure_batch",
    "normalize_arrays",
    "predict_motion_batch",
    "strong_force_closure_batch",
    "warm_up",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

FIRST_ORDER_STABLE = 0
INDETERMINATE = 1
UNSTABLE = 2
INFEASIBLE_MOTION = 3
NUMERICAL_TROUBLE = 9
MOTION_STATUS_NAMES: dict[int, str] = {
    FIRST_ORDER_STABLE: "first_order_stable",
    INDETERMINATE: "indeterminate",
    UNSTABLE: "unstable",
    INFEASIBLE_MOTION: "infeasible",
    NUMERICAL_TROUBLE: "numerical_trouble",
}
_CODE_OF = {name: code for code, name in MOTION_STATUS_NAMES.items()}

_BLAND_AFTER = 20  # as quasigrasp.lp.fast.DEFAULT_BLAND_AFTER
_EPS = float(np.finfo(np.float64).eps)



# ---------------------------------------------------------------------------- small dense helpers
@njit
def _workspace(m_max: int, n_max: int) -> tuple[Any, ...]:
    """LP workspace of :func:`quasigrasp.lp._simplex._core` for up to m_max rows, n_max columns."""
    nt = m_max + n_max
    return (np.empty(m_max, dtype=np.int64), np.empty(nt, dtype=np.int64), np.empty(nt), np.empty(nt),
            np.empty(nt), np.empty(nt), np.empty((m_max, m_max)), np.empty((m_max, 2 * m_max)),
            np.empty(m_max), np.empty(m_max), np.empty(m_max), np.empty(m_max), np.empty((n_max, m_max)))


@njit
def _solve(c: FloatArray, A: FloatArray, rl: FloatArray, ru: FloatArray, cl: FloatArray, cu: FloatArray,
           x: FloatArray, y: FloatArray, z: FloatArray, ws: tuple[Any, ...]) -> int:
    """One LP ``min c^T x, rl <= A x <= ru, cl <= x <= cu`` by the dense simplex; its status code."""
    head, state, lo, up, val, cost, binv, work, cb, yy, alpha, rhs, at = ws
    m, n = A.shape
    nt = m + n
    st, _ = _core(c, A, rl, ru, cl, cu, x, y, z, head[:m], state[:nt], lo[:nt], up[:nt], val[:nt],
                  cost[:nt], binv[:m, :m], work[:m, : 2 * m], cb[:m], yy[:m], alpha[:m], rhs[:m],
                  at[:n, :m], 200 + 50 * (m + n), _BLAND_AFTER)
    return st


@njit
def _rank(a: FloatArray, rtol: float) -> int:
    """numerical_rank: singular values above ``rtol * sigma_max``."""
    if a.shape[0] == 0 or a.shape[1] == 0:
        return 0
    s = np.linalg.svd(a, full_matrices=False)[1]
    if s[0] == 0.0:
        return 0
    r = 0
    for v in s:
        if v > rtol * s[0]:
            r += 1
    return r


@njit
def _null_space(a: FloatArray, rtol: float) -> FloatArray:
    """Orthonormal basis (columns) of the null space of ``a`` (rows >= 1), as grasp.null_space."""
    _, s, vt = np.linalg.svd(a, full_matrices=True)
    r = 0
    if s.size and s[0] > 0.0:
        for v in s:
            if v > rtol * s[0]:
                r += 1
    return np.ascontiguousarray(vt[r:].T)


@njit
def _matvec(a: FloatArray, v: FloatArray) -> FloatArray:
    out = np.zeros(a.shape[0])
    for i in range(a.shape[0]):
        s = 0.0
        for j in range(a.shape[1]):
            s += a[i, j] * v[j]
        out[i] = s
    return out


@njit
def _rmatvec(a: FloatArray, v: FloatArray) -> FloatArray:
    """a^T v."""
    out = np.zeros(a.shape[1])
    for i in range(a.shape[0]):
        vi = v[i]
        for j in range(a.shape[1]):
            out[j] += a[i, j] * vi
    return out


@njit
def _matmul(a: FloatArray, b: FloatArray) -> FloatArray:
    out = np.zeros((a.shape[0], b.shape[1]))
    for i in range(a.shape[0]):
        for k in range(a.shape[1]):
            f = a[i, k]
            if f != 0.0:
                for j in range(b.shape[1]):
                    out[i, j] += f * b[k, j]
    return out


@njit
def _lstsq(a: FloatArray, b: FloatArray) -> FloatArray:
    """Least-norm least-squares solution of ``a x = b`` by SVD (as numpy's lstsq, rcond=None:
    singular values below ``eps * max(m, n) * sigma_max`` are dropped). Only the SVD of numba's
    linear algebra is used in these kernels: each LAPACK wrapper costs seconds of compilation."""
    m, n = a.shape
    x = np.zeros(n)
    if m == 0 or n == 0:
        return x
    u, s, vt = np.linalg.svd(a, full_matrices=False)
    cut = _EPS * max(m, n) * s[0]
    for r in range(s.size):
        if s[r] > cut:
            f = 0.0
            for i in range(m):
                f += u[i, r] * b[i]
            f /= s[r]
            for j in range(n):
                x[j] += vt[r, j] * f
    return x


@njit
def _nnls(a: FloatArray, b: FloatArray, limit: int) -> tuple[FloatArray, bool]:
    """``argmin ||a x - b||, x >= 0`` (Lawson & Hanson, as quasigrasp.motion.least_norm.nnls)."""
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
    w = _rmatvec(a, b - _matvec(a, x))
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
            sol = _lstsq(sub, b)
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
        w = _rmatvec(a, b - _matvec(a, x))
    return x, True


@njit
def _least_distance(e: FloatArray, f: FloatArray) -> tuple[FloatArray, bool]:
    """``argmin ||w||  s.t.  e w >= f`` through NNLS (least_norm.least_distance_point)."""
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
    u, ok = _nnls(mat, rhs, 50 * (k + m + 1))
    if not ok:
        return np.zeros(k), False
    r = _matvec(mat, u) - rhs
    if abs(r[k]) < 1e-12:
        return np.zeros(k), False
    return -r[:k] / r[k] * scale, True


@njit
def _least_norm_on_face(a_eq: FloatArray, b_eq: FloatArray, a_in: FloatArray, b_in: FloatArray,
                        rdiag: FloatArray, rtol: float) -> tuple[FloatArray, bool]:
    """``argmin ||diag(rdiag) x||  s.t.  a_eq x = b_eq, a_in x >= b_in`` (least_norm_on_face)."""
    n = rdiag.size
    if a_eq.shape[0]:
        x0 = _lstsq(a_eq, b_eq)
        basis = _null_space(a_eq, rtol)
    else:
        x0 = np.zeros(n)
        basis = np.eye(n)
    k = basis.shape[1]
    if k == 0:
        ax = _matvec(a_in, x0)
        for i in range(a_in.shape[0]):
            if ax[i] < b_in[i] - 1e-7 * (1.0 + abs(b_in[i])):
                return x0, False
        return x0, True
    # ||R x|| = ||R x0 + R N z||; R N = U S V^T (full column rank, N orthonormal): with
    # w = S V^T z + U^T R x0 =: S V^T z + c0 the program is  min ||w||  s.t.  G w >= h
    rb = np.empty((n, k))
    for i in range(n):
        for j in range(k):
            rb[i, j] = rdiag[i] * basis[i, j]
    uu, ss, vt = np.linalg.svd(rb, full_matrices=False)
    c0 = _rmatvec(uu, rdiag * x0)
    u_inv = np.empty((k, k))  # V S^-1: z = u_inv (w - c0)
    for i in range(k):
        for j in range(k):
            u_inv[i, j] = vt[j, i] / ss[j]
    gm = _matmul(_matmul(a_in, basis), u_inv)
    h = b_in - _matvec(a_in, x0) + _matvec(gm, c0)
    wv, ok = _least_distance(gm, h)
    if not ok:
        return x0, False
    return x0 + _matvec(basis, _matvec(u_inv, wv - c0)), True


# ---------------------------------------------------------------------------- per-grasp analyses
@njit
def _motion_one(w: FloatArray, g: FloatArray, b: FloatArray, rdiag: FloatArray, tol_rank: float,
                tol_feas: float, tol_pos: float, tol_opt: float, ws: tuple[Any, ...],
                x_out: FloatArray, x_lp: FloatArray, c_out: FloatArray, maint: BoolArray) -> int:
    """Velocity formulation (13), (3') of one normalised grasp and its status (see velocity.py).

    Solved through its dual, the force formulation (15), (5), (6): ``min -b^T c  s.t.
    W c = -g, c >= 0`` has n_q rows instead of n_c (the paper's own choice, and the reason its
    time grows linearly in n_c); q_dot is minus the row duals (``-b = W^T y + z``, ``z >= 0``
    gives ``W^T (-y) >= b``). Force formulation infeasible: the velocity formulation is
    unbounded (unstable) unless (3') itself is infeasible, which the Farkas LP
    ``max b^T c  s.t.  W c = 0, 0 <= c <= 1`` decides; force formulation unbounded: (3') is
    infeasible. The reference :func:`~quasigrasp.motion.velocity.predict_motion` solves the
    velocity formulation itself, so the tests compare two formulations.
    """
    n_q, n_c = w.shape
    a = np.empty((n_c, n_q))
    for i in range(n_c):
        for k in range(n_q):
            a[i, k] = w[k, i]
    cost = -b
    rhs = -g
    cl = np.zeros(n_c)
    cu = np.full(n_c, np.inf)
    c_lp = np.empty(n_c)
    y_rows = np.empty(n_q)
    z_cols = np.empty(n_c)
    st = _solve(cost, w, rhs, rhs, cl, cu, c_lp, y_rows, z_cols, ws)
    if st == UNBOUNDED:
        return 3
    if st == INFEASIBLE:
        zero = np.zeros(n_q)
        ones = np.ones(n_c)
        st2 = _solve(cost, w, zero, zero, cl, ones, c_lp, y_rows, z_cols, ws)
        if st2 != OPTIMAL:
            return 9
        crush = 0.0
        for i in range(n_c):
            crush += b[i] * c_lp[i]
        return 3 if crush > tol_pos else 2
    if st != OPTIMAL:
        return 9
    x = np.empty(n_q)
    for k in range(n_q):
        x[k] = -y_rows[k]
    yr = c_lp
    tight = np.empty(n_c, dtype=np.bool_)
    pos = np.empty(n_c, dtype=np.bool_)
    n_t = 0
    n_p = 0
    n_z = 0
    for i in range(n_c):
        y = max(yr[i], 0.0)
        c_out[i] = y
        s = 0.0
        sa = 0.0
        for k in range(n_q):
            s += a[i, k] * x[k]
            sa += abs(a[i, k]) * abs(x[k])
        tight[i] = s - b[i] <= tol_feas * (1.0 + sa + abs(b[i]))
        pos[i] = y > tol_pos
        if tight[i] or pos[i]:
            n_t += 1
        if pos[i]:
            n_p += 1
        elif tight[i]:
            n_z += 1
    for k in range(n_q):
        x_lp[k] = x[k]
    a_t = np.empty((n_t, n_q))
    a_p = np.empty((n_p, n_q))
    a_z = np.empty((n_z, n_q))
    it = 0
    ip = 0
    iz = 0
    for i in range(n_c):
        if tight[i] or pos[i]:
            a_t[it] = a[i]
            it += 1
        if pos[i]:
            a_p[ip] = a[i]
            ip += 1
        elif tight[i]:
            a_z[iz] = a[i]
            iz += 1
    unique = False
    if _rank(a_t, tol_rank) == n_q:
        if n_z == 0:
            unique = True
        else:
            # cone {d : W_P^T d = 0, W_Z^T d >= 0} trivial?  max 1^T s, W_P^T d = 0, W_Z^T d - s = 0, 0 <= s <= 1
            rows = n_p + n_z
            nv = n_q + n_z
            ac = np.zeros((rows, nv))
            for i in range(n_p):
                for k in range(n_q):
                    ac[i, k] = a_p[i, k]
            for i in range(n_z):
                for k in range(n_q):
                    ac[n_p + i, k] = a_z[i, k]
                ac[n_p + i, n_q + i] = -1.0
            cc = np.zeros(nv)
            lo = np.full(nv, -np.inf)
            hi = np.full(nv, np.inf)
            for i in range(n_z):
                cc[n_q + i] = -1.0
                lo[n_q + i] = 0.0
                hi[n_q + i] = 1.0
            zr = np.zeros(rows)
            xc = np.empty(nv)
            yc = np.empty(rows)
            zc = np.empty(nv)
            stc = _solve(cc, ac, zr, zr, lo, hi, xc, yc, zc, ws)
            if stc != OPTIMAL:
                return 9
            total = 0.0
            for i in range(n_z):
                total += xc[n_q + i]
            unique = total <= tol_opt
    if unique:
        status = 0
        for k in range(n_q):
            x_out[k] = x[k]
    else:
        status = 1
        n_n = n_c - n_p
        a_n = np.empty((n_n, n_q))
        b_p = np.empty(n_p)
        b_n = np.empty(n_n)
        ip = 0
        inn = 0
        for i in range(n_c):
            if pos[i]:
                b_p[ip] = b[i]
                ip += 1
            else:
                a_n[inn] = a[i]
                b_n[inn] = b[i]
                inn += 1
        xr, ok = _least_norm_on_face(a_p, b_p, a_n, b_n, rdiag, tol_rank)
        if not ok:
            return 9
        for k in range(n_q):
            x_out[k] = xr[k]
    for i in range(n_c):
        s = 0.0
        sa = 0.0
        for k in range(n_q):
            s += a[i, k] * x_out[k]
            sa += abs(a[i, k]) * abs(x_out[k])
        maint[i] = s - b[i] <= tol_feas * (1.0 + sa + abs(b[i]))
    return status


@njit
def _squeezable(w: FloatArray, tol_pos: float, ws: tuple[Any, ...], support: BoolArray, max_rounds: int) -> int:
    """The contacts some c >= 0 with ``W c = 0`` makes positive (the largest support), into
    ``support``; the status (0 optimal, else trouble).

    The reference (:func:`quasigrasp.closure.squeezable_contacts`) solves one LP with n_q + n_c
    rows; here a sequence of LPs with only the n_q rows ``W c = 0`` does it: maximise the sum
    of the intensities not yet known to be squeezable, ``0 <= c <= 1``; every positive one is
    added; stop when that maximum is 0. Each round adds at least one contact, and typically
    one or two rounds suffice, each far cheaper than the big LP. With ``max_rounds`` the
    support may be incomplete (a quick test: nothing found means no contact is squeezable).
    """
    n_q, n_c = w.shape
    for j in range(n_c):
        support[j] = False
    zero = np.zeros(n_q)
    lo = np.zeros(n_c)
    hi = np.ones(n_c)
    cost = np.empty(n_c)
    x = np.empty(n_c)
    y = np.empty(n_q)
    z = np.empty(n_c)
    wc = np.ascontiguousarray(w)
    for _ in range(min(max_rounds, n_c + 1)):
        remaining = 0
        for j in range(n_c):
            cost[j] = 0.0 if support[j] else -1.0
            remaining += 0 if support[j] else 1
        if remaining == 0:
            return OPTIMAL
        st = _solve(cost, wc, zero, zero, lo, hi, x, y, z, ws)
        if st != OPTIMAL:
            return st
        added = 0
        for j in range(n_c):
            if not support[j] and x[j] > tol_pos:
                support[j] = True
                added += 1
        if added == 0:
            return OPTIMAL
    return OPTIMAL


@njit
def _form_closure_one(w: FloatArray, tol_rank: float, tol_pos: float, ws: tuple[Any, ...],
                      support: BoolArray, complete: bool) -> tuple[int, bool, float]:
    """LP (25)–(28) with the box -1 <= c <= 1, and the rank check; (status, closed, measure).

    Form closure needs every contact squeezable (some null vector positive on it, hence one
    positive on all) and rank n_q. ``complete``: also find the whole squeezable support
    (strong force closure needs it) and skip the measure LP when it is not every contact.
    """
    n_q, n_c = w.shape
    if complete:
        st = _squeezable(w, tol_pos, ws, support, n_c + 1)
        if st != OPTIMAL:
            return st, False, np.nan
    if _rank(np.ascontiguousarray(w), tol_rank) < n_q:
        return OPTIMAL, False, 0.0
    if complete:
        for j in range(n_c):
            if not support[j]:
                return OPTIMAL, False, 0.0
    # The LP (25)-(28) with the box has n_q + n_c rows. With c = (r 1 + v) / (1 + r) it is
    # the same as  max r  s.t.  W v + (W 1) r = 0,  0 <= v <= 1,  r >= 0  (n_q rows only):
    # c_i >= r / (1 + r) = d and c_i <= 1 exactly when v is in the box, and d = r / (1 + r)
    # grows with r; W 1 = 0 (r unbounded) is d = 1. The reference solves the LP as printed.
    nv = n_c + 1
    a = np.empty((n_q, nv))
    for i in range(n_q):
        s = 0.0
        for j in range(n_c):
            a[i, j] = w[i, j]
            s += w[i, j]
        a[i, n_c] = s
    zero = np.zeros(n_q)
    cost = np.zeros(nv)
    cost[n_c] = -1.0
    cl = np.zeros(nv)
    cu = np.ones(nv)
    cu[n_c] = np.inf
    x = np.empty(nv)
    y = np.empty(n_q)
    z = np.empty(nv)
    st = _solve(cost, a, zero, zero, cl, cu, x, y, z, ws)
    if st == UNBOUNDED:
        d = 1.0
    elif st != OPTIMAL:
        return st, False, np.nan
    else:
        r = max(0.0, x[n_c])
        d = r / (1.0 + r)
    closed = d > tol_pos
    return st, closed, d if closed else 0.0


@njit
def _strong_force_one(w: FloatArray, g: FloatArray, force_scale: float, tol_rank: float, tol_feas: float,
                      tol_pos: float, ws: tuple[Any, ...]) -> tuple[int, bool, float]:
    """Theorem 3 and the LP (37) of one normalised grasp; (status 0 or 9, sfc, objective).

    As strong_force.py: the LP (37) takes c_row in the units of the grasp (``F c_row``).
    """
    n_q, n_c = w.shape
    support = np.empty(n_c, dtype=np.bool_)  # filled by _form_closure_one: the squeezable contacts
    st, closed, _ = _form_closure_one(w, tol_rank, tol_pos, ws, support, True)
    if st != OPTIMAL:
        return 9, False, np.nan
    # c_row = -pinv(W) g (numpy's pinv: singular values above 1e-15 sigma_max)
    u, s, vt = np.linalg.svd(np.ascontiguousarray(w), full_matrices=False)
    c_row = np.zeros(n_c)
    for r in range(s.size):
        if s[r] > 1e-15 * s[0]:
            ug = 0.0
            for k in range(n_q):
                ug += u[k, r] * g[k]
            f = ug / s[r]
            for j in range(n_c):
                c_row[j] -= vt[r, j] * f
    residual = 0.0
    for k in range(n_q):
        v = g[k]
        for j in range(n_c):
            v += w[k, j] * c_row[j]
        residual = max(residual, abs(v))
    in_eq = residual <= max(tol_feas, 1e-7)
    any_squeeze = False
    covered = True
    for j in range(n_c):
        sq = support[j]
        any_squeeze = any_squeeze or sq
        if c_row[j] < -tol_pos and not sq:
            covered = False
    # LP (37): max 1^T c_null, W c_null = 0, max(0, -F c_row) <= c_null <= 1
    c37 = np.full(n_c, -1.0)
    lo = np.empty(n_c)
    for j in range(n_c):
        lo[j] = max(0.0, -force_scale * c_row[j])
    hi = np.ones(n_c)
    z0 = np.zeros(n_q)
    x37 = np.empty(n_c)
    y37 = np.empty(n_q)
    z37 = np.empty(n_c)
    st37 = _solve(c37, np.ascontiguousarray(w), z0, z0, lo, hi, x37, y37, z37, ws)
    if st37 == OPTIMAL:
        objective = 0.0
        for j in range(n_c):
            objective += x37[j]
        if abs(objective) <= tol_pos:
            objective = 0.0
    elif st37 == INFEASIBLE:
        objective = np.nan
    else:
        return 9, False, np.nan
    sfc = (not closed) and in_eq and any_squeeze and covered
    return 0, sfc, objective


def _simplex_stamp() -> int:
    """Hash of the simplex kernels' source: part of the cache key of the batch kernels."""
    try:
        data = Path(_simplex.__file__).read_bytes()
    except OSError:  # pragma: no cover
        data = b""
    return int(hashlib.sha256(data).hexdigest()[:15], 16)


def _build(stamp: int) -> tuple[Any, Any, Any]:
    """The three batch kernels (closures over ``stamp``, see the module docstring)."""

    @njit(cache=True, parallel=True)
    def motion_kernel(w: FloatArray, g: FloatArray, b: FloatArray, rdiag: FloatArray, tols: FloatArray,
                      nchunks: int, status: NDArray[np.int8], x_out: FloatArray, x_lp: FloatArray,
                      c_out: FloatArray, maint: BoolArray) -> int:
        nb, n_q, n_c = w.shape
        for ch in prange(nchunks):
            ws = _workspace(n_c + n_q + 1, 2 * n_c + n_q + 1)
            for i in range(ch, nb, nchunks):
                status[i] = _motion_one(w[i], g[i], b[i], rdiag[i], tols[0], tols[1], tols[2], tols[3], ws,
                                        x_out[i], x_lp[i], c_out[i], maint[i])
        return stamp

    @njit(cache=True, parallel=True)
    def form_kernel(w: FloatArray, tols: FloatArray, nchunks: int, status: NDArray[np.int8],
                    closed: BoolArray, measure: FloatArray) -> int:
        nb, n_q, n_c = w.shape
        for ch in prange(nchunks):
            ws = _workspace(n_c + n_q + 1, 2 * n_c + n_q + 1)
            support = np.empty(n_c, dtype=np.bool_)
            for i in range(ch, nb, nchunks):
                st, cl, d = _form_closure_one(w[i], tols[0], tols[2], ws, support, False)
                status[i] = 0 if st == OPTIMAL else 9
                closed[i] = cl
                measure[i] = d
        return stamp

    @njit(cache=True, parallel=True)
    def strong_kernel(w: FloatArray, g: FloatArray, force: FloatArray, tols: FloatArray, nchunks: int,
                      status: NDArray[np.int8], sfc: BoolArray, objective: FloatArray) -> int:
        nb, n_q, n_c = w.shape
        for ch in prange(nchunks):
            ws = _workspace(n_c + n_q + 1, 2 * n_c + n_q + 1)
            for i in range(ch, nb, nchunks):
                st, s, o = _strong_force_one(w[i], g[i], force[i], tols[0], tols[1], tols[2], ws)
                status[i] = st
                sfc[i] = s
                objective[i] = o
        return stamp

    return motion_kernel, form_kernel, strong_kernel


_KERNELS: tuple[Any, Any, Any] | None = None


def _kernels() -> tuple[Any, Any, Any]:
    global _KERNELS
    if _KERNELS is None:
        _KERNELS = _build(_simplex_stamp())
    return _KERNELS


# ---------------------------------------------------------------------------- Python API
def _tol_array(tol: Tolerances) -> FloatArray:
    return np.array([tol.rank, tol.feasibility, tol.positive, tol.optimality])


def _nchunks(nb: int) -> int:
    threads = numba.get_num_threads() if numba is not None else 1
    return max(1, min(nb, 1 if threads == 1 else 8 * threads))


def _array(value: ArrayLike, field: str) -> FloatArray:
    """A real float array (any shape) or GraspInputError naming ``field``."""
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError, OverflowError):
        raise GraspInputError(field, "expected a rectangular array of numbers") from None
    if arr.dtype == object or arr.dtype.kind not in "biuf":
        kind = "complex numbers" if arr.dtype.kind == "c" else "not a rectangular array of real numbers"
        raise GraspInputError(field, f"expected real numbers, got {kind}")
    arr = arr.astype(np.float64)
    if not np.all(np.isfinite(arr)):
        raise GraspInputError(field, "contains non-finite numbers")
    if arr.size and float(np.abs(arr).max()) > MAX_MAGNITUDE:
        raise GraspInputError(field, f"contains a number of magnitude above {MAX_MAGNITUDE:g}")
    return arr


def _length_scales(length_scale: ArrayLike | None, nb: int) -> FloatArray | None:
    if length_scale is None:
        return None
    ls = _array(length_scale, "length_scale")
    if ls.ndim == 0:
        ls = np.full(nb, float(ls))
    if ls.shape != (nb,):
        raise GraspInputError("length_scale", f"expected shape ({nb},), got {ls.shape}")
    if np.any(ls <= 0.0):
        raise GraspInputError("length_scale", "every length scale must be positive")
    return ls


def _check(W: ArrayLike, g: ArrayLike | None, b: ArrayLike | None, need_g: bool, need_b: bool
           ) -> tuple[FloatArray, FloatArray, FloatArray]:
    w = _array(W, "W")
    if w.ndim != 3 or w.shape[1] not in (3, 6) or w.shape[2] < 1:
        raise GraspInputError("W", f"expected shape (B, 3 or 6, n_c >= 1), got {w.shape}")
    nb, n_q, n_c = w.shape
    gv = np.zeros((nb, n_q)) if g is None else _array(g, "g")
    bv = np.zeros((nb, n_c)) if b is None else _array(b, "b")
    if need_g and gv.shape != (nb, n_q):
        raise GraspInputError("g", f"expected shape ({nb}, {n_q}), got {gv.shape}")
    if need_b and bv.shape != (nb, n_c):
        raise GraspInputError("b", f"expected shape ({nb}, {n_c}), got {bv.shape}")
    nf = 2 if n_q == 3 else 3
    zero = np.linalg.norm(w[:, :nf], axis=1) == 0.0
    if zero.any():
        k, i = np.argwhere(zero)[0]
        raise GraspInputError(f"W[{k}]", f"column {i} has a zero force part (zero normal)")
    return w, gv, bv


def _c(a: FloatArray) -> FloatArray:
    return np.ascontiguousarray(a, dtype=np.float64)


@dataclass(frozen=True)
class MotionBatch:
    """Answers of :func:`predict_motion_batch`, one row per grasp (physical units).

    ``status`` codes of :data:`MOTION_STATUS_NAMES`; ``object_velocity`` q_dot (the unique
    optimum for first_order_stable, the least-norm optimal q_dot ``argmin ||D^-1 q_dot||`` -
    the Euclidean norm of the physical twist - for indeterminate; NaN otherwise);
    ``contact_forces`` an optimal dual c_n of (3') (NaN unless 0 or 1); ``maintained`` the
    contacts whose constraint (3') is tight at that q_dot; ``power_residual``
    ``|(-g^T q_dot) - b^T c_n| / (1 + |g|^T |q_dot| + |b|^T |c_n|)`` (duality theorem);
    ``lp_velocity`` the LP vertex; ``fallback`` the grasps analysed by the reference
    :func:`~quasigrasp.motion.velocity.predict_motion` after numerical trouble.
    """

    status: NDArray[np.int8]
    object_velocity: FloatArray
    contact_forces: FloatArray
    maintained: BoolArray
    power_residual: FloatArray
    lp_velocity: FloatArray
    fallback: BoolArray

    def status_names(self) -> list[str]:
        """The statuses as the strings of :class:`~quasigrasp.motion.velocity.MotionStatus`."""
        return [MOTION_STATUS_NAMES[int(s)] for s in self.status]

    def __len__(self) -> int:
        return int(self.status.shape[0])


def _physical_twists(x: FloatArray, norm: NormalizedArrays) -> FloatArray:
    """NormalizedGrasp.twist_to_physical, row by row."""
    out = norm.row_scale * x
    big = np.maximum(1.0, np.nanmax(np.abs(out), axis=1, initial=0.0))
    out = np.where(np.abs(out) < 1e-14 * big[:, None], 0.0, out)
    return norm.velocity_scale[:, None] * out + 0.0


def _reference_motion(w: FloatArray, g: FloatArray, b: FloatArray, tol: Tolerances) -> Any:
    from .grasp import Grasp
    from .motion.velocity import predict_motion

    return predict_motion(Grasp.from_matrices(w, g, b, tolerances=tol), engine="highs", tie_break="norm")


def predict_motion_batch(
    W: ArrayLike, g: ArrayLike, b: ArrayLike | None = None, *, engine: str = "fast",
    tolerances: Tolerances = DEFAULT_TOLERANCES, length_scale: ArrayLike | None = None,
) -> MotionBatch:
    """Motion prediction (13), (3'), (15), (5), (6) for B grasps of one shape.

    ``W`` (B, n_q, n_c) wrench matrices, ``g`` (B, n_q) external wrenches, ``b`` (B, n_c)
    hand normal velocities J_n theta_dot (default 0), all physical. The status of each grasp
    is that of :func:`quasigrasp.motion.velocity.predict_motion` (Theorems 2, 4, 5; decided
    as there, independent of the order of the contacts); ``engine="fast"`` runs the compiled
    pipeline, ``engine="highs"`` the reference function grasp by grasp (for comparison).
    Without mass matrices the indeterminate tie-break is the least Euclidean norm.
    ``length_scale`` (B,) gives each grasp's characteristic length L (as
    ``Grasp.normalized()`` takes it from contact points); default: from W (matrix form).
    """
    w, gv, bv = _check(W, g, b, True, True)
    nb, n_q, n_c = w.shape
    norm = normalize_arrays(w, gv, bv, length_scale=_length_scales(length_scale, nb))
    status = np.full(nb, NUMERICAL_TROUBLE, dtype=np.int8)
    x = np.full((nb, n_q), np.nan)
    x_lp = np.full((nb, n_q), np.nan)
    c = np.full((nb, n_c), np.nan)
    maint = np.zeros((nb, n_c), dtype=np.bool_)
    if engine not in ("fast", "highs"):
        raise GraspInputError("engine", f"expected 'fast' or 'highs', got {engine!r}")
    if engine == "fast" and HAVE_NUMBA and nb:
        motion_kernel = _kernels()[0]
        rdiag = _c(norm.velocity_scale[:, None] * norm.row_scale)
        motion_kernel(_c(norm.wrench_matrix), _c(norm.external_wrench), _c(norm.hand_normal_velocity), rdiag,
                      _tol_array(tolerances), _nchunks(nb), status, x, x_lp, c, maint)
    ok = status <= INDETERMINATE
    q_dot = np.full((nb, n_q), np.nan)
    q_lp = np.full((nb, n_q), np.nan)
    forces = np.full((nb, n_c), np.nan)
    q_dot[ok] = _physical_twists(x[ok], _subset(norm, ok))
    q_lp[ok] = _physical_twists(x_lp[ok], _subset(norm, ok))
    forces[ok] = norm.force_scale[ok, None] * c[ok] + 0.0
    maint[~ok] = False
    fallback = status == NUMERICAL_TROUBLE
    for i in np.flatnonzero(fallback):
        try:
            ref = _reference_motion(w[i], gv[i], bv[i], tolerances)
        except RuntimeError:  # the reference failed as well: leave status 9
            continue
        status[i] = _CODE_OF[ref.status.value]
        if ref.object_velocity is not None:
            q_dot[i] = ref.object_velocity
            q_lp[i] = ref.lp_velocity
            forces[i] = ref.contact_forces
            maint[i] = [m == "maintained" for m in ref.contact_modes]
    ok = status <= INDETERMINATE
    with np.errstate(invalid="ignore"):
        power = -np.einsum("bi,bi->b", gv, q_dot)
        hand_power = np.einsum("bi,bi->b", bv, forces)
        scale = 1.0 + np.einsum("bi,bi->b", np.abs(gv), np.abs(q_dot)) + np.einsum("bi,bi->b", np.abs(bv),
                                                                                     np.abs(forces))
        residual = np.where(ok, np.abs(power - hand_power) / scale, np.nan)
    return MotionBatch(status, q_dot, forces, maint, residual, q_lp, fallback)


def _subset(norm: NormalizedArrays, mask: BoolArray) -> NormalizedArrays:
    return NormalizedArrays(*(a[mask] for a in norm))


def form_closure_batch(W: ArrayLike, *, tolerances: Tolerances = DEFAULT_TOLERANCES,
                       length_scale: ArrayLike | None = None) -> tuple[BoolArray, FloatArray]:
    """Form closure (25)–(28), default box -1 <= c <= 1, for B grasps: ``(form_closure, d)``.

    As :func:`quasigrasp.closure.form.form_closure`: closure iff the normalised W has full
    row rank and the LP's d exceeds ``tolerances.positive``; ``d`` is the measure (0
    without form closure). Numerical trouble in the kernel falls back to the reference.

    >>> import math
    >>> a = 1.2
    >>> W = [[[0, 0, 1, -math.cos(a)], [1, 1, 0, -math.sin(a)], [-1, 0, 1.75, 0]]]
    >>> fc, d = form_closure_batch(W)
    >>> bool(fc[0]), round(float(d[0]), 3)
    (True, 0.298)
    """
    w, _, _ = _check(W, None, None, False, False)
    nb, n_q, _ = w.shape
    norm = normalize_arrays(w, length_scale=_length_scales(length_scale, w.shape[0]))
    status = np.full(nb, NUMERICAL_TROUBLE, dtype=np.int8)
    closed = np.zeros(nb, dtype=np.bool_)
    measure = np.full(nb, np.nan)
    if HAVE_NUMBA and nb:
        _kernels()[1](_c(norm.wrench_matrix), _tol_array(tolerances), _nchunks(nb), status, closed, measure)
    if (status != 0).any():
        from .closure.form import form_closure
        from .grasp import Grasp

        for i in np.flatnonzero(status != 0):
            r = form_closure(Grasp.from_matrices(w[i], np.zeros(n_q), tolerances=tolerances))
            closed[i], measure[i] = r.form_closure, r.measure
    return closed, measure


def strong_force_closure_batch(W: ArrayLike, g: ArrayLike, *, tolerances: Tolerances = DEFAULT_TOLERANCES,
                               length_scale: ArrayLike | None = None) -> tuple[BoolArray, FloatArray]:
    """Strong force closure (Theorem 3) and the LP (37)–(39)'s objective for B grasps.

    As :func:`quasigrasp.closure.strong_force.strong_force_closure` with the default box:
    ``sfc`` iff no form closure, equilibrium (``W c_row = -g``, ``c_row = -W^+ g``), and the
    largest-support nonnegative null vector of W is positive wherever c_row is negative;
    ``objective`` is ``max 1^T c_null`` (NaN when the box makes the printed LP infeasible).

    >>> W = [[[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, 0.4]]]   # Table II, a = 0.4
    >>> sfc, obj = strong_force_closure_batch(W, [[0, -1, 0]])
    >>> bool(sfc[0]), round(float(obj[0]), 6)
    (True, 2.0)
    """
    w, gv, _ = _check(W, g, None, True, False)
    nb = w.shape[0]
    norm = normalize_arrays(w, gv, length_scale=_length_scales(length_scale, w.shape[0]))
    status = np.full(nb, NUMERICAL_TROUBLE, dtype=np.int8)
    sfc = np.zeros(nb, dtype=np.bool_)
    objective = np.full(nb, np.nan)
    if HAVE_NUMBA and nb:
        _kernels()[2](_c(norm.wrench_matrix), _c(norm.external_wrench), _c(norm.force_scale), _tol_array(tolerances),
                      _nchunks(nb), status, sfc, objective)
    if (status != 0).any():
        from .closure.strong_force import strong_force_closure
        from .grasp import Grasp

        for i in np.flatnonzero(status != 0):
            r = strong_force_closure(Grasp.from_matrices(w[i], gv[i], tolerances=tolerances), per_contact=False)
            sfc[i], objective[i] = r.strong_force_closure, r.objective
    return sfc, objective


def warm_up() -> None:
    """Compile (or load from numba's on-disk cache) the batch kernels on tiny grasps."""
    if not HAVE_NUMBA:
        return
    w = np.array([[[0.0, 0.0, 1.0, -1.0], [1.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 1.0, 0.0]]])
    predict_motion_batch(w, np.array([[0.0, -1.0, 0.0]]), np.zeros((1, 4)))
    form_closure_batch(w)
    strong_force_closure_batch(w, np.array([[0.0, -1.0, 0.0]]))
