"""The motion status (Theorems 2, 4, 5) in exact rational arithmetic.

The force formulation (15), (5), (6), ``min -b^T c  s.t.  W c = -g,  c >= 0``, is solved exactly
(:func:`quasigrasp.exact.simplex.solve_exact`), its row duals giving ``q = -y``:

* **unbounded**: its ray c >= 0 (``W c = 0``, ``b^T c > 0``) crushes the object: infeasible;
* **infeasible**: its Farkas vector gives a falling twist d (``W^T d >= 0``, ``g^T d > 0``); the
  crushing LP ``max b^T c  s.t.  W c = 0,  0 <= c <= 1`` then tells infeasible (optimum > 0) from
  unstable (optimum 0, and its duals give a q with ``W^T q >= b``);
* **optimal** (c*, q*): with T the contacts tight at q*, the optimal intensities are the
  ``c >= 0`` with ``W_T c_T = -g`` (zero off T). If c* is positive on n_q independent contacts the
  optimal face of (13) is the point q*: first-order stable. Otherwise the largest support P of
  the optimal intensities is found (:func:`quasigrasp.exact.closure.largest_support` on
  ``[W_T  g]``): rank ``W_P = n_q`` is first-order stable, else indeterminate, with a free
  direction d (``W_P^T d = 0``, ``W_{T \\ P}^T d > 0``: the Goldman-Tucker twist, or a null
  vector of ``W_P^T`` when T = P) and a step t > 0 along which q* + t d stays optimal.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from . import rational
from .certificates import MotionCertificate
from .closure import largest_support
from .data import ExactProblem
from .simplex import RationalLP, prepared, solve_exact

__all__ = ["ExactMotion", "exact_motion"]

ZERO, ONE = Fraction(0), Fraction(1)


@dataclass(frozen=True)
class ExactMotion:
    """``status`` (a MotionStatus value), and for first_order_stable/indeterminate the exact
    velocity, intensities, tight and active contacts, free directions (a basis of the null space
    of ``W_ac^T``) and the certificate."""

    status: str
    velocity: tuple[Fraction, ...] | None
    intensities: tuple[Fraction, ...] | None
    tight: tuple[int, ...]
    active: tuple[int, ...]
    free_directions: tuple[tuple[Fraction, ...], ...]
    falling_twist: tuple[Fraction, ...] | None
    crushing: tuple[Fraction, ...] | None
    certificate: MotionCertificate


def _columns(w: tuple[tuple[Fraction, ...], ...], cols: list[int]) -> list[list[Fraction]]:
    return [[row[j] for j in cols] for row in w]


def _scaled(v: list[Fraction]) -> tuple[Fraction, ...]:
    """``v`` divided by its largest magnitude (a direction: any positive multiple serves)."""
    top = max((abs(x) for x in v), default=ZERO)
    return tuple(v) if top == 0 else tuple(x / top for x in v)


def _crushing_lp(p: ExactProblem) -> RationalLP:
    n_q, n_c = p.n_q, p.n_c
    return prepared(p.W).lp([-v for v in p.b], [ZERO] * n_q, [ZERO] * n_q, [ZERO] * n_c, [ONE] * n_c)


def exact_motion(p: ExactProblem, engine: str = "auto") -> ExactMotion:
    """The exact status of the motion of ``p`` (see the module docstring)."""
    w, g, b = p.W, p.g, p.b
    n_q, n_c = p.n_q, p.n_c
    wp = prepared(w)
    force = wp.lp([-v for v in b], [-v for v in g], [-v for v in g], [ZERO] * n_c, [None] * n_c)
    sol = solve_exact(force, engine)
    if sol.status == "unbounded":
        assert sol.ray is not None
        crush = _scaled(sol.ray)
        return ExactMotion("infeasible", None, None, (), (), (), None, crush,
                           MotionCertificate("infeasible", intensities=crush))
    if sol.status == "infeasible":
        assert sol.farkas is not None
        falling = _scaled([-v for v in sol.farkas[0]])
        crush_sol = solve_exact(_crushing_lp(p), engine)
        assert crush_sol.status == "optimal" and crush_sol.x is not None and crush_sol.row_dual is not None
        assert crush_sol.objective is not None
        if crush_sol.objective < 0:
            crush = _scaled(list(crush_sol.x))
            return ExactMotion("infeasible", None, None, (), (), (), None, crush,
                               MotionCertificate("infeasible", intensities=crush))
        q0 = tuple(-v for v in crush_sol.row_dual)
        return ExactMotion("unstable", None, None, (), (), (), falling, None,
                           MotionCertificate("unstable", velocity=q0, falling_twist=falling))
    assert sol.x is not None and sol.row_dual is not None
    c = list(sol.x)
    q = [-v for v in sol.row_dual]
    w_int = rational.IntRows.from_ints(wp.ints, wp.scale)
    wq = w_int.tmul(q)
    tight = [i for i in range(n_c) if wq[i] == b[i]]
    positive = [i for i in range(n_c) if c[i] > 0]
    basis: list[int] | None = None
    if len(positive) >= n_q:
        _, piv, _ = rational.echelon(_columns(w, positive))
        if len(piv) == n_q:
            basis = [positive[k] for k in piv]
    active = positive
    if basis is None:
        # the largest support of the optimal intensities: [W_T  g] (c_T, 1) = 0
        support, x, z = largest_support(wp.columns(tight).with_column(g), engine)
        lam = x[-1]
        assert support[-1] and lam > 0  # c* itself is such a vector
        c = [ZERO] * n_c
        for k, j in enumerate(tight):
            c[j] = x[k] / lam
        active = [j for k, j in enumerate(tight) if support[k]]
        _, piv, _ = rational.echelon(_columns(w, active)) if active else ([], [], 1)
        if len(piv) == n_q:
            basis = [active[k] for k in piv]
        else:
            zero_set = [j for k, j in enumerate(tight) if not support[k]]
            if zero_set:
                d = list(z)  # W_P^T z = 0, W_Z^T z >= 1 on the tight contacts of zero intensity
            else:
                d = rational.left_null_space(_columns(w, active))[0] if active else [ONE] + [ZERO] * (n_q - 1)
    free = tuple(tuple(v) for v in rational.left_null_space(_columns(w, active))) if active else tuple(
        tuple(ONE if i == k else ZERO for i in range(n_q)) for k in range(n_q))
    q_t = tuple(q)
    c_t = tuple(c)
    if basis is not None:
        cert = MotionCertificate("first_order_stable", intensities=c_t, velocity=q_t, basis=tuple(basis))
        return ExactMotion("first_order_stable", q_t, c_t, tuple(tight), tuple(active), (), None, None, cert)
    d_t = _scaled(d)
    wd = w_int.tmul(d_t)
    step = ONE
    for i in range(n_c):
        if wd[i] < 0:
            step = min(step, (wq[i] - b[i]) / -wd[i])
    assert step > 0  # the contacts that d moves towards have slack at q
    cert = MotionCertificate("indeterminate", intensities=c_t, velocity=q_t, free_direction=d_t, step=step)
    return ExactMotion("indeterminate", q_t, c_t, tuple(tight), tuple(active), free, None, None, cert)
