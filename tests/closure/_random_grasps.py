"""Random grasps and independent closure oracles shared by the closure tests.

Nothing here uses quasigrasp's LP code: the oracles decide form closure with
``scipy.spatial.ConvexHull`` (origin strictly inside the hull of the columns of W_n) or
with ``scipy.optimize.linprog`` on a differently posed LP.

Import from a test as ``import _random_grasps as rg`` (tests/conftest.py puts this folder on
``sys.path``; the test folders are not packages).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, QhullError


def unit_rows(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=1, keepdims=True)


def random_unit(rng: np.random.Generator, n: int, dim: int) -> np.ndarray:
    return unit_rows(rng.normal(size=(n, dim)))


def random_contacts(
    rng: np.random.Generator, n_c: int, dim: int, mode: str = "random", noise: float = 0.4
) -> tuple[np.ndarray, np.ndarray]:
    """Points in the box [-1, 1]^dim and normals.

    ``mode``: "random" (uniform unit normals), "centroid" (normals pointing roughly at the
    centroid of the points, so that many grasps have form closure), "opposing" (pairs of
    collinear opposing fingers, so that W_n has nonnegative null vectors, plus random ones).
    """
    pts = rng.uniform(-1.0, 1.0, size=(n_c, dim))
    if mode == "random":
        nrm = random_unit(rng, n_c, dim)
    elif mode == "centroid":
        to_c = pts.mean(axis=0) - pts
        to_c = unit_rows(to_c + 1e-3 * rng.normal(size=to_c.shape))
        nrm = unit_rows(to_c + noise * rng.normal(size=to_c.shape))
    elif mode == "opposing":
        nrm = random_unit(rng, n_c, dim)
        n_pairs = max(1, n_c // 2 - int(rng.integers(0, 2)))
        for k in range(min(n_pairs, n_c // 2)):
            i, j = 2 * k, 2 * k + 1
            pts[j] = pts[i] + rng.uniform(0.2, 1.5) * nrm[i]
            nrm[j] = -nrm[i]
    else:
        raise ValueError(mode)
    return pts, nrm


def wrench_matrix(points: np.ndarray, normals: np.ndarray, ref: np.ndarray | None = None) -> np.ndarray:
    """W_n computed here, independently of quasigrasp: columns (n_i, (p_i - r) x n_i)."""
    n = unit_rows(np.asarray(normals, float))
    p = np.asarray(points, float)
    if ref is not None:
        p = p - ref
    if p.shape[1] == 2:
        m = (p[:, 0] * n[:, 1] - p[:, 1] * n[:, 0])[None, :]
    else:
        m = np.cross(p, n).T
    return np.vstack([n.T, m])


def _row_balanced(w: np.ndarray) -> np.ndarray:
    """Rows scaled to unit max-abs (an invertible map: positive spanning is unchanged)."""
    s = np.abs(w).max(axis=1)
    s[s == 0] = 1.0
    return w / s[:, None]


def hull_margin(w: np.ndarray) -> float:
    """Signed distance of the origin inside the hull of the columns of (row-balanced) W.

    Positive: the origin is strictly inside a full-dimensional hull (form closure).
    -inf when the hull is not full-dimensional (too few columns or a QhullError).
    """
    n_q, n_c = w.shape
    if n_c < n_q + 1:
        return -np.inf
    pts = _row_balanced(w).T
    if np.linalg.matrix_rank(pts - pts.mean(axis=0), tol=1e-9) < n_q:
        return -np.inf
    try:
        hull = ConvexHull(pts)
    except QhullError:
        return -np.inf
    return float(np.min(-hull.equations[:, -1]))


def lp_positive_span(w: np.ndarray) -> bool:
    """Form closure decided by another LP: rank n_q and some c >= 1 with W c = 0."""
    n_q, n_c = w.shape
    wb = _row_balanced(w)
    if np.linalg.matrix_rank(wb, tol=1e-9) < n_q:
        return False
    res = linprog(np.zeros(n_c), A_eq=wb, b_eq=np.zeros(n_q), bounds=[(1, None)] * n_c,
                  method="highs")
    return res.status == 0


def exact_d(w: np.ndarray) -> float:
    """The paper's LP (25)-(28) with the box -1 <= c <= 1, solved by scipy (raw W)."""
    n_q, n_c = w.shape
    cost = np.zeros(n_c + 1)
    cost[-1] = -1.0
    a_eq = np.hstack([w, np.zeros((n_q, 1))])
    a_ub = np.hstack([-np.eye(n_c), np.ones((n_c, 1))])  # d - c_i <= 0
    res = linprog(cost, A_ub=a_ub, b_ub=np.zeros(n_c), A_eq=a_eq, b_eq=np.zeros(n_q),
                  bounds=[(-1, 1)] * n_c + [(0, None)], method="highs")
    assert res.status == 0, res.message
    return float(res.x[-1])


def max_null_component(w: np.ndarray, i: int) -> float:
    """max c_i  s.t.  W c = 0, 0 <= c <= 1 (scipy)."""
    n_q, n_c = w.shape
    cost = np.zeros(n_c)
    cost[i] = -1.0
    res = linprog(cost, A_eq=_row_balanced(w), b_eq=np.zeros(n_q), bounds=[(0, 1)] * n_c,
                  method="highs")
    assert res.status == 0, res.message
    return float(-res.fun)


def nonneg_null_with_support(w: np.ndarray, required: np.ndarray) -> np.ndarray | None:
    """Some c >= 0, W c = 0, sum c >= 1, c_i >= 1 on ``required`` (bool mask), or None."""
    n_q, n_c = w.shape
    bounds = [(1.0 if r else 0.0, None) for r in required]
    res = linprog(np.ones(n_c), A_ub=-np.ones((1, n_c)), b_ub=[-1.0], A_eq=_row_balanced(w),
                  b_eq=np.zeros(n_q), bounds=bounds, method="highs")
    return res.x if res.status == 0 else None


def rotation(rng: np.random.Generator, dim: int) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(dim, dim)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q
