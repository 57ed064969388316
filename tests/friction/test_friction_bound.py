"""The friction bound of a frictionless prediction (issue 10, item 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.friction import friction_bound


def pushed_box(w: float, h: float, mu: float = 0.3) -> qg.Grasp:
    """A box of width w on a floor (friction at the floor), pushed by a frictionless finger at height h."""
    return qg.Grasp.planar([[-w / 2, 0], [w / 2, 0], [-w / 2, h]], [[0, 1], [0, 1], [1, 0]],
                           gravity=qg.Gravity(1.0, [0, 0.5], [0, -9.81], inertia=1 / 6),
                           hand_velocity=[[0, 0], [0, 0], [0.1, 0]], mu=[mu, mu, 0])


@pytest.mark.parametrize(("w", "h"), [(1.0, 0.8), (1.0, 0.25), (2.0, 3.0), (0.5, 0.1), (1.0, 0.5)])
def test_pushed_box_tips_at_w_over_2h(w: float, h: float) -> None:
    b = friction_bound(pushed_box(w, h), contacts=[0, 1])
    assert b.status.value == "valid"
    assert b.mu_bar == pytest.approx(w / (2 * h), rel=1e-12)
    assert b.binding_contact == 0 and "contact 0's normal force falls to zero" in b.binding  # the back corner lifts
    assert b.contact_modes == ("sliding", "sliding", "frictionless")
    np.testing.assert_allclose(b.sliding_velocity, [[0.1, 0], [0.1, 0], [0, 0]], atol=1e-15)
    assert b.grasp_mu_within is (w / (2 * h) >= 0.3)


def test_below_the_bound_the_push_is_in_equilibrium_and_above_it_is_not() -> None:
    # an independent check of the definition at one mu: the forces by hand
    w, h = 1.0, 0.8
    for mu, ok in ((0.6, True), (0.65, False)):
        # F = mu (c0 + c1), c0 + c1 = m g; moments about the front corner: c0 w = m g w/2 - F h
        c0 = (9.81 * w / 2 - mu * 9.81 * h) / w
        assert (c0 >= 0) is ok
    assert friction_bound(pushed_box(w, h), contacts=[0, 1]).mu_bar == pytest.approx(0.625)


def test_finger_friction_too_and_jamming() -> None:
    b = friction_bound(pushed_box(1.0, 0.8))  # every contact: the finger sticks, it may press down
    assert b.contact_modes == ("sliding", "sliding", "sticking")
    assert b.mu_bar == pytest.approx(1.25, rel=1e-12)
    assert b.binding_contact is None and "jam" in b.binding


def test_nothing_slides_nothing_spoils() -> None:
    box = qg.Grasp.planar([[-1, 0], [1, 0], [-1, 1]], [[0, 1], [0, 1], [1, 0]],
                          external_wrench=[-0.5, -1, -0.5], mu=0.5)
    b = friction_bound(box)
    assert math.isinf(b.mu_bar) and b.binding_contact is None and b.to_dict()["mu_bar"] is None


def test_not_applicable_without_a_prediction() -> None:
    falling = qg.Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[1, 0, 0], mu=0.5)
    b = friction_bound(falling)
    assert b.status.value == "not_applicable" and b.mu_bar is None and "unstable" in b.message


def test_spatial_box_pushed_across_a_floor() -> None:
    # the spatial box: four floor corners with friction, a frictionless finger at height h
    w, h = 1.0, 0.4
    pts = [[-w / 2, -w / 2, 0], [w / 2, -w / 2, 0], [w / 2, w / 2, 0], [-w / 2, w / 2, 0], [-w / 2, 0, h]]
    nrm = [[0, 0, 1]] * 4 + [[1, 0, 0]]
    g = qg.Grasp.spatial(pts, nrm, gravity=qg.Gravity(1.0, [0, 0, 0.5], [0, 0, -9.81], np.eye(3) / 6),
                         hand_velocity=[[0, 0, 0]] * 4 + [[0.1, 0, 0]], mu=[0.3] * 4 + [0])
    b = friction_bound(g, contacts=[0, 1, 2, 3])
    assert b.contact_modes[:4] == ("sliding",) * 4
    assert b.mu_bar == pytest.approx(w / (2 * h), rel=1e-6)
    assert b.binding_contact in (0, 3)  # a back corner


def test_bad_contacts_are_named() -> None:
    with pytest.raises(qg.GraspInputError, match=r"^contacts: "):
        friction_bound(pushed_box(1, 1), contacts=[5])
    with pytest.raises(qg.GraspInputError, match=r"^contacts: "):
        friction_bound(pushed_box(1, 1), contacts=["a"])
