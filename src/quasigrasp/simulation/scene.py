"""Scene files: an object, gravity, a planar hand and a joint trajectory to simulate.

A scene is the input of :func:`quasigrasp.simulation.simulate`. Its JSON form (see
``docs/scenes.md``)::

    {
      "object": {"vertices": [[x, y], ...],        # convex polygon, body frame
                 "center_of_mass": [x, y],         # optional, default the area centroid
                 "mass": 1.0,
                 "inertia": 0.17,                  # optional, default uniform density about the COM
                 "pose": [x, y, theta]},           # initial pose in the world
      "gravity": [0, -9.81],                       # optional (acceleration)
      "hand": {"palm": {"segment": [[x0, y0], [x1, y1]], "thickness": 0.1, "twist": [0, 0, 0]}
                    | {"vertices": [[x, y], ...], "pose": [x, y, theta], "twist": [vx, vy, w]}
                    | null,
               "fingers": [{"base_pose": [x, y, theta], "link_lengths": [l0, l1],
                            "fingertip_radius": 0.1}, ...]},
      "trajectory": [{"time": 0.0, "joint_angles": [...]}, ...],   # linear in between
      "steps": 100,                                # or "step_size": 0.01 (not both)
      "contact_tolerance": 1e-6                    # optional
    }

Every bad entry raises :class:`~quasigrasp.validation.GraspInputError` naming the field,
e.g. ``object.vertices`` or ``trajectory[2].joint_angles``.

>>> s = scene_from_dict({
...     "object": {"vertices": [[-0.5, 0], [0.5, 0], [0.5, 1], [-0.5, 1]], "mass": 1.0},
...     "hand": {"palm": {"segment": [[-3, 0], [3, 0]]}, "fingers": []},
...     "trajectory": [{"time": 0, "joint_angles": []}, {"time": 1, "joint_angles": []}],
...     "steps": 10})
>>> s.step_size, round(s.inertia, 6), s.object_pose.tolist()
(0.1, 0.166667, [0.0, 0.0, 0.0])
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.polygon import ConvexPolygon, as_pose
from ..hand.chain import Finger, Palm, PlanarHand
from ..validation import GraspInputError, as_matrix, as_number, as_positive_number, as_vector, check_keys

__all__ = [
    "DEFAULT_SCENE_TOLERANCE",
    "Scene",
    "load_scene",
    "polygon_inertia",
    "save_scene",
    "scene_from_dict",
    "scene_to_dict",
]

FloatArray = NDArray[np.float64]

#: Default contact tolerance of scenes (a length): gaps up to this count as contact.
DEFAULT_SCENE_TOLERANCE = 1e-6


def polygon_inertia(polygon: ConvexPolygon, mass: float, about: Any = None) -> float:
    """Rotational inertia of a uniform-density polygon of ``mass`` about ``about`` (body frame).

    ``J_O = rho/12 sum_i (p_i x p_{i+1}) (x_i^2 + x_i x_{i+1} + x_{i+1}^2 + y_i^2 + y_i y_{i+1}
    + y_{i+1}^2)`` about the body origin, ``rho = m / A``, moved to the centroid and then to
    ``about`` (default: the polygon's centre of mass) by the parallel-axis theorem.

    >>> sq = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> round(polygon_inertia(sq, 6.0), 12)       # m (a^2 + b^2) / 12
    1.0
    """
    v = polygon.vertices
    w = np.roll(v, -1, axis=0)
    cr = v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0]
    terms = v[:, 0] ** 2 + v[:, 0] * w[:, 0] + w[:, 0] ** 2 + v[:, 1] ** 2 + v[:, 1] * w[:, 1] + w[:, 1] ** 2
    rho = mass / polygon.area
    j_origin = rho / 12.0 * float(np.sum(cr * terms))
    c = polygon.centroid
    j_centroid = j_origin - mass * float(c @ c)
    point = polygon.center_of_mass if about is None else as_vector(about, "about", length=2)
    assert point is not None
    return j_centroid + mass * float((point - c) @ (point - c))


@dataclass(frozen=True, eq=False)
class Scene:
    """A validated scene (see the module docstring for the file form).

    ``waypoint_times`` (strictly increasing) and ``waypoint_angles`` (one row per waypoint)
    define theta(t) by linear interpolation, so theta_dot is piecewise constant.
    ``palm_spec`` keeps how the palm was given (for :func:`scene_to_dict`).
    """

    polygon: ConvexPolygon
    mass: float
    inertia: float
    object_pose: FloatArray
    gravity: FloatArray
    hand: PlanarHand
    waypoint_times: FloatArray
    waypoint_angles: FloatArray
    step_size: float
    contact_tolerance: float = DEFAULT_SCENE_TOLERANCE
    name: str = ""
    palm_spec: dict[str, Any] | None = None
    inertia_given: bool = False

    @property
    def start_time(self) -> float:
        return float(self.waypoint_times[0])

    @property
    def end_time(self) -> float:
        return float(self.waypoint_times[-1])

    @property
    def n_steps(self) -> int:
        """Nominal number of steps: duration / step size (rounded up)."""
        return max(1, math.ceil((self.end_time - self.start_time) / self.step_size - 1e-9))

    def joint_angles(self, t: float) -> FloatArray:
        """theta(t), linear between waypoints, held constant outside them."""
        times, angles = self.waypoint_times, self.waypoint_angles
        if angles.shape[1] == 0:
            return np.zeros(0)
        return np.array([np.interp(t, times, angles[:, j]) for j in range(angles.shape[1])])

    def joint_velocity(self, t: float) -> FloatArray:
        """theta_dot on the trajectory segment that starts at or before ``t`` (right derivative)."""
        times, angles = self.waypoint_times, self.waypoint_angles
        k = int(np.searchsorted(times, t + 1e-12, side="right")) - 1
        k = min(max(k, 0), len(times) - 2)
        return (angles[k + 1] - angles[k]) / (times[k + 1] - times[k])

    def next_waypoint_time(self, t: float) -> float:
        """The first waypoint time strictly after ``t`` (or the end time)."""
        later = self.waypoint_times[self.waypoint_times > t + 1e-12]
        return float(later[0]) if later.size else self.end_time

    def palm_at(self, t: float) -> Palm | None:
        """The palm at time ``t``: its pose advanced by its constant twist (exactly)."""
        palm = self.hand.palm
        if palm is None or not np.any(palm.twist):
            return palm
        from ._kinematics import integrate_twist

        pose = integrate_twist(palm.pose, palm.twist, t - self.start_time)
        return Palm(palm.shape, pose, palm.twist)

    def hand_at(self, t: float) -> PlanarHand:
        """The hand at time ``t`` (the palm moves; fingers are placed by their joint angles)."""
        palm = self.palm_at(t)
        if palm is self.hand.palm:
            return self.hand
        return PlanarHand(palm, self.hand.fingers)

    def with_steps(self, steps: int) -> Scene:
        """The same scene with ``steps`` steps over the trajectory."""
        if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
            raise GraspInputError("steps", f"must be an integer >= 1, got {steps!r}")
        from dataclasses import replace

        return replace(self, step_size=(self.end_time - self.start_time) / steps)


# ------------------------------------------------------------------------------------ parsing
def _number(value: Any, field: str) -> float:
    return as_number(value, field)


def _object(d: Any) -> tuple[ConvexPolygon, float, float | None, FloatArray]:
    obj = check_keys(d, "object", {"vertices", "center_of_mass", "mass", "inertia", "pose"}, {"vertices"})
    vertices = as_matrix(obj["vertices"], "object.vertices", cols=2)
    com = None
    if obj.get("center_of_mass") is not None:
        com = as_vector(obj["center_of_mass"], "object.center_of_mass", length=2)
    try:
        polygon = ConvexPolygon(vertices, center_of_mass=com)
    except GraspInputError as exc:
        raise GraspInputError(f"object.{exc.field}", exc.problem) from None
    assert polygon.center_of_mass is not None
    if not polygon.contains(polygon.center_of_mass, tol=1e-12 * float(np.abs(vertices).max())):
        raise GraspInputError("object.center_of_mass", "must lie inside the polygon")
    mass = as_positive_number(obj.get("mass", 1.0), "object.mass")
    inertia = None if obj.get("inertia") is None else as_positive_number(obj["inertia"], "object.inertia")
    pose = as_pose(obj.get("pose", [0.0, 0.0, 0.0]), "object.pose")
    return polygon, mass, inertia, pose


def _palm(d: Any) -> tuple[Palm | None, dict[str, Any] | None]:
    if d is None:
        return None, None
    p = check_keys(d, "hand.palm", {"segment", "thickness", "vertices", "pose", "twist"})
    twist = as_vector(p.get("twist", [0.0, 0.0, 0.0]), "hand.palm.twist", length=3)
    if ("segment" in p) == ("vertices" in p):
        raise GraspInputError("hand.palm", "give exactly one of segment and vertices")
    if "segment" in p:
        if "pose" in p:
            raise GraspInputError("hand.palm.pose", "not allowed with segment (the segment is in world coordinates)")
        seg = as_matrix(p["segment"], "hand.palm.segment", rows=2, cols=2)
        thickness = as_positive_number(p.get("thickness", 0.1), "hand.palm.thickness")
        try:
            palm = Palm.from_segment(seg[0], seg[1], thickness=thickness, twist=twist)
        except GraspInputError as exc:
            raise GraspInputError(f"hand.palm.{exc.field.removeprefix('palm.')}", exc.problem) from None
        spec = {"segment": seg.tolist(), "thickness": thickness, "twist": twist.tolist()}
        return palm, spec
    if "thickness" in p:
        raise GraspInputError("hand.palm.thickness", "only with segment")
    vertices = as_matrix(p["vertices"], "hand.palm.vertices", cols=2)
    try:
        shape = ConvexPolygon(vertices)
    except GraspInputError as exc:
        raise GraspInputError(f"hand.palm.{exc.field}", exc.problem) from None
    pose = as_pose(p.get("pose", [0.0, 0.0, 0.0]), "hand.palm.pose")
    spec = {"vertices": shape.vertices.tolist(), "pose": pose.tolist(), "twist": twist.tolist()}
    return Palm(shape, pose, twist), spec


def _finger(d: Any, i: int) -> Finger:
    field = f"hand.fingers[{i}]"
    f = check_keys(d, field, {"base_pose", "link_lengths", "fingertip_radius"}, {"base_pose", "link_lengths"})
    base = as_pose(f["base_pose"], f"{field}.base_pose")
    lengths = as_vector(f["link_lengths"], f"{field}.link_lengths")
    radius = _number(f.get("fingertip_radius", 0.0), f"{field}.fingertip_radius")
    try:
        return Finger(base, lengths, radius)
    except GraspInputError as exc:
        raise GraspInputError(f"{field}.{exc.field}", exc.problem) from None


def _trajectory(d: Any, n_theta: int) -> tuple[FloatArray, FloatArray]:
    if not isinstance(d, list):
        raise GraspInputError("trajectory", "expected a list of waypoints {time, joint_angles}")
    if len(d) < 2:
        raise GraspInputError("trajectory", f"needs at least 2 waypoints, got {len(d)}")
    times, angles = [], []
    for k, w in enumerate(d):
        field = f"trajectory[{k}]"
        wp = check_keys(w, field, {"time", "joint_angles"}, {"time", "joint_angles"})
        t = _number(wp["time"], f"{field}.time")
        if times and t <= times[-1]:
            raise GraspInputError(f"{field}.time", f"times must increase strictly (previous {times[-1]:g})")
        if times and t - times[-1] < 1e-9 * max(1.0, abs(t)):
            raise GraspInputError(f"{field}.time", f"is only {t - times[-1]:.3g} after the previous waypoint "
                                  "(at least 1e-9 of the time scale is needed)")
        a = as_vector(wp["joint_angles"], f"{field}.joint_angles", length=n_theta)
        times.append(t)
        angles.append(a)
    return np.array(times), np.array(angles).reshape(len(d), n_theta)


def scene_from_dict(data: Any) -> Scene:
    """A :class:`Scene` from its JSON form (validated; errors name the field)."""
    top = check_keys(
        data, "scene" if not isinstance(data, dict) else "",
        {"name", "description", "object", "gravity", "hand", "trajectory", "steps", "step_size",
         "contact_tolerance"},
        {"object", "hand", "trajectory"},
    )
    name = top.get("name", "")
    if not isinstance(name, str):
        raise GraspInputError("name", "expected a string")
    if "description" in top and not isinstance(top["description"], str):
        raise GraspInputError("description", "expected a string")
    polygon, mass, inertia, pose = _object(top["object"])
    gravity = as_vector(top.get("gravity", [0.0, -9.81]), "gravity", length=2)
    hand_d = check_keys(top["hand"], "hand", {"palm", "fingers"})
    palm, palm_spec = _palm(hand_d.get("palm"))
    fingers_d = hand_d.get("fingers", [])
    if not isinstance(fingers_d, list):
        raise GraspInputError("hand.fingers", "expected a list of fingers")
    fingers = tuple(_finger(f, i) for i, f in enumerate(fingers_d))
    if palm is None and not fingers:
        raise GraspInputError("hand", "needs a palm or at least one finger")
    hand = PlanarHand(palm, fingers)
    times, angles = _trajectory(top["trajectory"], hand.n_theta)
    duration = float(times[-1] - times[0])
    if "steps" in top and "step_size" in top:
        raise GraspInputError("steps", "give steps or step_size, not both")
    if "step_size" in top:
        step = as_positive_number(top["step_size"], "step_size")
    else:
        steps = top.get("steps", 100)
        if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
            raise GraspInputError("steps", f"must be an integer >= 1, got {steps!r}")
        step = duration / steps
    tol = as_positive_number(top.get("contact_tolerance", DEFAULT_SCENE_TOLERANCE), "contact_tolerance")
    inertia_value = polygon_inertia(polygon, mass) if inertia is None else inertia
    return Scene(polygon, mass, inertia_value, pose, gravity, hand, times, angles, step, tol, name,
                 palm_spec, inertia is not None)


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    """The JSON form of a scene; ``scene_from_dict(scene_to_dict(s))`` is ``s`` again."""
    assert scene.polygon.center_of_mass is not None
    obj: dict[str, Any] = {
        "vertices": scene.polygon.vertices.tolist(),
        "center_of_mass": scene.polygon.center_of_mass.tolist(),
        "mass": scene.mass,
        "pose": scene.object_pose.tolist(),
    }
    if scene.inertia_given:
        obj["inertia"] = scene.inertia
    palm = scene.hand.palm
    palm_d: dict[str, Any] | None
    if palm is None:
        palm_d = None
    elif scene.palm_spec is not None:
        palm_d = dict(scene.palm_spec)
    else:
        palm_d = {"vertices": palm.shape.vertices.tolist(), "pose": palm.pose.tolist(), "twist": palm.twist.tolist()}
    out: dict[str, Any] = {
        "object": obj,
        "gravity": scene.gravity.tolist(),
        "hand": {
            "palm": palm_d,
            "fingers": [
                {"base_pose": f.base_pose.tolist(), "link_lengths": f.link_lengths.tolist(),
                 "fingertip_radius": f.fingertip_radius}
                for f in scene.hand.fingers
            ],
        },
        "trajectory": [
            {"time": float(t), "joint_angles": a.tolist()}
            for t, a in zip(scene.waypoint_times, scene.waypoint_angles, strict=True)
        ],
        "step_size": scene.step_size,
        "contact_tolerance": scene.contact_tolerance,
    }
    if scene.name:
        out["name"] = scene.name
    return out


def load_scene(path: str | Path) -> Scene:
    """Read a scene file (JSON). Errors (unreadable file, bad JSON, bad fields) name the field."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise GraspInputError(str(path), f"cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise GraspInputError(str(path), "is not valid UTF-8 text") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GraspInputError(str(path), f"invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}") from None
    except RecursionError:
        raise GraspInputError(str(path), "is nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise GraspInputError(str(path), str(exc)) from None
    return scene_from_dict(data)


def save_scene(scene: Scene, path: str | Path) -> None:
    """Write ``scene`` as JSON."""
    Path(path).write_text(json.dumps(scene_to_dict(scene), indent=2) + "\n", encoding="utf-8")
