"""The ``hand`` section of planar grasp files: fingers (serial revolute chains), a palm,
joint angles and joint velocities; J_n and ``J_n theta_dot`` follow from the hand model.

::

    "hand": {
      "fingers": [{"base_pose": [x, y, theta], "link_lengths": [l1, l2], "fingertip_radius": 0}],
      "palm": {"start": [x, y], "end": [x, y], "thickness": 0.01, "twist": [vx, vy, w]},
      "joint_angles": [...],            # theta, the fingers' joints concatenated
      "joint_velocities": [...]         # theta_dot
    }
    "contacts": [{"point": [...], "normal": [...], "finger": 0, "link": 1},   # on finger 0, link 1
                 {"point": [...], "normal": [...], "finger": "palm"}]         # on the palm

``link`` defaults to the finger's last link (the fingertip). Row i of J_n is
``n_i^T J(p_i)`` (the point Jacobian of the contact point on its link); a palm contact has
a zero row and contributes ``n_i . v_palm(p_i)`` to the right-hand side of (3).

>>> d = {"dimension": 2, "external_wrench": [0, -1, 0],
...      "hand": {"fingers": [{"base_pose": [-1, 0, 0], "link_lengths": [1]}],
...               "joint_angles": [0], "joint_velocities": [0.5]},
...      "contacts": [{"point": [0, 0], "normal": [0, 1], "finger": 0}]}
>>> from quasigrasp.io import grasp_from_dict
>>> g = grasp_from_dict(d)
>>> g.normal_jacobian.round(12).tolist(), g.hand_normal_velocity.round(12).tolist()
([[1.0]], [0.5])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .validation import GraspInputError, as_vector, check_keys

__all__ = ["GraspHand", "hand_from_dict"]

FloatArray = NDArray[np.float64]

_HAND_KEYS = {"fingers", "palm", "joint_angles", "joint_velocities"}
_FINGER_KEYS = {"base_pose", "link_lengths", "fingertip_radius"}
_PALM_KEYS = {"start", "end", "thickness", "twist"}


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
    """Build the hand model of a grasp file and each contact's (finger, link)."""
    from .hand import Finger, Palm, PlanarHand

    check_keys(data, "hand", _HAND_KEYS, {"fingers", "joint_angles", "joint_velocities"})
    fingers_data = data["fingers"]
    if not isinstance(fingers_data, list):
        raise GraspInputError("hand.fingers", "expected a list of fingers")
    fingers = []
    for i, f in enumerate(fingers_data):
        check_keys(f, f"hand.fingers[{i}]", _FINGER_KEYS, {"base_pose", "link_lengths"})
        try:
            fingers.append(Finger(f["base_pose"], f["link_lengths"], f.get("fingertip_radius", 0.0)))
        except GraspInputError as exc:
            raise GraspInputError(f"hand.fingers[{i}].{exc.field}", exc.problem) from None
    palm = None
    if data.get("palm") is not None:
        p = check_keys(data["palm"], "hand.palm", _PALM_KEYS, {"start", "end"})
        try:
            palm = Palm.from_segment(p["start"], p["end"], p.get("thickness", 0.01), p.get("twist", (0.0, 0.0, 0.0)))
        except GraspInputError as exc:
            raise GraspInputError(f"hand.{exc.field}", exc.problem) from None
    model = PlanarHand(palm, fingers)
    theta = as_vector(data["joint_angles"], "hand.joint_angles", length=model.n_theta)
    theta_dot = as_vector(data["joint_velocities"], "hand.joint_velocities", length=model.n_theta)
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
            expected = f"expected \"palm\" or 0..{len(fingers) - 1}, got {finger!r}"
            raise GraspInputError(f"contacts[{i}].finger", expected)
        link = c.get("link", fingers[finger].n_joints - 1)
        if isinstance(link, bool) or not isinstance(link, int) or not 0 <= link < fingers[finger].n_joints:
            raise GraspInputError(f"contacts[{i}].link", f"expected 0..{fingers[finger].n_joints - 1}, got {link!r}")
        links.append((finger, link))
    return GraspHand(model, theta, theta_dot, tuple(links), dict(data))
