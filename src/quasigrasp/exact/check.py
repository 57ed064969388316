"""Independent verification of exact-mode certificates: :func:`check_certificate`.

This module shares no code with the exact solver: it reads the grasp's exact numbers
(:func:`quasigrasp.exact.data.exact_problem`, the one shared step), rebuilds each LP of the paper
from them as printed, and checks the certificate with plain rational arithmetic - sums,
products, comparisons and one Gaussian elimination for ranks. Every check is an equality or an
inequality between rationals: a certificate passes only if it is exactly right.

>>> import quasigrasp as qg
>>> g = qg.Grasp.from_matrices([[0, 0, 1, -1], [1, 1, 0, -1], [-1, 0, 1.75, 0]], [0, 0, 0])
>>> check_certificate(g, qg.form_closure(g, exact=True))
True
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from .data import exact_problem

__all__ = ["CertificateError", "check_certificate"]

ZERO, ONE = Fraction(0), Fraction(1)
Vec = Sequence[Fraction]
Bound = Fraction | None


class CertificateError(ValueError):
    """A certificate that does not prove what it claims; the message says which check failed."""


def _require(ok: bool, what: str) -> None:
    if not ok:
        raise CertificateError(what)


def _dot(a: Vec, b: Vec) -> Fraction:
    return sum((x * y for x, y in zip(a, b, strict=True)), ZERO)


def _wc(w: Sequence[Vec], c: Vec) -> list[Fraction]:
    return [_dot(row, c) for row in w]


def _wtz(w: Sequence[Vec], z: Vec) -> list[Fraction]:
    return [_dot([row[j] for row in w], z) for j in range(len(w[0]))]


def _rank(rows: Sequence[Vec]) -> int:
    """The rank of a rational matrix by Gaussian elimination on Fractions."""
    m = [list(map(Fraction, r)) for r in rows]
    if not m:
        return 0
    r = 0
    for col in range(len(m[0])):
        p = next((i for i in range(r, len(m)) if m[i][col] != 0), None)
        if p is None:
            continue
        m[r], m[p] = m[p], m[r]
        for i in range(r + 1, len(m)):
            f = m[i][col] / m[r][col]
            if f:
                m[i] = [a - f * b for a, b in zip(m[i], m[r], strict=True)]
        r += 1
        if r == len(m):
            break
    return r


def _vec(v: Any, n: int, what: str) -> list[Fraction]:
    _require(v is not None and len(v) == n and all(isinstance(x, Fraction | int) for x in v),
             f"{what}: expected {n} rationals")
    return [Fraction(x) for x in v]


# ---------------------------------------------------------------------------------- LPs
class _LP:
    """``min c^T x  s.t.  rl <= A x <= ru,  cl <= x <= cu`` (None: no bound)."""

    def __init__(self, c: Vec, a: Sequence[Vec], rl: Sequence[Bound], ru: Sequence[Bound],
                 cl: Sequence[Bound], cu: Sequence[Bound]) -> None:
        self.c, self.a, self.rl, self.ru, self.cl, self.cu = list(c), [list(r) for r in a], rl, ru, cl, cu

    def check_optimal(self, x: Any, y: Any, z: Any, what: str) -> Fraction:
        """KKT exactly: primal feasibility, ``c = A^T y + z``, signs and complementary slackness;
        returns the optimum ``c^T x``."""
        m, n = len(self.a), len(self.c)
        x, y, z = _vec(x, n, f"{what}: x"), _vec(y, m, f"{what}: row duals"), _vec(z, n, f"{what}: column duals")
        ax = [_dot(r, x) for r in self.a]
        for i in range(m):
            lo, up = self.rl[i], self.ru[i]
            _require((lo is None or ax[i] >= lo) and (up is None or ax[i] <= up), f"{what}: row {i} violated")
            _require(y[i] <= 0 or (lo is not None and ax[i] == lo), f"{what}: row dual {i} > 0 off its lower bound")
            _require(y[i] >= 0 or (up is not None and ax[i] == up), f"{what}: row dual {i} < 0 off its upper bound")
        for j in range(n):
            lo, up = self.cl[j], self.cu[j]
            _require((lo is None or x[j] >= lo) and (up is None or x[j] <= up), f"{what}: bound of x_{j} violated")
            _require(z[j] <= 0 or (lo is not None and x[j] == lo), f"{what}: column dual {j} > 0 off its lower bound")
            _require(z[j] >= 0 or (up is not None and x[j] == up), f"{what}: column dual {j} < 0 off its upper bound")
            _require(self.c[j] == sum((self.a[i][j] * y[i] for i in range(m)), ZERO) + z[j],
                     f"{what}: c != A^T y + z in column {j}")
        return _dot(self.c, x)

    def check_infeasible(self, y: Any, z: Any, what: str) -> None:
        """Farkas: ``A^T y + z = 0`` and ``sum of y_i, z_j times the bound their sign picks > 0``."""
        m, n = len(self.a), len(self.c)
        y, z = _vec(y, m, f"{what}: Farkas y"), _vec(z, n, f"{what}: Farkas z")
        for j in range(n):
            _require(sum((self.a[i][j] * y[i] for i in range(m)), ZERO) + z[j] == 0, f"{what}: A^T y + z != 0")
        value = ZERO
        for mult, lo, up in [*zip(y, self.rl, self.ru, strict=True), *zip(z, self.cl, self.cu, strict=True)]:
            if mult > 0:
                _require(lo is not None, f"{what}: a positive multiplier on a missing lower bound")
                value += mult * lo  # type: ignore[operator]
            elif mult < 0:
                _require(up is not None, f"{what}: a negative multiplier on a missing upper bound")
                value += mult * up  # type: ignore[operator]
        _require(value > 0, f"{what}: the Farkas value is not positive")


def _measure_lp(w: Sequence[Vec], normalization: Any, nonnegative: bool) -> _LP:
    """(25)-(28) as printed: variables (c, d), min -d; rows W c = 0, c_i - d >= 0, A c >= h;
    columns -1 <= c <= 1 (the box; 0 <= c <= 1 with ``nonnegative``) or free with a normalisation
    (c >= 0 with ``nonnegative``), d >= 0."""
    n_q, n_c = len(w), len(w[0])
    rows = [[*r, ZERO] for r in w]
    rl: list[Bound] = [ZERO] * n_q
    ru: list[Bound] = [ZERO] * n_q
    for j in range(n_c):
        rows.append([ONE if k == j else ZERO for k in range(n_c)] + [-ONE])
        rl.append(ZERO)
        ru.append(None)
    if normalization is None:
        cl: list[Bound] = [ZERO if nonnegative else -ONE] * n_c
        cu: list[Bound] = [ONE] * n_c
    else:
        a, h = normalization
        for r, hi in zip(a, h, strict=True):
            _require(len(r) == n_c, "normalization: wrong width")
            rows.append([*r, ZERO])
            rl.append(hi)
            ru.append(None)
        cl = [ZERO if nonnegative else None] * n_c
        cu = [None] * n_c
    return _LP([ZERO] * n_c + [-ONE], rows, rl, ru, [*cl, ZERO], [*cu, None])


# ---------------------------------------------------------------------------------- closure
def _check_form(w: Sequence[Vec], cert: Any) -> None:
    n_q, n_c = len(w), len(w[0])
    _require(cert.kind == "form_closure", "not a form-closure certificate")
    _require(cert.rank == _rank(w), f"rank: W_n has rank {_rank(w)}, not {cert.rank}")
    lp = _measure_lp(w, cert.normalization, False)
    _require(cert.lp.status == "optimal", "the LP (25)-(28) is feasible (c = 0): an optimum is expected")
    opt = lp.check_optimal(cert.lp.x, cert.lp.row_dual, cert.lp.col_dual, "LP (25)-(28)")
    _require(-opt == cert.measure and cert.lp.objective == opt, "the measure is not the LP's optimum")
    closed = cert.rank == n_q and cert.measure > 0
    _require(cert.closed == closed, "closed != (rank = n_q and d > 0)")
    if not closed:
        z = _vec(cert.twist, n_q, "twist")
        _require(any(z), "the twist is zero")
        wz = _wtz(w, z)
        _require(all(v >= 0 for v in wz), "W_n^T z >= 0 fails")
        if cert.rank < n_q:
            _require(all(v == 0 for v in wz), "rank-deficient: W_n^T z = 0 expected")
    del n_c


def _check_strong(w: Sequence[Vec], g: Vec, cert: Any) -> None:
    n_q, n_c = len(w), len(w[0])
    _require(cert.kind == "strong_force_closure", "not a strong-force-closure certificate")
    _check_form(w, cert.form)
    c_row = _vec(cert.row_intensities, n_c, "c_row")
    y = _vec(cert.row_coefficients, n_q, "row coefficients")
    _require(_wtz(w, y) == c_row, "c_row is not W_n^T y (not in the row space)")
    res = [a + b for a, b in zip(_wc(w, c_row), g, strict=True)]
    _require(all(v == 0 for v in _wtz(w, res)), "W_n^T (W_n c_row + g_ext) != 0: c_row is not -W_n^+ g_ext")
    _require(cert.in_equilibrium == all(v == 0 for v in res), "in_equilibrium is wrong")
    s = list(cert.squeezable)
    _require(len(s) == n_c, "squeezable: wrong length")
    c = _vec(cert.squeeze_intensities, n_c, "squeeze intensities")
    _require(all(v == 0 for v in _wc(w, c)), "W_n c != 0 for the squeeze intensities")
    _require(all((v > 0) == si and v >= 0 for v, si in zip(c, s, strict=True)),
             "the squeeze intensities are not >= 0 and positive exactly on S")
    z = _vec(cert.squeeze_twist, n_q, "squeeze twist")
    wz = _wtz(w, z)
    _require(all(v >= 0 and (v > 0) != si for v, si in zip(wz, s, strict=True)),
             "the squeeze twist: W_n^T z is not >= 0 and positive exactly off S")
    sfc = (not cert.form.closed) and cert.in_equilibrium and any(s) and all(
        si or v >= 0 for v, si in zip(c_row, s, strict=True))
    _require(cert.strong_force_closure == sfc, "the Theorem 3 decision does not follow")
    # the printed LP (37)
    lower = [max(ZERO, -v) for v in c_row]
    norm = cert.form.normalization
    if norm is None:
        lp37 = _LP([-ONE] * n_c, w, [ZERO] * n_q, [ZERO] * n_q, lower, [ONE] * n_c)
    else:
        a, h = norm
        lp37 = _LP([-ONE] * n_c, [*w, *a], [ZERO] * n_q + list(h), [ZERO] * n_q + [None] * len(h), lower,
                   [None] * n_c)
    if cert.lp37.status == "optimal":
        opt = lp37.check_optimal(cert.lp37.x, cert.lp37.row_dual, cert.lp37.col_dual, "LP (37)")
        _require(cert.lp37.objective == opt, "LP (37): wrong objective")
    elif cert.lp37.status == "contradictory_bounds":
        j = cert.lp37.col_dual[0] if len(cert.lp37.col_dual) == 1 else -1
        _require(j == int(j) and 0 <= j < n_c and lower[int(j)] > 1 and norm is None,
                 "LP (37): the column named does not have max(0, -c_row) > 1")
    else:
        _require(cert.lp37.status == "infeasible", "LP (37): unknown status")
        lp37.check_infeasible(cert.lp37.row_dual, cert.lp37.col_dual, "LP (37)")
    # the two-stage measure, on the squeezable columns (off S every c >= 0 in the null space is 0)
    cols = [j for j in range(n_c) if s[j]]
    if not cols:
        _require(cert.measure == 0 and cert.measure_lp is None, "two-stage measure: 0 without squeezable contacts")
        return
    w_s = [[r[j] for j in cols] for r in w]
    norm_s = None if norm is None else ([[r[j] for j in cols] for r in norm[0]], norm[1])
    lp2 = _measure_lp(w_s, norm_s, True)
    _require(cert.measure_lp is not None and cert.measure_lp.status == "optimal", "two-stage measure: no optimum")
    opt2 = lp2.check_optimal(cert.measure_lp.x, cert.measure_lp.row_dual, cert.measure_lp.col_dual,
                             "two-stage measure LP")
    _require(-opt2 == cert.measure, "two-stage measure: not the LP's optimum")


# ---------------------------------------------------------------------------------- motion
def _check_motion(w: Sequence[Vec], g: Vec, b: Vec, cert: Any) -> None:
    n_q, n_c = len(w), len(w[0])
    _require(cert.kind == "motion", "not a motion certificate")
    status = cert.status

    def feasible_velocity(q: list[Fraction], what: str) -> list[Fraction]:
        wq = _wtz(w, q)
        _require(all(a >= bi for a, bi in zip(wq, b, strict=True)), f"{what}: W_n^T q >= b fails")
        return wq

    if status == "infeasible":
        c = _vec(cert.intensities, n_c, "crushing intensities")
        _require(all(v >= 0 for v in c) and all(v == 0 for v in _wc(w, c)), "crushing: c >= 0, W_n c = 0 fails")
        _require(_dot(b, c) > 0, "crushing: b^T c > 0 fails")
        return
    if status == "unstable":
        d = _vec(cert.falling_twist, n_q, "falling twist")
        _require(all(v >= 0 for v in _wtz(w, d)), "falling twist: W_n^T d >= 0 fails")
        _require(_dot(g, d) > 0, "falling twist: g_ext^T d > 0 fails")
        feasible_velocity(_vec(cert.velocity, n_q, "feasible velocity"), "feasible velocity")
        return
    _require(status in ("first_order_stable", "indeterminate"), f"unknown status {status!r}")
    c = _vec(cert.intensities, n_c, "intensities")
    q = _vec(cert.velocity, n_q, "velocity")
    _require(all(v >= 0 for v in c), "intensities: c >= 0 fails")
    _require(all(a == -gi for a, gi in zip(_wc(w, c), g, strict=True)), "equilibrium W_n c = -g_ext fails")
    wq = feasible_velocity(q, "velocity")
    _require(all(ci == 0 or a == bi for ci, a, bi in zip(c, wq, b, strict=True)),
             "complementary slackness fails (c_i > 0 on a contact that breaks)")
    if status == "first_order_stable":
        basis = cert.basis
        _require(basis is not None and len(set(basis)) == n_q and all(0 <= i < n_c for i in basis),
                 "basis: n_q distinct contacts expected")
        _require(all(c[i] > 0 for i in basis), "basis: a contact with c_i = 0")
        _require(_rank([[w[k][i] for i in basis] for k in range(n_q)]) == n_q, "basis: W_B is singular")
        return
    d = _vec(cert.free_direction, n_q, "free direction")
    t = cert.step
    _require(any(d), "free direction: zero")
    _require(isinstance(t, Fraction | int) and t > 0, "step: t > 0 fails")
    q2 = [a + t * di for a, di in zip(q, d, strict=True)]
    wq2 = feasible_velocity(q2, "q + t d")
    _require(all(ci == 0 or a == bi for ci, a, bi in zip(c, wq2, b, strict=True)),
             "q + t d: complementary slackness fails")


def check_certificate(grasp: Any, result: Any) -> bool:
    """Verify the exact certificate of ``result`` (of ``form_closure``, ``strong_force_closure``
    or ``predict_motion`` with ``exact=True``) against ``grasp``; True, or
    :class:`CertificateError` saying which check failed. The exact fields of the result must
    agree with the certificate."""
    cert = getattr(result, "exact_certificate", None)
    _require(cert is not None, "the result has no exact certificate (run with exact=True)")
    p = exact_problem(grasp)
    w, g, b = p.W, p.g, p.b
    kind = getattr(cert, "kind", None)
    status = getattr(result.status, "value", result.status)
    if kind == "form_closure":
        _check_form(w, cert)
        _require(result.form_closure == cert.closed and status == ("closed" if cert.closed else "open"),
                 "the result's status is not the certificate's")
        _require(result.exact_measure == (cert.measure if cert.closed else ZERO), "exact_measure differs")
        _require(result.rank == cert.rank, "the result's rank differs")
    elif kind == "strong_force_closure":
        _check_strong(w, g, cert)
        _require(result.strong_force_closure == cert.strong_force_closure
                 and status == ("closed" if cert.strong_force_closure else "open"),
                 "the result's status is not the certificate's")
        expected = -cert.lp37.objective if cert.lp37.status == "optimal" else None
        _require(result.exact_objective == expected, "exact_objective differs from LP (37)'s")
    elif kind == "motion":
        _check_motion(w, g, b, cert)
        _require(status == cert.status, "the result's status is not the certificate's")
        if cert.status in ("first_order_stable", "indeterminate"):
            _require(tuple(result.exact_velocity) == tuple(cert.velocity)
                     and tuple(result.exact_forces) == tuple(cert.intensities),
                     "exact_velocity / exact_forces differ from the certificate")
    else:
        raise CertificateError(f"unknown certificate kind {kind!r}")
    return True
