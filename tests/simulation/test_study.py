"""The simulation study: counts add up, the draw is reproducible."""

from __future__ import annotations

import json

import numpy as np

from quasigrasp.hand import find_contacts
from quasigrasp.reproduction.study import random_scene, run_study, study_summary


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
    # every run ends with one of the documented outcomes, none with an error
    assert set(r.outcome_counts) <= {"completed", "unstable", "infeasible", "lost", "ejected"}, r.outcome_counts
    # a run that ends unstable or infeasible ends on a step of that status
    for end in ("unstable", "infeasible"):
        assert r.status_counts.get(end, 0) >= r.outcome_counts.get(end, 0), (r.status_counts, r.outcome_counts)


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


def test_summary_states_the_draw_and_the_paper(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    from quasigrasp.reproduction.study import format_study

    small = run_study(2, 3, seed=0)
    out = format_study(small).splitlines()
    assert out[0] == ("Simulation study (Section IV-B): first-order indeterminate velocity while manipulating "
                      "random convex polygons")
    assert out[1].startswith("  draw: n ~ U{4..8} vertices, random_convex_polygon(radius 1, jitter 0.3)")
    assert out[2] == f"  runs: 2 polygons x 3 steps (seed 0); grasps met (steps analysed): {small.total_steps}"
    assert out[3].startswith(f"  measured: {small.indeterminate_steps} of {small.total_steps} grasps indeterminate "
                             f"to first order = {100 * small.fraction_indeterminate:.1f}%  (paper: approximately 5%;")
    # the summary runs the two draws its docstring names (tilted up to 0.25 rad, and a level palm)
    calls = []

    def fake_run_study(n_objects, n_steps, seed=0, max_tilt=0.25):  # type: ignore[no-untyped-def]
        calls.append((n_objects, n_steps, seed, max_tilt))
        return small

    monkeypatch.setitem(study_summary.__globals__, "run_study", fake_run_study)
    level = format_study(small).replace("Simulation study (Section IV-B)", "Simulation study, level palm (tilt 0)")
    assert study_summary() == format_study(small) + "\n" + level
    assert calls == [(8, 20, 0, 0.25), (8, 20, 0, 0.0)]
    calls.clear()
    study_summary(quick=False)
    assert calls == [(100, 30, 0, 0.25), (100, 30, 0, 0.0)]
