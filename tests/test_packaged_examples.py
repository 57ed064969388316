"""The example files ship inside the package (quasigrasp/examples_data), the repository's examples/
is that same directory, every command takes them as ``example:NAME``, and a wheel carries them."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.cli import main
from quasigrasp.files import examples as ex
from quasigrasp.files.batch_records import read_batch_file
from quasigrasp.files.scene_file import load_scene
from quasigrasp.reproduction import examples as repro
from quasigrasp.validation import GraspInputError

ROOT = Path(__file__).resolve().parents[1]
REPO_EXAMPLES = ROOT / "examples"
DATA = Path(ex.data_directory())  # type: ignore[arg-type]
GRASPS = [e for e in ex.examples() if e.kind == "grasp"]
SCENES = [e for e in ex.examples() if e.kind == "scene"]


def _data_files() -> list[str]:
    return sorted(p.relative_to(DATA).as_posix() for p in DATA.rglob("*") if p.is_file())


def test_repository_examples_are_the_packaged_files() -> None:
    """One copy of each file: examples/ is the package's data directory (a link to it)."""
    assert REPO_EXAMPLES.resolve() == DATA.resolve(), "examples/ must be a link to src/quasigrasp/examples_data"
    assert not (ROOT / "src" / "quasigrasp" / "reproduction" / "data").exists(), "a second copy of the examples"


def test_every_data_file_is_an_example_of_one_kind() -> None:
    assert _data_files() == sorted(e.path for e in ex.examples()), "a file in examples_data/ no kind claims"
    names = [e.name for e in ex.examples()]
    assert len(names) == len(set(names)), "example names are unique across the kinds"
    assert {e.kind for e in ex.examples()} == {"grasp", "scene", "batch"}


@pytest.mark.parametrize("example", ex.examples(), ids=lambda e: e.name)
def test_example_loads_as_its_kind_and_says_what_it_is(example: ex.Example) -> None:
    assert example.description and "\n" not in example.description
    assert len(example.description) <= ex.DESCRIPTION_WIDTH
    name = f"example:{example.name}"
    if example.kind == "grasp":
        g = qg.load_grasp(name)
        same = qg.load_grasp(REPO_EXAMPLES / example.path)
        np.testing.assert_array_equal(g.wrench_matrix, same.wrench_matrix)
    elif example.kind == "scene":
        assert load_scene(name).n_steps >= 1
    else:
        assert len(read_batch_file(name)) >= 1


def sample_batch_text() -> str:
    """sample_batch.jsonl as it must be: every grasp example, compact, one per line, by name."""
    return "".join(json.dumps(json.loads(e.file().read_text(encoding="utf-8")), separators=(",", ":")) + "\n"
                   for e in GRASPS)


def test_sample_batch_is_every_grasp_example() -> None:
    assert ex.find_example("sample_batch").file().read_text(encoding="utf-8") == sample_batch_text(), (
        "rewrite it: .venv/bin/python tests/test_packaged_examples.py")


def test_unknown_example_is_one_line_naming_the_known_ones(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(GraspInputError, match=r"example:nope: no such example .*box_on_floor"):
        qg.load_grasp("example:nope")
    for argv in (["analyze", "example:nope"], ["simulate", "example:nope"], ["examples", "nope"]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.startswith("quasigrasp: error:") and err.count("\n") == 1 and "no such example" in err


def test_examples_command_lists_every_example(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["examples"]) == 0
    out = capsys.readouterr().out
    for e in ex.examples():
        assert f"  {e.name} " in out and e.description in out
    assert main(["examples", "figure5_v_groove"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(ex.example_text("figure5_v_groove"))


@pytest.mark.parametrize("example", GRASPS, ids=lambda e: e.name)
def test_analyze_takes_an_example_name(example: ex.Example, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", f"example:{example.name}", "--json"]) == 0
    by_name = json.loads(capsys.readouterr().out)
    assert main(["analyze", str(REPO_EXAMPLES / example.path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == by_name


def test_plot_takes_an_example_name(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    out = tmp_path / "fig5.png"
    assert main(["plot", "example:figure5_v_groove", "-o", str(out)]) == 0
    assert out.stat().st_size > 0 and "status indeterminate" in capsys.readouterr().out


def test_simulate_takes_an_example_name(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "example:box_on_tilted_palm", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["outcome"] == "unstable"


def test_batch_takes_an_example_name(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["batch", "example:sample_batch", "--only", "closure"]) == 0
    lines = [json.loads(s) for s in capsys.readouterr().out.splitlines()]
    assert [r["index"] for r in lines] == list(range(len(GRASPS))) and all(r["ok"] for r in lines)


def test_batch_reads_the_sample_by_path(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["batch", str(REPO_EXAMPLES / "sample_batch.jsonl"), "--only", "closure"]) == 0
    lines = [json.loads(s) for s in capsys.readouterr().out.splitlines()]
    assert len(lines) == len(GRASPS) and all(r["ok"] for r in lines)


def test_reproduction_examples_are_the_packaged_ones() -> None:
    assert repro.load_example("cube_in_corner.json").n_q == 6
    packaged = repro.example_file("cube_in_corner.json").read_bytes()
    assert packaged == (REPO_EXAMPLES / "cube_in_corner.json").read_bytes()
    with repro.example_path("cube_in_corner.json") as path:
        assert path.is_file() and path.name == "cube_in_corner.json"
    with pytest.raises(KeyError):
        repro.example_file("nope.json")


def test_reproduction_reaches_nothing_outside_the_package() -> None:
    package = Path(repro.__file__).resolve().parent
    for source in package.glob("*.py"):
        text = source.read_text(encoding="utf-8")
        assert "parents[" not in text and '"examples"' not in text, source.name


def test_a_wheel_carries_every_example(tmp_path: Path) -> None:
    """``pip wheel .`` (as a user installs it) packs every example file, and nothing of the old copy."""
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q", "-w", str(tmp_path)],
                          capture_output=True, text=True, check=False, env={**os.environ, "PIP_NO_INPUT": "1"},
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    (wheel,) = tmp_path.glob("quasigrasp-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for path in _data_files():
        assert f"quasigrasp/{ex.DATA_DIRECTORY}/{path}" in names, path
    assert not any("reproduction/data" in n for n in names)


if __name__ == "__main__":  # rewrite sample_batch.jsonl from the grasp examples
    target = Path(ex.find_example("sample_batch").file())  # type: ignore[arg-type]
    target.write_text(sample_batch_text(), encoding="utf-8")
    print(f"wrote {target}")
