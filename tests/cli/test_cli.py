"""The command line: analyze (report and --json), paper, batch, and bad input (one line, exit 2)."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from quasigrasp.cli import main

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def write(tmp_path: Path, data: object, name: str = "g.json") -> str:
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else json.dumps(data))
    return str(p)


GOOD = {"dimension": 2,
        "contacts": [{"point": [0, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]},
                     {"point": [0, 0.5], "normal": [1, 0]}],
        "external_wrench": [-0.5, -1, -0.5]}


def test_analyze_json_has_spec_keys(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["analyze", write(tmp_path, GOOD), "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert set(d) == {"n_q", "n_c", "rank", "length_scale", "form_closure", "strong_force_closure", "closure",
                      "motion", "forces", "sensitivity", "second_order"}
    assert d["n_q"] == 3 and d["n_c"] == 3 and d["rank"] == 3
    # W = [(0, 1, 0), (0, 1, 1), (1, 0, -0.5)] is square and regular: 3 <= n_q contacts, no form closure,
    # no nonzero null vector (nothing to squeeze), and c = -W^-1 g_ext = (0.25, 0.75, 0.5) >= 0: force closure
    fc, sfc = d["form_closure"], d["strong_force_closure"]
    assert fc["form_closure"] is False and fc["measure"] == 0.0 and fc["null_intensities"] == [0.0] * 3
    assert sfc["strong_force_closure"] is False and sfc["objective"] == 0.0 and sfc["squeezable"] == [False] * 3
    assert sfc["in_equilibrium"] is True and sfc["row_intensities"] == pytest.approx([0.25, 0.75, 0.5])
    assert d["closure"] == "force"
    assert d["forces"]["unique"] is True and d["second_order"] is None
    m = d["motion"]
    assert m["status"] == "first_order_stable"
    assert m["contact_forces"] == pytest.approx([0.25, 0.75, 0.5])
    assert m["contact_modes"] == ["maintained"] * 3
    assert m["object_velocity"] == pytest.approx([0, 0, 0], abs=1e-12)


def test_analyze_table1_example_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["analyze", str(EXAMPLES / "table1_alpha_1.2.json"), "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["closure"] == "form"
    assert d["form_closure"]["measure"] == pytest.approx(0.2979, abs=1e-4)


def test_analyze_report_is_readable(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["analyze", str(EXAMPLES / "box_on_floor.json")], capsys)
    assert code == 0
    rows = {" ".join(line.split()) for line in out.splitlines()}
    # a box on a level floor: rank 2, in equilibrium, nothing to squeeze; it may slide sideways
    for row in ("closure: force", "form closure no", "strong force closure no", "c_row = -W^+ g_ext [4.905, 4.905]",
                "status indeterminate", "object velocity q_dot [0, 0, 0]", "free directions (eq 43) [1, 0, 0]",
                "0 maintained 4.905 -", "1 maintained 4.905 -", "forces: the wrench intensities are unique"):
        assert row in rows, (row, out)


@pytest.mark.parametrize(
    ("content", "field"),
    [
        ("{not json", "file"),
        ({"dimension": 2, "contacts": []}, "contacts"),
        ({"dimension": 4, "contacts": [{"point": [0, 0], "normal": [0, 1]}], "external_wrench": [0, 0, 0]},
         "dimension"),
        ({"dimension": 2, "contacts": [{"point": [0, 0, 0], "normal": [0, 1]}], "external_wrench": [0, 0, 0]},
         "contacts[0].point"),
        ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 0]}], "external_wrench": [0, 0, 0]},
         "contacts[0].normal"),
        ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}], "external_wrench": [0, 0]},
         "external_wrench"),
        ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}]}, "external_wrench"),
        ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}], "external_wrench": [0, 0, 0],
          "gravity": {"mass": 1, "center_of_mass": [0, 0], "acceleration": [0, -1]}}, "external_wrench"),
        ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1], "colour": 1}], "external_wrench": [0, 0, 0]},
         "contacts[0].colour"),
        ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}], "external_wrench": [0, 0, 0], "x": 1},
         "x"),
        ('{"dimension": 2, "contacts": [{"point": [NaN, 0], "normal": [0, 1]}], "external_wrench": [0, 0, 0]}', "file"),
        ('{"dimension": 2, "contacts": [{"point": [1e999, 0], "normal": [0, 1]}], "external_wrench": [0, 0, 0]}',
         "contacts[0].point"),
        ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}],
          "gravity": {"mass": -1, "center_of_mass": [0, 0], "acceleration": [0, -1]}}, "gravity.mass"),
        ({"wrench_matrix": [[1, 0], [0, 1]], "external_wrench": [0, 0]}, "wrench_matrix"),
        ({"wrench_matrix": [[1, 0], [0, 1], [0]], "external_wrench": [0, 0, 0]}, "wrench_matrix"),
        ([1, 2, 3], "grasp"),
    ],
)
def test_bad_input_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str], content: object,
                                   field: str) -> None:
    code, out, err = run(["analyze", write(tmp_path, content)], capsys)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"quasigrasp: error: {field}: "), lines[0]


def test_missing_file_and_usage_errors(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["analyze", "/nonexistent/grasp.json"], capsys)
    assert code == 2 and err == "quasigrasp: error: file: /nonexistent/grasp.json: cannot read: no such file\n"
    code, _, err = run(["analyze"], capsys)
    assert code == 2 and err == "quasigrasp: error: Missing argument 'FILE'. (see 'quasigrasp analyze --help')\n"
    code, _, err = run(["no-such-command"], capsys)
    assert code == 2 and err == "quasigrasp: error: No such command 'no-such-command'.\n"


def test_paper_reproduces_tables(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["paper"], capsys)
    assert code == 0
    assert "Table I" in out and "Table II" in out
    assert "DIFFERS" not in out
    # every row of both tables is there and agrees with the printed paper
    table1 = out[out.index("Table I:"):out.index("Table II:")].splitlines()
    table2 = out[out.index("Table II:"):out.index("Fig. 4:")].splitlines()
    rows1 = [row for row in table1 if re.match(r"-?\d", row)]
    rows2 = [row for row in table2 if re.match(r"-?\d", row)]
    assert [row.split()[0] for row in rows1] == ["1.04", "1.06", "1.1", "1.2", "1.3", "1.4", "1.5", "1.56", "1.5707",
                                                  "1.58"]
    assert [row.split()[0] for row in rows2] == ["-1.001", "-1", "-0.5", "0", "0.4", "0.7", "1", "1.001"]
    assert all(row.endswith("  ok") for row in rows1 + rows2), rows1 + rows2
    assert out.count(" ok") == 18
    # Fig. 5: a small finite rotation raises the centre of gravity (higher-order stable);
    # Fig. 4: translation along the palm is neutral even to second order
    fig5 = {" ".join(row.split()) for row in out[out.index("Fig. 5: V with"):out.index("Fig. 5 variant")].splitlines()}
    # weight 9.81 on two normals at 45 degrees: c = 9.81 / (2 cos 45) = 6.9367 each; curvature 1.25 (V of
    # flat faces, COM 0.5 above the supports: 2 (2 - 0.75) / 2)
    assert "contact forces c_n [6.9367, 6.9367]" in fig5
    assert ("second order (flat object faces on the contacts) higher_order_stable; potential-energy Hessian "
            "eigenvalues [1.25]") in fig5
    fig4 = {" ".join(row.split()) for row in out[out.index("Fig. 4:"):out.index("Fig. 5: V with")].splitlines()}
    assert "q_dot (least_kinetic_energy) [-0.1, 0, 0]" in fig4  # the box follows the finger at its speed
    assert "contact forces c_n [4.905, 4.905, 0]" in fig4
    assert ("second order (flat object faces on the contacts) unresolved; potential-energy Hessian eigenvalues "
            "[0]") in fig4


def test_batch_keeps_good_records(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lines = [json.dumps(GOOD), "not json", json.dumps({"dimension": 2, "contacts": []}), json.dumps(GOOD)]
    path = write(tmp_path, "\n".join(lines) + "\n", "b.jsonl")
    code, out, err = run(["batch", path], capsys)
    assert code == 2
    results = [json.loads(line) for line in out.strip().splitlines()]
    assert [r["ok"] for r in results] == [True, False, False, True]
    assert [r["index"] for r in results] == [0, 1, 2, 3]
    for good in (results[0], results[3]):
        assert good["motion"]["status"] == "first_order_stable"
        assert good["motion"]["contact_forces"] == pytest.approx([0.25, 0.75, 0.5])
    assert results[1]["error"] == "line: 2: malformed JSON at column 1: Expecting value"
    assert results[2]["error"] == "contacts: at least one contact is required"
    assert err == "quasigrasp: 2 of 4 records had errors\n"


def test_console_script_json_is_clean_stdout(tmp_path: Path) -> None:
    """The installed entry point prints pure JSON (no solver banner) and no traceback on bad input."""
    path = write(tmp_path, GOOD)
    proc = subprocess.run([sys.executable, "-m", "quasigrasp", "analyze", path, "--json"],
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    assert d["closure"] == "force" and d["motion"]["status"] == "first_order_stable"
    assert d["motion"]["contact_forces"] == pytest.approx([0.25, 0.75, 0.5])
    bad = write(tmp_path, {"dimension": 2, "contacts": []}, "bad.json")
    proc = subprocess.run([sys.executable, "-m", "quasigrasp", "analyze", bad], capture_output=True, text=True,
                          check=False)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr == "quasigrasp: error: contacts: at least one contact is required\n"


@pytest.mark.parametrize("name", ["form_closure", "strong_force_closure", "predict_motion", "classical_motion",
                                  "analyze"])
def test_api_rejects_non_grasps_naming_the_argument(name: str) -> None:
    import quasigrasp as qg

    with pytest.raises(qg.GraspInputError, match=r"^grasp: expected a quasigrasp.Grasp"):
        getattr(qg, name)("grasp.json")
    # a grasp file's dictionary is accepted, and analysed as the grasp it describes (see GOOD above)
    r = getattr(qg, name)(dict(GOOD))
    if name == "form_closure":
        assert r.form_closure is False and r.measure == 0.0
    elif name == "strong_force_closure":
        assert r.strong_force_closure is False and r.in_equilibrium is True
    elif name == "predict_motion":
        assert r.status is qg.MotionStatus.FIRST_ORDER_STABLE
        np.testing.assert_allclose(r.contact_forces, [0.25, 0.75, 0.5], atol=1e-9)
    elif name == "classical_motion":
        assert r.status is qg.MotionStatus.FIRST_ORDER_STABLE and len(r.solutions) == 1
        np.testing.assert_allclose(r.solutions[0].contact_forces, [0.25, 0.75, 0.5], atol=1e-9)
    else:
        d = r.to_dict()
        assert d["closure"] == "force" and d["motion"]["status"] == "first_order_stable"


def test_analyze_second_order(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["analyze", str(EXAMPLES / "figure5_v_groove.json"), "--json", "--second-order",
                        "object_faces"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["motion"]["status"] == "indeterminate"
    assert d["second_order"]["resolution"] == "higher_order_stable"
    # V of flat faces, COM 0.5 above the supports (1 apart from the middle): U = m g (2 - 0.75) phi^2, 1.25
    assert d["second_order"]["eigenvalues"] == pytest.approx([1.25], rel=1e-4)
    code, out, _ = run(["analyze", str(EXAMPLES / "figure4_palm.json"), "--json", "--second-order",
                        "object_faces"], capsys)
    assert json.loads(out)["second_order"]["resolution"] == "unresolved"  # neutral: the box may slide
    code, out, _ = run(["analyze", str(EXAMPLES / "table1_alpha_1.2.json"), "--json"], capsys)
    assert json.loads(out)["second_order"] is None
    code, _, err = run(["analyze", str(EXAMPLES / "table1_alpha_1.2.json"), "--second-order", "guess"], capsys)
    assert code == 2
    assert err == ("quasigrasp: error: Invalid value for '--second-order': 'guess' is not one of 'object_faces', "
                   "'hand_faces'. (see 'quasigrasp analyze --help')\n")
