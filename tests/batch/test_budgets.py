"""Per-record budgets of ``quasigrasp batch``: ``--max-contacts`` and ``--record-timeout`` make a record
over them an error record in its place, and the run goes on; every other record gets exactly the
result of a run without the budget."""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from _batchdata import read_jsonl, subprocess_env, synthetic, write_jsonl

from quasigrasp.analysis import analyze
from quasigrasp.batch import analyze_file
from quasigrasp.cli import main
from quasigrasp.files.grasp_file import grasp_from_dict
from quasigrasp.files.parquet import write_parquet
from quasigrasp.validation import GraspInputError

LIMIT = 10
#: a matrix-form record (its contacts: the columns; the slow path of --fast)
MATRIX = {"wrench_matrix": [[1.0] * 12, [0.0] * 12, [0.0] * 12], "external_wrench": [-1.0, 0.0, 0.0]}
#: what stands in for a slow record in the reference runs (the others' results do not depend on it)
STAND_IN = {"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]},
                                         {"point": [0, 0.5], "normal": [1, 0]}], "external_wrench": [-0.5, -1, -0.5]}


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(["batch", *args])
    out, err = capsys.readouterr()
    return code, out, err


def n_contacts(record: dict) -> int:
    return len(record["contacts"]) if "contacts" in record else len(record["wrench_matrix"][0])


def over(n_c: int, limit: int = LIMIT) -> str:
    return f"contacts: {n_c} contacts exceed max_contacts = {limit} (--max-contacts raises it)"


def timed_out(seconds: float) -> str:
    return f"record_timeout: analysis exceeded {seconds:g} s"


def spatial(n_c: int, seed: int = 0, cheap: bool = False) -> dict:
    """A spatial grasp of ``n_c`` contacts: random on a sphere (slow to analyse when large), or ``cheap``:
    clustered, pushed away from its contacts (the kernels see at once that it is unstable)."""
    rng = np.random.default_rng(seed)
    if cheap:
        p = np.tile([1.0, 0.0, 0.0], (n_c, 1)) + 1e-3 * rng.normal(size=(n_c, 3))
        n, w = np.tile([-1.0, 0.0, 0.0], (n_c, 1)), [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    else:
        p = rng.normal(size=(n_c, 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        n, w = -p + 0.35 * rng.normal(size=(n_c, 3)), rng.normal(size=6).tolist()
    contacts = [{"point": a.tolist(), "normal": b.tolist()} for a, b in zip(p, n, strict=True)]
    return {"dimension": 3, "contacts": contacts, "external_wrench": list(w)}


#: about 2 s of the full analysis (HiGHS, on one core); with --fast too (above 256 contacts a grasp
#: goes to the full analysis one by one, not to the dense kernels)
SLOW_FULL = spatial(30_000, seed=1)
SLOW_FAST = SLOW_FULL
#: one by one as well with --fast, but 20 ms
CHEAP_FAST = spatial(300, seed=3, cheap=True)


def reference(records: list, slow: set[int], tmp_path: Path, name: str, **kw) -> list[dict]:
    """The results of a run without a time limit, of ``records`` with those at ``slow`` replaced."""
    path = write_jsonl(tmp_path / f"{name}.ref.jsonl", [STAND_IN if k in slow else r for k, r in enumerate(records)])
    analyze_file(path, tmp_path / f"{name}.ref.out.jsonl", progress=False, **kw)
    return read_jsonl(tmp_path / f"{name}.ref.out.jsonl")


def expect(ref: list[dict], errors: dict[int, str], where: str | None = "line") -> list[dict]:
    """``ref`` with the records at ``errors`` bad: with their line (JSON lines), their row (Parquet
    input) or only their index (a JSON list)."""
    out = [dict(r) for r in ref]
    for i, message in errors.items():
        place = {"line": {"line": i + 1}, "row": {"row": i}, None: {}}[where]
        out[i] = {"index": i, "ok": False, "error": message, **place}
    return out


# ------------------------------------------------------------------------------ --max-contacts
@pytest.fixture(scope="module")
def sized() -> list[dict]:
    recs = synthetic(36, seed=5)
    recs.insert(7, MATRIX)
    return recs


@pytest.mark.parametrize("fast", [False, True], ids=["full", "fast"])
def test_max_contacts_in_json_lines_and_lists(sized, tmp_path, fast) -> None:
    big = {k for k, r in enumerate(sized) if n_contacts(r) > LIMIT}
    assert 8 <= len(big) <= 28 and 7 in big
    jsonl = write_jsonl(tmp_path / "g.jsonl", sized)
    listed = tmp_path / "g.json"
    listed.write_text(json.dumps(sized, indent=1))
    analyze_file(jsonl, tmp_path / "ref.jsonl", fast=fast, progress=False)
    ref = read_jsonl(tmp_path / "ref.jsonl")
    assert all(r["ok"] for r in ref)
    errors = {k: over(n_contacts(sized[k])) for k in sorted(big)}
    for src, where in ((jsonl, "line"), (listed, None)):
        out = tmp_path / f"{src.name}.out.jsonl"
        summary = analyze_file(src, out, fast=fast, max_contacts=LIMIT, chunk_size=9, progress=False)
        assert (summary.records, summary.bad, summary.timed_out) == (len(sized), len(big), 0)
        assert read_jsonl(out) == expect(ref, errors, where)
    # a record of exactly max_contacts contacts passes
    at = next(k for k, r in enumerate(sized) if n_contacts(r) == 12)
    summary = analyze_file(jsonl, tmp_path / "12.jsonl", fast=fast, max_contacts=12, progress=False)
    assert read_jsonl(tmp_path / "12.jsonl")[at] == ref[at]
    assert summary.bad == sum(n_contacts(r) > 12 for r in sized)


@pytest.mark.parametrize("fast", [False, True], ids=["full", "fast"])
def test_max_contacts_in_parquet(sized, tmp_path, fast) -> None:
    recs = [r for r in sized if "contacts" in r]  # (the matrix form has no Parquet row)
    src = tmp_path / "g.parquet"
    write_parquet(src, recs, row_group_size=7)
    big = [k for k, r in enumerate(recs) if n_contacts(r) > LIMIT]
    analyze_file(src, tmp_path / "ref.jsonl", fast=fast, progress=False)
    ref = read_jsonl(tmp_path / "ref.jsonl")
    summary = analyze_file(src, tmp_path / "out.jsonl", fast=fast, max_contacts=LIMIT, chunk_size=10, progress=False)
    assert summary.bad == len(big)
    assert read_jsonl(tmp_path / "out.jsonl") == expect(ref, {k: over(n_contacts(recs[k])) for k in big}, "row")
    # into Parquet: the row column holds each record's row
    analyze_file(src, tmp_path / "out.parquet", fast=fast, max_contacts=LIMIT, chunk_size=10, progress=False)
    rows = pq.read_table(tmp_path / "out.parquet").to_pylist()
    assert [(r["index"], r["row"], r["ok"], r["error"]) for r in rows if not r["ok"]] == [
        (k, k, False, over(n_contacts(recs[k]))) for k in big]
    assert [r["ok"] for r in rows] == [k not in big for k in range(len(recs))]


def test_over_size_grasps_reach_no_kernel(sized, tmp_path, monkeypatch) -> None:
    from quasigrasp.batch import records as batch_records

    seen: list[int] = []
    for name in ("closures_batch", "_closures_prepared"):  # (checked inputs, and the batch's own)
        kernel = getattr(batch_records.bk, name)

        def spy(w, *args, kernel=kernel, **kw):
            seen.append(w.shape[2])
            return kernel(w, *args, **kw)

        monkeypatch.setattr(batch_records.bk, name, spy)
    src = write_jsonl(tmp_path / "g.jsonl", sized)
    summary = analyze_file(src, tmp_path / "out.jsonl", fast=True, max_contacts=LIMIT, progress=False)
    assert summary.bad > 0 and seen and max(seen) <= LIMIT
    seen.clear()
    analyze_file(src, tmp_path / "all.jsonl", fast=True, progress=False)
    assert max(seen) == max(n_contacts(r) for r in sized)


def test_max_contacts_on_the_command_line(sized, tmp_path, capsys) -> None:
    src = write_jsonl(tmp_path / "g.jsonl", sized)
    code, out, err = run([str(src), "--fast", "--max-contacts", str(LIMIT)], capsys)
    big = [k for k, r in enumerate(sized) if n_contacts(r) > LIMIT]
    assert code == 2 and err == f"quasigrasp: {len(big)} of {len(sized)} records had errors\n"
    res = [json.loads(x) for x in out.splitlines()]
    assert [r["index"] for r in res if not r["ok"]] == big
    assert res[7] == {"index": 7, "ok": False, "error": over(12), "line": 8}
    # the default is the library's MAX_CONTACTS: nothing here is over it
    code, _, err = run([str(src), "--fast"], capsys)
    assert code == 0, err


def test_max_contacts_is_part_of_a_resumable_run(sized, tmp_path) -> None:
    from quasigrasp.batch.run import Options, _run_record

    src = write_jsonl(tmp_path / "g.jsonl", sized)
    out = tmp_path / "out.jsonl"
    analyze_file(src, out, fast=True, max_contacts=LIMIT, chunk_size=5, progress=False)
    whole = out.read_bytes()
    out.write_bytes(b"".join(whole.splitlines(keepends=True)[:10]))  # what an interrupted run left
    (tmp_path / "out.jsonl.run.json").write_text(json.dumps(_run_record(str(src), Options(True, (), "highs", LIMIT))))
    with pytest.raises(GraspInputError, match=r"was started by another run \(max_contacts differ"):
        analyze_file(src, out, fast=True, max_contacts=LIMIT + 1, resume=True, progress=False)
    summary = analyze_file(src, out, fast=True, max_contacts=LIMIT, resume=True, chunk_size=5, progress=False)
    assert summary.computed == len(sized) - 10 and out.read_bytes() == whole


# ------------------------------------------------------------------------------ bad values
@pytest.mark.parametrize(("args", "message"), [
    (["--max-contacts", "0"], "Invalid value for '--max-contacts': 0 is not in the range x>=1."),
    (["--max-contacts", "many"], "Invalid value for '--max-contacts': 'many' is not a valid integer range."),
    (["--record-timeout", "0"], "Invalid value for '--record-timeout': 0.0 is not in the range x>0.0."),
    (["--record-timeout", "-2"], "Invalid value for '--record-timeout': -2.0 is not in the range x>0.0."),
    (["--record-timeout", "soon"], "Invalid value for '--record-timeout': 'soon' is not a valid float range."),
])
def test_bad_option_values(tmp_path, capsys, args, message) -> None:
    src = write_jsonl(tmp_path / "g.jsonl", synthetic(3))
    code, out, err = run([str(src), *args], capsys)
    assert (code, out) == (2, "")
    assert err == f"quasigrasp: error: {message} (see 'quasigrasp batch --help')\n"


@pytest.mark.parametrize("value", ["nan", "inf"])
def test_record_timeout_must_be_finite(tmp_path, capsys, value) -> None:
    src = write_jsonl(tmp_path / "g.jsonl", synthetic(3))
    code, out, err = run([str(src), "--record-timeout", value], capsys)
    assert (code, out) == (2, "")
    assert err == f"quasigrasp: error: --record-timeout: expected a positive number of seconds, got {value}\n"


def test_api_values_and_dask(tmp_path, capsys) -> None:
    src = write_jsonl(tmp_path / "g.jsonl", synthetic(3))
    with pytest.raises(GraspInputError, match=r"^max_contacts: expected a positive integer, got 0$"):
        analyze_file(src, fast=True, max_contacts=0, progress=False)
    with pytest.raises(GraspInputError, match=r"^--record-timeout: expected a positive number of seconds, got True$"):
        analyze_file(src, fast=True, record_timeout=True, progress=False)
    code, out, err = run([str(src), "--fast", "--dask", "local", "--record-timeout", "5"], capsys)
    assert (code, out) == (2, "")
    assert err == "quasigrasp: error: --record-timeout: is not enforced on Dask workers: use --workers N, not --dask\n"


def test_without_a_timeout_no_supervisor(tmp_path, monkeypatch) -> None:
    """The usual run does not go through the supervised children."""
    from quasigrasp.batch import supervise

    def refuse(*args, **kw):
        raise AssertionError("the supervisor was used")

    monkeypatch.setattr(supervise, "Supervised", refuse)
    src = write_jsonl(tmp_path / "g.jsonl", synthetic(5))
    assert analyze_file(src, tmp_path / "o.jsonl", fast=True, progress=False).records == 5
    with pytest.raises(AssertionError, match="the supervisor was used"):
        analyze_file(src, tmp_path / "p.jsonl", fast=True, record_timeout=9.0, progress=False)


# ------------------------------------------------------------------------------ --record-timeout
class Timed:
    """A binary stream that notes when each chunk of results was written (and what)."""

    def __init__(self, on_write=None) -> None:
        self.writes: list[tuple[float, bytes]] = []
        self.on_write = on_write

    def write(self, data: bytes) -> int:
        self.writes.append((time.monotonic(), bytes(data)))
        if self.on_write is not None:
            self.on_write(data)
        return len(data)

    def flush(self) -> None:
        pass

    def results(self) -> list[dict]:
        return [json.loads(x) for _, d in self.writes for x in d.splitlines()]


def test_a_slow_record_times_out_full_analysis(tmp_path) -> None:
    """A grasp of 30,000 contacts (about 2 s of the full analysis) with a limit of 0.4 s: its chunk is
    written about 0.4 s after the one before; the records around it are those of a run without the limit."""
    recs = synthetic(8, seed=7)
    recs.insert(4, SLOW_FULL)
    src = write_jsonl(tmp_path / "g.jsonl", recs)
    stream = Timed()
    summary = analyze_file(src, None, record_timeout=0.4, chunk_size=1, stdout=stream, progress=False)
    assert (summary.records, summary.bad, summary.timed_out) == (9, 1, 1)
    assert stream.results() == expect(reference(recs, {4}, tmp_path, "full"), {4: timed_out(0.4)})
    assert len(stream.writes) == 9
    held = stream.writes[4][0] - stream.writes[3][0]  # how long record 4 held the run
    assert 0.35 <= held < 1.2, held


def test_fast_slow_record_times_out_alone(tmp_path) -> None:
    """--fast, Parquet input: the slow grasp of 30,000 contacts (analysed alone: more than 256
    contacts) times out at 0.5 s; the kernel groups around it and a cheap 300-contact grasp give the
    results of a run without the limit."""
    recs = synthetic(30, seed=8)
    recs[12:12] = [CHEAP_FAST]
    recs[20:20] = [SLOW_FAST]
    slow = recs.index(SLOW_FAST)
    src = tmp_path / "g.parquet"
    write_parquet(src, recs, row_group_size=8)
    summary = analyze_file(src, tmp_path / "out.jsonl", fast=True, record_timeout=0.5, chunk_size=64, progress=False)
    assert (summary.records, summary.bad, summary.timed_out) == (len(recs), 1, 1)
    ref = reference(recs, {slow}, tmp_path, "group", fast=True)
    assert ref[12]["n_c"] == 300 and ref[12]["ok"] and ref[12]["engine"] == "highs"
    full = analyze(grasp_from_dict(CHEAP_FAST)).to_dict()  # the core keys of the full analysis
    assert {k: ref[12][k] for k in ("closure", "motion")} == {k: full[k] for k in ("closure", "motion")}
    assert read_jsonl(tmp_path / "out.jsonl") == expect(ref, {slow: timed_out(0.5)}, "row")


def test_kernel_group_over_its_budget_is_run_again_one_by_one(tmp_path) -> None:
    """--fast with 10 µs a record: the kernel group of two 256-contact grasps (about a millisecond each,
    reading, checks and kernels) is over its 20 µs, so each is run again alone and times out on its
    own: one record each, in order, exactly once (wherever the child is stopped, reading or in the
    kernels, the answer is the same). The budget is far below a record's time, but a result that
    reaches the parent before it has looked at the clock is kept (it is finished), and on a loaded
    machine (the suite's two workers on two cores) the parent may look a few milliseconds late: then
    that record is its result of a run without the budget. Either way each record is one of the two,
    and the summary counts the ones that timed out."""
    recs = [spatial(256, seed=2), spatial(256, seed=4)]
    src = write_jsonl(tmp_path / "g.jsonl", recs)
    summary = analyze_file(src, tmp_path / "out.jsonl", fast=True, record_timeout=1e-5, chunk_size=8,
                           progress=False)
    out = read_jsonl(tmp_path / "out.jsonl")
    ref = reference(recs, set(), tmp_path, "group", fast=True)
    error = {"ok": False, "error": timed_out(1e-5)}
    assert [r["index"] for r in out] == [0, 1]
    for i in range(2):
        assert out[i] in ({"index": i, **error, "line": i + 1}, ref[i])
    stopped = sum(not r["ok"] for r in out)
    assert ref[0]["ok"] and ref[1]["ok"]
    assert (summary.records, summary.bad, summary.timed_out) == (2, stopped, stopped)


def test_two_workers_with_a_timeout(tmp_path, capsys) -> None:
    recs = synthetic(40, seed=9)
    recs[5:5] = [SLOW_FAST]
    recs[31:31] = [SLOW_FAST]
    recs[33:33] = [CHEAP_FAST]
    slow = {5, 31}
    src = write_jsonl(tmp_path / "g.jsonl", recs)
    out = tmp_path / "out.jsonl"
    code, _, err = run([str(src), "--fast", "-o", str(out), "--workers", "2", "--chunk-size", "8",
                        "--record-timeout", "0.5", "--quiet"], capsys)
    assert code == 2 and err == f"quasigrasp: 2 of {len(recs)} records had errors (2 over --record-timeout)\n"
    ref = reference(recs, slow, tmp_path, "two", fast=True)
    assert read_jsonl(out) == expect(ref, {i: timed_out(0.5) for i in slow})
    assert not (tmp_path / "out.jsonl.run.json").exists()


def test_a_worker_that_dies_is_an_error_record(tmp_path) -> None:
    """The child killed from outside while on record 3: that record says so, the run goes on."""
    recs = synthetic(7, seed=10)
    recs.insert(3, SLOW_FULL)
    src = write_jsonl(tmp_path / "g.jsonl", recs)

    def kill_soon(data: bytes) -> None:
        if data.startswith(b'{"index":2,') or data.startswith(b'{"index": 2,'):
            def kill() -> None:
                for child in multiprocessing.active_children():
                    if child.name == "quasigrasp-batch":
                        os.kill(child.pid, signal.SIGKILL)
            threading.Timer(0.3, kill).start()

    stream = Timed(kill_soon)
    summary = analyze_file(src, None, record_timeout=60.0, chunk_size=1, stdout=stream, progress=False)
    assert (summary.records, summary.bad, summary.timed_out) == (8, 1, 0)
    assert stream.results() == expect(reference(recs, {3}, tmp_path, "died"),
                                      {3: "internal: worker died (killed by SIGKILL)"})


def test_resume_after_a_run_with_a_timed_out_record(tmp_path) -> None:
    recs = synthetic(200, seed=12)
    recs.insert(3, SLOW_FULL)
    src = write_jsonl(tmp_path / "g.jsonl", recs)
    out = tmp_path / "out.jsonl"
    args = [str(src), "-o", str(out), "--chunk-size", "1", "--record-timeout", "0.4", "--quiet"]
    proc = subprocess.Popen([sys.executable, "-m", "quasigrasp", "batch", *args], env=subprocess_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    end = time.monotonic() + 120
    while not (out.exists() and out.read_bytes().count(b"\n") >= 6):
        assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
        assert time.monotonic() < end, "timed out"
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    kept = read_jsonl(out)
    assert 6 <= len(kept) < len(recs) and kept[3]["error"] == timed_out(0.4)
    summary = analyze_file(src, out, resume=True, chunk_size=1, record_timeout=0.4, progress=False)
    assert summary.computed == len(recs) - len(kept) and summary.records == len(recs)
    assert summary.bad == 1 and summary.timed_out == 0
    assert read_jsonl(out) == expect(reference(recs, {3}, tmp_path, "resume"), {3: timed_out(0.4)})
    assert not (tmp_path / "out.jsonl.run.json").exists()


def test_over_size_parquet_rows_get_no_kernel_inputs(sized, tmp_path, monkeypatch) -> None:
    """From Parquet, a grasp over max_contacts (or too big for the dense kernels) is refused, or sent
    one by one, before its kernel inputs are made."""
    from quasigrasp.batch import records as batch_records

    seen: list[int] = []
    stacks = batch_records.kernel_stacks

    def spy(r):
        seen.extend(r.n_c.tolist())
        return stacks(r)

    monkeypatch.setattr(batch_records, "kernel_stacks", spy)
    recs = [r for r in sized if "contacts" in r]
    src = tmp_path / "g.parquet"
    write_parquet(src, recs, row_group_size=7)
    summary = analyze_file(src, tmp_path / "out.jsonl", fast=True, max_contacts=LIMIT, progress=False)
    assert summary.bad == sum(n_contacts(r) > LIMIT for r in recs) > 0
    assert seen and max(seen) <= LIMIT
