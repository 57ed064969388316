"""Exact linear algebra on rational matrices, by fraction-free (Bareiss) elimination on integers.

A rational matrix is a list of rows of :class:`~fractions.Fraction` (or ints). Each row is
scaled to integers by the least common multiple of its denominators; elimination then runs on
Python integers, every division exact (Sylvester's identity), with no gcd per operation, which
is what makes it several times faster than elimination on Fractions. Results are returned as
Fractions (or as an integer matrix with one common denominator).

* :func:`echelon` - the reduced row echelon form, as integers over one denominator, and the pivots;
* :func:`rank`, :func:`null_space`, :func:`left_null_space`;
* :func:`inverse` - ``B^{-1}`` of a square integer matrix as ``(N, den)``, ``B^{-1} = N / den``;
* :func:`solve_consistent` - one solution of ``M x = v`` when there is one;
* :func:`pinv_apply` - the Moore-Penrose pseudo-inverse ``M^+ v``, exactly.

>>> from fractions import Fraction as F
>>> rank([[1, 2], [2, 4]]), null_space([[1, 2], [2, 4]])
(1, [[Fraction(-2, 1), Fraction(1, 1)]])
>>> pinv_apply([[1, 1]], [F(1)])
[Fraction(1, 2), Fraction(1, 2)]
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from math import lcm

__all__ = [
    "IntRows",
    "Rational",
    "as_fraction",
    "echelon",
    "int_row",
    "inverse",
    "left_null_space",
    "null_space",
    "pinv_apply",
    "rank",
    "solve_consistent",
    "transpose",
]

Rational = Fraction | int
Matrix = Sequence[Sequence[Rational]]


def as_fraction(value: object) -> Fraction:
    """``value`` as a Fraction: a float's exact binary value, an int, or a Fraction."""
    if isinstance(value, Fraction):
        return value
    if isinstance(value, int | float):
        return Fraction(value)
    return Fraction(float(value))  # numpy scalars


def int_row(row: Sequence[Rational]) -> tuple[list[int], int]:
    """``(ints, scale)`` with ``ints = scale * row`` exactly, ``scale`` a positive integer."""
    scale = 1
    for v in row:
        if isinstance(v, Fraction) and v.denominator != 1:
            scale = lcm(scale, v.denominator)
    if scale == 1:
        return [int(v) for v in row], 1
    return [v.numerator * (scale // v.denominator) if isinstance(v, Fraction) else int(v) * scale
            for v in row], scale


def _common(v: Sequence[Rational]) -> tuple[list[int], int]:
    """``(ints, den)`` with ``v = ints / den`` (den > 0, the lcm of the denominators)."""
    den = 1
    for x in v:
        if isinstance(x, Fraction) and x.denominator != 1:
            den = lcm(den, x.denominator)
    return [x.numerator * (den // x.denominator) if isinstance(x, Fraction) else int(x) * den for x in v], den


class IntRows:
    """A rational matrix as integer rows and row scales (``M = diag(1/scale) ints``), for fast
    exact products: :meth:`mul` (``M c``), :meth:`tmul` (``M^T y``), :meth:`row_sums`.

    >>> m = IntRows([[Fraction(1, 2), 1], [0, Fraction(1, 3)]])
    >>> m.mul([1, 1]), m.tmul([1, 3])
    ([Fraction(3, 2), Fraction(1, 3)], [Fraction(1, 2), Fraction(2, 1)])
    """

    def __init__(self, m: Matrix) -> None:
        pairs = [int_row(r) for r in m]
        self.ints = [p[0] for p in pairs]
        self.scale = [p[1] for p in pairs]
        self.shape = (len(m), len(m[0]) if m else 0)

    @classmethod
    def from_ints(cls, ints: list[list[int]], scale: list[int]) -> IntRows:
        self = cls.__new__(cls)
        self.ints, self.scale = ints, scale
        self.shape = (len(ints), len(ints[0]) if ints else 0)
        return self

    def mul(self, c: Sequence[Rational]) -> list[Fraction]:
        ci, den = _common(c)
        return [Fraction(sum(a * b for a, b in zip(row, ci, strict=True)), den * s)
                for row, s in zip(self.ints, self.scale, strict=True)]

    def tmul(self, y: Sequence[Rational]) -> list[Fraction]:
        u, den = _common([Fraction(v) / s for v, s in zip(y, self.scale, strict=True)])
        n = self.shape[1]
        nz = [(row, ui) for row, ui in zip(self.ints, u, strict=True) if ui]
        return [Fraction(sum(row[j] * ui for row, ui in nz), den) for j in range(n)]

    def row_sums(self) -> list[Fraction]:
        return [Fraction(sum(row), s) for row, s in zip(self.ints, self.scale, strict=True)]


def transpose(m: Matrix) -> list[list[Rational]]:
    return [list(col) for col in zip(*m, strict=True)] if m else []


def _gauss_jordan(rows: list[list[int]], ncols: int) -> tuple[list[list[int]], list[int], int]:
    """Fraction-free Gauss-Jordan elimination of an integer matrix, in place.

    Returns ``(rows, pivots, den)``: the first ``len(pivots)`` rows hold ``den`` times the
    reduced row echelon form (each pivot entry equal to ``den``, zeros elsewhere in the pivot
    columns), the remaining rows are zero. ``den`` is the last pivot (nonzero, possibly negative).
    """
    m = len(rows)
    prev = 1
    r = 0
    pivots: list[int] = []
    for col in range(ncols):
        if r == m:
            break
        p = next((i for i in range(r, m) if rows[i][col] != 0), -1)
        if p < 0:
            continue
        if p != r:
            rows[p], rows[r] = rows[r], rows[p]
        prow = rows[r]
        piv = prow[col]
        for i in range(m):
            if i == r:
                continue
            row = rows[i]
            f = row[col]
            if f == 0:
                if piv != prev:
                    rows[i] = [(piv * a) // prev for a in row]
                continue
            rows[i] = [(piv * a - f * b) // prev for a, b in zip(row, prow, strict=True)]
        prev = piv
        pivots.append(col)
        r += 1
    # invariant: after each step every pivot row has the current pivot on its pivot entry (a
    # finished row is multiplied by piv / prev, exactly), and rows past the rank are zero
    return rows, pivots, prev


def echelon(m: Matrix) -> tuple[list[list[int]], list[int], int]:
    """``(R, pivots, den)`` with ``R / den`` the reduced row echelon form of ``m`` (its nonzero
    rows only) and ``pivots`` its pivot columns."""
    if not m:
        return [], [], 1
    ncols = len(m[0])
    rows = [int_row(r)[0] for r in m]
    rows, pivots, den = _gauss_jordan(rows, ncols)
    return rows[: len(pivots)], pivots, den


def rank(m: Matrix) -> int:
    """The exact rank of ``m``."""
    return len(echelon(m)[1])


def null_space(m: Matrix, ncols: int | None = None) -> list[list[Fraction]]:
    """A basis (as vectors) of ``{x : m x = 0}``; ``ncols`` for a matrix with no rows."""
    n = len(m[0]) if m else (ncols or 0)
    rows, pivots, den = echelon(m) if m else ([], [], 1)
    free = [j for j in range(n) if j not in set(pivots)]
    basis = []
    for f in free:
        v = [Fraction(0)] * n
        v[f] = Fraction(1)
        for i, p in enumerate(pivots):
            v[p] = Fraction(-rows[i][f], den)
        basis.append(v)
    return basis


def left_null_space(m: Matrix) -> list[list[Fraction]]:
    """A basis of ``{z : m^T z = 0}``."""
    return null_space(transpose(m), ncols=len(m))


def inverse(b: Sequence[Sequence[int]]) -> tuple[list[list[int]], int] | None:
    """``(N, den)`` with ``b^{-1} = N / den`` (``den > 0``) for a square integer matrix, or None
    when it is singular."""
    k = len(b)
    rows = [[*map(int, b[i]), *([0] * i), 1, *([0] * (k - i - 1))] for i in range(k)]
    rows, pivots, den = _gauss_jordan(rows, k)
    if len(pivots) < k or pivots[-1] != k - 1:
        return None
    inv = [row[k:] for row in rows]
    if den < 0:
        inv = [[-a for a in row] for row in inv]
        den = -den
    return inv, den


def solve_consistent(m: Matrix, v: Sequence[Rational]) -> list[Fraction] | None:
    """One solution x of ``m x = v`` (free variables 0), or None if there is none."""
    if not m:
        return []
    n = len(m[0])
    aug = [[*r, vi] for r, vi in zip(m, v, strict=True)]
    rows = []
    for r in aug:
        ints, _ = int_row(r)
        rows.append(ints)
    rows, pivots, den = _gauss_jordan(rows, n + 1)
    if pivots and pivots[-1] == n:
        return None  # a row 0 = nonzero
    x = [Fraction(0)] * n
    for i, p in enumerate(pivots):
        x[p] = Fraction(rows[i][n], den)
    return x


def _matmul(a: Matrix, b: Matrix) -> list[list[Fraction]]:
    bt = transpose(b)
    return [[sum((x * y for x, y in zip(row, col, strict=True)), Fraction(0)) for col in bt] for row in a]


def pinv_apply(m: Matrix, v: Sequence[Rational]) -> list[Fraction]:
    """``m^+ v`` exactly: with the full-rank factorisation ``m = C F`` (F the nonzero rows of the
    reduced echelon form, C the pivot columns of m), ``m^+ = F^T (F F^T)^{-1} (C^T C)^{-1} C^T``.
    """
    if not m:
        return []
    n = len(m[0])
    rows, pivots, den = echelon(m)
    if not pivots:
        return [Fraction(0)] * n
    f = [[Fraction(a, den) for a in row] for row in rows]
    c = [[Fraction(r[p]) for p in pivots] for r in m]
    ct = transpose(c)
    ctv = [sum((Fraction(x) * y for x, y in zip(col, v, strict=True)), Fraction(0)) for col in ct]
    # (C^T C) u = C^T v, then (F F^T) w = u, then x = F^T w
    u = solve_consistent(_matmul(ct, c), ctv)
    assert u is not None  # C has full column rank
    w = solve_consistent(_matmul(f, transpose(f)), u)
    assert w is not None  # F has full row rank
    return [sum((f[i][j] * w[i] for i in range(len(f))), Fraction(0)) for j in range(n)]
