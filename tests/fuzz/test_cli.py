"""Issue 13, item 7: the command line on fuzzed files. The property: exit 0 with a report, or exit 2
with one line on stderr naming a field - never an internal error (exit 1), never a traceback."""

from __future__ import annotations

import json
from pathlib import Path

import _strategies as fz
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from quasigrasp.cli import main


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz_cli")


def _check(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(argv)
    out, err = capsys.readouterr()
    assert rc in (0, 2), (rc, err)
    if rc == 2:
        assert len(err.strip().splitlines()) == 1, err
        assert err.startswith("quasigrasp: error: ") and ": " in err[len("quasigrasp: error: "):], err
    else:
        assert out.strip() != ""


@fz.FUZZ
@given(fz.mutants(fz.GRASP_EXAMPLES + fz.OBJECT_EXAMPLES + fz.HAND_EXAMPLES), st.booleans(), st.booleans())
def test_analyze(folder: Path, capsys: pytest.CaptureFixture[str], doc, as_yaml: bool, as_json: bool) -> None:  # type: ignore[no-untyped-def]
    f = folder / ("g.yaml" if as_yaml else "g.json")
    f.write_text(yaml.safe_dump(doc) if as_yaml else json.dumps(doc))
    _check(["analyze", str(f), *(["--json"] if as_json else [])], capsys)


@fz.FUZZ
@given(fz.mutants(fz.SCENE_EXAMPLES, rounds=2))
def test_simulate(folder: Path, capsys: pytest.CaptureFixture[str], doc) -> None:  # type: ignore[no-untyped-def]
    f = folder / "s.json"
    f.write_text(json.dumps(doc))
    _check(["simulate", str(f), "--steps", "2", "--no-table"], capsys)
