"""Least-norm points of polyhedra: the tie-break for first-order indeterminate velocities.

The paper resolves a nonunique optimal q_dot by "an auxiliary ad hoc condition such as
minimizing the object's kinetic energy" (Section IV-B). The optimal face of the velocity
formulation is ``{x : A_eq x = b_eq, A_in x >= b_in}``; its point of least ``||R x||`` is a
least-distance program, solved exactly through NNLS (Lawson & Hanson, *Solving Least
Squares Problems*, ch. 23).

These are the Python entry points of the core's functions
(:func:`quasigrasp.core.linalg.nnls`, :func:`~quasigrasp.core.linalg.least_distance`,
:func:`~quasigrasp.core.linalg.least_norm_on_face`), which :func:`quasigrasp.predict_motion`
and the batch kernels run; here they run interpreted (no compilation). NNLS is written in the
core rather than taken from scipy because ``import scipy.optimize`` alone costs about 0.56 s,
more than a whole ``quasigrasp analyze``; the tests compare it with ``scipy.optimize.nnls``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..core import linalg as core
from ..core.jit import interpreted
from ..tolerances import DEFAULT_TOLERANCES

__all__ = ["least_distance_point", "least_norm_on_face", "nnls"]

FloatArray = NDArray[np.float64]


def _f64(a: FloatArray) -> FloatArray:
    return np.ascontiguousarray(a, dtype=np.float64)


def nnls(a: FloatArray, b: FloatArray, max_iter: int | None = None) -> tuple[FloatArray, float]:
    """``argmin ||a x - b||  s.t.  x >= 0`` (Lawson & Hanson's NNLS); returns (x, residual norm).
    At most ``max_iter`` iterations (default ``Tolerances.nnls_iterations_per_variable`` times
    rows + columns).

    >>> x, r = nnls(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([1.0, -1.0]))
    >>> x.tolist(), round(r, 12)
    ([1.0, 0.0], 1.0)
    """
    a, b = _f64(a), _f64(b)
    limit = DEFAULT_TOLERANCES.nnls_iterations_per_variable * sum(a.shape) if max_iter is None else max_iter
    x, _ = interpreted(core.nnls)(a, b, limit)
    return x, float(np.linalg.norm(a @ x - b))


def least_distance_point(e: FloatArray, f: FloatArray) -> FloatArray | None:
    """``argmin ||w||  s.t.  E w >= f`` by NNLS; None when the constraints are infeasible.

    >>> least_distance_point(np.array([[1.0, 0.0]]), np.array([2.0]))
    array([2., 0.])
    """
    w, ok = interpreted(core.least_distance)(_f64(e), _f64(f), DEFAULT_TOLERANCES.roundoff)
    return w if ok else None


def least_norm_on_face(
    a_eq: FloatArray,
    b_eq: FloatArray,
    a_in: FloatArray,
    b_in: FloatArray,
    metric: FloatArray | None = None,
    rtol: float = DEFAULT_TOLERANCES.rank,
) -> FloatArray | None:
    """``argmin x^T M x  s.t.  a_eq x = b_eq,  a_in x >= b_in`` (M = metric, default I).

    Equalities are eliminated through a null-space basis; what remains is a least-distance
    program. Returns None when the set is empty.

    >>> least_norm_on_face(np.array([[1.0, 1.0]]), np.array([2.0]), np.zeros((0, 2)), np.zeros(0))
    array([1., 1.])
    """
    n = a_eq.shape[1] if a_eq.size else a_in.shape[1]
    r = np.eye(n) if metric is None else np.linalg.cholesky(metric).T  # x^T M x = ||r x||^2
    tol = DEFAULT_TOLERANCES
    x, ok = interpreted(core.least_norm_on_face)(
        _f64(a_eq).reshape(-1, n), _f64(b_eq), _f64(a_in).reshape(-1, n), _f64(b_in), _f64(r), rtol,
        tol.equilibrium, tol.roundoff)
    return x if ok else None
