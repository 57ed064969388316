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
                       least-distance program whose residual is below it is infeasible; a
                       hand's normal velocity below this times the hand's speed is exactly 0
                       (:func:`quasigrasp.grasp.clean_roundoff`); entries below this times
                       the largest are zero when a matrix is checked for symmetry.
``no_length``          a grasp in matrix form whose moments are at most this times its forces
                       has no length (L = 1): pure forces, or normals through one point.
``twist_roundoff``     entries of a twist mapped back to physical units below this times its
                       largest (at least 1) are exactly 0.
``conditioning``       a singular value of the normalised W_n between ``rank`` and this times
                       sigma_max makes a grasp *ill-conditioned* (normals through nearly one
                       point): equilibrium would need forces of order 1 / sigma_min, and a
                       floating-point engine would decide it by its own tolerances. Its motion
                       is then decided in exact rational arithmetic, whatever the engine (for
                       grasps of at most :data:`EXACT_CONTACTS` contacts). Singular values
                       between ``roundoff`` and ``rank`` times sigma_max are dropped from W_n
                       before the motion LPs, as the rank rule drops them.
``lp_margin``          how far outside its rows and bounds an LP engine may accept a point as
                       feasible, with room to spare (the dense simplex accepts 1e-9, HiGHS 1e-7):
                       a Farkas certificate that holds with every row and bound of LP (37)
                       relaxed by it proves that no engine would find the LP feasible, and the
                       LP is not solved (:func:`quasigrasp.core.closure.strong_force_one`). At
                       least :data:`LP_MARGIN_FLOOR` (1e-6).
``bland_after``        consecutive degenerate pivots of the dense simplex before Bland's rule.
``iteration_base``,    the dense simplex stops after ``base + per_variable * (m + n)``
``iterations_per_      iterations (then HiGHS takes over).
variable``
``symmetry``           a matrix that must be symmetric (a spatial inertia, a batch's mass
                       matrices) is when it equals its transpose to this, relative (and to
                       ``roundoff`` times its largest entry).
``same_twist``         two (normalised) twists that agree to this times 1 + the largest entry
                       of one are the same velocity (the classical approach's solutions).
``nnls_iterations_     NNLS outside the compiled core (scipy's in the classical approach,
per_variable``         :func:`quasigrasp.motion.least_norm.nnls`) stops after this times
                       (rows + columns) iterations.
=====================  =======================================================================

Inside the compiled core the tolerances travel as the array :meth:`Tolerances.as_array`,
indexed by the constants ``RANK``, ``FEASIBILITY``, ``POSITIVE``, ``OPTIMALITY``,
``EQUILIBRIUM``, ``PINV_CUTOFF``, ``ROUNDOFF``, ``NO_LENGTH``, ``TWIST_ROUNDOFF``, ``CONDITIONING``
and ``LP_MARGIN`` of this module (the fields after ``lp_margin`` are not part of it).

The layers above the analyses decide zero, equality and convergence by the policies of this
module too, one frozen dataclass each, reached through one module constant each:

* :data:`GEOMETRY_TOLERANCES` (:class:`GeometryTolerances`): shapes, contacts and their
  normal cones (:mod:`quasigrasp.geometry`);
* :data:`SIMULATION_TOLERANCES` (:class:`SimulationTolerances`): the simulator, its hand
  kinematics and projection (:mod:`quasigrasp.hand.kinematics`), the second-order check
  (:mod:`quasigrasp.motion.second_order`) and the simulation study;
* :data:`DISPLAY_TOLERANCES` (:class:`DisplayTolerances`): the drawings and the comparison
  with the paper's printed values;
* :data:`SIMPLEX_TOLERANCES` (:class:`SimplexTolerances`): how the dense simplex pivots;
* :data:`FRICTION_TOLERANCES` (:class:`FrictionTolerances`): how the analyses with friction
  search and converge (:mod:`quasigrasp.friction`).

A numeric literal below 1e-3 anywhere else in the package is a test failure
(``tests/test_tolerance_policy.py``).

>>> DEFAULT_TOLERANCES.positive
1e-09
>>> GEOMETRY_TOLERANCES.contact, SIMULATION_TOLERANCES.contact
(1e-09, 1e-06)
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "CONDITIONING",
    "DEFAULT_TOLERANCES",
    "DISPLAY_TOLERANCES",
    "EQUILIBRIUM",
    "EXACT_CONTACTS",
    "FEASIBILITY",
    "FRICTION_TOLERANCES",
    "GEOMETRY_TOLERANCES",
    "LP_MARGIN",
    "LP_MARGIN_FLOOR",
    "NO_LENGTH",
    "N_FLOATS",
    "OPTIMALITY",
    "PINV_CUTOFF",
    "POSITIVE",
    "RANK",
    "ROUNDOFF",
    "SIMPLEX_TOLERANCES",
    "SIMULATION_TOLERANCES",
    "TWIST_ROUNDOFF",
    "DisplayTolerances",
    "FrictionTolerances",
    "GeometryTolerances",
    "SimplexTolerances",
    "SimulationTolerances",
    "Tolerances",
]

_FLOATS = ("rank", "feasibility", "positive", "optimality", "equilibrium", "pinv_cutoff", "roundoff", "no_length",
           "twist_roundoff", "conditioning", "lp_margin")
RANK, FEASIBILITY, POSITIVE, OPTIMALITY, EQUILIBRIUM, PINV_CUTOFF, ROUNDOFF, NO_LENGTH, TWIST_ROUNDOFF, CONDITIONING, \
    LP_MARGIN = range(11)
#: the length of :meth:`Tolerances.as_array`
N_FLOATS = len(_FLOATS)
# the float fields after lp_margin (not in as_array), also numbers in (0, 1)
_MORE_FLOATS = ("symmetry", "same_twist")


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
    conditioning: float = 1e-6
    lp_margin: float = 1e-5
    bland_after: int = 20
    iteration_base: int = 200
    iterations_per_variable: int = 50
    symmetry: float = 1e-9
    same_twist: float = 1e-9
    nnls_iterations_per_variable: int = 50

    def __post_init__(self) -> None:
        for name in _FLOATS + _MORE_FLOATS:
            value = getattr(self, name)
            if isinstance(value, bool) or not (isinstance(value, float | int) and 0.0 < float(value) < 1.0):
                raise ValueError(f"tolerances.{name} must be a number in (0, 1), got {value!r}")
        if self.lp_margin < LP_MARGIN_FLOOR:
            raise ValueError(f"tolerances.lp_margin must be at least {LP_MARGIN_FLOOR} (above the LP engines' "
                             f"feasibility tolerances, 1e-9 and HiGHS's 1e-7), got {self.lp_margin!r}")
        for name in ("bland_after", "iteration_base", "iterations_per_variable", "nnls_iterations_per_variable"):
            value = getattr(self, name)
            low = 1 if name == "nnls_iterations_per_variable" else 0
            if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= 10**6:
                raise ValueError(f"tolerances.{name} must be an integer in [{low}, 1e6], got {value!r}")

    def as_array(self, n_c: int = 0) -> np.ndarray:
        """The float tolerances as the array the compiled core takes (indices of this module),
        for a grasp of ``n_c`` contacts: above :data:`EXACT_CONTACTS` its ``CONDITIONING`` entry
        is 0 (no exact decision: exact arithmetic would cost too much).

        >>> float(DEFAULT_TOLERANCES.as_array()[RANK]), float(DEFAULT_TOLERANCES.as_array(1000)[CONDITIONING])
        (1e-09, 0.0)
        """
        big = n_c > EXACT_CONTACTS
        # the default policy by identity: hashing a policy hashes its 20 fields (0.4 µs a call)
        key = big if self is DEFAULT_TOLERANCES else (self, big)
        arr = _ARRAYS.get(key)
        if arr is None:
            arr = np.array([getattr(self, name) for name in _FLOATS])
            if big:
                arr[CONDITIONING] = 0.0
            _ARRAYS[key] = arr
        return arr


_ARRAYS: dict[tuple[Tolerances, bool] | bool, np.ndarray] = {}
#: the smallest ``lp_margin``: ten times HiGHS's primal feasibility tolerance (the dense simplex's is 1e-9)
LP_MARGIN_FLOOR = 1e-6
#: the most contacts of a grasp whose ill-conditioned motion is decided in exact arithmetic
EXACT_CONTACTS = 64

DEFAULT_TOLERANCES = Tolerances()


def _check_policy(policy: object) -> None:
    """Every float field of a policy a finite number > 0, every int field an integer >= 1."""
    for f in dataclasses.fields(policy):  # type: ignore[arg-type]
        value = getattr(policy, f.name)
        kind = type(f.default)
        ok = not isinstance(value, bool) and (
            (isinstance(value, int) and value >= 1) if kind is int
            else (isinstance(value, float | int) and math.isfinite(value) and value > 0.0))
        if not ok:
            what = "an integer >= 1" if kind is int else "a finite number > 0"
            raise ValueError(f"{type(policy).__name__}.{f.name} must be {what}, got {value!r}")


@dataclass(frozen=True, slots=True)
class GeometryTolerances:
    """Tolerances of the shapes and their contacts (:mod:`quasigrasp.geometry`), in the units
    of the geometry unless said to be relative.

    =================  ==================================================================
    ``contact``        the default contact tolerance of the geometry queries (a length,
                       ``DEFAULT_CONTACT_TOLERANCE``): a gap at most this is a contact, a
                       penetration deeper than this is flagged
    ``cone``           a unit normal is in a normal cone when its cosine with a lone ray is
                       above ``1 - cone`` or its cross products with a planar cone's two
                       rays are at least ``-cone``; two rays whose cross product is at most
                       this are one ray
    ``cone_residual``  a spatial normal cone holds a unit normal when the NNLS residual of
                       writing it from the cone's rows is at most this
    ``same_normal``    two faces of a mesh whose unit normals have ``1 - cos`` at most this
                       are one plane
    ``coincident``     relative to the size (largest coordinate + 1): points of a mesh closer
                       than this are one point; a point whose C-function of a polyhedron's
                       facet is at least ``-coincident`` lies on that facet
    ``plane``          a polyhedron's facets are one face when their unit normals agree to
                       this and their offsets to this times the size
    ``on_facet``       a polyhedron's vertex within this times the size of a face's plane
                       belongs to the face
    ``interior``       a Chebyshev radius at most this: the halfspaces bound no interior
    ``rotation``       a 3 x 3 matrix with ``R^T R`` equal to I to this is orthonormal
    ``degenerate``     relative to a polygon's size: an edge at most this long joins
                       coincident vertices, a turn (cross product of edges) at most this
                       times the size squared makes collinear edges; a centre of mass within
                       this (times the largest coordinate) of the outline is inside it
    ``winding``        a convex outline's total turning equals 2 pi to this (radians), else it
                       winds more than once
    ``angle``          two planar normal cones whose arcs meet within this (radians) intersect
    =================  ==================================================================
    """

    contact: float = 1e-9
    cone: float = 1e-9
    cone_residual: float = 1e-7
    same_normal: float = 1e-9
    coincident: float = 1e-9
    plane: float = 1e-8
    on_facet: float = 1e-7
    interior: float = 1e-12
    rotation: float = 1e-9
    degenerate: float = 1e-12
    winding: float = 1e-6
    angle: float = 1e-12

    def __post_init__(self) -> None:
        _check_policy(self)


GEOMETRY_TOLERANCES = GeometryTolerances()


@dataclass(frozen=True, slots=True)
class SimulationTolerances:
    """Tolerances and iteration limits of the simulator (:mod:`quasigrasp.simulation`), its
    kinematics (:mod:`quasigrasp.hand.kinematics`), the second-order check
    (:mod:`quasigrasp.motion.second_order`) and the simulation study.

    ===========================  ==========================================================
    ``contact``                  the default contact tolerance of scenes and the study's (a
                                 length, ``DEFAULT_SCENE_TOLERANCE``)
    ``time``                     the trajectory segment at time t is the one at ``t + time``;
                                 a run at ``t >= end - time * max(1, |end|)`` has ended
    ``duration``                 relative to the trajectory's duration: ``n_steps`` rounds
                                 ``duration / step - this`` up, a remainder below this times
                                 ``max(1, duration)`` is no step (the run snaps to the end);
                                 waypoints closer than this times ``max(1, |t|)`` are one
    ``zero_normal``              a normal-cone bisector shorter than this: no normal
                                 (interlocked corners)
    ``projection``               the projection closes maintained gaps to this times the
                                 contact tolerance
    ``bisection_width``          the bisection of a step towards a forming contact stops when
                                 its bracket (a fraction of the step) is narrower than this
    ``shortest_step``            a bisected step shorter than this fraction is not taken (the
                                 step is halved instead)
    ``max_halvings``             halvings of a step whose projection fails, before giving up
    ``max_bisections``           bisections of a step towards a forming contact
    ``max_turn``                 radians an object may turn in one step (the projection stays
                                 in its basin)
    ``small_angle``              a twist held for dt that turns by less than this (radians)
                                 is a translation
    ``jacobian_step``            the central-difference step of the gaps' Jacobian, times the
                                 object's size
    ``rcond``                    the least-squares cut-off of a Gauss-Newton correction
    ``divergence``               a Gauss-Newton iterate whose worst gap exceeds this times
                                 the previous one (plus the tolerance) diverges
    ``projection_iterations``    Gauss-Newton iterations of one projection (default)
    ``displacement``             the second-order check's finite displacement, relative to
                                 the object's size (``eps``)
    ``flat``                     eigenvalues of the dimensionless potential-energy Hessian
                                 within this are zero (``flat_tol``)
    ``second_order_projection``  the second-order check projects onto the active contacts to
                                 this times the object's size
    ``second_order_iterations``  Gauss-Newton iterations of those projections
    ``min_size``                 the least size of a bare grasp (contacts and centre of mass
                                 all at the reference point)
    ``closing``                  the study closes a fingertip onto the object until its gap
                                 is at most this times the contact tolerance
    ``closing_iterations``       bisections of that closing
    ===========================  ==========================================================
    """

    contact: float = 1e-6
    time: float = 1e-12
    duration: float = 1e-9
    zero_normal: float = 1e-12
    projection: float = 1e-3
    bisection_width: float = 1e-9
    shortest_step: float = 1e-6
    max_halvings: int = 6
    max_bisections: int = 40
    max_turn: float = 0.05
    small_angle: float = 1e-12
    jacobian_step: float = 1e-7
    rcond: float = 1e-10
    divergence: float = 2.0
    projection_iterations: int = 12
    displacement: float = 1e-3
    flat: float = 1e-6
    second_order_projection: float = 1e-12
    second_order_iterations: int = 30
    min_size: float = 1e-12
    closing: float = 0.1
    closing_iterations: int = 80

    def __post_init__(self) -> None:
        _check_policy(self)


SIMULATION_TOLERANCES = SimulationTolerances()


@dataclass(frozen=True, slots=True)
class DisplayTolerances:
    """Tolerances of the drawings (:mod:`quasigrasp.plotting`) and of the comparison with the
    paper's printed values (``quasigrasp paper``).

    ===============  ====================================================================
    ``translation``  a twist with ``|w| L <= translation * |v|`` is drawn as a translation
    ``extent``       a drawing whose extent is below this (in its units) is drawn at this
                     extent
    ``printed_d``    Table I's d agrees with the printed one (three decimals) within this
    ``printed``      Table II's objective and null-space intensities agree with the
                     printed ones within this
    ===============  ====================================================================
    """

    translation: float = 1e-9
    extent: float = 1e-9
    printed_d: float = 0.005
    printed: float = 1e-6

    def __post_init__(self) -> None:
        _check_policy(self)


DISPLAY_TOLERANCES = DisplayTolerances()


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


@dataclass(frozen=True, slots=True)
class FrictionTolerances:
    """How the analyses with Coulomb friction (:mod:`quasigrasp.friction`) search and converge; what
    their answers mean is decided by the grasp's :class:`Tolerances`.

    ==================  ===============================================================
    ``conic_accuracy``  the conic solver's (clarabel's) gap and feasibility tolerances
                        (its defaults are 1e-8): the exact cone's measure is good to about
                        this, and a measure above the grasp's ``equilibrium`` counts
    ``max_bisections``  bisection steps of a transition in mu at most (``min_friction``, the
                        friction bound's spatial scan): each halves the bracket, and 2^-60 of
                        it is below roundoff
    ``grid_high``       the friction bound's spatial scan: mu from ``1 / grid_high`` to
                        ``grid_high``, each point ``grid_ratio`` times the last (a loss below
    ``grid_ratio``      the grid's low end is found by bisection from 0)
    ==================  ===============================================================
    """

    conic_accuracy: float = 1e-10
    max_bisections: int = 60
    grid_high: float = 1e3
    grid_ratio: float = 1.25

    def __post_init__(self) -> None:
        _check_policy(self)
        for name in ("grid_high", "grid_ratio"):
            if getattr(self, name) <= 1.0:
                raise ValueError(f"FrictionTolerances.{name} must be above 1, got {getattr(self, name)!r}")


FRICTION_TOLERANCES = FrictionTolerances()
