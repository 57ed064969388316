"""The hand and palm of planar grasp files and of scene files: one schema, one parser.

Both file kinds describe a planar hand the same way (the scene adds a joint trajectory, the
grasp file a configuration and the link of each contact)::

    "hand": {
      "fingers": [{"base_pose": [x, y, theta], "link_lengths": [l1, l2], "fingertip_radius": 0}],
      "palm": {"segment": [[x0, y0], [x1, y1]], "thickness": 0.1, "twist": [vx, vy, w]}
            | {"start": [x0, y0], "end": [x1, y1], "thickness": 0.1, "twist": [vx, vy, w]}
            | {"vertices": [[x, y], ...], "pose": [x, y, theta], "twist": [vx, vy, w]}
            | null,
      "joint_angles": [...],            # grasp files: theta, the fingers' joints concatenated
      "joint_velocities": [...]         # grasp files: theta_dot
    }

``fingers`` defaults to none and ``palm`` to no palm. A segment palm (``segment``, or its
two ends ``start`` and ``end``) is the rectangle of the given ``thickness`` (default 0.1) on
the right of the direction of travel, in world coordinates; a ``vertices`` palm is any convex
polygon placed at ``pose``. ``twist`` (default 0) is the palm frame origin's velocity.

In a grasp file every contact names what it lies on::

    "contacts": [{"point": [...], "normal": [...], "finger": 0, "link": 1},   # on finger 0, link 1
                 {"point": [...], "normal": [...], "finger": "palm"}]         # on the palm

``link`` defaults to the finger's last link (the fingertip). Row i of J_n is
``n_i^T J(p_i)`` (the point Jacobian of the contact point on its link); a palm contact has
a zero row and contributes ``n_i . v_palm(p_i)`` to the right-hand side of (3).

>>> d = {"dimension": 2, "external_wrench": [0, -1, 0],
...      "hand": {"fingers": [{"base_pose": [-1, 0, 0], "link_lengths": [1]}],
...               "joint_angles": [0], "joint_velocities": [0.5]},
...      "contacts": [{"point": [0, 0], "normal": [0, 1], "finger": 0}]}
>>> from quasigrasp.files.grasp_file import grasp_from_dict
>>> g = grasp_from_dict(d)
>>> g.normal_jacobian.round(12).tolist(), g.hand_normal_velocity.round(12).tolist()
([[1.0]], [0.5])
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import ConvexPolygon, as_pose
from ..hand.chain import Finger, Palm, PlanarHand
from ..validation import GraspInputError, as_matrix, as_number, as_positive_number, as_vector, check_keys, clip

__all__ = [
    "DEFAULT_PALM_THICKNESS",
    "GraspHand",
    "finger_from_dict",
    "hand_from_dict",
    "hand_model_from_dict",
    "hand_model_to_dict",
    "palm_from_dict",
]

FloatArray = NDArray[np.float64]

#: the keys of the hand model (both file kinds); grasp files add the configuration
HAND_MODEL_KEYS = frozenset({"fingers", "palm"})
GRASP_HAND_KEYS = frozenset({"joint_angles", "joint_velocities"})
FINGER_KEYS = frozenset({"base_pose", "link_lengths", "fingertip_radius"})
PALM_KEYS = frozenset({"segment", "start", "end", "thickness", "vertices", "pose", "twist"})

#: thickness of a segment palm when the file does not give one
DEFAULT_PALM_THICKNESS = 0.1


def palm_from_dict(data: Any, field: str = "hand.palm") -> tuple[Palm | None, dict[str, Any] | None]:
    """The palm of a hand section (None for ``null``) and its normalised file form.

    >>> palm, spec = palm_from_dict({"start": [-1, 0], "end": [1, 0]})
    >>> palm.world_shape().vertices.tolist(), spec["thickness"]
    ([[-1.0, -0.1], [1.0, -0.1], [1.0, 0.0], [-1.0, 0.0]], 0.1)
    """
    if data is None:
        return None, None
    p = check_keys(data, field, set(PALM_KEYS))
    twist = as_vector(p.get("twist", [0.0, 0.0, 0.0]), f"{field}.twist", length=3)
    by_ends = "start" in p or "end" in p
    if ("segment" in p) + by_ends + ("vertices" in p) != 1:
        raise GraspInputError(field, "give exactly one of segment (or start and end) and vertices")
    if by_ends or "segment" in p:
        if "pose" in p:
            raise GraspInputError(f"{field}.pose", "not allowed with a segment (the segment is in world coordinates)")
        if by_ends:
            for key in ("start", "end"):
                if key not in p:
                    raise GraspInputError(f"{field}.{key}", "is required (or give segment)")
            a = as_vector(p["start"], f"{field}.start", length=2)
            b = as_vector(p["end"], f"{field}.end", length=2)
        else:
            a, b = as_matrix(p["segment"], f"{field}.segment", rows=2, cols=2)
        thickness = as_positive_number(p.get("thickness", DEFAULT_PALM_THICKNESS), f"{field}.thickness")
        try:
            palm = Palm.from_segment(a, b, thickness=thickness, twist=twist)
        except GraspInputError as exc:
            raise GraspInputError(f"{field}.{exc.field.removeprefix('palm.')}", exc.problem) from None
        ends = {"start": a.tolist(), "end": b.tolist()} if by_ends else {"segment": [a.tolist(), b.tolist()]}
        return palm, {**ends, "thickness": thickness, "twist": twist.tolist()}
    if "thickness" in p:
        raise GraspInputError(f"{field}.thickness", "only with a segment")
    vertices = as_matrix(p["vertices"], f"{field}.vertices", cols=2)
    try:
        shape = ConvexPolygon(vertices)
    except GraspInputError as exc:
        raise GraspInputError(f"{field}.{exc.field}", exc.problem) from None
    pose = as_pose(p.get("pose", [0.0, 0.0, 0.0]), f"{field}.pose")
    return Palm(shape, pose, twist), {"vertices": shape.vertices.tolist(), "pose": pose.tolist(),
                                      "twist": twist.tolist()}


def finger_from_dict(data: Any, field: str) -> Finger:
    """One finger of a hand section (a serial revolute chain)."""
    f = check_keys(data, field, set(FINGER_KEYS), {"base_pose", "link_lengths"})
    base = as_pose(f["base_pose"], f"{field}.base_pose")
    lengths = as_vector(f["link_lengths"], f"{field}.link_lengths")
    radius = as_number(f.get("fingertip_radius", 0.0), f"{field}.fingertip_radius")
    try:
        return Finger(base, lengths, radius)
    except GraspInputError as exc:
        raise GraspInputError(f"{field}.{exc.field}", exc.problem) from None


def hand_model_from_dict(
    data: Any, field: str = "hand", extra_keys: frozenset[str] = frozenset(),
    required: frozenset[str] = frozenset(),
) -> tuple[PlanarHand, dict[str, Any] | None, Mapping[str, Any]]:
    """The hand model of a hand section: (the hand, the palm's file form, the checked section).

    ``extra_keys`` (``required``: those that must be present) are the keys a file kind adds
    to the model's ``fingers`` and ``palm``.
    """
    d = check_keys(data, field, set(HAND_MODEL_KEYS | extra_keys), set(required))
    palm, palm_spec = palm_from_dict(d.get("palm"), f"{field}.palm")
    fingers_data = d.get("fingers", [])
    if not isinstance(fingers_data, list):
        raise GraspInputError(f"{field}.fingers", "expected a list of fingers")
    fingers = tuple(finger_from_dict(f, f"{field}.fingers[{i}]") for i, f in enumerate(fingers_data))
    return PlanarHand(palm, fingers), palm_spec, d


def hand_model_to_dict(hand: PlanarHand, palm_spec: dict[str, Any] | None = None) -> dict[str, Any]:
    """The file form of a hand model (``palm_spec``: how the palm was given, if known)."""
    palm = hand.palm
    palm_d: dict[str, Any] | None
    if palm is None:
        palm_d = None
    elif palm_spec is not None:
        palm_d = dict(palm_spec)
    else:
        palm_d = {"vertices": palm.shape.vertices.tolist(), "pose": palm.pose.tolist(), "twist": palm.twist.tolist()}
    fingers = [{"base_pose": f.base_pose.tolist(), "link_lengths": f.link_lengths.tolist(),
                "fingertip_radius": f.fingertip_radius} for f in hand.fingers]
    return {"palm": palm_d, "fingers": fingers}


@dataclass(frozen=True)
class GraspHand:
    """The hand of a grasp file: the model, its configuration and each contact's link."""

    model: Any  # quasigrasp.hand.PlanarHand
    joint_angles: FloatArray
    joint_velocities: FloatArray
    contact_links: tuple[tuple[int | None, int | None], ...]
    source: dict[str, Any]

    def normal_jacobian(self, points: FloatArray, normals: FloatArray) -> FloatArray:
        contacts = [(p, n, f, k) for p, n, (f, k) in zip(points, normals, self.contact_links, strict=True)]
        return self.model.normal_jacobian(contacts, self.joint_angles)

    def hand_normal_velocity(self, points: FloatArray, normals: FloatArray) -> FloatArray:
        contacts = [(p, n, f, k) for p, n, (f, k) in zip(points, normals, self.contact_links, strict=True)]
        return self.model.hand_normal_velocity(contacts, self.joint_angles, self.joint_velocities)


def hand_from_dict(data: Any, contacts: list[Any]) -> GraspHand:
    """The hand section of a grasp file: the model, its configuration and each contact's (finger, link)."""
    model, _, d = hand_model_from_dict(data, "hand", GRASP_HAND_KEYS, GRASP_HAND_KEYS)
    palm, fingers = model.palm, model.fingers
    theta = as_vector(d["joint_angles"], "hand.joint_angles", length=model.n_theta)
    theta_dot = as_vector(d["joint_velocities"], "hand.joint_velocities", length=model.n_theta)
    links: list[tuple[int | None, int | None]] = []
    for i, c in enumerate(contacts):
        if "finger" not in c:
            raise GraspInputError(f"contacts[{i}].finger", "is required with a hand (an index or \"palm\")")
        finger = c["finger"]
        if finger == "palm":
            if palm is None:
                raise GraspInputError(f"contacts[{i}].finger", "is \"palm\" but the hand has no palm")
            if "link" in c:
                raise GraspInputError(f"contacts[{i}].link", "a palm contact has no link")
            links.append((None, None))
            continue
        if isinstance(finger, bool) or not isinstance(finger, int) or not 0 <= finger < len(fingers):
            expected = f"expected \"palm\" or 0..{len(fingers) - 1}, got {clip(repr(finger))}"
            raise GraspInputError(f"contacts[{i}].finger", expected)
        link = c.get("link", fingers[finger].n_joints - 1)
        if isinstance(link, bool) or not isinstance(link, int) or not 0 <= link < fingers[finger].n_joints:
            expected = f"expected 0..{fingers[finger].n_joints - 1}, got {clip(repr(link))}"
            raise GraspInputError(f"contacts[{i}].link", expected)
        links.append((finger, link))
    return GraspHand(model, theta, theta_dot, tuple(links), dict(data))
