"""Scene files: validation names the field; JSON round trip."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

from quasigrasp.files.scene_file import load_scene, save_scene, scene_from_dict, scene_to_dict
from quasigrasp.geometry import ConvexPolygon
from quasigrasp.simulation.scene import polygon_inertia
from quasigrasp.validation import GraspInputError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "scenes"

BASE = {
    "object": {"vertices": [[-0.5, 0], [0.5, 0], [0.5, 1], [-0.5, 1]], "mass": 2.0, "pose": [0, 0, 0]},
    "gravity": [0, -9.81],
    "hand": {"palm": {"segment": [[-3, 0], [3, 0]], "thickness": 0.2},
             "fingers": [{"base_pose": [0.6, 6, -1.5], "link_lengths": [5.5], "fingertip_radius": 0.1}]},
    "trajectory": [{"time": 0, "joint_angles": [0]}, {"time": 1, "joint_angles": [-0.2]},
                   {"time": 2, "joint_angles": [-0.1]}],
    "steps": 10,
}


def _with(path: tuple, value: object) -> dict:
    d = copy.deepcopy(BASE)
    node = d
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d


@pytest.mark.parametrize(
    ("path", "value", "field"),
    [
        (("object", "vertices"), [[0, 0], [1, 0]], "object.vertices"),
        (("object", "vertices"), [[0, 0], [1, 0], [0.2, 0.2], [0, 1]], "object.vertices"),
        (("object", "mass"), -1.0, "object.mass"),
        (("object", "center_of_mass"), [5.0, 5.0], "object.center_of_mass"),
        (("object", "pose"), [0, 0], "object.pose"),
        (("object", "colour"), "red", "object.colour"),
        (("object",), KeyError, "object"),
        (("gravity",), [0, float("nan")], "gravity"),
        (("hand", "palm", "thickness"), 0.0, "hand.palm.thickness"),
        (("hand", "palm", "segment"), [[0, 0], [0, 0]], "hand.palm.end"),
        (("hand", "fingers", 0, "link_lengths"), [-1.0], "hand.fingers[0].link_lengths"),
        (("hand", "fingers", 0, "fingertip_radius"), "big", "hand.fingers[0].fingertip_radius"),
        (("trajectory", 2, "joint_angles"), [0, 1], "trajectory[2].joint_angles"),
        (("trajectory", 1, "time"), 0.0, "trajectory[1].time"),
        (("trajectory",), [{"time": 0, "joint_angles": [0]}], "trajectory"),
        (("steps",), 0, "steps"),
        (("contact_tolerance",), -1e-6, "contact_tolerance"),
    ],
)
def test_bad_scene_names_the_field(path: tuple, value: object, field: str) -> None:
    with pytest.raises(GraspInputError) as info:
        scene_from_dict(_with(path, value))
    assert info.value.field == field, str(info.value)


def test_steps_and_step_size_exclusive() -> None:
    d = _with(("step_size",), 0.1)
    with pytest.raises(GraspInputError) as info:
        scene_from_dict(d)
    assert info.value.field == "steps" and str(info.value) == "steps: give steps or step_size, not both"


def test_defaults() -> None:
    d = copy.deepcopy(BASE)
    del d["gravity"], d["steps"]
    s = scene_from_dict(d)
    assert s.gravity.tolist() == [0.0, -9.81]
    assert s.n_steps == 100 and s.step_size == pytest.approx(0.02)
    assert s.polygon.center_of_mass.tolist() == [0.0, 0.5]
    assert s.inertia == pytest.approx(2.0 * (1 + 1) / 12)


def test_trajectory_interpolation() -> None:
    s = scene_from_dict(BASE)
    assert s.joint_angles(0.5) == pytest.approx([-0.1])
    assert s.joint_velocity(0.5) == pytest.approx([-0.2])
    assert s.joint_velocity(1.0) == pytest.approx([0.1])  # right derivative at a waypoint
    assert s.next_waypoint_time(0.3) == 1.0


def test_json_round_trip(tmp_path: Path) -> None:
    s = scene_from_dict(BASE)
    d = scene_to_dict(s)
    assert scene_to_dict(scene_from_dict(json.loads(json.dumps(d)))) == d
    save_scene(s, tmp_path / "s.json")
    s2 = load_scene(tmp_path / "s.json")
    assert np.array_equal(s2.waypoint_angles, s.waypoint_angles)
    assert s2.step_size == s.step_size and s2.inertia == s.inertia
    np.testing.assert_array_equal(s2.hand.palm.world_shape().vertices, s.hand.palm.world_shape().vertices)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.json")), ids=lambda p: p.name)
def test_examples_load_and_round_trip(path: Path) -> None:
    s = load_scene(path)
    d = scene_to_dict(s)
    assert scene_to_dict(scene_from_dict(d)) == d


def test_bad_json_file(tmp_path: Path) -> None:
    p = tmp_path / "bad.json"
    p.write_text("{not json")
    with pytest.raises(GraspInputError) as info:
        load_scene(p)
    assert info.value.field == "file"
    assert info.value.problem.startswith(f"{p}: malformed JSON at line 1 column 2: "), str(info.value)
    with pytest.raises(GraspInputError) as info:
        load_scene(tmp_path / "missing.json")
    assert info.value.field == "file"
    assert str(info.value) == f"file: {tmp_path / 'missing.json'}: cannot read: no such file"


def test_polygon_inertia_matches_rectangle_and_parallel_axis() -> None:
    rect = ConvexPolygon([[0, 0], [2, 0], [2, 1], [0, 1]])
    assert polygon_inertia(rect, 3.0) == pytest.approx(3.0 * (4 + 1) / 12)
    assert polygon_inertia(rect, 3.0, about=[0, 0]) == pytest.approx(3.0 * (4 + 1) / 12 + 3.0 * 1.25)
    tri = ConvexPolygon([[0, 0], [1, 0], [0, 1]])
    # Monte Carlo check of a triangle's polar moment about its centroid
    rng = np.random.default_rng(1)
    pts = rng.uniform(0, 1, size=(200000, 2))
    pts = pts[pts.sum(axis=1) <= 1]
    c = tri.centroid
    assert polygon_inertia(tri, 1.0) == pytest.approx(float(np.mean(np.sum((pts - c) ** 2, axis=1))), rel=1e-2)
