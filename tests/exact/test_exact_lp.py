"""The exact engine: rational elimination against plain Fraction arithmetic, the exact simplex
against cddlib's GMP rational LP, whatever the floating-point warm start did."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from _exact_helpers import cdd_lp, needs_cdd
from hypothesis import given, settings
from hypothesis import strategies as st

from quasigrasp.exact import rational
from quasigrasp.exact.simplex import RationalLP, solve_exact

small = st.fractions(min_value=-4, max_value=4, max_denominator=4)


def _ref_rank(m):
    m = [list(map(Fraction, r)) for r in m]
    r = 0
    for col in range(len(m[0])):
        p = next((i for i in range(r, len(m)) if m[i][col]), None)
        if p is None:
            continue
        m[r], m[p] = m[p], m[r]
        for i in range(len(m)):
            if i != r and m[i][col]:
                f = m[i][col] / m[r][col]
                m[i] = [a - f * b for a, b in zip(m[i], m[r], strict=True)]
        r += 1
        if r == len(m):
            break
    return r


@st.composite
def matrices(draw, max_rows=6, max_cols=8):
    m = draw(st.integers(1, max_rows))
    n = draw(st.integers(1, max_cols))
    k = draw(st.integers(0, min(m, n)))  # a product of m x k and k x n: rank <= k
    left = [[draw(small) for _ in range(k)] for _ in range(m)]
    right = [[draw(small) for _ in range(n)] for _ in range(k)]
    return [[sum((left[i][t] * right[t][j] for t in range(k)), Fraction(0)) for j in range(n)] for i in range(m)]


@settings(max_examples=150, deadline=None)
@given(matrices())
def test_rank_null_space_and_pinv_are_exact(m):
    n = len(m[0])
    r = rational.rank(m)
    assert r == _ref_rank(m)
    basis = rational.null_space(m)
    assert len(basis) == n - r
    for v in basis:
        assert all(sum((a * b for a, b in zip(row, v, strict=True)), Fraction(0)) == 0 for row in m)
    for z in rational.left_null_space(m):
        assert all(sum((m[i][j] * z[i] for i in range(len(m))), Fraction(0)) == 0 for j in range(n))
    v = [Fraction(i + 1, 3) for i in range(len(m))]
    x = rational.pinv_apply(m, v)
    # the pseudo-inverse solution: normal equations, and orthogonal to the null space
    res = [sum((a * b for a, b in zip(row, x, strict=True)), Fraction(0)) - vi for row, vi in zip(m, v, strict=True)]
    assert all(sum((m[i][j] * res[i] for i in range(len(m))), Fraction(0)) == 0 for j in range(n))
    assert all(sum((a * b for a, b in zip(b_, x, strict=True)), Fraction(0)) == 0 for b_ in basis)


@settings(max_examples=100, deadline=None)
@given(matrices(max_rows=5, max_cols=5))
def test_inverse_of_a_square_integer_matrix(m):
    ints = [rational.int_row(r)[0] for r in m]
    if len(ints) != len(ints[0]):
        return
    inv = rational.inverse(ints)
    if _ref_rank(ints) < len(ints):
        assert inv is None
        return
    assert inv is not None
    n_inv, den = inv
    k = len(ints)
    assert den > 0
    assert all(sum((Fraction(n_inv[i][t], den) * ints[t][j] for t in range(k)), Fraction(0)) == (i == j)
               for i in range(k) for j in range(k))


def _random_lp(rng):
    m, n = int(rng.integers(1, 6)), int(rng.integers(1, 8))

    def r():
        return Fraction(int(rng.integers(-4, 5)), int(rng.choice([1, 1, 2, 3])))

    a = [[r() for _ in range(n)] for _ in range(m)]
    rl, ru = [], []
    for _ in range(m):
        k = rng.random()
        if k < 0.3:
            v = r()
            rl.append(v)
            ru.append(v)
        elif k < 0.6:
            rl.append(r())
            ru.append(None)
        elif k < 0.8:
            lo = r()
            rl.append(lo)
            ru.append(lo + abs(r()))
        else:
            rl.append(None)
            ru.append(r())
    cl, cu = [], []
    for _ in range(n):
        k = rng.random()
        lo, up = ((Fraction(0), None) if k < 0.5 else (Fraction(-1), Fraction(1)) if k < 0.7
                  else (None, None) if k < 0.85 else (r(), None))
        cl.append(lo)
        cu.append(up)
    return RationalLP([r() for _ in range(n)], a, rl, ru, cl, cu)


def _bound_value(mult, lo, up):
    if mult > 0:
        assert lo is not None
        return mult * lo
    if mult < 0:
        assert up is not None
        return mult * up
    return Fraction(0)


@needs_cdd
@pytest.mark.parametrize("engine", ["auto", "highs"])
def test_exact_simplex_agrees_with_cddlib(engine):
    rng = np.random.default_rng(12)
    seen = set()
    for _ in range(150):
        lp = _random_lp(rng)
        m, n = lp.shape
        s = solve_exact(lp, engine)
        ref, opt = cdd_lp(lp.c, lp.A, lp.row_lower, lp.row_upper, lp.col_lower, lp.col_upper)
        assert s.status == ref
        seen.add(s.status)
        if s.status == "optimal":
            assert s.objective == opt
            for j in range(n):  # c = A^T y + z, exactly
                assert lp.c[j] == sum((lp.A[i][j] * s.row_dual[i] for i in range(m)), Fraction(0)) + s.col_dual[j]
        elif s.status == "infeasible" and s.contradictory is None:
            y, z = s.farkas
            for j in range(n):
                assert sum((lp.A[i][j] * y[i] for i in range(m)), Fraction(0)) + z[j] == 0
            value = sum(_bound_value(y[i], lp.row_lower[i], lp.row_upper[i]) for i in range(m))
            value += sum(_bound_value(z[j], lp.col_lower[j], lp.col_upper[j]) for j in range(n))
            assert value > 0
        elif s.status == "unbounded":
            assert sum((c * r for c, r in zip(lp.c, s.ray, strict=True)), Fraction(0)) < 0
    assert seen == {"optimal", "infeasible", "unbounded"}


def test_a_wrong_warm_start_is_repaired_exactly():
    """A knife-edge LP whose floating-point optimum sits on the wrong basis: the exact answer."""
    eps = Fraction(1, 2**80)  # invisible in floating point next to 1
    lp = RationalLP(c=[Fraction(-1), Fraction(-1)], A=[[Fraction(1), 1 + eps]], row_lower=[None],
                    row_upper=[Fraction(1)], col_lower=[Fraction(0), Fraction(0)], col_upper=[None, None])
    s = solve_exact(lp)
    assert s.status == "optimal" and s.objective == -1 and s.x == [1, 0]
