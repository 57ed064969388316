"""Higher-order resolution of first-order indeterminate velocities (Fig. 4, Fig. 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from quasigrasp import Grasp, Gravity, MotionStatus, predict_motion
from quasigrasp.geometry import ConvexPolygon
from quasigrasp.hand import Finger, Palm, PlanarHand, find_contacts
from quasigrasp.motion.second_order import ContactState, resolve_indeterminate
from quasigrasp.reproduction.paper import figure_five, figure_four
from quasigrasp.validation import GraspInputError

S = 1.0 / math.sqrt(2.0)


def _v_grasp(com_height: float, offset: float = 0.0) -> Grasp:
    # normals meet at (0, 1); the faces' lines meet at (0, -1)
    return Grasp.planar([[-1, 0], [1, 0]], [[S, S], [-S, S]],
                        gravity=Gravity(1.0, [offset, com_height], [0, -9.81]))


def test_figure_five_is_higher_order_stable() -> None:
    r = resolve_indeterminate(figure_five(0.0))
    assert r.resolution == "higher_order_stable"
    assert r.directions.shape == (3, 1)
    # the free twist is the rotation about the normals' intersection (0, 1): v = w (1, 0) at the origin
    np.testing.assert_allclose(np.abs(r.directions[:, 0]), [S, 0.0, S], atol=1e-9)
    # Fig. 5 is the V of flat faces below with the COM 0.5 above the supports: U = m g (2 - 1.5/2) phi^2,
    # so the (dimensionless) curvature along the unit free twist is 2 * 1.25 / 2 = 1.25
    np.testing.assert_allclose(r.eigenvalues, [1.25], rtol=1e-4)
    # both signs raise the centre of gravity, by half the curvature (per weight x size x step^2)
    np.testing.assert_allclose(r.energy_changes, [[0.625, 0.625]], rtol=1e-4)


@pytest.mark.parametrize(("height", "expected"), [(0.5, "higher_order_stable"), (2.5, "higher_order_stable"),
                                                  (3.5, "higher_order_unstable"), (5.0, "higher_order_unstable")])
def test_v_with_flat_faces_threshold(height: float, expected: str) -> None:
    # Flat object faces on two fixed points: the faces' corner runs on the circle through the
    # supports, so U = m g ((2a - d/2) phi^2 + ...): stable iff the COM is less than 4a = 4 above
    # the corner at (0, -1), i.e. below y = 3 (the normals meet at y = 1).
    r = resolve_indeterminate(_v_grasp(height))
    assert r.resolution == expected
    # exact curvature: U = m g (2a - d/2) phi^2 with a = 1, d = height + 1; the free direction is
    # unit in the metric (vx, vy, L w), L = max(1, height), and v = w (1, 0) for the rotation about (0, 1)
    size = max(1.0, height)
    exact = 2.0 * (2.0 - (height + 1.0) / 2.0) * size / (1.0 + size**2)
    assert r.eigenvalues[0] == pytest.approx(exact, rel=1e-4)


def test_vertices_on_fixed_v_walls_is_unstable() -> None:
    # the other surface model: the object's vertices slide on fixed V walls (a ladder), the COM falls
    r = resolve_indeterminate(figure_five(0.0), model="hand_faces")
    assert r.resolution == "higher_order_unstable"
    # the points (-1, 0), (1, 0) slide on the walls x + y = -1, -x + y = -1: turned by phi, their
    # midpoint is (sin phi, cos phi - 1) and the COM (0.5 above it) at height 1.5 cos phi - 1, so
    # U = m g (1.5 cos phi - 1): curvature -1.5 m g in phi, -1.5 / 2 along the unit free twist
    np.testing.assert_allclose(r.eigenvalues, [-0.75], rtol=1e-4)
    np.testing.assert_allclose(r.energy_changes, [[-0.375, -0.375]], rtol=1e-4)
    # it falls rotating about the normals' intersection (0, 1)
    np.testing.assert_allclose(np.abs(r.falling_direction), [S, 0.0, S], atol=1e-9)


def test_box_on_level_palm_is_unresolved() -> None:
    r = resolve_indeterminate(figure_four())
    assert r.resolution == "unresolved"
    assert np.allclose(r.energy_changes, 0.0, atol=1e-6)


def _kite_state(com: list[float]) -> ContactState:
    kite = ConvexPolygon([[0, -1], [1, 0], [0, 3], [-1, 0]], center_of_mass=com)
    # two sharp fingertips at (+-0.5, -0.5), under the lower faces: a V of flat object faces
    fingers = [Finger((-0.5, -1.5, math.pi / 2), [1.0]), Finger((0.5, -1.5, math.pi / 2), [1.0])]
    hand = PlanarHand(None, fingers)
    theta = np.zeros(2)
    contacts = find_contacts(hand, theta, kite, (0, 0, 0), 1e-9)
    assert [c.body for c in contacts] == ["fingertip", "fingertip"]
    return ContactState(kite, np.zeros(3), hand, theta, contacts, 1.0, np.array([0.0, -9.81]), 1.0)


@pytest.mark.parametrize(("com_y", "expected"), [(-0.3, "higher_order_stable"), (0.0, "higher_order_stable"),
                                                 (0.9, "higher_order_stable"), (1.2, "higher_order_unstable"),
                                                 (2.0, "higher_order_unstable")])
def test_polygon_on_two_fingertips(com_y: float, expected: str) -> None:
    # supports half a = 0.5 apart from the middle, the faces' corner at (0, -1), the normals meet at
    # (0, 0): a COM on the vertical through them is stable iff it is less than 4a = 2 above the corner
    state = _kite_state([0.0, com_y])
    m = predict_motion(state.grasp())
    assert m.status is MotionStatus.INDETERMINATE
    assert resolve_indeterminate(state, m).resolution == expected


def test_box_on_palm_state_unresolved() -> None:
    box = ConvexPolygon([[-0.5, 0], [0.5, 0], [0.5, 1], [-0.5, 1]])
    hand = PlanarHand(Palm.from_segment([-3, 0], [3, 0]), [])
    contacts = find_contacts(hand, [], box, (0, 0, 0), 1e-9)
    state = ContactState(box, np.zeros(3), hand, np.zeros(0), contacts, 1.0, np.array([0.0, -9.81]), 1 / 6)
    assert resolve_indeterminate(state).resolution == "unresolved"


def test_box_balanced_on_a_corner_is_unstable() -> None:
    # a square standing on one vertex with the COM straight above it: a finite rotation lowers the COM
    sq = ConvexPolygon([[0, -1], [1, 0], [0, 1], [-1, 0]])
    hand = PlanarHand(Palm.from_segment([-3, -1], [3, -1]), [])
    contacts = find_contacts(hand, [], sq, (0, 0, 0), 1e-9)
    assert len(contacts) == 1
    state = ContactState(sq, np.zeros(3), hand, np.zeros(0), contacts, 1.0, np.array([0.0, -9.81]), 1 / 3)
    m = predict_motion(state.grasp())
    assert m.status is MotionStatus.INDETERMINATE and m.free_directions.shape[1] == 2
    r = resolve_indeterminate(state, m)
    assert r.resolution == "higher_order_unstable"
    # free: sliding (flat) and turning about the vertex, which lowers the COM: U = m g (cos phi - 1);
    # size 1, so the curvatures are 0 and -1
    np.testing.assert_allclose(np.sort(r.eigenvalues), [-1.0, 0.0], atol=1e-5)


def test_not_indeterminate_is_refused() -> None:
    with pytest.raises(GraspInputError) as info:
        resolve_indeterminate(figure_five(0.2))  # unstable, nothing to resolve
    assert info.value.field == "motion" and str(info.value) == "motion: status is unstable: nothing to resolve"
    with pytest.raises(GraspInputError) as info:
        resolve_indeterminate(figure_five(0.0), model="nope")
    assert info.value.field == "model"
    assert str(info.value) == "model: expected object_faces or hand_faces, got 'nope'"
