"""The simulate and study commands."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from quasigrasp.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "scenes"


def test_simulate_text(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["simulate", str(EXAMPLES / "box_push_level_palm.json"), "--steps", "4"]) == 0
    lines = capsys.readouterr().out.splitlines()
    # a 5.5 finger swinging to -0.2 rad in 4 steps pushes the box by 5.5 sin(theta): x = -5.5 sin(0.05 k)
    rows = lines[1:6]
    assert [int(r.split()[0]) for r in rows] == [0, 1, 2, 3, 4]
    for k, row in enumerate(rows):
        pose = [float(v) for v in row[row.index("(") + 1:row.index(")")].split(",")]
        assert pose[0] == pytest.approx(-5.5 * math.sin(0.05 * k), abs=5e-4), row  # printed to 4 digits
        assert abs(pose[1]) < 1e-12 and abs(pose[2]) < 1e-12, row  # never lifts or turns
        assert row.split()[-3:] == ["3", "indeterminate", "unresolved"], row  # Fig. 4 at every step
    assert lines[6:8] == ["outcome: completed (end of the trajectory at t = 1)",
                          "steps: 5; indeterminate to first order: 5, settled to second order: 0"]
    assert lines[8].startswith(f"final pose: ({-5.5 * math.sin(0.2):.4g}, ")


def test_simulate_json(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["simulate", str(EXAMPLES / "box_on_tilted_palm.json"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    # nothing holds a frictionless box on a tilted palm: unbounded velocity formulation at t = 0
    assert d["outcome"] == "unstable" and d["n_steps"] == 1
    assert d["message"] == "t = 0: the velocity formulation is unbounded (no equilibrium): unstable (Theorem 4)"
    assert d["status_counts"] == {"unstable": 1} and d["indeterminate_steps"] == 0
    step = d["steps"][0]
    assert step["status"] == "unstable" and step["contact_bodies"] == ["palm", "palm"]
    assert step["object_velocity"] is None and step["contact_forces"] is None
    scene = json.loads((EXAMPLES / "box_on_tilted_palm.json").read_text())
    assert d["final_pose"] == scene["object"]["pose"]  # it never moved


def test_simulate_bad_scene_is_one_line_exit_2(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    d = json.loads((EXAMPLES / "box_push_level_palm.json").read_text())
    d["trajectory"][1]["joint_angles"] = [0.1, 0.2]
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(d))
    assert main(["simulate", str(p)]) == 2
    err = capsys.readouterr().err
    assert err == "quasigrasp: error: trajectory[1].joint_angles: expected 1 numbers, got 2\n"


def test_study_json(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["study", "--objects", "2", "--steps", "3", "--seed", "4", "--json"]) == 0
    from quasigrasp.reproduction.study import run_study

    d = json.loads(capsys.readouterr().out)
    assert d["n_objects"] == 2 and sum(d["outcome_counts"].values()) == 2
    # the command prints the study's own result (the same seeded draw), elapsed time aside
    ref = json.loads(json.dumps(run_study(2, 3, seed=4).to_dict()))
    del d["elapsed_seconds"], ref["elapsed_seconds"]
    assert d == ref
