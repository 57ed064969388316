"""Contacts between the planar hand and a polygon, and the grasp built from them."""

import math
from dataclasses import replace

import numpy as np
import pytest

from quasigrasp.geometry import ConvexPolygon
from quasigrasp.grasp import Gravity
from quasigrasp.hand import Finger, HandContact, Palm, PlanarHand, find_contacts, grasp_from_contacts
from quasigrasp.validation import GraspInputError

SQUARE = ConvexPolygon([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])
POSE = (0.0, 0.5, 0.0)  # world square [-0.5, 0.5] x [0, 1], resting on the palm y = 0
RADIUS = 0.1


def two_link_ik(base, lengths, target):
    """Elbow-down inverse kinematics of a two-link finger (base angle 0)."""
    d = np.asarray(target) - np.asarray(base)
    l1, l2 = lengths
    c2 = (d @ d - l1**2 - l2**2) / (2 * l1 * l2)
    t2 = math.acos(c2)
    t1 = math.atan2(d[1], d[0]) - math.atan2(l2 * math.sin(t2), l1 + l2 * math.cos(t2))
    return np.array([t1, t2])


def scene(palm_twist=(0.0, 0.0, 0.0), tip_target=(0.5 + RADIUS, 0.5)):
    finger = Finger((1.5, 1.5, 0.0), [1.0, 1.0], fingertip_radius=RADIUS)
    hand = PlanarHand(Palm.from_segment([-2, 0], [2, 0], twist=palm_twist), [finger])
    theta = two_link_ik((1.5, 1.5), (1.0, 1.0), tip_target)
    np.testing.assert_allclose(finger.fingertip(theta), tip_target, atol=1e-12)
    return hand, theta


def test_square_on_palm_touched_on_its_side_by_a_fingertip():
    hand, theta = scene()
    cs = find_contacts(hand, theta, SQUARE, POSE)
    assert [c.body for c in cs] == ["fingertip", "palm", "palm"]
    tip = cs[0]
    assert (tip.finger, tip.link, tip.contact.kind, tip.contact.feature) == (0, 1, "edge", 1)
    np.testing.assert_allclose(tip.point, [0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(tip.normal, [-1, 0], atol=1e-12)
    palm_points = sorted(c.point.tolist() for c in cs[1:])
    np.testing.assert_allclose(palm_points, [[-0.5, 0], [0.5, 0]], atol=1e-12)
    for c in cs[1:]:
        assert c.finger is None and c.link is None
        np.testing.assert_allclose(c.normal, [0, 1])
        assert not c.penetrating and not c.ambiguous


def test_no_contact_when_the_fingertip_is_back():
    hand, theta = scene(tip_target=(0.5 + RADIUS + 1e-3, 0.5))
    assert [c.body for c in find_contacts(hand, theta, SQUARE, POSE)] == ["palm", "palm"]
    # the same gap counts as contact with a larger tolerance
    cs = find_contacts(hand, theta, SQUARE, POSE, tol=2e-3)
    assert cs[0].body == "fingertip" and cs[0].contact.gap == pytest.approx(1e-3)


def test_penetration_is_flagged_and_refused_by_the_grasp_builder():
    hand, theta = scene(tip_target=(0.5 + RADIUS - 0.05, 0.5))
    cs = find_contacts(hand, theta, SQUARE, POSE)
    assert cs[0].penetrating and cs[0].contact.gap == pytest.approx(-0.05)
    with pytest.raises(GraspInputError) as info:
        grasp_from_contacts(SQUARE, POSE, cs, hand, theta, mass=1.0)
    assert info.value.field == "contacts[0]"


def test_grasp_from_contacts_wrenches_reference_point_and_hand_velocity():
    hand, theta = scene(palm_twist=(0.0, 0.2, 0.0))
    cs = find_contacts(hand, theta, SQUARE, POSE)
    thd = np.array([0.3, -0.4])
    g = grasp_from_contacts(SQUARE, POSE, cs, hand, theta, thd, mass=2.0)
    # reference point = object origin (0, 0.5): moments (p - r) x n
    np.testing.assert_allclose(g.reference_point, [0, 0.5])
    np.testing.assert_allclose(
        g.wrench_matrix, [[-1, 0, 0], [0, 1, 1], [0, 0.5, -0.5]], atol=1e-12
    )
    np.testing.assert_allclose(g.external_wrench, [0, -2 * 9.81, 0], atol=1e-12)
    # fingertip row: the normal velocity of the tip, by finite differences; palm rows: 0.2
    f = hand.fingers[0]
    h = 1e-6
    tip_velocity = (f.fingertip(theta + h * thd) - f.fingertip(theta - h * thd)) / (2 * h)
    assert g.hand_normal_velocity[0] == pytest.approx(-tip_velocity[0], abs=1e-8)
    np.testing.assert_allclose(g.hand_normal_velocity[1:], [0.2, 0.2])
    np.testing.assert_allclose(g.normal_jacobian[1:], 0.0)
    np.testing.assert_allclose(g.normal_jacobian[0], hand.contact_jacobian(cs[0].point, [-1, 0], 0, 1, theta))
    np.testing.assert_allclose(g.joint_velocity, thd)
    # the same load given as a Gravity
    g2 = grasp_from_contacts(SQUARE, POSE, cs, hand, theta, thd,
                             gravity=Gravity(2.0, [0.0, 0.5], [0.0, -9.81]))
    np.testing.assert_allclose(g2.external_wrench, g.external_wrench)
    with pytest.raises(GraspInputError) as info:
        grasp_from_contacts(SQUARE, POSE, cs, hand, theta, thd)
    assert info.value.field == "gravity"


def test_sharp_fingertip_on_a_vertex_is_ambiguous_until_resolved():
    finger = Finger((1.5, 1.0, math.pi), [1.0])  # tip at the square's corner (0.5, 1)
    hand = PlanarHand(None, [finger])
    (c,) = find_contacts(hand, [0.0], SQUARE, POSE)
    assert c.ambiguous and c.contact.kind == "vertex" and c.normal is None
    with pytest.raises(GraspInputError) as info:
        grasp_from_contacts(SQUARE, POSE, [c], hand, [0.0], external_wrench=[0, 0, 0])
    assert info.value.field == "contacts[0].normal"
    chosen = HandContact(c.contact.resolved([-1, -1]), c.finger, c.link, c.body)
    g = grasp_from_contacts(SQUARE, POSE, [chosen], hand, [0.0], external_wrench=[0, 0, 0])
    np.testing.assert_allclose(g.normals[0], [-1 / math.sqrt(2)] * 2)


def test_object_vertex_on_a_link():
    tri = ConvexPolygon([[-1, 0], [1, 0], [0, 1]])
    finger = Finger((-1.0, 1.0, 0.0), [2.0, 1.0])  # link 0 lies along y = 1 over the apex
    hand = PlanarHand(None, [finger])
    theta = [0.0, math.pi / 2]
    (c,) = find_contacts(hand, theta, tri, (0, 0, 0))
    assert (c.body, c.finger, c.link, c.contact.kind, c.contact.feature) == ("link", 0, 0, "vertex", 2)
    np.testing.assert_allclose(c.normal, [0, -1])
    row = hand.normal_jacobian([c], theta)
    # only joint 0 moves the point (0, 1) on link 0: z x ((0, 1) - (-1, 1)) = (0, 1)
    np.testing.assert_allclose(row, [[-1.0, 0.0]])
    # tilt the link into the triangle: flagged
    (cut,) = find_contacts(hand, [-0.05, math.pi / 2], tri, (0, 0, 0))
    assert cut.body == "link" and cut.penetrating and cut.contact.feature == 2
    assert cut.contact.gap == pytest.approx(-math.sin(0.05))  # apex distance to the link line


def test_moved_object_pose():
    hand, theta = scene()
    # the same scene with the square's frame rotated by 90 degrees (a square looks the same)
    cs = find_contacts(hand, theta, SQUARE, (0.0, 0.5, math.pi / 2))
    assert [c.body for c in cs] == ["fingertip", "palm", "palm"]
    g = grasp_from_contacts(SQUARE, (0.0, 0.5, math.pi / 2), cs, hand, theta, mass=1.0)
    np.testing.assert_allclose(g.wrench_matrix, [[-1, 0, 0], [0, 1, 1], [0, 0.5, -0.5]], atol=1e-12)
    # but other features touch: turned by +90 degrees, the square's own bottom edge (edge 0) faces +x (the
    # fingertip) and its left edge (edge 3, vertices 3 and 0) lies on the palm
    assert [(c.contact.kind, c.contact.feature) for c in cs] == [("edge", 0), ("edge", 3), ("edge", 3)]
    assert replace(cs[0].contact, gap=0.0).gap == 0.0
