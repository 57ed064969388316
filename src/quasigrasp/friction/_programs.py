"""The small optimisation programs behind the friction analyses: the squeeze LP (HiGHS, through
:func:`quasigrasp.lp.solve`) and its exact second-order-cone version (clarabel, optional)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..lp import LinearProgram, solve
from ..tolerances import FRICTION_TOLERANCES
from ..validation import GraspInputError

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: clarabel's gap and feasibility tolerances (:class:`quasigrasp.tolerances.FrictionTolerances`)
CONIC_ACCURACY = FRICTION_TOLERANCES.conic_accuracy


def conic_solver_available() -> bool:
    """Whether the exact (second-order) cone can be used: the ``clarabel`` package."""
    try:
        import clarabel  # noqa: F401
    except ImportError:
        return False
    return True


def squeeze_lp(w: FloatArray, owner: IntArray, per_contact: IntArray,
               free: FloatArray | None = None) -> tuple[float, FloatArray, FloatArray]:
    """``max d  s.t.  w lam + f z = 0,  lam_e >= d / m_i (e an edge of contact i, m_i its edges),
    sum_{e of i} lam_e <= 1,  lam >= 0``, z free (the columns ``free``, e.g. tangential forces).

    Returns ``(d, lam, z)``; d = 0 when only lam = 0 balances. With one edge per contact and no
    free columns this is the paper's form-closure LP (25)-(28) with its box.
    """
    n_q, n_e = w.shape
    n_c = per_contact.shape[0]
    n_z = 0 if free is None else free.shape[1]
    n = n_e + n_z + 1
    rows = [np.hstack([w, np.zeros((n_q, 0)) if free is None else free, np.zeros((n_q, 1))])]
    lower, upper = [np.zeros(n_q)], [np.zeros(n_q)]
    margin = np.zeros((n_e, n))
    margin[np.arange(n_e), np.arange(n_e)] = 1.0
    margin[:, -1] = -1.0 / per_contact[owner]
    rows.append(margin)
    lower.append(np.zeros(n_e))
    upper.append(np.full(n_e, np.inf))
    total = np.zeros((n_c, n))
    total[owner, np.arange(n_e)] = 1.0
    rows.append(total)
    lower.append(np.full(n_c, -np.inf))
    upper.append(np.ones(n_c))
    c = np.zeros(n)
    c[-1] = -1.0
    col_lower = np.concatenate([np.zeros(n_e), np.full(n_z, -np.inf), [0.0]])
    sol = solve(LinearProgram(c, np.vstack(rows), np.concatenate(lower), np.concatenate(upper), col_lower), "highs")
    if not sol.optimal:
        raise RuntimeError(f"friction squeeze LP: {sol.status.value} ({sol.message})")
    x = sol.x
    return max(float(x[-1]), 0.0) + 0.0, np.maximum(x[:n_e], 0.0) + 0.0, x[n_e:n_e + n_z] + 0.0


def squeeze_socp(wn: FloatArray, wt: FloatArray, mu: FloatArray) -> tuple[float, FloatArray, FloatArray]:
    """The exact-cone squeeze: ``max d  s.t.  sum_i (a_i wn_i + wt_i b_i) = 0,
    |b_i| <= mu_i (a_i - d),  d <= a_i <= 1`` (b_i = 0 where mu_i = 0), by clarabel.

    ``wn`` (n_q x n_c), ``wt`` (n_c, k, n_q) the tangential wrenches; returns ``(d, a, b)``.
    """
    try:
        import clarabel
    except ImportError:  # pragma: no cover - checked by the callers
        raise GraspInputError("cone", "the exact cone needs the clarabel package (pip install clarabel)") from None
    from scipy import sparse

    n_q, n_c = wn.shape
    k = wt.shape[1]
    fric = np.flatnonzero(mu > 0)
    n_b = k * fric.size
    n = n_c + n_b + 1
    d_col = n - 1
    blocks, rhs, cones = [], [], []
    eq = np.zeros((n_q, n))
    eq[:, :n_c] = wn
    for j, i in enumerate(fric):
        eq[:, n_c + k * j: n_c + k * (j + 1)] = wt[i].T
    blocks.append(eq)
    rhs.append(np.zeros(n_q))
    cones.append(clarabel.ZeroConeT(n_q))
    nonneg = np.zeros((2 * n_c + 1, n))
    nonneg[np.arange(n_c), np.arange(n_c)] = -1.0  # a_i - d >= 0
    nonneg[np.arange(n_c), d_col] = 1.0
    nonneg[n_c + np.arange(n_c), np.arange(n_c)] = 1.0  # 1 - a_i >= 0
    nonneg[2 * n_c, d_col] = -1.0  # d >= 0
    blocks.append(nonneg)
    rhs.append(np.concatenate([np.zeros(n_c), np.ones(n_c), [0.0]]))
    cones.append(clarabel.NonnegativeConeT(2 * n_c + 1))
    for j, i in enumerate(fric):
        soc = np.zeros((k + 1, n))
        soc[0, i] = -mu[i]
        soc[0, d_col] = mu[i]
        for m in range(k):
            soc[1 + m, n_c + k * j + m] = -1.0
        blocks.append(soc)
        rhs.append(np.zeros(k + 1))
        cones.append(clarabel.SecondOrderConeT(k + 1))
    a_mat = sparse.csc_matrix(np.vstack(blocks))
    q = np.zeros(n)
    q[d_col] = -1.0
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    for name in ("tol_gap_abs", "tol_gap_rel", "tol_feas", "tol_ktratio"):
        setattr(settings, name, CONIC_ACCURACY)
    solver = clarabel.DefaultSolver(sparse.csc_matrix((n, n)), q, a_mat, np.concatenate(rhs), cones, settings)
    sol = solver.solve()
    status = str(sol.status)
    if "Solved" not in status:
        raise RuntimeError(f"friction squeeze (second-order cone): {status}")
    x = np.asarray(sol.x)
    b = np.zeros((n_c, k))
    for j, i in enumerate(fric):
        b[i] = x[n_c + k * j: n_c + k * (j + 1)]
    return max(float(x[d_col]), 0.0), x[:n_c], b
