"""Batch results on disk: JSON lines or Parquet, committed a whole chunk at a time, resumable.

* :class:`JsonLinesOutput` appends each chunk's lines in one write, then flushes them to disk
  (fsync). After a crash the file holds whole chunks and perhaps the start of one more;
  :meth:`JsonLinesOutput.open` with ``resume`` keeps its whole lines (the results of records
  0, 1, ... in order: each line must start with its ``{"index": N``), cuts a torn last line off
  and says how many records are done.
* :class:`ParquetOutput` writes each chunk as a part file in ``OUTPUT.parts/`` (Arrow IPC, each
  written in one piece: temporary file, fsync, rename) and, at the end, assembles the parts into
  the Parquet OUTPUT in one piece and removes the folder. On resume the parts from record 0 on count as done.

Both keep a small record of the run (``run.json``: the input and the options) beside the partial
output, removed once OUTPUT is complete, so that ``--resume`` refuses to go on with another run's
output. An existing OUTPUT (or a partial one) is refused unless ``resume`` or ``force``.

The Parquet results have the columns of :data:`RESULT_COLUMNS_TEXT`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import re
import shutil
import stat
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import check_output_target, file_kind, write_atomic
from ..validation import GraspInputError

try:
    import orjson as _orjson
except ImportError:  # pragma: no cover - exercised with the extra hidden
    _orjson = None

__all__ = ["RESULT_COLUMNS_TEXT", "JsonLinesOutput", "ParquetOutput", "ResultBlock", "StreamOutput", "blocks_table",
           "dumps_results", "encode_results", "merge_results", "open_output", "result_schema", "results_table"]

RESULT_COLUMNS_TEXT = """\
quasigrasp batch: Parquet output, one row per record of INPUT, in order
  index                 int64          the record's index in INPUT (0-based)
  ok                    bool           false: the record is bad, and error says why
  row                   int64          its line (JSON lines, 1-based), else its row or position (0-based)
  name                  string         the grasp's name, when it has one (full analysis)
  n_q, n_c              int64          the twist dimension (3 or 6) and the number of contacts
  closure               string         form, strong_force or force
  form_closure          bool           and measure (double): the form-closure test and its measure d
  strong_force_closure  bool           and objective (double): Theorem 3 and the LP's objective
  status                string         first_order_stable, indeterminate, unstable or infeasible
  q_dot                 list<double>   the object's twist (first_order_stable, indeterminate)
  forces                list<double>   the contact forces c_n (likewise)
  modes                 list<string>   maintained or breaking, per contact (likewise)
  engine                string         fast (--fast), or the LP engine of the full analysis
  error                 string         why a bad record is bad
  result                string         the full analysis as JSON (without --fast)
A column of a section left out by --only is null."""


#: the result columns written with a dictionary of their values (the strings, few distinct ones); the
#: numbers are not: trying a dictionary on them first took a third of a chunk's write
_DICTIONARY = ["closure", "status", "modes.list.element", "engine", "error", "name"]  # (a list's strings: by path)


def result_schema() -> Any:
    from .parquet import require_pyarrow

    pa = require_pyarrow()
    vec = pa.list_(pa.float64())
    return pa.schema([("index", pa.int64()), ("ok", pa.bool_()), ("row", pa.int64()), ("name", pa.string()),
                      ("n_q", pa.int64()), ("n_c", pa.int64()), ("closure", pa.string()),
                      ("form_closure", pa.bool_()), ("measure", pa.float64()),
                      ("strong_force_closure", pa.bool_()), ("objective", pa.float64()), ("status", pa.string()),
                      ("q_dot", vec), ("forces", vec), ("modes", pa.list_(pa.string())), ("engine", pa.string()),
                      ("error", pa.string()), ("result", pa.string())])


_SUMMARY_KEYS = frozenset(("index", "ok", "name", "n_q", "n_c", "closure", "form_closure", "strong_force_closure",
                           "motion", "engine", "error", "line", "row"))


def results_table(results: list[dict[str, Any]], rows: list[int] | None = None) -> Any:
    """The results (dictionaries, in order) as a table of :func:`result_schema`."""
    from .parquet import require_pyarrow

    pa = require_pyarrow()
    cols: dict[str, list[Any]] = {f.name: [] for f in result_schema()}
    for k, r in enumerate(results):
        fc = r.get("form_closure") or {}
        sfc = r.get("strong_force_closure") or {}
        m = r.get("motion") or {}
        cols["index"].append(r["index"])
        cols["ok"].append(r["ok"])
        cols["row"].append(rows[k] if rows is not None else r.get("line", r.get("row", r["index"])))
        cols["name"].append(r.get("name"))
        cols["n_q"].append(r.get("n_q"))
        cols["n_c"].append(r.get("n_c"))
        cols["closure"].append(r.get("closure"))
        cols["form_closure"].append(fc.get("form_closure"))
        cols["measure"].append(fc.get("measure"))
        cols["strong_force_closure"].append(sfc.get("strong_force_closure"))
        cols["objective"].append(sfc.get("objective"))
        cols["status"].append(m.get("status"))
        cols["q_dot"].append(m.get("object_velocity"))
        cols["forces"].append(m.get("contact_forces"))
        cols["modes"].append(m.get("contact_modes"))
        cols["engine"].append(r.get("engine"))
        cols["error"].append(r.get("error"))
        full = r["ok"] and r.get("engine") != "fast" and not _SUMMARY_KEYS.issuperset(r)
        cols["result"].append(dumps_results([r])[:-1].decode("utf-8") if full else None)
    schema = result_schema()
    return pa.table([pa.array(cols[f.name], type=f.type) for f in schema], schema=schema)


def dumps_results(results: Iterable[dict[str, Any]]) -> bytes:
    """JSON lines of ``results`` (orjson where installed, else the standard encoder: the same values)."""
    if _orjson is not None:
        dumps = _orjson.dumps
        return b"".join([dumps(r) + b"\n" for r in results])
    return "".join([json.dumps(r, allow_nan=False) + "\n" for r in results]).encode("utf-8")


CLOSURE_NAMES = ("form", "strong_force", "force", "none")
_FAST_KEYS = ("index", "ok", "n_q", "n_c", "engine")


@dataclass
class ResultBlock:
    """The ``--fast`` results of B grasps of one shape, as arrays (what the compiled kernels gave).

    ``index`` (B,); ``form_closure``, ``measure``, ``strong_force_closure``, ``objective`` (NaN: none)
    and ``closure`` (codes of :data:`CLOSURE_NAMES`) where computed, else None; ``status`` (codes of
    ``status_names``), ``q_dot`` (B, n_q), ``forces`` and ``maintained`` (B, n_c), which count where
    the status is first_order_stable (0) or indeterminate (1). ``sections``: the result keys kept
    (all when empty). :meth:`to_dicts` gives the results of :func:`quasigrasp.batch.analyze_records_fast`,
    :func:`blocks_table` the Parquet columns of a chunk's blocks, without a Python object per number.
    """

    index: np.ndarray
    n_q: int
    n_c: int
    sections: tuple[str, ...]
    status_names: dict[int, str]
    form_closure: np.ndarray | None = None
    measure: np.ndarray | None = None
    strong_force_closure: np.ndarray | None = None
    objective: np.ndarray | None = None
    closure: np.ndarray | None = None
    status: np.ndarray | None = None
    q_dot: np.ndarray | None = None
    forces: np.ndarray | None = None
    maintained: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.index.shape[0])

    def _keep(self, key: str) -> bool:
        return not self.sections or key in self.sections or key in _FAST_KEYS

    def to_dicts(self) -> list[dict[str, Any]]:
        nb = len(self)
        index = self.index.tolist()
        cols: list[tuple[str, list[Any]]] = []
        if self.form_closure is not None and self._keep("form_closure"):
            assert self.measure is not None
            cols.append(("form_closure", [{"form_closure": f, "measure": m} for f, m in
                                          zip(self.form_closure.tolist(), self.measure.tolist(), strict=True)]))
        if self.strong_force_closure is not None and self._keep("strong_force_closure"):
            assert self.objective is not None
            obj = [None if x != x or x in (float("inf"), float("-inf")) else x for x in self.objective.tolist()]
            cols.append(("strong_force_closure", [{"strong_force_closure": f, "objective": o} for f, o in
                                                  zip(self.strong_force_closure.tolist(), obj, strict=True)]))
        if self.closure is not None and self._keep("closure"):
            cols.append(("closure", [CLOSURE_NAMES[c] for c in self.closure.tolist()]))
        if self.status is not None and self._keep("motion"):
            assert self.q_dot is not None and self.forces is not None and self.maintained is not None
            names = self.status_names
            q, c, m = self.q_dot.tolist(), self.forces.tolist(), self.maintained.tolist()
            motion = []
            for k, code in enumerate(self.status.tolist()):
                if code == 0 or code == 1:
                    motion.append({"status": names[code], "object_velocity": q[k], "contact_forces": c[k],
                                   "contact_modes": ["maintained" if x else "breaking" for x in m[k]]})
                else:
                    motion.append({"status": names[code], "object_velocity": None, "contact_forces": None,
                                   "contact_modes": None})
            cols.append(("motion", motion))
        out = []
        n_q, n_c = self.n_q, self.n_c
        for k in range(nb):
            r: dict[str, Any] = {"index": index[k], "ok": True, "n_q": n_q, "n_c": n_c}
            for key, values in cols:
                r[key] = values[k]
            r["engine"] = "fast"
            out.append(r)
        return out


def _names(pa: Any, codes: np.ndarray, names: list[str]) -> Any:
    """Strings from codes (a dictionary array, cast: no Python string per value)."""
    return pa.DictionaryArray.from_arrays(pa.array(np.asarray(codes, dtype=np.int32)),
                                          pa.array(names, type=pa.string())).cast(pa.string())


#: the most values a list column of one table holds (its offsets are 32-bit)
_LIST_LIMIT = 2**31 - 1


def _ragged_take(values, starts, lengths, order):
    """The lists (``starts``, ``lengths`` into ``values``) in ``order``: ``(offsets, values)``."""
    lens = lengths[order]
    offsets = np.zeros(lens.size + 1, dtype=np.int64)
    np.cumsum(lens, out=offsets[1:])
    total = int(offsets[-1])
    at = np.repeat(starts[order] - offsets[:-1], lens) + np.arange(total)
    return offsets, values[at]


def blocks_table(blocks: Sequence[ResultBlock], rows: np.ndarray, start: int) -> Any:
    """The Parquet columns (:func:`result_schema`) of every result of ``blocks``, in index order, made
    at once (one set of arrays for the whole chunk: ``rows`` each record's line or row, record
    ``start`` first). Their lists must fit one column's 32-bit offsets (:func:`encode_results` cuts a
    chunk that would not into ranges of records)."""
    from .parquet import require_pyarrow

    pa = require_pyarrow()
    blocks = [b for b in blocks if len(b)]
    schema = result_schema()
    index = np.concatenate([b.index for b in blocks])
    order = np.argsort(index, kind="stable")
    nb = index.size
    n_q = np.concatenate([np.full(len(b), b.n_q, dtype=np.int64) for b in blocks])
    n_c = np.concatenate([np.full(len(b), b.n_c, dtype=np.int64) for b in blocks])
    first = blocks[0]

    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(b, name) for b in blocks])[order]

    cols: dict[str, Any] = {
        "index": pa.array(index[order]), "ok": pa.array(np.ones(nb, dtype=np.bool_)),
        "row": pa.array(np.asarray(rows, dtype=np.int64)[index[order] - start]), "n_q": pa.array(n_q[order]),
        "n_c": pa.array(n_c[order]), "engine": _names(pa, np.zeros(nb), ["fast"])}
    if first.form_closure is not None and first._keep("form_closure"):
        cols["form_closure"] = pa.array(cat("form_closure"))
        cols["measure"] = pa.array(cat("measure"), type=pa.float64())
    if first.strong_force_closure is not None and first._keep("strong_force_closure"):
        cols["strong_force_closure"] = pa.array(cat("strong_force_closure"))
        objective = cat("objective")
        cols["objective"] = pa.array(objective, mask=~np.isfinite(objective))
    if first.closure is not None and first._keep("closure"):
        cols["closure"] = _names(pa, cat("closure"), list(CLOSURE_NAMES))
    if first.status is not None and first._keep("motion"):
        codes = cat("status").astype(np.int64)
        top = max(first.status_names) + 1
        cols["status"] = _names(pa, codes, [first.status_names.get(i, "") for i in range(top)])
        none = pa.array((codes != 0) & (codes != 1))
        for name, key, width in (("q_dot", "q_dot", n_q), ("forces", "forces", n_c)):
            values = np.concatenate([getattr(b, key).reshape(-1) for b in blocks])
            starts = np.cumsum(width) - width
            offsets, picked = _ragged_take(values, starts, width, order)
            cols[name] = pa.ListArray.from_arrays(pa.array(offsets.astype(np.int32)), pa.array(picked), mask=none)
        maint = np.concatenate([b.maintained.reshape(-1) for b in blocks])
        offsets, picked = _ragged_take(maint, np.cumsum(n_c) - n_c, n_c, order)
        modes = _names(pa, np.where(picked, 0, 1), ["maintained", "breaking"])
        cols["modes"] = pa.ListArray.from_arrays(pa.array(offsets.astype(np.int32)), modes, mask=none)
    return pa.table([cols[f.name] if f.name in cols else pa.nulls(nb, f.type) for f in schema], schema=schema)


def merge_results(blocks: Sequence[ResultBlock], others: dict[int, dict[str, Any]]) -> list[dict[str, Any]]:
    """Every result as a dictionary, in index order."""
    out = dict(others)
    for b in blocks:
        for r in b.to_dicts():
            out[r["index"]] = r
    return [out[i] for i in sorted(out)]


def encode_results(encoding: str, blocks: Sequence[ResultBlock], others: dict[int, dict[str, Any]],
                   start: int, rows: Sequence[int]) -> Any:
    """What an output writes for a chunk (records ``start`` on, ``rows`` their lines or rows): JSON lines
    (bytes) for "jsonl", a table for "parquet" (made where the chunk was analysed: in a worker process,
    the parent only writes it). A chunk whose list columns would pass their 32-bit offsets is made as
    consecutive ranges of records, each a table in index order, joined without reordering."""
    if encoding != "parquet":
        return dumps_results(merge_results(blocks, others))
    from .parquet import require_pyarrow

    pa = require_pyarrow()
    rows_arr = np.asarray(rows, dtype=np.int64)
    full = [b for b in blocks if len(b)]
    index = np.concatenate([b.index for b in full] + [np.array(sorted(others), dtype=np.int64)])
    width = np.concatenate([np.full(len(b), max(b.n_q, b.n_c), dtype=np.int64) for b in full]
                           + [np.array([_list_values(others[i]) for i in sorted(others)], dtype=np.int64)])
    if int(width.sum()) <= _LIST_LIMIT:
        return _records_table(pa, full, others, rows_arr, start)
    order = np.argsort(index, kind="stable")
    ends = np.cumsum(width[order])
    tables, lo = [], 0
    while lo < order.size:  # ranges of records whose lists fit (a record alone always does)
        hi = max(lo + 1, int(np.searchsorted(ends, (ends[lo - 1] if lo else 0) + _LIST_LIMIT, side="right")))
        first, last = int(index[order[lo]]), int(index[order[hi - 1]])
        part = [_block_rows(b, (b.index >= first) & (b.index <= last)) for b in full]
        tables.append(_records_table(pa, [b for b in part if len(b)],
                                     {i: r for i, r in others.items() if first <= i <= last}, rows_arr, start))
        lo = hi
    return pa.concat_tables(tables)


def _list_values(result: dict[str, Any]) -> int:
    """The most entries a result dictionary puts in one list column (its forces, modes or q_dot)."""
    m = result.get("motion") or {}
    return max([len(m.get(k) or ()) for k in ("object_velocity", "contact_forces", "contact_modes")] + [0])


def _block_rows(b: ResultBlock, rows: np.ndarray) -> ResultBlock:
    """The results ``rows`` (a mask) of a block, as a block."""
    if rows.all():
        return b
    return dataclasses.replace(b, **{f.name: getattr(b, f.name)[rows] for f in dataclasses.fields(b)
                                     if isinstance(getattr(b, f.name), np.ndarray)})


def _records_table(pa: Any, blocks: list[ResultBlock], others: dict[int, dict[str, Any]], rows: np.ndarray,
                   start: int) -> Any:
    """The table of some blocks and result dictionaries, in index order (their lists must fit)."""
    tables = [blocks_table(blocks, rows, start)] if blocks else []
    if not others:  # (the blocks' table is in index order already)
        return tables[0] if tables else result_schema().empty_table()
    order = [np.sort(np.concatenate([b.index for b in blocks]))] if blocks else []
    keys = sorted(others)
    tables.append(results_table([others[i] for i in keys], [int(rows[i - start]) for i in keys]))
    order.append(np.array(keys, dtype=np.int64))
    table = pa.concat_tables(tables)
    return table.take(pa.array(np.argsort(np.concatenate(order), kind="stable")))


# ------------------------------------------------------------------------------ outputs
def _refuse(p: Path, field: str) -> GraspInputError:
    return GraspInputError(field, f"{p}: exists (use --resume to go on with it, or --force to overwrite)")


def _read_run(path: Path) -> dict[str, Any] | None:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _check_run(saved: dict[str, Any] | None, run: dict[str, Any], p: Path, field: str) -> None:
    if saved is not None and saved != run:
        differ = sorted(k for k in set(saved) | set(run) if saved.get(k) != run.get(k))
        raise GraspInputError(field, f"{p}: was started by another run ({', '.join(differ)} differ; "
                              "use --force to start again)")


def _fsync_dir(folder: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


class StreamOutput:
    """Results to a binary stream (stdout): not resumable."""

    resumable = False
    encoding = "jsonl"

    def __init__(self, stream: Any) -> None:
        self._stream = stream
        self.done = 0
        self.bad = 0

    def write(self, data: bytes, count: int, start: int) -> None:
        self._stream.write(data)
        self._stream.flush()
        self.done += count

    def finish(self) -> None:
        pass

    def close(self) -> None:
        pass


_LINE_START = re.compile(rb'\{"index": ?(\d+), ?"ok": ?(true|false)[,}]')


class JsonLinesOutput:
    """Results appended to a JSON-lines file, a whole chunk per write (see the module docstring)."""

    resumable = True
    encoding = "jsonl"

    def __init__(self, path: Path, fd: int, done: int, bad: int, run_file: Path) -> None:
        self.path, self._fd, self.done, self.bad, self._run_file = path, fd, done, bad, run_file

    @classmethod
    def open(cls, path: str | Path, run: dict[str, Any], *, resume: bool = False, force: bool = False,
             field: str = "-o") -> JsonLinesOutput:
        p = Path(path)
        run_file = p.with_name(p.name + ".run.json")
        exists = os.path.lexists(p)
        if exists or os.path.lexists(run_file):
            if force:
                check_output_target(p, field, force=True)
                for q in (p, run_file):
                    with contextlib.suppress(FileNotFoundError):
                        os.unlink(q)
                exists = False
            elif not resume:
                raise _refuse(p, field)
            else:
                _check_run(_read_run(run_file), run, p, field)
        else:
            check_output_target(p, field)
        if exists:
            st = os.lstat(p)
            if stat.S_ISLNK(st.st_mode):
                raise GraspInputError(field, f"{p}: is a symbolic link (use --force to replace the link itself)")
            if not stat.S_ISREG(st.st_mode):
                raise GraspInputError(field, f"{p}: not a regular file ({file_kind(st.st_mode)})")
        else:
            write_atomic(run_file, json.dumps(run, sort_keys=True) + "\n", force=True, field=field)
        flags = os.O_WRONLY | os.O_CREAT | os.O_APPEND | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_BINARY", 0)
        try:
            fd = os.open(p, flags, 0o666)
        except OSError as exc:
            raise GraspInputError(field, f"{p} cannot be written ({exc.strerror or exc.__class__.__name__})") from None
        try:
            done, bad = cls._kept(p, fd, field) if exists else (0, 0)
        except BaseException:
            os.close(fd)
            raise
        if not exists:
            _fsync_dir(p.parent if str(p.parent) else Path("."))
        return cls(p, fd, done, bad, run_file)

    @staticmethod
    def _kept(p: Path, fd: int, field: str) -> tuple[int, int]:
        """(records, bad ones) whose results are whole lines at the start of ``p``; the rest is cut off."""
        done, bad_records, good_end, pos = 0, 0, 0, 0
        carry = b""
        with open(p, "rb") as f:
            while True:
                block = f.read(1 << 22)
                if not block:
                    break
                data = carry + block
                lines = data.split(b"\n")
                carry = lines.pop()
                bad = False
                for line in lines:
                    m = _LINE_START.match(line)
                    if m is None or int(m.group(1)) != done or not line.endswith(b"}"):
                        bad = True
                        break
                    done += 1
                    bad_records += m.group(2) == b"false"
                    pos += len(line) + 1
                    good_end = pos
                if bad:
                    break
        size = os.fstat(fd).st_size
        if good_end < size:  # a torn last line (or what a power cut left): not counted, cut off
            try:
                os.ftruncate(fd, good_end)
                os.fsync(fd)
            except OSError as exc:
                raise GraspInputError(field, f"{p} cannot be written ({exc.strerror})") from None
        return done, bad_records

    def write(self, data: bytes, count: int, start: int) -> None:
        assert start == self.done, (start, self.done)
        view = memoryview(data)
        try:
            while view:
                view = view[os.write(self._fd, view):]
            os.fsync(self._fd)
        except OSError as exc:
            raise GraspInputError("-o", f"{self.path} cannot be written ({exc.strerror})") from None
        self.done += count

    def finish(self) -> None:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(self._run_file)
        _fsync_dir(self.path.parent if str(self.path.parent) else Path("."))

    def close(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1


_PART = re.compile(r"part-(\d{12})-(\d{9})\.(arrow|parquet)")  # (.parquet: the parts of earlier versions)


def _write_part(table: Any, path: str) -> None:
    """A chunk's results as an Arrow IPC file (uncompressed: a sixth of a Parquet part's time to write,
    a fifteenth to read back; only :meth:`ParquetOutput.finish` encodes Parquet, once)."""
    import pyarrow as pa

    with pa.OSFile(path, "wb") as sink, pa.ipc.new_file(sink, table.schema) as writer:
        writer.write_table(table)


def _part_oks(path: Path) -> np.ndarray:
    """The ``ok`` column of a part (memory-mapped: only that column's pages are read)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    if path.suffix == ".parquet":
        return pq.read_table(path, columns=["ok"]).column("ok").to_numpy(zero_copy_only=False)
    with pa.memory_map(str(path)) as source:
        return np.array(pa.ipc.open_file(source).read_all().column("ok").to_numpy(zero_copy_only=False))


def _read_part(path: Path) -> Any:
    """A part written by :func:`_write_part` (or a Parquet part of an earlier version), read whole."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    if path.suffix == ".parquet":
        return pq.read_table(path)
    with pa.OSFile(str(path)) as source:
        return pa.ipc.open_file(source).read_all()


class ParquetOutput:
    """Results as Parquet parts, one per chunk, assembled into OUTPUT by :meth:`finish`."""

    resumable = True
    encoding = "parquet"

    def __init__(self, path: Path, parts: Path, done: int, bad: int, pending: list[Path]) -> None:
        self.path, self.parts, self.done, self.bad = path, parts, done, bad
        self._pending = pending  # the parts written, in order

    @classmethod
    def open(cls, path: str | Path, run: dict[str, Any], *, resume: bool = False, force: bool = False,
             field: str = "-o") -> ParquetOutput:
        from .parquet import require_pyarrow

        require_pyarrow()
        p = Path(path)
        parts = p.with_name(p.name + ".parts")
        exists, partial = os.path.lexists(p), os.path.lexists(parts)
        if (exists or partial) and not resume and not force:
            raise _refuse(p if exists else parts, field)
        if force:  # (an existing OUTPUT is replaced at the end, in one piece)
            check_output_target(p, field, force=True)
            if partial:
                shutil.rmtree(parts, ignore_errors=True) if os.path.isdir(parts) else os.unlink(parts)
            partial = exists = False
        elif exists and not partial:
            check_output_target(p, field, force=True)  # (a regular file: resume finds it complete)
        else:
            check_output_target(p, field, force=exists)
        if partial:
            if not os.path.isdir(parts) or os.path.islink(parts):
                raise GraspInputError(field, f"{parts}: not a folder of parts (remove it, or use --force)")
            _check_run(_read_run(parts / "run.json"), run, p, field)
        elif exists:  # complete: nothing to do but say so
            return cls(p, parts, -1, 0, [])
        else:
            try:
                os.mkdir(parts)
            except OSError as exc:
                raise GraspInputError(field, f"{parts} cannot be made ({exc.strerror})") from None
            write_atomic(parts / "run.json", json.dumps(run, sort_keys=True) + "\n", force=True, field=field)
        done, bad, pending = cls._kept(parts)
        return cls(p, parts, done, bad, pending)

    @staticmethod
    def _kept(parts: Path) -> tuple[int, int, list[Path]]:
        """The parts from record 0 on, whole and readable; others (and temporary files) are removed."""

        found = []
        for entry in os.listdir(parts):
            m = _PART.fullmatch(entry)
            if m is None:
                if entry != "run.json":
                    with contextlib.suppress(OSError):
                        os.unlink(parts / entry)
                continue
            found.append((int(m.group(1)), int(m.group(2)), parts / entry))
        found.sort()
        done, bad, kept = 0, 0, []
        for start, count, path in found:
            ok = start == done
            if ok:
                try:
                    oks = _part_oks(path)
                    ok = len(oks) == count
                except Exception:
                    ok = False
            if not ok:
                with contextlib.suppress(OSError):
                    os.unlink(path)
                continue
            kept.append(path)
            done += count
            bad += count - int(oks.sum())
        return done, bad, kept

    def write(self, table: Any, count: int, start: int) -> None:

        assert start == self.done, (start, self.done)
        name = self.parts / f"part-{start:012d}-{count:09d}.arrow"
        write_atomic(name, lambda tmp: _write_part(table, tmp), force=True, field="-o")
        self._pending.append(name)
        self.done += count

    def finish(self) -> None:
        """Assemble the parts into OUTPUT (in one piece) and remove the folder of parts."""
        import pyarrow.parquet as pq

        if self.done < 0:
            return

        def writer(tmp: str) -> None:
            with pq.ParquetWriter(tmp, result_schema(), use_dictionary=_DICTIONARY) as out:
                for part in self._pending:
                    out.write_table(_read_part(part))

        write_atomic(self.path, writer, force=True, field="-o")
        shutil.rmtree(self.parts, ignore_errors=True)
        _fsync_dir(self.path.parent if str(self.path.parent) else Path("."))

    def close(self) -> None:
        pass


def open_output(path: str | None, run: dict[str, Any], *, resume: bool = False, force: bool = False,
                stdout: Any = None) -> StreamOutput | JsonLinesOutput | ParquetOutput:
    """The output for ``path`` (``.jsonl`` or ``.parquet``; None or "-": JSON lines on ``stdout``)."""
    if path is None or path == "-":
        if resume:
            raise GraspInputError("--resume", "needs -o OUTPUT (results on stdout cannot be resumed)")
        return StreamOutput(stdout)
    suffix = Path(path).suffix.lower()
    if suffix == ".parquet":
        return ParquetOutput.open(path, run, resume=resume, force=force)
    if suffix in (".jsonl", ".ndjson"):
        return JsonLinesOutput.open(path, run, resume=resume, force=force)
    shown = repr(suffix) if suffix else "none"
    raise GraspInputError("-o", f"unsupported suffix {shown} (use .jsonl or .parquet)")

