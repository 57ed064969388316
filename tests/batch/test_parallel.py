"""``--workers 2`` and a Dask ``LocalCluster`` give the serial run's results, in the same order."""

from __future__ import annotations

import pyarrow.parquet as pq
import pytest
from _batchdata import cli

from quasigrasp.batch import analyze_file


@pytest.fixture(scope="module")
def serial(dataset, tmp_path_factory) -> dict[str, bytes]:
    folder = tmp_path_factory.mktemp("serial")
    out = {}
    for name in ("jsonl", "parquet"):
        analyze_file(dataset[name], folder / f"{name}.jsonl", fast=True, chunk_size=30, progress=False)
        out[name] = (folder / f"{name}.jsonl").read_bytes()
    return out


def test_two_local_workers(dataset, serial, tmp_path) -> None:
    """Parquet rows read by the workers themselves, results written in order by the parent."""
    proc = cli([str(dataset["parquet"]), "--fast", "-o", str(tmp_path / "p.jsonl"), "--workers", "2",
                "--chunk-size", "17"])
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "p.jsonl").read_bytes() == serial["parquet"]


@pytest.mark.slow
def test_two_local_workers_json_lines_and_parquet_output(dataset, serial, tmp_path) -> None:
    proc = cli([str(dataset["jsonl"]), "--fast", "-o", str(tmp_path / "j.jsonl"), "--workers", "2",
                "--chunk-size", "17"])
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "j.jsonl").read_bytes() == serial["jsonl"]
    proc = cli([str(dataset["parquet"]), "--fast", "-o", str(tmp_path / "w.parquet"), "--workers", "2",
                "--chunk-size", "64"])
    assert proc.returncode == 0, proc.stderr
    analyze_file(dataset["parquet"], tmp_path / "s.parquet", fast=True, progress=False)
    assert pq.read_table(tmp_path / "w.parquet").equals(pq.read_table(tmp_path / "s.parquet"))


@pytest.mark.slow
def test_dask_local_cluster(dataset, serial, tmp_path) -> None:
    for name in ("jsonl", "parquet"):
        out = tmp_path / f"{name}.jsonl"
        summary = analyze_file(dataset[name], out, fast=True, dask="local", workers=2, chunk_size=25, progress=False)
        assert summary.records == 240 and summary.bad == 0
        assert out.read_bytes() == serial[name]


@pytest.mark.slow
def test_dask_scheduler_address(dataset, serial, tmp_path) -> None:
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None) as cluster:
        proc = cli([str(dataset["parquet"]), "--fast", "-o", str(tmp_path / "d.jsonl"), "--dask",
                    cluster.scheduler_address, "--chunk-size", "40"])
        assert proc.returncode == 0, proc.stderr
        assert (tmp_path / "d.jsonl").read_bytes() == serial["parquet"]
