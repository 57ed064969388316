"""The JSON Schemas of docs/schema describe what analyze --json and batch really print, and
docs/output.md documents every key they name."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import _docs
import jsonschema
import pytest

from quasigrasp.cli import main
from quasigrasp.files.examples import examples

GRASPS = [e.name for e in examples() if e.kind == "grasp"]
ROOT = Path(__file__).resolve().parents[2]


def _validator(name: str) -> jsonschema.Draft202012Validator:
    schema = _docs.load_schema(name)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def _errors(validator: jsonschema.Draft202012Validator, instance: Any) -> str:
    return "\n".join(f"{e.json_path}: {e.message[:300]}" for e in validator.iter_errors(instance))


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    capsys.readouterr()
    code = main(argv)
    return code, capsys.readouterr().out


@pytest.mark.parametrize("options", [[], ["--second-order", "object_faces"], ["--tie-break", "lp"]],
                         ids=["default", "second-order", "lp"])
@pytest.mark.parametrize("name", GRASPS)
def test_analyze_json_of_every_example_fits_the_schema(name: str, options: list[str],
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    code, out = _run(["analyze", f"example:{name}", "--json", *options], capsys)
    assert code == 0
    errors = _errors(_validator("analysis.schema.json"), json.loads(out))
    assert not errors, f"analyze example:{name} --json {' '.join(options)} does not fit " \
                       f"docs/schema/analysis.schema.json (document the change there and in docs/output.md):\n{errors}"


def test_schema_tells_the_classes_apart(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """The schema is not vacuous: a wrong closure word or a missing section is refused."""
    _, out = _run(["analyze", "example:box_on_floor", "--json"], capsys)
    good, validator = json.loads(out), _validator("analysis.schema.json")
    assert not _errors(validator, good)
    for bad in ({**good, "closure": "weak"}, {k: v for k, v in good.items() if k != "motion"},
                {**good, "surprise": 1}, {**good, "motion": {**good["motion"], "status": "falling"}}):
        assert _errors(validator, bad)


def test_batch_lines_fit_the_schema(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = ROOT / "examples" / "sample_batch.jsonl"
    records = sample.read_text(encoding="utf-8").splitlines()
    bad = json.dumps({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 0]}], "external_wrench": [0, 1, 0]})
    path = tmp_path / "grasps.jsonl"
    path.write_text("\n".join([*records[:3], bad, "{not json", records[3]]) + "\n", encoding="utf-8")
    batch_schema, analysis_schema = _validator("batch.schema.json"), _validator("analysis.schema.json")
    for options in ([], ["--fast"], ["--only", "closure", "--only", "forces"]):
        code, out = _run(["batch", str(path), *options], capsys)
        assert code == 2  # two bad records
        lines = [json.loads(s) for s in out.splitlines()]
        assert [r["ok"] for r in lines] == [True, True, True, False, False, True]
        for line in lines:
            assert not _errors(batch_schema, line), (options, _errors(batch_schema, line))
            if not options and line["ok"]:  # a full result is the analyze --json object
                rest = {k: v for k, v in line.items() if k not in ("index", "ok")}
                assert not _errors(analysis_schema, rest), _errors(analysis_schema, rest)


def _property_names(schema: Any) -> set[str]:
    found: set[str] = set()
    if isinstance(schema, dict):
        for key, value in schema.items():
            if key == "properties":
                found |= set(value)
            found |= _property_names(value)
    elif isinstance(schema, list):
        for value in schema:
            found |= _property_names(value)
    return found


@pytest.mark.parametrize("name", ["analysis.schema.json", "batch.schema.json"])
def test_every_key_of_the_schemas_is_documented(name: str) -> None:
    page = (ROOT / "docs" / "output.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"`([a-z_0-9]+)`", page))
    missing = sorted(_property_names(_docs.load_schema(name)) - documented)
    assert not missing, f"docs/output.md does not explain {missing} (keys of docs/schema/{name})"
