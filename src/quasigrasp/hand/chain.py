"""A planar hand: fingers as serial chains of revolute joints, and a palm.

Kinematics. A :class:`Finger` with base pose ``(x_b, y_b, theta_b)`` and link lengths
``L_0 .. L_{n-1}`` has joint k at ``p_k`` and link k from ``p_k`` to ``p_{k+1}`` at the
absolute angle ``phi_k = theta_b + theta_0 + .. + theta_k``:

    p_0 = (x_b, y_b),   p_{k+1} = p_k + L_k (cos phi_k, sin phi_k),

the fingertip being ``p_n`` (the centre of the fingertip disk when ``fingertip_radius > 0``).
A point ``x`` attached to link k moves with ``x_dot = J(x) theta_dot``, the point Jacobian
having column ``j = z x (x - p_j) = (-(x - p_j)_y, (x - p_j)_x)`` for ``j <= k`` and zero
for ``j > k``.

Grasp Jacobian. With the contact normal ``n_i`` pointing into the object, row i of J_n is
``n_i^T J(p_i)`` (zeros outside the finger's joints), so ``J_n theta_dot`` is the normal
component of the hand's velocity at each contact: the right-hand side of eq (3),
``W_n^T q_dot >= J_n theta_dot``. Joint torques follow eq (4): ``J_n^T c_n = tau - G``.

>>> f = Finger((0, 0, 0), [1.0, 1.0])
>>> f.fingertip([0.0, math.pi / 2]).round(12)
array([1., 1.])
>>> f.point_jacobian([0.0, math.pi / 2], [1.0, 1.0], link=1).round(12)
array([[-1., -1.],
       [ 1.,  0.]])
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import ConvexPolygon, as_pose, rotation_2d
from ..validation import GraspInputError, as_matrix, as_positive_number, as_vector

__all__ = [
    "Finger",
    "Palm",
    "PlanarHand",
    "joint_torques",
    "normal_jacobian_from_point_jacobians",
]

FloatArray = NDArray[np.float64]


def _perp(r: FloatArray) -> FloatArray:
    """``z x r`` for rows r: the velocity of r per unit rotation rate."""
    return np.stack([-r[..., 1], r[..., 0]], axis=-1)


@dataclass(frozen=True, eq=False)
class Finger:
    """A planar serial chain of revolute joints with an optional round fingertip.

    ``base_pose`` ``(x, y, theta)`` places joint 0 and the zero direction of the first link;
    ``link_lengths`` are positive; ``fingertip_radius`` 0 means a sharp (point) fingertip.

    >>> Finger((0, 0, 0), [2.0]).joint_positions([math.pi / 2]).round(12)
    array([[0., 0.],
           [0., 2.]])
    """

    base_pose: FloatArray
    link_lengths: FloatArray
    fingertip_radius: float = 0.0

    def __post_init__(self) -> None:
        pose = as_pose(self.base_pose, "base_pose")
        lengths = as_vector(self.link_lengths, "link_lengths")
        if lengths.shape[0] == 0:
            raise GraspInputError("link_lengths", "a finger needs at least one link")
        if np.any(lengths <= 0.0):
            raise GraspInputError("link_lengths", "every link length must be positive")
        radius = self.fingertip_radius
        if isinstance(radius, bool) or not isinstance(radius, int | float | np.number):
            raise GraspInputError("fingertip_radius", "expected a number")
        radius = float(radius)
        if not math.isfinite(radius) or radius < 0.0:
            raise GraspInputError("fingertip_radius", f"must be finite and >= 0, got {radius:g}")
        for value in (pose, lengths):
            value.setflags(write=False)
        object.__setattr__(self, "base_pose", pose)
        object.__setattr__(self, "link_lengths", lengths)
        object.__setattr__(self, "fingertip_radius", radius)

    @property
    def n_joints(self) -> int:
        return int(self.link_lengths.shape[0])

    def _theta(self, theta: Any) -> FloatArray:
        return as_vector(theta, "theta", length=self.n_joints)

    def link_angles(self, theta: Any) -> FloatArray:
        """Absolute link angles ``phi_k = theta_b + sum_{j <= k} theta_j``."""
        return self.base_pose[2] + np.cumsum(self._theta(theta))

    def joint_positions(self, theta: Any) -> FloatArray:
        """Rows ``p_0 .. p_n``: the joints, then the fingertip (forward kinematics)."""
        phi = self.link_angles(theta)
        steps = self.link_lengths[:, None] * np.column_stack([np.cos(phi), np.sin(phi)])
        return np.vstack([self.base_pose[:2], self.base_pose[:2] + np.cumsum(steps, axis=0)])

    def fingertip(self, theta: Any) -> FloatArray:
        """The fingertip ``p_n`` (centre of the fingertip disk)."""
        return self.joint_positions(theta)[-1]

    def link_segments(self, theta: Any) -> FloatArray:
        """Array (n, 2, 2): link k runs from row [k, 0] to row [k, 1]."""
        p = self.joint_positions(theta)
        return np.stack([p[:-1], p[1:]], axis=1)

    def _link(self, link: Any) -> int:
        if isinstance(link, bool) or not isinstance(link, int | np.integer):
            raise GraspInputError("link_index", f"expected an integer, got {link!r}")
        if not 0 <= int(link) < self.n_joints:
            raise GraspInputError("link_index", f"must be 0..{self.n_joints - 1}, got {link}")
        return int(link)

    def link_point(self, theta: Any, link: int, local: Any) -> FloatArray:
        """World position of a point given in link ``link``'s frame (origin ``p_k``, x along it).

        >>> Finger((0, 0, 0), [1.0, 1.0]).link_point([0.0, 0.0], 1, [0.5, 0.1]).round(12)
        array([1.5, 0.1])
        """
        k = self._link(link)
        local_p = as_vector(local, "local", length=2)
        phi = self.link_angles(theta)[k]
        return self.joint_positions(theta)[k] + rotation_2d(float(phi)) @ local_p

    def point_jacobian(self, theta: Any, point: Any, link: int) -> FloatArray:
        """The 2 x n_joints Jacobian of the point ``point`` (world) attached to link ``link``.

        Column j is ``z x (point - p_j)`` for ``j <= link``, zero beyond it.
        """
        k = self._link(link)
        x = as_vector(point, "point", length=2)
        p = self.joint_positions(theta)
        jac = np.zeros((2, self.n_joints))
        jac[:, : k + 1] = _perp(x - p[: k + 1]).T
        return jac

    def gravity_torques(
        self, theta: Any, link_masses: Any, acceleration: Any = (0.0, -9.81)
    ) -> FloatArray:
        """G of eq (1), (4): ``G = -sum_k J_k(c_k)^T m_k a``, link k's mass at its midpoint c_k.

        The torques the joints must supply to hold the links still against gravity ``a``.

        >>> Finger((0, 0, 0), [2.0]).gravity_torques([0.0], [1.0], (0.0, -10.0))
        array([10.])
        """
        masses = as_vector(link_masses, "link_masses", length=self.n_joints)
        acc = as_vector(acceleration, "acceleration", length=2)
        seg = self.link_segments(theta)
        mid = seg.mean(axis=1)
        torques = np.zeros(self.n_joints)
        for k in range(self.n_joints):
            torques -= self.point_jacobian(theta, mid[k], k).T @ (masses[k] * acc)
        return torques


@dataclass(frozen=True, eq=False)
class Palm:
    """The palm: a convex polygon at ``pose`` moving with ``twist`` ``(vx, vy, w)``.

    The twist is that of the palm frame's origin (``pose[:2]``); a palm point ``x`` moves
    with ``(vx, vy) + w z x (x - pose[:2])``. It carries no joints, so its contacts have
    zero rows in J_n and contribute their normal velocity directly to the right-hand side
    of eq (3).

    >>> palm = Palm.from_segment([-1, 0], [1, 0], thickness=0.1)
    >>> palm.world_shape().vertices
    array([[-1. , -0.1],
           [ 1. , -0.1],
           [ 1. ,  0. ],
           [-1. ,  0. ]])
    """

    shape: ConvexPolygon
    pose: FloatArray = (0.0, 0.0, 0.0)  # type: ignore[assignment]
    twist: FloatArray = (0.0, 0.0, 0.0)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        if not isinstance(self.shape, ConvexPolygon):
            raise GraspInputError("palm.shape", "expected a quasigrasp.geometry.ConvexPolygon")
        pose = as_pose(self.pose, "palm.pose")
        twist = as_vector(self.twist, "palm.twist", length=3)
        for value in (pose, twist):
            value.setflags(write=False)
        object.__setattr__(self, "pose", pose)
        object.__setattr__(self, "twist", twist)

    @classmethod
    def from_segment(
        cls, start: Any, end: Any, thickness: float = 0.01, twist: Any = (0.0, 0.0, 0.0)
    ) -> Palm:
        """A flat palm whose working face is the segment ``start -> end`` (world).

        The palm is the rectangle of the given ``thickness`` on the right of the direction
        of travel, so the free side (where the object rests) is on the left. Its frame is the
        world frame (pose 0), so ``twist`` is about the world origin.
        """
        a = as_vector(start, "palm.start", length=2)
        b = as_vector(end, "palm.end", length=2)
        h = as_positive_number(thickness, "palm.thickness")
        d = b - a
        length = float(np.linalg.norm(d))
        if length == 0.0:
            raise GraspInputError("palm.end", "coincides with palm.start")
        right = np.array([d[1], -d[0]]) / length
        shape = ConvexPolygon([a + h * right, b + h * right, b, a])
        return cls(shape, (0.0, 0.0, 0.0), twist)

    def world_shape(self) -> ConvexPolygon:
        """The palm polygon in world coordinates."""
        return self.shape.transformed(self.pose)

    def point_velocity(self, point: Any) -> FloatArray:
        """Velocity of the palm's material point at ``point`` (world)."""
        x = as_vector(point, "point", length=2)
        return self.twist[:2] + self.twist[2] * _perp(x - self.pose[:2])


def normal_jacobian_from_point_jacobians(normals: Any, point_jacobians: Any) -> FloatArray:
    """J_n with row i ``n_i^T J_i`` from per-contact point Jacobians.

    ``normals``: n_c x d inward normals (normalised here); ``point_jacobians``: n_c x d x
    n_theta (d = 2 planar or 3 spatial): ``J_i theta_dot`` is the velocity of the hand's
    material point at contact i.

    >>> normal_jacobian_from_point_jacobians([[0, 2, 0]], [np.eye(3)])
    array([[0., 1., 0.]])
    """
    jac = np.asarray(point_jacobians, dtype=float)
    if jac.ndim != 3 or jac.shape[1] not in (2, 3):
        raise GraspInputError(
            "point_jacobians", f"expected shape (n_c, 2 or 3, n_theta), got {jac.shape}"
        )
    if not np.all(np.isfinite(jac)):
        raise GraspInputError("point_jacobians", "contains a non-finite number (nan or inf)")
    nrm = as_matrix(normals, "normals", rows=jac.shape[0], cols=jac.shape[1])
    lengths = np.linalg.norm(nrm, axis=1)
    if np.any(lengths == 0.0):
        raise GraspInputError(f"normals[{int(np.argmin(lengths))}]", "is zero")
    return np.einsum("id,idt->it", nrm / lengths[:, None], jac)


def joint_torques(
    normal_jacobian: Any, intensities: Any, gravity_torques: Any = None
) -> FloatArray:
    """Joint torques from eq (4), ``J_n^T c_n = tau - G``: ``tau = J_n^T c_n + G`` (G = 0 default).

    >>> joint_torques([[1.0, 0.5]], [2.0])
    array([2., 1.])
    """
    jn = as_matrix(normal_jacobian, "normal_jacobian")
    c = as_vector(intensities, "intensities", length=jn.shape[0])
    tau = jn.T @ c
    if gravity_torques is not None:
        tau = tau + as_vector(gravity_torques, "gravity_torques", length=jn.shape[1])
    return tau


@dataclass(frozen=True, eq=False)
class PlanarHand:
    """A palm (or ``None``) and fingers; the joint vector theta concatenates the fingers'.

    >>> hand = PlanarHand(None, [Finger((0, 0, 0), [1.0]), Finger((2, 0, math.pi), [1.0])])
    >>> hand.n_theta, hand.joint_slice(1)
    (2, slice(1, 2, None))
    >>> hand.contact_jacobian([1.0, 0.0], [0.0, 1.0], 1, 0, [0.0, 0.0])
    array([ 0., -1.])
    """

    palm: Palm | None
    fingers: tuple[Finger, ...]

    def __post_init__(self) -> None:
        if self.palm is not None and not isinstance(self.palm, Palm):
            raise GraspInputError("palm", "expected a quasigrasp.hand.Palm or None")
        fingers = tuple(self.fingers)
        for i, f in enumerate(fingers):
            if not isinstance(f, Finger):
                raise GraspInputError(f"fingers[{i}]", "expected a quasigrasp.hand.Finger")
        object.__setattr__(self, "fingers", fingers)

    @property
    def n_theta(self) -> int:
        return sum(f.n_joints for f in self.fingers)

    def joint_slice(self, finger_index: int) -> slice:
        """The entries of theta belonging to finger ``finger_index``."""
        i = self._finger(finger_index)
        start = sum(f.n_joints for f in self.fingers[:i])
        return slice(start, start + self.fingers[i].n_joints)

    def _finger(self, finger_index: Any) -> int:
        if isinstance(finger_index, bool) or not isinstance(finger_index, int | np.integer):
            raise GraspInputError("finger_index", f"expected an integer, got {finger_index!r}")
        if not 0 <= int(finger_index) < len(self.fingers):
            raise GraspInputError("finger_index", f"must be 0..{len(self.fingers) - 1}")
        return int(finger_index)

    def theta(self, theta: Any) -> FloatArray:
        """The validated global joint vector."""
        return as_vector(theta, "theta", length=self.n_theta)

    def finger_theta(self, theta: Any, finger_index: int) -> FloatArray:
        """Finger ``finger_index``'s part of the global joint vector."""
        return self.theta(theta)[self.joint_slice(finger_index)]

    def point_jacobian(
        self, point: Any, finger_index: int | None, link_index: int | None, theta: Any
    ) -> FloatArray:
        """2 x n_theta Jacobian of a point on link ``link_index`` of a finger (None: palm, zero)."""
        th = self.theta(theta)
        jac = np.zeros((2, self.n_theta))
        if finger_index is None:
            as_vector(point, "point", length=2)
            return jac
        sl = self.joint_slice(finger_index)
        jac[:, sl] = self.fingers[int(finger_index)].point_jacobian(th[sl], point, link_index)
        return jac

    def contact_jacobian(
        self,
        contact_point: Any,
        normal: Any,
        finger_index: int | None,
        link_index: int | None,
        theta: Any,
    ) -> FloatArray:
        """Row of J_n for one contact: ``n^T J(point)`` (length n_theta; zeros off the finger).

        ``normal`` points into the object (normalised here); ``finger_index=None`` is a palm
        contact, whose row is zero.
        """
        n = as_vector(normal, "normal", length=2)
        length = float(np.linalg.norm(n))
        if length == 0.0:
            raise GraspInputError("normal", "is zero")
        return (n / length) @ self.point_jacobian(contact_point, finger_index, link_index, theta)

    def normal_jacobian(self, contacts: Sequence[Any], theta: Any) -> FloatArray:
        """J_n (n_c x n_theta), one :meth:`contact_jacobian` row per contact.

        Each contact is a :class:`~quasigrasp.hand.contacts.HandContact` or a tuple
        ``(point, normal, finger_index, link_index)``.
        """
        rows = [self.contact_jacobian(*_unpack(c, i), theta) for i, c in enumerate(contacts)]
        return np.array(rows).reshape(len(rows), self.n_theta)

    def hand_normal_velocity(
        self, contacts: Sequence[Any], theta: Any, theta_dot: Any
    ) -> FloatArray:
        """Normal hand velocity at contacts: ``J_n theta_dot``, plus ``n . v_palm`` at the palm."""
        thd = as_vector(theta_dot, "theta_dot", length=self.n_theta)
        b = self.normal_jacobian(contacts, theta) @ thd
        for i, c in enumerate(contacts):
            point, normal, finger, _ = _unpack(c, i)
            if finger is None and self.palm is not None:
                n = np.asarray(normal, dtype=float)
                b[i] += float(np.dot(n / np.linalg.norm(n), self.palm.point_velocity(point)))
        return b


def _unpack(contact: Any, i: int) -> tuple[Any, Any, int | None, int | None]:
    if hasattr(contact, "finger") and hasattr(contact, "contact"):
        if contact.contact.normal is None:
            raise GraspInputError(f"contacts[{i}].normal", "is ambiguous: resolve it first")
        return contact.contact.point, contact.contact.normal, contact.finger, contact.link
    try:
        point, normal, finger, link = contact
    except (TypeError, ValueError):
        raise GraspInputError(
            f"contacts[{i}]", "expected a HandContact or (point, normal, finger_index, link_index)"
        ) from None
    return point, normal, finger, link
