"""Issue 13, item 4: caps on a simulation's steps and step size (each error naming its field), and
``simulate`` exiting non-zero, with one line on stderr, when a run ends in ``error``."""

from __future__ import annotations

import importlib
import json
from pathlib import Path

import pytest

from quasigrasp.cli import main
from quasigrasp.files.examples import example_text
from quasigrasp.files.scene_file import load_scene, scene_from_dict
from quasigrasp.simulation import scene as scene_model
from quasigrasp.simulation import simulate
from quasigrasp.validation import GraspInputError

SCENE = "box_push_level_palm"
sim = importlib.import_module("quasigrasp.simulation.simulate")  # the module (the package exports the function)


def _scene_dict() -> dict:
    return json.loads(example_text(SCENE))


@pytest.mark.regression("--steps 100000000 ran unbounded")
def test_cli_steps_are_capped(capsys, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    assert main(["simulate", f"example:{SCENE}", "--steps", "100000000"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("quasigrasp: error: --steps: ") and "MAX_STEPS" in err


@pytest.mark.regression("step_size: 1e-9 ran unbounded")
def test_tiny_step_size_is_refused_naming_the_field(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    d = _scene_dict()
    del d["steps"]
    d["step_size"] = 1e-9
    with pytest.raises(GraspInputError) as e:
        scene_from_dict(d)
    assert e.value.field == "step_size"
    f = tmp_path / "tiny.json"
    f.write_text(json.dumps(d))
    assert main(["simulate", str(f)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("quasigrasp: error: step_size: ")


def test_steps_in_the_file_are_capped() -> None:
    d = _scene_dict()
    d["steps"] = scene_model.MAX_STEPS + 1
    with pytest.raises(GraspInputError) as e:
        scene_from_dict(d)
    assert e.value.field == "steps"
    d["steps"] = scene_model.MAX_STEPS  # the cap itself is fine
    assert scene_from_dict(d).n_steps == scene_model.MAX_STEPS


def test_python_caps(tmp_path: Path) -> None:
    f = tmp_path / "s.json"
    f.write_text(example_text(SCENE))
    scene = load_scene(f)
    with pytest.raises(GraspInputError, match=r"^steps: "):
        scene.with_steps(10**9)
    from dataclasses import replace

    with pytest.raises(GraspInputError, match=r"^step_size: "):
        simulate(replace(scene, step_size=1e-12))
    with pytest.raises(GraspInputError, match=r"^max_steps: "):
        simulate(scene, max_steps=10**12)
    with pytest.raises(GraspInputError, match=r"^max_steps: "):
        simulate(scene, max_steps=0)
    assert simulate(scene, max_steps=1).outcome == "error"  # the step budget exhausted: an outcome


@pytest.mark.parametrize("as_json", [False, True])
def test_a_run_ending_in_error_exits_2(monkeypatch, capsys, as_json: bool) -> None:  # type: ignore[no-untyped-def]
    real = sim.simulate
    monkeypatch.setattr(sim, "simulate", lambda scene, **kw: real(scene, steps=kw.get("steps"), max_steps=1))
    assert main(["simulate", f"example:{SCENE}", *(["--json"] if as_json else [])]) == 2
    out, err = capsys.readouterr()
    assert "error" in (json.loads(out)["outcome"] if as_json else out)  # the report is still printed
    assert err.strip() == "quasigrasp: error: simulate: the run ended in error: step budget exhausted"


def test_a_completed_run_exits_0(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["simulate", f"example:{SCENE}", "--steps", "2", "--no-table"]) == 0
    assert capsys.readouterr().err == ""
