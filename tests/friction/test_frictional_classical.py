"""The planar frictional classical approach (issue 10, item 5), checked against the friction bound."""

from __future__ import annotations

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.friction import friction_bound
from quasigrasp.friction.classical import classical_motion


def pushed_box(mu: float, w: float = 1.0, h: float = 0.8) -> qg.Grasp:
    return qg.Grasp.planar([[-w / 2, 0], [w / 2, 0], [-w / 2, h]], [[0, 1], [0, 1], [1, 0]],
                           gravity=qg.Gravity(1.0, [0, 0.5], [0, -9.81], inertia=1 / 6),
                           hand_velocity=[[0, 0], [0, 0], [0.1, 0]], mu=[mu, mu, 0])


@pytest.mark.parametrize(("w", "h"), [(1.0, 0.8), (1.0, 0.4)])
def test_below_the_bound_the_push_above_it_the_tip(w: float, h: float) -> None:
    mu_bar = friction_bound(pushed_box(0.3, w, h), contacts=[0, 1]).mu_bar
    assert mu_bar == pytest.approx(w / (2 * h))
    below = classical_motion(pushed_box(0.95 * mu_bar, w, h))
    assert below.status.value == "unique" and below.combinations_checked == 32
    push = below.solutions[0]
    assert push.contact_modes == ("slide-", "slide-", "maintained")  # t = (-1, 0) on the floor
    np.testing.assert_allclose(push.object_velocity, [0.1, 0, 0], atol=1e-12)
    assert push.normal_forces[2] == pytest.approx(0.95 * mu_bar * 9.81)  # the finger pushes mu m g
    above = classical_motion(pushed_box(1.05 * mu_bar, w, h))
    modes = [s.contact_modes for s in above.solutions]
    assert ("break", "stick", "maintained") in modes and push.contact_modes not in modes
    tip = above.solutions[modes.index(("break", "stick", "maintained"))]
    assert tip.object_velocity[2] < 0  # turns about the front corner, clockwise
    assert tip.normal_forces[0] == 0.0


def test_frictionless_limit_matches_the_frictionless_classical_approach() -> None:
    g = qg.Grasp.planar([[0, 0], [1, 0], [0, 0.5]], [[0, 1], [0, 1], [1, 0]], external_wrench=[-0.5, -1, -0.5],
                        mu=[0.0, 0.0, 0.0])
    r = classical_motion(g)
    f = qg.classical_motion(g, friction=False)
    assert r.status.value == "unique" and f.status.value == "first_order_stable"
    np.testing.assert_allclose(r.solutions[0].normal_forces, f.solutions[0].contact_forces, atol=1e-12)


def test_public_entry_point_routes_by_friction() -> None:
    r = qg.classical_motion(pushed_box(0.3))
    assert r.status.value == "unique" and type(r).__name__ == "FrictionalMotionResult"
    assert r.to_dict()["solutions"][0]["contact_modes"] == ["slide-", "slide-", "maintained"]


def test_limits_are_named() -> None:
    with pytest.raises(qg.GraspInputError, match=r"^grasp: the frictional classical approach is planar"):
        classical_motion(qg.Grasp.spatial([[0, 0, 0]], [[0, 0, 1]], external_wrench=np.zeros(6), mu=0.5))
    many = qg.Grasp.planar(np.arange(14).reshape(7, 2), [[0, 1]] * 7, external_wrench=[0, -1, 0], mu=0.5)
    with pytest.raises(qg.GraspInputError, match=r"^contacts: at most 6"):
        classical_motion(many)
