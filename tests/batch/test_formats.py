"""`quasigrasp batch` on every input and output format: the same results as the records analysed in
memory, bad records reported in their place with the grasp-file parser's errors."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from _batchdata import BAD, read_jsonl, write_jsonl

from quasigrasp.batch import analyze_file, analyze_partition, analyze_records_fast
from quasigrasp.cli import main
from quasigrasp.files.grasp_file import grasp_from_dict
from quasigrasp.files.parquet import write_parquet
from quasigrasp.validation import GraspInputError


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(["batch", *args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def reference(records) -> list[dict]:
    return analyze_records_fast(records)


@pytest.mark.parametrize("fmt", ["jsonl", "json", "parquet"])
def test_every_input_format_gives_the_reference(dataset, reference, fmt, capsys, tmp_path) -> None:
    code, out, err = run([str(dataset[fmt]), "--fast", "--chunk-size", "37"], capsys)
    assert code == 0, err
    assert [json.loads(x) for x in out.splitlines()] == reference
    assert err.startswith(f"quasigrasp: {len(reference)} records, no errors in ")
    # and into a file of each kind
    code, _, err = run([str(dataset[fmt]), "--fast", "-o", str(tmp_path / "r.jsonl"), "--chunk-size", "64"], capsys)
    assert code == 0, err
    assert read_jsonl(tmp_path / "r.jsonl") == reference
    assert not (tmp_path / "r.jsonl.run.json").exists()


def test_stdin(dataset, reference, capsys, monkeypatch) -> None:
    for name in ("jsonl", "json"):
        monkeypatch.setattr("sys.stdin", io.TextIOWrapper(io.BytesIO(dataset[name].read_bytes())))
        code, out, err = run(["-", "--fast"], capsys)
        assert code == 0, err
        assert [json.loads(x) for x in out.splitlines()] == reference


def test_parquet_output_columns(dataset, reference, tmp_path, capsys) -> None:
    out = tmp_path / "r.parquet"
    code, _, err = run([str(dataset["parquet"]), "--fast", "-o", str(out), "--chunk-size", "50"], capsys)
    assert code == 0, err
    assert not (tmp_path / "r.parquet.parts").exists()  # the parts are assembled, then removed
    t = pq.read_table(out)
    assert t.column_names == ["index", "ok", "row", "name", "n_q", "n_c", "closure", "form_closure", "measure",
                              "strong_force_closure", "objective", "status", "q_dot", "forces", "modes", "engine",
                              "error", "result"]
    rows = t.to_pylist()
    assert [r["index"] for r in rows] == list(range(len(reference)))
    for row, ref in zip(rows, reference, strict=True):
        assert row["ok"] and row["engine"] == "fast" and row["error"] is None and row["result"] is None
        assert (row["n_q"], row["n_c"], row["closure"]) == (ref["n_q"], ref["n_c"], ref["closure"])
        assert row["form_closure"] == ref["form_closure"]["form_closure"]
        assert row["measure"] == ref["form_closure"]["measure"]
        assert row["objective"] == ref["strong_force_closure"]["objective"]
        m = ref["motion"]
        assert (row["status"], row["q_dot"], row["forces"], row["modes"]) == (
            m["status"], m["object_velocity"], m["contact_forces"], m["contact_modes"])
    assert {r["status"] for r in rows} >= {"first_order_stable", "unstable", "indeterminate"}
    # the same results from JSON lines into Parquet
    code, _, _ = run([str(dataset["jsonl"]), "--fast", "-o", str(tmp_path / "j.parquet")], capsys)
    assert code == 0
    a, b = pq.read_table(tmp_path / "j.parquet").to_pylist(), rows
    for x, y in zip(a, b, strict=True):
        x.pop("row"), y.pop("row")
    assert a == b


def test_full_analysis_from_parquet(dataset, records, tmp_path, capsys) -> None:
    from quasigrasp.batch import analyze_records

    few = tmp_path / "few.parquet"
    write_parquet(few, records[:6])
    code, out, err = run([str(few), "--only", "motion", "--only", "closure"], capsys)
    assert code == 0, err
    ref = list(analyze_records(records[:6], sections=("motion", "closure")))
    assert [json.loads(x) for x in out.splitlines()] == ref
    code, _, _ = run([str(few), "-o", str(tmp_path / "full.parquet")], capsys)
    rows = pq.read_table(tmp_path / "full.parquet").to_pylist()
    full = list(analyze_records(records[:6]))
    assert [json.loads(r["result"]) for r in rows] == full  # the whole analysis is kept, as JSON
    assert [r["name"] for r in rows] == [f.get("name") for f in full]


def test_bad_records_in_json_lines_and_lists(records, tmp_path, capsys) -> None:
    good = records[:30]
    mixed = list(good)
    for k, (bad, _) in enumerate(BAD):
        mixed.insert(3 + 4 * k, bad)
    path = write_jsonl(tmp_path / "m.jsonl", mixed, {10: "not json", 11: "", 20: '{"dimension": 2, "dimension": 2}'})
    code, out, err = run([str(path), "--fast", "-o", str(tmp_path / "r.jsonl")], capsys)
    assert code == 2 and err == "quasigrasp: 8 of 38 records had errors\n"
    res = read_jsonl(tmp_path / "r.jsonl")
    assert [r["index"] for r in res] == list(range(38))
    bad = {r["index"]: (r["error"], r["line"]) for r in res if not r["ok"]}
    assert bad[10] == ("line: 11: malformed JSON at column 1: Expecting value", 11)
    assert bad[19] == ("line: 21: duplicate key 'dimension'", 21)
    expected = {m for _, m in BAD}
    assert {e for e, _ in bad.values()} - expected == {bad[10][0], bad[19][0]}
    # the good records are those analysed alone
    alone = analyze_records_fast(good)
    ok = [r for r in res if r["ok"]]
    assert [{**r, "index": 0} for r in ok] == [{**r, "index": 0} for r in alone]
    # a JSON list: an element that does not parse is an error in its place
    text = "[" + ", ".join([json.dumps(good[0]), '{"a": }', json.dumps(BAD[0][0]), json.dumps(good[1])]) + "]"
    (tmp_path / "l.json").write_text(text)
    code, out, _ = run([str(tmp_path / "l.json"), "--fast"], capsys)
    res = [json.loads(x) for x in out.splitlines()]
    assert code == 2 and [r["ok"] for r in res] == [True, False, False, True]
    assert res[1]["error"] == "record 1: malformed JSON at line 1 column 8: Expecting value"
    assert res[2]["error"] == BAD[0][1] and "line" not in res[2]


def test_bad_rows_in_parquet(records, tmp_path, capsys) -> None:
    good = records[:5]
    t = pq.read_table(_parquet(tmp_path / "g.parquet", good))
    rows = t.to_pylist()
    wrong = [0.0, 0.0, 1.0] if rows[2]["dimension"] == 2 else [0.0, 0.0]
    bad_rows = [dict(rows[0], dimension=5), dict(rows[0], points=None), dict(rows[0], normals=rows[0]["normals"][:1]),
                dict(rows[2], points=[wrong, *rows[2]["points"][1:]]),
                dict(rows[3], normals=[[float("nan")] * rows[3]["dimension"], *rows[3]["normals"][1:]]),
                dict(rows[0], mass=1.0, center_of_mass=[0.0] * rows[0]["dimension"],
                     acceleration=[0.0] * rows[0]["dimension"], external_wrench=[0.0] * (3 * rows[0]["dimension"] - 3)),
                dict(rows[1], dimension=None)]
    table = pa.Table.from_pylist(rows + bad_rows, schema=t.schema)
    pq.write_table(table, tmp_path / "b.parquet", row_group_size=4)
    code, out, err = run([str(tmp_path / "b.parquet"), "--fast"], capsys)
    res = [json.loads(x) for x in out.splitlines()]
    assert code == 2 and err == "quasigrasp: 7 of 12 records had errors\n"
    assert [r["ok"] for r in res] == [True] * 5 + [False] * 7
    errors = [r["error"] for r in res[5:]]
    assert errors[0] == "dimension: expected 2 (planar) or 3 (spatial), got 5"
    assert errors[1] == "points: is required"
    assert errors[2].startswith("normals: expected ") and errors[2].endswith(" normals (one per point), got 1")
    assert errors[3].startswith("contacts[0].point: expected ")
    assert errors[4] == "contacts[0].normal: contains a non-finite number (nan or inf)"
    assert errors[5] == "external_wrench: give external_wrench or gravity, not both"
    assert errors[6] == "dimension: is required"
    # the same from the full analysis
    code, out, _ = run([str(tmp_path / "b.parquet")], capsys)
    assert [json.loads(x)["error"] for x in out.splitlines()[5:]] == errors


def _parquet(path: Path, recs: list) -> Path:
    write_parquet(path, recs)
    return path


def test_convert_keeps_indices_and_errors(records, tmp_path, capsys) -> None:
    mixed = [*records[:12], BAD[0][0], {"wrench_matrix": [[1], [0], [0]], "external_wrench": [0, 0, 0]}]
    src = write_jsonl(tmp_path / "m.jsonl", mixed, {5: "{nope"})
    code, out, err = run([str(src), "-o", str(tmp_path / "m.parquet"), "--convert"], capsys)
    assert code == 2 and "3 of them could not be converted" in err
    assert [json.loads(x)["index"] for x in out.splitlines()] == [5, 13, 14]
    code, out, _ = run([str(tmp_path / "m.parquet"), "--fast"], capsys)
    from_parquet = [json.loads(x) for x in out.splitlines()]
    code, out, _ = run([str(src), "--fast"], capsys)
    from_jsonl = [json.loads(x) for x in out.splitlines()]
    for a, b in zip(from_parquet, from_jsonl, strict=True):
        assert a.pop("row", a["index"]) == a["index"] and (b["ok"] or b["line"] == b["index"] + 1)
        b.pop("line", None)
        if a["index"] == 14:  # the matrix form has no Parquet row
            assert a["error"].startswith("grasp: has no Parquet form") and b["ok"]
            continue
        assert a == b


def test_write_parquet_from_arrays_and_grasps(tmp_path) -> None:
    import quasigrasp as qg

    p = np.array([[[0.0, 0.0], [1.0, 0.0], [0.0, 0.5]]] * 3)
    n = np.array([[[0.0, 1.0], [0.0, 1.0], [1.0, 0.0]]] * 3)
    assert write_parquet(tmp_path / "a.parquet", points=p, normals=n, external_wrench=[[-0.5, -1, -0.5]] * 3) == 3
    g = qg.Grasp.planar(p[0], n[0], external_wrench=[-0.5, -1, -0.5])
    assert write_parquet(tmp_path / "b.parquet", [g, g.to_dict()]) == 2
    a = analyze_file(tmp_path / "a.parquet", tmp_path / "a.jsonl", fast=True, progress=False)
    assert (a.records, a.bad) == (3, 0)
    r = read_jsonl(tmp_path / "a.jsonl")[0]
    assert r["motion"]["contact_forces"] == pytest.approx([0.25, 0.75, 0.5])
    with pytest.raises(GraspInputError, match=r"^-o: .*exists"):
        analyze_file(tmp_path / "a.parquet", tmp_path / "a.jsonl", fast=True, progress=False)
    with pytest.raises(GraspInputError, match=r"^grasp 1: contacts: at least one contact is required"):
        write_parquet(tmp_path / "c.parquet", [g, BAD[0][0]])


def test_partition_function(dataset, reference) -> None:
    table = pq.read_table(dataset["parquet"])
    part = analyze_partition(table.slice(100, 40), start=100)
    assert part.column("index").to_pylist() == list(range(100, 140))
    assert part.column("status").to_pylist() == [r["motion"]["status"] for r in reference[100:140]]


def test_refuses_to_overwrite(dataset, tmp_path, capsys) -> None:
    for name in ("r.jsonl", "r.parquet"):
        out = tmp_path / name
        out.write_text("precious")
        code, stdout, err = run([str(dataset["jsonl"]), "--fast", "-o", str(out)], capsys)
        assert (code, stdout) == (2, "")
        assert err == f"quasigrasp: error: -o: {out}: exists (use --resume to go on with it, or --force to overwrite)\n"
        assert out.read_text() == "precious"
        code, _, err = run([str(dataset["jsonl"]), "--fast", "-o", str(out), "--force"], capsys)
        assert code == 0, err
        # --resume on a finished run has nothing left to do
        before = out.read_bytes()
        code, _, err = run([str(dataset["jsonl"]), "--fast", "-o", str(out), "--resume"], capsys)
        assert code == 0 and out.read_bytes() == before and "all there already" in err, err
    code, _, err = run([str(dataset["jsonl"]), "--fast", "-o", str(tmp_path / "r.csv")], capsys)
    assert (code, err) == (2, "quasigrasp: error: -o: unsupported suffix '.csv' (use .jsonl or .parquet)\n")
    code, _, err = run([str(dataset["jsonl"]), "--fast", "--resume"], capsys)
    assert code == 2 and err.startswith("quasigrasp: error: --resume: needs -o OUTPUT")


def test_resume_refuses_another_runs_output(dataset, tmp_path, capsys) -> None:
    out = tmp_path / "r.jsonl"
    (tmp_path / "r.jsonl.run.json").write_text(json.dumps({"input": "elsewhere", "fast": True}))
    out.write_text("")
    code, _, err = run([str(dataset["jsonl"]), "--fast", "-o", str(out), "--resume"], capsys)
    assert code == 2 and "was started by another run" in err


def test_schema(capsys) -> None:
    code, out, _ = run(["--schema"], capsys)
    assert code == 0
    assert "points           list<list<double>>" in out and "q_dot                 list<double>" in out


def test_the_fast_checks_agree_with_the_grasp_file_parser(records, tmp_path) -> None:
    """Every record, mutated many ways, gets what grasp_from_dict says of it: the same error, or a result."""
    rng = np.random.default_rng(3)
    base = records[:40]
    mutants: list = []
    values = ["x", None, True, 1e300, 10**30, -0.0, [], {}, [1.0], 2**63 + 1]
    for k in range(300):
        r = json.loads(json.dumps(base[k % len(base)]))
        c = r["contacts"][int(rng.integers(len(r["contacts"])))]
        kind = k % 9
        if kind == 0:
            c["point"][int(rng.integers(len(c["point"])))] = values[int(rng.integers(len(values)))]
        elif kind == 1:
            c["normal"] = [0.0] * len(c["normal"]) if rng.random() < 0.5 else [1e-200] * len(c["normal"])
        elif kind == 2:
            c[str(rng.choice(["mu", "finger", "extra"]))] = 1
        elif kind == 3:
            r[str(rng.choice(["reference_point", "name", "description", "external_wrench"]))] = values[
                int(rng.integers(len(values)))]
        elif kind == 4 and "gravity" in r:
            key = str(rng.choice(["mass", "inertia", "center_of_mass"]))
            r["gravity"][key] = values[int(rng.integers(len(values)))]
        elif kind == 5:
            del c[str(rng.choice(list(c)))]
        elif kind == 6:
            r["dimension"] = values[int(rng.integers(len(values)))]
        elif kind == 7 and "gravity" in r and r["dimension"] == 3:
            r["gravity"]["inertia"] = [[1, 2, 0], [0, 1, 0], [0, 0, 1]]
        mutants.append(r)
    path = write_jsonl(tmp_path / "mut.jsonl", mutants)
    summary = analyze_file(path, tmp_path / "mut.out.jsonl", fast=True, progress=False, chunk_size=64)
    res = read_jsonl(tmp_path / "mut.out.jsonl")
    assert summary.records == len(mutants) == len(res)
    n_bad = 0
    for r, rec in zip(res, mutants, strict=True):
        try:
            grasp_from_dict(json.loads(json.dumps(rec)))
        except GraspInputError as exc:
            n_bad += 1
            assert r == {"index": r["index"], "ok": False, "error": str(exc), "line": r["index"] + 1}, (rec, r)
            continue
        # a valid grasp: the result of analysing it alone (an extreme one may fail in the analysis)
        if not r["ok"] or r["index"] % 10 == 0:
            assert r.pop("line", r["index"] + 1) == r["index"] + 1
            assert r == analyze_records_fast([rec], start=r["index"])[0], (rec, r)
    assert 80 < n_bad < 250


def test_fast_agrees_with_the_full_analysis(records) -> None:
    """Planar and spatial grasps, moving hands, gravity: the kernels' answers are the full analysis's
    (not the forces: with many contacts they are statically indeterminate, and each may pick another)."""
    from quasigrasp.batch import analyze_records

    few = records[:90]
    fast, full = analyze_records_fast(few), list(analyze_records(few))
    moving = 0
    for a, b in zip(fast, full, strict=True):
        assert a["ok"] and b["ok"]
        assert (a["closure"], a["motion"]["status"]) == (b["closure"], b["motion"]["status"]), a["index"]
        assert a["form_closure"]["measure"] == pytest.approx(b["form_closure"]["measure"], abs=1e-7)
        ma, mb = a["motion"], b["motion"]
        if ma["object_velocity"] is not None:
            assert np.allclose(ma["object_velocity"], mb["object_velocity"], atol=1e-7), a["index"]
            assert ma["contact_modes"] == mb["contact_modes"]
            moving += bool(np.any(np.abs(ma["object_velocity"]) > 1e-3)) and a["n_q"] == 6
    assert moving >= 3  # spatial grasps that move: the twist is mapped back to the reference point


def test_columns_give_the_grasps_arrays(records) -> None:
    """Planar and spatial, hand velocities, gravity: the fast path's arrays are Grasp.centered_arrays."""
    from quasigrasp.batch.records import kernel_arrays
    from quasigrasp.files.grasp_columns import columns_from_records

    groups, slow = columns_from_records(records)
    assert not slow and {(g.dim, g.hand_velocity is not None, g.mass is not None) for g in groups} == {
        (d, h, m) for d in (2, 3) for h in (False, True) for m in (False, True)}
    for g in groups:
        w, gx, b, length, s = kernel_arrays(g)
        for k, i in enumerate(g.index.tolist()):
            w0, g0, b0, l0, s0 = grasp_from_dict(records[i]).centered_arrays()
            assert np.allclose(w[k], w0, atol=1e-12) and np.allclose(s[k], s0, atol=1e-12)
            assert np.allclose(gx[k], g0, atol=1e-12 * (1.0 + np.abs(g0).max()))
            assert np.allclose(b[k], b0, atol=1e-15) and length[k] == pytest.approx(l0, rel=1e-14)


def test_ragged_stacks_are_each_grasps_arrays(records) -> None:
    """A ragged batch (any numbers of contacts, both forms, some hands moving): each grasp's stacked
    kernel inputs are, bit for bit, those of the grasp alone; the compiled construction and the
    interpreted one (no numba) give the same numbers."""
    from quasigrasp.batch.records import kernel_arrays, kernel_stacks
    from quasigrasp.core.jit import HAVE_NUMBA, interpreted
    from quasigrasp.core.scaling import contact_arrays_into
    from quasigrasp.files.grasp_columns import columns_from_records
    from quasigrasp.files.parquet import ragged_from_arrow, table_from_records

    table, bad = table_from_records(records)
    assert not bad
    groups, slow = ragged_from_arrow(table)
    assert not slow and {r.dim for r in groups} == {2, 3}
    alone = {int(c.index[k]): c.take(np.array([k])) for c in columns_from_records(records)[0] for k in range(len(c))}
    seen = 0
    for r in groups:
        assert len(set(r.n_c.tolist())) > 3 and r.gravity.any() and not r.gravity.all()
        for n_c, rows, arrays in kernel_stacks(r):
            assert arrays[0].shape[2] == n_c
            for k, row in enumerate(rows.tolist()):
                one = kernel_arrays(alone[int(r.index[row])])
                for got, want in zip(arrays, one, strict=True):
                    assert got[k].tobytes() == want[0].tobytes()  # bit for bit, signs of zeros too
                for got in arrays[:3]:  # W, g and b without -0.0
                    assert not np.signbit(got[k][got[k] == 0]).any()
                seen += 1
        if HAVE_NUMBA:  # the same function interpreted, on the same inputs
            d, n_q, nb = r.dim, r.n_q, len(r)
            order = np.argsort(r.n_c, kind="stable")
            w_at = np.cumsum(r.n_c[order] * n_q) - r.n_c[order] * n_q
            outs = []
            for f in (contact_arrays_into, interpreted(contact_arrays_into)):
                o = (np.empty(int(r.n_c.sum()) * n_q), np.empty(int(r.n_c.sum())), np.empty((nb, n_q)), np.empty(nb),
                     np.empty((nb, d)))
                hand = np.zeros((0, d)) if r.hand_velocity is None else r.hand_velocity
                f(r.points, r.normals, hand, r.first, r.n_c, r.gravity, r.external_wrench, r.mass, r.center_of_mass,
                  r.acceleration, order, w_at, 1e-12, *o)
                outs.append(o)
            for a, b in zip(*outs, strict=True):
                np.testing.assert_array_equal(a, b)
    assert seen == len(records)


def test_the_batch_process_keeps_its_memory() -> None:
    """The command line's choice of pyarrow pool: jemalloc where pyarrow has it, else the system's."""
    from quasigrasp.files.parquet import prefer_steady_memory_pool

    before = pa.default_memory_pool()
    try:
        name = prefer_steady_memory_pool()
        assert name == pa.default_memory_pool().backend_name
        assert name == ("jemalloc" if "jemalloc" in pa.supported_memory_backends() else "system")
    finally:
        pa.set_memory_pool(before)


def test_a_chunk_beyond_the_list_offsets_is_built_in_ranges(monkeypatch, records) -> None:
    """A chunk whose list columns would pass their 32-bit offsets is made as consecutive ranges of records
    (blocks and error records alike), joined in index order without a reordering take: the same table."""
    from quasigrasp.batch.records import analyze_columns, error_result
    from quasigrasp.files import batch_output
    from quasigrasp.files.grasp_columns import columns_from_records

    groups, _ = columns_from_records(records[:-6])
    blocks, others = analyze_columns(groups, [])
    assert not others and len(blocks) > 2
    n = len(records)
    others = {i: error_result(i, GraspInputError("points", "bad")) for i in range(n - 6, n)}
    rows = np.arange(n)
    whole = batch_output.encode_results("parquet", blocks, others, 0, rows)
    monkeypatch.setattr(batch_output, "_LIST_LIMIT", 50)  # a few records a range
    parts = batch_output.encode_results("parquet", blocks, others, 0, rows)
    assert parts.column("forces").num_chunks > 10
    assert parts.equals(whole) and whole.column("index").to_pylist() == list(range(n))
    assert [r["ok"] for r in parts.to_pylist()] == [True] * (n - 6) + [False] * 6
