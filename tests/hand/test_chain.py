"""Finger kinematics, point Jacobians (against finite differences), J_n and eq (4)."""

import math

import numpy as np
import pytest

from quasigrasp.geometry import ConvexPolygon
from quasigrasp.hand import (
    Finger,
    Palm,
    PlanarHand,
    joint_torques,
    normal_jacobian_from_point_jacobians,
)
from quasigrasp.validation import GraspInputError


def test_forward_kinematics_by_hand():
    f = Finger((1.0, 2.0, math.pi / 2), [1.0, 0.5, 0.25])
    p = f.joint_positions([0.0, -math.pi / 2, -math.pi / 2])
    # up 1, then right 0.5, then down 0.25
    np.testing.assert_allclose(p, [[1, 2], [1, 3], [1.5, 3], [1.5, 2.75]], atol=1e-15)
    np.testing.assert_allclose(f.fingertip([0.0, -math.pi / 2, -math.pi / 2]), [1.5, 2.75])
    np.testing.assert_allclose(f.link_angles([0.1, 0.2, 0.3]), math.pi / 2 + np.array([0.1, 0.3, 0.6]))
    assert f.link_segments([0, 0, 0]).shape == (3, 2, 2)


@pytest.mark.parametrize("seed", range(5))
def test_point_jacobian_matches_finite_differences(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 5))
    f = Finger(rng.uniform(-1, 1, 3), rng.uniform(0.2, 2.0, n))
    theta = rng.uniform(-math.pi, math.pi, n)
    h = 1e-6
    for link in range(n):
        local = rng.uniform(-1, 1, 2)
        x = f.link_point(theta, link, local)
        jac = f.point_jacobian(theta, x, link)
        fd = np.column_stack([
            (f.link_point(theta + h * e, link, local) - f.link_point(theta - h * e, link, local)) / (2 * h)
            for e in np.eye(n)
        ])
        np.testing.assert_allclose(jac, fd, atol=1e-8)
        assert np.all(jac[:, link + 1:] == 0.0)
    tip_fd = np.column_stack([
        (f.fingertip(theta + h * e) - f.fingertip(theta - h * e)) / (2 * h) for e in np.eye(n)
    ])
    np.testing.assert_allclose(f.point_jacobian(theta, f.fingertip(theta), n - 1), tip_fd, atol=1e-8)


def test_hand_contact_jacobian_is_n_transpose_j_with_zeros_off_the_finger():
    rng = np.random.default_rng(3)
    fingers = [Finger((0, 0, 0), [1.0, 1.0]), Finger((3, 0, math.pi), [1.0, 0.7, 0.5])]
    hand = PlanarHand(None, fingers)
    assert hand.n_theta == 5 and hand.joint_slice(1) == slice(2, 5)
    theta = rng.uniform(-1, 1, 5)
    x = hand.fingers[1].fingertip(theta[2:])
    n = np.array([0.6, -0.8])
    row = hand.contact_jacobian(x, 2 * n, 1, 2, theta)  # normal normalised
    j = hand.point_jacobian(x, 1, 2, theta)
    assert j.shape == (2, 5)
    np.testing.assert_allclose(row, n @ j)
    np.testing.assert_array_equal(row[:2], 0.0)
    np.testing.assert_allclose(row[2:], n @ fingers[1].point_jacobian(theta[2:], x, 2))
    jn = hand.normal_jacobian([(x, n, 1, 2), ([0, 0], [0, 1], None, None)], theta)
    assert jn.shape == (2, 5)
    np.testing.assert_allclose(jn[0], row)
    np.testing.assert_array_equal(jn[1], 0.0)
    # the row gives the normal velocity of the hand point: finite differences again
    h = 1e-6
    thd = rng.uniform(-1, 1, 5)
    local = np.array([0.5, 0.0])  # the tip in link 2's frame
    moved = fingers[1].link_point(theta[2:] + h * thd[2:], 2, local)
    back = fingers[1].link_point(theta[2:] - h * thd[2:], 2, local)
    assert row @ thd == pytest.approx(n @ (moved - back) / (2 * h), abs=1e-8)


def test_normal_jacobian_from_point_jacobians_planar_and_spatial():
    rng = np.random.default_rng(0)
    for d in (2, 3):
        normals = rng.normal(size=(4, d))
        jacs = rng.normal(size=(4, d, 6))
        jn = normal_jacobian_from_point_jacobians(normals, jacs)
        unit = normals / np.linalg.norm(normals, axis=1)[:, None]
        for i in range(4):
            np.testing.assert_allclose(jn[i], unit[i] @ jacs[i])
    with pytest.raises(GraspInputError) as info:
        normal_jacobian_from_point_jacobians([[0, 0]], np.zeros((1, 2, 3)))
    assert info.value.field == "normals[0]"
    with pytest.raises(GraspInputError) as info:
        normal_jacobian_from_point_jacobians([[0, 1]], np.zeros((1, 4, 3)))
    assert info.value.field == "point_jacobians"


def test_joint_torques_eq4_and_gravity_torques():
    jn = np.array([[1.0, 2.0], [0.0, -1.0]])
    np.testing.assert_allclose(joint_torques(jn, [1.0, 3.0]), [1.0, -1.0])
    np.testing.assert_allclose(joint_torques(jn, [1.0, 3.0], [0.5, 0.5]), [1.5, -0.5])
    # G = dU/dtheta for U = -sum m_k a . c_k: check by finite differences
    f = Finger((0.2, -0.1, 0.3), [1.0, 0.6, 0.4])
    masses = np.array([1.0, 2.0, 0.5])
    acc = np.array([0.0, -9.81])

    def potential(theta):
        mids = f.link_segments(theta).mean(axis=1)
        return -float(np.sum(masses * (mids @ acc)))

    theta = np.array([0.4, -0.7, 1.1])
    h = 1e-6
    fd = [(potential(theta + h * e) - potential(theta - h * e)) / (2 * h) for e in np.eye(3)]
    np.testing.assert_allclose(f.gravity_torques(theta, masses, acc), fd, atol=1e-6)


def test_palm_velocity_and_bad_inputs():
    palm = Palm(ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]]), (1, 0, 0), twist=(0.1, 0, 2.0))
    np.testing.assert_allclose(palm.point_velocity([1, 1]), [0.1 - 2.0, 0.0])
    with pytest.raises(GraspInputError) as info:
        Finger((0, 0, 0), [1.0, -1.0])
    assert info.value.field == "link_lengths"
    with pytest.raises(GraspInputError) as info:
        Finger((0, 0), [1.0])
    assert info.value.field == "base_pose"
    with pytest.raises(GraspInputError) as info:
        Finger((0, 0, 0), [1.0], fingertip_radius=-0.1)
    assert info.value.field == "fingertip_radius"
    hand = PlanarHand(None, [Finger((0, 0, 0), [1.0])])
    with pytest.raises(GraspInputError) as info:
        hand.contact_jacobian([1, 0], [0, 1], 1, 0, [0.0])
    assert info.value.field == "finger_index"
    with pytest.raises(GraspInputError) as info:
        hand.contact_jacobian([1, 0], [0, 1], 0, 1, [0.0])
    assert info.value.field == "link_index"
    with pytest.raises(GraspInputError) as info:
        hand.contact_jacobian([1, 0], [0, 1], 0, 0, [0.0, 1.0])
    assert info.value.field == "theta"
