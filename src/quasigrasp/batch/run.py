"""Batch analysis of a whole file, a chunk at a time: streaming, resumable, in parallel.

:func:`analyze_file` reads INPUT (JSON lines, a JSON list, Parquet, or stdin) in chunks of
``chunk_size`` records, analyses each chunk (:func:`run_task`, :mod:`quasigrasp.batch.chunk`: in this
process, in ``workers`` local processes, or on a Dask cluster; with a ``record_timeout``, in supervised
child processes, :mod:`quasigrasp.batch.supervise`) and writes the results in record order, a whole chunk at a
time (:mod:`quasigrasp.files.batch_output`): memory does not grow with the number of records, and
an interrupted run with an OUTPUT file goes on where it stopped with ``resume=True``. SIGTERM and
SIGINT stop it cleanly after the chunks under way (the summary says so). The results do not
depend on how the work was split: every record is analysed on its own, and the shape groups of
the compiled kernels give each grasp the same answer whatever else is in its chunk.

:func:`analyze_partition` analyses one pandas or pyarrow partition, for Dask dataframes.
"""

from __future__ import annotations

import collections
import contextlib
import math
import numbers
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..closure import size
from ..files.batch_output import encode_results, open_output
from ..files.batch_records import open_batch_source, parse_chunk, parse_exact
from ..files.examples import resolve_input
from ..files.grasp_columns import columns_from_records
from ..validation import GraspInputError
from .chunk import Options, Task, _collector_paused, _warm_kernels, analyze_raw, analyze_table, analyze_task, run_task
from .records import error_result

__all__ = ["DEFAULT_CHUNK", "BatchSummary", "Options", "Task", "analyze_file", "analyze_partition", "analyze_raw",
           "analyze_table", "analyze_task", "convert_file", "run_task"]

#: records per chunk: the unit of work, of memory and of what a crash can lose
DEFAULT_CHUNK = 10_000


@dataclass
class BatchSummary:
    """What a run did: ``records`` in OUTPUT (or printed), ``computed`` by this run, ``bad`` ones
    among all (``timed_out`` of them over ``record_timeout`` in this run), wall ``seconds``;
    ``stopped`` the signal's name when one stopped it."""

    records: int = 0
    computed: int = 0
    bad: int = 0
    timed_out: int = 0
    seconds: float = 0.0
    stopped: str | None = None
    output: str | None = None
    complete: bool = True
    resumable: bool = False
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def rate(self) -> float:
        return self.computed / self.seconds if self.seconds > 0 else 0.0


def analyze_partition(partition: Any, start: int = 0, *, fast: bool = True, sections: tuple[str, ...] = (),
                      engine: str = "highs", max_contacts: int | None = None) -> Any:
    """The results of one partition of grasps (a pandas DataFrame, or a pyarrow Table or RecordBatch,
    with the columns of ``quasigrasp batch --schema``), as the same kind of frame with the result
    columns of the Parquet output (indices from ``start``; a grasp of more than ``max_contacts``
    contacts is an error row). For Dask::

        import dask.dataframe as dd
        from quasigrasp.batch import analyze_partition, result_meta
        results = dd.read_parquet("grasps.parquet").map_partitions(analyze_partition, meta=result_meta())
    """
    from ..files.parquet import require_pyarrow

    pa = require_pyarrow()
    pandas_in = not isinstance(partition, pa.Table | pa.RecordBatch)
    table = pa.Table.from_pandas(partition, preserve_index=False) if pandas_in else partition
    if isinstance(table, pa.RecordBatch):
        table = pa.Table.from_batches([table])
    blocks, others, rows = analyze_table(table, start, Options(fast, tuple(sections), engine, max_contacts))
    out = encode_results("parquet", blocks, others, start, rows)
    return out.to_pandas() if pandas_in else out


def result_meta() -> Any:
    """An empty pandas frame of the result columns (``meta=`` of Dask's ``map_partitions``)."""
    from ..files.batch_output import result_schema

    return result_schema().empty_table().to_pandas()


# ------------------------------------------------------------------------------ executors
class _Serial:
    def __init__(self, options: Options, encoding: str) -> None:
        self.options, self.encoding = options, encoding

    def map(self, tasks: Iterator[Task], stop: Callable[[], bool]) -> Iterator[tuple[Task, Any]]:
        for task in tasks:
            yield task, run_task(task, self.options, self.encoding)
            if stop():
                return

    def close(self) -> None:
        pass


def _worker_init() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent stops the run cleanly
    from ..files.parquet import prefer_steady_memory_pool

    prefer_steady_memory_pool()  # a worker reads its chunks itself
    with contextlib.suppress(Exception):
        import numba

        numba.set_num_threads(1)  # one process per core
    from .. import batch_kernels

    batch_kernels.warm_up()
    _warm_kernels()


class _Windowed:
    """Tasks submitted ahead (at most ``window`` in flight), results taken in order."""

    window = 2

    def _submit(self, task: Task) -> Any:  # pragma: no cover - overridden
        raise NotImplementedError

    @staticmethod
    def _result(future: Any) -> Any:
        return future.result()

    def map(self, tasks: Iterator[Task], stop: Callable[[], bool]) -> Iterator[tuple[Task, Any]]:
        pending: collections.deque[tuple[Task, Any]] = collections.deque()
        for task in tasks:
            pending.append((task, self._submit(task)))
            while len(pending) >= self.window or (pending and stop()):
                t, fut = pending.popleft()
                yield t, self._result(fut)
            if stop():
                break
        while pending:  # the chunks under way are finished and written
            t, fut = pending.popleft()
            yield t, self._result(fut)


class _Processes(_Windowed):
    def __init__(self, workers: int, options: Options, encoding: str) -> None:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        self.options, self.encoding = options, encoding
        self.window = 2 * workers
        self._pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                         initializer=_worker_init)

    def _submit(self, task: Task) -> Any:
        return self._pool.submit(run_task, task, self.options, self.encoding)

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class _Dask(_Windowed):
    def __init__(self, address: str, workers: int, options: Options, encoding: str) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            from ..files.parquet import MissingExtra

            raise MissingExtra("quasigrasp batch needs dask.distributed for --dask: "
                               "pip install 'quasigrasp[dataset]'") from None
        self.options, self.encoding = options, encoding
        self._cluster = None
        if address == "local":
            self._cluster = LocalCluster(n_workers=max(workers, 1), threads_per_worker=1, processes=True,
                                         host="127.0.0.1", dashboard_address=None)
            self._client = Client(self._cluster)
        else:
            try:
                self._client = Client(address, timeout=30)
            except (OSError, TimeoutError, ValueError) as exc:
                raise GraspInputError("--dask", f"cannot reach the scheduler at {address} ({exc})") from None
        n = len(self._client.scheduler_info().get("workers", {})) or 1
        self.window = 2 * n

    def _submit(self, task: Task) -> Any:
        return self._client.submit(run_task, task, self.options, self.encoding, pure=False)

    def close(self) -> None:
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


# ------------------------------------------------------------------------------ the run
class _Stop:
    """SIGTERM and SIGINT ask the run to stop after the chunks under way (a second SIGINT: at once)."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self._old: dict[int, Any] = {}

    def __call__(self, signum: int, frame: Any) -> None:
        if self.signum == signal.SIGINT and signum == signal.SIGINT:
            raise KeyboardInterrupt
        self.signum = signum

    def install(self) -> None:
        if threading.current_thread() is threading.main_thread():
            for s in (signal.SIGTERM, signal.SIGINT):
                self._old[s] = signal.signal(s, self)

    def restore(self) -> None:
        for s, h in self._old.items():
            signal.signal(s, h)

    def __bool__(self) -> bool:
        return self.signum is not None


class _Progress:
    """Records done, rate, errors and ETA on stderr (tqdm), when it is a terminal."""

    def __init__(self, enabled: bool, total: int | None, by_bytes: bool) -> None:
        self.bar = None
        self.by_bytes = by_bytes
        if not enabled:
            return
        try:
            from tqdm import tqdm
        except ImportError:
            return
        fmt = "{percentage:3.0f}%|{bar}| {desc} [{elapsed}<{remaining}]" if total else "{desc} [{elapsed}]"
        self.bar = tqdm(total=total, file=sys.stderr, bar_format=fmt, dynamic_ncols=True, mininterval=0.5,
                        leave=False)
        self.start = time.perf_counter()

    def update(self, done: int, records: int, bad: int, position: int | None) -> None:
        if self.bar is None:
            return
        rate = records / max(time.perf_counter() - self.start, 1e-9)
        self.bar.set_description_str(f"{done:,} records, {rate:,.0f}/s, {bad:,} errors", refresh=False)
        self.bar.update((position if self.by_bytes and position is not None else done) - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _run_record(input_path: str, options: Options) -> dict[str, Any]:
    run: dict[str, Any] = {"input": input_path, "fast": options.fast, "sections": sorted(options.sections),
                           "engine": "fast" if options.fast else options.engine}
    if options.max_contacts is not None and options.max_contacts != size.MAX_CONTACTS:
        run["max_contacts"] = options.max_contacts  # (the default is left out: older runs resume)
    if input_path != "-":
        st = os.stat(input_path)
        run.update(input=str(Path(input_path).resolve()), size=st.st_size, mtime_ns=st.st_mtime_ns)
    return run


def _is_parquet(path: str) -> bool:
    return path != "-" and Path(path).suffix.lower() == ".parquet"


def analyze_file(input: str | Path, output: str | Path | None = None, *, fast: bool = False,
                 sections: tuple[str, ...] = (), engine: str = "highs", resume: bool = False, force: bool = False,
                 workers: int = 1, dask: str | None = None, chunk_size: int = DEFAULT_CHUNK,
                 max_contacts: int | None = None, record_timeout: float | None = None,
                 progress: bool | None = None, stdin: Any = None, stdout: Any = None,
                 handle_signals: bool = True) -> BatchSummary:
    """Analyse every record of ``input`` into ``output`` (see the module docstring).

    ``input``: a ``.parquet`` file, a JSON-lines or JSON-list file, or ``"-"`` (``stdin``, a binary
    stream; default the process's). ``output``: a ``.jsonl`` or ``.parquet`` file, or None (JSON
    lines on ``stdout``). An existing output is refused unless ``resume`` (go on with it: only the
    records it lacks are analysed) or ``force`` (start again). ``workers`` local processes, or
    ``dask`` a scheduler's address (``"local"``: a LocalCluster of ``workers`` processes on this
    machine). ``progress``: a progress bar on stderr (default: when stderr is a terminal).

    Budgets per record: a record of more than ``max_contacts`` contacts (default
    :data:`~quasigrasp.closure.size.MAX_CONTACTS`) is the error record ``contacts: N contacts exceed
    max_contacts = M ...``, and reaches no analysis; with ``record_timeout`` (seconds), a record whose
    analysis takes longer is ``record_timeout: analysis exceeded S s`` (in ``--fast``, a kernel group
    gets S times its size, and one over it is run again a record at a time): the chunks then run in
    supervised child processes (:mod:`quasigrasp.batch.supervise`; not on ``dask``). Either way the
    run goes on with the next record.
    """
    input_s = str(input) if str(input) == "-" else str(resolve_input(input))  # example:NAME names a packaged file
    options = Options(fast, tuple(sections), engine, max_contacts)
    if max_contacts is not None:
        size.check_contacts(0, max_contacts)  # the limit itself: a positive integer
    if record_timeout is not None:
        if isinstance(record_timeout, bool) or not isinstance(record_timeout, numbers.Real) \
                or not math.isfinite(record_timeout) or record_timeout <= 0:
            raise GraspInputError("--record-timeout", f"expected a positive number of seconds, got {record_timeout!r}")
        if dask:
            raise GraspInputError("--record-timeout", "is not enforced on Dask workers: use --workers N, not --dask")
    if chunk_size < 1:
        raise GraspInputError("--chunk-size", f"must be at least 1, got {chunk_size}")
    if workers < 1:
        raise GraspInputError("--workers", f"must be at least 1, got {workers}")
    if fast or record_timeout is not None:
        # start-up: the compiled kernels loaded from their cache (or compiled, once, here: then the
        # worker processes load what this one wrote instead of each compiling them again)
        _warm_kernels()
    t0 = time.perf_counter()
    parquet = _is_parquet(input_s)
    if parquet:
        from ..files.parquet import ParquetSource

        source: Any = ParquetSource(input_s)
    else:
        source = open_batch_source(input_s, stdin)
    try:
        run = _run_record(input_s, options)
        out = open_output(None if output is None else str(output), run, resume=resume, force=force,
                          stdout=stdout if stdout is not None else sys.stdout.buffer)
        summary = BatchSummary(output=None if output is None else str(output), resumable=out.resumable)
        if out.done < 0:  # a complete Parquet OUTPUT: nothing left to do
            import pyarrow.parquet as pq

            oks = pq.read_table(str(output), columns=["ok"]).column("ok").to_numpy(zero_copy_only=False)
            summary.records, summary.bad = len(oks), int(len(oks) - oks.sum())
            summary.seconds = time.perf_counter() - t0
            return summary
        skip, bad = out.done, out.bad
        if parquet:
            tasks: Iterator[Task] = (Task(s, c, "parquet", path=input_s) for s, c in source.ranges(chunk_size, skip))
            total, by_bytes = source.num_rows, False
        else:
            tasks = (Task(ch.start, len(ch), ch.kind, ch.rows, ch.raws) for ch in source.chunks(chunk_size, skip))
            total, by_bytes = source.size, True
        show = sys.stderr.isatty() if progress is None else progress
        bar = _Progress(show, total, by_bytes)
        stop = _Stop()
        if handle_signals:
            stop.install()
        executor: Any
        if dask:
            executor = _Dask(dask, workers, options, out.encoding)
        elif record_timeout is not None:
            from .supervise import Supervised

            executor = Supervised(workers, options, out.encoding, float(record_timeout))
        elif workers > 1:
            executor = _Processes(workers, options, out.encoding)
        else:
            executor = _Serial(options, out.encoding)
        done = skip
        computed = 0
        try:
            with _collector_paused():
                for task, (payload, count, n_bad) in executor.map(tasks, lambda: bool(stop)):
                    out.write(payload, count, task.start)
                    done += count
                    computed += count
                    bad += n_bad
                    bar.update(done, computed, bad, getattr(source, "bytes_read", None))
            if not stop:
                out.finish()
        finally:
            bar.close()
            stop.restore()
            executor.close()
            out.close()
        summary.records, summary.computed, summary.bad = done, computed, bad
        summary.timed_out = getattr(executor, "timed_out", 0)
        summary.seconds = time.perf_counter() - t0
        if stop:
            summary.stopped = signal.Signals(stop.signum).name if stop.signum is not None else "signal"
            summary.complete = False
        return summary
    finally:
        source.close()


def convert_file(input: str | Path, output: str | Path, *, force: bool = False, chunk_size: int = DEFAULT_CHUNK,
                 stdin: Any = None, stdout: Any = None) -> BatchSummary:
    """Write the grasps of a JSON batch input as a Parquet file (no analysis); a record that has no
    Parquet form (bad, or not the contact form) becomes a row with its error in the ``error`` column
    (every index is kept, and analysing the file reports it), and its error result is printed as a
    JSON line on ``stdout``."""
    from ..files.batch_output import dumps_results
    from ..files.parquet import grasp_schema, require_pyarrow, table_from_records

    pq = require_pyarrow().parquet
    if Path(str(output)).suffix.lower() != ".parquet":
        raise GraspInputError("-o", "--convert writes a .parquet file")
    if _is_parquet(str(input)):
        raise GraspInputError("--convert", "reads JSON lines or a JSON list (the input is Parquet already)")
    from ..atomic import write_atomic

    t0 = time.perf_counter()
    summary = BatchSummary(output=str(output))
    stream = stdout if stdout is not None else sys.stdout.buffer
    with open_batch_source(str(input), stdin) as source:
        from ..atomic import check_output_target

        check_output_target(output, "-o", force)

        def writer(tmp: str) -> None:
            with pq.ParquetWriter(tmp, grasp_schema()) as w, _collector_paused():
                for chunk in source.chunks(chunk_size):
                    objs, colons = parse_chunk(chunk)
                    records: list[Any] = []
                    _, slow = columns_from_records(objs, colons=colons)
                    slow_set = set(slow)
                    for k, o in enumerate(objs):
                        if k in slow_set and not isinstance(o, GraspInputError) and colons[k] >= 0:
                            try:
                                o = parse_exact(chunk.kind, chunk.rows[k], chunk.raws[k])
                            except GraspInputError as exc:
                                o = exc
                        records.append(o)
                    table, bad = table_from_records(records, chunk.start)
                    w.write_table(table)
                    if bad:
                        lines = chunk.kind == "lines"
                        errors = [error_result(i, exc, {"line": chunk.rows[i - chunk.start]} if lines else None)
                                  for i, exc in bad]
                        stream.write(dumps_results(errors))
                        stream.flush()
                    summary.records += len(chunk)
                    summary.bad += len(bad)

        write_atomic(output, writer, force=force, field="-o")
    summary.computed = summary.records
    summary.seconds = time.perf_counter() - t0
    return summary
