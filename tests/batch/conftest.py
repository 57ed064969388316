"""Fixtures of the batch tests; the helpers (``_batchdata``) become importable here."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from _batchdata import synthetic, write_jsonl  # noqa: E402


@pytest.fixture(autouse=True, scope="module")
def _one_numba_thread():
    """The batch kernels on one thread in these tests (the subprocesses too: NUMBA_NUM_THREADS=1): on a
    busy 2-core machine a parallel region waits for the other core, milliseconds per kernel call."""
    try:
        import numba
    except ImportError:
        yield
        return
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(before)


@pytest.fixture(scope="session")
def records() -> list[dict]:
    return synthetic(240)


@pytest.fixture(scope="session")
def dataset(tmp_path_factory, records) -> dict[str, Path]:
    """The synthetic records with bad ones among them, as JSON lines, a JSON list and Parquet."""
    from quasigrasp.files.parquet import write_parquet

    folder = tmp_path_factory.mktemp("dataset")
    good = records
    jsonl = write_jsonl(folder / "grasps.jsonl", good)
    lst = folder / "grasps.json"
    lst.write_text(json.dumps(good, indent=1))
    parquet = folder / "grasps.parquet"
    write_parquet(parquet, good, row_group_size=50)
    return {"jsonl": jsonl, "json": lst, "parquet": parquet}
