"""Simulator regressions found on the study's random draws."""

from __future__ import annotations

import numpy as np
import pytest

from quasigrasp import MotionStatus
from quasigrasp.reproduction.study import random_scene
from quasigrasp.simulation import simulate


def test_link_closing_on_a_sharp_vertex_does_not_stall() -> None:
    # the eighth draw of seed 0: a finger link closes on a sharp object vertex while the fingertip
    # and two palm contacts are kept; two penetration measures used to disagree there, so every
    # step was refused ("the maintained contacts could not be kept closed")
    rng = np.random.default_rng(0)
    scenes = [random_scene(rng, 20, max_tilt=0.25) for _ in range(8)]
    scene = scenes[7]
    result = simulate(scene)
    # the whole trajectory is run: the link takes the load from the fingertip and every step,
    # before and after, is analysed (first-order stable: the polygon is pressed on the palm)
    assert result.outcome == "completed", result.message
    assert result.message == f"end of the trajectory at t = {scene.end_time:g}"
    assert result.steps[-1].time == pytest.approx(scene.end_time)
    assert {s.status for s in result.steps} == {MotionStatus.FIRST_ORDER_STABLE}
    with_link = [s for s in result.steps if "finger 1 link 1" in s.contact_bodies]
    assert len(with_link) >= 3, [s.contact_bodies for s in result.steps]  # the link closed and was kept
    assert with_link[-1] is result.steps[-1]


def test_wedged_object_is_reported_as_ejected() -> None:
    # the fourth draw of seed 0 (30 steps): two fingertips close on a wedge-shaped polygon; the
    # quasi-static forces and speed grow without bound and the object is squeezed out
    rng = np.random.default_rng(0)
    scenes = [random_scene(rng, 30, max_tilt=0.25) for _ in range(4)]
    result = simulate(scenes[3])
    assert result.outcome == "ejected", result.message
    last = result.steps[-1]
    weight = 1.0 * 9.81
    assert last.contact_forces is not None and float(last.contact_forces.max()) > 10 * weight
