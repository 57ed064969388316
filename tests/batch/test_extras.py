"""Without the ``dataset`` extra: Parquet and Dask say which extra to install (one line, exit 2);
JSON lines still work, with the standard JSON parser."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from _batchdata import BAD, subprocess_env, synthetic, write_jsonl


def _run(hidden: list[str], args: list[str]) -> subprocess.CompletedProcess:
    code = ("import sys\n" + "".join(f"sys.modules[{m!r}] = None\n" for m in hidden)
            + "from quasigrasp.cli import main\n" + f"sys.exit(main(['batch', *{args!r}]))")
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                          env=subprocess_env(), check=False)


@pytest.mark.parametrize("target", ["in", "out"])
def test_parquet_without_pyarrow_names_the_extra(tmp_path, target) -> None:
    src = write_jsonl(tmp_path / "g.jsonl", synthetic(3))
    args = [str(tmp_path / "g.parquet")] if target == "in" else [str(src), "-o", str(tmp_path / "r.parquet")]
    (tmp_path / "g.parquet").write_bytes(b"")
    out = _run(["pyarrow", "pyarrow.parquet"], args)
    assert out.returncode == 2
    assert out.stderr == "quasigrasp batch needs pyarrow for .parquet: pip install 'quasigrasp[dataset]'\n"
    assert out.stdout == "" and not (tmp_path / "r.parquet").exists()


def test_dask_without_distributed_names_the_extra(tmp_path) -> None:
    src = write_jsonl(tmp_path / "g.jsonl", synthetic(3))
    out = _run(["distributed"], [str(src), "--fast", "--dask", "local"])
    assert (out.returncode, out.stdout) == (2, "")
    assert out.stderr == ("quasigrasp batch needs dask.distributed for --dask: "
                          "pip install 'quasigrasp[dataset]'\n")


def test_json_lines_without_orjson(tmp_path) -> None:
    recs = synthetic(30)
    recs.insert(4, BAD[0][0])
    src = write_jsonl(tmp_path / "g.jsonl", recs, {9: '{"dimension": 2, "dimension": 3}', 10: "nope"})
    plain = _run(["orjson"], [str(src), "--fast", "-o", str(tmp_path / "plain.jsonl")])
    fast = _run([], [str(src), "--fast", "-o", str(tmp_path / "fast.jsonl")])
    assert plain.returncode == fast.returncode == 2, (plain.stderr, fast.stderr)
    assert plain.stderr == fast.stderr == "quasigrasp: 3 of 33 records had errors\n"
    a = [json.loads(x) for x in (tmp_path / "plain.jsonl").read_text().splitlines()]
    b = [json.loads(x) for x in (tmp_path / "fast.jsonl").read_text().splitlines()]
    assert a == b and a[9]["error"] == "line: 10: duplicate key 'dimension'"
    assert (tmp_path / "plain.jsonl").read_text().startswith('{"index": 0, "ok": true')  # the standard encoder
