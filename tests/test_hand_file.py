"""The grasp file's hand section: J_n from the finger model, round trip, bad input."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.files.grasp_file import grasp_from_dict
from quasigrasp.validation import GraspInputError

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "finger_pushes_box.json"


def base() -> dict:
    return json.loads(EXAMPLE.read_text())


def test_finger_pushes_box_velocity_matches_hand_kinematics() -> None:
    g = qg.load_grasp(EXAMPLE)
    # tip at (-1, 0.5), joint 0 at (-1.5, -0.5): tip velocity = w x r = -0.2 * (-1.0, 0.5) = (0.2, -0.1)
    # J_n: the palm rows are zero (the palm has no joints); the link-1 point (-1, 0.5) with normal (1, 0)
    # moves by z x ((-1, 0.5) - (-1.5, -0.5)) = (-1, 0.5) per unit of joint 0 and by z x (0.5, 0) = (0, 0.5)
    # per unit of joint 1: normal components -1 and 0
    np.testing.assert_allclose(g.normal_jacobian, [[0.0, 0.0], [0.0, 0.0], [-1.0, 0.0]], atol=1e-12)
    assert np.allclose(g.hand_normal_velocity, [0.0, 0.0, 0.2])
    m = qg.predict_motion(g)
    assert m.status.value == "indeterminate"  # Fig. 4: the box may outrun the finger
    assert m.object_velocity == pytest.approx([0.2, 0.0, 0.0], abs=1e-9)
    # the palm carries the weight 9.81 evenly (COM midway); nothing presses sideways, so the finger carries 0
    np.testing.assert_allclose(m.contact_forces, [4.905, 4.905, 0.0], atol=1e-9)


def test_jacobian_rows_match_finite_differences() -> None:
    d = base()
    d["hand"]["joint_angles"] = [1.3, -1.1]
    g = grasp_from_dict(d)
    finger = g.hand.model.fingers[0]
    th = np.array([1.3, -1.1])
    eps = 1e-7
    n = g.normals[2]
    # the contact point is attached to link 1: move it rigidly with the link
    p0 = g.points[2]
    j_fd = np.zeros(2)
    for k in range(2):
        dth = np.zeros(2)
        dth[k] = eps
        ang0 = finger.link_angles(th)[1]
        ang1 = finger.link_angles(th + dth)[1]
        joint0 = finger.joint_positions(th)[1]
        joint1 = finger.joint_positions(th + dth)[1]
        rel = p0 - joint0
        c, s = math.cos(ang1 - ang0), math.sin(ang1 - ang0)
        p1 = joint1 + np.array([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]])
        j_fd[k] = n @ (p1 - p0) / eps
    assert np.allclose(g.normal_jacobian[2], j_fd, atol=1e-5)


def test_round_trip_keeps_hand() -> None:
    g = qg.load_grasp(EXAMPLE)
    g2 = grasp_from_dict(json.loads(json.dumps(g.to_dict())))
    assert np.allclose(g.normal_jacobian, g2.normal_jacobian)
    assert np.allclose(g.hand_normal_velocity, g2.hand_normal_velocity)


def test_palm_twist_enters_right_hand_side() -> None:
    d = base()
    d["hand"]["palm"]["twist"] = [0.0, 0.3, 0.0]  # palm rises
    g = grasp_from_dict(d)
    assert np.allclose(g.hand_normal_velocity[:2], [0.3, 0.3])


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d["contacts"][2].pop("finger"), "contacts[2].finger"),
        (lambda d: d["contacts"][2].update(finger=3), "contacts[2].finger"),
        (lambda d: d["contacts"][2].update(link=2), "contacts[2].link"),
        (lambda d: d["contacts"][0].update(link=0), "contacts[0].link"),
        (lambda d: d["hand"].pop("palm"), "contacts[0].finger"),
        (lambda d: d["hand"].update(joint_angles=[0.0]), "hand.joint_angles"),
        (lambda d: d["hand"].update(joint_velocities=[0.0, float("nan")]), "hand.joint_velocities"),
        (lambda d: d["hand"]["fingers"][0].update(link_lengths=[1.0, -1.0]), "hand.fingers[0].link_lengths"),
        (lambda d: d["hand"]["fingers"][0].update(wings=2), "hand.fingers[0].wings"),
        (lambda d: d["hand"].update(speed=1), "hand.speed"),
        (lambda d: d.update(dimension=3), "contacts[0].point"),
        (lambda d: d["contacts"][0].update(hand_velocity=[0, 1]), "hand"),
    ],
)
def test_bad_hand_input_names_field(edit, field: str) -> None:  # type: ignore[no-untyped-def]
    d = copy.deepcopy(base())
    edit(d)
    with pytest.raises(GraspInputError) as info:
        grasp_from_dict(d)
    assert info.value.field == field, str(info.value)
    assert str(info.value).startswith(field + ": "), str(info.value)


def test_finger_without_hand_section() -> None:
    d = {"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1], "finger": 0}], "external_wrench": [0, -1, 0]}
    with pytest.raises(GraspInputError) as info:
        grasp_from_dict(d)
    assert info.value.field == "contacts[0].finger"
    assert str(info.value) == "contacts[0].finger: needs a top-level hand section"
