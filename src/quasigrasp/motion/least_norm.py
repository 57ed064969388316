"""Least-norm points of polyhedra: the tie-break for first-order indeterminate velocities.

The paper resolves a nonunique optimal q_dot by "an auxiliary ad hoc condition such as
minimizing the object's kinetic energy" (Section IV-B). The optimal face of the velocity
formulation is ``{x : A_eq x = b_eq, A_in x >= b_in}``; its point of least ``||R x||`` is a
least-distance program, solved exactly through NNLS (Lawson & Hanson, *Solving Least
Squares Problems*, ch. 23).

NNLS is written here (:func:`nnls`, Lawson & Hanson's active-set algorithm, ch. 23) rather
than taken from scipy because ``import scipy.optimize`` alone costs about 0.56 s on this
machine, more than the whole 0.5 s budget of ``quasigrasp analyze``; the tests compare it
with ``scipy.optimize.nnls``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..grasp import null_space

__all__ = ["least_distance_point", "least_norm_on_face", "nnls"]

FloatArray = NDArray[np.float64]


def nnls(a: FloatArray, b: FloatArray, max_iter: int | None = None) -> tuple[FloatArray, float]:
    """``argmin ||a x - b||  s.t.  x >= 0`` (Lawson & Hanson's NNLS); returns (x, residual norm).

    >>> x, r = nnls(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([1.0, -1.0]))
    >>> x.tolist(), round(r, 12)
    ([1.0, 0.0], 1.0)
    """
    m, n = a.shape
    x = np.zeros(n)
    passive = np.zeros(n, dtype=bool)
    limit = 3 * n + 10 if max_iter is None else max_iter
    tol = 10.0 * np.finfo(float).eps * np.linalg.norm(a, 1) * max(m, n)
    w = a.T @ (b - a @ x)
    it = 0
    while (~passive).any() and np.max(np.where(passive, -np.inf, w)) > tol and it < limit:
        it += 1
        j = int(np.argmax(np.where(passive, -np.inf, w)))
        passive[j] = True
        while True:
            z = np.zeros(n)
            z[passive] = np.linalg.lstsq(a[:, passive], b, rcond=None)[0]
            if np.all(z[passive] > tol):
                x = z
                break
            mask = passive & (z <= tol)
            alpha = np.min(x[mask] / (x[mask] - z[mask]))
            x = x + alpha * (z - x)
            passive &= ~(np.abs(x) <= tol)
            x[~passive] = 0.0
            if not passive.any():
                break
        w = a.T @ (b - a @ x)
    return x, float(np.linalg.norm(a @ x - b))


def least_distance_point(e: FloatArray, f: FloatArray) -> FloatArray | None:
    """``argmin ||w||  s.t.  E w >= f`` by NNLS; None when the constraints are infeasible.

    >>> least_distance_point(np.array([[1.0, 0.0]]), np.array([2.0]))
    array([2., 0.])
    """
    m, k = e.shape
    if m == 0 or np.all(f <= 0):
        return np.zeros(k)
    scale = max(1.0, float(np.abs(f).max()))
    mat = np.vstack([e.T, (f / scale)[None, :]])
    rhs = np.zeros(k + 1)
    rhs[-1] = 1.0
    u, _ = nnls(mat, rhs, 50 * (k + m + 1))
    r = mat @ u - rhs
    if abs(r[-1]) < 1e-12:
        return None
    return -r[:k] / r[-1] * scale


def least_norm_on_face(
    a_eq: FloatArray,
    b_eq: FloatArray,
    a_in: FloatArray,
    b_in: FloatArray,
    metric: FloatArray | None = None,
    rtol: float = 1e-9,
) -> FloatArray | None:
    """``argmin x^T M x  s.t.  a_eq x = b_eq,  a_in x >= b_in`` (M = metric, default I).

    Equalities are eliminated through a null-space basis; what remains is a least-distance
    program. Returns None when the set is empty.

    >>> least_norm_on_face(np.array([[1.0, 1.0]]), np.array([2.0]), np.zeros((0, 2)), np.zeros(0))
    array([1., 1.])
    """
    n = a_eq.shape[1] if a_eq.size else a_in.shape[1]
    if metric is None:
        r = np.eye(n)
    else:
        r = np.linalg.cholesky(metric).T  # x^T M x = ||r x||^2
    if a_eq.shape[0]:
        x0 = np.linalg.lstsq(a_eq, b_eq, rcond=None)[0]
        basis = null_space(a_eq, rtol)
    else:
        x0 = np.zeros(n)
        basis = np.eye(n)
    k = basis.shape[1]
    if k == 0:
        ok = a_in.shape[0] == 0 or np.all(a_in @ x0 >= b_in - 1e-7 * (1 + np.abs(b_in)))
        return x0 if ok else None
    rb = r @ basis  # (n, k), full column rank
    q, u = np.linalg.qr(rb)
    c0 = q.T @ (r @ x0)
    # ||r x|| minimal  <=>  ||u z + c0|| minimal; w = u z + c0  =>  z = u^-1 (w - c0)
    u_inv = np.linalg.inv(u)
    g = a_in @ basis @ u_inv
    h = b_in - a_in @ x0 + g @ c0
    w = least_distance_point(g, h)
    if w is None:
        return None
    z = u_inv @ (w - c0)
    return x0 + basis @ z
