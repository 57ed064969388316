"""The fast (numba) LP engine against the HiGHS reference engine.

Every comparison asks: same status; on OPTIMAL the same objective (1e-7 relative) and a
fast solution whose own KKT residuals are small (its duals need not equal HiGHS's, which
are not unique on degenerate LPs). Volume comes from seeded numpy loops; hypothesis adds
small integer LPs with many ties.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from collections.abc import Callable, Iterator

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quasigrasp.lp import LinearProgram, LPSolution, LPStatus, solve
from quasigrasp.lp.fast import (
    HAVE_NUMBA,
    INFEASIBLE,
    ITERATION_LIMIT,
    OPTIMAL,
    UNBOUNDED,
    solve_fast,
    solve_fast_basis,
    solve_fast_batch,
    warm_up,
)
from quasigrasp.lp.highs import solve_highs

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")

KKT_TOL = 1e-10  # relative to the size of the solution, see _scale
Generator = Callable[[np.random.Generator], LinearProgram]


@pytest.fixture(scope="module", autouse=True)
def _compiled() -> None:
    warm_up()


def _finite_or_none(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None


def _scale(s: LPSolution) -> float:
    """max(1, |x|, |y|, |z|): KKT residuals of a solution of size S are ~S * eps * cond.
    Well-scaled LPs have S ~ 1; a few random LPs have near-singular optimal bases
    (|x| ~ 1e4, |y| ~ 1e3), where HiGHS's residuals are ~1e-9 too."""
    return max(1.0, *(float(np.max(np.abs(v), initial=0.0))
                      for v in (s.x, s.row_dual, s.col_dual)))


def check_against_highs(p: LinearProgram, fast: LPSolution | None = None) -> LPSolution:
    """Assert the fast answer agrees with HiGHS on ``p``; returns the fast answer."""
    f = solve_fast(p) if fast is None else fast
    h = solve_highs(p)
    assert f.engine == "fast"
    assert f.message == "", f.message  # no fallback on these well-scaled LPs
    if h.status is LPStatus.ERROR:  # HiGHS itself gave up (rare, "Unknown"): settle by KKT
        if f.optimal:
            assert f.kkt_residuals(p).worst() < KKT_TOL * _scale(f)
        return f
    assert f.status is h.status, (f.status, h.status, p)
    if f.optimal:
        tol = 1e-7 * max(1.0, abs(h.objective))
        assert abs(f.objective - h.objective) <= tol, (f.objective, h.objective)
        assert abs(f.objective - float(p.c @ f.x)) <= 1e-12 * max(1.0, abs(f.objective))
        res = f.kkt_residuals(p)
        assert res.worst() < KKT_TOL * _scale(f), res
    elif f.status is LPStatus.UNBOUNDED:
        assert f.objective == -np.inf
    return f


# --------------------------------------------------------------------------- generators


def _bounds_around(rng: np.random.Generator, v: np.ndarray, integral: bool
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Random bounds containing ``v``: equality, one-sided, boxed or free."""
    k = rng.integers(0, 5, size=v.shape[0])
    width = rng.random(v.shape[0]) * 2.0
    lo = np.where(k == 1, -np.inf, v - width)
    up = np.where(k == 2, np.inf, v + width[::-1])
    lo = np.where(k == 0, v, np.where(k == 4, -np.inf, lo))
    up = np.where(k == 0, v, np.where(k == 4, np.inf, up))
    if integral:
        lo, up = np.floor(lo), np.ceil(up)
    return lo, up


def random_lp(rng: np.random.Generator, shape: tuple[int, int] | None = None) -> LinearProgram:
    """Dense LP with a known feasible point (sometimes broken): all row/column bound kinds."""
    m, n = (int(rng.integers(1, 9)), int(rng.integers(1, 22))) if shape is None else shape
    integral = rng.random() < 0.4
    a = rng.normal(size=(m, n))
    if integral:
        a = np.round(a * 1.5)
    if m > 1 and rng.random() < 0.25:  # a duplicated or scaled row
        a[-1] = a[0] * rng.choice([1.0, 2.0, -1.0])
    x0 = np.round(rng.normal(size=n)) if integral else rng.normal(size=n)
    c = rng.normal(size=n)
    if integral:
        c = np.round(c)
    rl, ru = _bounds_around(rng, a @ x0, integral)
    cl, cu = _bounds_around(rng, x0, integral)
    if rng.random() < 0.15:  # try to break feasibility
        i = int(rng.integers(0, m))
        rl[i] = (a @ x0)[i] + 1.0 + 3 * rng.random()
        ru[i] = max(ru[i], rl[i])
    return LinearProgram(c, a, rl, ru, cl, cu)


def bounded_lp(rng: np.random.Generator) -> LinearProgram:
    """Feasible LP with a dual-feasible cost (c = A^T y + z, signs matching the bounds):
    always OPTIMAL, usually with degenerate and non-unique solutions."""
    p = random_lp(rng)
    n = p.num_cols
    x0 = np.clip(rng.normal(size=n), p.col_lower, p.col_upper)
    x0 = np.where(np.isfinite(x0), x0, 0.0)
    ax = p.A @ x0
    rl = np.where(np.isfinite(p.row_lower), np.minimum(p.row_lower, ax), -np.inf)
    ru = np.where(np.isfinite(p.row_upper), np.maximum(p.row_upper, ax), np.inf)

    def mult(lo: np.ndarray, up: np.ndarray) -> np.ndarray:
        k = len(lo)
        u = rng.random(k) * rng.integers(0, 2, size=k)  # many zero multipliers: ties
        s = rng.choice([-1.0, 1.0], size=k)
        s = np.where(np.isfinite(lo) & ~np.isfinite(up), 1.0, s)
        s = np.where(np.isfinite(up) & ~np.isfinite(lo), -1.0, s)
        return np.where(np.isfinite(lo) | np.isfinite(up), s * u, 0.0)

    y = mult(rl, ru)
    z = mult(p.col_lower, p.col_upper)
    c = p.A.T @ y + z
    return LinearProgram(c, p.A, rl, ru, p.col_lower, p.col_upper)


def degenerate_lp(rng: np.random.Generator) -> LinearProgram:
    """Integer LPs with ties: duplicated / redundant rows, rank-deficient equalities,
    zero right-hand sides, fixed variables."""
    m = int(rng.integers(2, 7))
    n = int(rng.integers(2, 12))
    base = rng.integers(-2, 3, size=(max(1, m // 2), n)).astype(float)
    comb = rng.integers(-1, 2, size=(m, base.shape[0])).astype(float)
    a = comb @ base  # rank <= m // 2
    c = rng.integers(-3, 4, size=n).astype(float)
    x0 = rng.integers(0, 2, size=n).astype(float)
    ax = a @ x0
    kind = rng.integers(0, 3, size=m)
    rl = np.where(kind == 2, -np.inf, ax)
    ru = np.where(kind == 1, np.inf, ax)
    cl = np.zeros(n)
    cu = np.where(rng.random(n) < 0.7, 1.0, np.inf)
    cu = np.where(rng.random(n) < 0.1, 0.0, cu)  # fixed at zero
    return LinearProgram(c, a, rl, ru, cl, np.maximum(cu, x0))


def _unit_wrenches(rng: np.random.Generator, n_c: int, spatial: bool) -> np.ndarray:
    """W: one column (n_i, p_i x n_i) per contact, n_i a unit normal."""
    if spatial:
        nrm = rng.normal(size=(n_c, 3))
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        pts = rng.uniform(-1.0, 1.0, size=(n_c, 3))
        return np.hstack([nrm, np.cross(pts, nrm)]).T
    ang = rng.uniform(0.0, 2 * np.pi, size=n_c)
    if rng.random() < 0.3:  # axis-aligned normals: many ties
        ang = np.round(ang / (np.pi / 2)) * (np.pi / 2)
    nrm = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    pts = rng.uniform(-1.0, 1.0, size=(n_c, 2))
    if rng.random() < 0.3:
        pts = np.round(pts)
    mom = pts[:, 0] * nrm[:, 1] - pts[:, 1] * nrm[:, 0]
    return np.vstack([nrm.T, mom])


def velocity_lp(rng: np.random.Generator) -> LinearProgram:
    """Velocity formulation: min -g^T q  s.t.  W^T q >= b, q free."""
    spatial = rng.random() < 0.4
    n_c = int(rng.integers(1, 13 if spatial else 19))
    w = _unit_wrenches(rng, n_c, spatial)
    g = rng.normal(size=w.shape[0])
    b = rng.normal(size=n_c) * rng.integers(0, 2, size=n_c)  # many b_i = 0
    if rng.random() < 0.7:  # -g in the cone of W: bounded; b = W^T q0 - slack: feasible
        g = -w @ (rng.random(n_c) * rng.integers(0, 2, size=n_c))
        b = w.T @ rng.normal(size=w.shape[0]) - rng.random(n_c) * rng.integers(0, 2, size=n_c)
    return LinearProgram(-g, w.T, row_lower=b)


def form_closure_lp(rng: np.random.Generator) -> LinearProgram:
    """Form-closure LP: max d  s.t.  W c = 0,  c_i - d >= 0,  0 <= c <= 1,  d >= 0."""
    spatial = rng.random() < 0.4
    n_c = int(rng.integers(2, 15 if spatial else 10))
    w = _unit_wrenches(rng, n_c, spatial)
    nq = w.shape[0]
    a = np.zeros((nq + n_c, n_c + 1))
    a[:nq, :n_c] = w
    a[nq:, :n_c] = np.eye(n_c)
    a[nq:, n_c] = -1.0
    rl = np.zeros(nq + n_c)
    ru = np.concatenate([np.zeros(nq), np.full(n_c, np.inf)])
    cost = np.zeros(n_c + 1)
    cost[-1] = -1.0
    cl = np.zeros(n_c + 1)
    cu = np.concatenate([np.ones(n_c), [np.inf]])
    return LinearProgram(cost, a, rl, ru, cl, cu)


def _lps(gen: Generator, seed: int, count: int) -> Iterator[LinearProgram]:
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield gen(rng)


VOLUME = [
    (random_lp, 6000),
    (bounded_lp, 5000),
    (degenerate_lp, 6000),
    (velocity_lp, 5000),
    (form_closure_lp, 3000),
]


@pytest.mark.parametrize(("gen", "count"), VOLUME, ids=[g.__name__ for g, _ in VOLUME])
def test_agrees_with_highs(gen: Generator, count: int) -> None:
    statuses: dict[LPStatus, int] = {}
    for p in _lps(gen, 20240 + count, count):
        f = check_against_highs(p)
        statuses[f.status] = statuses.get(f.status, 0) + 1
    if gen in (bounded_lp, form_closure_lp):
        assert statuses.get(LPStatus.OPTIMAL, 0) == count, statuses
    elif gen is degenerate_lp:
        assert statuses.get(LPStatus.OPTIMAL, 0) > 0.7 * count, statuses
    else:
        assert statuses.get(LPStatus.OPTIMAL, 0) > 0.2 * count, statuses


def test_form_closure_measure_known_grasp() -> None:
    """Trinkle's Example 1 (rectangle, four contacts): form closure iff 1.052 < alpha < pi/2."""
    length = 1.0

    def lp(alpha: float) -> LinearProgram:
        w = np.array([[0.0, 0.0, 1.0, -np.cos(alpha)],
                      [1.0, 1.0, 0.0, -np.sin(alpha)],
                      [-length, 0.0, 7 * length / 4, 0.0]])
        a = np.zeros((7, 5))
        a[:3, :4] = w
        a[3:, :4] = np.eye(4)
        a[3:, 4] = -1.0
        return LinearProgram([0, 0, 0, 0, -1.0], a, np.zeros(7),
                             [0, 0, 0, *[np.inf] * 4], np.zeros(5), [1, 1, 1, 1, np.inf])

    # d of Table I: 0.267 at 1.3 and 0.071 at 1.5 (printed and exact to 3 digits); 0 outside the range
    # (at pi/2 the fourth contact's normal (0, -1) makes the null vector's first entry 0)
    for alpha, closure, d in [(0.9, False, 0.0), (1.3, True, 0.267), (1.5, True, 0.071), (np.pi / 2, False, 0.0)]:
        f = check_against_highs(lp(alpha))
        assert f.optimal
        assert (-f.objective > 1e-9) is closure, (alpha, f.objective)
        assert -f.objective == pytest.approx(d, abs=5e-4), (alpha, f.objective)


# --------------------------------------------------------------------------- classics


def beale(as_row: bool) -> LinearProgram:
    """Beale's cycling example: min -3/4 x4 + 150 x5 - 1/50 x6 + 6 x7, optimum -1/20."""
    c = [-0.75, 150.0, -0.02, 6.0]
    rows = [[0.25, -60.0, -0.04, 9.0], [0.5, -90.0, -0.02, 3.0]]
    if as_row:
        return LinearProgram(c, [*rows, [0.0, 0.0, 1.0, 0.0]], row_upper=[0.0, 0.0, 1.0],
                             col_lower=np.zeros(4))
    return LinearProgram(c, rows, row_upper=[0.0, 0.0], col_lower=np.zeros(4),
                         col_upper=[np.inf, np.inf, 1.0, np.inf])


@pytest.mark.parametrize("as_row", [True, False])
@pytest.mark.parametrize("bland_after", [0, 1, 20, 10**9])
def test_beale_cycling_example(as_row: bool, bland_after: int) -> None:
    p = beale(as_row)
    f = solve_fast(p, bland_after=bland_after)
    assert f.optimal and f.message == ""
    assert abs(f.objective - (-0.05)) < 1e-12
    np.testing.assert_allclose(f.x, [0.04, 0.0, 1.0, 0.0], atol=1e-12)
    assert f.kkt_residuals(p).worst() < 1e-12
    check_against_highs(p)


def test_bland_rule_everywhere_agrees() -> None:
    """Pure Bland pricing (bland_after=0) on degenerate LPs still finds the optimum."""
    for p in _lps(degenerate_lp, 7, 1500):
        check_against_highs(p, solve_fast(p, bland_after=0))
    for p in _lps(form_closure_lp, 8, 500):
        check_against_highs(p, solve_fast(p, bland_after=0))


def test_infeasible_unbounded_and_both() -> None:
    # infeasible: x1 + x2 >= 3 with 0 <= x <= 1
    p = LinearProgram([1.0, 1.0], [[1.0, 1.0]], row_lower=[3.0], col_lower=[0, 0],
                      col_upper=[1, 1])
    assert check_against_highs(p).status is LPStatus.INFEASIBLE
    # infeasible equalities: x1 + x2 = 1, x1 + x2 = 2
    p = LinearProgram([0.0, 0.0], [[1.0, 1.0], [1.0, 1.0]], [1.0, 2.0], [1.0, 2.0])
    assert check_against_highs(p).status is LPStatus.INFEASIBLE
    # unbounded: min -x1 s.t. x1 - x2 <= 1, x >= 0
    p = LinearProgram([-1.0, 0.0], [[1.0, -1.0]], row_upper=[1.0], col_lower=[0, 0])
    f = check_against_highs(p)
    assert f.status is LPStatus.UNBOUNDED and f.objective == -np.inf
    # unbounded free variable without rows
    p = LinearProgram([1.0], np.zeros((0, 1)))
    assert check_against_highs(p).status is LPStatus.UNBOUNDED
    # primal and dual infeasible: min -x1 - x2 s.t. x1 - x2 >= 1, -x1 + x2 >= 1, x >= 0
    p = LinearProgram([-1.0, -1.0], [[1.0, -1.0], [-1.0, 1.0]], row_lower=[1.0, 1.0],
                      col_lower=[0, 0])
    assert check_against_highs(p).status is LPStatus.INFEASIBLE
    # contradictory bounds
    p = LinearProgram([1.0], [[1.0]], row_lower=[2.0], row_upper=[1.0])
    assert solve_fast(p).status is LPStatus.INFEASIBLE
    p = LinearProgram([1.0], [[1.0]], col_lower=[2.0], col_upper=[1.0])
    assert solve_fast(p).status is LPStatus.INFEASIBLE


def test_trivial_shapes() -> None:
    # no rows, boxed column
    p = LinearProgram([-2.0, 1.0], np.zeros((0, 2)), col_lower=[0, -1], col_upper=[3, 5])
    f = check_against_highs(p)
    assert f.optimal and f.objective == -7.0
    # fixed variables only
    p = LinearProgram([1.0, 1.0], [[1.0, 1.0]], row_lower=[2.0], row_upper=[2.0],
                      col_lower=[1, 1], col_upper=[1, 1])
    f = check_against_highs(p)
    assert f.optimal and f.objective == 2.0
    # free variable equal to a free row: zero cost, every x is optimal
    p = LinearProgram([0.0], [[1.0]])
    f = check_against_highs(p)
    assert f.optimal and f.objective == 0.0


def test_engine_registered_and_basis() -> None:
    p = beale(True)
    assert solve(p, engine="fast").engine == "fast"
    sol, basis = solve_fast_basis(p)
    assert sol.optimal and basis is not None and basis.shape == (3,)
    assert sorted(set(basis.tolist())) == sorted(basis.tolist())
    # x4 and x6 are positive at the optimum, so they are basic
    assert {0, 2} <= set(basis.tolist())
    _, none = solve_fast_basis(LinearProgram([1.0], np.zeros((0, 1))))
    assert none is None


# --------------------------------------------------------------------------- hypothesis


@st.composite
def small_integer_lps(draw: st.DrawFn) -> LinearProgram:
    m = draw(st.integers(0, 5))
    n = draw(st.integers(1, 7))
    ints = st.integers(-3, 3)
    a = np.array(draw(st.lists(st.lists(ints, min_size=n, max_size=n), min_size=m,
                               max_size=m)), dtype=float).reshape(m, n)
    c = np.array(draw(st.lists(ints, min_size=n, max_size=n)), dtype=float)
    bound = st.one_of(st.just(-np.inf), st.just(np.inf), st.integers(-2, 2).map(float))

    def pairs(k: int) -> tuple[np.ndarray, np.ndarray]:
        lo = np.array(draw(st.lists(bound, min_size=k, max_size=k)), dtype=float)
        up = np.array(draw(st.lists(bound, min_size=k, max_size=k)), dtype=float)
        lo = np.where(lo == np.inf, -np.inf, lo)
        up = np.where(up == -np.inf, np.inf, up)
        return lo, up

    rl, ru = pairs(m)
    cl, cu = pairs(n)
    return LinearProgram(c, a, rl, ru, cl, cu)


@settings(max_examples=400, derandomize=True, deadline=None)
@given(small_integer_lps())
def test_hypothesis_small_integer_lps(p: LinearProgram) -> None:
    check_against_highs(p)


# --------------------------------------------------------------------------- batch API


def _random_3x18(rng: np.random.Generator) -> LinearProgram:
    return random_lp(rng, (3, 18))


@pytest.mark.parametrize("gen", [_random_3x18, velocity_lp, form_closure_lp])
def test_batch_matches_single(gen: Generator) -> None:
    rng = np.random.default_rng(99)
    template = gen(rng)
    m, n = template.A.shape
    lps = []
    while len(lps) < 300:
        p = gen(rng)
        if p.A.shape == (m, n):
            lps.append(p)
    r = solve_fast_batch(
        np.array([p.c for p in lps]), np.array([p.A for p in lps]),
        np.array([p.row_lower for p in lps]), np.array([p.row_upper for p in lps]),
        np.array([p.col_lower for p in lps]), np.array([p.col_upper for p in lps]))
    assert r.x.shape == (300, n) and r.row_dual.shape == (300, m)
    for b, p in enumerate(lps):
        s = solve_fast(p)
        code = {LPStatus.OPTIMAL: OPTIMAL, LPStatus.INFEASIBLE: INFEASIBLE,
                LPStatus.UNBOUNDED: UNBOUNDED}[s.status]
        assert r.status[b] == code
        assert r.iterations[b] == s.iterations
        if s.optimal:
            np.testing.assert_array_equal(r.x[b], s.x)
            np.testing.assert_array_equal(r.row_dual[b], s.row_dual)
            np.testing.assert_array_equal(r.col_dual[b], s.col_dual)
            assert r.objective[b] == pytest.approx(s.objective, rel=1e-14, abs=1e-14)
        else:
            assert np.all(np.isnan(r.x[b]))


def test_batch_broadcasting() -> None:
    """A shared A with per-LP costs (velocity LPs for many external wrenches)."""
    rng = np.random.default_rng(5)
    w = _unit_wrenches(rng, 8, spatial=False)
    b = np.zeros(8)
    g = rng.normal(size=(200, 3))
    r = solve_fast_batch(-g, w.T, row_lower=b)
    for k in range(200):
        p = LinearProgram(-g[k], w.T, row_lower=b)
        s = check_against_highs(p)
        assert r.status[k] == {LPStatus.OPTIMAL: 0, LPStatus.UNBOUNDED: 2}[s.status]
        if s.optimal:
            assert r.objective[k] == pytest.approx(s.objective, abs=1e-12)
    with pytest.raises(ValueError, match=r"^solve_fast_batch: c must be \(B, n\) when A is \(m, n\)$"):
        solve_fast_batch(np.zeros(3), np.zeros((2, 3)))


def test_fallback_on_iteration_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    """With no pivots allowed the kernel reports an iteration limit: HiGHS takes over."""
    import quasigrasp.lp.fast as fast

    monkeypatch.setattr(fast, "_max_iter", lambda m, n: 0)
    p = beale(True)
    s = solve_fast(p)
    assert s.optimal and "HiGHS fallback" in s.message and "iteration limit" in s.message
    assert s.objective == pytest.approx(-0.05)
    ps = [beale(True), LinearProgram([1.0, 0, 0, 0], p.A, p.row_lower, p.row_upper,
                                     [0, 0, 0, 0], [1, 1, 2, 2])]
    args = [np.array([getattr(q, k) for q in ps]) for k in
            ("c", "A", "row_lower", "row_upper", "col_lower", "col_upper")]
    r = solve_fast_batch(*args, fallback=True)
    assert r.status.tolist() == [OPTIMAL, OPTIMAL]  # 2nd is optimal at the start: no pivot
    assert r.objective[0] == pytest.approx(-0.05) and r.objective[1] == 0.0
    r = solve_fast_batch(*args, fallback=False)
    assert r.status.tolist() == [ITERATION_LIMIT, OPTIMAL]


# --------------------------------------------------------------------------- packaging


def _run_python(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                         text=True, timeout=120, check=True)
    return out.stdout.strip()


def test_import_does_not_compile() -> None:
    out = _run_python("""
        import sys
        import quasigrasp, quasigrasp.lp.fast, quasigrasp.batch_kernels
        from quasigrasp.core import jit
        print(jit.is_active(), "numba" in sys.modules)
    """)
    assert out == "False False"


def test_works_without_numba() -> None:
    out = _run_python("""
        import sys
        sys.modules["numba"] = None  # makes "import numba" fail
        import numpy as np
        from quasigrasp.lp import LinearProgram
        from quasigrasp.lp.fast import HAVE_NUMBA, solve_fast, solve_fast_batch, warm_up
        warm_up()
        p = LinearProgram([1.0], [[1.0]], row_lower=[2.0])
        s = solve_fast(p)
        r = solve_fast_batch([[1.0]], [[[1.0]]], row_lower=[[2.0]])
        print(HAVE_NUMBA, s.status.value, s.objective, "HiGHS" in s.message,
              r.status.tolist(), r.objective.tolist())
    """)
    assert out == "False optimal 2.0 True [0] [2.0]"
