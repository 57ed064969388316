"""One chunk of a batch run: what to compute (:class:`Options`), the chunk (:class:`Task`), and its
results (:func:`analyze_task`, :func:`run_task`): what the workers of :mod:`quasigrasp.batch.run` and the
supervised children of :mod:`quasigrasp.batch.supervise` run.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from ..files.batch_output import ResultBlock, encode_results
from ..files.batch_records import RawRecords, parse_chunk, parse_exact
from ..files.grasp_columns import columns_from_records
from ..files.grasp_file import grasp_from_dict
from ..validation import GraspInputError
from .records import Watch, analyze_columns, analyze_records, error_result, over_size

__all__ = ["Options", "Task", "analyze_raw", "analyze_table", "analyze_task", "run_task"]


@dataclass(frozen=True)
class Options:
    """What to compute: ``fast`` (the compiled kernels' core keys) or the full analysis on ``engine``,
    keeping only ``sections`` (all when empty); a record of more than ``max_contacts`` contacts
    (default :data:`~quasigrasp.closure.size.MAX_CONTACTS`) is an error record."""

    fast: bool = False
    sections: tuple[str, ...] = ()
    engine: str = "highs"
    max_contacts: int | None = None


@dataclass
class Task:
    """One chunk of work: records ``start`` .. ``start + count - 1``; JSON records as their raw
    text (``rows``, ``raws``), Parquet ones read where the task runs (``path``)."""

    start: int
    count: int
    kind: str  # "lines", "list" or "parquet"
    rows: list[int] | None = None
    raws: list[Any] | None = None
    path: str | None = None


_SOURCES: dict[str, Any] = {}


def _parquet_source(path: str) -> Any:
    """A Parquet source per process and file (its last row group kept: consecutive tasks read it once)."""
    from ..files.parquet import ParquetSource

    src = _SOURCES.get(path)
    if src is None:
        for old in _SOURCES.values():
            old.close()
        _SOURCES.clear()
        src = _SOURCES[path] = ParquetSource(path)
    return src


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """The garbage collector off: parsed records hold no cycles, and its walks over them doubled the
    time of the parse."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def analyze_task(task: Task, options: Options) -> tuple[list[ResultBlock], dict[int, dict], list[int]]:
    """The results of one chunk: blocks of arrays (``--fast``) and dictionaries (index -> result), and
    each record's line or row."""
    with _collector_paused():
        if task.kind == "parquet":
            assert task.path is not None
            table = _parquet_source(task.path).read_range(task.start, task.count)
            return analyze_table(table, task.start, options)
        assert task.rows is not None and task.raws is not None
        return analyze_raw(RawRecords(task.start, task.rows, task.raws, task.kind), options)


def locate_errors(task: Task, results: dict[int, dict], rows: list[int]) -> None:
    """Each bad record of a chunk with where it is in INPUT, whichever step refused it: ``line``
    (JSON lines) or ``row`` (Parquet); a JSON list's element has its index only."""
    key = {"lines": "line", "parquet": "row"}.get(task.kind)
    if key is None:
        return
    for i, r in results.items():
        if not r["ok"] and key not in r:
            r[key] = rows[i - task.start]


def run_task(task: Task, options: Options, encoding: str) -> tuple[Any, int, int]:
    """One chunk analysed and encoded for its output (:func:`~quasigrasp.files.batch_output.encode_results`):
    ``(payload, records, bad records)``. What workers run."""
    blocks, others, rows = analyze_task(task, options)
    locate_errors(task, others, rows)
    bad = sum(1 for r in others.values() if not r["ok"])
    return encode_results(encoding, blocks, others, task.start, rows), len(rows), bad


def analyze_raw(chunk: RawRecords, options: Options, watch: Watch | None = None
                ) -> tuple[list[ResultBlock], dict[int, dict], list[int]]:
    """The results of a chunk of JSON records (see :func:`analyze_task`; ``watch``: see
    :func:`~quasigrasp.batch.records.analyze_columns`); where each bad record is, its line, is
    added once for all by :func:`locate_errors`."""
    if not options.fast:
        objs, _ = parse_chunk(chunk, fast=False)
        out = analyze_records(objs, options.engine, options.sections, start=chunk.start,
                              max_contacts=options.max_contacts)
        return [], {r["index"]: r for r in out}, chunk.rows
    objs, colons = parse_chunk(chunk)
    groups, slow = columns_from_records(objs, start=chunk.start, colons=colons)
    results: dict[int, dict] = {}
    objects = []
    for k in slow:
        index = chunk.start + k
        try:
            record = objs[k]
            if isinstance(record, GraspInputError):
                raise record
            if colons[k] >= 0:  # read by orjson: the standard parser has the last word
                record = parse_exact(chunk.kind, chunk.rows[k], chunk.raws[k])
            objects.append((index, grasp_from_dict(record)))
        except Exception as exc:  # never lose the other records
            results[index] = error_result(index, exc)
    groups, objects, refused = over_size(groups, objects, options.max_contacts)
    for index, exc in refused:
        results[index] = error_result(index, exc)
    blocks, more = analyze_columns(groups, objects, options.sections, options.max_contacts, watch)
    results.update(more)
    return blocks, results, chunk.rows


def analyze_table(table: Any, start: int, options: Options, watch: Watch | None = None
                  ) -> tuple[list[ResultBlock], dict[int, dict], list[int]]:
    """The results of a chunk of Parquet rows (a pyarrow table of the grasp schema; record ``k``
    has index ``start + k``; ``watch``: see :func:`~quasigrasp.batch.records.analyze_columns`)."""
    from ..files.parquet import ragged_from_arrow, row_to_dict

    n = table.num_rows
    rows = list(range(start, start + n))
    if not options.fast:
        records: list[Any] = []
        for k in range(n):
            try:
                records.append(row_to_dict(table, k))
            except GraspInputError as exc:
                records.append(exc)
        full = analyze_records(records, options.engine, options.sections, start=start,
                               max_contacts=options.max_contacts)
        return [], {r["index"]: r for r in full}, rows
    ragged, slow = ragged_from_arrow(table, start)
    results: dict[int, dict] = {}
    objects = []
    for k in slow:
        try:
            objects.append((start + k, grasp_from_dict(row_to_dict(table, k))))
        except Exception as exc:
            results[start + k] = error_result(start + k, exc)
    _, objects, refused = over_size([], objects, options.max_contacts)
    for index, exc in refused:
        results[index] = error_result(index, exc)
    blocks, more = analyze_columns([], objects, options.sections, options.max_contacts, watch, ragged)
    results.update(more)
    return blocks, results, rows


def _warm_kernels() -> None:
    """Load the three batch kernels (from numba's cache) with one tiny call each."""
    import numpy as np

    from .. import batch_kernels as bk

    w = np.array([[[0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, -0.5]]])
    g, b, length = np.array([[-0.5, -1.0, -0.5]]), np.zeros((1, 3)), np.ones(1)
    with contextlib.suppress(Exception):
        _warm_inputs()
        bk.predict_motion_batch(w, g, b, length_scale=length)
        bk.form_closure_batch(w, length_scale=length)
        bk.strong_force_closure_batch(w, g, length_scale=length)


def _warm_inputs() -> None:
    """Load the compiled construction of the kernels' inputs (one call on a tiny grasp)."""
    import numpy as np

    from ..files.grasp_columns import ContactColumns
    from .records import kernel_arrays

    one = np.array([[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]])
    kernel_arrays(ContactColumns(2, 3, np.zeros(1, dtype=np.int64), one, -one + 0.5, external_wrench=np.zeros((1, 3))))
