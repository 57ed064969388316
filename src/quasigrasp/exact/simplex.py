"""An exact bounded-variable simplex on rational numbers, started from a floating-point basis.

The LP is the form of :mod:`quasigrasp.lp.problem`,

    minimise  c^T x   subject to   rl <= A x <= ru,   cl <= x <= cu

(``None`` for a missing bound), solved as ``[A  -I] [x; s] = 0`` with one logical variable
``s_i`` per row (variable ``n + i``, as the floating-point engines number them). The method
(:func:`solve_exact`):

1. solve the LP in floating point (:mod:`quasigrasp.lp`: the compiled dense simplex, which
   returns its final basis, or HiGHS, whose basis is recovered from the active set);
2. recompute that basis in exact rational arithmetic: the basic solution ``x_B = B^{-1}(-N x_N)``
   and the duals ``y = B^{-T} c_B``, and check primal and dual feasibility exactly;
3. pivot exactly from there (Bland's rule: smallest eligible index enters, smallest index
   leaves among ties, which cannot cycle) when the check fails; a basis that is singular or
   primal infeasible in exact arithmetic is dropped for an exact phase 1 from the all-logical
   basis with one artificial variable per violated row.

The answer is therefore exact whatever the floating-point solver did: ``optimal`` with the
primal ``x``, the row duals ``y`` and the column duals ``z`` (``c = A^T y + z``, the signs of
:mod:`quasigrasp.lp.problem`), ``infeasible`` with a Farkas certificate ``(y, z)``
(``A^T y + z = 0`` and a positive value of the bounds they price), or ``unbounded`` with a
feasible point and a ray.

Arithmetic: each row of A is scaled to integers (by the lcm of its denominators, a power of two
for floats); the basis inverse is kept as an integer matrix over one denominator
(:func:`quasigrasp.exact.rational.inverse`), so the inner products are on Python integers.

>>> from fractions import Fraction as F
>>> lp = RationalLP(c=[F(-1), F(-1)], A=[[F(1), F(2)]], row_lower=[None], row_upper=[F(4)],
...                 col_lower=[F(0), F(0)], col_upper=[F(3), None])
>>> s = solve_exact(lp)
>>> s.status, s.objective, s.x, s.row_dual
('optimal', Fraction(-7, 2), [Fraction(3, 1), Fraction(1, 2)], [Fraction(-1, 2)])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from math import gcd, lcm

import numpy as np

from ..tolerances import DEFAULT_TOLERANCES
from .rational import int_row, inverse

__all__ = ["ExactLPSolution", "Prepared", "RationalLP", "prepared", "solve_exact"]

Bound = Fraction | None
ZERO, ONE = Fraction(0), Fraction(1)


@dataclass
class RationalLP:
    """``min c^T x  s.t.  rl <= A x <= ru,  cl <= x <= cu`` in Fractions (None: no bound).

    The integer form of A and the floats of A and the bounds are computed once, on the first
    solve: an LP solved again with another cost ``c`` (a family of LPs) reuses them, so A and the
    bounds must not be changed after a solve, only ``c``."""

    c: list[Fraction]
    A: list[list[Fraction]]
    row_lower: list[Bound]
    row_upper: list[Bound]
    col_lower: list[Bound]
    col_upper: list[Bound]
    #: optional, known already: A's rows as integers times a positive scale each (``ints[i] =
    #: scale[i] * A[i]``), and A as floats
    int_rows: tuple[list[list[int]], list[int]] | None = field(default=None, repr=False, compare=False)
    float_a: np.ndarray | None = field(default=None, repr=False, compare=False)
    _static: dict[str, object] = field(default_factory=dict, repr=False, compare=False)

    @property
    def shape(self) -> tuple[int, int]:
        return len(self.A), len(self.c)

    def to_float(self) -> tuple[np.ndarray, ...]:
        """``(c, A, rl, ru, cl, cu)`` as float arrays (for the floating-point warm start)."""
        def vec(values: Sequence[Bound], fill: float) -> np.ndarray:
            return np.array([fill if v is None else _float(v) for v in values], dtype=np.float64)

        m, n = self.shape
        static = self._static.get("floats")
        if static is None:
            a = self.float_a if self.float_a is not None else np.array(
                [[_float(v) for v in row] for row in self.A], dtype=np.float64).reshape(m, n)
            static = self._static["floats"] = (a, vec(self.row_lower, -np.inf), vec(self.row_upper, np.inf),
                                               vec(self.col_lower, -np.inf), vec(self.col_upper, np.inf))
        return (vec(self.c, 0.0), *static)  # type: ignore[misc]


class Prepared:
    """A constraint matrix in the three forms the solver uses, computed once: rows of Fractions,
    integer rows with their scales (``ints[i] = scale[i] * rows[i]``) and floats. Column subsets
    and an extra column keep the integer form (a scale need not be the least one)."""

    def __init__(self, rows: Sequence[Sequence[Fraction]], ints: list[list[int]] | None = None,
                 scale: list[int] | None = None, floats: np.ndarray | None = None) -> None:
        self.rows = [list(r) for r in rows]
        if ints is None or scale is None:
            pairs = [int_row(r) for r in self.rows]
            ints, scale = [p[0] for p in pairs], [p[1] for p in pairs]
        self.ints, self.scale = ints, scale
        m = len(self.rows)
        n = len(self.rows[0]) if m else 0
        self.floats = floats if floats is not None else np.array(
            [[_float(v) for v in r] for r in self.rows], dtype=np.float64).reshape(m, n)

    def columns(self, cols: Sequence[int]) -> Prepared:
        idx = list(cols)
        return Prepared([[r[j] for j in idx] for r in self.rows], [[r[j] for j in idx] for r in self.ints],
                        self.scale, np.ascontiguousarray(self.floats[:, idx]))

    def with_column(self, values: Sequence[Fraction]) -> Prepared:
        ints, scale = [], []
        for row, s, v in zip(self.ints, self.scale, values, strict=True):
            v = Fraction(v)
            k = v.denominator // gcd(v.denominator, s)  # the factor that makes s * v integral
            ints.append([a * k for a in row] + [v.numerator * (s * k // v.denominator)])
            scale.append(s * k)
        col = np.array([_float(Fraction(v)) for v in values], dtype=np.float64)
        return Prepared([[*r, Fraction(v)] for r, v in zip(self.rows, values, strict=True)], ints, scale,
                        np.column_stack([self.floats, col]))

    def lp(self, c: list[Fraction], row_lower: list[Bound], row_upper: list[Bound], col_lower: list[Bound],
           col_upper: list[Bound]) -> RationalLP:
        return RationalLP(c, self.rows, row_lower, row_upper, col_lower, col_upper,
                          int_rows=(self.ints, self.scale), float_a=self.floats)


_PREPARED: dict[int, tuple[object, Prepared]] = {}


def prepared(rows: Sequence[Sequence[Fraction]]) -> Prepared:
    """The :class:`Prepared` form of an immutable matrix (a tuple of tuples), cached by identity."""
    hit = _PREPARED.get(id(rows))
    if hit is not None and hit[0] is rows:
        return hit[1]
    p = Prepared(rows)
    if isinstance(rows, tuple):
        if len(_PREPARED) > 64:
            _PREPARED.clear()
        _PREPARED[id(rows)] = (rows, p)
    return p


@dataclass
class ExactLPSolution:
    """The exact answer. ``optimal``: ``x``, ``row_dual`` y, ``col_dual`` z, ``objective``,
    ``basis`` (the basic variable of each row; ``n + i`` is row i's logical);
    ``infeasible``: ``farkas = (y, z)`` with ``A^T y + z = 0`` pricing the bounds positive (or
    ``contradictory`` = j: column j's lower bound exceeds its upper one);
    ``unbounded``: a feasible ``x`` and a ``ray``. ``pivots`` counts the exact pivots,
    ``warm`` says whether the floating-point basis was used as the start."""

    status: str
    x: list[Fraction] | None = None
    row_dual: list[Fraction] | None = None
    col_dual: list[Fraction] | None = None
    objective: Fraction | None = None
    basis: tuple[int, ...] = ()
    ray: list[Fraction] | None = None
    farkas: tuple[list[Fraction], list[Fraction]] | None = None
    pivots: int = 0
    warm: bool = False
    contradictory: int | None = None  # infeasible because column j has lower > upper bound
    state: dict[int, Fraction] = field(default_factory=dict, repr=False)  # nonbasic values, to restart


def _float(v: Fraction | int) -> float:
    """``float(v)``, correctly rounded (int true division), without Fraction's slow ``__float__``."""
    return v.numerator / v.denominator if isinstance(v, Fraction) else float(v)


def _sign(v: int) -> int:
    return (v > 0) - (v < 0)


class _Tableau:
    """The working problem ``[A_int  -I  art] v = 0`` with bounds and costs (see the module)."""

    def __init__(self, lp: RationalLP) -> None:
        m, n = lp.shape
        self.m, self.n = m, n
        static = lp._static.get("integer")
        if static is None:
            if lp.int_rows is not None:
                rows, scale = lp.int_rows
            else:
                scale = []
                rows = []
                for row in lp.A:
                    ints, s = int_row(row)
                    rows.append(ints)
                    scale.append(s)
            # sparse columns: (row, value) pairs
            cols = [[(i, rows[i][j]) for i in range(m) if rows[i][j] != 0] for j in range(n)]
            cols += [[(i, -1)] for i in range(m)]
            lo: list[Bound] = list(lp.col_lower)
            up: list[Bound] = list(lp.col_upper)
            for i in range(m):
                rl, ru = lp.row_lower[i], lp.row_upper[i]
                lo.append(None if rl is None else rl * scale[i])
                up.append(None if ru is None else ru * scale[i])
            static = lp._static["integer"] = (scale, cols, lo, up)
        scale, cols, lo, up = static  # type: ignore[misc]
        self.scale: list[int] = scale
        self.cols: list[list[tuple[int, int]]] = list(cols)  # artificials may be appended
        self.lo: list[Bound] = list(lo)
        self.up: list[Bound] = list(up)
        self.cost: list[Fraction] = [Fraction(v) for v in lp.c] + [Fraction(0)] * m
        self.pivots = 0

    # ------------------------------------------------------------------ helpers
    def add_artificial(self, row: int, sign: int) -> int:
        self.cols.append([(row, sign)])
        self.lo.append(Fraction(0))
        self.up.append(None)
        self.cost.append(Fraction(0))
        return len(self.cols) - 1

    def resting_value(self, j: int) -> Fraction:
        lo, up = self.lo[j], self.up[j]
        if lo is not None:
            return lo
        return up if up is not None else Fraction(0)

    def factor(self, head: list[int]) -> tuple[list[list[int]], int] | None:
        m = self.m
        b = [[0] * m for _ in range(m)]
        for k, j in enumerate(head):
            for i, v in self.cols[j]:
                b[i][k] = v
        return inverse(b)

    def basic_values(self, head: list[int], inv: tuple[list[list[int]], int], values: dict[int, Fraction]
                     ) -> list[Fraction]:
        """``x_B = B^{-1} (-N x_N)``."""
        m = self.m
        nz = [(j, v) for j, v in values.items() if v != 0]
        den_l = 1
        for _, v in nz:
            den_l = lcm(den_l, v.denominator)
        rhs = [0] * m
        for j, v in nz:
            f = v.numerator * (den_l // v.denominator)
            for i, a in self.cols[j]:
                rhs[i] -= a * f
        n_inv, den = inv
        d = den * den_l
        return [Fraction(sum(a * b for a, b in zip(n_inv[i], rhs, strict=True)), d) for i in range(m)]

    def duals(self, head: list[int], inv: tuple[list[list[int]], int], cost: list[Fraction]
              ) -> tuple[list[int], int]:
        """``y = B^{-T} c_B`` as ``(numerators, denominator)`` (denominator > 0)."""
        m = self.m
        cb = [cost[j] for j in head]
        den_l = 1
        for v in cb:
            den_l = lcm(den_l, v.denominator)
        cbi = [v.numerator * (den_l // v.denominator) for v in cb]
        n_inv, den = inv
        y = [sum(n_inv[k][i] * cbi[k] for k in range(m)) for i in range(m)]
        return y, den * den_l

    def reduced_sign(self, j: int, cost: list[Fraction], y: list[int], yden: int) -> int:
        dot = 0
        for i, a in self.cols[j]:
            dot += a * y[i]
        c = cost[j]
        return _sign(c.numerator * yden - c.denominator * dot)

    def reduced_cost(self, j: int, cost: list[Fraction], y: list[int], yden: int) -> Fraction:
        dot = 0
        for i, a in self.cols[j]:
            dot += a * y[i]
        return cost[j] - Fraction(dot, yden)

    def feasible(self, j: int, v: Fraction) -> bool:
        lo, up = self.lo[j], self.up[j]
        return (lo is None or v >= lo) and (up is None or v <= up)

    # ------------------------------------------------------------------ the simplex
    def run(self, head: list[int], values: dict[int, Fraction], cost: list[Fraction], max_iter: int,
            first: tuple[tuple[list[list[int]], int], list[Fraction]] | None = None
            ) -> tuple[str, list[Fraction], tuple[list[int], int], int, int]:
        """Bland's primal simplex from a primal-feasible basis: ``(status, x_B, y, entering, dir)``
        (``entering``/``dir`` the ray of an unbounded LP; ``first`` the basis inverse and x_B of
        the start, when known)."""
        m = self.m
        for _ in range(max_iter):
            if first is not None:
                inv, xb = first
                first = None
            else:
                factored = self.factor(head)
                if factored is None:
                    raise RuntimeError("exact simplex: singular basis")
                inv = factored
                xb = self.basic_values(head, inv, values)
            y, yden = self.duals(head, inv, cost)
            basic = set(head)
            enter, direction = -1, 0
            for j in range(len(self.cols)):
                if j in basic:
                    continue
                lo, up = self.lo[j], self.up[j]
                if lo is not None and up is not None and lo == up:
                    continue
                s = self.reduced_sign(j, cost, y, yden)
                if s == 0:
                    continue
                v = values[j]
                if s < 0 and (up is None or v < up):
                    enter, direction = j, 1
                elif s > 0 and (lo is None or v > lo):
                    enter, direction = j, -1
                if enter >= 0:
                    break
            if enter < 0:
                return "optimal", xb, (y, yden), -1, 0
            n_inv, den = inv
            col = [0] * m
            for i, a in self.cols[enter]:
                col[i] = a
            alpha = [Fraction(sum(n_inv[i][k] * col[k] for k in range(m)), den) for i in range(m)]
            # ratio test: x_B(t) = x_B - t * direction * alpha
            best: Fraction | None = None
            leave = -1
            lo_q, up_q = self.lo[enter], self.up[enter]
            if lo_q is not None and up_q is not None:
                best = up_q - lo_q
            for r in range(m):
                a = alpha[r] * direction
                if a == 0:
                    continue
                j = head[r]
                if a > 0:
                    bound = self.lo[j]
                    if bound is None:
                        continue
                    t = (xb[r] - bound) / a
                else:
                    bound = self.up[j]
                    if bound is None:
                        continue
                    t = (bound - xb[r]) / -a
                if best is None or t < best or (t == best and leave >= 0 and j < head[leave]):
                    best, leave = t, r
            if best is None:
                return "unbounded", xb, (y, yden), enter, direction
            self.pivots += 1
            if leave < 0:  # the entering variable moves to its other bound
                values[enter] = up_q if direction > 0 else lo_q  # type: ignore[assignment]
                continue
            j_out = head[leave]
            a = alpha[leave] * direction
            values[j_out] = self.lo[j_out] if a > 0 else self.up[j_out]  # type: ignore[assignment]
            head[leave] = enter
            del values[enter]
        raise RuntimeError("exact simplex: iteration limit")


def _float_basis(lp: RationalLP, engine: str) -> tuple[list[int], dict[int, float]] | str:
    """A starting basis from floating point: ``(head, values of the nonbasic variables)`` (their
    floats, to tell which bound each sits at), or the float status when it found no optimum."""
    from ..core.jit import resolve_engine
    from ..lp import LinearProgram, solve
    from ..lp.fast import HAVE_NUMBA, solve_fast_basis

    m, n = lp.shape
    c, a, rl, ru, cl, cu = lp.to_float()
    # rows scaled to unit largest entry: the same basis, better conditioned (a grasp in millimetres)
    norms = np.abs(a).max(axis=1) if n else np.ones(m)
    norms[norms == 0] = 1.0
    problem = LinearProgram(c, a / norms[:, None], rl / norms, ru / norms, cl, cu)
    head = None
    engine = resolve_engine(engine)
    if engine == "fast" and HAVE_NUMBA:
        sol, head_arr = solve_fast_basis(problem)
        if head_arr is not None:
            head = [int(h) for h in head_arr]
    else:
        sol = solve(problem, engine)
    if not sol.optimal:
        return sol.status.value
    x = sol.x
    act = problem.A @ x
    if head is None:
        vals = np.concatenate([x, act])
        head = _basis_from_point(problem.A, vals, np.concatenate([cl, rl / norms]),
                                 np.concatenate([cu, ru / norms]))
        if head is None:
            return "no basis"
    vals = np.concatenate([x, act * norms])  # in the units of lp: x and the row activities A x
    return head, {j: float(vals[j]) for j in range(n + m)}


def _basis_from_point(a: np.ndarray, vals: np.ndarray, lo: np.ndarray, up: np.ndarray) -> list[int] | None:
    """A basis for a solution without one (HiGHS): the variables strictly inside their bounds
    first (they must be basic), then the others by distance from their nearest bound, each kept
    when its column is independent of those chosen (logical columns complete it)."""
    m, n = a.shape
    full = np.hstack([a, -np.eye(m)])
    dist = np.minimum(np.abs(vals - lo), np.abs(up - vals))
    dist = np.where(np.isnan(dist), np.inf, dist)
    order = sorted(range(n + m), key=lambda j: (-dist[j], j))
    chosen: list[int] = []
    for j in order:
        trial = full[:, [*chosen, j]]
        if np.linalg.matrix_rank(trial, tol=DEFAULT_TOLERANCES.rank * max(1.0, np.abs(trial).max())) == len(chosen) + 1:
            chosen.append(j)
            if len(chosen) == m:
                return chosen
    return None


def _nonbasic_values(t: _Tableau, head: list[int], floats: dict[int, float]) -> dict[int, Fraction]:
    """Each nonbasic variable at the bound its float value (x_j, or the row activity for a
    logical) is nearest to (0 if free)."""
    values: dict[int, Fraction] = {}
    basic = set(head)
    for j in range(len(t.cols)):
        if j in basic:
            continue
        lo, up = t.lo[j], t.up[j]
        v = floats.get(j, 0.0)
        if j >= t.n:
            v *= t.scale[j - t.n]  # the logical of the integer-scaled row
        if lo is not None and up is not None:
            values[j] = lo if abs(v - _float(lo)) <= abs(_float(up) - v) else up
        elif lo is not None:
            values[j] = lo
        elif up is not None:
            values[j] = up
        else:
            values[j] = Fraction(0)
    return values


def _phase_one(t: _Tableau, max_iter: int) -> tuple[bool, list[int], dict[int, Fraction], list[Fraction] | None,
                                                     tuple[list[int], int] | None, list[int]]:
    """The all-logical start with artificials; ``(feasible, head, values, x_B, phase-1 duals, artificials)``."""
    n, m = t.n, t.m
    values: dict[int, Fraction] = {j: t.resting_value(j) for j in range(n)}
    act = [Fraction(0)] * m
    for j in range(n):
        v = values[j]
        if v != 0:
            for i, a in t.cols[j]:
                act[i] += a * v
    head: list[int] = []
    arts: list[int] = []
    for i in range(m):
        j = n + i
        lo, up = t.lo[j], t.up[j]
        if (lo is None or act[i] >= lo) and (up is None or act[i] <= up):
            head.append(j)
            continue
        bound = lo if lo is not None and act[i] < lo else up
        assert bound is not None
        values[j] = bound
        k = t.add_artificial(i, 1 if bound - act[i] > 0 else -1)
        arts.append(k)
        head.append(k)
    if not arts:
        return True, head, values, None, None, arts
    cost1 = [Fraction(0)] * len(t.cols)
    for k in arts:
        cost1[k] = Fraction(1)
    status, xb, y, _, _ = t.run(head, values, cost1, max_iter)
    assert status == "optimal"  # bounded below by 0
    total = sum((xb[r] for r, j in enumerate(head) if j in set(arts)), Fraction(0))
    total += sum((values[k] for k in arts if k in values), Fraction(0))
    for k in arts:
        t.up[k] = Fraction(0)  # from here on the artificials are fixed at 0
    return total == 0, head, values, xb, y, arts


def _elastic_farkas(lp: RationalLP, engine: str) -> tuple[list[Fraction], list[Fraction]] | None:
    """A Farkas pair of ``lp`` from its elastic form ``min 1^T (p + q)  s.t.  rl <= A x + p - q <= ru``
    (same column bounds, ``p, q >= 0``), or None when that optimum is 0 (``lp`` is feasible). At
    its optimum ``c = A^T y + z`` with zero cost on x gives ``A^T y + z_x = 0``, and the bounds
    priced by (y, z_x) sum to the optimum (p and q sit at their lower bound 0)."""
    m, n = lp.shape
    eye = [[ONE if i == k else ZERO for k in range(m)] for i in range(m)]
    a = [[*lp.A[i], *eye[i], *(-v for v in eye[i])] for i in range(m)]
    el = RationalLP(c=[ZERO] * n + [ONE] * (2 * m), A=a, row_lower=list(lp.row_lower), row_upper=list(lp.row_upper),
                    col_lower=[*lp.col_lower, *([ZERO] * (2 * m))], col_upper=[*lp.col_upper, *([None] * (2 * m))])
    sol = solve_exact(el, engine, elastic=True)
    if sol.status != "optimal" or sol.objective == 0:
        return None
    assert sol.row_dual is not None and sol.col_dual is not None
    return list(sol.row_dual), list(sol.col_dual[:n])


def solve_exact(lp: RationalLP, engine: str = "auto", start: ExactLPSolution | None = None,
                max_iter: int | None = None, elastic: bool = False, col_duals: bool = True) -> ExactLPSolution:
    """Solve ``lp`` exactly (see the module docstring). ``start``: a previous exact solution of an
    LP with the same constraints (a new cost only), whose basis is then the start instead of a
    floating-point solve. ``engine`` picks the floating-point solver ("auto", "fast", "highs").
    ``col_duals=False`` skips the column duals of an optimum (None then). (``elastic``: ``lp`` is an
    elastic form, see :func:`_elastic_farkas`.)"""
    for j, (lo, up) in enumerate(zip(lp.col_lower, lp.col_upper, strict=True)):
        if lo is not None and up is not None and lo > up:  # no Farkas pair prices one variable twice
            return ExactLPSolution("infeasible", contradictory=j)
    t = _Tableau(lp)
    n, m = t.n, t.m
    limit = max_iter if max_iter is not None else 200 + 50 * (n + 2 * m)
    head: list[int] | None = None
    values: dict[int, Fraction] = {}
    warm = False
    if start is not None and start.basis and len(start.basis) == m and max(start.basis) < n + m:
        head = list(start.basis)
        values = {j: v for j, v in start.state.items() if j < n + m}
    else:
        fb = _float_basis(lp, engine)
        if isinstance(fb, tuple):
            head = fb[0]
            values = _nonbasic_values(t, head, fb[1])
    first = None
    if head is not None:
        inv = t.factor(head)
        xb0 = None if inv is None else t.basic_values(head, inv, values)
        if inv is None or xb0 is None or not all(t.feasible(j, v) for j, v in zip(head, xb0, strict=True)):
            head = None
        else:
            warm = True
            first = (inv, xb0)
    if head is None and not elastic:
        # no feasible start from floating point: decide feasibility by the elastic LP (always
        # feasible), itself started from floating point; a Farkas pair comes from its duals
        farkas = _elastic_farkas(lp, engine)
        if farkas is not None:
            return ExactLPSolution("infeasible", farkas=farkas, pivots=t.pivots)
    if head is None:
        ok, head, values, _, y1, _ = _phase_one(t, limit)
        if not ok:
            assert y1 is not None
            y_num, yden = y1
            y = [Fraction(y_num[i] * t.scale[i], yden) for i in range(m)]
            z = [-Fraction(sum(a * y_num[i] for i, a in t.cols[j]), yden) for j in range(n)]
            return ExactLPSolution("infeasible", farkas=(y, z), pivots=t.pivots)
    status, xb, (y_num, yden), enter, direction = t.run(head, values, t.cost, limit, first)
    x_all = dict(values)
    for r, j in enumerate(head):
        x_all[j] = xb[r]
    x = [x_all[j] for j in range(n)]
    state = {j: v for j, v in values.items() if j < n + m}
    if status == "unbounded":
        inv = t.factor(head)
        assert inv is not None
        n_inv, den = inv
        col = [0] * m
        for i, a in t.cols[enter]:
            col[i] = a
        ray_all = {enter: Fraction(direction)}
        for r, j in enumerate(head):
            ray_all[j] = -direction * Fraction(sum(n_inv[r][k] * col[k] for k in range(m)), den)
        ray = [ray_all.get(j, Fraction(0)) for j in range(n)]
        return ExactLPSolution("unbounded", x=x, ray=ray, pivots=t.pivots, warm=warm, basis=tuple(head),
                               state=state)
    y = [Fraction(y_num[i] * t.scale[i], yden) for i in range(m)]
    z = [t.reduced_cost(j, t.cost, y_num, yden) for j in range(n)] if col_duals else None
    objective = sum((ci * xi for ci, xi in zip(lp.c, x, strict=True) if ci), Fraction(0))
    return ExactLPSolution("optimal", x=x, row_dual=y, col_dual=z, objective=objective, basis=tuple(head),
                           pivots=t.pivots, warm=warm, state=state)
