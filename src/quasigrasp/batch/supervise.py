"""Supervised child processes for ``record_timeout``: no record holds a batch run for more than about its budget.

Compiled code and HiGHS cannot be interrupted from Python, so the budget is enforced from outside:
:class:`Supervised` runs the chunks in ``workers`` spawned child processes, one *job* at a time each
(a chunk, or some of its records). The child tells the parent through its pipe which *unit* of work
it starts, and when (the reading of the job; then each record of the full analysis, or in ``--fast``
each kernel group and each grasp analysed alone), handing over the results of the units it ended.
A unit of n records has ``n * record_timeout`` seconds; the parent kills a child whose unit is over
it (or finds one dead), starts a fresh one, and:

* a unit of one record makes that record the error record ``record_timeout: analysis exceeded S s``
  (a child that died: ``internal: worker died (...)``);
* a unit of several (a kernel group, the reading of a job) has each of its records run again, as a
  job of its own: only the record at fault times out;
* the job's records not finished go on as one job; those finished are kept, not computed again.

Each chunk's results are merged and encoded in the parent, in record order: the output is that of
a run without the limit, but for the records over it.
"""

from __future__ import annotations

import collections
import contextlib
import dataclasses
import heapq
import itertools
import multiprocessing
import signal
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from typing import Any

import numpy as np

from ..files.batch_output import ResultBlock, encode_results
from ..files.batch_records import RawRecords
from ..validation import GraspInputError
from .chunk import (
    Options,
    Task,
    _collector_paused,
    _parquet_source,
    _warm_kernels,
    analyze_raw,
    analyze_table,
    locate_errors,
)
from .records import error_result

__all__ = ["STARTUP_SECONDS", "Supervised"]

#: seconds a child may take to start (imports, the compiled kernels loaded) before the run gives up
STARTUP_SECONDS = 300.0
#: the longest the parent sleeps between two looks at its children (and at a stop signal)
_TICK = 0.25


# ------------------------------------------------------------------------------ the child
class _Reporter:
    """The child's side of the pipe: each unit as it starts (its records' indices and the time), with
    the results finished since the last message; ``real`` maps the indices of a job of some records
    (analysed as records 0, 1, ...) to theirs."""

    def __init__(self, conn: Connection, real: np.ndarray | None = None) -> None:
        self.conn, self.real = conn, real
        self.unit: list[int] | None = None
        self._blocks: set[int] = set()  # ids of the blocks sent
        self._sent: set[int] = set()  # keys of the results sent
        self._seen = 0  # results of the watched dictionary looked at (it only grows)

    def __call__(self, index: Sequence[int] | np.ndarray, blocks: list[ResultBlock], out: dict[int, dict]) -> None:
        """The :data:`~quasigrasp.batch.records.Watch` of the kernels."""
        self.begin(self._real(index), blocks, out)

    def _real(self, index: Sequence[int] | np.ndarray) -> list[int]:
        idx = np.asarray(index, dtype=np.int64)
        return (self.real[idx] if self.real is not None else idx).tolist()

    def _new(self, blocks: list[ResultBlock], results: dict[int, dict], whole: bool) -> tuple[list, dict]:
        """The blocks and results not sent yet (``whole``: look at every result, else only at those
        added to ``results`` since the last call)."""
        new_blocks = [b for b in blocks if id(b) not in self._blocks]
        self._blocks.update(id(b) for b in new_blocks)
        if whole:
            fresh = [(k, r) for k, r in results.items() if k not in self._sent]
        else:
            fresh = [(k, r) for k, r in itertools.islice(results.items(), self._seen, None) if k not in self._sent]
            self._seen = len(results)
        self._sent.update(k for k, _ in fresh)
        if self.real is None:
            return new_blocks, dict(fresh)
        real = self.real
        return ([dataclasses.replace(b, index=real[b.index]) for b in new_blocks],
                {int(real[k]): {**r, "index": int(real[k])} for k, r in fresh})

    def begin(self, unit: list[int], blocks: list[ResultBlock] | None = None,
              results: dict[int, dict] | None = None) -> None:
        """Unit ``unit`` starts (nothing is said when it is the one under way: its clock runs on)."""
        if not unit or unit == self.unit:
            return
        self.unit = unit
        new = self._new(blocks or [], results if results is not None else {}, whole=False)
        self.conn.send(("unit", unit, time.monotonic(), *new))

    def end(self, blocks: list[ResultBlock], results: dict[int, dict]) -> None:
        self.conn.send(("end", *self._new(blocks, results, whole=True)))


def _run_job(conn: Connection, task: Task, index: list[int] | None, options: Options) -> None:
    """One job: the records of ``task`` (``index`` their indices when they are not ``task.start`` on:
    some records of a chunk; JSON ones carried in ``task``, Parquet ones rows of its range)."""
    real = list(range(task.start, task.start + task.count)) if index is None else index
    rep = _Reporter(conn, np.asarray(index, dtype=np.int64) if index is not None and options.fast else None)
    rep.begin(real)  # the reading of the job
    table = None
    if task.kind == "parquet":
        assert task.path is not None
        table = _parquet_source(task.path).read_range(task.start, task.count)
        if index is not None:
            table = table.take([i - task.start for i in index])
    else:
        assert task.rows is not None and task.raws is not None
    if not options.fast:  # the full analysis: each record a unit
        blocks: list[ResultBlock] = []
        results: dict[int, dict] = {}
        for k, i in enumerate(real):
            rep.begin([i], blocks, results)
            if table is not None:
                b, r, _ = analyze_table(table.slice(k, 1), i, options)
            else:
                assert task.rows is not None and task.raws is not None
                b, r, _ = analyze_raw(RawRecords(i, [task.rows[k]], [task.raws[k]], task.kind), options)
            blocks.extend(b)
            results.update(r)
        rep.end(blocks, results)
        return
    start = task.start if index is None else 0
    if table is not None:
        blocks, results, _ = analyze_table(table, start, options, rep)
    else:
        assert task.rows is not None and task.raws is not None
        blocks, results, _ = analyze_raw(RawRecords(start, task.rows, task.raws, task.kind), options, rep)
    rep.end(blocks, results)


def _warm_up(options: Options, one_thread: bool) -> None:
    """What a child loads before its first record (not on any record's clock)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent stops the run cleanly
    from ..files.parquet import prefer_steady_memory_pool

    prefer_steady_memory_pool()  # a child reads its chunks itself
    if one_thread:
        with contextlib.suppress(Exception):
            import numba

            numba.set_num_threads(1)  # one process per core
    from .. import batch_kernels

    batch_kernels.warm_up()
    _warm_kernels()
    if not options.fast:
        from .records import analyze_records

        tiny = {"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]},
                                             {"point": [0, 0.5], "normal": [1, 0]}],
                "external_wrench": [-0.5, -1, -0.5]}
        with contextlib.suppress(Exception):
            list(analyze_records([tiny], options.engine))


def child_main(conn: Connection, options: Options, one_thread: bool) -> None:
    """A supervised child: jobs from ``conn`` until None (or the parent is gone)."""
    _warm_up(options, one_thread)
    conn.send(("ready",))
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError):
            return
        if job is None:
            return
        task, index = job
        try:
            with _collector_paused():
                _run_job(conn, task, index, options)
        except BaseException as exc:  # the run itself failed (not a record): the parent raises it
            with contextlib.suppress(Exception):
                conn.send(("error", type(exc).__name__, getattr(exc, "field", None), getattr(exc, "problem", None),
                           str(exc)))
            return


# ------------------------------------------------------------------------------ the parent
@dataclass
class _Chunk:
    """A chunk under way: which of its records have results (``seen``), the results, its jobs not done."""

    task: Task
    seq: int
    seen: np.ndarray
    blocks: list[ResultBlock] = field(default_factory=list)
    results: dict[int, dict] = field(default_factory=dict)
    jobs: int = 0

    def add(self, blocks: list[ResultBlock], results: dict[int, dict]) -> None:
        start = self.task.start
        for b in blocks:
            if len(b):
                self.seen[b.index - start] = True
                self.blocks.append(b)
        for i, r in results.items():
            self.seen[i - start] = True
            self.results[i] = r



@dataclass
class _Job:
    """Records of a chunk to analyse together (``index`` None: all of them)."""

    chunk: _Chunk
    index: list[int] | None

    def indices(self) -> list[int]:
        t = self.chunk.task
        return list(range(t.start, t.start + t.count)) if self.index is None else self.index

    def message(self) -> tuple[Task, list[int] | None]:
        t = self.chunk.task
        if self.index is None or t.kind == "parquet":
            return t, self.index
        assert t.rows is not None and t.raws is not None
        pos = [i - t.start for i in self.index]
        return Task(t.start, len(pos), t.kind, [t.rows[p] for p in pos], [t.raws[p] for p in pos]), self.index


class _Child:
    """A child process, its pipe, its job and the unit it is on (since when, on the child's clock)."""

    def __init__(self, ctx: Any, options: Options, one_thread: bool) -> None:
        self.conn, theirs = ctx.Pipe()
        self.proc = ctx.Process(target=child_main, args=(theirs, options, one_thread), daemon=True,
                                name="quasigrasp-batch")
        self.proc.start()
        theirs.close()
        self.started = time.monotonic()
        self.ready = False
        self.job: _Job | None = None
        self.unit: list[int] = []
        self.since = 0.0

    def deadline(self, budget: float) -> float:
        if not self.ready:
            return self.started + STARTUP_SECONDS
        if self.job is None:
            return float("inf")
        return self.since + budget * max(len(self.unit), 1)

    def end(self, kill: bool) -> None:
        if kill:
            with contextlib.suppress(Exception):
                self.proc.kill()
        self.proc.join(5.0)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join(5.0)
        self.conn.close()


def _how(code: int | None) -> str:
    if code is not None and code < 0:
        with contextlib.suppress(ValueError):
            return f"killed by {signal.Signals(-code).name}"
    return f"exit code {code}" if code is not None else "its pipe closed"


class Supervised:
    """The chunks analysed in ``workers`` supervised child processes, each unit of work under its budget
    (see the module docstring); ``timed_out`` counts the records over it."""

    def __init__(self, workers: int, options: Options, encoding: str, record_timeout: float) -> None:
        self.options, self.encoding, self.budget = options, encoding, record_timeout
        self.window = 2 * workers
        self.timed_out = 0
        self._one_thread = workers > 1
        self._ctx = multiprocessing.get_context("spawn")
        self._queue: list[tuple[int, int, _Job]] = []
        self._order = itertools.count()
        self.children = [self._spawn() for _ in range(workers)]

    def _spawn(self) -> _Child:
        return _Child(self._ctx, self.options, self._one_thread)

    def _put(self, chunk: _Chunk, index: list[int] | None) -> None:
        chunk.jobs += 1
        heapq.heappush(self._queue, (chunk.seq, next(self._order), _Job(chunk, index)))

    def map(self, tasks: Iterator[Task], stop: Callable[[], bool]) -> Iterator[tuple[Task, Any]]:
        inflight: collections.deque[_Chunk] = collections.deque()
        more, seq = True, itertools.count()
        while True:
            while more and len(inflight) < self.window and not stop():
                task = next(tasks, None)
                if task is None:
                    more = False
                    break
                chunk = _Chunk(task, next(seq), np.zeros(task.count, dtype=np.bool_))
                inflight.append(chunk)
                self._put(chunk, None)
            self._dispatch()  # (before the writing: the children work meanwhile)
            if inflight and inflight[0].jobs == 0:
                chunk = inflight.popleft()
                yield chunk.task, self._encode(chunk)
                continue
            if not inflight:
                if not more or stop():
                    return
                continue
            self._watch()

    def _encode(self, chunk: _Chunk) -> tuple[Any, int, int]:
        task = chunk.task
        for p in np.flatnonzero(~chunk.seen).tolist():  # (cannot happen: every record is accounted for)
            i = task.start + p
            chunk.results[i] = {"index": i, "ok": False, "error": "internal: no result"}
        rows = task.rows if task.kind != "parquet" and task.rows is not None else \
            list(range(task.start, task.start + task.count))
        locate_errors(task, chunk.results, rows)
        bad = sum(1 for r in chunk.results.values() if not r["ok"])
        return encode_results(self.encoding, chunk.blocks, chunk.results, task.start, rows), task.count, bad

    def _dispatch(self) -> None:
        for c in self.children:
            if not self._queue:
                return
            if c.ready and c.job is None:
                entry = heapq.heappop(self._queue)
                job = entry[2]
                try:
                    c.conn.send(job.message())
                except OSError:  # the child is gone (:meth:`_watch` replaces it): the job waits for another
                    heapq.heappush(self._queue, entry)
                    continue
                c.job, c.unit, c.since = job, job.indices(), time.monotonic()

    def _watch(self) -> None:
        """Wait for a message, a death or the nearest deadline; then deal with each."""
        now = time.monotonic()
        soonest = min(c.deadline(self.budget) for c in self.children)
        objects: list[Any] = [c.conn for c in self.children] + [c.proc.sentinel for c in self.children]
        wait(objects, timeout=min(max(soonest - now, 0.0), _TICK))
        for k, c in enumerate(self.children):
            if self._drain(c) and c.proc.exitcode is None:
                continue
            c.proc.join(1.0)
            code = c.proc.exitcode
            if not c.ready:
                c.end(kill=True)
                raise RuntimeError(f"a batch worker process could not start ({_how(code)})")
            self.children[k] = self._replace(c, f"internal: worker died ({_how(code)})")
        now = time.monotonic()
        for k, c in enumerate(self.children):
            if now > c.deadline(self.budget):
                if not c.ready:
                    raise RuntimeError(f"a batch worker process did not start in {STARTUP_SECONDS:g} s")
                self.children[k] = self._replace(c, None)

    def _drain(self, c: _Child) -> bool:
        """Handle what ``c`` has sent; False when its pipe is closed (it is gone)."""
        try:
            while c.conn.poll():
                self._handle(c, c.conn.recv())
        except (EOFError, OSError):
            return False
        return True

    def _handle(self, c: _Child, msg: tuple) -> None:
        kind = msg[0]
        if kind == "ready":
            c.ready = True
            return
        if kind == "error":
            _, name, field_, problem, text = msg
            if name == "GraspInputError" and field_ is not None and problem is not None:
                raise GraspInputError(field_, problem)
            raise RuntimeError(f"batch worker: {name}: {text}")
        job = c.job
        assert job is not None
        if kind == "unit":
            _, unit, since, blocks, results = msg
            job.chunk.add(blocks, results)
            c.unit, c.since = unit, min(since, time.monotonic())
        else:  # "end"
            _, blocks, results = msg
            job.chunk.add(blocks, results)
            job.chunk.jobs -= 1
            c.job, c.unit = None, []

    def _replace(self, c: _Child, died: str | None) -> _Child:
        """A fresh child for ``c`` (killed: over its budget, or ``died`` how); what ``c``'s job lacks goes on."""
        job, unit = c.job, c.unit
        c.end(kill=True)
        fresh = self._spawn()
        if job is None:
            return fresh
        chunk = job.chunk
        start = chunk.task.start
        unit = [i for i in unit if not chunk.seen[i - start]]
        at = set(unit)
        rest = [i for i in job.indices() if not chunk.seen[i - start] and i not in at]
        chunk.jobs -= 1
        if len(unit) == 1:
            i = unit[0]
            if died is None:
                self.timed_out += 1
                exc = GraspInputError("record_timeout", f"analysis exceeded {self.budget:g} s")
                chunk.add([], {i: error_result(i, exc)})
            else:
                chunk.add([], {i: {"index": i, "ok": False, "error": died}})
        else:
            for i in unit:  # each on its own: only the record at fault times out
                self._put(chunk, [i])
        if rest:
            self._put(chunk, rest)
        return fresh

    def close(self) -> None:
        for c in self.children:
            if c.ready and c.job is None and c.proc.is_alive():
                with contextlib.suppress(Exception):
                    c.conn.send(None)
        for c in self.children:
            c.end(kill=not (c.ready and c.job is None))
