"""Least-norm points of polyhedra: the tie-break for first-order indeterminate velocities.

The paper resolves a nonunique optimal q_dot by "an auxiliary ad hoc condition such as
minimizing the object's kinetic energy" (Section IV-B). The optimal face of the velocity
formulation is ``{x : A_eq x = b_eq, A_in x >= b_in}``; its point of least ``||R x||`` is a
least-distance program, solved exactly with scipy's NNLS (Lawson & Hanson, ch. 23).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from ..grasp import null_space

__all__ = ["least_distance_point", "least_norm_on_face"]

FloatArray = NDArray[np.float64]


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
    u, _ = nnls(mat, rhs, maxiter=50 * (k + m + 1))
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
