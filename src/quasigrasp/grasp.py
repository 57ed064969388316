"""The grasp model: contacts, the wrench matrix W_n, the external wrench g_ext and the hand.

A :class:`Grasp` holds the paper's three inputs (Section II):

* ``W_n`` (n_q x n_c): column i is the unit wrench ``(n_i, p_i x n_i)`` of contact i about
  the object's reference point (eq 2);
* ``g_ext`` (n_q): the external wrench on the object (gravity: ``m g`` at the centre of mass);
* ``J_n theta_dot`` (n_c): the normal component of the hand's velocity at each contact, the
  right-hand side of the kinematic constraint (3) ``W_n^T q_dot >= J_n theta_dot``.

Planar grasps have n_q = 3 with wrenches ``(fx, fy, mz)`` and twists ``(vx, vy, w)``; spatial
grasps n_q = 6 with ``(fx, fy, fz, mx, my, mz)``. Normals point into the object.

>>> g = Grasp.planar([[1, 0], [-1, 0]], [[-1, 0], [1, 0]], external_wrench=[0, 0, 0])
>>> g.wrench_matrix
array([[-1.,  1.],
       [ 0.,  0.],
       [ 0.,  0.]])
>>> g.rank, g.n_q, g.n_c
(1, 3, 2)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import validation
from .core import linalg as core_linalg
from .core import motion as core_motion
from .core import scaling as core_scaling
from .core.jit import interpreted, is_active
from .frozen import construct
from .normalization import drop_roundoff
from .tolerances import DEFAULT_TOLERANCES, Tolerances
from .validation import GraspInputError, as_matrix, as_positive_number, as_vector

__all__ = ["Grasp", "Gravity", "NormalizedGrasp", "as_grasp", "null_space", "numerical_rank", "register_dict_form"]

FloatArray = NDArray[np.float64]

_ROUNDOFF = DEFAULT_TOLERANCES.roundoff  # clean_roundoff's rule, also in the fast path of Grasp.planar


def numerical_rank(matrix: FloatArray, rtol: float = DEFAULT_TOLERANCES.rank) -> int:
    """Rank by SVD, singular values below ``rtol * sigma_max`` counting as zero
    (:func:`quasigrasp.core.linalg.numerical_rank`).

    >>> numerical_rank(np.array([[1.0, 2.0], [2.0, 4.0]]))
    1
    """
    return int(interpreted(core_linalg.numerical_rank)(np.asarray(matrix, dtype=np.float64), rtol))


def null_space(matrix: FloatArray, rtol: float = DEFAULT_TOLERANCES.rank) -> FloatArray:
    """Orthonormal basis (as columns) of the null space of ``matrix``
    (:func:`quasigrasp.core.linalg.null_space_basis`).

    >>> null_space(np.array([[1.0, 1.0]])).shape
    (2, 1)
    """
    return interpreted(core_linalg.null_space_basis)(np.asarray(matrix, dtype=np.float64), rtol)


def wrench_shift(d: FloatArray) -> FloatArray:
    """S with ``S w`` the wrench ``w`` (about a point r) taken about ``r + d``: the moment
    becomes ``m - d x f``; a twist about ``r + d`` maps back to one about r by ``S^T``
    (:func:`quasigrasp.core.scaling.wrench_shift_into`).

    >>> wrench_shift(np.array([1.0, 0.0])) @ np.array([0.0, 1.0, 0.0])
    array([ 0.,  1., -1.])
    """
    d = np.asarray(d, dtype=np.float64)
    s = np.empty((3, 3) if d.shape[0] == 2 else (6, 6))
    interpreted(core_scaling.wrench_shift_into)(d, s)
    return s


def clean_roundoff(values: FloatArray, magnitudes: FloatArray, rtol: float = _ROUNDOFF) -> FloatArray:
    """``values`` with entries below ``rtol`` times their ``magnitudes`` set to exactly 0.

    A hand velocity tangent to the surface has a normal component that is pure roundoff
    (~1e-17); left alone, normalisation by the largest |J_n theta_dot| would blow it up.

    >>> clean_roundoff(np.array([2.8e-17, 0.5]), np.array([0.7, 0.5])).tolist()
    [0.0, 0.5]
    """
    out = np.where(np.abs(values) <= rtol * np.abs(magnitudes), 0.0, values)
    return out + 0.0


def _cross2(p: FloatArray, n: FloatArray) -> FloatArray:
    return p[..., 0] * n[..., 1] - p[..., 1] * n[..., 0]


def unit_wrenches(points: FloatArray, normals: FloatArray, reference: FloatArray | None) -> FloatArray:
    """The wrench matrix W_n: column i is ``(n_i, (p_i - r) x n_i)``; normals must be unit
    (``reference`` None: the origin). Without -0.0 entries; Fortran-ordered (contiguous columns).

    >>> unit_wrenches(np.array([[0.0, 1.0]]), np.array([[1.0, 0.0]]), np.zeros(2))
    array([[ 1.],
           [ 0.],
           [-1.]])
    """
    rel = points if reference is None else points - reference  # p - 0.0 is p, bit for bit
    dim = points.shape[1]
    w = np.empty((3 if dim == 2 else 6, normals.shape[0]), order="F")  # as vstack of the transposes
    w[:dim] = normals.T
    if dim == 2:  # rel_0 n_1 - rel_1 n_0 (as _cross2)
        t = rel * normals[:, ::-1]
        np.subtract(t[:, 0], t[:, 1], out=w[2])
    else:  # the products and differences of np.cross, in one go: a_1 b_2 - a_2 b_1, ...
        a, b = rel[:, [1, 2, 0, 1]], normals[:, [1, 2, 0, 1]]
        np.subtract(a[:, :3] * b[:, 1:], a[:, 1:] * b[:, :3], out=w[dim:].T)
    w += 0.0  # -0.0 -> 0.0
    return w


@dataclass(frozen=True)
class Gravity:
    """Gravity on the object: mass, centre of mass and acceleration (and optional inertia).

    ``inertia`` is the rotational inertia about the centre of mass (a number for planar
    grasps, a 3x3 matrix for spatial ones); with it the object's kinetic energy is known and
    indeterminate velocities are resolved by least kinetic energy.

    >>> Gravity(2.0, [0, 0], [0, -9.81]).force
    array([  0.  , -19.62])
    """

    mass: float
    center_of_mass: FloatArray
    acceleration: FloatArray
    inertia: FloatArray | float | None = None

    def __post_init__(self) -> None:
        mass = as_positive_number(self.mass, "gravity.mass")
        com = as_vector(self.center_of_mass, "gravity.center_of_mass")
        if com.shape[0] not in (2, 3):
            raise GraspInputError("gravity.center_of_mass", f"expected 2 or 3 numbers, got {com.shape[0]}")
        acc = as_vector(self.acceleration, "gravity.acceleration", length=com.shape[0])
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "center_of_mass", com)
        object.__setattr__(self, "acceleration", acc)
        if self.inertia is not None:
            if com.shape[0] == 2:
                object.__setattr__(self, "inertia", as_positive_number(self.inertia, "gravity.inertia"))
            else:
                inertia = as_matrix(self.inertia, "gravity.inertia", 3, 3)
                if not np.allclose(inertia, inertia.T, rtol=DEFAULT_TOLERANCES.symmetry,
                                   atol=DEFAULT_TOLERANCES.roundoff * np.abs(inertia).max()):
                    raise GraspInputError("gravity.inertia", "must be symmetric")
                if np.linalg.eigvalsh(inertia).min() <= 0:
                    raise GraspInputError("gravity.inertia", "must be positive definite")
                object.__setattr__(self, "inertia", inertia)

    @property
    def dimension(self) -> int:
        return int(self.center_of_mass.shape[0])

    @property
    def force(self) -> FloatArray:
        return self.mass * self.acceleration

    def wrench(self, reference: FloatArray) -> FloatArray:
        """g_ext: the weight and its moment about ``reference``."""
        # Python floats: the same IEEE products and differences as numpy's (and np.cross's),
        # a few times faster for 3 or 6 numbers; + 0.0 turns -0.0 into 0.0
        f = self.force.tolist()
        rel = (self.center_of_mass - reference).tolist()
        if len(f) == 2:
            (fx, fy), (rx, ry) = f, rel
            return np.array([fx + 0.0, fy + 0.0, rx * fy - ry * fx + 0.0])
        (fx, fy, fz), (rx, ry, rz) = f, rel
        return np.array([fx + 0.0, fy + 0.0, fz + 0.0,
                         ry * fz - rz * fy + 0.0, rz * fx - rx * fz + 0.0, rx * fy - ry * fx + 0.0])

    def mass_matrix(self, reference: FloatArray) -> FloatArray | None:
        """M with kinetic energy ``0.5 q_dot^T M q_dot`` for twists about ``reference``."""
        if self.inertia is None:
            return None
        rel = self.center_of_mass - reference
        m = self.mass
        if self.dimension == 2:
            s = np.array([[-rel[1]], [rel[0]]])  # v_c = v + s * w
            inertia = np.array([[float(self.inertia)]])  # type: ignore[arg-type]
            d = 2
        else:
            x, y, z = rel
            s = -np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])  # v_c = v + s w
            inertia = np.asarray(self.inertia)
            d = 3
        top = np.hstack([m * np.eye(d), m * s])
        bottom = np.hstack([m * s.T, m * s.T @ s + inertia])
        return np.vstack([top, bottom])

    def mass_factor(self, reference: FloatArray) -> FloatArray | None:
        """The upper-triangular R with ``R^T R`` = :meth:`mass_matrix` (its Cholesky factor), built
        from ``v_c = v + s w`` as ``[[sqrt(m) 1, sqrt(m) s], [0, L^T]]`` (``L L^T`` the inertia):
        no cancellation, where factoring M itself fails once ``m |s|^2`` swamps the inertia
        (a mass of 1e30 with an inertia of 0.5).

        >>> g = Gravity(2.0, [0.0, 1.0], [0.0, -9.81], inertia=0.5)
        >>> r = g.mass_factor(np.zeros(2))
        >>> bool(np.allclose(r.T @ r, g.mass_matrix(np.zeros(2)))), bool(np.allclose(r, np.triu(r)))
        (True, True)
        """
        if self.inertia is None:
            return None
        out = np.empty((3, 3) if self.dimension == 2 else (6, 6))
        run = core_motion.mass_factor_into if is_active() else interpreted(core_motion.mass_factor_into)
        run(float(np.sqrt(self.mass)), np.array(self.center_of_mass - reference, dtype=np.float64),
            self.inertia_factor_t(), out)
        return out

    def inertia_factor_t(self) -> FloatArray:
        """``L^T`` with ``L L^T`` the inertia about the centre of mass (its Cholesky factor; the
        square root for a planar object), C-ordered: what :meth:`mass_factor` and the compiled
        motion core take. Needs the inertia."""
        if self.dimension == 2:
            return np.array([[np.sqrt(float(self.inertia))]])  # type: ignore[arg-type]
        return np.ascontiguousarray(np.linalg.cholesky(np.asarray(self.inertia)).T)  # checked positive definite


@dataclass(frozen=True)
class NormalizedGrasp:
    """The dimensionless problem the analyses solve (see :mod:`quasigrasp.tolerances`).

    ``wrench_matrix = D S W_n``, ``external_wrench = D S g_ext / F``,
    ``hand_normal_velocity = J_n theta_dot / V``. ``S`` moves the moments to the ``center`` (the
    contacts' centroid, for grasps given by points; identity in matrix form), so that a grasp far
    from its reference point keeps its geometry well above roundoff; ``D = diag(1, .., 1/L, ..)``
    (1 on the force rows, 1/L on the moment rows). A twist of the normalised problem maps back as
    ``q_dot = V * twist_map q_dot_n`` with ``twist_map = S^T D``, and intensities as
    ``c_n = F * c_n_normalised``.
    """

    wrench_matrix: FloatArray
    external_wrench: FloatArray
    hand_normal_velocity: FloatArray
    length_scale: float
    force_scale: float
    velocity_scale: float
    row_scale: FloatArray  # the diagonal of D
    twist_map: FloatArray  # S^T D
    center: FloatArray | None = None  # the point the normalised moments are taken about
    #: writable copies of the grasp's physical g_ext and J_n theta_dot, for the compiled core
    physical_arrays: tuple[FloatArray, FloatArray] | None = field(default=None, repr=False, compare=False)

    def twist_to_physical(self, twist: FloatArray) -> FloatArray:
        """q_dot of the normalised problem (a vector, or twists as columns) in physical units."""
        return self.velocity_scale * self.twist_direction_to_physical(twist)

    def twist_direction_to_physical(self, twist: FloatArray) -> FloatArray:
        """A twist direction (vector, or columns) mapped by ``S^T D``, without the velocity scale."""
        return drop_roundoff(self.twist_map @ twist)

    def intensity_to_physical(self, c: FloatArray) -> FloatArray:
        return self.force_scale * c


@dataclass(frozen=True)
class Grasp:
    """A frictionless grasp: W_n, g_ext and the hand's normal velocities (eq 2, 3).

    Build one with :meth:`planar`, :meth:`spatial`, :meth:`from_matrices` or
    :meth:`from_dict`; the constructor takes the matrices directly.
    """

    wrench_matrix: FloatArray
    external_wrench: FloatArray
    hand_normal_velocity: FloatArray
    points: FloatArray | None = None
    normals: FloatArray | None = None
    hand_velocity: FloatArray | None = None
    gravity: Gravity | None = None
    reference_point: FloatArray | None = None
    hand: Any = None
    normal_jacobian: FloatArray | None = None
    joint_velocity: FloatArray | None = None
    tolerances: Tolerances = field(default=DEFAULT_TOLERANCES, compare=False)
    #: Coulomb friction coefficients, one per contact (None: frictionless, the paper's model);
    #: read by :mod:`quasigrasp.friction` only, every frictionless analysis ignores them
    mu: FloatArray | None = None
    #: the object's shape (a :class:`quasigrasp.geometry.shape.GraspObject`, from a grasp file's
    #: ``object`` section), or None; drawn by :mod:`quasigrasp.plotting`, ignored by the analyses
    object: Any = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.tolerances, Tolerances):
            got = type(self.tolerances).__name__
            raise GraspInputError("tolerances", f"expected a quasigrasp.Tolerances, got {got}")
        w = as_matrix(self.wrench_matrix, "wrench_matrix")
        n_q, n_c = w.shape
        if n_q not in (3, 6):
            raise GraspInputError("wrench_matrix", f"expected 3 (planar) or 6 (spatial) rows, got {n_q}")
        if n_c == 0:
            raise GraspInputError("contacts", "at least one contact is required")
        force = w[: (2 if n_q == 3 else 3)]
        norms = np.sqrt(np.add.reduce(force * force, axis=0))  # np.linalg.norm(force, axis=0), bit for bit
        if np.count_nonzero(norms) != n_c:
            i = int(np.argmin(norms))
            raise GraspInputError(f"wrench_matrix column {i}", "has a zero force part (zero normal)")
        g = as_vector(self.external_wrench, "external_wrench", length=n_q)
        b = as_vector(self.hand_normal_velocity, "hand_normal_velocity", length=n_c)
        for name, value in (("wrench_matrix", w), ("external_wrench", g), ("hand_normal_velocity", b)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        if self.mu is not None:
            object.__setattr__(self, "mu", _friction_coefficients(self.mu, n_c, self.points is not None))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_matrices(
        cls,
        wrench_matrix: Any,
        external_wrench: Any,
        hand_normal_velocity: Any = None,
        **kwargs: Any,
    ) -> Grasp:
        """The paper's matrix form: W_n (n_q x n_c), g_ext and J_n theta_dot (default 0).

        >>> Grasp.from_matrices([[0, 0, 1], [1, 1, 0], [-1, 0, 1.75]], [0, -1, 0]).n_c
        3
        """
        w = as_matrix(wrench_matrix, "wrench_matrix")
        b = np.zeros(w.shape[1]) if hand_normal_velocity is None else hand_normal_velocity
        return cls(w, external_wrench, b, **kwargs)

    @classmethod
    def _from_contacts(
        cls,
        dim: int,
        points: Any,
        normals: Any,
        external_wrench: Any = None,
        gravity: Gravity | None = None,
        hand_velocity: Any = None,
        reference_point: Any = None,
        hand_normal_velocity: Any = None,
        **kwargs: Any,
    ) -> Grasp:
        # The fast path, for plain input (float arrays, or lists of plain Python numbers): one
        # vectorised check of all the contact matrices at once (validation.plain_float_rows), and no
        # second round of checks in __post_init__ of the arrays built here. It makes the very arrays
        # of the checking path below, and raises nothing of its own: on anything unusual (NotPlain)
        # it steps aside, having changed nothing, and the checking path decides and names the problem.

        try:
            fields = Grasp.__dataclass_fields__
            if (cls is not Grasp
                    or (external_wrench is None) == (gravity is None)
                    or (hand_velocity is not None and hand_normal_velocity is not None)
                    or tuple(fields) != ("wrench_matrix", "external_wrench", "hand_normal_velocity", "points",
                                         "normals", "hand_velocity", "gravity", "reference_point", "hand",
                                         "normal_jacobian", "joint_velocity", "tolerances", "mu", "object")):
                raise validation.NotPlain  # (a new field: the dataclass constructor knows it)
            tolerances = fields["tolerances"].default
            hand = normal_jacobian = joint_velocity = None
            if kwargs:
                if not kwargs.keys() <= {"hand", "normal_jacobian", "joint_velocity", "tolerances"}:
                    raise validation.NotPlain
                tolerances = kwargs.get("tolerances", tolerances)
                hand, normal_jacobian = kwargs.get("hand"), kwargs.get("normal_jacobian")
                joint_velocity = kwargs.get("joint_velocity")
            if not isinstance(tolerances, Tolerances):
                raise validation.NotPlain
            # points, normals, hand velocities and reference point of magnitude <= 1e149 keep the
            # moments (< 2e149 sqrt 2) and the normal velocities (< 1e149 sqrt 3) below MAX_MAGNITUDE:
            # W_n and J_n theta_dot need no check of their own
            a, floats = validation.plain_float_rows((points, normals) if hand_velocity is None
                                                    else (points, normals, hand_velocity), dim, 1e149)
            ref = None if reference_point is None else validation.plain_float_vector(reference_point, dim, 1e149)
            n = a.shape[1]
            hv = None if hand_velocity is None else a[2]
            b = None
            if dim == 2 and n <= (14 if floats else 10):
                # A few planar contacts: Python floats cost less than numpy calls (up to about 10
                # contacts from arrays, 14 from lists of floats, on a 2020s x86). The same IEEE
                # operations, one at a time: |n| = sqrt(x*x + y*y) as np.linalg.norm (two terms sum
                # alike in either order), n / |n|, (p - r) x n as unit_wrenches, n . v as einsum, and
                # clean_roundoff; + 0.0 turns -0.0 into 0.0 in W_n as unit_wrenches does.
                sqrt = math.sqrt
                rows = floats or a.tolist()
                rx, ry = (0.0, 0.0) if ref is None else ref.tolist()
                nf: list[float] = []  # the unit normals, row after row
                wt: list[float] = []  # W_n's columns, one after the other (W_n is Fortran-ordered)
                if hv is None:
                    for (px, py), (nx, ny) in zip(rows[0], rows[1], strict=True):
                        length = sqrt(nx * nx + ny * ny)
                        ux = nx / length  # (a zero length: ZeroDivisionError, the checking path)
                        uy = ny / length
                        nf += (ux, uy)
                        wt += (ux + 0.0, uy + 0.0, (px - rx) * uy - (py - ry) * ux + 0.0)
                else:
                    bs: list[float] = []
                    for (px, py), (nx, ny), (hx, hy) in zip(*rows, strict=True):
                        length = sqrt(nx * nx + ny * ny)
                        ux = nx / length
                        uy = ny / length
                        nf += (ux, uy)
                        wt += (ux + 0.0, uy + 0.0, (px - rx) * uy - (py - ry) * ux + 0.0)
                        bn = ux * hx + uy * hy
                        bs.append(0.0 if abs(bn) <= _ROUNDOFF * sqrt(hx * hx + hy * hy) else bn)
                    b = np.array(bs)
                nrm = np.array(nf).reshape(n, 2)
                w = np.array(wt).reshape(n, 3).T
            else:
                v = a[1:]
                sq = v * v
                # |normal| and |hand velocity| as np.linalg.norm(., axis=1) sums the squares, bit for bit
                if dim == 2:  # two terms sum alike in either order: x^2 + y^2 in both columns
                    norms = np.sqrt(sq + sq[..., ::-1])
                    lengths, speeds = norms[0], norms[1:, :, 0]
                else:
                    norms = np.sqrt(np.add.reduce(sq, 2))
                    lengths, speeds = norms[0][:, None], norms[1:]
                if np.count_nonzero(lengths) != lengths.size:  # a zero normal (or one whose square underflows)
                    raise validation.NotPlain
                nrm = a[1] / lengths
                w = unit_wrenches(a[0], nrm, ref)
                if hv is not None:
                    if dim == 2:  # einsum's sum of two products
                        prod = nrm * hv
                        b = prod[:, 0] + prod[:, 1]
                    else:  # einsum sums three as (p0 + p2) + p1 (SIMD): keep it
                        b = np.einsum("ij,ij->i", nrm, hv)
                    b[np.abs(b) <= _ROUNDOFF * speeds[0]] = 0.0  # clean_roundoff(b, |hv|), bit for bit
            if ref is None:
                ref = np.zeros(dim)
            if gravity is None:
                g = validation.plain_float_vector(external_wrench, w.shape[0])
            elif isinstance(gravity, Gravity) and gravity.dimension == dim:
                g = validation.plain_float_vector(gravity.wrench(ref), w.shape[0])
            else:
                raise validation.NotPlain
            if hand_normal_velocity is not None:
                b = validation.plain_float_vector(hand_normal_velocity, n)
            elif b is None:
                b = np.zeros(n)
        except (validation.NotPlain, ZeroDivisionError):
            pass
        else:
            w.setflags(write=False)
            g.setflags(write=False)
            b.setflags(write=False)
            grasp = object.__new__(Grasp)  # what Grasp(...) makes of these (__post_init__ has nothing to add)
            object.__setattr__(grasp, "__dict__", {
                "wrench_matrix": w, "external_wrench": g, "hand_normal_velocity": b, "points": a[0],
                "normals": nrm, "hand_velocity": hv, "gravity": gravity, "reference_point": ref,
                "hand": hand, "normal_jacobian": normal_jacobian, "joint_velocity": joint_velocity,
                "tolerances": tolerances, "mu": None, "object": None,
            })
            return grasp
        # the checking path
        pts = as_matrix(points, "contacts.point", cols=dim)
        nrm = as_matrix(normals, "contacts.normal", rows=pts.shape[0], cols=dim)
        if pts.shape[0] == 0:
            raise GraspInputError("contacts", "at least one contact is required")
        lengths = np.linalg.norm(nrm, axis=1)
        bad = np.flatnonzero((lengths == 0.0) | ~np.isfinite(lengths))
        if bad.size:
            raise GraspInputError(f"contacts[{bad[0]}].normal", "is zero")
        nrm = nrm / lengths[:, None]
        ref = np.zeros(dim) if reference_point is None else as_vector(reference_point, "reference_point", dim)
        w = unit_wrenches(pts, nrm, ref)
        if (external_wrench is None) == (gravity is None):
            raise GraspInputError("external_wrench", "give exactly one of external_wrench and gravity")
        if gravity is not None:
            if not isinstance(gravity, Gravity):
                raise GraspInputError("gravity", "expected a quasigrasp.Gravity")
            if gravity.dimension != dim:
                raise GraspInputError("gravity.center_of_mass", f"expected {dim} numbers, got {gravity.dimension}")
            g = gravity.wrench(ref)
        else:
            g = as_vector(external_wrench, "external_wrench", length=w.shape[0])
        hv = None
        if hand_velocity is not None:
            if hand_normal_velocity is not None:
                raise GraspInputError("hand_velocity", "give hand_velocity or hand_normal_velocity, not both")
            hv = as_matrix(hand_velocity, "contacts.hand_velocity", rows=pts.shape[0], cols=dim)
            b = clean_roundoff(np.einsum("ij,ij->i", nrm, hv), np.linalg.norm(hv, axis=1))
        elif hand_normal_velocity is not None:
            b = as_vector(hand_normal_velocity, "hand_normal_velocity", length=pts.shape[0])
        else:
            b = np.zeros(pts.shape[0])
        return cls(w, g, b, points=pts, normals=nrm, hand_velocity=hv, gravity=gravity,
                   reference_point=ref, **kwargs)

    @classmethod
    def planar(cls, points: Any, normals: Any, **kwargs: Any) -> Grasp:
        """A planar grasp (n_q = 3) from contact points and inward normals.

        Keywords: ``external_wrench`` (fx, fy, mz) or ``gravity``; ``hand_velocity`` (one
        2-vector per contact) or ``hand_normal_velocity``; ``reference_point``; ``mu``, the
        Coulomb friction coefficient (a number for every contact, or one per contact; default
        none: frictionless), used by :mod:`quasigrasp.friction`.

        >>> g = Grasp.planar([[0, 0]], [[0, 1]], gravity=Gravity(1.0, [0, 0.5], [0, -10]))
        >>> g.external_wrench
        array([  0., -10.,   0.])
        """
        return cls._from_contacts(2, points, normals, **kwargs)

    @classmethod
    def spatial(cls, points: Any, normals: Any, **kwargs: Any) -> Grasp:
        """A spatial grasp (n_q = 6) from contact points and inward normals (see :meth:`planar`).

        >>> Grasp.spatial([[0, 0, 0]], [[0, 0, 1]], external_wrench=[0, 0, -1, 0, 0, 0]).n_q
        6
        """
        return cls._from_contacts(3, points, normals, **kwargs)

    @classmethod
    def from_dict(cls, data: Any) -> Grasp:
        """The grasp-file form (the README's "Grasp files"), read by the parser that
        :mod:`quasigrasp.files.grasp_file` registers (:func:`register_dict_form`)."""
        return _dict_form()[0](data)

    def to_dict(self) -> dict[str, Any]:
        """The grasp-file form; ``Grasp.from_dict(g.to_dict())`` gives ``g`` back."""
        return _dict_form()[1](self)

    # ------------------------------------------------------------------ derived quantities
    @property
    def n_q(self) -> int:
        return int(self.wrench_matrix.shape[0])

    @property
    def n_c(self) -> int:
        return int(self.wrench_matrix.shape[1])

    @property
    def dimension(self) -> int:
        """2 for planar grasps, 3 for spatial ones."""
        return 2 if self.n_q == 3 else 3

    @property
    def rank(self) -> int:
        """Numerical rank of W_n (on the normalised matrix, see :mod:`quasigrasp.tolerances`)."""
        return numerical_rank(self.normalized().wrench_matrix, self.tolerances.rank)

    @property
    def null_space(self) -> FloatArray:
        """Orthonormal basis (columns) of the null space of W_n: the squeezing intensities."""
        return null_space(self.normalized().wrench_matrix, self.tolerances.rank)

    @property
    def left_null_space(self) -> FloatArray:
        """Basis of the twists q_dot with W_n^T q_dot = 0 (physical units, unit length)."""
        ng = self.normalized()
        basis = null_space(ng.wrench_matrix.T, self.tolerances.rank)
        phys = ng.twist_map @ basis
        if phys.size:
            phys = phys / np.linalg.norm(phys, axis=0)
        return phys

    @property
    def mass_matrix(self) -> FloatArray | None:
        """The object's mass matrix about the reference point, when gravity gives inertia."""
        if self.gravity is None:
            return None
        ref = self.reference_point if self.reference_point is not None else np.zeros(self.dimension)
        return self.gravity.mass_matrix(ref)

    def normalized(self) -> NormalizedGrasp:
        """The dimensionless problem of :mod:`quasigrasp.tolerances` (cached): moments about the
        contacts' centroid, by :func:`quasigrasp.core.scaling.normalize_contacts` (matrix form:
        :func:`quasigrasp.core.scaling.scale_problem`), compiled once the core is."""
        cached = self.__dict__.get("_normalized")
        if cached is not None:
            return cached
        n_q, n_c = self.wrench_matrix.shape
        # writable C-ordered copies (a few floats): the compiled core then sees the one array
        # type its cache was filled with, and compiles nothing in the user's face
        w = np.array(self.wrench_matrix, order="C")
        g, b = self.external_wrench.copy(), self.hand_normal_velocity.copy()
        wn, gn, bn, rows = np.empty((n_q, n_c)), np.empty(n_q), np.empty(n_c), np.empty(n_q)
        no_length = self.tolerances.no_length
        compiled = is_active()
        if self.points is None:
            run = core_scaling.scale_problem if compiled else interpreted(core_scaling.scale_problem)
            length, force, vel = run(w, g, b, 0.0, no_length, wn, gn, bn, rows)
            twist_map, center = np.diag(rows), None
        else:
            run = core_scaling.normalize_contacts if compiled else interpreted(core_scaling.normalize_contacts)
            dim = self.points.shape[1]
            ref = np.zeros(dim) if self.reference_point is None else np.array(self.reference_point, dtype=np.float64)
            com = np.zeros(0) if self.gravity is None else np.array(self.gravity.center_of_mass, dtype=np.float64)
            twist_map, center = np.empty((n_q, n_q)), np.empty(dim)
            length, force, vel = run(w, g, b, np.array(self.points, dtype=np.float64, order="C"), ref, com, no_length,
                                     wn, gn, bn, rows, twist_map, center)
        result = construct(NormalizedGrasp, wn, gn, bn, length, force, vel, rows, twist_map, center, (g, b))
        object.__setattr__(self, "_normalized", result)
        return result

    def centered_arrays(self) -> tuple[FloatArray, FloatArray, FloatArray, float | None, FloatArray]:
        """``(S W_n, S g_ext, J_n theta_dot, L, S)``: the grasp with moments about the centre of
        :meth:`normalized` and its length scale, for the batch kernels
        (``predict_motion_batch(W, g, b, length_scale=[L])`` gives twists about the centre; map
        them back with ``S^T``). L is None in matrix form (the kernels then derive it from W).
        """
        if self.points is None:
            return self.wrench_matrix, self.external_wrench, self.hand_normal_velocity, None, np.eye(self.n_q)
        ng = self.normalized()
        assert ng.center is not None
        ref = np.zeros(self.dimension) if self.reference_point is None else self.reference_point
        shift = wrench_shift(ng.center - ref)
        return shift @ self.wrench_matrix, shift @ self.external_wrench, self.hand_normal_velocity, \
            ng.length_scale, shift

    def with_changes(self, **changes: Any) -> Grasp:
        """A copy with some matrices replaced (e.g. another external wrench)."""
        data = {
            "wrench_matrix": self.wrench_matrix,
            "external_wrench": self.external_wrench,
            "hand_normal_velocity": self.hand_normal_velocity,
            "points": self.points,
            "normals": self.normals,
            "hand_velocity": self.hand_velocity,
            "gravity": self.gravity,
            "reference_point": self.reference_point,
            "hand": self.hand,
            "normal_jacobian": self.normal_jacobian,
            "joint_velocity": self.joint_velocity,
            "tolerances": self.tolerances,
            "mu": self.mu,
            "object": self.object,
        }
        data.update(changes)
        return Grasp(**data)

    def permuted(self, order: Any) -> Grasp:
        """The same grasp with its contacts listed in ``order``."""
        idx = np.asarray(order, dtype=int)
        if sorted(idx.tolist()) != list(range(self.n_c)):
            raise GraspInputError("order", f"must be a permutation of 0..{self.n_c - 1}")

        def pick(a: FloatArray | None) -> FloatArray | None:
            return None if a is None else a[idx]

        nj = None if self.normal_jacobian is None else self.normal_jacobian[idx]
        return self.with_changes(
            wrench_matrix=self.wrench_matrix[:, idx],
            hand_normal_velocity=self.hand_normal_velocity[idx],
            points=pick(self.points),
            normals=pick(self.normals),
            hand_velocity=pick(self.hand_velocity),
            normal_jacobian=nj,
            hand=None,
            mu=pick(self.mu),
        )


def _friction_coefficients(value: Any, n_c: int, has_points: bool) -> FloatArray:
    """``mu`` as n_c finite numbers >= 0 (a number is every contact's), read-only."""
    if np.ndim(value) == 0:
        mu = np.full(n_c, validation.as_number(value.item() if isinstance(value, np.ndarray) else value, "mu"))
    else:
        mu = as_vector(value, "mu", length=n_c)
    bad = np.flatnonzero(mu < 0)
    if bad.size:
        raise GraspInputError(f"mu[{bad[0]}]" if np.ndim(value) else "mu", f"must be >= 0, got {mu[bad[0]]:g}")
    if not has_points and np.any(mu > 0):
        raise GraspInputError("mu", "friction needs contact points and normals (Grasp.planar or Grasp.spatial)")
    mu = mu + 0.0
    mu.setflags(write=False)
    return mu


_DICT_FORM: list[tuple[Any, Any]] = []


def register_dict_form(from_dict: Any, to_dict: Any) -> None:
    """Set the parser and writer of the grasp-file form behind :meth:`Grasp.from_dict` and
    :meth:`Grasp.to_dict`; :mod:`quasigrasp.files.grasp_file` does it when imported (so the model
    does not import the file layer above it)."""
    _DICT_FORM[:] = [(from_dict, to_dict)]


def _dict_form() -> tuple[Any, Any]:
    # importing quasigrasp (which any import of quasigrasp.grasp does first) imports the file layer
    if not _DICT_FORM:  # pragma: no cover
        raise RuntimeError("the grasp-file form is not registered (quasigrasp.files.grasp_file)")
    return _DICT_FORM[0]


def as_grasp(value: Any, field: str = "grasp") -> Grasp:
    """``value`` as a :class:`Grasp`: a Grasp, or its file dictionary; else GraspInputError.

    >>> as_grasp("grasp.json")
    Traceback (most recent call last):
    ...
    quasigrasp.validation.GraspInputError: grasp: expected a quasigrasp.Grasp (or its dictionary), got str
    """
    if isinstance(value, Grasp):
        return value
    if isinstance(value, dict):
        return Grasp.from_dict(value)
    raise GraspInputError(field, f"expected a quasigrasp.Grasp (or its dictionary), got {type(value).__name__}")
