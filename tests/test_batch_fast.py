"""`quasigrasp batch --fast` (compiled kernels) against the full analysis record by record."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from quasigrasp.batch import analyze_records, analyze_records_fast
from quasigrasp.cli import main
from quasigrasp.reproduction.experiment_draw import draw_grasps

ROOT = Path(__file__).resolve().parents[1]


def _records(seed: int = 7) -> list[object]:
    rng = np.random.default_rng(seed)
    recs: list[object] = []
    for n_c in (2, 3, 4, 6, 9):
        d = draw_grasps(rng, n_c, 25)
        recs += [d.grasp(i).to_dict() for i in range(len(d))]
    for name in ("cube_in_corner", "cube_form_closure", "figure4_palm", "figure5_v_groove", "box_on_floor",
                 "table1_alpha_1.2"):
        recs.append(json.loads((ROOT / "examples" / f"{name}.json").read_text()))
    recs.insert(5, {"dimension": 2, "contacts": []})  # bad records keep their place
    recs.insert(40, {"wrench_matrix": [[1, 0]], "external_wrench": [0]})
    return recs


def test_fast_batch_agrees_with_full_analysis() -> None:
    recs = _records()
    fast = analyze_records_fast(recs)
    full = list(analyze_records(recs))
    assert [r["index"] for r in fast] == list(range(len(recs)))
    assert [r["ok"] for r in fast] == [r["ok"] for r in full]
    statuses = set()
    for a, b in zip(fast, full, strict=True):
        if not a["ok"]:
            assert a["error"] == b["error"]
            continue
        assert a["closure"] == b["closure"]
        assert a["form_closure"]["form_closure"] == b["form_closure"]["form_closure"]
        assert a["form_closure"]["measure"] == pytest.approx(b["form_closure"]["measure"], abs=1e-7)
        assert a["strong_force_closure"]["strong_force_closure"] == b["strong_force_closure"]["strong_force_closure"]
        ma, mb = a["motion"], b["motion"]
        assert ma["status"] == mb["status"]
        statuses.add(ma["status"])
        if ma["status"] in ("first_order_stable", "indeterminate"):
            assert np.allclose(ma["object_velocity"], mb["object_velocity"], atol=1e-6)
            assert ma["contact_modes"] == mb["contact_modes"]
    assert {"first_order_stable", "indeterminate", "unstable"} <= statuses


def test_fast_batch_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    recs = _records(3)[:40]
    path = tmp_path / "many.jsonl"
    path.write_text("\n".join(json.dumps(r) for r in recs) + "\nnot json\n")
    code = main(["batch", str(path), "--fast", "--only", "motion"])
    out, err = capsys.readouterr()
    assert code == 2 and err == "quasigrasp: 2 of 41 records had errors\n"  # reported; the rest analysed
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == len(recs) + 1
    assert [r["index"] for r in rows] == list(range(len(recs) + 1))
    assert [(i, r["error"]) for i, r in enumerate(rows) if not r["ok"]] == [
        (5, "contacts: at least one contact is required"),
        (40, "line: 41: malformed JSON at column 1: Expecting value")]
    for r in rows:
        if r["ok"]:  # --only motion: the motion section and nothing else
            assert set(r) == {"index", "ok", "engine", "n_q", "n_c", "motion"}, sorted(r)
            assert set(r["motion"]) == {"status", "object_velocity", "contact_forces", "contact_modes"}


def test_columns_give_the_grasps_arrays() -> None:
    """The vectorised arrays of the fast path are those of Grasp.centered_arrays, grasp by grasp."""
    from quasigrasp.batch.records import kernel_arrays
    from quasigrasp.files.grasp_columns import columns_from_records
    from quasigrasp.files.grasp_file import grasp_from_dict

    recs = [r for r in _records(5) if isinstance(r, dict) and "contacts" in r and "hand" not in r]
    groups, slow = columns_from_records(recs)
    assert sum(len(g) for g in groups) + len(slow) == len(recs) and len(slow) < len(recs) // 4
    for g in groups:
        w, gx, b, length, s = kernel_arrays(g)
        for k, i in enumerate(g.index.tolist()):
            grasp = grasp_from_dict(recs[i])
            w0, g0, b0, l0, s0 = grasp.centered_arrays()
            scale = 1.0 + np.abs(w0).max()
            assert np.allclose(w[k], w0, atol=1e-12 * scale) and np.allclose(s[k], s0, atol=1e-12 * scale)
            assert np.allclose(gx[k], g0, atol=1e-12 * (1.0 + np.abs(g0).max()))
            assert np.array_equal(b[k], b0) and length[k] == pytest.approx(l0, rel=1e-14)
