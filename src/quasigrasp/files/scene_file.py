"""Scene files (JSON): an object, gravity, a planar hand and a joint trajectory to simulate.

A scene (:class:`quasigrasp.simulation.scene.Scene`) is the input of
:func:`quasigrasp.simulation.simulate`. Its JSON form (see ``docs/scenes.md``; the hand
section is the one of grasp files, :mod:`.hand_section`)::

    {
      "object": {"vertices": [[x, y], ...],        # convex polygon, body frame
                 "center_of_mass": [x, y],         # optional, default the area centroid
                 "mass": 1.0,
                 "inertia": 0.17,                  # optional, default uniform density about the COM
                 "pose": [x, y, theta]},           # initial pose in the world
      "gravity": [0, -9.81],                       # optional (acceleration)
      "hand": {"palm": {"segment": [[x0, y0], [x1, y1]], "thickness": 0.1, "twist": [0, 0, 0]}
                    | {"start": [x0, y0], "end": [x1, y1], "thickness": 0.1, "twist": [0, 0, 0]}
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
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..atomic import write_atomic
from ..geometry.polygon import ConvexPolygon, as_pose
from ..simulation.scene import DEFAULT_SCENE_TOLERANCE, Scene, check_step_size, check_steps, polygon_inertia
from ..validation import GraspInputError, as_matrix, as_number, as_positive_number, as_vector, check_keys
from .hand_section import hand_model_from_dict, hand_model_to_dict
from .json_input import parse_json, read_text

__all__ = ["load_scene", "save_scene", "scene_from_dict", "scene_to_dict"]

FloatArray = NDArray[np.float64]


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


def _trajectory(d: Any, n_theta: int) -> tuple[FloatArray, FloatArray]:
    if not isinstance(d, list):
        raise GraspInputError("trajectory", "expected a list of waypoints {time, joint_angles}")
    if len(d) < 2:
        raise GraspInputError("trajectory", f"needs at least 2 waypoints, got {len(d)}")
    times, angles = [], []
    for k, w in enumerate(d):
        field = f"trajectory[{k}]"
        wp = check_keys(w, field, {"time", "joint_angles"}, {"time", "joint_angles"})
        t = as_number(wp["time"], f"{field}.time")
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
    hand, palm_spec, _ = hand_model_from_dict(top["hand"], "hand")
    if hand.palm is None and not hand.fingers:
        raise GraspInputError("hand", "needs a palm or at least one finger")
    times, angles = _trajectory(top["trajectory"], hand.n_theta)
    duration = float(times[-1] - times[0])
    if "steps" in top and "step_size" in top:
        raise GraspInputError("steps", "give steps or step_size, not both")
    if "step_size" in top:
        step = check_step_size(as_positive_number(top["step_size"], "step_size"), duration)
    else:
        step = duration / check_steps(top.get("steps", 100))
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
    out: dict[str, Any] = {
        "object": obj,
        "gravity": scene.gravity.tolist(),
        "hand": hand_model_to_dict(scene.hand, scene.palm_spec),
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
    # NaN or Infinity in a scene is refused by the field that holds it, which is named
    return scene_from_dict(parse_json(read_text(path), "file", str(path), allow_non_finite=True))


def save_scene(scene: Scene, path: str | Path, force: bool = False) -> None:
    """Write ``scene`` as JSON, in one piece (:func:`quasigrasp.atomic.write_atomic`: an
    existing file is replaced only with ``force``)."""
    write_atomic(path, json.dumps(scene_to_dict(scene), indent=2) + "\n", force)
