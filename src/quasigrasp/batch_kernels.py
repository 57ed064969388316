"""Batch analysis of many grasps of one shape: the analysis core, compiled, over a stack.

For B grasps with the same ``n_q`` (3 planar, 6 spatial) and ``n_c``, given as stacked
physical arrays ``W`` (B, n_q, n_c), ``g`` (B, n_q) and ``b`` (B, n_c):

* :func:`predict_motion_batch` - the motion status of :func:`quasigrasp.predict_motion`
  (Theorems 2, 4, 5), q_dot, the forces and the kept contacts, per grasp;
* :func:`form_closure_batch` - the form-closure test and measure d of (25)–(28) with the box;
* :func:`strong_force_closure_batch` - Theorem 3 and the objective of the LP (37)–(39);
* :func:`normalize_arrays` - the normalisation of :meth:`quasigrasp.grasp.Grasp.normalized`
  (matrix form), vectorised over the batch.

Each grasp is normalised as ``Grasp.normalized()`` does, then the very functions the per-grasp
analyses run (:func:`quasigrasp.core.motion.motion_one`,
:func:`quasigrasp.core.closure.form_closure_box`, :func:`quasigrasp.core.closure.strong_force_one`)
run compiled in one loop (``prange`` over chunks of grasps, one LP workspace per chunk; serial
below :data:`PARALLEL_THRESHOLD` grasps, where threads cost more than they save). A grasp on
which the compiled simplex meets numerical trouble (iteration limit, singular basis) is
re-run on the same core interpreted with HiGHS (``MotionBatch.fallback``); without numba
every grasp runs that way.

Motion status codes (:data:`MOTION_STATUS_NAMES`, shared with every layer): ``0``
first_order_stable, ``1`` indeterminate, ``2`` unstable, ``3`` infeasible, ``9`` numerical
trouble (only left when HiGHS failed too).

>>> import numpy as np
>>> W = np.array([[[0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, -0.5]]])  # floor + wall
>>> r = predict_motion_batch(W, np.array([[-0.5, -1.0, -0.5]]), np.zeros((1, 3)))
>>> int(r.status[0]), r.contact_forces[0].round(6).tolist()
(0, [0.25, 0.75, 0.5])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .core import closure as core_closure
from .core import motion as core_motion
from .core.jit import interpreted, is_active, resolve_engine
from .core.linalg import zero_force_column, zero_force_column_numpy
from .core.lp import workspace
from .core.motion import (
    FIRST_ORDER_STABLE,
    INDETERMINATE,
    INFEASIBLE_MOTION,
    NUMERICAL_TROUBLE,
    UNSTABLE,
)
from .core.motion import STATUS_NAMES as MOTION_STATUS_NAMES
from .normalization import NormalizedArrays, normalize_arrays
from .tolerances import DEFAULT_TOLERANCES, Tolerances
from .validation import MAX_MAGNITUDE, GraspInputError, largest_magnitude

__all__ = [
    "FIRST_ORDER_STABLE",
    "INDETERMINATE",
    "INFEASIBLE_MOTION",
    "MOTION_STATUS_NAMES",
    "NUMERICAL_TROUBLE",
    "PARALLEL_THRESHOLD",
    "UNSTABLE",
    "MotionBatch",
    "NormalizedArrays",
    "closures_batch",
    "form_closure_batch",
    "normalize_arrays",
    "predict_motion_batch",
    "strong_force_closure_batch",
    "warm_up",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: below this many grasps (times contacts / 8) the kernels run on one thread: on the 2-core
#: machine two threads were 2-4x slower than one for small batches
PARALLEL_THRESHOLD = 2000


def _nchunks(nb: int, n_c: int) -> int:
    """Chunks of the ``prange`` loop: 1 (serial) for small batches, else 8 per thread."""
    if nb * max(n_c, 8) < 8 * PARALLEL_THRESHOLD:
        return 1
    import numba

    threads = numba.get_num_threads()
    return max(1, min(nb, 1 if threads == 1 else 8 * threads))


def _array(value: ArrayLike, field: str) -> FloatArray:
    """A real float array (any shape) or GraspInputError naming ``field``."""
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError, OverflowError):
        raise GraspInputError(field, "expected a rectangular array of numbers") from None
    if arr.dtype == object or arr.dtype.kind not in "biuf":
        kind = "complex numbers" if arr.dtype.kind == "c" else "not a rectangular array of real numbers"
        raise GraspInputError(field, f"expected real numbers, got {kind}")
    arr = np.asarray(arr, dtype=np.float64, order="C")  # writable and C-ordered: the compiled kernels' one type
    if not arr.flags.writeable:
        arr = arr.copy()
    big = largest_magnitude(arr)
    if not np.isfinite(big):
        raise GraspInputError(field, "contains non-finite numbers")
    if big > MAX_MAGNITUDE:
        raise GraspInputError(field, f"contains a number of magnitude above {MAX_MAGNITUDE:g}")
    return arr


def _length_scales(length_scale: ArrayLike | None, nb: int) -> FloatArray | None:
    if length_scale is None:
        return None
    ls = _array(length_scale, "length_scale")
    if ls.ndim == 0:
        ls = np.full(nb, float(ls))
    if ls.shape != (nb,):
        raise GraspInputError("length_scale", f"expected shape ({nb},), got {ls.shape}")
    if np.any(ls <= 0.0):
        raise GraspInputError("length_scale", "every length scale must be positive")
    return ls


def _check(W: ArrayLike, g: ArrayLike | None, b: ArrayLike | None, need_g: bool, need_b: bool
           ) -> tuple[FloatArray, FloatArray, FloatArray]:
    w = _array(W, "W")
    if w.ndim != 3 or w.shape[1] not in (3, 6) or w.shape[2] < 1:
        raise GraspInputError("W", f"expected shape (B, 3 or 6, n_c >= 1), got {w.shape}")
    nb, n_q, n_c = w.shape
    gv = np.zeros((nb, n_q)) if g is None else _array(g, "g")
    bv = np.zeros((nb, n_c)) if b is None else _array(b, "b")
    if need_g and gv.shape != (nb, n_q):
        raise GraspInputError("g", f"expected shape ({nb}, {n_q}), got {gv.shape}")
    if need_b and bv.shape != (nb, n_c):
        raise GraspInputError("b", f"expected shape ({nb}, {n_c}), got {bv.shape}")
    nf = 2 if n_q == 3 else 3
    first = (zero_force_column if is_active() else zero_force_column_numpy)(w, nf)
    if first >= 0:
        k, i = divmod(first, n_c)
        raise GraspInputError(f"W[{k}]", f"column {i} has a zero force part (zero normal)")
    return w, gv, bv


@dataclass(frozen=True)
class MotionBatch:
    """Answers of :func:`predict_motion_batch`, one row per grasp (physical units).

    ``status`` codes of :data:`MOTION_STATUS_NAMES`; ``object_velocity`` q_dot (the unique
    optimum for first_order_stable, the least-norm optimal q_dot ``argmin ||D^-1 q_dot||`` -
    the Euclidean norm of the physical twist - for indeterminate; NaN otherwise);
    ``contact_forces`` an optimal dual c_n of (3') (NaN unless 0 or 1); ``maintained`` the
    contacts whose constraint (3') is tight at that q_dot; ``power_residual``
    ``|(-g^T q_dot) - b^T c_n| / (1 + |g|^T |q_dot| + |b|^T |c_n|)`` (duality theorem);
    ``lp_velocity`` the LP vertex; ``fallback`` the grasps that ran on HiGHS (all of them with
    ``engine="highs"``; with the compiled engine, those where it met numerical trouble).
    """

    status: NDArray[np.int8]
    object_velocity: FloatArray
    contact_forces: FloatArray
    maintained: BoolArray
    power_residual: FloatArray
    lp_velocity: FloatArray
    fallback: BoolArray

    def status_names(self) -> list[str]:
        """The statuses as the strings of :class:`~quasigrasp.motion.velocity.MotionStatus`."""
        return [MOTION_STATUS_NAMES[int(s)] for s in self.status]

    def __len__(self) -> int:
        return int(self.status.shape[0])


def _cholesky_factors(mass_matrix: ArrayLike | None, nb: int, n_q: int, tol: Tolerances) -> FloatArray:
    """The Cholesky factors L (``M = L L^T``) of the grasps' mass matrices (about W's reference
    point), or (B, 0, 0) without them: the tie-break's metric (:func:`quasigrasp.core.motion.motion_record`)."""
    if mass_matrix is None:
        return np.zeros((nb, 0, 0))
    m = _array(mass_matrix, "mass_matrix")
    if m.shape != (nb, n_q, n_q):
        raise GraspInputError("mass_matrix", f"expected shape ({nb}, {n_q}, {n_q}), got {m.shape}")
    atol = tol.roundoff * float(np.abs(m).max(initial=0.0))
    if not np.allclose(m, np.swapaxes(m, 1, 2), rtol=tol.symmetry, atol=atol):
        raise GraspInputError("mass_matrix", "every mass matrix must be symmetric positive definite")
    try:
        return np.ascontiguousarray(np.linalg.cholesky(m))
    except np.linalg.LinAlgError:
        raise GraspInputError("mass_matrix", "every mass matrix must be symmetric positive definite") from None


def _setup(W: ArrayLike, g: ArrayLike | None, b: ArrayLike | None, engine: str, length_scale: ArrayLike | None,
           hand: bool = False) -> tuple[FloatArray, FloatArray, FloatArray, str, FloatArray, NDArray[np.int8]]:
    """A kernel's inputs checked (:func:`_check`; ``g`` only when given, ``b`` with ``hand``), its
    engine resolved, each grasp's length scale (0: matrix form) and the status row, all trouble."""
    w, gv, bv = _check(W, g, b, g is not None, hand)
    nb = w.shape[0]
    ls = _length_scales(length_scale, nb)
    length = np.zeros(nb) if ls is None else ls
    return w, gv, bv, resolve_engine(engine), length, np.full(nb, NUMERICAL_TROUBLE, dtype=np.int8)


def predict_motion_batch(
    W: ArrayLike, g: ArrayLike, b: ArrayLike | None = None, *, engine: str = "auto",
    tolerances: Tolerances = DEFAULT_TOLERANCES, length_scale: ArrayLike | None = None,
    mass_matrix: ArrayLike | None = None,
) -> MotionBatch:
    """Motion prediction (13), (3'), (15), (5), (6) for B grasps of one shape.

    ``W`` (B, n_q, n_c) wrench matrices, ``g`` (B, n_q) external wrenches, ``b`` (B, n_c)
    hand normal velocities J_n theta_dot (default 0), all physical. Each grasp runs
    :func:`quasigrasp.core.motion.motion_record`: normalisation, then
    :func:`quasigrasp.core.motion.motion_one`, the function :func:`quasigrasp.predict_motion`
    runs: the same status, q_dot and forces. ``engine``: "auto" (compiled where numba is
    present), "fast" or "highs" (the core interpreted with HiGHS, grasp by grasp).
    Indeterminate q_dot: least kinetic energy with ``mass_matrix`` (B, n_q, n_q: each grasp's
    mass matrix for twists about W's reference point), else least Euclidean norm.
    ``length_scale`` (B,) gives each grasp's characteristic length L (as
    ``Grasp.normalized()`` takes it from contact points); default: from W (matrix form).
    An ill-conditioned grasp (``tolerances.conditioning``) is decided in exact arithmetic, as
    :func:`quasigrasp.predict_motion` decides it: its row has ``fallback`` True, and when
    indeterminate its velocity is the exact LP vertex (no tie-break).
    """
    w, gv, bv, engine, length, status = _setup(W, g, b, engine, length_scale, hand=True)
    return _predict_motion(w, gv, bv, engine, length, status, tolerances, mass_matrix)


def _prepared(w: FloatArray, g: FloatArray, b: FloatArray, length: FloatArray
              ) -> tuple[FloatArray, FloatArray, FloatArray, str, FloatArray, NDArray[np.int8]]:
    """What :func:`_setup` gives, for kernel inputs the batch made itself from checked columns
    (:func:`quasigrasp.batch.records.kernel_stacks`: float64, C-ordered, finite numbers far below
    ``MAX_MAGNITUDE``, unit normals, positive length scales): nothing to check again."""
    return w, g, b, resolve_engine("auto"), length, np.full(w.shape[0], NUMERICAL_TROUBLE, dtype=np.int8)


def _predict_motion_prepared(w: FloatArray, g: FloatArray, b: FloatArray, length: FloatArray) -> MotionBatch:
    """:func:`predict_motion_batch` (default tolerances, least-norm tie-break) of kernel inputs the
    batch made itself (:func:`_prepared`: not checked again). Internal: only for those inputs (the
    compiled kernels trust their shapes)."""
    return _predict_motion(*_prepared(w, g, b, length), DEFAULT_TOLERANCES, None)


def _closures_prepared(w: FloatArray, g: FloatArray, length: FloatArray
                      ) -> tuple[BoolArray, FloatArray, BoolArray, FloatArray]:
    """:func:`closures_batch` (default tolerances) of kernel inputs the batch made itself
    (:func:`_prepared`: not checked again). Internal, as :func:`_predict_motion_prepared`."""
    w, g, _, engine, length, status = _prepared(w, g, g, length)
    return _closures(w, g, engine, length, status, DEFAULT_TOLERANCES)


def _predict_motion(w: FloatArray, gv: FloatArray, bv: FloatArray, engine: str, length: FloatArray,
                    status: NDArray[np.int8], tolerances: Tolerances, mass_matrix: ArrayLike | None) -> MotionBatch:
    """:func:`predict_motion_batch` of its checked inputs."""
    nb, n_q, n_c = w.shape
    chol = _cholesky_factors(mass_matrix, nb, n_q, tolerances)
    q_dot = np.full((nb, n_q), np.nan)
    q_lp = np.full((nb, n_q), np.nan)
    forces = np.full((nb, n_c), np.nan)
    maint = np.zeros((nb, n_c), dtype=np.bool_)
    residual = np.full(nb, np.nan)
    tols = tolerances.as_array(n_c)
    if engine == "fast" and nb:
        core_motion.motion_batch(w, gv, bv, length, chol, tols, _nchunks(nb, n_c), status, q_dot, q_lp, forces,
                                 maint, residual)
    fallback = status == NUMERICAL_TROUBLE
    if fallback.any():
        run = interpreted(core_motion.motion_record)
        ws = interpreted(workspace)(n_c + n_q + 1, 2 * n_c + n_q + 1)
        scratch = interpreted(core_motion.record_scratch)(n_q, n_c)
        for i in np.flatnonzero(fallback):
            status[i], residual[i] = run(w[i], gv[i], bv[i], float(length[i]), chol[i], tols, ws, scratch, q_dot[i],
                                         q_lp[i], forces[i], maint[i])
    exact_rows = np.flatnonzero(status == core_motion.ILL_CONDITIONED)
    if exact_rows.size:  # ill-conditioned (tolerances.conditioning): exact arithmetic decides, as predict_motion
        _exact_rows(exact_rows, w, gv, bv, tolerances, status, q_dot, q_lp, forces, maint, residual)
        fallback[exact_rows] = True
    return MotionBatch(status, q_dot, forces, maint, residual, q_lp, fallback)


def _exact_rows(rows: NDArray[np.int64], w: FloatArray, g: FloatArray, b: FloatArray, tolerances: Tolerances,
                status: NDArray[np.int8], q_dot: FloatArray, q_lp: FloatArray, forces: FloatArray,
                maint: BoolArray, residual: FloatArray) -> None:
    """The rows of ill-conditioned grasps, decided in exact arithmetic on their physical arrays
    (:func:`quasigrasp.motion.velocity.exact_motion` of the matrix-form grasp)."""
    from .grasp import Grasp
    from .motion.velocity import exact_motion
    from .results import MOTION_STATUS_CODES

    code_of = {name: code for code, name in MOTION_STATUS_CODES.items()}
    for i in rows.tolist():
        r = exact_motion(Grasp.from_matrices(w[i], g[i], b[i], tolerances=tolerances))
        status[i] = code_of[r.status]
        if r.object_velocity is not None and r.contact_forces is not None and r.contact_modes is not None:
            q_dot[i], forces[i] = r.object_velocity, r.contact_forces
            q_lp[i] = r.lp_velocity if r.lp_velocity is not None else r.object_velocity
            maint[i] = [m == "maintained" for m in r.contact_modes]
            residual[i] = np.nan if r.power_residual is None else r.power_residual


def form_closure_batch(W: ArrayLike, *, tolerances: Tolerances = DEFAULT_TOLERANCES,
                       length_scale: ArrayLike | None = None, engine: str = "auto") -> tuple[BoolArray, FloatArray]:
    """Form closure (25)–(28), default box -1 <= c <= 1, for B grasps: ``(form_closure, d)``.

    Each grasp runs :func:`quasigrasp.core.closure.form_closure_box`, as
    :func:`quasigrasp.form_closure` does: closure iff the normalised W has full row rank and
    d exceeds ``tolerances.positive``; ``d`` is the measure (0 without form closure).

    >>> import math
    >>> a = 1.2
    >>> W = [[[0, 0, 1, -math.cos(a)], [1, 1, 0, -math.sin(a)], [-1, 0, 1.75, 0]]]
    >>> fc, d = form_closure_batch(W)
    >>> bool(fc[0]), round(float(d[0]), 3)
    (True, 0.298)
    """
    w, _, _, engine, length, status = _setup(W, None, None, engine, length_scale)
    nb, n_q, n_c = w.shape
    closed = np.zeros(nb, dtype=np.bool_)
    measure = np.full(nb, np.nan)
    tols = tolerances.as_array()
    if engine == "fast" and nb:
        core_closure.form_closure_batch(w, length, tols, _nchunks(nb, n_c), status, closed, measure)
    trouble = np.flatnonzero(status != 0)
    if trouble.size:
        run = interpreted(core_closure.form_closure_record)
        ws = interpreted(workspace)(n_c + n_q + 1, 2 * n_c + n_q + 1)
        support, c_null = np.empty(n_c, dtype=np.bool_), np.empty(n_c)
        for i in trouble:
            status[i], closed[i], measure[i] = run(w[i], float(length[i]), tols, ws, support, c_null)
    return closed, measure


def strong_force_closure_batch(W: ArrayLike, g: ArrayLike, *, tolerances: Tolerances = DEFAULT_TOLERANCES,
                               length_scale: ArrayLike | None = None, engine: str = "auto"
                               ) -> tuple[BoolArray, FloatArray]:
    """Strong force closure (Theorem 3) and the LP (37)–(39)'s objective for B grasps.

    Each grasp runs :func:`quasigrasp.core.closure.strong_force_one`, as
    :func:`quasigrasp.strong_force_closure` does: ``sfc`` iff no form closure, equilibrium
    (``W c_row = -g``, ``c_row = -W^+ g``), and the largest-support nonnegative null vector of
    W is positive wherever c_row is negative; ``objective`` is ``max 1^T c_null`` (NaN when
    the box makes the printed LP infeasible).

    >>> W = [[[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, 0.4]]]   # Table II, a = 0.4
    >>> sfc, obj = strong_force_closure_batch(W, [[0, -1, 0]])
    >>> bool(sfc[0]), round(float(obj[0]), 6)
    (True, 2.0)
    """
    _, _, sfc, objective = closures_batch(W, g, tolerances=tolerances, length_scale=length_scale, engine=engine)
    return sfc, objective


def closures_batch(W: ArrayLike, g: ArrayLike, *, tolerances: Tolerances = DEFAULT_TOLERANCES,
                   length_scale: ArrayLike | None = None, engine: str = "auto"
                   ) -> tuple[BoolArray, FloatArray, BoolArray, FloatArray]:
    """Form closure with its measure d and strong force closure with its objective, in one pass:
    ``(form_closure, d, sfc, objective)``, as :func:`form_closure_batch` and
    :func:`strong_force_closure_batch` give them (Theorem 3 decides form closure first, so the
    two cost one call).

    >>> W = [[[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, 0.4]]]   # Table II, a = 0.4
    >>> fc, d, sfc, obj = closures_batch(W, [[0, -1, 0]])
    >>> bool(fc[0]), float(d[0]), bool(sfc[0])
    (False, 0.0, True)
    """
    w, gv, _, engine, length, status = _setup(W, g, None, engine, length_scale)
    return _closures(w, gv, engine, length, status, tolerances)


def _closures(w: FloatArray, gv: FloatArray, engine: str, length: FloatArray, status: NDArray[np.int8],
              tolerances: Tolerances) -> tuple[BoolArray, FloatArray, BoolArray, FloatArray]:
    """:func:`closures_batch` of its checked inputs."""
    nb, n_q, n_c = w.shape
    sfc = np.zeros(nb, dtype=np.bool_)
    objective = np.full(nb, np.nan)
    closed = np.zeros(nb, dtype=np.bool_)
    measure = np.full(nb, np.nan)
    tols = tolerances.as_array()
    if engine == "fast" and nb:
        core_closure.strong_force_batch(w, gv, length, tols, _nchunks(nb, n_c), status, sfc, objective, closed,
                                        measure)
    trouble = np.flatnonzero(status != 0)
    if trouble.size:
        run = interpreted(core_closure.strong_force_record)
        ws = interpreted(workspace)(n_c + n_q + 1, 2 * n_c + n_q + 1)
        scratch = interpreted(core_closure.closure_scratch)(n_q, n_c)
        c_row, c_null = np.empty(n_c), np.empty(n_c)
        support = np.empty(n_c, dtype=np.bool_)
        flags = np.empty(4, dtype=np.bool_)
        for i in trouble:
            status[i], objective[i], measure[i] = run(w[i], gv[i], float(length[i]), tols, ws, scratch, c_row,
                                                      support, c_null, flags)
            sfc[i] = flags[core_closure.FLAG_STRONG]
            closed[i] = flags[core_closure.FLAG_FORM_CLOSURE]
    return closed, measure, sfc, objective


def warm_up() -> None:
    """Compile (or load from the on-disk cache) the analysis core; nothing without numba."""
    from .core.jit import HAVE_NUMBA, activate

    if HAVE_NUMBA:
        activate()
