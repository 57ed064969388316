"""Large closure LPs handed to HiGHS in sparse (column-wise) form: O(nonzeros) memory.

The closure core poses its LPs densely, which is right for the small grasps it is built for;
an LP with a row per contact (the two-stage measure's ``c_i >= d``) would be an n_c x n_c array
there. For many contacts such an LP is built here as a scipy CSC matrix and given to the
calling thread's Highs object (:mod:`quasigrasp.lp.highs`).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..lp.highs import _COLWISE, _HS, _MINIMIZE, _answer, _engine

__all__ = ["solve_sparse", "two_stage_sparse"]

FloatArray = NDArray[np.float64]


def solve_sparse(c: FloatArray, a: sp.spmatrix, rl: FloatArray, ru: FloatArray, cl: FloatArray, cu: FloatArray
                 ) -> tuple[int, FloatArray, float]:
    """``min c^T x  s.t.  rl <= A x <= ru,  cl <= x <= cu`` for a sparse A: ``(status, x, objective)``
    with the status codes of :mod:`quasigrasp.lp._simplex` (0 optimal, 1 infeasible, 2 unbounded,
    4 no answer)."""
    csc = sp.csc_matrix(a)
    csc.sort_indices()
    m, n = csc.shape
    e = _engine()
    f64 = np.float64
    status = e.h.passModel(n, m, int(csc.nnz), _COLWISE, _MINIMIZE, 0.0, np.asarray(c, f64), np.asarray(cl, f64),
                           np.asarray(cu, f64), np.asarray(rl, f64), np.asarray(ru, f64),
                           csc.indptr.astype(np.int32), csc.indices.astype(np.int32), csc.data.astype(f64),
                           np.zeros(n, dtype=np.int32))
    if status == _HS.kError:
        return 4, np.full(n, np.nan), float("nan")
    st, x, _, _, obj, _ = _answer(e, np.asarray(c, f64), m, e.run())[0]
    return int(st), x, float(obj)


def two_stage_sparse(w: FloatArray, support: NDArray[np.bool_], a_norm: FloatArray | None,
                     h_norm: FloatArray | None) -> tuple[int, float, FloatArray]:
    """The two-stage measure LP ``max d  s.t.  W c = 0,  c_i - d >= 0 (i in support),  c >= 0``
    and the box ``c <= 1`` (``a_norm`` None) or the rows ``A c >= h``; variables ``(c, d)``;
    ``(status, d, c)``."""
    n_q, n_c = w.shape
    sup = np.flatnonzero(support)
    k = sup.size
    top = sp.csc_matrix(np.hstack([w, np.zeros((n_q, 1))]))
    rows = np.concatenate([np.arange(k), np.arange(k)])
    cols = np.concatenate([sup, np.full(k, n_c)])
    vals = np.concatenate([np.ones(k), -np.ones(k)])
    mid = sp.csc_matrix((vals, (rows, cols)), shape=(k, n_c + 1))
    blocks = [top, mid]
    rl = [np.zeros(n_q), np.zeros(k)]
    ru = [np.zeros(n_q), np.full(k, np.inf)]
    if a_norm is not None and h_norm is not None:
        blocks.append(sp.csc_matrix(np.hstack([a_norm, np.zeros((a_norm.shape[0], 1))])))
        rl.append(np.asarray(h_norm, dtype=np.float64))
        ru.append(np.full(a_norm.shape[0], np.inf))
    cost = np.zeros(n_c + 1)
    cost[n_c] = -1.0
    cu = np.full(n_c + 1, np.inf)
    if a_norm is None:
        cu[:n_c] = 1.0
    st, x, _ = solve_sparse(cost, sp.vstack(blocks, format="csc"), np.concatenate(rl), np.concatenate(ru),
                            np.zeros(n_c + 1), cu)
    if st != 0:
        return st, float("nan"), np.zeros(n_c)
    return 0, max(0.0, float(x[n_c])), x[:n_c].copy()
