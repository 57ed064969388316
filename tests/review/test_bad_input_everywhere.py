"""Review: bad input at every entry point (command line, grasp and scene files, Python API).

The rule (README, docs/scenes.md): bad input gets a clear error naming the
field -- on the command line ONE line on stderr starting with ``quasigrasp: error: ``, exit
status 2, nothing on stdout, never a traceback, a hang or a wrong answer; a batch never loses
its good records because of a bad one; the Python API raises ``GraspInputError`` (a
``ValueError``) whose message starts with the field name, never another exception type.

Violations found by the review carry ``xf(reason)``: they were ``xfail(strict=True)`` until
fixed, and now mark regression tests with the reason they were written.
"""

from __future__ import annotations

import copy
import io
import json
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import quasigrasp as qg
from quasigrasp import batch_kernels as bk
from quasigrasp.cli import main
from quasigrasp.closure import Normalization
from quasigrasp.geometry.polygon import ConvexPolygon
from quasigrasp.hand import Finger
from quasigrasp.reproduction import study as qg_study
from quasigrasp.validation import GraspInputError

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
SCENE = EXAMPLES / "scenes" / "box_push_level_palm.json"
NAN = float("nan")

GOOD = {"wrench_matrix": [[1], [0], [0]], "external_wrench": [0, 0, 0]}
BASE = {"dimension": 2, "contacts": [{"point": [-1, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]}],
        "external_wrench": [0, -1, 0]}


# ----------------------------------------------------------------------------------- helpers
def run_cli(args, capsys, stdin=None):
    """(exit status, stdout, stderr lines); warnings count as stderr lines (a subprocess prints them)."""
    capsys.readouterr()
    old = sys.stdin
    if stdin is not None:
        sys.stdin = io.StringIO(stdin)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            rc = main([str(a) for a in args])
    finally:
        sys.stdin = old
    out, err = capsys.readouterr()
    lines = [ln for ln in err.splitlines() if ln.strip()]
    lines += [f"{w.category.__name__}: {w.message}" for w in caught]
    return rc, out, lines


def assert_bad_input(rc, out, lines, field=None):
    assert rc == 2, (rc, lines)
    assert out == "", out
    assert len(lines) == 1, lines
    assert lines[0].startswith("quasigrasp: error: "), lines
    assert "Traceback" not in lines[0]
    if field is not None:
        assert lines[0].startswith(f"quasigrasp: error: {field}: "), lines


def assert_contract(rc, out, lines):
    """Either a clean refusal, or a success with valid JSON."""
    if rc == 0:
        json.loads(out)
        assert not any("Traceback" in ln for ln in lines)
    else:
        assert_bad_input(rc, out, lines)


def write(tmp_path, name, content):
    p = tmp_path / name
    if isinstance(content, bytes):
        p.write_bytes(content)
    else:
        p.write_text(content if isinstance(content, str) else json.dumps(content), encoding="utf-8")
    return p


def api_bad(fn, field):
    """The call raises GraspInputError whose message starts with ``field``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(GraspInputError) as info:
            fn()
    assert info.value.field == field, str(info.value)
    assert str(info.value).startswith(field + ": "), str(info.value)


def xf(reason):
    """A violation this review found; all are fixed now, so the mark only records what it was
    (``regression`` is registered in tests/conftest.py). A new violation: use
    ``pytest.mark.xfail(strict=True, reason=...)``."""
    return pytest.mark.regression(reason)


# ------------------------------------------------------------------- analyze: grasp files
def _with(**kw):
    d = copy.deepcopy(BASE)
    d.update(kw)
    return d


def _hand(contact, hand):
    return _with(contacts=[contact], hand=hand)


ANALYZE_BAD = [
    ("ew_str", _with(external_wrench="abc"), "external_wrench"),
    ("ew_short", _with(external_wrench=[0, 1]), "external_wrench"),
    ("ew_null", _with(external_wrench=None), "external_wrench"),
    ("ew_nested", _with(external_wrench=[[0, 1, 0]]), "external_wrench"),
    ("ew_bigint", _with(external_wrench=[10**400, 0, 0]), "external_wrench"),
    ("ew_bool", _with(external_wrench=[True, 0, 0]), "external_wrench"),
    ("dim_str", _with(dimension="2"), "dimension"),
    ("dim_bool", _with(dimension=True), "dimension"),
    ("dim_5", _with(dimension=5), "dimension"),
    ("contacts_dict", _with(contacts={"a": 1}), "contacts"),
    ("contacts_empty", _with(contacts=[]), "contacts"),
    ("contact_int", _with(contacts=[1]), "contacts[0]"),
    ("contact_unknown", _with(contacts=[{"point": [0, 0], "normal": [0, 1], "x": 1}]), "contacts[0].x"),
    ("normal_zero", _with(contacts=[{"point": [0, 0], "normal": [0, 0]}]), "contacts[0].normal"),
    ("point_3", _with(contacts=[{"point": [0, 0, 0], "normal": [0, 1]}]), "contacts[0].point"),
    ("both_loads", _with(gravity={"mass": 1, "center_of_mass": [0, 0], "acceleration": [0, -1]}),
     "external_wrench"),
    ("grav_mass_str", {k: v for k, v in _with(gravity={"mass": "one", "center_of_mass": [0, 0],
                                                       "acceleration": [0, -1]}).items() if k != "external_wrench"},
     "gravity.mass"),
    ("grav_inertia_neg", {k: v for k, v in _with(gravity={"mass": 1, "center_of_mass": [0, 0], "acceleration": [0, -1],
                                                          "inertia": -1}).items() if k != "external_wrench"},
     "gravity.inertia"),
    ("unknown_top", _with(colour="red"), "colour"),
    ("name_int", _with(name=3), "name"),
    ("ref_str", _with(reference_point="x"), "reference_point"),
    ("jac_missing_jv", _with(contacts=[{"point": [0, 0], "normal": [0, 1], "jacobian": [[1], [0]]}]),
     "joint_velocity"),
    ("jac_str", _with(contacts=[{"point": [0, 0], "normal": [0, 1], "jacobian": "x"}], joint_velocity=[1]),
     "contacts[0].jacobian"),
    ("wm_empty", {"wrench_matrix": [], "external_wrench": [0, 0, 0]}, "wrench_matrix"),
    ("wm_3x0", {"wrench_matrix": [[], [], []], "external_wrench": [0, 0, 0]}, "wrench_matrix"),
    ("wm_zero", {"wrench_matrix": [[0], [0], [0]], "external_wrench": [0, 0, 0]}, "wrench_matrix column 0"),
    ("wm_hnv", dict(GOOD, hand_normal_velocity="x"), "hand_normal_velocity"),
    ("hand_fingers_none", _with(hand={"fingers": None, "joint_angles": [], "joint_velocities": []}), "hand.fingers"),
    ("hand_finger_float", _hand({"point": [0, 0], "normal": [0, 1], "finger": 0.0},
                                {"fingers": [{"base_pose": [-1, 0, 0], "link_lengths": [1]}],
                                 "joint_angles": [0], "joint_velocities": [0]}), "contacts[0].finger"),
    ("hand_ll_neg", _hand({"point": [0, 0], "normal": [0, 1], "finger": 0},
                          {"fingers": [{"base_pose": [-1, 0, 0], "link_lengths": [-1]}],
                           "joint_angles": [0], "joint_velocities": [0]}), "hand.fingers[0].link_lengths"),
    ("hand_radius_neg", _hand({"point": [0, 0], "normal": [0, 1], "finger": 0},
                              {"fingers": [{"base_pose": [-1, 0, 0], "link_lengths": [1], "fingertip_radius": -1}],
                               "joint_angles": [0], "joint_velocities": [0]}), "hand.fingers[0].fingertip_radius"),
    ("hand_angles_len", _hand({"point": [0, 0], "normal": [0, 1], "finger": 0},
                              {"fingers": [{"base_pose": [-1, 0, 0], "link_lengths": [1]}],
                               "joint_angles": [0, 1], "joint_velocities": [0]}), "hand.joint_angles"),
    ("hand_palm_same", _hand({"point": [0, 0], "normal": [0, 1], "finger": "palm"},
                             {"fingers": [], "palm": {"start": [0, 0], "end": [0, 0]},
                              "joint_angles": [], "joint_velocities": []}), "hand.palm.end"),
    ("hand_palm_missing", _hand({"point": [0, 0], "normal": [0, 1], "finger": "palm"},
                                {"fingers": [], "joint_angles": [], "joint_velocities": []}), "contacts[0].finger"),
    ("finger_without_hand", _with(contacts=[{"point": [0, 0], "normal": [0, 1], "finger": 0}]), "contacts[0].finger"),
]


@pytest.mark.parametrize("name, data, field", ANALYZE_BAD, ids=[c[0] for c in ANALYZE_BAD])
def test_analyze_rejects_bad_grasp(tmp_path, capsys, name, data, field):
    p = write(tmp_path, "g.json", data)
    assert_bad_input(*run_cli(["analyze", p, "--json"], capsys), field=field)


ANALYZE_VIOLATIONS = [
    pytest.param("dim_float", _with(dimension=2.0), "dimension", marks=xf(
        "io.grasp_from_dict accepts dimension 2.0 (2.0 in (2, 3)) then np.zeros(2.0) raises TypeError: "
        "'quasigrasp: internal error: TypeError ...', exit 1")),
    pytest.param("dim_float3", {"dimension": 3.0, "contacts": [{"point": [0, 0, 0], "normal": [0, 0, 1]}],
                                "external_wrench": [0, 0, -1, 0, 0, 0]}, "dimension", marks=xf(
        "dimension 3.0: TypeError from np.zeros(3.0) in io.grasp_from_dict, exit 1")),
    pytest.param("points_1e308", _with(contacts=[{"point": [1e308, 0], "normal": [0, 1]},
                                                 {"point": [-1e308, 0], "normal": [0, 1]}]), "contacts[0].point",
                 marks=xf(
        "finite but huge points: RuntimeWarning overflow then 'internal error: LinAlgError: Matrix is not "
        "positive definite', exit 1 (predict_motion on the normalised grasp)")),
    pytest.param("wm_1e308", {"wrench_matrix": [[1e308], [1e308], [1e308]], "external_wrench": [1e308, 0, 0]},
                 "wrench_matrix", marks=xf("huge wrench matrix: 'internal error: RuntimeError: form-closure LP: solver "
                                "returned error HiGHS model status Empty', exit 1")),
]


@pytest.mark.parametrize("name, data, field", ANALYZE_VIOLATIONS)
def test_analyze_bad_grasp_violations(tmp_path, capsys, name, data, field):
    p = write(tmp_path, "g.json", data)
    rc, out, lines = run_cli(["analyze", p, "--json"], capsys)
    if field is None:
        assert_contract(rc, out, lines)
    else:
        assert_bad_input(rc, out, lines, field=field)


@xf("a normal [1e308, 1e308] (finite, non-zero) is refused as 'contacts[0].normal: is zero' "
    "(Grasp._from_contacts: its norm overflows to inf and the check says zero): a wrong message")
def test_huge_normal_message_is_not_zero(tmp_path, capsys):
    p = write(tmp_path, "g.json", _with(contacts=[{"point": [1, 0], "normal": [1e308, 1e308]}]))
    rc, out, lines = run_cli(["analyze", p], capsys)
    assert_bad_input(rc, out, lines)  # beyond MAX_MAGNITUDE, and said so
    assert lines == ["quasigrasp: error: contacts[0].normal: contains a number of magnitude above 1e+150"]


FILE_BAD = [
    ("missing", None, "file"),
    ("bad_json.json", '{"dimension": 2,', "file"),
    ("nan.json", '{"dimension": 2, "contacts": [{"point": [NaN, 0], "normal": [0, 1]}], "external_wrench": [0,0,0]}',
     "file"),
    ("bad_utf8.json", b"\xff\xfe{", "file"),
    ("tabs.yaml", "dimension: 2\ncontacts:\n\t- point: [0, 0]\n", "file"),
    ("scalar.yaml", "42\n", "grasp"),
    ("string.yaml", "hello\n", "grasp"),
    ("empty.yaml", "", "grasp"),
    ("list.yaml", "- 1\n- 2\n", "grasp"),
    ("multi.yaml", "a: 1\n---\nb: 2\n", "file"),
    ("pytag.yaml", "!!python/object/apply:os.system ['echo hi']\n", "file"),
    ("nan.yaml", "dimension: 2\ncontacts:\n - {point: [.nan, 0], normal: [0, 1]}\nexternal_wrench: [0, -1, 0]\n",
     "contacts[0].point"),
    ("date.yaml", "name: 2020-01-01\ndimension: 2\ncontacts:\n - {point: [0, 0], normal: [0, 1]}\n"
                  "external_wrench: [0, -1, 0]\n", "name"),
    ("bool.yaml", "dimension: 2\ncontacts:\n - {point: [yes, 0], normal: [0, 1]}\nexternal_wrench: [0, -1, 0]\n",
     "contacts[0].point"),
    ("binary.yaml", "dimension: 2\ncontacts:\n - {point: !!binary aGVsbG8=, normal: [0, 1]}\n"
                    "external_wrench: [0, -1, 0]\n", "contacts[0].point"),
    ("selfref.yaml", "&a {dimension: 2, contacts: [*a]}\n", "contacts[0].dimension"),  # a contact with grasp keys
    pytest.param("deep.json", "[" * 100000 + "]" * 100000, "file", marks=xf(
        "deeply nested JSON: io.read_grasp_data lets json's RecursionError through: 'internal error: "
        "RecursionError: maximum recursion depth exceeded while decoding a JSON array', exit 1")),
    pytest.param("bigint.json", '{"dimension": 2, "contacts": [{"point": [' + "9" * 5000 +
                 ', 0], "normal": [0, 1]}], "external_wrench": [0, -1, 0]}', "file", marks=xf(
                     "a 5000-digit integer: json raises ValueError (int max str digits), not caught by "
                     "io.read_grasp_data: 'internal error: ValueError: Exceeds the limit (4300 digits)', exit 1")),
    pytest.param("deep.yaml", "[" * 5000 + "]" * 5000, "file", marks=xf(
        "deeply nested YAML: RecursionError from yaml.safe_load (io.read_grasp_data catches only YAMLError), exit 1")),
    pytest.param("recursive.yaml", "dimension: 2\ncontacts:\n - {point: &p [0, *p], normal: [0, 1]}\n"
                 "external_wrench: [0, -1, 0]\n", "contacts[0].point", marks=xf(
                     "a YAML anchor that contains itself (&p [0, *p]): validation._contains_bool recurses "
                     "forever: 'internal error: RecursionError', exit 1")),
    pytest.param("recursive_ew.yaml", "dimension: 2\ncontacts:\n - {point: [0, 0], normal: [0, 1]}\n"
                 "external_wrench: &e [0, -1, *e]\n", "external_wrench", marks=xf(
                     "self-referencing YAML list for external_wrench: RecursionError in validation, exit 1")),
    pytest.param("intkey.yaml", "1: 2\n", "grasp", marks=xf(
        "a top-level integer key: message is 'quasigrasp: error: : keys must be strings, got 1' -- empty "
        "field name (validation.check_keys called with field '' by io.grasp_from_dict)")),
]


@pytest.mark.parametrize("name, content, field", FILE_BAD)
def test_analyze_bad_file(tmp_path, capsys, name, content, field):
    p = tmp_path / name if content is None else write(tmp_path, name, content)
    assert_bad_input(*run_cli(["analyze", p], capsys), field=field)


def test_analyze_yaml_anchors_ok(tmp_path, capsys):
    p = write(tmp_path, "a.yaml", "dimension: 2\ncontacts:\n - {point: &p [-1, 0], normal: &n [0, 1]}\n"
                                  " - {point: [1, 0], normal: *n}\nexternal_wrench: [0, -1, 0]\n")
    rc, out, _lines = run_cli(["analyze", p, "--json"], capsys)
    d = json.loads(out)
    assert rc == 0 and d["n_c"] == 2
    # the anchored normal is used by both contacts: the floor of BASE, carrying the unit weight evenly
    assert d["motion"]["status"] == "indeterminate" and d["motion"]["contact_forces"] == pytest.approx([0.5, 0.5])


@pytest.mark.parametrize(("args", "message"), [
    (["--engine", "x"], "Invalid value for '--engine': 'x' is not one of 'highs', 'fast', 'auto'."),
    (["--tie-break", "x"],
     "Invalid value for '--tie-break': 'x' is not one of 'auto', 'kinetic_energy', 'norm', 'lp'."),
    (["--bogus"], "No such option '--bogus'.")])
def test_analyze_bad_options(capsys, args, message):
    rc, out, lines = run_cli(["analyze", EXAMPLES / "box_on_floor.json", *args], capsys)
    assert_bad_input(rc, out, lines)
    assert lines == [f"quasigrasp: error: {message} (see 'quasigrasp analyze --help')"]


@pytest.mark.parametrize("tie", ["auto", "kinetic_energy", "norm", "lp"])
@pytest.mark.parametrize("engine", ["highs", "fast"])
def test_analyze_every_option_combination(capsys, tie, engine):
    rc, out, _lines = run_cli(["analyze", EXAMPLES / "box_on_floor.json", "--json", "--engine", engine,
                              "--tie-break", tie], capsys)
    d = json.loads(out)
    assert rc == 0 and d["n_c"] == 2
    _check_box_on_floor(d["motion"]["status"], d["motion"]["velocity_tie_break"], d["motion"]["object_velocity"],
                        d["motion"]["contact_forces"], tie)


def _check_box_on_floor(status, tie_break, velocity, forces, tie):  # type: ignore[no-untyped-def]
    """box_on_floor.json: a 2 x 1 box of mass 1 (with inertia) on a level floor. It may slide: indeterminate;
    vy = w = 0 are forced, vx is free and every tie-break but the LP's own vertex picks vx = 0 (b = 0); the
    contacts 2 apart carry the weight 9.81 evenly."""
    assert status == "indeterminate"
    assert tie_break == {"auto": "least_kinetic_energy", "kinetic_energy": "least_kinetic_energy",
                         "norm": "least_norm", "lp": "lp"}[tie]
    assert velocity[1:] == pytest.approx([0.0, 0.0], abs=1e-12)
    if tie != "lp":
        assert velocity[0] == pytest.approx(0.0, abs=1e-12)
    assert forces == pytest.approx([4.905, 4.905], abs=1e-9)


@xf("analyze g.json --tie-break kinetic_energy on an indeterminate grasp without inertia (BASE: two floor contacts, "
    "external_wrench): motion/velocity.py predict_motion raises a plain ValueError 'tie_break: kinetic_energy needs "
    "gravity with mass and inertia' that cli.main does not treat as bad input: 'quasigrasp: internal error: "
    "ValueError ...', exit 1")
def test_analyze_kinetic_energy_without_inertia(tmp_path, capsys):
    p = write(tmp_path, "g.json", BASE)
    assert_bad_input(*run_cli(["analyze", p, "--tie-break", "kinetic_energy"], capsys), field="tie_break")


# ---------------------------------------------------------------- hypothesis: junk grasp files
KEYS = ["dimension", "contacts", "point", "normal", "external_wrench", "gravity", "mass", "center_of_mass",
        "acceleration", "inertia", "hand_velocity", "jacobian", "joint_velocity", "wrench_matrix",
        "hand_normal_velocity", "reference_point", "name", "hand", "fingers", "finger", "link", "x"]
# numbers kept moderate (huge finite numbers and float dimensions are known violations, tested above)
SCALARS = (st.none() | st.booleans() | st.integers(-5, 5) | st.text(max_size=3)
           | st.floats(-1e3, 1e3, allow_nan=False).filter(lambda x: x != int(x)))
JUNK = st.recursive(SCALARS, lambda kids: st.lists(kids, max_size=4)
                    | st.dictionaries(st.sampled_from(KEYS), kids, max_size=4), max_leaves=20)
NUM = st.integers(-3, 3) | st.floats(-10, 10, allow_nan=False)


@st.composite
def near_valid(draw):
    """A valid grasp with one field replaced by junk (or deleted, or a key added)."""
    d = copy.deepcopy(draw(st.sampled_from([BASE, GOOD, json.loads((EXAMPLES / "box_on_floor.json").read_text()),
                                            json.loads((EXAMPLES / "finger_pushes_box.json").read_text())])))
    paths = []

    def walk(o, path):
        if isinstance(o, dict):
            for k, v in o.items():
                paths.append((*path, k))
                walk(v, (*path, k))
        elif isinstance(o, list):
            for i, v in enumerate(o):
                paths.append((*path, i))
                walk(v, (*path, i))
    walk(d, ())
    path = draw(st.sampled_from(paths))
    parent = d
    for k in path[:-1]:
        parent = parent[k]
    action = draw(st.sampled_from(["junk", "delete", "number", "add"]))
    if action == "delete":
        del parent[path[-1]]
    elif action == "number":
        parent[path[-1]] = draw(NUM)
    elif action == "add" and isinstance(parent, dict):
        parent[draw(st.sampled_from(KEYS))] = draw(JUNK)
    else:
        if path[-1] == "dimension":
            parent[path[-1]] = draw(st.integers(-1, 4) | st.text(max_size=2) | st.none())
        else:
            parent[path[-1]] = draw(JUNK)
    return d


@settings(max_examples=120, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(data=st.one_of(JUNK, near_valid()))
def test_fuzz_analyze_grasp_file(tmp_path_factory, capsys, data):
    p = tmp_path_factory.mktemp("fz") / "g.json"
    p.write_text(json.dumps(data), encoding="utf-8")
    assert_contract(*run_cli(["analyze", p, "--json"], capsys))


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(data=st.one_of(JUNK, near_valid()))
def test_fuzz_api_from_dict(data):
    try:
        g = qg.Grasp.from_dict(data)
    except GraspInputError as exc:
        assert str(exc).split(":")[0].strip(), str(exc)
        return
    qg.analyze(g).to_dict()


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(records=st.lists(st.one_of(JUNK, near_valid()), max_size=5), pos=st.integers(0, 5))
def test_fuzz_batch_keeps_good_records(tmp_path_factory, capsys, records, pos):
    records = list(records)
    pos = min(pos, len(records))
    records.insert(pos, GOOD)
    if isinstance(records[0], list):  # a first line that is a JSON array: known violation, tested below
        records.insert(0, GOOD)
        pos += 1
    p = tmp_path_factory.mktemp("fzb") / "b.jsonl"
    p.write_text("\n".join(json.dumps(r) for r in records) + "\n", encoding="utf-8")
    rc, out, lines = run_cli(["batch", p], capsys)
    assert rc in (0, 2), lines
    results = [json.loads(x) for x in out.splitlines()]
    assert len(results) == len(records)
    assert results[pos]["ok"] is True


# ------------------------------------------------------------------------------------ batch
def _batch_results(out):
    return [json.loads(x) for x in out.splitlines()]


GOOD_LINE = json.dumps(GOOD)
UNKNOWN_X = ("x: unknown key (allowed: contacts, description, dimension, external_wrench, gravity, hand, "
             "joint_velocity, mu, name, object, reference_point)")


@pytest.mark.parametrize("fast", [False, True])
def test_batch_mixed_jsonl(tmp_path, capsys, fast):
    text = GOOD_LINE + "\n\n  \n" + '{"x":1}\n5\n"s"\nnull\n[1,2]\n' + GOOD_LINE + "\n"
    p = write(tmp_path, "b.jsonl", text)
    rc, out, lines = run_cli(["batch", p] + (["--fast"] if fast else []), capsys)
    res = _batch_results(out)
    assert rc == 2 and [r["ok"] for r in res] == [True, False, False, False, False, False, True]
    assert [r["error"] for r in res[1:6]] == [UNKNOWN_X,
                                              "grasp: expected a JSON object, got int",
                                              "grasp: expected a JSON object, got str",
                                              "grasp: expected a JSON object, got NoneType",
                                              "grasp: expected a JSON object, got list"]
    # GOOD: one contact pushing +x, no load: at rest, free to move every other way
    assert [r["motion"]["status"] for r in (res[0], res[6])] == ["indeterminate"] * 2
    assert lines == ["quasigrasp: 5 of 7 records had errors"]


@pytest.mark.parametrize("fast", [False, True])
def test_batch_json_list_and_stdin(tmp_path, capsys, fast):
    text = "[" + GOOD_LINE + ', 5, null, "s", {"x": 1}, ' + GOOD_LINE + "]"
    extra = ["--fast"] if fast else []
    for args, stdin in ((["batch", write(tmp_path, "b.json", text)], None), (["batch", "-"], text)):
        rc, out, lines = run_cli(args + extra, capsys, stdin=stdin)
        res = _batch_results(out)
        assert rc == 2 and [r["ok"] for r in res] == [True, False, False, False, False, True]
        assert [r["error"] for r in res[1:5]] == ["grasp: expected a JSON object, got int",
                                                  "grasp: expected a JSON object, got NoneType",
                                                  "grasp: expected a JSON object, got str",
                                                  UNKNOWN_X]
        assert lines == ["quasigrasp: 4 of 6 records had errors"]


def test_batch_nan_and_empty(tmp_path, capsys):
    p = write(tmp_path, "b.jsonl", '{"wrench_matrix": [[NaN],[0],[0]], "external_wrench": [0,0,0]}\n' + GOOD_LINE)
    rc, out, _ = run_cli(["batch", p], capsys)
    res = _batch_results(out)
    assert rc == 2 and [r["ok"] for r in res] == [False, True]
    assert res[0]["error"] == "line: 1: non-finite number NaN is not allowed"
    rc, out, lines = run_cli(["batch", write(tmp_path, "e.jsonl", "\n\n")], capsys)
    assert rc == 0 and out == "" and lines == []


@xf("batch.read_json_lines (at 989a005): a line with a NaN/Infinity constant was refused as 'line: non-finite "
    "number NaN is not allowed', without the line number every other unreadable line gets ('line: 2: malformed "
    "JSON at column 1: ...'): batch._reject raised GraspInputError('line', ...) without the lineno")
def test_batch_non_finite_constant_names_its_line(tmp_path, capsys):
    nan_line = '{"wrench_matrix": [[NaN],[0],[0]], "external_wrench": [0,0,0]}'
    p = write(tmp_path, "b.jsonl", GOOD_LINE + "\n" + nan_line + "\n")
    rc, out, _ = run_cli(["batch", p], capsys)
    res = _batch_results(out)
    assert rc == 2 and [r["ok"] for r in res] == [True, False]
    assert res[1]["error"] == "line: 2: non-finite number NaN is not allowed", res[1]["error"]


@pytest.mark.parametrize("args", [["--only", "nope"], ["--engine", "x"]])
def test_batch_bad_options(tmp_path, capsys, args):
    rc, out, lines = run_cli(["batch", write(tmp_path, "b.jsonl", GOOD_LINE), *args], capsys)
    assert_bad_input(rc, out, lines)
    assert lines[0].startswith(f"quasigrasp: error: Invalid value for '{args[0]}': '{args[1]}' is not one of "), lines


def test_batch_missing_file_and_malformed_list(tmp_path, capsys):
    assert_bad_input(*run_cli(["batch", tmp_path / "nope.jsonl"], capsys), field="file")
    assert_bad_input(*run_cli(["batch", write(tmp_path, "b.json", "  [")], capsys), field="file")


BATCH_LOSES = [
    pytest.param("deep_line", "[" * 100000 + "]" * 100000 + "\n", False, marks=xf(
        "a deeply nested line: batch.read_json_lines lets RecursionError through; the whole batch is lost "
        "('internal error: RecursionError', exit 1, no output)")),
    pytest.param("deep_obj_fast", '{"a":' * 50000 + "1" + "}" * 50000 + "\n", True, marks=xf(
        "deeply nested object line (--fast): RecursionError from read_json_lines, whole batch lost")),
    pytest.param("bigint_line", '{"wrench_matrix": [[' + "9" * 5000 + '],[0],[0]], "external_wrench": [0,0,0]}\n',
                 False, marks=xf("a 5000-digit integer: json's ValueError escapes batch.read_json_lines; "
                                 "whole batch lost ('internal error: ValueError: Exceeds the limit', exit 1)")),
    pytest.param("dim_float", json.dumps(_with(dimension=2.0)) + "\n", False, marks=xf(
        "dimension 2.0: TypeError from io.grasp_from_dict is not caught by batch.analyze_records "
        "(catches RuntimeError/ValueError/ArithmeticError/LinAlgError only): whole batch lost, exit 1")),
    pytest.param("dim_float_fast", json.dumps(_with(dimension=2.0)) + "\n", True, marks=xf(
        "dimension 2.0 with --fast: TypeError escapes batch.analyze_records_fast: whole batch lost, exit 1")),
    pytest.param("points_1e308_fast", json.dumps(_with(contacts=[{"point": [1e308, 0], "normal": [0, 1]},
                                                                 {"point": [-1e308, 0], "normal": [0, 1]}])) + "\n",
                 True, marks=xf("huge points with --fast: the numba motion kernel raises SystemError "
                                "('CPUDispatcher(...motion_kernel) returned a result with an exception set'); "
                                "analyze_records_fast has no per-group guard: whole batch lost, exit 1")),
]


@pytest.mark.parametrize("name, bad, fast", BATCH_LOSES)
def test_batch_keeps_good_records(tmp_path, capsys, name, bad, fast):
    p = write(tmp_path, "b.jsonl", GOOD_LINE + "\n" + bad + GOOD_LINE + "\n")
    rc, out, lines = run_cli(["batch", p] + (["--fast"] if fast else []), capsys)
    assert rc == 2, lines
    assert [r["ok"] for r in _batch_results(out)] == [True, False, True]


@xf("a JSON-lines file whose FIRST record is a JSON array (e.g. the line '[1, 2]') is taken for a JSON-list "
    "document (commands/batch.py looks at the first character only): 'quasigrasp: error: file: ...: malformed "
    "JSON list at line 2: Extra data', exit 2 and every good record is lost")
def test_batch_first_line_array(tmp_path, capsys):
    p = write(tmp_path, "b.jsonl", "[1, 2]\n" + GOOD_LINE + "\n")
    rc, out, _lines = run_cli(["batch", p], capsys)
    assert rc == 2 and [r["ok"] for r in _batch_results(out)] == [False, True]


@xf("a deeply nested JSON list file: commands/batch.py json.loads raises RecursionError: whole batch lost, exit 1")
def test_batch_deep_list(tmp_path, capsys):
    p = write(tmp_path, "b.json", "[" + GOOD_LINE + ", " + "[" * 100000 + "]" * 100000 + "]")
    rc, out, _lines = run_cli(["batch", p], capsys)
    assert rc == 2 and [r["ok"] for r in _batch_results(out)] == [True, False]


@xf("invalid UTF-8 in one line: commands/batch.py opens with encoding='utf-8' and the UnicodeDecodeError "
    "kills the whole batch ('internal error: UnicodeDecodeError', exit 1, no output)")
def test_batch_bad_utf8_line(tmp_path, capsys):
    p = write(tmp_path, "b.jsonl", GOOD_LINE.encode() + b"\n\xff\xfe garbage\n" + GOOD_LINE.encode() + b"\n")
    rc, out, _lines = run_cli(["batch", p], capsys)
    assert rc == 2 and [r["ok"] for r in _batch_results(out)] == [True, False, True]


def test_batch_huge_numbers_full_path_keeps_others(tmp_path, capsys):
    bad = json.dumps({"wrench_matrix": [[1e308], [1e308], [1e308]], "external_wrench": [1e308, 0, 0]})
    p = write(tmp_path, "b.jsonl", bad + "\n" + GOOD_LINE + "\n" + '{"wrench_matrix": [[1e999],[0],[0]], '
              '"external_wrench": [0,0,0]}\n')
    rc, out, _ = run_cli(["batch", p], capsys)
    res = _batch_results(out)
    assert rc == 2 and [r["ok"] for r in res] == [False, True, False]
    assert res[0]["error"] == "wrench_matrix: contains a number of magnitude above 1e+150"
    assert res[2]["error"] == "wrench_matrix: contains a non-finite number (nan or inf)"  # 1e999 reads as inf


# ------------------------------------------------------------------------------------- plot
@pytest.mark.parametrize("out", ["x.jpg", "x", ".png"])
def test_plot_bad_suffix(tmp_path, capsys, out):
    assert_bad_input(*run_cli(["plot", EXAMPLES / "figure5_v_groove.json", "-o", tmp_path / out], capsys),
                     field="-o")


def test_plot_bad_paths(tmp_path, capsys):
    g = EXAMPLES / "figure5_v_groove.json"
    assert_bad_input(*run_cli(["plot", g, "-o", "/nonexistent/dir/x.png"], capsys), field="-o")
    assert_bad_input(*run_cli(["plot", g, "-o", "/proc/x.png"], capsys), field="-o")  # unwritable (even as root)
    (tmp_path / "d.png").mkdir()
    assert_bad_input(*run_cli(["plot", g, "-o", tmp_path / "d.png"], capsys))
    assert_bad_input(*run_cli(["plot", g], capsys))
    assert_bad_input(*run_cli(["plot", g, "-o", tmp_path / "a.png", "--dpi", "0"], capsys))
    assert_bad_input(*run_cli(["plot", tmp_path / "none.json", "-o", tmp_path / "a.png"], capsys), field="file")


# --------------------------------------------------------------------------------- simulate
SCENE_DATA = json.loads(SCENE.read_text())
SCENE_DATA["steps"] = 3


def _mut(path, value=None, delete=False):
    s = copy.deepcopy(SCENE_DATA)
    o = s
    for k in path[:-1]:
        o = o[k]
    if delete:
        del o[path[-1]]
    else:
        o[path[-1]] = value
    return s


def _wps(*wps):
    return [{"time": t, "joint_angles": a} for t, a in wps]


SCENE_BAD = [
    (["object", "vertices"], "x", "object.vertices"),
    (["object", "vertices"], [[0, 0], [1, 0]], "object.vertices"),
    (["object", "vertices"], [[0, 0], [2, 0], [1, 0.2], [2, 2], [0, 2]], "object.vertices"),
    (["object", "vertices"], [[0, 0], [1, 1], [1, 0], [0, 1]], "object.vertices"),
    (["object", "vertices"], [[1, 0], [-0.8, 0.6], [0.3, -0.95], [0.3, 0.95], [-0.8, -0.6]], "object.vertices"),
    (["object", "vertices"], [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "object.vertices"),
    (["object", "vertices"], [[NAN, 0], [1, 0], [0, 1]], "object.vertices"),
    (["object", "center_of_mass"], [5, 5], "object.center_of_mass"),
    (["object", "center_of_mass"], "x", "object.center_of_mass"),
    (["object", "mass"], -1, "object.mass"),
    (["object", "mass"], NAN, "object.mass"),
    (["object", "mass"], "1", "object.mass"),
    (["object", "inertia"], -1, "object.inertia"),
    (["object", "pose"], [0, 0], "object.pose"),
    (["object", "pose"], [0, 0, NAN], "object.pose"),
    (["object", "colour"], "red", "object.colour"),
    (["object"], [], "object"),
    (["gravity"], [0, 0, -9.81], "gravity"),
    (["gravity"], "down", "gravity"),
    (["hand", "palm", "segment"], [[0, 0], [0, 0]], "hand.palm.end"),
    (["hand", "palm", "segment"], [[0, 0]], "hand.palm.segment"),
    (["hand", "palm", "thickness"], -0.2, "hand.palm.thickness"),
    (["hand", "palm", "thickness"], 0, "hand.palm.thickness"),
    (["hand", "palm", "twist"], [1, 2], "hand.palm.twist"),
    (["hand", "palm", "vertices"], [[0, 0], [1, 0], [0, 1]], "hand.palm"),
    (["hand", "palm"], {}, "hand.palm"),
    (["hand", "palm"], {"vertices": [[0, 0], [2, 0], [1, 0.2], [2, 2], [0, 2]]}, "hand.palm.vertices"),
    (["hand", "palm"], "flat", "hand.palm"),
    (["hand", "palm", "color"], 1, "hand.palm.color"),
    (["hand", "fingers"], None, "hand.fingers"),
    (["hand", "fingers"], {}, "hand.fingers"),
    (["hand", "fingers", 0, "link_lengths"], [-5.5], "hand.fingers[0].link_lengths"),
    (["hand", "fingers", 0, "link_lengths"], [0], "hand.fingers[0].link_lengths"),
    (["hand", "fingers", 0, "link_lengths"], [], "hand.fingers[0].link_lengths"),
    (["hand", "fingers", 0, "link_lengths"], [[5.5]], "hand.fingers[0].link_lengths"),
    (["hand", "fingers", 0, "fingertip_radius"], -0.1, "hand.fingers[0].fingertip_radius"),
    (["hand", "fingers", 0, "fingertip_radius"], NAN, "hand.fingers[0].fingertip_radius"),
    (["hand", "fingers", 0, "base_pose"], [0.6, 6.0], "hand.fingers[0].base_pose"),
    (["hand", "fingers", 0, "joints"], 1, "hand.fingers[0].joints"),
    (["hand", "wrist"], 1, "hand.wrist"),
    (["hand"], {"palm": None, "fingers": []}, "hand"),
    (["trajectory"], [], "trajectory"),
    (["trajectory"], _wps((0, [0])), "trajectory"),
    (["trajectory"], _wps((1, [0]), (0, [-0.2])), "trajectory[1].time"),
    (["trajectory"], _wps((0, [0]), (0, [-0.2])), "trajectory[1].time"),
    (["trajectory"], _wps((0, [0, 1]), (1, [-0.2])), "trajectory[0].joint_angles"),
    (["trajectory"], _wps((0, []), (1, [])), "trajectory[0].joint_angles"),
    (["trajectory"], _wps(("0", [0]), (1, [-0.2])), "trajectory[0].time"),
    (["trajectory"], _wps((NAN, [0]), (1, [-0.2])), "trajectory[0].time"),
    (["trajectory"], _wps((0, [NAN]), (1, [-0.2])), "trajectory[0].joint_angles"),
    (["trajectory"], [{"time": 0, "joint_angles": [0], "v": 1}, {"time": 1, "joint_angles": [0]}], "trajectory[0].v"),
    (["trajectory"], [[0, [0]], [1, [-0.2]]], "trajectory[0]"),
    (["trajectory"], {"time": 0}, "trajectory"),
    (["steps"], 0, "steps"),
    (["steps"], 3.0, "steps"),
    (["steps"], "3", "steps"),
    (["steps"], True, "steps"),
    (["step_size"], 0.1, "steps"),
    (["contact_tolerance"], -1, "contact_tolerance"),
    (["contact_tolerance"], "1e-6", "contact_tolerance"),
    (["colour"], 1, "colour"),
    (["name"], 1, "name"),
    (["description"], 1, "description"),
]


@pytest.mark.parametrize("path, value, field", SCENE_BAD, ids=[f"{'.'.join(map(str, p))}={v!r}"[:60]
                                                               for p, v, _ in SCENE_BAD])
def test_simulate_rejects_bad_scene(tmp_path, capsys, path, value, field):
    p = write(tmp_path, "s.json", _mut(path, value))
    assert_bad_input(*run_cli(["simulate", p, "--json"], capsys), field=field)


@pytest.mark.parametrize("key", ["object", "hand", "trajectory"])
def test_simulate_missing_required(tmp_path, capsys, key):
    assert_bad_input(*run_cli(["simulate", write(tmp_path, "s.json", _mut([key], delete=True))], capsys), field=key)


def test_simulate_step_size_negative_and_options(tmp_path, capsys):
    s = _mut(["step_size"], -0.1)
    del s["steps"]
    assert_bad_input(*run_cli(["simulate", write(tmp_path, "s.json", s)], capsys), field="step_size")
    assert_bad_input(*run_cli(["simulate", SCENE, "--steps", "0"], capsys))
    assert_bad_input(*run_cli(["simulate", SCENE, "--steps", "x"], capsys))
    assert_bad_input(*run_cli(["simulate", tmp_path / "none.json"], capsys))
    assert_bad_input(*run_cli(["simulate", write(tmp_path, "b.json", "{")], capsys))
    assert_bad_input(*run_cli(["simulate", EXAMPLES / "box_on_floor.json"], capsys), field="dimension")
    assert_bad_input(*run_cli(["simulate", SCENE, "--steps", "2", "--gif", tmp_path / "x.png"], capsys))
    assert_bad_input(*run_cli(["simulate", SCENE, "--steps", "2", "--gif", "/nonexistent/x.gif"], capsys))


def test_simulate_clockwise_vertices_ok(tmp_path, capsys):
    p = write(tmp_path, "s.json", _mut(["object", "vertices"], [[-0.5, 1], [0.5, 1], [0.5, 0], [-0.5, 0]]))
    rc, out, _ = run_cli(["simulate", p, "--json"], capsys)
    assert rc == 0 and json.loads(out)["outcome"] == "completed"


SCENE_VIOLATIONS = [
    pytest.param(["trajectory"], _wps((-1e308, [0]), (1e308, [-0.2])), "trajectory[0].time", marks=xf(
        "waypoint times -1e308 and 1e308: the duration overflows to inf in scene.scene_from_dict (RuntimeWarning) "
        "and simulate fails with 'internal error: ValueError: cannot convert float NaN to integer', exit 1")),
    pytest.param(["trajectory"], _wps((0, [0]), (1, [1e300])), "trajectory[1].joint_angles", marks=xf(
        "joint angle 1e300: refused as 'pose: contains a non-finite number' -- names 'pose', not the "
        "waypoint's joint_angles field (raised inside the simulation, not by scene validation)")),
    pytest.param(["hand", "palm", "twist"], [1e308, 0, 0], "hand.palm.twist", marks=xf(
        "palm twist [1e308, 0, 0]: refused as 'vertices: vertices 0 and 1 coincide' -- wrong field "
        "(the palm pose overflows when integrated in Scene.palm_at)")),
    pytest.param(["object", "vertices"], [[-1e308, 0], [1e308, 0], [1e308, 1e308], [-1e308, 1e308]],
                 "object.vertices", marks=xf(
                     "huge finite vertices: several RuntimeWarning lines (overflow) on stderr before the error, "
                     "and ConvexPolygon says 'vertices 0 and 1 coincide' though they do not")),
]


@pytest.mark.parametrize("path, value, field", SCENE_VIOLATIONS)
def test_simulate_scene_violations(tmp_path, capsys, path, value, field):
    p = write(tmp_path, "s.json", _mut(path, value))
    assert_bad_input(*run_cli(["simulate", p, "--json"], capsys), field=field)


@xf("a 1e-300 s trajectory (theta_dot ~ 6e299): the run ends 'completed' with final pose [0, 0, 0] after "
    "RuntimeWarnings (overflow, invalid value in motion/velocity.py, least_norm.py) -- a wrong answer: the "
    "quasi-static result must not depend on the time scale (final x = -5.5 sin 0.2 with 1 s)")
def test_simulate_tiny_duration_not_wrong(tmp_path, capsys):
    p = write(tmp_path, "s.json", _mut(["trajectory"], _wps((0, [0]), (1e-300, [-0.2]))))
    rc, out, lines = run_cli(["simulate", p, "--json"], capsys)
    # refused up front, naming the waypoint (no run, no wrong answer)
    assert_bad_input(rc, out, lines, field="trajectory[1].time")
    assert lines == ["quasigrasp: error: trajectory[1].time: is only 1e-300 after the previous waypoint (at least "
                     "1e-9 of the time scale is needed)"]


@pytest.mark.parametrize("content, field", [
    pytest.param("42", "scene", marks=xf("scene file '42': message 'quasigrasp: error: : expected an object, got int'"
                                         " -- empty field name (scene.scene_from_dict calls check_keys with '')")),
    pytest.param("[" * 100000 + "]" * 100000, None, marks=xf(
        "deeply nested scene file: scene.load_scene lets RecursionError through: 'internal error', exit 1")),
    pytest.param(b"\xff\xfe{", None, marks=xf(
        "scene file with invalid UTF-8: scene.load_scene catches OSError only; 'internal error: "
        "UnicodeDecodeError', exit 1")),
])
def test_simulate_bad_scene_file(tmp_path, capsys, content, field):
    assert_bad_input(*run_cli(["simulate", write(tmp_path, "s.json", content)], capsys), field=field)


@xf("simulate --gif /proc/x.gif (directory exists, not writable): 'internal error: FileNotFoundError', exit 1 "
    "(plotting.animate.write_gif does not turn the OSError into a GraspInputError)")
def test_simulate_gif_unwritable(capsys):
    assert_bad_input(*run_cli(["simulate", SCENE, "--steps", "2", "--gif", "/proc/x.gif"], capsys))


@xf("simulate --gif x.png: the error names 'path' (write_gif's parameter), not the option '--gif', and is only "
    "raised after the whole simulation has run")
def test_simulate_gif_error_names_option(tmp_path, capsys):
    assert_bad_input(*run_cli(["simulate", SCENE, "--steps", "2", "--gif", tmp_path / "x.png"], capsys),
                     field="--gif")


# ------------------------------------------------------------------------------ study, bench
@pytest.mark.parametrize("args", [["--objects", "0"], ["--steps", "0"], ["--seed", "-1"], ["--tilt", "2"],
                                  ["--tilt", "inf"], ["--objects", "x"], ["--bogus"],
                                  pytest.param(["--tilt", "nan"], marks=xf(
                                      "study --tilt nan passes click.FloatRange(0, 1) (NaN compares false) and "
                                      "fails in the draw: 'internal error: OverflowError: high - low range "
                                      "exceeds valid bounds', exit 1"))])
def test_study_bad_options(capsys, args):
    rc, out, lines = run_cli(["study", *args], capsys)
    assert_bad_input(rc, out, lines)
    assert f"'{args[0]}'" in lines[0], lines  # the option is named (--tilt nan too)


@xf("study --tilt nan was refused as 'quasigrasp: error: max_tilt: must be a number in [0, 1] (radians), got nan': "
    "it named run_study's parameter max_tilt, not the option --tilt (every other bad --tilt gets click's "
    "\"Invalid value for '--tilt': ...\"); click.FloatRange lets NaN through and the draw refused it")
def test_study_nan_tilt_names_the_option(capsys):
    rc, out, lines = run_cli(["study", "--tilt", "nan"], capsys)
    assert_bad_input(rc, out, lines)
    assert lines[0].startswith("quasigrasp: error: Invalid value for '--tilt': nan "), lines
    # the Python API keeps naming its own parameter
    with pytest.raises(GraspInputError) as info:
        qg_study.run_study(1, 1, max_tilt=NAN)
    assert info.value.field == "max_tilt"


@pytest.mark.parametrize("args", [["--quick", "--per-nc", "0"], ["--per-nc", "-5"], ["--seed", "x"],
                                  ["--quick", "--per-nc", "x"]])
def test_bench_bad_options(capsys, args):
    rc, out, lines = run_cli(["bench", *args], capsys)
    assert_bad_input(rc, out, lines)
    assert lines[0].startswith(f"quasigrasp: error: Invalid value for '{args[-2]}': "), lines  # names the option


@xf("bench --plot /nonexistent/x.png: the path is not checked first; after the whole experiment runs, "
    "'internal error: FileNotFoundError' and exit 1 (commands/bench.py -> experiment.write_plot), with the table "
    "already on stdout")
def test_bench_bad_plot_path(capsys):
    assert_bad_input(*run_cli(["bench", "--quick", "--per-nc", "1", "--plot", "/nonexistent/x.png"], capsys),
                     field="--plot")


def test_paper_and_unknown_commands(capsys):
    assert_bad_input(*run_cli(["paper", "--bogus"], capsys))
    assert_bad_input(*run_cli(["nonexistent"], capsys))


# ------------------------------------------------------------------------------- Python API
G2 = qg.Grasp.planar([[-1, 0], [1, 0]], [[0, 1], [0, 1]], external_wrench=[0, -1, 0])
W1 = np.array([[[0, -1, -1, 1], [1, 0, 0, 0], [0, -1, 1, 0.4]]], dtype=float)
G1 = [[0, -1, 0]]
P = qg.Grasp.planar
E = [0, 0, 0]

API_BAD = [
    ("planar_pts_str", lambda: P("ab", [[0, 1]], external_wrench=E), "contacts.point"),
    ("planar_pts_none", lambda: P(None, [[0, 1]], external_wrench=E), "contacts.point"),
    ("planar_pts_1d", lambda: P([0, 0], [0, 1], external_wrench=E), "contacts.point"),
    ("planar_nrm_rows", lambda: P([[0, 0], [1, 0]], [[0, 1]], external_wrench=E), "contacts.normal"),
    ("planar_nrm_zero", lambda: P([[0, 0]], [[0, 0]], external_wrench=E), "contacts[0].normal"),
    ("planar_ew_nan", lambda: P([[0, 0]], [[0, 1]], external_wrench=[NAN, 0, 0]), "external_wrench"),
    ("planar_no_load", lambda: P([[0, 0]], [[0, 1]]), "external_wrench"),
    ("planar_grav_dict", lambda: P([[0, 0]], [[0, 1]], gravity={"mass": 1}), "gravity"),
    ("planar_grav_3d", lambda: P([[0, 0]], [[0, 1]], gravity=qg.Gravity(1, [0, 0, 0], [0, 0, -1])),
     "gravity.center_of_mass"),
    ("planar_hv", lambda: P([[0, 0]], [[0, 1]], external_wrench=E, hand_velocity=[1, 2, 3]), "contacts.hand_velocity"),
    ("planar_hnv", lambda: P([[0, 0]], [[0, 1]], external_wrench=E, hand_normal_velocity=[1, 2]),
     "hand_normal_velocity"),
    ("planar_ref", lambda: P([[0, 0]], [[0, 1]], external_wrench=E, reference_point=[NAN, 0]), "reference_point"),
    ("planar_complex", lambda: P([[0j, 0]], [[0, 1]], external_wrench=E), "contacts.point"),
    ("spatial_2d", lambda: qg.Grasp.spatial([[0, 0]], [[0, 1]], external_wrench=[0] * 6), "contacts.point"),
    ("gravity_mass0", lambda: qg.Gravity(0, [0, 0], [0, -1]), "gravity.mass"),
    ("gravity_com4", lambda: qg.Gravity(1, [0, 0, 0, 0], [0, -1]), "gravity.center_of_mass"),
    ("gravity_inertia_nan", lambda: qg.Gravity(1, [0, 0], [0, -1], inertia=NAN), "gravity.inertia"),
    ("gravity_inertia_3d_zero", lambda: qg.Gravity(1, [0, 0, 1], [0, 0, -1], inertia=np.zeros((3, 3))),
     "gravity.inertia"),
    ("gravity_inertia_3d_str", lambda: qg.Gravity(1, [0, 0, 1], [0, 0, -1], inertia="x"), "gravity.inertia"),
    ("fm_1d", lambda: qg.Grasp.from_matrices([1, 0, 0], E), "wrench_matrix"),
    ("fm_4rows", lambda: qg.Grasp.from_matrices([[1], [0], [0], [0]], [0, 0, 0, 0]), "wrench_matrix"),
    ("fm_hnv", lambda: qg.Grasp.from_matrices([[1], [0], [0]], E, [1, 2]), "hand_normal_velocity"),
    ("fm_ragged", lambda: qg.Grasp.from_matrices([[1, 2], [0], [0]], E), "wrench_matrix"),
    ("fm_none", lambda: qg.Grasp.from_matrices(None, E), "wrench_matrix"),
    ("fd_none", lambda: qg.Grasp.from_dict(None), "grasp"),
    ("fd_tuple", lambda: qg.Grasp.from_dict({"dimension": 2, "contacts": ({"point": [0, 0], "normal": [0, 1]},),
                                             "external_wrench": E}), "contacts"),
    ("fc_norm_str", lambda: qg.form_closure(G2, normalization="x"), "normalization"),
    ("fc_norm_cols", lambda: qg.form_closure(G2, normalization=([[1]], [1])), "normalization.A"),
    ("fc_norm_h_pos", lambda: qg.form_closure(G2, normalization=(np.eye(2), np.ones(2))), "normalization.h"),
    ("fc_norm_h_nan", lambda: qg.form_closure(G2, normalization=([[1, 1]], [NAN])), "normalization.h"),
    ("sfc_norm_pair", lambda: qg.strong_force_closure(G2, normalization=(np.eye(2),)), "normalization"),
    ("sfc_norm_str", lambda: qg.strong_force_closure(G2, normalization=("a", "b")), "normalization.A"),
    ("fc_not_grasp", lambda: qg.form_closure("x"), "grasp"),
    ("pm_not_grasp", lambda: qg.predict_motion(None), "grasp"),
    ("cm_not_grasp", lambda: qg.classical_motion("x"), "grasp"),
    ("an_not_grasp", lambda: qg.analyze(3), "grasp"),
    ("poly_2", lambda: ConvexPolygon([[0, 0], [1, 0]]), "vertices"),
    ("poly_str", lambda: ConvexPolygon("abc"), "vertices"),
    ("poly_nan", lambda: ConvexPolygon([[NAN, 0], [1, 0], [0, 1]]), "vertices"),
    ("poly_nonconvex", lambda: ConvexPolygon([[0, 0], [2, 0], [1, 0.2], [2, 2], [0, 2]]), "vertices"),
    ("poly_com", lambda: ConvexPolygon([[0, 0], [1, 0], [0, 1]], center_of_mass=[0, 0, 0]), "center_of_mass"),
    ("poly_pose", lambda: ConvexPolygon([[0, 0], [1, 0], [0, 1]]).transformed([0, 0]), "pose"),
    ("finger_ll_neg", lambda: Finger((0, 0, 0), [-1]), "link_lengths"),
    ("finger_ll_str", lambda: Finger((0, 0, 0), "ab"), "link_lengths"),
    ("finger_bp", lambda: Finger((0, 0), [1]), "base_pose"),
    ("finger_r_nan", lambda: Finger((0, 0, 0), [1], NAN), "fingertip_radius"),
    ("finger_r_none", lambda: Finger((0, 0, 0), [1], None), "fingertip_radius"),
    ("finger_theta_len", lambda: Finger((0, 0, 0), [1, 1]).joint_positions([0]), "theta"),
]


@pytest.mark.parametrize("name, fn, field", API_BAD, ids=[c[0] for c in API_BAD])
def test_api_rejects_bad_input(name, fn, field):
    api_bad(fn, field)


API_VIOLATIONS = [
    pytest.param(lambda: qg.Grasp.from_dict(_with(dimension=2.0)), "dimension", id="from_dict_dim_float", marks=xf(
        "Grasp.from_dict(dimension=2.0): TypeError 'expected a sequence of integers or a single integer' "
        "(np.zeros(dim) in io.grasp_from_dict)")),
    pytest.param(lambda: qg.predict_motion(P([[1e308, 0], [-1e308, 0]], [[0, 1], [0, 1]], external_wrench=[0, -1, 0])),
                 "contacts.point", id="planar_huge_points", marks=xf(
                     "predict_motion on points +-1e308: numpy LinAlgError 'Matrix is not positive definite'")),
    pytest.param(lambda: qg.form_closure(qg.Grasp.from_matrices([[1e308], [1e308], [1e308]], [1e308, 0, 0])),
                 "wrench_matrix", id="fc_huge_matrix", marks=xf(
                     "form_closure on W = 1e308: RuntimeError 'form-closure LP: solver returned error HiGHS model "
                     "status Empty' (also predict_motion, strong_force_closure)")),
    pytest.param(lambda: qg.form_closure(G2, normalization=Normalization("a", "b")), "normalization.A",
                 id="fc_Normalization_obj", marks=xf(
                     "Normalization('a', 'b') is accepted by its constructor; form_closure then raises "
                     "AttributeError: 'str' object has no attribute 'shape'")),
    pytest.param(lambda: qg.predict_motion(P([[0, 0]], [[0, 1]], external_wrench=E, tolerances="x")), "tolerances",
                 id="tolerances_str", marks=xf(
                     "Grasp.planar(..., tolerances='x') is accepted; predict_motion raises AttributeError: "
                     "'str' object has no attribute 'feasibility'")),
    pytest.param(lambda: qg.classical_motion(G2, max_contacts="3"), "max_contacts", id="cm_maxc_str", marks=xf(
        "classical_motion(max_contacts='3'): TypeError \"'>' not supported between instances of 'int' and 'str'\"")),
    pytest.param(lambda: qg.classical_motion(G2, max_contacts=None), "max_contacts", id="cm_maxc_none", marks=xf(
        "classical_motion(max_contacts=None): TypeError from the comparison n_c > max_contacts")),
    pytest.param(lambda: qg.classical_motion(G2, max_contacts=NAN), "max_contacts", id="cm_maxc_nan", marks=xf(
        "classical_motion(max_contacts=nan) (also 2.5) is accepted silently")),
    pytest.param(lambda: qg.classical_motion(G2, max_contacts=-1), "max_contacts", id="cm_maxc_neg", marks=xf(
        "classical_motion(max_contacts=-1): plain ValueError 'n_c = 2 contacts exceeds max_contacts = -1 ...' "
        "-- the negative value is not refused as such and the message does not start with the field")),
    pytest.param(lambda: qg.predict_motion(G2, tie_break="x"), "tie_break", id="pm_tie_break", marks=xf(
        "predict_motion(tie_break='x') raises a plain ValueError, not GraspInputError")),
    pytest.param(lambda: qg.predict_motion(G2, engine="x"), "engine", id="pm_engine", marks=xf(
        "predict_motion(engine='x') (and form_closure, strong_force_closure, analyze) raise a plain ValueError "
        "'engine: unknown LP engine 'x' (known: highs, )', not GraspInputError")),
    pytest.param(lambda: qg.classical_motion(G2, variant="x"), "variant", id="cm_variant", marks=xf(
        "classical_motion(variant='x') raises a plain ValueError, not GraspInputError")),
    pytest.param(lambda: bk.predict_motion_batch(W1[0], G1[0]), "W", id="pmb_2d", marks=xf(
        "batch_kernels._check raises plain ValueError ('W: expected shape (B, 3 or 6, n_c >= 1)'), "
        "not GraspInputError")),
    pytest.param(lambda: bk.predict_motion_batch([[[1, 2], [1]]], G1), "W", id="pmb_ragged", marks=xf(
        "predict_motion_batch on a ragged W: numpy's ValueError 'setting an array element with a sequence' "
        "(no field name)")),
    pytest.param(lambda: bk.predict_motion_batch("abc", G1), "W", id="pmb_str", marks=xf(
        "predict_motion_batch('abc', g): numpy's ValueError 'could not convert string to float' (no field name)")),
    pytest.param(lambda: bk.predict_motion_batch(W1, G1, length_scale=[1, 2, 3]), "length_scale", id="pmb_ls_shape",
                 marks=xf("predict_motion_batch(length_scale of wrong shape): numpy broadcast ValueError, no field")),
    pytest.param(lambda: bk.form_closure_batch(W1, length_scale=[1, 2]), "length_scale", id="fcb_ls_shape",
                 marks=xf("form_closure_batch(length_scale of wrong shape): numpy broadcast ValueError, no field")),
    pytest.param(lambda: bk.strong_force_closure_batch(W1, G1, length_scale=[[1]]), "length_scale",
                 id="sfcb_ls_2d", marks=xf("strong_force_closure_batch(length_scale=[[1]]): numpy ValueError "
                                           "'input operand has more dimensions...', no field")),
    pytest.param(lambda: bk.predict_motion_batch(W1, G1, length_scale=[-1]), "length_scale", id="pmb_ls_neg",
                 marks=xf("predict_motion_batch(length_scale=[-1]) is accepted (status first_order_stable); "
                          "length_scale=[0] and [nan] are accepted too and give 'unstable' -- wrong answers")),
    pytest.param(lambda: bk.predict_motion_batch(W1, G1, length_scale=[NAN]), "length_scale", id="pmb_ls_nan",
                 marks=xf("predict_motion_batch(length_scale=[nan]) is accepted and reports 'unstable' for a "
                          "first-order-stable grasp: a wrong answer")),
    pytest.param(lambda: bk.predict_motion_batch(W1 + 1j, G1), "W", id="pmb_complex", marks=xf(
        "predict_motion_batch with a complex W silently drops the imaginary part (ComplexWarning) and answers")),
]


@pytest.mark.parametrize("fn, field", API_VIOLATIONS)
def test_api_violations(fn, field):
    api_bad(fn, field)


@pytest.mark.parametrize("tie", ["auto", "kinetic_energy", "norm", "lp"])
def test_api_tie_breaks_valid(tie):
    g = qg.load_grasp(EXAMPLES / "box_on_floor.json")
    m = qg.predict_motion(g, tie_break=tie)
    _check_box_on_floor(m.status.value, m.velocity_tie_break, m.object_velocity.tolist(), m.contact_forces.tolist(),
                        tie)


def test_api_batch_kernels_valid_and_shapes():
    assert bk.predict_motion_batch(W1, G1).status_names() == ["first_order_stable"]
    assert bk.predict_motion_batch(np.zeros((0, 3, 4)), np.zeros((0, 3))).status_names() == []
    for fn, message in (
            (lambda: bk.predict_motion_batch(W1, [0, -1, 0]), "g: expected shape (1, 3), got (3,)"),
            (lambda: bk.predict_motion_batch(W1, G1, [[1, 2]]), "b: expected shape (1, 4), got (1, 2)"),
            (lambda: bk.predict_motion_batch(np.full((1, 3, 4), NAN), G1), "W: contains non-finite numbers"),
            (lambda: bk.predict_motion_batch(np.ones((1, 4, 4)), np.zeros((1, 4))),
             "W: expected shape (B, 3 or 6, n_c >= 1), got (1, 4, 4)"),
            (lambda: bk.predict_motion_batch(W1, G1, engine="x"), "engine: expected one of auto, fast, highs, got 'x'"),
            (lambda: bk.strong_force_closure_batch(W1, [1]), "g: expected shape (1, 3), got (1,)")):
        with pytest.raises(GraspInputError) as info:
            fn()
        assert str(info.value) == message
        assert info.value.field == message.split(":")[0]
