"""Interrupted runs: after SIGKILL (and a torn last line) or SIGTERM, ``--resume`` analyses only the
missing records, and the finished OUTPUT is the one an uninterrupted run writes."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from _batchdata import subprocess_env, synthetic, write_jsonl

from quasigrasp.batch import analyze_file

N = 240
CHUNK = 6


@pytest.fixture(scope="module")
def source(tmp_path_factory) -> Path:
    return write_jsonl(tmp_path_factory.mktemp("resume") / "in.jsonl", synthetic(N, seed=11))


def _start(args: list[str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "quasigrasp", "batch", *args, "--quiet"], env=subprocess_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(proc: subprocess.Popen, done: callable, timeout: float = 120.0) -> None:
    """Until ``done()`` (then the run is still going: it was interrupted mid-run) or a timeout."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if done():
            assert proc.poll() is None, "the run finished before it could be interrupted"
            return
        if proc.poll() is not None:
            raise AssertionError(f"the run ended early: {proc.returncode} {proc.stderr.read()}")
        time.sleep(0.002)
    proc.kill()
    raise AssertionError("timed out")


def _lines(path: Path) -> int:
    try:
        return path.read_bytes().count(b"\n")
    except FileNotFoundError:
        return 0


def test_resume_after_sigkill_json_lines(source, tmp_path) -> None:
    out = tmp_path / "out.jsonl"
    proc = _start([str(source), "-o", str(out), "--chunk-size", str(CHUNK)])  # the full analysis: slow enough
    _wait_for(proc, lambda: _lines(out) >= 3 * CHUNK)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    kept = out.read_bytes()
    assert kept.count(b"\n") % CHUNK == 0 and kept.count(b"\n") < N  # whole chunks only
    with open(out, "ab") as f:  # what a crash in the middle of a write leaves: a torn line
        f.write(b'{"index": 999, "ok": tr')
    summary = analyze_file(source, out, resume=True, chunk_size=CHUNK, progress=False)
    assert summary.computed == N - kept.count(b"\n") and summary.records == N
    reference = analyze_file(source, tmp_path / "ref.jsonl", chunk_size=50, progress=False)
    assert reference.records == N
    assert out.read_bytes() == (tmp_path / "ref.jsonl").read_bytes()
    assert not (tmp_path / "out.jsonl.run.json").exists()


@pytest.mark.slow
def test_resume_after_sigkill_parquet(source, tmp_path) -> None:
    out = tmp_path / "out.parquet"
    parts = tmp_path / "out.parquet.parts"
    proc = _start([str(source), "-o", str(out), "--chunk-size", str(CHUNK)])
    _wait_for(proc, lambda: parts.is_dir() and len(list(parts.glob("part-*.arrow"))) >= 3)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert not out.exists()
    (parts / "part-000000000999-000000006.arrow.tmp").write_bytes(b"ARROW1 torn")  # a half-written part
    first = sorted(parts.glob("part-*.arrow"))[0]  # a part as an earlier version wrote it (Parquet) is kept too
    pq.write_table(pa.ipc.open_file(pa.OSFile(str(first))).read_all(), first.with_suffix(".parquet"))
    first.unlink()
    summary = analyze_file(source, out, resume=True, chunk_size=CHUNK, progress=False)
    assert 0 < summary.computed < N and summary.records == N and not parts.exists()
    analyze_file(source, tmp_path / "ref.parquet", chunk_size=40, progress=False)
    assert pq.read_table(out).equals(pq.read_table(tmp_path / "ref.parquet"))


def test_sigterm_stops_cleanly_and_resumes(source, tmp_path) -> None:
    out = tmp_path / "out.jsonl"
    proc = _start([str(source), "-o", str(out), "--chunk-size", str(CHUNK), "--fast"])
    _wait_for(proc, lambda: _lines(out) >= CHUNK)
    os.kill(proc.pid, signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.startswith("quasigrasp: stopped by SIGTERM after ") and "run the same command with --resume" in err
    done = _lines(out)
    assert done % CHUNK == 0 and done < N
    summary = analyze_file(source, out, fast=True, resume=True, chunk_size=CHUNK, progress=False)
    assert summary.computed == N - done
    analyze_file(source, tmp_path / "ref.jsonl", fast=True, progress=False)
    assert out.read_bytes() == (tmp_path / "ref.jsonl").read_bytes()
