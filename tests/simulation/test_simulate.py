"""The quasi-static simulator: pushing, crushing, falling, and never penetrating."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from quasigrasp import MotionStatus
from quasigrasp.files.scene_file import load_scene, scene_from_dict
from quasigrasp.simulation.simulate import integrate_twist, simulate

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "scenes"


def test_integrate_twist_is_exact_rotation_about_the_instantaneous_centre() -> None:
    # a point at (1, 0) rotating about the origin at unit rate for a quarter turn
    q = integrate_twist([1.0, 0.0, 0.0], [0.0, 1.0, 1.0], math.pi / 2)
    np.testing.assert_allclose(q, [0.0, 1.0, math.pi / 2], atol=1e-12)
    # pure translation
    np.testing.assert_allclose(integrate_twist([1.0, 2.0, 0.3], [0.5, -1.0, 0.0], 2.0), [2.0, 0.0, 0.3])
    # composition: the velocity field is fixed in the world (rotation about a fixed centre), so two
    # half steps, the second with the twist of the moved reference point, equal one step
    twist = np.array([0.3, -0.7, 1.3])
    q0 = np.array([0.2, 0.1, 0.4])
    q_half = integrate_twist(q0, twist, 0.25)
    moved = np.array([twist[0] - twist[2] * (q_half[1] - q0[1]), twist[1] + twist[2] * (q_half[0] - q0[0]), twist[2]])
    np.testing.assert_allclose(integrate_twist(q_half, moved, 0.25), integrate_twist(q0, twist, 0.5), atol=1e-12)
    # the instantaneous centre does not move
    centre = q0[:2] + np.array([-twist[1], twist[0]]) / twist[2]
    for t in (0.1, 0.7, 3.0):
        q = integrate_twist(q0, twist, t)
        assert np.linalg.norm(q[:2] - centre) == pytest.approx(np.linalg.norm(q0[:2] - centre))


def test_push_along_level_palm_follows_the_finger() -> None:
    scene = load_scene(EXAMPLES / "box_push_level_palm.json")
    r = simulate(scene)
    assert r.outcome == "completed", r.message
    finger = scene.hand.fingers[0]
    tip0 = finger.fingertip(scene.joint_angles(scene.start_time))
    tip1 = finger.fingertip(scene.joint_angles(scene.end_time))
    dx = tip1[0] - tip0[0]
    assert dx == pytest.approx(-5.5 * math.sin(0.2))
    assert r.final_pose[0] - scene.object_pose[0] == pytest.approx(dx, abs=1e-6)
    for step in r.steps:
        assert abs(step.object_pose[1]) < 1e-9 and abs(step.object_pose[2]) < 1e-9  # never lifts or rotates
        # box and fingertip stay in contact: the box's right side is at the tip minus its radius
        tip = finger.fingertip(step.joint_angles)
        assert step.object_pose[0] + 0.5 == pytest.approx(tip[0] - 0.1, abs=1e-6)
    # Fig. 4: every step is first-order indeterminate and neutral to second order
    assert r.indeterminate_steps == len(r.steps) and r.resolved_steps == 0
    assert {s.resolution for s in r.steps} == {"unresolved"}
    assert r.steps[0].contact_bodies == ("finger 0 fingertip", "palm", "palm")


def test_push_with_more_steps_lands_at_the_same_place() -> None:
    scene = load_scene(EXAMPLES / "box_push_level_palm.json")
    coarse, fine = simulate(scene, steps=5), simulate(scene, steps=40)
    assert len(coarse.steps) == 6 and len(fine.steps) == 41
    np.testing.assert_allclose(coarse.final_pose, fine.final_pose, atol=1e-7)


def test_box_pushed_into_tilted_corner_is_infeasible() -> None:
    scene = load_scene(EXAMPLES / "box_into_tilted_corner.json")
    r = simulate(scene)
    assert r.outcome == "infeasible", r.message
    last = r.steps[-1]
    assert last.status is MotionStatus.INFEASIBLE
    assert "finger 1 fingertip" in last.contact_bodies  # the wall
    # it got there: the box's right side is at the wall (x = 2), before the end of the trajectory
    assert last.object_pose[0] + 0.5 == pytest.approx(2.0, abs=1e-5)
    assert last.time < scene.end_time
    # on the way it was pushed uphill, first-order stable (gravity has a component along the palm)
    assert all(s.status is MotionStatus.FIRST_ORDER_STABLE for s in r.steps[:-1])
    assert r.indeterminate_steps == 0


def test_box_on_tilted_palm_falls_at_the_first_step() -> None:
    r = simulate(load_scene(EXAMPLES / "box_on_tilted_palm.json"))
    assert r.outcome == "unstable"
    assert len(r.steps) == 1 and r.steps[0].status is MotionStatus.UNSTABLE
    assert r.steps[0].object_velocity is None


def test_lost_contact() -> None:
    d = json.loads((EXAMPLES / "box_push_level_palm.json").read_text())
    d["object"]["pose"] = [0.0, 0.5, 0.0]  # held above the palm, nothing touches it
    d["hand"]["fingers"][0]["base_pose"] = [3.0, 6.0, -math.pi / 2]
    r = simulate(scene_from_dict(d))
    assert r.outcome == "lost" and len(r.steps) == 1
    assert r.message == "no contact is left: the object falls free"
    assert r.steps[0].contact_bodies == () and r.steps[0].status is MotionStatus.UNSTABLE


def test_result_to_dict_is_json() -> None:
    r = simulate(load_scene(EXAMPLES / "box_push_level_palm.json"), steps=4)
    d = json.loads(json.dumps(r.to_dict()))
    assert d["outcome"] == "completed" and d["n_steps"] == 5
    assert d["indeterminate_steps"] == 5 and d["status_counts"] == {"indeterminate": 5}
    assert d["steps"][0]["resolution"] == "unresolved"
