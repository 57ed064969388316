"""Warm starts of the compiled simplex (:func:`quasigrasp.core.lp.warm_start`): a family of LPs of
one shape solved in one workspace, each from the last one's basis, gives each LP's answer.

Each member is solved warm and cold (a fresh workspace), and by HiGHS: the same status, on OPTIMAL
the same objective (1e-7 relative) and a warm solution that is feasible to 1e-9. The families change
costs only (the squeezable-support rounds, one cost per contact), bounds too (the old basis may be
infeasible: phase 1 restores feasibility), or the matrix (the old basis refactorised for the new one,
or, when it is singular there, a cold start). A warm start on the very matrix of the last solve
(:func:`quasigrasp.core.lp.warm_start_same_matrix`) keeps the basis inverse instead of recomputing
it: the same checks hold, over long chains, and where the caller's promise is broken.
"""

from __future__ import annotations

import numpy as np
import pytest

from quasigrasp.core.jit import HAVE_NUMBA, activate
from quasigrasp.lp import LinearProgram, LPStatus
from quasigrasp.lp.highs import solve_highs

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")

STATUS = {LPStatus.OPTIMAL: 0, LPStatus.INFEASIBLE: 1, LPStatus.UNBOUNDED: 2}


@pytest.fixture(scope="module")
def lp():  # the compiled core's LP call, its workspace and warm start
    activate()
    from quasigrasp.core import lp as core_lp

    return core_lp


def _solve(core_lp, ws, c, a, rl, ru, cl, cu, warm: bool | str):
    m, n = a.shape
    x, y, z = np.empty(n), np.empty(m), np.empty(n)
    if warm == "same":
        core_lp.warm_start_same_matrix(ws)
    elif warm:
        core_lp.warm_start(ws)
    st = core_lp.lp_solve(c, a, rl, ru, cl, cu, x, y, z, ws)
    return int(st), x


def _check(core_lp, ws, c, a, rl, ru, cl, cu, warm: bool | str = True) -> int:
    """Solve warm in ``ws`` (``warm="same"``: on the last solve's matrix) and cold; compare with each
    other and with HiGHS. Returns the status."""
    m, n = a.shape
    st_w, x_w = _solve(core_lp, ws, c, a, rl, ru, cl, cu, warm)
    st_c, x_c = _solve(core_lp, core_lp.workspace(m, n), c, a, rl, ru, cl, cu, False)
    ref = solve_highs(LinearProgram(c, a, rl, ru, cl, cu))
    assert st_w == st_c == STATUS[ref.status]
    if st_w == 0:
        scale = 1.0 + abs(ref.objective)
        assert abs(c @ x_w - ref.objective) <= 1e-7 * scale
        assert abs(c @ x_c - ref.objective) <= 1e-7 * scale
        ax = a @ x_w
        assert np.all(ax >= rl - 1e-9 * (1 + np.abs(rl))) and np.all(ax <= ru + 1e-9 * (1 + np.abs(ru)))
        assert np.all(x_w >= cl - 1e-9) and np.all(x_w <= cu + 1e-9)
    return st_w


def test_cost_families_of_the_support_rounds(lp) -> None:
    """``max sum of a subset of c  s.t.  W c = 0,  0 <= c <= 1``, subsets shrinking, on random grasps."""
    rng = np.random.default_rng(3)
    for _ in range(150):
        n_q, n_c = (3, int(rng.integers(3, 12))) if rng.random() < 0.5 else (6, int(rng.integers(4, 16)))
        w = rng.normal(size=(n_q, n_c))
        if rng.random() < 0.3:
            w[:, -1] = -w[:, :-1].sum(axis=1)  # a nonnegative null vector: some contacts squeezable
        ws = lp.workspace(n_q + 1, n_c + 1)
        zero, lo, hi = np.zeros(n_q), np.zeros(n_c), np.ones(n_c)
        for _ in range(4):
            cost = -(rng.random(n_c) < 0.7).astype(float)
            _check(lp, ws, cost, w, zero, zero, lo, hi)


def _member(rng, m: int, n: int, equalities: float) -> tuple[np.ndarray, ...]:
    """A family member's costs and bounds, drawn afresh: ``(c, rl, ru, cl, cu)`` (some bounds infinite,
    a share ``equalities`` of the rows fixed)."""
    c = rng.normal(size=n)
    cl = np.where(rng.random(n) < 0.8, -rng.random(n), -np.inf)
    cu = np.where(rng.random(n) < 0.8, rng.random(n) + 0.5, np.inf)
    b = rng.normal(size=m)
    eq = rng.random(m) < equalities
    rl = np.where(eq, b, b - rng.random(m))
    ru = np.where(eq, b, np.where(rng.random(m) < 0.5, np.inf, b + rng.random(m)))
    return c, rl, ru, cl, cu


@pytest.mark.parametrize(("warm", "seed", "n_max", "equalities", "members"),
                         [(True, 4, 10, 0.5, 5), ("same", 6, 13, 0.7, 6)])
def test_families_with_changed_bounds_and_rows(lp, warm: bool | str, seed: int, n_max: int, equalities: float,
                                               members: int) -> None:
    """Costs, column and row bounds all drawn again per member: the old basis is often infeasible.
    Warm from the last basis refactorised for the matrix, or (``"same"``: one matrix for the whole
    family) with the last basis's inverse kept: each member's answer either way (optimal,
    infeasible and unbounded members all met)."""
    rng = np.random.default_rng(seed)
    seen = set()
    for _ in range(200):
        m, n = int(rng.integers(1, 7)), int(rng.integers(1 if warm is True else 2, n_max))
        a = rng.normal(size=(m, n))
        ws = lp.workspace(m, n)
        for k in range(members):
            c, rl, ru, cl, cu = _member(rng, m, n, equalities)
            seen.add(_check(lp, ws, c, a, rl, ru, cl, cu, warm if k or warm is True else False))
    assert seen == {0, 1, 2}


def test_a_new_matrix_of_the_same_shape(lp) -> None:
    """The last basis is refactorised for the new matrix; where it is singular there (a column of
    zeros in the basis), the solve starts cold and still answers."""
    rng = np.random.default_rng(5)
    for k in range(100):
        m, n = 3, 6
        ws = lp.workspace(m, n)
        a = rng.normal(size=(m, n))
        c, cl, cu = rng.normal(size=n), -np.ones(n), np.ones(n)
        rl = ru = 0.1 * rng.normal(size=m)
        _check(lp, ws, c, a, rl, ru, cl, cu)
        a2 = rng.normal(size=(m, n))
        if k % 2:
            a2[:, :] = 0.0
            a2[0, 0] = 1.0  # every basis with two structurals is singular now
        _check(lp, ws, rng.normal(size=n), a2, rl, ru, cl, cu)


def test_a_warm_start_of_another_shape_is_cold(lp) -> None:
    ws = lp.workspace(4, 8)
    a = np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 1.0]])
    _check(lp, ws, np.array([-1.0, -1.0, -1.0]), a, np.zeros(2), np.ones(2), np.zeros(3), np.full(3, np.inf))
    b = np.array([[1.0, 2.0, 3.0, 4.0]])
    assert _check(lp, ws, np.array([-1.0, 0.0, 0.0, 0.0]), b, np.zeros(1), np.ones(1), np.zeros(4),
                  np.full(4, np.inf)) == 0


def test_a_long_same_matrix_chain(lp) -> None:
    """Sixty members of one family (the force ranges' shape: one cost per contact and sign, rows
    fixed): the pivots since the last refactorisation carry over, so the inverse is still
    refreshed every ``REFACTOR_EVERY`` pivots, and every member is right."""
    rng = np.random.default_rng(7)
    for _ in range(10):
        m, n = 6, 14
        a = rng.normal(size=(m, n))
        rl = ru = a @ rng.random(n)  # feasible: c >= 0 with A c = rl
        ws = lp.workspace(m, n)
        for k in range(60):
            c = np.zeros(n)
            c[k % n] = 1.0 if (k // n) % 2 else -1.0
            _check(lp, ws, c, a, rl, ru, np.zeros(n), np.full(n, 10.0), "same" if k else False)


def test_a_broken_same_matrix_promise_is_still_right(lp) -> None:
    """The caller says "same matrix" but changed it in place, or passes another one, possibly after
    an LP that ended at its contradictory bounds: a new array is refactorised (its address differs),
    and a changed one fails the probe of the kept inverse: the answers, unbounded ones too, are still
    those of HiGHS."""
    rng = np.random.default_rng(8)
    seen = set()
    for k in range(400):
        m, n = int(rng.integers(1, 6)), int(rng.integers(2, 10))
        a = rng.normal(size=(m, n))
        ws = lp.workspace(m, n)
        _check(lp, ws, *_with(a, _member(rng, m, n, 0.5)), False)
        if k % 3 == 0:
            a[:, :] = rng.normal(size=(m, n))  # in place: the same address
        elif k % 3 == 1:
            a = rng.normal(size=(m, n))
        else:  # changed in place, then an LP that stops at its contradictory bounds
            a[:, :] = rng.normal(size=(m, n))
            x, y, z = np.empty(n), np.empty(m), np.empty(n)
            assert lp.lp_solve(np.zeros(n), a, np.ones(m), np.zeros(m), np.zeros(n), np.ones(n), x, y, z, ws) == 1
        seen.add(_check(lp, ws, *_with(a, _member(rng, m, n, 0.5)), "same"))
    assert seen == {0, 1, 2}


def _with(a: np.ndarray, member: tuple[np.ndarray, ...]) -> tuple[np.ndarray, ...]:
    """``(c, a, rl, ru, cl, cu)`` for :func:`_check` from a matrix and a :func:`_member`."""
    c, rl, ru, cl, cu = member
    return c, a, rl, ru, cl, cu
