"""Issue 13, item 7: every reader, fuzzed. The property: a result, or a GraspInputError naming a
field in one line - never another exception, never a hang (each example is small and bounded)."""

from __future__ import annotations

import json
from pathlib import Path

import _strategies as fz
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from quasigrasp.files.batch_records import open_batch_source, parse_chunk
from quasigrasp.files.grasp_file import grasp_from_dict, load_grasp
from quasigrasp.files.scene_file import load_scene, scene_from_dict
from quasigrasp.grasp import Grasp
from quasigrasp.simulation import Scene
from quasigrasp.validation import GraspInputError


def _reads(fn, *args):  # type: ignore[no-untyped-def]
    try:
        return fn(*args)
    except GraspInputError as exc:
        assert fz.field_named(exc), repr(exc)
        return exc


@fz.FUZZ
@given(fz.mutants(fz.GRASP_EXAMPLES))
def test_grasp_dict(doc) -> None:  # type: ignore[no-untyped-def]
    out = _reads(grasp_from_dict, doc)
    assert isinstance(out, Grasp | GraspInputError)


@fz.FUZZ
@given(fz.json_values())
def test_grasp_dict_from_anything(doc) -> None:  # type: ignore[no-untyped-def]
    assert isinstance(_reads(grasp_from_dict, doc), Grasp | GraspInputError)


@fz.FUZZ
@given(fz.mutants(fz.HAND_EXAMPLES, rounds=3))
def test_hand_section(doc) -> None:  # type: ignore[no-untyped-def]
    assert isinstance(_reads(grasp_from_dict, doc), Grasp | GraspInputError)


@fz.FUZZ
@given(fz.mutants(fz.OBJECT_EXAMPLES, rounds=3))
def test_object_section(doc) -> None:  # type: ignore[no-untyped-def]
    assert isinstance(_reads(grasp_from_dict, doc), Grasp | GraspInputError)


@fz.FUZZ
@given(fz.mutants(fz.SCENE_EXAMPLES, rounds=3))
def test_scene_dict(doc) -> None:  # type: ignore[no-untyped-def]
    assert isinstance(_reads(scene_from_dict, doc), Scene | GraspInputError)


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


@fz.FUZZ
@given(st.one_of(fz.mutants(fz.GRASP_EXAMPLES).map(json.dumps), st.text(max_size=200),
                 st.binary(max_size=200).map(lambda b: b.decode("latin-1"))))
def test_grasp_file_json(folder: Path, text: str) -> None:
    f = folder / "g.json"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    assert isinstance(_reads(load_grasp, f), Grasp | GraspInputError)


@fz.FUZZ
@given(st.one_of(fz.mutants(fz.GRASP_EXAMPLES + fz.OBJECT_EXAMPLES).map(yaml.safe_dump),
                 st.text(alphabet=st.sampled_from(list("ab:- []{}&*!|>'\"#\n\t0.1e")), max_size=120)))
def test_grasp_file_yaml(folder: Path, text: str) -> None:
    f = folder / "g.yaml"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    assert isinstance(_reads(load_grasp, f), Grasp | GraspInputError)


@fz.FUZZ
@given(st.one_of(fz.mutants(fz.SCENE_EXAMPLES).map(json.dumps), st.text(max_size=100)))
def test_scene_file(folder: Path, text: str) -> None:
    f = folder / "s.json"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    assert isinstance(_reads(load_scene, f), Scene | GraspInputError)


def _batch_text(docs: list, as_list: bool, junk: list[bytes]) -> bytes:
    if as_list:
        return json.dumps(docs).encode()
    lines = [json.dumps(d).encode() for d in docs] + junk
    return b"\n".join(lines)


@fz.FUZZ
@given(st.lists(st.one_of(fz.mutants(fz.GRASP_EXAMPLES), fz.json_values(6)), max_size=4), st.booleans(),
       st.lists(st.binary(max_size=30), max_size=3))
def test_batch_records(folder: Path, docs: list, as_list: bool, junk: list[bytes]) -> None:
    f = folder / ("b.json" if as_list else "b.jsonl")
    f.write_bytes(_batch_text(docs, as_list, junk))
    try:
        with open_batch_source(f) as source:
            for chunk in source.chunks(3):
                objs, _ = parse_chunk(chunk)
                for obj in objs:
                    if isinstance(obj, GraspInputError):
                        assert fz.field_named(obj), repr(obj)
                    else:
                        _reads(grasp_from_dict, obj)
    except GraspInputError as exc:
        assert fz.field_named(exc), repr(exc)
