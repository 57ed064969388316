"""Helpers of the exact-mode tests: cddlib as an independent rational LP solver, random grasps."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

import quasigrasp as qg

try:  # pycddlib: cddlib's exact GMP rational LP (tests only; needs libcdd-dev and libgmp-dev to build)
    import cdd.gmp as cdd_gmp
except ImportError:  # pragma: no cover - where pycddlib is not installed
    cdd_gmp = None

needs_cdd = pytest.mark.skipif(cdd_gmp is None, reason="pycddlib (cddlib with GMP) is not installed")


def cdd_lp(c, a, rl, ru, cl, cu):
    """``min c^T x  s.t.  rl <= A x <= ru,  cl <= x <= cu`` (None: no bound) by cddlib in GMP
    rationals: ``(status, optimum)`` with status "optimal", "infeasible" or "unbounded"."""
    n = len(c)
    rows = []
    for row, lo, up in zip(a, rl, ru, strict=True):
        if lo is not None:
            rows.append([-Fraction(lo), *map(Fraction, row)])
        if up is not None:
            rows.append([Fraction(up), *(-Fraction(v) for v in row)])
    for j in range(n):
        e = [Fraction(int(k == j)) for k in range(n)]
        if cl[j] is not None:
            rows.append([-Fraction(cl[j]), *e])
        if cu[j] is not None:
            rows.append([Fraction(cu[j]), *(-v for v in e)])
    rows.append([Fraction(0), *map(Fraction, c)])
    lp = cdd_gmp.linprog_from_array(rows, obj_type=cdd_gmp.LPObjType.MIN)
    cdd_gmp.linprog_solve(lp)
    st = cdd_gmp.LPStatusType
    if lp.status == st.OPTIMAL:
        return "optimal", Fraction(lp.obj_value)
    if lp.status in (st.INCONSISTENT, st.STRUC_INCONSISTENT):
        return "infeasible", None
    if lp.status in (st.DUAL_INCONSISTENT, st.STRUC_DUAL_INCONSISTENT):
        feasible, _ = cdd_lp([0] * n, a, rl, ru, cl, cu)
        return ("unbounded" if feasible == "optimal" else "infeasible"), None
    raise AssertionError(f"cddlib: status {lp.status}")  # pragma: no cover


def cdd_form_measure(w) -> Fraction:
    """d* of the LP (25)-(28) with the box -1 <= c <= 1, by cddlib."""
    n_q, n_c = len(w), len(w[0])
    rows = [[*r, 0] for r in w] + [[int(k == j) for k in range(n_c)] + [-1] for j in range(n_c)]
    status, opt = cdd_lp([0] * n_c + [-1], rows, [0] * n_q + [0] * n_c, [0] * n_q + [None] * n_c,
                         [-1] * n_c + [0], [1] * n_c + [None])
    assert status == "optimal"
    return -opt


def random_grasp(rng: np.random.Generator, dim: int, n: int, hand: bool = False) -> qg.Grasp:
    """Contacts around the origin with normals roughly inward, under gravity (a little off the
    vertical), optionally with hand velocities."""
    pts = rng.normal(size=(n, dim))
    nrm = -pts / np.linalg.norm(pts, axis=1)[:, None] + 0.4 * rng.normal(size=(n, dim))
    acc = np.r_[0.3 * rng.normal(size=dim - 1), -9.81]
    kwargs = {"gravity": qg.Gravity(1.0, 0.2 * rng.normal(size=dim), acc)}
    if hand:
        kwargs["hand_velocity"] = 0.1 * rng.normal(size=(n, dim))
    return (qg.Grasp.planar if dim == 2 else qg.Grasp.spatial)(pts, nrm, **kwargs)
