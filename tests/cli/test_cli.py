"""The command line: analyze (report and --json), paper, batch, and bad input (one line, exit 2)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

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
    assert d["n_q"] == 3 and d["n_c"] == 3
    assert set(d["form_closure"]) >= {"form_closure", "measure", "null_intensities"}
    assert set(d["strong_force_closure"]) >= {"strong_force_closure", "objective", "null_intensities"}
    assert d["closure"] in ("form", "strong_force", "force")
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
    assert "indeterminate" in out and "form closure" in out and "contact" in out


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
    assert lines[0].startswith(f"quasigrasp: error: {field}"), lines[0]


def test_missing_file_and_usage_errors(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["analyze", "/nonexistent/grasp.json"], capsys)
    assert code == 2 and err.count("\n") == 1 and "file" in err
    code, _, err = run(["analyze"], capsys)
    assert code == 2 and err.count("\n") == 1
    code, _, err = run(["no-such-command"], capsys)
    assert code == 2 and err.count("\n") == 1


def test_paper_reproduces_tables(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["paper"], capsys)
    assert code == 0
    assert "Table I" in out and "Table II" in out
    assert "DIFFERS" not in out
    assert out.count(" ok") >= 18
    # Fig. 5: a small finite rotation raises the centre of gravity (higher-order stable);
    # Fig. 4: translation along the palm is neutral even to second order
    fig5 = out[out.index("Fig. 5: V with"):out.index("Fig. 5 variant")]
    assert "higher_order_stable" in fig5
    fig4 = out[out.index("Fig. 4:"):out.index("Fig. 5: V with")]
    assert "unresolved" in fig4


def test_batch_keeps_good_records(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lines = [json.dumps(GOOD), "not json", json.dumps({"dimension": 2, "contacts": []}), json.dumps(GOOD)]
    path = write(tmp_path, "\n".join(lines) + "\n", "b.jsonl")
    code, out, err = run(["batch", path], capsys)
    assert code == 2
    results = [json.loads(line) for line in out.strip().splitlines()]
    assert [r["ok"] for r in results] == [True, False, False, True]
    assert results[3]["motion"]["status"] == "first_order_stable"
    assert results[2]["error"].startswith("contacts")
    assert err.count("\n") == 1


def test_console_script_json_is_clean_stdout(tmp_path: Path) -> None:
    """The installed entry point prints pure JSON (no solver banner) and no traceback on bad input."""
    path = write(tmp_path, GOOD)
    proc = subprocess.run([sys.executable, "-m", "quasigrasp", "analyze", path, "--json"],
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    json.loads(proc.stdout)
    bad = write(tmp_path, {"dimension": 2, "contacts": []}, "bad.json")
    proc = subprocess.run([sys.executable, "-m", "quasigrasp", "analyze", bad], capture_output=True, text=True,
                          check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1


@pytest.mark.parametrize("name", ["form_closure", "strong_force_closure", "predict_motion", "classical_motion",
                                  "analyze"])
def test_api_rejects_non_grasps_naming_the_argument(name: str) -> None:
    import quasigrasp as qg

    with pytest.raises(qg.GraspInputError, match=r"^grasp: expected a quasigrasp.Grasp"):
        getattr(qg, name)("grasp.json")
    # a grasp file's dictionary is accepted
    d = dict(GOOD)
    assert getattr(qg, name)(d) is not None


def test_analyze_second_order(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["analyze", str(EXAMPLES / "figure5_v_groove.json"), "--json", "--second-order",
                        "object_faces"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["motion"]["status"] == "indeterminate"
    assert d["second_order"]["resolution"] == "higher_order_stable"
    assert min(d["second_order"]["eigenvalues"]) > 0
    code, out, _ = run(["analyze", str(EXAMPLES / "figure4_palm.json"), "--json", "--second-order",
                        "object_faces"], capsys)
    assert json.loads(out)["second_order"]["resolution"] == "unresolved"  # neutral: the box may slide
    code, out, _ = run(["analyze", str(EXAMPLES / "table1_alpha_1.2.json"), "--json"], capsys)
    assert json.loads(out)["second_order"] is None
    code, _, err = run(["analyze", str(EXAMPLES / "table1_alpha_1.2.json"), "--second-order", "guess"], capsys)
    assert code == 2 and err.count("\n") == 1
