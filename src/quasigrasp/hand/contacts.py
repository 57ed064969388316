"""Contacts between a planar hand and a convex polygonal object, and the grasp they make.

:func:`find_contacts` looks for

* fingertips on the object: a sharp fingertip (radius 0) as a point, a round one as a disk
  (:func:`~quasigrasp.geometry.contact_with_point`, :func:`~quasigrasp.geometry.contact_with_disk`);
* object vertices on the interior of a link (a link is a segment of zero thickness; a
  vertex within ``tol`` of either end of the link, or inside the fingertip disk, is left to
  the fingertip test; contacts at intermediate joints are not detected);
* the palm: palm edges against object vertices and object edges against palm vertices
  (:func:`~quasigrasp.geometry.polygon_polygon_contacts`).

Tolerance: a gap of at most ``tol`` (a length, default
:data:`~quasigrasp.geometry.DEFAULT_CONTACT_TOLERANCE`) counts as contact. A penetration
deeper than ``tol`` is returned as a contact flagged ``penetrating`` (``gap < -tol``);
:func:`grasp_from_contacts` refuses such contacts, and ambiguous ones, with a
:class:`~quasigrasp.validation.GraspInputError`.

Every normal points INTO the object: the direction of the force the hand applies on it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.contact import DEFAULT_CONTACT_TOLERANCE, Contact
from ..geometry.polygon import (
    ConvexPolygon,
    as_pose,
    contact_with_disk,
    contact_with_point,
    polygon_polygon_contacts,
)
from ..grasp import Grasp, Gravity
from ..validation import GraspInputError, as_positive_number, as_vector
from .chain import PlanarHand

__all__ = ["HandContact", "find_contacts", "grasp_from_contacts"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class HandContact:
    """A contact on the object and the hand body making it.

    ``body`` is ``"fingertip"``, ``"link"`` or ``"palm"``; ``finger`` and ``link`` index the
    finger and its link (both ``None`` for the palm).
    """

    contact: Contact
    finger: int | None
    link: int | None
    body: str

    @property
    def point(self) -> FloatArray:
        return self.contact.point

    @property
    def normal(self) -> FloatArray | None:
        return self.contact.normal

    @property
    def penetrating(self) -> bool:
        return self.contact.penetrating

    @property
    def ambiguous(self) -> bool:
        return self.contact.ambiguous


def _link_vertex_contacts(
    world: ConvexPolygon, seg: FloatArray, keep_out: float, tol: float
) -> list[tuple[int, Contact]]:
    """Object vertices on the interior of the segment ``seg`` (a link)."""
    s, e = seg
    d = e - s
    length = float(np.linalg.norm(d))
    u = d / length
    m = np.array([-u[1], u[0]])  # left normal of the link
    rel = world.vertices - s
    t = rel @ u
    h = rel @ m
    found: list[tuple[int, Contact]] = []
    for k in range(world.n_vertices):
        if not (tol < t[k] < length - max(tol, keep_out)):
            continue
        others = np.delete(h, k)
        if np.all(others >= -tol):  # the object lies left of the link: vertex k touches or crosses
            normal, gap = m, float(h[k])
        elif np.all(others <= tol):
            normal, gap = -m, float(-h[k])
        elif abs(h[k]) > tol:
            continue
        else:  # the link cuts through the object
            normal, gap = (m, -float(others.max())) if others.max() <= -others.min() else (
                -m, float(others.min()))
            gap = min(gap, -2.0 * tol)
        if gap > tol:  # separated (a vertex that crossed the link by more than tol is kept: penetration)
            continue
        found.append((k, Contact(world.vertices[k].copy(), normal, "vertex", k, gap,
                                 other_kind="link", tolerance=tol)))
    if not found and _chord_depth(world, s, e - u * keep_out) > tol:
        # the link passes through the object: flag it at the vertex on the smaller side
        if h.max() <= -h.min():
            k, normal, gap = int(np.argmax(h)), -m, -float(h.max())
        else:
            k, normal, gap = int(np.argmin(h)), m, float(h.min())
        found.append((k, Contact(world.vertices[k].copy(), normal, "vertex", k, gap,
                                 other_kind="link", tolerance=tol)))
    return found


def _chord_depth(world: ConvexPolygon, s: FloatArray, e: FloatArray) -> float:
    """How deep the segment s-e reaches inside the polygon (0 when it stays outside).

    The depth ``min_i -C(e_i, x)`` is concave along the segment; it is maximised over the
    chord by a fine sampling plus the chord's ends, enough to flag a penetration.
    """
    nrm, v = world.normals, world.vertices
    ts = np.linspace(0.0, 1.0, 65)
    pts = s + ts[:, None] * (e - s)
    depth = -np.max(np.einsum("ij,kj->ki", nrm, pts) - np.einsum("ij,ij->i", nrm, v), axis=1)
    return float(max(depth.max(), 0.0))


def find_contacts(
    hand: PlanarHand,
    theta: Any,
    polygon: ConvexPolygon,
    pose: Any,
    tol: float = DEFAULT_CONTACT_TOLERANCE,
) -> tuple[HandContact, ...]:
    """Every contact between ``hand`` at joint angles ``theta`` and ``polygon`` at ``pose``.

    Ordered: fingertips (finger order), link contacts, palm contacts.

    >>> from quasigrasp.hand import Finger, Palm, PlanarHand
    >>> square = ConvexPolygon([[-0.5, 0], [0.5, 0], [0.5, 1], [-0.5, 1]])
    >>> finger = Finger((1.5, 1.5, 0), [np.sqrt(2)])     # tip at (0.5, 0.5) for theta = -3pi/4
    >>> hand = PlanarHand(Palm.from_segment([-2, 0], [2, 0]), [finger])
    >>> for c in find_contacts(hand, [-0.75 * np.pi], square, (0, 0, 0)):
    ...     print(c.body, c.point.round(9), c.normal.round(9))
    fingertip [0.5 0.5] [-1.  0.]
    palm [0.5 0. ] [0. 1.]
    palm [-0.5  0. ] [0. 1.]
    """
    if not isinstance(hand, PlanarHand):
        raise GraspInputError("hand", "expected a quasigrasp.hand.PlanarHand")
    if not isinstance(polygon, ConvexPolygon):
        raise GraspInputError("polygon", "expected a quasigrasp.geometry.ConvexPolygon")
    tol = as_positive_number(tol, "tol")
    q = as_pose(pose)
    th = hand.theta(theta)
    world = polygon.transformed(q)
    found: list[HandContact] = []
    for i, finger in enumerate(hand.fingers):
        tip = finger.fingertip(th[hand.joint_slice(i)])
        last = finger.n_joints - 1
        if finger.fingertip_radius > 0.0:
            c = contact_with_disk(world, (0, 0, 0), tip, finger.fingertip_radius, tol)
        else:
            c = contact_with_point(world, (0, 0, 0), tip, tol)
        if c is not None:
            found.append(HandContact(c, i, last, "fingertip"))
    for i, finger in enumerate(hand.fingers):
        segments = finger.link_segments(th[hand.joint_slice(i)])
        for k, seg in enumerate(segments):
            keep_out = finger.fingertip_radius if k == finger.n_joints - 1 else 0.0
            for _, c in _link_vertex_contacts(world, seg, keep_out, tol):
                found.append(HandContact(_with_other(c, k), i, k, "link"))
    if hand.palm is not None:
        palm = hand.palm
        for c in polygon_polygon_contacts(world, (0, 0, 0), palm.shape, palm.pose, tol):
            found.append(HandContact(c, None, None, "palm"))
    return tuple(found)


def _with_other(c: Contact, link: int) -> Contact:
    from dataclasses import replace

    return replace(c, other_feature=link)


def grasp_from_contacts(
    polygon: ConvexPolygon,
    pose: Any,
    contacts: Sequence[HandContact],
    hand: PlanarHand,
    theta: Any,
    theta_dot: Any = None,
    gravity: Gravity | None = None,
    *,
    mass: float | None = None,
    acceleration: Any = (0.0, -9.81),
    external_wrench: Any = None,
    **kwargs: Any,
) -> Grasp:
    """The :class:`~quasigrasp.Grasp` of the object held by these contacts (eq 2, 3).

    ``Grasp.planar(points, normals, gravity=..., hand_normal_velocity=J_n theta_dot (+ the
    palm's normal velocity), reference_point=pose[:2])``. The reference point is the object
    frame's origin at ``pose``, so the grasp's twist ``q_dot`` is the velocity of that point
    and the object's angular rate. The load is ``gravity`` (a :class:`~quasigrasp.Gravity`
    in world coordinates), or ``mass`` (with ``acceleration``) at the polygon's centre of
    mass, or ``external_wrench`` about the reference point. ``theta_dot`` defaults to 0.
    The grasp keeps ``hand``, ``normal_jacobian`` (J_n) and ``joint_velocity``.

    >>> from quasigrasp.hand import Finger, Palm, PlanarHand
    >>> square = ConvexPolygon([[-0.5, 0], [0.5, 0], [0.5, 1], [-0.5, 1]])
    >>> hand = PlanarHand(Palm.from_segment([-2, 0], [2, 0]), [Finger((1.5, 1.5, 0), [np.sqrt(2)])])
    >>> theta = [-0.75 * np.pi]
    >>> cs = find_contacts(hand, theta, square, (0, 0, 0))
    >>> g = grasp_from_contacts(square, (0, 0, 0), cs, hand, theta, [-0.1], mass=1.0)
    >>> g.n_c, g.hand_normal_velocity.round(12)
    (3, array([0.1, 0. , 0. ]))
    """
    q = as_pose(pose)
    contacts = list(contacts)
    if not contacts:
        raise GraspInputError("contacts", "at least one contact is required")
    for i, c in enumerate(contacts):
        if not isinstance(c, HandContact):
            raise GraspInputError(f"contacts[{i}]", "expected a HandContact (from find_contacts)")
        if c.ambiguous or c.normal is None:
            raise GraspInputError(
                f"contacts[{i}].normal",
                "is ambiguous (vertex-vertex/vertex-point): choose one with Contact.resolved",
            )
        if c.penetrating:
            raise GraspInputError(
                f"contacts[{i}]", f"penetrates the object by {-c.contact.gap:g} (> tol)"
            )
    th = hand.theta(theta)
    thd = np.zeros(hand.n_theta) if theta_dot is None else as_vector(
        theta_dot, "theta_dot", length=hand.n_theta
    )
    loads = sum(x is not None for x in (gravity, mass, external_wrench))
    if loads != 1:
        raise GraspInputError("gravity", "give exactly one of gravity, mass and external_wrench")
    if mass is not None:
        com = polygon.transformed(q).center_of_mass
        gravity = Gravity(mass, com, acceleration)
    jn = hand.normal_jacobian(contacts, th)
    b = hand.hand_normal_velocity(contacts, th, thd)
    points = np.array([c.point for c in contacts])
    normals = np.array([c.normal for c in contacts])
    load: dict[str, Any] = (
        {"gravity": gravity} if gravity is not None else {"external_wrench": external_wrench}
    )
    return Grasp.planar(points, normals, hand_normal_velocity=b, reference_point=q[:2],
                        hand=hand, normal_jacobian=jn, joint_velocity=thd, **load, **kwargs)
