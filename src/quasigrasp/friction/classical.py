"""The classical approach with Coulomb friction, for planar grasps (the paper, Section V: "when
friction is significant, the linear program is invalid, and the 'classical' approach must be used").

Every contact with friction takes one of four modes: ``break`` (separates: no force), ``stick``
(no relative tangential velocity: any force in its cone), ``slide+`` or ``slide-`` (relative
tangential velocity, object point minus hand point, along +t or -t: the friction force ``mu c_n``
opposes it); a frictionless contact ``break`` or ``maintained``. A combination is *consistent*
when

* kinematics: some q_dot keeps the maintained contacts' normal velocities (``W_n^T q_dot = J_n
  theta_dot``), the sticking ones' tangential velocities (zero relative), and strictly separates the
  breaking ones and slides the sliding ones in their direction (an LP with a margin that must be
  positive);
* equilibrium: ``sum_i (c_n,i w_n,i + c_t,i w_t,i) + g_ext = 0`` with ``c_n >= 0``, ``|c_t| <= mu c_n``
  when sticking and ``c_t = -+ mu c_n`` when sliding (an LP).

Unlike the frictionless problem, a frictional one can have several consistent combinations or
none (the result's status says which); all are enumerated, ``4^k 2^(n_c - k)`` of them for k
frictional contacts, up to ``MAX_CONTACTS`` contacts.

The box of :mod:`.bound`, pushed at height h: below mu = w / (2 h) it slides along; above, it tips
over its front corner (the floor's tangent t points along -x: sliding to +x is slide-):

>>> from quasigrasp import Grasp, Gravity
>>> def box(mu):
...     return Grasp.planar([[-0.5, 0], [0.5, 0], [-0.5, 0.8]], [[0, 1], [0, 1], [1, 0]],
...                         gravity=Gravity(1.0, [0, 0.5], [0, -9.81], inertia=1 / 6),
...                         hand_velocity=[[0, 0], [0, 0], [0.1, 0]], mu=[mu, mu, 0])
>>> [s.contact_modes for s in classical_motion(box(0.3)).solutions]
[('slide-', 'slide-', 'maintained')]
>>> [s.contact_modes for s in classical_motion(box(0.9)).solutions]
[('break', 'stick', 'maintained')]
"""

from __future__ import annotations

import enum
import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..grasp import Grasp, as_grasp, numerical_rank
from ..lp import LinearProgram, solve
from ..results import Record, Result
from ..validation import GraspInputError
from . import cones as fc
from .bound import hand_point_velocities

__all__ = ["MAX_CONTACTS", "FrictionalMotionResult", "FrictionalMotionStatus", "FrictionalSolution",
           "classical_motion"]

FloatArray = NDArray[np.float64]

#: the most contacts enumerated (4^6 = 4096 combinations when all have friction)
MAX_CONTACTS = 6


class FrictionalMotionStatus(enum.StrEnum):
    """How many consistent contact-mode combinations the frictional problem has."""

    UNIQUE = "unique"
    MULTIPLE = "multiple"
    NONE = "none"


@dataclass(frozen=True)
class FrictionalSolution(Record):
    """One consistent combination: the modes, a q_dot (``velocity_unique``: the only one), the
    normal and tangential forces (one admissible set)."""

    contact_modes: tuple[str, ...]
    object_velocity: FloatArray
    normal_forces: FloatArray
    tangential_forces: FloatArray
    velocity_unique: bool


@dataclass(frozen=True)
class FrictionalMotionResult(Result):
    """Every consistent combination of the frictional classical approach (module docstring)."""

    status: FrictionalMotionStatus
    solutions: tuple[FrictionalSolution, ...]
    combinations_checked: int
    message: str


def classical_motion(grasp: Grasp) -> FrictionalMotionResult:
    """The planar frictional classical approach (module docstring)."""
    grasp = as_grasp(grasp)
    if grasp.dimension != 2:
        raise GraspInputError("grasp", "the frictional classical approach is planar")
    if grasp.n_c > MAX_CONTACTS:
        raise GraspInputError("contacts", f"at most {MAX_CONTACTS} contacts are enumerated, got {grasp.n_c}")
    fc._require_contacts(grasp)
    ng = grasp.normalized()
    tol = grasp.tolerances
    wn = ng.wrench_matrix
    wt = fc.tangent_wrenches(grasp)[:, 0, :].T  # n_q x n_c, normalised like W_n
    bases = fc.tangent_bases(grasp)[:, 0, :]
    hand_v, _ = hand_point_velocities(grasp)
    bn = ng.hand_normal_velocity
    bt = np.sum(bases * hand_v, axis=1) / ng.velocity_scale
    g = ng.external_wrench
    mu = fc.friction_coefficients(grasp)
    choices = [("break", "stick", "slide+", "slide-") if mu[i] > 0 else ("break", "maintained")
               for i in range(grasp.n_c)]
    solutions: list[FrictionalSolution] = []
    checked = 0
    for modes in itertools.product(*choices):
        checked += 1
        forces = _equilibrium(modes, wn, wt, g, mu)
        if forces is None:
            continue
        kin = _kinematics(modes, wn, wt, bn, bt, tol.feasibility)
        if kin is None:
            continue
        x, unique = kin
        cn, ct = forces
        solutions.append(FrictionalSolution(tuple(modes), ng.twist_to_physical(x), ng.intensity_to_physical(cn),
                                            ng.intensity_to_physical(ct), unique))
    if not solutions:
        status, msg = FrictionalMotionStatus.NONE, "no combination is consistent: no quasi-static motion"
    elif len(solutions) == 1:
        status, msg = FrictionalMotionStatus.UNIQUE, "one consistent combination"
    else:
        status, msg = FrictionalMotionStatus.MULTIPLE, f"{len(solutions)} consistent combinations (the problem " \
                                                       "is ambiguous, as frictional problems can be)"
    return FrictionalMotionResult(status, tuple(solutions), checked, msg)


def _equilibrium(modes: tuple[str, ...], wn: FloatArray, wt: FloatArray, g: FloatArray,
                 mu: FloatArray) -> tuple[FloatArray, FloatArray] | None:
    """Admissible (c_n, c_t) for the modes, or None: an LP in c_n >= 0 and the sticking c_t."""
    n_c = wn.shape[1]
    cols, owner, kind = [], [], []
    for i, m in enumerate(modes):
        if m == "break":
            continue
        if m in ("maintained", "slide+", "slide-"):
            sign = {"maintained": 0.0, "slide+": -1.0, "slide-": 1.0}[m]
            cols.append(wn[:, i] + sign * mu[i] * wt[:, i])
            owner.append(i)
            kind.append(("n", sign))
        else:  # stick: c_n and c_t, with |c_t| <= mu c_n
            cols.append(wn[:, i])
            owner.append(i)
            kind.append(("n", 0.0))
            cols.append(wt[:, i])
            owner.append(i)
            kind.append(("t", 0.0))
    if not cols:
        return (np.zeros(n_c), np.zeros(n_c)) if not np.any(g) else None
    a = np.array(cols).T
    k = a.shape[1]
    lower = np.array([0.0 if kd[0] == "n" else -np.inf for kd in kind])
    extra = []
    for j, (kd, i) in enumerate(zip(kind, owner, strict=True)):
        if kd[0] == "t":
            for s in (1.0, -1.0):  # mu c_n - s c_t >= 0
                row = np.zeros(k)
                row[j - 1] = mu[i]
                row[j] = -s
                extra.append(row)
    rows = np.vstack([a] + ([np.array(extra)] if extra else []))
    rl = np.concatenate([-g, np.zeros(len(extra))])
    ru = np.concatenate([-g, np.full(len(extra), np.inf)])
    sol = solve(LinearProgram(np.zeros(k), rows, rl, ru, lower), "highs")
    if not sol.optimal:
        return None
    cn, ct = np.zeros(n_c), np.zeros(n_c)
    for j, (kd, i) in enumerate(zip(kind, owner, strict=True)):
        if kd[0] == "n":
            cn[i] = sol.x[j]
            ct[i] = kd[1] * mu[i] * sol.x[j]
        else:
            ct[i] = sol.x[j]
    return cn + 0.0, ct + 0.0


def _kinematics(modes: tuple[str, ...], wn: FloatArray, wt: FloatArray, bn: FloatArray, bt: FloatArray,
                margin: float) -> tuple[FloatArray, bool] | None:
    """A normalised q_dot realising the modes (strict inequalities by a positive margin), or None;
    with whether it is the only one."""
    n_q = wn.shape[0]
    eq_rows, eq_rhs, ge_rows, ge_rhs = [], [], [], []
    for i, m in enumerate(modes):
        if m == "break":
            ge_rows.append(wn[:, i])
            ge_rhs.append(bn[i])
            continue
        eq_rows.append(wn[:, i])
        eq_rhs.append(bn[i])
        if m == "stick":
            eq_rows.append(wt[:, i])
            eq_rhs.append(bt[i])
        elif m in ("slide+", "slide-"):
            s = 1.0 if m == "slide+" else -1.0
            ge_rows.append(s * wt[:, i])
            ge_rhs.append(s * bt[i])
    # variables (x, t): max t, equalities, ge rows - t >= rhs, t <= 1
    rows, rl, ru = [], [], []
    for r, b in zip(eq_rows, eq_rhs, strict=True):
        rows.append(np.append(r, 0.0))
        rl.append(b)
        ru.append(b)
    for r, b in zip(ge_rows, ge_rhs, strict=True):
        rows.append(np.append(r, -1.0))
        rl.append(b)
        ru.append(np.inf)
    c = np.zeros(n_q + 1)
    c[-1] = -1.0
    if not rows:
        return np.zeros(n_q), False
    col_lower = np.append(np.full(n_q, -np.inf), -np.inf)
    col_upper = np.append(np.full(n_q, np.inf), 1.0)
    sol = solve(LinearProgram(c, np.array(rows), np.array(rl), np.array(ru), col_lower, col_upper), "highs")
    if not sol.optimal or (ge_rows and sol.x[-1] <= margin):
        return None
    unique = bool(eq_rows) and numerical_rank(np.array(eq_rows), margin) == n_q
    return sol.x[:n_q] + 0.0, unique
