"""The reproduction's example grasps are package data, identical to the repository's examples/."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp.reproduction import examples

REPO_EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize("name", examples.EXAMPLES)
def test_packaged_example_is_the_repository_example(name: str) -> None:
    packaged = examples.example_file(name).read_bytes()
    assert packaged == (REPO_EXAMPLES / name).read_bytes(), f"copy examples/{name} to quasigrasp/reproduction/data/"


@pytest.mark.parametrize("name", examples.EXAMPLES)
def test_packaged_example_loads_and_has_a_path(name: str) -> None:
    packaged, repo = examples.load_example(name), qg.load_grasp(REPO_EXAMPLES / name)
    data = json.loads((REPO_EXAMPLES / name).read_text())
    assert packaged.n_c == repo.n_c == len(data["contacts"] if "contacts" in data else data["wrench_matrix"][0])
    for field in ("wrench_matrix", "external_wrench", "hand_normal_velocity"):  # the very same grasp
        np.testing.assert_array_equal(getattr(packaged, field), getattr(repo, field), err_msg=field)
    with examples.example_path(name) as path:
        assert path.is_file() and path.name == name


def test_only_listed_examples_are_packaged() -> None:
    data = examples.example_file(examples.EXAMPLES[0]).parent
    assert sorted(p.name for p in data.iterdir() if p.name.endswith(".json")) == sorted(examples.EXAMPLES)
    with pytest.raises(KeyError):
        examples.example_file("nope.json")


def test_reproduction_reaches_nothing_outside_the_package() -> None:
    package = Path(examples.__file__).resolve().parent
    for source in package.glob("*.py"):
        text = source.read_text(encoding="utf-8")
        assert "parents[" not in text and '"examples"' not in text, source.name
