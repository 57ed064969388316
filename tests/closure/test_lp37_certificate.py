"""LP (37) decided without solving it where the last LP's duals prove it infeasible
(:func:`quasigrasp.core.closure.null_rows_infeasible`), checked against HiGHS (scipy's ``linprog``).

The certificate must be sound: whenever it holds, HiGHS finds the LP infeasible, and so does the LP
with every row and bound relaxed by half the margin. It must also be useful: on random grasps where
no contact is squeezable it settles most infeasible LPs (37). And the strong force closure results
that use it must agree with LP (37) solved by HiGHS from scratch: feasibility and objective.
"""

from __future__ import annotations

import _random_grasps as rg
import numpy as np
import pytest
from scipy.optimize import linprog

import quasigrasp as qg
from quasigrasp.closure.strong_force import strong_force_closure
from quasigrasp.core.closure import null_rows_infeasible
from quasigrasp.core.jit import HAVE_NUMBA, interpreted
from quasigrasp.tolerances import DEFAULT_TOLERANCES

MARGIN = DEFAULT_TOLERANCES.lp_margin
ENGINES = ["interpreted"] + (["compiled"] if HAVE_NUMBA else [])


def _fn(engine: str):  # type: ignore[no-untyped-def]
    return null_rows_infeasible if engine == "compiled" else interpreted(null_rows_infeasible)


def _feasible(a: np.ndarray, lo: np.ndarray, hi: np.ndarray, relax: float = 0.0) -> bool:
    """Is ``|a x| <= relax, lo - relax <= x <= hi + relax`` nonempty (HiGHS)?"""
    m, n = a.shape
    a_ub = np.vstack([a, -a])
    b_ub = np.full(2 * m, relax)
    bounds = list(zip(lo - relax, hi + relax, strict=True))
    res = linprog(np.zeros(n), A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
    assert res.status in (0, 2), res.message
    return res.status == 0


def _box_duals(a: np.ndarray) -> np.ndarray:
    """The row duals of ``max 1^T x  s.t.  a x = 0,  0 <= x <= 1`` (the support's first round), in
    the core's convention (``c = a^T y + z`` for ``min -1^T x``)."""
    n = a.shape[1]
    res = linprog(-np.ones(n), A_eq=a, b_eq=np.zeros(a.shape[0]), bounds=[(0.0, 1.0)] * n, method="highs")
    assert res.status == 0
    return np.asarray(res.eqlin.marginals)


@pytest.mark.parametrize("engine", ENGINES)
def test_the_certificate_is_sound(engine: str) -> None:
    """Random null-row systems with lower bounds from 0 to 0.5 and multipliers both random and the
    duals of the box LP: every proof is confirmed by HiGHS, exact and relaxed by half the margin."""
    proved = refuted_by_highs = 0
    rng = np.random.default_rng(11)
    for k in range(400):
        n_q = 3 if k % 2 else 6
        n = int(rng.integers(n_q - 1, 16))
        a = rng.normal(size=(n_q, n))
        if k % 3 == 0:  # a nonnegative null vector: some bounds can be met
            a[:, -1] = -a[:, :-1] @ rng.random(n - 1)
        lo = np.where(rng.random(n) < 0.5, 0.0, 0.5 * rng.random(n))
        hi = np.ones(n)
        for duals, y in ((False, rng.normal(size=n_q)), (True, _box_duals(a))):
            if _fn(engine)(a, y, lo, hi, MARGIN):
                proved += duals
                assert not _feasible(a, lo, hi)
                assert not _feasible(a, lo, hi, MARGIN / 2)
            elif duals and not _feasible(a, lo, hi):
                refuted_by_highs += 1
    # the box LP's duals settle most of the infeasible ones
    assert proved > 100 and refuted_by_highs < proved, (proved, refuted_by_highs)


@pytest.mark.parametrize("engine", ENGINES)
def test_nan_or_empty_multipliers_prove_nothing(engine: str) -> None:
    a = np.array([[1.0, 1.0], [0.0, 1.0]])
    lo, hi = np.array([0.5, 0.5]), np.ones(2)
    assert not _fn(engine)(a, np.array([np.nan, 1.0]), lo, hi, MARGIN)
    assert not _fn(engine)(a, np.zeros(2), lo, hi, MARGIN)
    # x_1 - x_2 = 0 with x_1 >= 0.5 and no upper bound on x_2: feasible, and an infinite bound proves nothing
    b = np.array([[1.0, -1.0]])
    assert not _fn(engine)(b, np.array([-1.0]), np.array([0.5, 0.0]), np.array([1.0, np.inf]), MARGIN)


def _lp37(grasp: qg.Grasp, c_row: np.ndarray) -> tuple[bool, float]:
    """LP (37) solved by HiGHS from scratch on the normalised W: ``(feasible, objective)``."""
    w = grasp.normalized().wrench_matrix
    n = w.shape[1]
    lo = np.maximum(0.0, -c_row)
    res = linprog(-np.ones(n), A_eq=w, b_eq=np.zeros(w.shape[0]), bounds=list(zip(lo, np.ones(n), strict=True)),
                  method="highs")
    return res.status == 0, (-res.fun if res.status == 0 else float("nan"))


@pytest.mark.parametrize("engine", ["highs"] + (["fast"] if HAVE_NUMBA else []))
def test_strong_force_closure_lp_agrees_with_highs_from_scratch(engine: str) -> None:
    """On random grasps (planar and spatial, squeezable contacts or none), the LP (37) answers of
    ``strong_force_closure`` (with the certificate) are those of HiGHS solving LP (37) afresh; grasps
    whose LP is within the margin of feasibility (HiGHS disagrees with itself, relaxed) are skipped."""
    rng = np.random.default_rng(12)
    seen = {True: 0, False: 0}
    for k in range(300):
        dim = 2 + k % 2
        n_c = int(rng.integers(2, 12))
        p, nrm = rg.random_contacts(rng, n_c, dim, ("opposing", "random", "centroid")[k % 3], noise=0.5)
        w = rg.wrench_matrix(p, nrm)
        g_ext = -w @ rng.uniform(-1, 1, n_c) if k % 2 else rng.normal(size=w.shape[0])
        factory = qg.Grasp.planar if dim == 2 else qg.Grasp.spatial
        grasp = factory(p, nrm, external_wrench=g_ext)
        s = strong_force_closure(grasp, engine=engine)
        wn = grasp.normalized().wrench_matrix
        lo = np.maximum(0.0, -s.row_intensities)
        if _feasible(wn, lo, np.ones(n_c)) != _feasible(wn, lo, np.ones(n_c), MARGIN):
            continue
        feasible, objective = _lp37(grasp, s.row_intensities)
        assert s.lp_feasible == feasible, (k, s.lp_feasible, feasible)
        if feasible:
            assert s.objective == pytest.approx(objective if objective > 1e-9 else 0.0, abs=1e-7)
        else:
            assert np.isnan(s.objective)
        seen[feasible] += 1
    assert seen[True] > 30 and seen[False] > 30
