"""The simulator's friction budget and the start of an unstable run's fall."""

from __future__ import annotations

import math

import numpy as np

import quasigrasp as qg
from quasigrasp.files.scene_file import load_scene
from quasigrasp.motion import MotionStatus
from quasigrasp.simulation import simulate


def test_friction_budget_is_the_least_bound_over_the_kept_steps() -> None:
    result = simulate(load_scene("example:box_push_level_palm"))
    mu_bar, step, why = result.friction_budget()
    bounds = [qg.friction_bound(s.grasp).mu_bar for s in result.steps
              if s.status in (MotionStatus.FIRST_ORDER_STABLE, MotionStatus.INDETERMINATE)]
    assert bounds and math.isfinite(mu_bar) and mu_bar == min(bounds)
    assert step is not None and qg.friction_bound(result.steps[step].grasp).mu_bar == mu_bar and why
    assert result.to_dict()["friction_budget"]["mu_bar"] == mu_bar


def test_an_unstable_run_has_no_budget_and_falls_along_the_tilted_palm() -> None:
    result = simulate(load_scene("example:box_on_tilted_palm"))
    assert result.outcome == "unstable"
    assert result.friction_budget()[:2] == (math.inf, None)
    assert result.to_dict()["friction_budget"]["mu_bar"] is None
    fall = result.steps[-1].falling_acceleration
    assert fall is not None
    tilt = float(result.steps[0].object_pose[2])
    g = float(np.linalg.norm(result.scene.gravity))
    # a frictionless box on a plane tilted by theta slides down it with g sin(theta)
    np.testing.assert_allclose(np.linalg.norm(fall.acceleration[:2]), g * math.sin(tilt), rtol=1e-9)
    assert fall.breaking_contacts == ()
