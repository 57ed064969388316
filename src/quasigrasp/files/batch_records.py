"""Batch files: many grasp records in one file, each parsed on its own.

A batch file is JSON lines (one grasp object per line, blank lines skipped) or one JSON list
of grasp objects. Either way a record that does not parse (bad UTF-8, malformed, nested too
deeply, a 5000-digit number) becomes a :class:`~quasigrasp.validation.GraspInputError` *in
its place*, so that no good record is lost (:mod:`quasigrasp.batch` turns it into an
``ok: false`` result). The parse errors are those of every other file (:mod:`.json_input`).

>>> [r if not isinstance(r, Exception) else str(r) for r in read_records(b'{"a": 1}\\n\\n{"b": \\n')]
[{'a': 1}, 'line: 3: malformed JSON at column 6: Expecting value']
>>> read_records(b'[{"a": 1}, 2]')
[{'a': 1}, 2]
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any, TextIO

from ..validation import GraspInputError
from .json_input import decode_utf8, parse_json, read_bytes

__all__ = ["read_batch_file", "read_json_lines", "read_records"]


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


def read_records(data: bytes) -> list[Any]:
    """The records of a batch file's content: one JSON list when the whole file is one, else
    JSON lines (parsed objects, or a GraspInputError for each record that does not parse)."""
    stripped = data.strip()
    if stripped.startswith(b"["):
        try:
            elements = _json_list_elements(stripped.decode("utf-8"))
        except UnicodeDecodeError:
            elements = None
        if elements is not None:
            return [_parse_element(k, text) for k, text in enumerate(elements)]
        if len([line for line in stripped.splitlines() if line.strip()]) == 1:
            raise GraspInputError("file", "malformed JSON list (its brackets do not balance)")
    return [rec for _, rec in read_json_lines(data.splitlines())]


def read_batch_file(path: str | Path) -> list[Any]:
    """The records of the batch file at ``path`` (see :func:`read_records`)."""
    return read_records(read_bytes(Path(path)))


def _parse_element(k: int, text: str) -> Any:
    try:
        return parse_json(text, f"record {k}")
    except GraspInputError as exc:
        return exc


def _json_list_elements(text: str) -> list[str] | None:
    """The top-level elements of the JSON list ``text`` as strings, found by matching brackets
    outside strings (no recursion, so a pathologically nested element stays one element), or
    None when ``text`` is not one bracket-balanced list."""
    if not text.startswith("["):
        return None
    elements: list[str] = []
    depth, in_string, escape, start = 0, False, False, 1
    for i in range(1, len(text)):
        c = text[i]
        if in_string:
            if escape:
                escape = False
            elif c == "\\":
                escape = True
            elif c == '"':
                in_string = False
        elif c == '"':
            in_string = True
        elif c in "[{":
            depth += 1
        elif c in "]}":
            if depth == 0:
                if c != "]" or text[i + 1 :].strip():
                    return None
                last = text[start:i]
                if last.strip() or elements:
                    elements.append(last)
                return elements
            depth -= 1
        elif c == "," and depth == 0:
            elements.append(text[start:i])
            start = i + 1
    return None
