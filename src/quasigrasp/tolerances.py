"""The one tolerance policy of quasigrasp.

Every analysis works on a *normalised* copy of the grasp (see
:meth:`quasigrasp.grasp.Grasp.normalized`): moments are taken about the contacts' centroid
and divided by a characteristic length ``L`` of the grasp (the largest distance of a
contact or the centre of mass from that centroid), wrenches by a force scale ``F`` and the
hand's normal velocities by a velocity scale ``V``. A grasp given in millimetres and kilonewtons and the
same grasp in metres and newtons therefore give the same normalised problem, and the
absolute tolerances below apply to numbers of order one.

=====================  =======================================================================
``rank``               singular values below ``rank * sigma_max`` (of the normalised W_n) count
                       as zero: rank, null spaces, linear independence of contacts.
``feasibility``        a constraint violated by at most this (normalised) is satisfied;
                       a slack at most this is *tight* (a maintained contact).
``positive``           a quantity above this is positive: the form-closure measure d, a wrench
                       intensity c_i, a null-space intensity. Table I's d = 9.6e-5 at
                       alpha = 1.5707 is well above it.
``optimality``         objective differences below this (relative to 1 + |objective|) are ties.
``equilibrium``        a residual ``|W c + g|`` (normalised) at most ``max(feasibility, this)``
                       is equilibrium (Theorem 3's ``c_row``); also the bound on ``|N^T g|``
                       of Corollary 5.2 and on the violation of a face's inequalities by
                       the least-norm point.
``pinv_cutoff``        singular values below this times sigma_max are dropped in ``W^+``
                       (numpy's ``pinv`` default).
``roundoff``           reported numbers below this (relative) are printed as exactly 0, and a
                       least-distance program whose residual is below it is infeasible.
``no_length``          a grasp in matrix form whose moments are at most this times its forces
                       has no length (L = 1): pure forces, or normals through one point.
``twist_roundoff``     entries of a twist mapped back to physical units below this times its
                       largest (at least 1) are exactly 0.
``bland_after``        consecutive degenerate pivots of the dense simplex before Bland's rule.
``iteration_base``,    the dense simplex stops after ``base + per_variable * (m + n)``
``iterations_per_      iterations (then HiGHS takes over).
variable``
=====================  =======================================================================

Inside the compiled core the tolerances travel as the array :meth:`Tolerances.as_array`,
indexed by the constants ``RANK``, ``FEASIBILITY``, ``POSITIVE``, ``OPTIMALITY``,
``EQUILIBRIUM``, ``PINV_CUTOFF``, ``ROUNDOFF``, ``NO_LENGTH`` and ``TWIST_ROUNDOFF`` of this module.

>>> DEFAULT_TOLERANCES.positive
1e-09
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DEFAULT_TOLERANCES", "EQUILIBRIUM", "FEASIBILITY", "NO_LENGTH", "N_FLOATS", "OPTIMALITY", "PINV_CUTOFF",
           "POSITIVE", "RANK", "ROUNDOFF", "SIMPLEX_TOLERANCES", "TWIST_ROUNDOFF", "SimplexTolerances",
           "Tolerances"]

_FLOATS = ("rank", "feasibility", "positive", "optimality", "equilibrium", "pinv_cutoff", "roundoff", "no_length",
           "twist_roundoff")
RANK, FEASIBILITY, POSITIVE, OPTIMALITY, EQUILIBRIUM, PINV_CUTOFF, ROUNDOFF, NO_LENGTH, TWIST_ROUNDOFF = range(9)
#: the length of :meth:`Tolerances.as_array`
N_FLOATS = len(_FLOATS)


@dataclass(frozen=True, slots=True)
class Tolerances:
    """Absolute tolerances on the normalised problem (see the module docstring)."""

    rank: float = 1e-9
    feasibility: float = 1e-9
    positive: float = 1e-9
    optimality: float = 1e-9
    equilibrium: float = 1e-7
    pinv_cutoff: float = 1e-15
    roundoff: float = 1e-12
    no_length: float = 1e-12
    twist_roundoff: float = 1e-14
    bland_after: int = 20
    iteration_base: int = 200
    iterations_per_variable: int = 50

    def __post_init__(self) -> None:
        for name in _FLOATS:
            value = getattr(self, name)
            if isinstance(value, bool) or not (isinstance(value, float | int) and 0.0 < float(value) < 1.0):
                raise ValueError(f"tolerances.{name} must be a number in (0, 1), got {value!r}")
        for name in ("bland_after", "iteration_base", "iterations_per_variable"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 10**6:
                raise ValueError(f"tolerances.{name} must be an integer in [0, 1e6], got {value!r}")

    def as_array(self) -> np.ndarray:
        """The float tolerances as the array the compiled core takes (indices of this module).

        >>> float(DEFAULT_TOLERANCES.as_array()[RANK])
        1e-09
        """
        arr = _ARRAYS.get(self)
        if arr is None:
            arr = _ARRAYS[self] = np.array([getattr(self, name) for name in _FLOATS])
        return arr


_ARRAYS: dict[Tolerances, np.ndarray] = {}

DEFAULT_TOLERANCES = Tolerances()


@dataclass(frozen=True, slots=True)
class SimplexTolerances:
    """The dense simplex's own tolerances (:mod:`quasigrasp.lp._simplex`), on the normalised LPs.

    They are compiled into the simplex (numba freezes module constants), so they are not set per
    call; a grasp's :class:`Tolerances` decide what its answers mean, these only how the engine
    pivots. HiGHS has its own (its defaults).

    ===============  ====================================================================
    ``primal``       a basic variable further than this outside its bounds is infeasible
    ``harris``       bound relaxation of the Harris ratio test (below ``primal``)
    ``dual``         reduced costs (relative to 1 + max|c| in phase 2) that count as zero
    ``pivot``        smallest usable |alpha_i| in a ratio test
    ``singular``     smallest pivot accepted when (re)factorising the basis
    ``degenerate``   a step below this is a degenerate pivot (counted towards Bland's rule)
    ``accurate``     relative residual of ``[A -I] x = 0`` and ``B^T y = c_B`` below which the
                     updated inverse is trusted at optimality without refactorising; also the
                     relative tie of two ratios under Bland's rule
    ``refactor``     pivots between refactorisations of the basis inverse
    ===============  ====================================================================
    """

    primal: float = 1e-9
    harris: float = 1e-10
    dual: float = 1e-9
    pivot: float = 1e-9
    singular: float = 1e-11
    degenerate: float = 1e-12
    accurate: float = 1e-12
    refactor: int = 50


SIMPLEX_TOLERANCES = SimplexTolerances()
