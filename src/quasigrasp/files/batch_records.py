"""Batch files: many grasp records in one file, read a chunk at a time, each record parsed on its own.

A batch file is JSON lines (one grasp object per line, blank lines skipped) or one JSON list
of grasp objects. Either way a record that does not parse (bad UTF-8, malformed, nested too
deeply, a 5000-digit number) becomes a :class:`~quasigrasp.validation.GraspInputError` *in
its place*, so that no good record is lost (:mod:`quasigrasp.batch` turns it into an
``ok: false`` result). The parse errors are those of every other file (:mod:`.json_input`):
a line's name its line number (``line: 3: ...``), a list element's its position (``record 2: ...``).

The input is streamed (:class:`BatchSource`): read in blocks, cut into records, handed out in
chunks (:class:`RawRecords`) of the records' raw text; memory does not grow with the file, and
no file-size cap applies (one record above :data:`MAX_RECORD_BYTES` is refused, as a bad record).
A list is split by a vectorised scan of its brackets and strings (no recursion: a pathologically
nested element stays one element). Which form a file has is seen from its start: a first
non-blank character ``[`` makes it a list, unless the first line is a whole JSON value followed
by more lines (JSON lines whose first record is an array); a list whose brackets never balance
gives a file error when it has no whole element, else an error record for its unfinished end.

:func:`parse_chunk` parses with orjson where it is installed (a few times faster), falling back to
the standard parser (:func:`parse_exact`, whose errors are the reference) for every record orjson
refuses; orjson keeps the last of duplicate keys, so it also counts the ``:`` of each record, for
the caller to check (:mod:`.grasp_columns`).

>>> [r if not isinstance(r, Exception) else str(r) for r in read_records(b'{"a": 1}\\n\\n{"b": \\n')]
[{'a': 1}, 'line: 3: malformed JSON at column 6: Expecting value']
>>> read_records(b'[{"a": 1}, 2]')
[{'a': 1}, 2]
"""

from __future__ import annotations

import io
import os
import stat
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO, TextIO

import numpy as np

from ..atomic import file_kind
from ..validation import GraspInputError
from .examples import resolve_input
from .json_input import MAX_INPUT_BYTES, _cannot_read, decode_utf8, parse_json

try:  # the fast parser (the "dataset" extra); the standard one does the same, slower
    import orjson as _orjson
except ImportError:  # pragma: no cover - exercised with the extra hidden
    _orjson = None

__all__ = ["MAX_RECORD_BYTES", "BatchSource", "RawRecords", "open_batch_source", "open_regular", "parse_chunk",
           "parse_exact", "read_batch_file", "read_json_lines", "read_records"]

#: the longest record (a line, or a list element) read; a longer one is a bad record, skipped unread
MAX_RECORD_BYTES = MAX_INPUT_BYTES
#: bytes read at a time
BLOCK = 1 << 20
#: how much of a first line starting with "[" is held to tell a list from JSON lines
_SNIFF_LIMIT = 64 << 20
#: characters str.strip() removes that bytes.strip() keeps (ASCII file/group/record/unit separators)
_ODD_SPACE = frozenset(b"\x1c\x1d\x1e\x1f")


@dataclass
class RawRecords:
    """A chunk of records as read: ``start`` the index of the first, ``rows`` each one's line number
    (1-based, JSON lines) or position in the list (0-based), ``raws`` each one's text (the line, or
    the list element) or the GraspInputError that stops it being read (bad UTF-8, too long)."""

    start: int
    rows: list[int]
    raws: list[bytes | GraspInputError]
    kind: str  # "lines" or "list"

    def __len__(self) -> int:
        return len(self.raws)


def parse_exact(kind: str, row: int, raw: bytes | GraspInputError) -> Any:
    """The record ``raw`` parsed by the standard parser, with the reference errors (GraspInputError)."""
    if isinstance(raw, GraspInputError):
        raise raw
    if kind == "lines":
        text = decode_utf8(raw, "line", str(row)).strip()
        return parse_json(text, "line", str(row), one_line=True)
    return parse_json(raw, f"record {row}")


def parse_chunk(chunk: RawRecords, fast: bool = True) -> tuple[list[Any], list[int]]:
    """``(objects, colons)`` of a chunk: each record parsed (or its GraspInputError in its place).

    With orjson (and ``fast``), ``colons[k]`` is the number of ``:`` in record k's text (its keys,
    unless a string holds one; a duplicate key makes the parsed object have fewer); -1 where the
    standard parser read it (it refuses duplicates itself)."""
    objs: list[Any] = []
    colons: list[int] = []
    loads = _orjson.loads if (_orjson is not None and fast) else None
    kind = chunk.kind
    for row, raw in zip(chunk.rows, chunk.raws, strict=True):
        if loads is not None and not isinstance(raw, GraspInputError):
            try:
                objs.append(loads(raw))
                colons.append(raw.count(b":"))
                continue
            except ValueError:
                pass
        try:
            objs.append(parse_exact(kind, row, raw))
        except GraspInputError as exc:
            objs.append(exc)
        colons.append(-1)
    return objs, colons


# ------------------------------------------------------------------------------ opening
def open_regular(path: str | Path, field: str = "file") -> BinaryIO:
    """The regular file at ``path`` opened for reading, unbuffered; a missing or unreadable file,
    a FIFO, a device or a directory (checked before opening, and again on what was opened) raises
    GraspInputError(field). No size cap: a batch file is streamed. ``example:NAME``: the packaged example."""
    p = resolve_input(path, field)

    def check(st: os.stat_result) -> None:
        if not stat.S_ISREG(st.st_mode):
            raise GraspInputError(field, f"{p}: not a regular file ({file_kind(st.st_mode)})")

    try:
        check(os.stat(p))
        # O_NONBLOCK: should a FIFO take the file's place after the check, opening it does not hang
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except OSError as exc:
        raise _cannot_read(p, field, exc) from None
    try:
        check(os.fstat(fd))
        os.set_blocking(fd, True)
    except BaseException:
        os.close(fd)
        raise
    return os.fdopen(fd, "rb", buffering=0)


def open_batch_source(path: str | Path | None, stdin: BinaryIO | None = None) -> BatchSource:
    """The JSON batch input at ``path`` (a regular file), or ``stdin`` (a binary stream) when
    ``path`` is None or ``"-"``. Refusals raise GraspInputError("file")."""
    if path is None or str(path) == "-":
        stream = stdin if stdin is not None else _stdin_binary()
        return BatchSource(stream, "-", close=False)
    stream = open_regular(path)
    try:
        return BatchSource(stream, str(path))
    except BaseException:
        stream.close()
        raise


def _stdin_binary() -> BinaryIO:
    import sys

    buf = getattr(sys.stdin, "buffer", None)
    if buf is not None:
        return buf
    return io.BytesIO(sys.stdin.read().encode("utf-8"))  # a text stream (tests): its text as UTF-8


class BatchSource:
    """A JSON batch input being read: ``kind`` ("lines" or "list", seen from its start) and
    :meth:`chunks`. Use it once; close it (or use it as a context manager)."""

    def __init__(self, stream: BinaryIO, name: str, close: bool = True, size: int | None = None) -> None:
        self._stream = stream
        self.name = name
        self._close = close
        self._head: list[bytes] = []  # read while sniffing, handed out first
        self._eof = False
        self.bytes_read = 0
        if size is None and close:
            try:
                size = os.fstat(stream.fileno()).st_size
            except (OSError, AttributeError, io.UnsupportedOperation):
                size = None
        self.size = size
        self.kind = self._sniff()

    # -- the stream, with what sniffing read put back in front
    def _read_raw(self) -> bytes:
        if self._eof:
            return b""
        try:
            block = self._stream.read(BLOCK)
        except OSError as exc:
            raise _cannot_read(Path(self.name), "file", exc) from None
        if not block:
            self._eof = True
            return b""
        return block

    def _blocks(self) -> Iterator[bytes]:
        while self._head:
            block = self._head.pop(0)
            self.bytes_read += len(block)
            yield block
        while True:
            block = self._read_raw()
            if not block:
                return
            self.bytes_read += len(block)
            yield block

    def close(self) -> None:
        if self._close:
            self._stream.close()

    def __enter__(self) -> BatchSource:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _sniff(self) -> str:
        """"list" when the input starts (after blanks) with "[" and is not JSON lines whose
        first line is an array (see the module docstring), else "lines"."""
        held = 0
        while True:
            block = self._read_raw()
            if not block:
                return "lines"
            self._head.append(block)
            s = block.lstrip()
            if held == 0 and s.startswith(b"\xef\xbb\xbf"):
                s = s[3:].lstrip()
            if s:
                lead = len(block) - len(s)
                break
            held += len(block)
        if not s.startswith(b"["):
            return "lines"
        # does the list close on its first line, and does anything follow it?
        splitter = _ListSplitter()
        data, total = block[lead:], held + len(block)
        while True:
            nl = _first_break(data)
            splitter.feed(data if nl < 0 else data[:nl], keep=False)
            if splitter.closed:
                break
            if nl >= 0 or total > _SNIFF_LIMIT:
                return "list"  # the list goes on past its first line
            data = self._read_raw()
            if not data:
                return "list"  # it never closes: the error comes at its end
            self._head.append(data)
            total += len(data)
        rest_of_line = bool(splitter.after.strip())
        tail = data[nl:] if nl >= 0 else b""
        while nl < 0 and total <= _SNIFF_LIMIT:  # the rest of the first line
            nxt = self._read_raw()
            if not nxt:
                break
            self._head.append(nxt)
            total += len(nxt)
            nl = _first_break(nxt)
            rest_of_line |= bool((nxt if nl < 0 else nxt[:nl]).strip())
            tail = nxt[nl:] if nl >= 0 else b""
        more = bool(tail.strip())
        while not more and total <= _SNIFF_LIMIT:  # anything after the first line?
            nxt = self._read_raw()
            if not nxt:
                break
            self._head.append(nxt)
            total += len(nxt)
            more = bool(nxt.strip())
        if more:
            return "lines"
        if rest_of_line:
            raise GraspInputError("file", "malformed JSON list (its brackets do not balance)")
        return "list"

    # -- records
    def records(self, skip: int = 0) -> Iterator[tuple[int, bytes | GraspInputError]]:
        """(row, raw) for every record after the first ``skip`` (rows as :class:`RawRecords`)."""
        return self._line_records(skip) if self.kind == "lines" else self._list_records(skip)

    def chunks(self, size: int, skip: int = 0) -> Iterator[RawRecords]:
        """The records after the first ``skip``, ``size`` at a time."""
        rows: list[int] = []
        raws: list[bytes | GraspInputError] = []
        start = skip
        for row, raw in self.records(skip):
            rows.append(row)
            raws.append(raw)
            if len(raws) >= size:
                yield RawRecords(start, rows, raws, self.kind)
                start += len(raws)
                rows, raws = [], []
        if raws:
            yield RawRecords(start, rows, raws, self.kind)

    def count(self) -> int:
        """The number of records left (reads the input to its end)."""
        return sum(1 for _ in self.records())

    def _line_records(self, skip: int) -> Iterator[tuple[int, bytes | GraspInputError]]:
        seen = 0
        for lineno, raw in enumerate(_split_lines(self._blocks()), start=1):
            if raw is _TOO_LONG:
                item: bytes | GraspInputError = GraspInputError(
                    "line", f"{lineno}: too long (more than {MAX_RECORD_BYTES} bytes)")
            else:
                s = raw.strip()
                if not s:
                    continue
                if s[0] >= 0x80 or s[-1] >= 0x80 or s[0] in _ODD_SPACE or s[-1] in _ODD_SPACE:
                    try:  # the text's own notion of blank (Unicode spaces), as parse_exact strips
                        if not decode_utf8(raw, "line", str(lineno)).strip():
                            continue
                    except GraspInputError as exc:
                        item = exc
                        seen += 1
                        if seen > skip:
                            yield lineno, item
                        continue
                item = raw
            seen += 1
            if seen > skip:
                yield lineno, item

    def _list_records(self, skip: int) -> Iterator[tuple[int, bytes | GraspInputError]]:
        splitter = _ListSplitter()
        k = 0
        for block in self._blocks():
            for element in splitter.feed(block):
                if k >= skip:
                    yield k, element
                k += 1
            if splitter.closed and splitter.after.strip():
                break
        for element in splitter.finish():
            if k >= skip:
                yield k, element
            k += 1


# ------------------------------------------------------------------------------ lines
class _TooLongMarker(bytes):
    pass


_TOO_LONG = _TooLongMarker(b"")


def _first_break(block: bytes) -> int:
    hits = [i for i in (block.find(b"\n"), block.find(b"\r")) if i >= 0]
    return min(hits) if hits else -1


def _split_lines(blocks: Iterable[bytes]) -> Iterator[bytes]:
    """The lines of the byte stream (split as bytes.splitlines: \\n, \\r\\n, \\r); a line longer than
    MAX_RECORD_BYTES is given as _TOO_LONG, and is not kept."""
    carry = b""
    skipping = False
    for block in blocks:
        data = carry + block if carry else block
        cut = max(data.rfind(b"\n"), data.rfind(b"\r", 0, len(data) - 1))
        if cut < 0:
            if skipping:
                carry = b""
            elif len(data) > MAX_RECORD_BYTES:
                yield _TOO_LONG
                skipping, carry = True, b""
            else:
                carry = data
            continue
        lines = data[:cut + 1].splitlines()
        carry = data[cut + 1:]
        if skipping:  # the rest of a line too long to keep
            lines = lines[1:]
            skipping = False
        yield from lines
        if len(carry) > MAX_RECORD_BYTES:
            yield _TOO_LONG
            skipping, carry = True, b""
    if carry and not skipping:
        yield from carry.splitlines()


# ------------------------------------------------------------------------------ one JSON list
_QUOTE, _BACKSLASH = 34, 92
_OPEN = (91, 123)  # [ {
_CLOSE = (93, 125)  # ] }
_COMMA = 44
_SPECIAL = np.zeros(256, dtype=np.bool_)
_SPECIAL[[_QUOTE, _BACKSLASH, *_OPEN, *_CLOSE, _COMMA]] = True


class _ListSplitter:
    """Cuts the bytes of one JSON list, fed block by block, into its elements' texts.

    A vectorised scan: the special characters (quotes, backslashes, brackets, commas) of a block
    are found at once; quotes not escaped by an odd run of backslashes open and close strings;
    brackets and commas outside strings give the depth; commas at depth 1 separate elements.
    The state (inside a string, a pending backslash run, depth, the element's bytes so far) carries
    over between blocks.
    """

    def __init__(self) -> None:
        self.depth = 0
        self.in_string = False
        self.backslashes = 0  # the backslash run that ended the last block
        self.started = False
        self.closed = False
        self.after = b""  # what follows the closing bracket
        self.elements = 0
        self._parts: list[bytes] = []
        self._size = 0
        self._too_long = False

    def feed(self, block: bytes, keep: bool = True) -> list[bytes | GraspInputError]:
        out: list[bytes | GraspInputError] = []
        if self.closed:
            if len(self.after) < 4096:
                self.after += block[:4096]
            return out
        a = np.frombuffer(block, dtype=np.uint8)
        pos = np.flatnonzero(_SPECIAL[a])
        chars = a[pos]
        if not self.started:
            # the opening bracket: the first special character, after blanks only
            head = block.lstrip()
            if head.startswith(b"\xef\xbb\xbf"):
                head = head[3:].lstrip()
            if not head:
                return out
            if not head.startswith(b"["):  # not a list (the caller saw "[" first: cannot happen)
                raise GraspInputError("file", "malformed JSON list (it does not start with '[')")
            first = len(block) - len(head)
            keep_from = int(np.searchsorted(pos, first)) + 1
            pos, chars = pos[keep_from:], chars[keep_from:]
            self.started = True
            self.depth = 1
            block_start = first + 1
        else:
            block_start = 0
        if pos.size == 0:
            self.backslashes = 0 if len(block) > block_start else self.backslashes
            self._append(block[block_start:], keep)
            return out
        # escaped characters: preceded by an odd run of backslashes
        escaped = np.zeros(pos.size, dtype=np.bool_)
        is_bs = chars == _BACKSLASH
        if is_bs.any() or self.backslashes:
            # a few backslashes (strings with escapes): a plain loop over the special characters
            run = self.backslashes  # the run of backslashes just before the next position
            expected = block_start
            for j in range(pos.size):
                p = int(pos[j])
                if p != expected:
                    run = 0  # an ordinary character came between
                escaped[j] = run % 2 == 1
                run = run + 1 if chars[j] == _BACKSLASH else 0
                expected = p + 1
            self.backslashes = run if expected == len(block) else 0
            keep_mask = ~escaped & ~is_bs
            pos, chars = pos[keep_mask], chars[keep_mask]
        # strings: quotes toggle; a character is inside one if an odd number of quotes come before it
        quotes = chars == _QUOTE
        toggles = np.cumsum(quotes) + (1 if self.in_string else 0)
        before = toggles - quotes  # quotes strictly before each character
        outside = (before % 2 == 0) & ~quotes
        self.in_string = bool(toggles[-1] % 2) if toggles.size else self.in_string
        spos, schars = pos[outside], chars[outside]
        if spos.size == 0:
            self._append(block[block_start:], keep)
            return out
        delta = np.where(np.isin(schars, _OPEN), 1, np.where(np.isin(schars, _CLOSE), -1, 0))
        depth_after = self.depth + np.cumsum(delta)
        depth_before = depth_after - delta
        cuts = np.flatnonzero(((schars == _COMMA) & (depth_before == 1)) | (depth_after == 0))
        begin = block_start
        for c in cuts.tolist():
            p = int(spos[c])
            self._append(block[begin:p], keep)
            if depth_after[c] == 0:  # the closing bracket
                self.closed = True
                self.after = block[p + 1:p + 1 + 4096]
                last = self._take()
                if keep and (self.elements or (isinstance(last, bytes) and last.strip())):
                    out.append(last)
                    self.elements += 1
                self.depth = 0
                return out
            element = self._take()
            if keep:
                out.append(element)
            self.elements += 1
            begin = p + 1
        self.depth = int(depth_after[-1])
        self._append(block[begin:], keep)
        return out

    def _append(self, piece: bytes, keep: bool) -> None:
        if not keep or self._too_long or not piece:
            return
        self._size += len(piece)
        if self._size > MAX_RECORD_BYTES:
            self._too_long = True
            self._parts = []
            return
        self._parts.append(piece)

    def _take(self) -> bytes | GraspInputError:
        if self._too_long:
            item: bytes | GraspInputError = GraspInputError(
                f"record {self.elements}", f"too long (more than {MAX_RECORD_BYTES} bytes)")
        else:
            item = b"".join(self._parts)
        self._parts, self._size, self._too_long = [], 0, False
        return item

    def finish(self) -> list[bytes | GraspInputError]:
        """What is left at the end of the input: nothing for a closed list; else the unfinished
        element as an error (a file error when the list has no whole element)."""
        if self.closed:
            if self.after.strip():
                return [GraspInputError(f"record {self.elements}", "text after the end of the JSON list")]
            return []
        if not self.started:
            return []
        rest = self._take()
        if not self.elements:
            raise GraspInputError("file", "malformed JSON list (its brackets do not balance)")
        if isinstance(rest, bytes) and not rest.strip():
            return [GraspInputError(f"record {self.elements}", "the JSON list is not closed (no ']' at its end)")]
        return [GraspInputError(f"record {self.elements}",
                                "the JSON list ends inside this element (its brackets do not balance)")]


# ------------------------------------------------------------------------------ whole files
def read_json_lines(stream: TextIO | Iterable[str | bytes]) -> Iterator[tuple[int, Any]]:
    """(line number, parsed object or GraspInputError) for each non-blank line; a line that
    cannot be decoded or parsed becomes a GraspInputError of its own and the next lines are
    still read."""
    for lineno, raw in enumerate(stream, start=1):
        try:
            text = decode_utf8(raw, "line", str(lineno)).strip()
            if not text:
                continue
            yield lineno, parse_json(text, "line", str(lineno), one_line=True)
        except GraspInputError as exc:
            yield lineno, exc


def _all_records(source: BatchSource) -> list[Any]:
    out: list[Any] = []
    for chunk in source.chunks(1 << 30):
        out.extend(parse_chunk(chunk, fast=False)[0])
    return out


def read_records(data: bytes) -> list[Any]:
    """The records of a batch file's content: one JSON list when the whole file is one, else
    JSON lines (parsed objects, or a GraspInputError for each record that does not parse)."""
    return _all_records(BatchSource(io.BytesIO(data), "-", close=False))


def read_batch_file(path: str | Path) -> list[Any]:
    """The records of the batch file at ``path`` (see :func:`read_records`), all in memory."""
    with open_batch_source(path) as source:
        return _all_records(source)
