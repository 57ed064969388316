"""The simulation study: counts add up, the draw is reproducible."""

from __future__ import annotations

import json

import numpy as np

from quasigrasp.hand import find_contacts
from quasigrasp.simulation.study import random_scene, run_study, study_summary


def test_small_study_counts_add_up() -> None:
    r = run_study(n_objects=4, n_steps=6, seed=11)
    assert sum(r.outcome_counts.values()) == 4
    assert sum(r.status_counts.values()) == r.total_steps
    assert r.status_counts.get("indeterminate", 0) == r.indeterminate_steps
    assert sum(r.resolution_counts.values()) == r.indeterminate_steps
    assert r.resolved_steps == r.indeterminate_steps - r.resolution_counts.get("unresolved", 0)
    assert 0 <= r.runs_with_indeterminate <= 4
    assert r.indeterminate_few_contacts <= r.indeterminate_steps
    assert 0.0 <= r.fraction_indeterminate <= 1.0
    d = json.loads(json.dumps(r.to_dict()))
    assert d["fraction_indeterminate"] == r.fraction_indeterminate and d["paper_fraction"] == 0.05
    # every run ends with one of the documented outcomes
    assert set(r.outcome_counts) <= {"completed", "unstable", "infeasible", "lost", "ejected", "error"}


def test_study_is_reproducible() -> None:
    a, b = run_study(2, 4, seed=5), run_study(2, 4, seed=5)
    assert a == b  # elapsed time is not compared


def test_random_scene_starts_from_a_clean_grasp() -> None:
    rng = np.random.default_rng(7)
    for _ in range(3):
        s = random_scene(rng, n_steps=10)
        contacts = find_contacts(s.hand, s.joint_angles(0.0), s.polygon, s.object_pose, s.contact_tolerance)
        bodies = [c.body for c in contacts]
        assert bodies.count("fingertip") == 2 and "palm" in bodies
        assert not any(c.penetrating for c in contacts)
        assert s.polygon.n_vertices >= 4 and len(s.waypoint_times) == 4


def test_summary_states_the_draw_and_the_paper() -> None:
    text = study_summary.__doc__ or ""
    assert "8" in text and "level palm" in text
    from quasigrasp.simulation.study import format_study

    out = format_study(run_study(2, 3, seed=0))
    assert "approximately 5%" in out and "random_convex_polygon" in out and "grasps met" in out
