"""The reused HiGHS solver (:mod:`quasigrasp.lp.highs`): right answers, no state carried over.

* :func:`solve_highs_arrays` against ``scipy.optimize.linprog(method="highs")`` (scipy's own
  copy of HiGHS, with presolve) on thousands of small random LPs of known kinds (optimal by
  construction, unbounded along a known ray, infeasible with a known Farkas certificate, and
  unconstrained random ones): same status, same objective (1e-7 relative), small KKT residuals;
* LP A, then an unrelated LP B, then A again: bit for bit the answers of fresh solvers;
* a family of LPs differing in their costs (:func:`solve_highs_costs`, warm): the objectives
  of cold solves;
* two threads at once, each with its own solver: the answers of one thread alone.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
import threading
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import highspy
import numpy as np
import pytest
from scipy.optimize import linprog

from quasigrasp.lp import LinearProgram, LPSolution, LPStatus
from quasigrasp.lp import highs as H
from quasigrasp.lp.highs import (
    ERROR,
    INFEASIBLE,
    OPTIMAL,
    UNBOUNDED,
    solve_highs,
    solve_highs_arrays,
    solve_highs_costs,
)

Arrays = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]
INF = np.inf
KKT_TOL = 1e-10  # relative to max(1, |x|, |y|, |z|)
_STATUS = {OPTIMAL: LPStatus.OPTIMAL, INFEASIBLE: LPStatus.INFEASIBLE, UNBOUNDED: LPStatus.UNBOUNDED,
           ERROR: LPStatus.ERROR}
_STATUS_CODE = {v: k for k, v in _STATUS.items()}


# --------------------------------------------------------------------------- random LPs


def _columns(rng: np.random.Generator, x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bounds around the feasible point x0: free, lower, upper, boxed; x0 often at a bound."""
    n = x0.shape[0]
    kind = rng.integers(0, 4, size=n)  # 0 free, 1 lower, 2 upper, 3 boxed
    gap_lo = np.where(rng.random(n) < 0.5, 0.0, rng.exponential(1.0, n))
    gap_up = np.where(rng.random(n) < 0.5, 0.0, rng.exponential(1.0, n))
    cl = np.where((kind == 1) | (kind == 3), x0 - gap_lo, -INF)
    cu = np.where((kind == 2) | (kind == 3), x0 + gap_up, INF)
    return cl, cu


def _rows(rng: np.random.Generator, ax0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row bounds around A x0: equality, >=, <=, ranged; often active at x0."""
    m = ax0.shape[0]
    kind = rng.integers(0, 4, size=m)  # 0 equality, 1 >=, 2 <=, 3 ranged
    gap_lo = np.where(rng.random(m) < 0.6, 0.0, rng.exponential(1.0, m))
    gap_up = np.where(rng.random(m) < 0.6, 0.0, rng.exponential(1.0, m))
    rl = np.where(kind == 0, ax0, np.where((kind == 1) | (kind == 3), ax0 - gap_lo, -INF))
    ru = np.where(kind == 0, ax0, np.where((kind == 2) | (kind == 3), ax0 + gap_up, INF))
    return rl, ru


def _multiplier(rng: np.random.Generator, value: np.ndarray, lo: np.ndarray, up: np.ndarray) -> np.ndarray:
    """A multiplier of the right sign for each bound active at ``value`` (0 where none is)."""
    at_lo, at_up = value == lo, value == up
    mag = rng.exponential(1.0, value.shape[0]) * (rng.random(value.shape[0]) < 0.8)
    return np.where(at_lo & at_up, rng.normal(size=value.shape[0]), np.where(at_lo, mag, np.where(at_up, -mag, 0.0)))


def random_lp(rng: np.random.Generator) -> tuple[str, Arrays]:
    """(kind, LP): 3-6 rows x 3-40 columns; kind is what the construction guarantees."""
    m, n = int(rng.integers(3, 7)), int(rng.integers(3, 41))
    a = rng.normal(size=(m, n))
    if rng.random() < 0.3:
        a[rng.random((m, n)) < 0.3] = 0.0
    if rng.random() < 0.2:
        a = np.round(2 * a)
    x0 = rng.normal(size=n)
    cl, cu = _columns(rng, x0)
    rl, ru = _rows(rng, a @ x0)
    kind = str(rng.choice(["optimal", "unbounded", "infeasible", "random"], p=[0.35, 0.25, 0.25, 0.15]))
    if kind == "optimal":  # KKT at x0 by construction: c = A^T y + z, signs by the active bounds
        y = _multiplier(rng, a @ x0, rl, ru)
        z = _multiplier(rng, x0, cl, cu)
        return kind, (a.T @ y + z, a, rl, ru, cl, cu)
    if kind == "unbounded" and n > m:  # x0 + t d feasible for all t >= 0, c^T d < 0
        d = np.linalg.svd(a)[2][-1]  # A d = 0
        cl = np.where(d < -1e-9, -INF, cl)
        cu = np.where(d > 1e-9, INF, cu)
        c = rng.normal(size=n)
        c -= (c @ d + 1.0) * d / (d @ d)
        return kind, (c, a, rl, ru, cl, cu)
    if kind == "infeasible":  # the last row contradicts a positive combination of the others
        lam = rng.exponential(1.0, m - 1)
        ru[:-1] = np.where(np.isfinite(ru[:-1]), ru[:-1], (a @ x0)[:-1] + rng.exponential(1.0, m - 1))
        a[-1] = lam @ a[:-1]
        rl[-1], ru[-1] = lam @ ru[:-1] + 0.1 + rng.exponential(1.0), INF
        cl, cu = np.full(n, -INF), np.full(n, INF)  # column bounds would be in the certificate
        return kind, (rng.normal(size=n), a, rl, ru, cl, cu)
    return "random", (rng.normal(size=n), a, rl, ru, cl, cu)


_presolve_misses: list[int] = []


def _scipy(c: np.ndarray, a: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
           cu: np.ndarray) -> tuple[int, float]:
    """(status code, objective) from scipy's HiGHS; "unbounded or infeasible" settled by a
    zero-cost solve, "infeasible" checked by one."""
    eq = rl == ru
    up = ~eq & np.isfinite(ru)
    lo = ~eq & np.isfinite(rl)
    a_ub = np.vstack([a[up], -a[lo]])
    b_ub = np.concatenate([ru[up], -rl[lo]])
    kwargs: dict[str, Any] = {"bounds": np.column_stack([cl, cu]), "method": "highs"}
    if a_ub.shape[0]:
        kwargs.update(A_ub=a_ub, b_ub=b_ub)
    if eq.any():
        kwargs.update(A_eq=a[eq], b_eq=rl[eq])
    res = linprog(c, **kwargs)
    if res.status == 2 and linprog(np.zeros_like(c), **kwargs).status == 0:
        # scipy's presolve calls a few feasible, unbounded LPs infeasible: ask again without it
        _presolve_misses.append(1)
        res = linprog(c, options={"presolve": False}, **kwargs)
    if res.status == 4:
        feas = linprog(np.zeros_like(c), **kwargs)
        return (UNBOUNDED, -INF) if feas.status == 0 else (INFEASIBLE, np.nan)
    code = {0: OPTIMAL, 2: INFEASIBLE, 3: UNBOUNDED}[res.status]
    return code, (float(res.fun) if code == OPTIMAL else -INF if code == UNBOUNDED else np.nan)


def _kkt_worst(lp: Arrays, r: tuple) -> float:
    """Worst KKT residual of an optimal answer, relative to its size.

    HiGHS leaves round-off (~1e-16) in the duals of basic columns, which
    :meth:`LPSolution.kkt_residuals` would count as infinitely wrong where the bound they
    refer to is infinite: multipliers below 1e-12 (relative) are zeroed first.
    """
    status, x, y, z, obj, _ = r
    scale = max(1.0, *(float(np.max(np.abs(v), initial=0.0)) for v in (x, y, z)))
    y, z = (np.where(np.abs(v) <= 1e-12 * scale, 0.0, v) for v in (y, z))
    s = LPSolution(_STATUS[status], x, y, z, obj)
    return s.kkt_residuals(LinearProgram(*lp)).worst() / scale


def _same(r1: tuple, r2: tuple) -> bool:
    """Bit-for-bit equal answers (NaN equal to NaN)."""
    return (r1[0] == r2[0] and r1[5] == r2[5] and all(np.array_equal(u, v, equal_nan=True) for u, v in
                                                       zip(r1[1:4], r2[1:4], strict=True))
            and (r1[4] == r2[4] or (np.isnan(r1[4]) and np.isnan(r2[4]))))


def _lps(seed: int, count: int) -> list[tuple[str, Arrays]]:
    rng = np.random.default_rng(seed)
    return [random_lp(rng) for _ in range(count)]


# --------------------------------------------------------------------------- (a) vs scipy


def test_agrees_with_scipy_on_2000_random_lps() -> None:
    _presolve_misses.clear()
    statuses: Counter[int] = Counter()
    kinds = {"optimal": OPTIMAL, "unbounded": UNBOUNDED, "infeasible": INFEASIBLE}
    for kind, lp in _lps(20240611, 2200):
        r = solve_highs_arrays(*lp)
        status, obj = _scipy(*lp)
        assert r[0] == status, (kind, r[0], status, lp)
        if kind in kinds:
            assert r[0] == kinds[kind], (kind, r[0])
        statuses[r[0]] += 1
        if status == OPTIMAL:
            assert abs(r[4] - obj) <= 1e-7 * max(1.0, abs(obj)), (r[4], obj)
            assert r[4] == float(lp[0] @ r[1])
            assert _kkt_worst(lp, r) < KKT_TOL, (_kkt_worst(lp, r), lp)
        else:
            assert np.isnan(r[1]).all() and np.isnan(r[2]).all() and np.isnan(r[3]).all()
            assert (r[4] == -INF) if r[0] == UNBOUNDED else np.isnan(r[4])
    assert all(statuses[s] >= 300 for s in (OPTIMAL, INFEASIBLE, UNBOUNDED)), statuses
    assert len(_presolve_misses) < 0.03 * sum(statuses.values())


def test_status_codes_are_those_of_the_fast_kernels() -> None:
    from quasigrasp.lp import _simplex

    assert (OPTIMAL, INFEASIBLE, UNBOUNDED, ERROR) == (_simplex.OPTIMAL, _simplex.INFEASIBLE,
                                                       _simplex.UNBOUNDED, _simplex.SINGULAR)


def test_wrapper_is_the_arrays_function() -> None:
    for _, lp in _lps(7, 60):
        s, r = solve_highs(LinearProgram(*lp)), solve_highs_arrays(*lp)
        assert _same((_STATUS_CODE[s.status], s.x, s.row_dual, s.col_dual, s.objective, s.iterations), r)
        assert s.engine == "highs" and s.message == ""


def test_edge_cases() -> None:
    one = np.ones(1)
    # contradictory bounds, and bounds HiGHS itself refuses: infeasible, no run
    free = (-INF * one, INF * one)
    for rl, ru, cl, cu in [(one, 0 * one, *free), (*free, one, 0 * one),
                           (-INF * one, -INF * one, *free), (*free, INF * one, INF * one)]:
        r = solve_highs_arrays(one, [[1.0]], rl, ru, cl, cu)
        assert r[0] == INFEASIBLE and r[5] == 0 and np.isnan(r[4])
        s = solve_highs(LinearProgram(one, [[1.0]], rl, ru, cl, cu))
        assert s.status is LPStatus.INFEASIBLE and s.message == "contradictory bounds"
    # no rows; a zero matrix; lists instead of arrays
    r = solve_highs_arrays([1.0, -1.0], np.zeros((0, 2)), [], [], [0.0, -2.0], [1.0, 3.0])
    assert r[0] == OPTIMAL and r[1].tolist() == [0.0, 3.0] and r[2].shape == (0,)
    r = solve_highs_arrays([1.0, 1.0], np.zeros((2, 2)), [-1.0, -INF], [1.0, 0.0], [0.0, 0.0], [1.0, 1.0])
    assert r[0] == OPTIMAL and r[4] == 0.0
    assert solve_highs_arrays([1.0, 1.0], np.zeros((1, 2)), [1.0], [INF], [0, 0], [1, 1])[0] == INFEASIBLE
    with pytest.raises(ValueError, match="inconsistent shapes"):
        solve_highs_arrays([1.0, 1.0], [[1.0, 1.0]], [0.0, 0.0], [1.0], [0.0, 0.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="costs must be"):
        solve_highs_costs([1.0, 1.0], [[1.0, 1.0]], [0.0], [1.0], [0.0, 0.0], [1.0, 1.0])
    assert solve_highs_costs(np.zeros((0, 2)), [[1.0, 1.0]], [0.0], [1.0], [0.0, 0.0], [1.0, 1.0]) == []


# --------------------------------------------------------------------------- (b) no state leak


def _fresh(lp: Arrays) -> tuple:
    """The answer of a brand-new solver: that of a new thread."""
    out: list[tuple] = []
    t = threading.Thread(target=lambda: out.append(solve_highs_arrays(*lp)))
    t.start()
    t.join()
    return out[0]


def test_no_state_carried_from_one_lp_to_the_next() -> None:
    lps = _lps(99, 120)
    for (_, a), (_, b) in zip(lps[::2], lps[1::2], strict=True):
        first = solve_highs_arrays(*a)
        other = solve_highs_arrays(*b)
        again = solve_highs_arrays(*a)
        fresh_a, fresh_b = _fresh(a), _fresh(b)
        assert _same(first, fresh_a) and _same(again, fresh_a) and _same(other, fresh_b)
    # and after a cost family, which leaves its last costs and basis behind
    _, a = lps[0]
    solve_highs_costs(np.random.default_rng(0).normal(size=(5, a[0].shape[0])), *a[1:])
    assert _same(solve_highs_arrays(*a), _fresh(a))


def test_retry_strategies_restore_the_options(monkeypatch: pytest.MonkeyPatch) -> None:
    """A first run answering "Unknown" is retried under the other strategies, cold; the options
    are the defaults again afterwards, and the answer is that of a plain solve."""
    _, lp = _lps(3, 1)[0]
    expected = solve_highs_arrays(*lp)
    e = H._engine()
    defaults = {k: e.h.getOptionValue(k)[1] for k in ("presolve", "simplex_strategy", "solver")}
    real = H._Engine._run_once
    calls: list[tuple[str, int]] = []

    def flaky(self: H._Engine) -> highspy.HighsModelStatus:
        calls.append((self.h.getOptionValue("presolve")[1], self.h.getOptionValue("simplex_strategy")[1]))
        status = real(self)
        return highspy.HighsModelStatus.kUnknown if len(calls) < 3 else status

    monkeypatch.setattr(H._Engine, "_run_once", flaky)
    r = solve_highs_arrays(*lp)
    monkeypatch.undo()
    assert calls == [("off", defaults["simplex_strategy"]), ("off", 4), ("on", defaults["simplex_strategy"])]
    assert {k: e.h.getOptionValue(k)[1] for k in defaults} == defaults
    assert r[0] == expected[0] and (r[0] != OPTIMAL or abs(r[4] - expected[4]) <= 1e-9 * max(1, abs(r[4])))
    assert _same(solve_highs_arrays(*lp), expected)
    # all strategies failing: an error, options restored still
    monkeypatch.setattr(H._Engine, "_run_once", lambda self: highspy.HighsModelStatus.kUnknown)
    (code, *_), message = H._solve_arrays(*lp)
    monkeypatch.undo()
    assert code == ERROR and message == "HiGHS model status Unknown"
    assert {k: e.h.getOptionValue(k)[1] for k in defaults} == defaults


def test_scheduler_started_elsewhere_in_the_thread() -> None:
    """Another HiGHS user of the thread started a task scheduler of another size: the solver
    falls back to threads=0 and answers all the same."""
    lps = _lps(5, 20)
    expected = [solve_highs_arrays(*lp) for _, lp in lps]

    def body() -> tuple[list[tuple], object]:
        other = H._new_highs()
        other.setOptionValue("output_flag", False)
        other.setOptionValue("threads", 2)
        other.passModel(2, 1, 2, 1, 1, 0.0, np.ones(2), np.zeros(2), np.ones(2), np.ones(1), np.full(1, INF),
                        np.array([0, 1, 2], np.int32), np.zeros(2, np.int32), np.ones(2), np.zeros(2, np.int32))
        assert other.run() == highspy.HighsStatus.kOk
        got = [solve_highs_arrays(*lp) for _, lp in lps]
        return got, H._engine().h.getOptionValue("threads")[1]

    with ThreadPoolExecutor(1) as pool:
        got, threads = pool.submit(body).result()
    assert threads == 0
    assert all(_same(a, b) for a, b in zip(got, expected, strict=True))


def test_first_solver_prints_nothing_on_stdout() -> None:
    code = textwrap.dedent("""
        import numpy as np
        from quasigrasp.lp.highs import solve_highs_arrays
        r = solve_highs_arrays([1.0], [[1.0]], [1.0], [np.inf], [-np.inf], [np.inf])
        assert r[0] == 0 and r[4] == 1.0
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout == ""


# --------------------------------------------------------------------------- (c) cost families


def _family_models(seed: int) -> list[Arrays]:
    rng = np.random.default_rng(seed)
    models = []
    for _ in range(40):  # 3 x 8 grasp-like: W c = 0 (or = -g), 0 <= c <= 1 (or c >= 0)
        w = rng.normal(size=(3, 8))
        rhs = np.zeros(3) if rng.random() < 0.5 else w @ rng.uniform(0, 1, 8)
        models.append((np.zeros(8), w, rhs, rhs.copy(), np.zeros(8), np.ones(8) if rng.random() < 0.7
                       else np.full(8, INF)))
    models += [lp for _, lp in _lps(seed, 80)]
    return models


def test_cost_family_matches_cold_solves() -> None:
    rng = np.random.default_rng(11)
    seen: Counter[int] = Counter()
    for model in _family_models(12):
        n = model[0].shape[0]
        costs = np.vstack([-np.eye(n)[: min(n, 8)], rng.normal(size=(6, n)), np.zeros((1, n))])
        warm = solve_highs_costs(costs, *model[1:])
        assert len(warm) == costs.shape[0]
        for c, w in zip(costs, warm, strict=True):
            cold = solve_highs_arrays(c, *model[1:])
            lp = (c, *model[1:])
            seen[cold[0]] += 1
            assert w[0] == cold[0], (w[0], cold[0])
            if cold[0] == OPTIMAL:
                assert abs(w[4] - cold[4]) <= 1e-7 * max(1.0, abs(cold[4])), (w[4], cold[4])
                assert _kkt_worst(lp, w) < KKT_TOL
            else:
                assert np.isnan(w[1]).all() and ((w[4] == -INF) if w[0] == UNBOUNDED else np.isnan(w[4]))
    assert all(seen[s] >= 50 for s in (OPTIMAL, INFEASIBLE, UNBOUNDED)), seen


def test_cost_family_is_warm() -> None:
    """Warm starts take fewer simplex iterations than cold solves, in total."""
    rng = np.random.default_rng(2)
    warm_it = cold_it = 0
    for _ in range(20):
        w = rng.normal(size=(3, 8))
        model = (w, np.zeros(3), np.zeros(3), np.zeros(8), np.ones(8))
        costs = -np.eye(8)
        warm_it += sum(r[5] for r in solve_highs_costs(costs, *model))
        cold_it += sum(solve_highs_arrays(c, *model)[5] for c in costs)
    assert warm_it < cold_it, (warm_it, cold_it)


# --------------------------------------------------------------------------- (d) threads


def test_two_threads_at_once() -> None:
    lps = [lp for _, lp in _lps(31, 400)]
    expected = [solve_highs_arrays(*lp) for lp in lps]
    barrier = threading.Barrier(2)

    def work(part: list[Arrays]) -> tuple[int, list[tuple]]:
        barrier.wait()
        out = [solve_highs_arrays(*lp) for lp in part]
        out += solve_highs_costs(np.vstack([lp[0] for lp in part[:1]] * 3), *part[0][1:])
        return id(H._engine()), out

    with ThreadPoolExecutor(2) as pool:
        futures = [pool.submit(work, lps[0::2]), pool.submit(work, lps[1::2])]
        (id0, out0), (id1, out1) = (f.result() for f in futures)
    assert id0 != id1 and id(H._engine()) not in (id0, id1)
    for out, part_expected in ((out0, expected[0::2]), (out1, expected[1::2])):
        assert all(_same(a, b) for a, b in zip(out[: len(part_expected)], part_expected, strict=True))
        for r in out[len(part_expected):]:
            assert r[0] == part_expected[0][0]
            if r[0] == OPTIMAL:
                assert abs(r[4] - part_expected[0][4]) <= 1e-9 * max(1.0, abs(r[4]))
