"""The certificates of exact mode: rational numbers anyone can check with integer arithmetic.

Each is a frozen record (:class:`quasigrasp.results.Record`): ``to_dict`` writes its Fractions as
``"p/q"`` strings. :func:`quasigrasp.exact.check.check_certificate` verifies them against the
grasp, sharing nothing with the solver but the reading of the grasp
(:func:`quasigrasp.exact.data.exact_problem`). The LPs they refer to are written out in
``docs/exact.md``; ``x``/``row_dual``/``col_dual`` follow the convention of
:mod:`quasigrasp.lp.problem` (``c = A^T y + z`` for ``min c^T x``).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from ..results import Record

__all__ = [
    "FormClosureCertificate",
    "LPCertificate",
    "MotionCertificate",
    "StrongForceClosureCertificate",
]

Vector = tuple[Fraction, ...]


@dataclass(frozen=True)
class LPCertificate(Record):
    """The exact answer of one LP the checker rebuilds: ``status`` "optimal" with a primal ``x``
    and duals ``row_dual``, ``col_dual`` (KKT: feasibility, ``c = A^T y + z``, signs and
    complementary slackness), or "infeasible" with a Farkas pair in ``row_dual``, ``col_dual``
    (``A^T y + z = 0`` and the bounds priced by them positive)."""

    status: str
    objective: Fraction | None
    x: Vector | None
    row_dual: Vector
    col_dual: Vector


@dataclass(frozen=True)
class FormClosureCertificate(Record):
    """Form closure (eq 25-28) decided exactly.

    ``lp`` is the LP (25)-(28) as printed, variables ``(c_1..c_nc, d)``, minimising ``-d``: rows
    ``W_n c = 0``, then ``c_i - d >= 0``, then the normalisation rows ``A c >= h`` when given
    (``normalization``), columns ``-1 <= c <= 1`` for the default box (else free) and ``d >= 0``.
    Its optimum is ``measure`` (d*). ``rank`` is the rank of W_n by exact elimination.
    ``closed``: ``rank == n_q`` and ``d* > 0`` (then ``lp.x`` holds intensities c with
    ``W_n c = 0`` and every ``c_i >= d* > 0``); otherwise ``twist`` is a z != 0 with
    ``W_n^T z >= 0`` (Theorem 1; ``W_n^T z = 0`` when the rank is deficient).
    """

    closed: bool
    rank: int
    measure: Fraction
    lp: LPCertificate
    twist: Vector | None
    normalization: tuple[tuple[Vector, ...], Vector] | None = None
    kind: str = "form_closure"


@dataclass(frozen=True)
class StrongForceClosureCertificate(Record):
    """Strong force closure (Theorem 3) decided exactly, with its witnesses.

    ``row_intensities`` is ``c_row = -W_n^+ g_ext``, proved by ``row_coefficients`` y
    (``c_row = W_n^T y``: in the row space) and the normal equations
    ``W_n^T (W_n c_row + g_ext) = 0``; ``in_equilibrium``: ``W_n c_row = -g_ext``.
    The squeezable contacts S (those some ``c >= 0`` with ``W_n c = 0`` makes positive) are proved
    both ways: ``squeeze_intensities`` (``W_n c = 0``, ``c >= 0``, positive exactly on S) and
    ``squeeze_twist`` (``W_n^T z >= 0``, positive exactly off S, which forces ``c_j = 0`` off S).
    ``strong_force_closure`` = not ``form.closed``, in equilibrium, S nonempty, and every contact
    with ``c_row < 0`` in S; its witness ``c_null`` is then ``squeeze_intensities``.
    ``lp37`` is the printed LP (37) (``min -1^T c  s.t.  W_n c = 0,  max(0, -c_row) <= c <= 1``,
    or the rows ``A c >= h`` for a given normalisation) and ``measure_lp`` the second stage of
    the two-stage measure, written on the squeezable contacts only (as ``form.lp``, on the
    columns S of W_n and with ``c >= 0``).
    """

    strong_force_closure: bool
    form: FormClosureCertificate
    row_intensities: Vector
    row_coefficients: Vector
    in_equilibrium: bool
    squeezable: tuple[bool, ...]
    squeeze_intensities: Vector
    squeeze_twist: Vector
    lp37: LPCertificate
    measure: Fraction
    measure_lp: LPCertificate | None
    kind: str = "strong_force_closure"


@dataclass(frozen=True)
class MotionCertificate(Record):
    """The motion status (Theorems 2, 4, 5) with its witness; the force formulation is
    ``max b^T c  s.t.  W_n c = -g_ext,  c >= 0`` and the velocity formulation
    ``min -g_ext^T q  s.t.  W_n^T q >= b`` (``b = J_n theta_dot``).

    * ``first_order_stable``: ``intensities`` c and ``velocity`` q, feasible and complementary
      (so both optimal), and ``basis``: n_q contacts with ``c_i > 0`` whose wrenches are
      independent, so ``W_B^T q = b_B`` pins the optimal face to the point q;
    * ``indeterminate``: c and q as above, and a ``free_direction`` d != 0 and ``step`` t > 0
      with ``q + t d`` feasible and complementary with c as well: a second optimal velocity;
    * ``unstable``: a ``falling_twist`` d with ``W_n^T d >= 0`` and ``g_ext^T d > 0`` and a
      ``velocity`` q with ``W_n^T q >= b`` (so (13) is feasible and unbounded);
    * ``infeasible``: ``intensities`` c >= 0 with ``W_n c = 0`` and ``b^T c > 0`` (crushing).
    """

    status: str
    intensities: Vector | None = None
    velocity: Vector | None = None
    basis: tuple[int, ...] | None = None
    free_direction: Vector | None = None
    step: Fraction | None = None
    falling_twist: Vector | None = None
    kind: str = "motion"
