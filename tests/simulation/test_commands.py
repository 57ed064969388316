"""The simulate and study commands."""

from __future__ import annotations

import json
from pathlib import Path

from quasigrasp.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "scenes"


def test_simulate_text(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["simulate", str(EXAMPLES / "box_push_level_palm.json"), "--steps", "4"]) == 0
    out = capsys.readouterr().out
    assert "outcome: completed" in out and "indeterminate to first order: 5" in out
    assert "final pose: (-1.093" in out


def test_simulate_json(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["simulate", str(EXAMPLES / "box_on_tilted_palm.json"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["outcome"] == "unstable" and d["n_steps"] == 1


def test_simulate_bad_scene_is_one_line_exit_2(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    d = json.loads((EXAMPLES / "box_push_level_palm.json").read_text())
    d["trajectory"][1]["joint_angles"] = [0.1, 0.2]
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(d))
    assert main(["simulate", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "trajectory[1].joint_angles" in err


def test_study_json(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["study", "--objects", "2", "--steps", "3", "--seed", "4", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["n_objects"] == 2 and sum(d["outcome_counts"].values()) == 2
