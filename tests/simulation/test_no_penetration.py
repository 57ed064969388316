"""No step of a random run penetrates: checked with the geometry module, independently of the
simulator's own penetration test."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from quasigrasp.geometry import contact_with_disk
from quasigrasp.reproduction.study import random_scene
from quasigrasp.simulation.simulate import simulate


def _check_step(scene, step) -> None:  # type: ignore[no-untyped-def]
    tol = scene.contact_tolerance
    world = scene.polygon.transformed(step.object_pose)
    hand = scene.hand_at(step.time)
    theta = step.joint_angles
    palm = hand.palm.world_shape()
    for v in world.vertices:
        assert not palm.contains(v, tol=-tol), f"object vertex {v} inside the palm at t={step.time}"
    for v in palm.vertices:
        assert not world.contains(v, tol=-tol), f"palm vertex {v} inside the object at t={step.time}"
    for i, finger in enumerate(hand.fingers):
        joints = finger.joint_positions(theta[hand.joint_slice(i)])
        c = contact_with_disk(world, (0, 0, 0), joints[-1], finger.fingertip_radius, tol)
        assert c is None or c.gap >= -tol, f"fingertip {i} penetrates by {-c.gap:g} at t={step.time}"
        for a, b in itertools.pairwise(joints):
            for s in np.linspace(0.0, 1.0, 101):
                p = a + s * (b - a)
                assert not world.contains(p, tol=-tol), f"finger {i} link inside the object at t={step.time}"


@pytest.mark.parametrize("seed", [1, 2, 5, 8])
def test_random_runs_never_penetrate(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n_checked = 0
    for _ in range(3):
        scene = random_scene(rng, n_steps=12)
        result = simulate(scene)
        for step in result.steps:
            _check_step(scene, step)
            n_checked += 1
    # 3 runs of up to 13 steps each; these seeds give 23 to 33 steps: the check really ran on most of them
    assert n_checked >= 20, n_checked


def test_checker_detects_penetration() -> None:
    # the check itself can fail: push the object 1 cm into the palm
    scene = random_scene(np.random.default_rng(1), n_steps=4)
    step = simulate(scene).steps[0]
    from dataclasses import replace

    sunk = replace(step, object_pose=step.object_pose + np.array([0.0, -0.01, 0.0]))
    with pytest.raises(AssertionError, match="inside the palm"):
        _check_step(scene, sunk)
