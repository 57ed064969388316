"""Form closure and strong force closure in exact rational arithmetic (Section III-A, III-C).

:func:`exact_form_closure` solves the LP (25)-(28) with the box ``-1 <= c <= 1`` in the n_q-row
form of :func:`quasigrasp.core.closure.form_closure_box` (``c = (r 1 + v) / (1 + r)``,
``max r  s.t.  W v + (W 1) r = 0,  0 <= v <= 1,  r >= 0``; ``d = r / (1 + r)``), exactly
(:func:`quasigrasp.exact.simplex.solve_exact`), and maps its primal and dual back to the LP as
printed, so that the certificate is about (25)-(28) itself. A user normalisation ``A c >= h`` is
solved as printed. :func:`exact_strong_force_closure` decides Theorem 3 with exact witnesses
(:class:`~quasigrasp.exact.certificates.StrongForceClosureCertificate`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..tolerances import DEFAULT_TOLERANCES
from . import rational
from .certificates import FormClosureCertificate, LPCertificate, StrongForceClosureCertificate
from .data import ExactProblem
from .simplex import ExactLPSolution, Prepared, RationalLP, prepared, solve_exact

__all__ = [
    "ExactFormClosure",
    "ExactStrongForceClosure",
    "exact_form_closure",
    "exact_strong_force_closure",
    "largest_support",
]

ZERO, ONE = Fraction(0), Fraction(1)
Matrix = Sequence[Sequence[Fraction]]
#: what :func:`_box_measure` returns: (d*, c, the certificate of the LP as printed, the row duals)
BoxMeasure = tuple[Fraction, list[Fraction], LPCertificate, list[Fraction] | None]


@dataclass(frozen=True)
class ExactFormClosure:
    closed: bool
    rank: int
    lp_measure: Fraction  # the LP's optimum d*
    intensities: tuple[Fraction, ...]
    twist: tuple[Fraction, ...] | None
    certificate: FormClosureCertificate


@dataclass(frozen=True)
class ExactStrongForceClosure:
    strong_force_closure: bool
    in_equilibrium: bool
    row_intensities: tuple[Fraction, ...]
    squeezable: tuple[bool, ...]
    lp_feasible: bool
    objective: Fraction | None
    null_intensities: tuple[Fraction, ...] | None
    measure: Fraction
    measure_intensities: tuple[Fraction, ...]
    max_null_intensities: tuple[Fraction, ...] | None
    negative_unsqueezable: tuple[int, ...]
    certificate: StrongForceClosureCertificate


def _columns(w: Matrix, cols: Sequence[int]) -> list[list[Fraction]]:
    return [[row[j] for j in cols] for row in w]


def _lp_certificate(sol: ExactLPSolution) -> LPCertificate:
    if sol.contradictory is not None:
        return LPCertificate("contradictory_bounds", None, None, (), (Fraction(sol.contradictory),))
    if sol.status == "infeasible":
        assert sol.farkas is not None
        y, z = sol.farkas
        return LPCertificate("infeasible", None, None, tuple(y), tuple(z))
    assert sol.x is not None and sol.row_dual is not None and sol.col_dual is not None
    return LPCertificate("optimal", sol.objective, tuple(sol.x), tuple(sol.row_dual), tuple(sol.col_dual))


def _box_measure(w: Prepared, engine: str) -> tuple[Fraction, list[Fraction], LPCertificate, list[Fraction] | None]:
    """``max d  s.t.  W c = 0,  c >= d,  d >= 0,  -1 <= c <= 1`` by the n_q-row form; ``(d*, c,
    the certificate of the LP as printed, y)`` (the certificate holds for ``0 <= c <= 1`` too: no
    lower bound of c is priced, c >= d >= 0) with y the row duals of the n_q-row LP (when d* = 0,
    ``-y`` is a twist with ``W^T (-y) >= 0``, nonzero)."""
    n_q, n_c = len(w.rows), len(w.rows[0])
    w1 = [Fraction(sum(row), s) for row, s in zip(w.ints, w.scale, strict=True)]
    if all(v == 0 for v in w1):  # c = 1 is a null vector: d = 1, bounded by c_0 <= 1 and c_0 >= d
        c = [ONE] * n_c
        mu = [ONE] + [ZERO] * (n_c - 1)
        zc = [-ONE] + [ZERO] * (n_c - 1)
        cert = LPCertificate("optimal", -ONE, (*c, ONE), tuple([ZERO] * n_q + mu), (*zc, ZERO))
        return ONE, c, cert, None
    lp = w.with_column(w1).lp([ZERO] * n_c + [-ONE], [ZERO] * n_q, [ZERO] * n_q, [ZERO] * (n_c + 1),
                              [ONE] * n_c + [None])
    sol = solve_exact(lp, engine)
    assert sol.status == "optimal" and sol.x is not None and sol.row_dual is not None and sol.col_dual is not None
    r = sol.x[n_c]
    v = sol.x[:n_c]
    one_r = ONE + r
    d = r / one_r
    c = [(r + vi) / one_r for vi in v]
    y = sol.row_dual
    zv = sol.col_dual[:n_c]
    mu = [max(zi, ZERO) / one_r for zi in zv]
    zc = [min(zi, ZERO) / one_r for zi in zv]
    zd = sum(mu, ZERO) - ONE
    cert = LPCertificate("optimal", -d, (*c, d), tuple([yi / one_r for yi in y] + mu), (*zc, zd))
    return d, c, cert, list(y)


def _measure_lp_as_printed(w: Matrix, on: Sequence[bool], norm_a: Matrix, norm_h: Sequence[Fraction],
                           nonnegative: bool) -> RationalLP:
    """``min -d  s.t.  W c = 0,  c_i - d >= 0 (i in on),  A c >= h,  c free (or >= 0),  d >= 0``."""
    n_q, n_c = len(w), len(w[0])
    rows: list[list[Fraction]] = [[*row, ZERO] for row in w]
    rl: list[Fraction | None] = [ZERO] * n_q
    ru: list[Fraction | None] = [ZERO] * n_q
    for j in range(n_c):
        if on[j]:
            e = [ZERO] * (n_c + 1)
            e[j], e[n_c] = ONE, -ONE
            rows.append(e)
            rl.append(ZERO)
            ru.append(None)
    for arow, h in zip(norm_a, norm_h, strict=True):
        rows.append([*arow, ZERO])
        rl.append(h)
        ru.append(None)
    return RationalLP(c=[ZERO] * n_c + [-ONE], A=rows, row_lower=rl, row_upper=ru,
                      col_lower=[ZERO if nonnegative else None] * n_c + [ZERO], col_upper=[None] * (n_c + 1))


def exact_form_closure(problem: ExactProblem, normalization: tuple[Matrix, Sequence[Fraction]] | None = None,
                       engine: str = "auto") -> ExactFormClosure:
    """The form-closure test exactly; raises ValueError("unbounded") when a normalisation does not
    bound the LP."""
    w = problem.W
    wp = prepared(w)
    n_q, n_c = problem.n_q, problem.n_c
    rank = rational.rank(w)
    y_box: list[Fraction] | None = None
    if normalization is None:
        d, c, lp_cert, y_box = _box_measure(wp, engine)
    else:
        a, h = normalization
        sol = solve_exact(_measure_lp_as_printed(w, [True] * n_c, a, h, False), engine)
        if sol.status == "unbounded":
            raise ValueError("unbounded")
        assert sol.status == "optimal" and sol.x is not None
        lp_cert = _lp_certificate(sol)
        c = list(sol.x[:n_c])
        d = sol.x[n_c]
    closed = rank == n_q and d > 0
    twist: list[Fraction] | None = None
    if not closed:
        if rank < n_q:
            twist = rational.left_null_space(w)[0]
        else:
            if y_box is None:
                _, _, _, y_box = _box_measure(wp, engine)
            assert y_box is not None  # d = 0 in the box form, W 1 != 0
            twist = [-v for v in y_box]
    cert = FormClosureCertificate(
        closed=closed, rank=rank, measure=d, lp=lp_cert, twist=None if twist is None else tuple(twist),
        normalization=None if normalization is None else (tuple(tuple(r) for r in normalization[0]),
                                                          tuple(normalization[1])))
    return ExactFormClosure(closed, rank, d, tuple(c), cert.twist, cert)


def largest_support(m: Prepared, engine: str = "auto", points: list[list[Fraction]] | None = None,
                    measures: dict[tuple[int, ...], BoxMeasure] | None = None
                    ) -> tuple[list[bool], list[Fraction], list[Fraction]]:
    """The largest support S of the vectors ``c >= 0`` with ``m c = 0``, proved both ways:
    ``(S, c, z)`` with ``m c = 0``, ``c >= 0`` positive exactly on S, and ``m^T z >= 0`` positive
    exactly off S (Goldman-Tucker). Rounds of ``max sum_{j not in S} c_j  s.t.  m c = 0,
    0 <= c <= 1``; each adds the contacts it makes positive; at an optimum of 0, ``-y`` of its
    duals is z. ``points`` collects the rounds' optima (feasible points of the box LP),
    ``measures`` the box measures solved on column sets (keyed by the columns)."""
    n_q, n = len(m.rows), len(m.rows[0])
    support = [False] * n
    acc = [ZERO] * n
    lp = m.lp([ZERO] * n, [ZERO] * n_q, [ZERO] * n_q, [ZERO] * n, [ONE] * n)
    while True:
        if all(support):
            return support, acc, [ZERO] * n_q
        lp.c = [ZERO if s else -ONE for s in support]
        sol = solve_exact(lp, engine, col_duals=False)
        assert sol.status == "optimal" and sol.x is not None and sol.row_dual is not None
        if points is not None:
            points.append(sol.x)
        if sol.objective == 0:
            return support, acc, [-v for v in sol.row_dual]
        for j, v in enumerate(sol.x):
            if v > 0:
                support[j] = True
                acc[j] += v
        # the remaining rounds in floating point guess the whole support; a strictly positive null
        # vector of its columns (the box measure d > 0 on them) proves it in one exact LP, and the
        # next exact round (usually with optimum 0) that nothing more is squeezable
        guess = _float_support(m.floats, support, engine)
        if guess != support and not all(support):
            cols = [j for j in range(n) if guess[j]]
            box = _box_measure(m.columns(cols), engine)
            if measures is not None:
                measures[tuple(cols)] = box
            d, c = box[0], box[1]
            if d > 0:
                support = guess
                acc = [ZERO] * n
                for j, v in zip(cols, c, strict=True):
                    acc[j] = v


def _float_support(a: np.ndarray, known: list[bool], engine: str) -> list[bool]:
    """The rounds of :func:`largest_support` in floating point, from the support ``known``."""
    from ..lp import LinearProgram, solve

    n_q, n = a.shape
    support = list(known)
    tol = DEFAULT_TOLERANCES.positive
    for _ in range(n):
        if all(support):
            break
        cost = np.array([0.0 if s else -1.0 for s in support])
        sol = solve(LinearProgram(cost, a, np.zeros(n_q), np.zeros(n_q), np.zeros(n), np.ones(n)), engine)
        if not sol.optimal:
            break
        new = [j for j in range(n) if not support[j] and sol.x[j] > tol]
        if not new:
            break
        for j in new:
            support[j] = True
    return support


def _row_intensities(wp: Prepared, g: Sequence[Fraction]) -> tuple[list[Fraction], list[Fraction]]:
    """``c_row = -W^+ g`` and a y with ``c_row = W^T y``: from ``(W W^T) y = -g`` when g is in the
    range of W (then ``W^T y`` is the least-norm solution of ``W c = -g``), else by the exact
    pseudo-inverse (:func:`quasigrasp.exact.rational.pinv_apply`)."""
    w = wp.rows
    n_q = len(w)
    gram = [[Fraction(sum(a * b for a, b in zip(wp.ints[i], wp.ints[k], strict=True)), wp.scale[i] * wp.scale[k])
             for k in range(n_q)] for i in range(n_q)]
    y = rational.solve_consistent(gram, [-v for v in g])
    if y is None:
        c_row = [-v for v in rational.pinv_apply(w, g)]
        y = rational.solve_consistent(rational.transpose(w), c_row)
        assert y is not None  # c_row is in the row space
        return c_row, y
    return _tmul(wp, y), y


def _tmul(wp: Prepared, y: Sequence[Fraction]) -> list[Fraction]:
    """``W^T y`` on the integer rows."""
    return rational.IntRows.from_ints(wp.ints, wp.scale).tmul(y)


def _mul(wp: Prepared, c: Sequence[Fraction]) -> list[Fraction]:
    """``W c`` on the integer rows."""
    return rational.IntRows.from_ints(wp.ints, wp.scale).mul(c)


def _per_contact(w_s: Prepared, engine: str, known: Sequence[Sequence[Fraction]] = ()) -> list[Fraction]:
    """``max c_j  s.t.  W_S c = 0,  0 <= c <= 1`` for each column j of ``w_s``; ``known``: points
    already known to satisfy the constraints (a column at 1 in one of them needs no LP)."""
    n_q, k = len(w_s.rows), len(w_s.rows[0])
    lp = w_s.lp([ZERO] * k, [ZERO] * n_q, [ZERO] * n_q, [ZERO] * k, [ONE] * k)
    out: list[Fraction | None] = [None] * k
    for point in known:
        for i, v in enumerate(point):
            if v == 1:
                out[i] = ONE
    for j in range(k):
        if out[j] is not None:
            continue
        lp.c = [ZERO] * k
        lp.c[j] = -ONE
        sol = solve_exact(lp, engine, col_duals=False)
        assert sol.status == "optimal" and sol.x is not None
        out[j] = sol.x[j]
        for i, v in enumerate(sol.x):
            if v == 1:  # c_i = 1 is feasible: the largest c_i can be
                out[i] = ONE
    return [ZERO if v is None else v for v in out]


def exact_strong_force_closure(problem: ExactProblem, form: ExactFormClosure,
                               normalization: tuple[Matrix, Sequence[Fraction]] | None = None,
                               per_contact: bool = True, engine: str = "auto") -> ExactStrongForceClosure:
    """Theorem 3, the printed LP (37) and the two-stage measure, exactly."""
    w, g = problem.W, problem.g
    wp = prepared(w)
    n_q, n_c = problem.n_q, problem.n_c
    c_row, coeff = _row_intensities(wp, g)
    wc = _mul(wp, c_row)
    in_eq = all(a == -b for a, b in zip(wc, g, strict=True))
    rounds: list[list[Fraction]] = []
    measures: dict[tuple[int, ...], BoxMeasure] = {}
    support, c_sq, z_sq = largest_support(wp, engine, rounds, measures)
    bad = tuple(i for i in range(n_c) if c_row[i] < 0 and not support[i])
    sfc = (not form.closed) and in_eq and any(support) and not bad
    # the printed LP (37): min -1^T c  s.t.  W c = 0, max(0, -c_row) <= c <= 1 (or A c >= h)
    lower = [max(ZERO, -v) for v in c_row]
    if normalization is None:
        lp37 = wp.lp([-ONE] * n_c, [ZERO] * n_q, [ZERO] * n_q, lower, [ONE] * n_c)
    else:
        a, h = normalization
        lp37 = RationalLP(c=[-ONE] * n_c, A=[list(r) for r in w] + [list(r) for r in a],
                          row_lower=[ZERO] * n_q + list(h), row_upper=[ZERO] * n_q + [None] * len(h),
                          col_lower=lower, col_upper=[None] * n_c)
    sol37 = solve_exact(lp37, engine)
    if sol37.status == "unbounded":
        raise ValueError("unbounded")
    lp37_cert = _lp_certificate(sol37)
    lp_feasible = sol37.status == "optimal"
    objective = -sol37.objective if lp_feasible and sol37.objective is not None else None
    null37 = tuple(sol37.x) if lp_feasible and sol37.x is not None else None
    # the two-stage measure on the squeezable columns (every c >= 0 in the null space is 0 off S)
    cols = [j for j in range(n_c) if support[j]]
    measure, measure_c = ZERO, [ZERO] * n_c
    measure_cert: LPCertificate | None = None
    if cols:
        w_s = wp.columns(cols)
        if normalization is None:
            d2, c2, measure_cert, _ = measures.get(tuple(cols)) or _box_measure(w_s, engine)
        else:
            a, h = normalization
            a_s = _columns(a, cols)
            sol2 = solve_exact(_measure_lp_as_printed(w_s.rows, [True] * len(cols), a_s, h, True), engine)
            if sol2.status == "unbounded":
                raise ValueError("unbounded")
            assert sol2.x is not None
            measure_cert = _lp_certificate(sol2)
            d2, c2 = sol2.x[len(cols)], list(sol2.x[: len(cols)])
        measure = d2
        for j, v in zip(cols, c2, strict=True):
            measure_c[j] = v
    per: tuple[Fraction, ...] | None = None
    if per_contact:
        vals = [ZERO] * n_c
        if cols:
            # exact solutions of LPs with W c = 0: those within 0 <= c <= 1 are feasible here
            known = [[c[j] for j in cols] for c in (*rounds, null37, tuple(measure_c), form.intensities)
                     if c and all(0 <= v <= 1 for v in c)]
            for j, v in zip(cols, _per_contact(w_s, engine, known), strict=True):
                vals[j] = v
        per = tuple(vals)
    cert = StrongForceClosureCertificate(
        strong_force_closure=sfc, form=form.certificate, row_intensities=tuple(c_row), row_coefficients=tuple(coeff),
        in_equilibrium=in_eq, squeezable=tuple(support), squeeze_intensities=tuple(c_sq),
        squeeze_twist=tuple(z_sq), lp37=lp37_cert, measure=measure, measure_lp=measure_cert)
    return ExactStrongForceClosure(
        strong_force_closure=sfc, in_equilibrium=in_eq, row_intensities=tuple(c_row), squeezable=tuple(support),
        lp_feasible=lp_feasible, objective=objective, null_intensities=null37, measure=measure,
        measure_intensities=tuple(measure_c), max_null_intensities=per, negative_unsqueezable=bad,
        certificate=cert)
