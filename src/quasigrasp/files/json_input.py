"""Reading input files and parsing JSON: the one place where an unreadable file, bad UTF-8 or
malformed JSON becomes a :class:`~quasigrasp.validation.GraspInputError`.

Grasp files (:mod:`.grasp_file`), scene files (:mod:`.scene_file`) and batch records
(:mod:`.batch_records`) all read through these functions, so the same fault gets the same
one-line message everywhere (the command line prints it as ``quasigrasp: error: FIELD: ...``
with exit status 2). The non-finite constants ``NaN``, ``Infinity`` and ``-Infinity`` (not
JSON, but Python's ``json`` writes them) are refused like any other malformed JSON, unless the
caller passes ``allow_non_finite=True``: then they are parsed as numbers and the field that
holds one refuses it by name (every number of a file is checked to be finite). Grasp files and
batch records refuse them here; scene files name the field.

>>> parse_json('{"a": [1, 2]}', "file", "g.json")
{'a': [1, 2]}
>>> parse_json('[1,', "file", "g.json")
Traceback (most recent call last):
...
quasigrasp.validation.GraspInputError: file: g.json: malformed JSON at line 1 column 4: Expecting value
>>> parse_json('[1, NaN]', "line", "7")
Traceback (most recent call last):
...
quasigrasp.validation.GraspInputError: line: 7: non-finite number NaN is not allowed
>>> parse_json('[1, NaN]', allow_non_finite=True)
[1, nan]
>>> parse_json('[1, 2', "line", "7", one_line=True)
Traceback (most recent call last):
...
quasigrasp.validation.GraspInputError: line: 7: malformed JSON at column 6: Expecting ',' delimiter
>>> parse_json("[" * 100000, "line", "7", one_line=True)
Traceback (most recent call last):
...
quasigrasp.validation.GraspInputError: line: 7: nested too deeply
>>> parse_json('{"mass": 1, "mass": 2}', "file", "g.json")
Traceback (most recent call last):
...
quasigrasp.validation.GraspInputError: file: g.json: duplicate key 'mass'

Only regular files are read (:func:`read_bytes`): a FIFO, a device or a directory is refused
by name before it is opened (a FIFO cannot block the reader), and so is a file larger than
:data:`MAX_INPUT_BYTES`, by its size, before a byte is read.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any

from ..atomic import file_kind
from ..validation import GraspInputError, clip
from .examples import resolve_input

__all__ = ["MAX_INPUT_BYTES", "decode_utf8", "parse_json", "read_bytes", "read_text"]

#: the largest input file read (bytes); a larger one is refused by its size, unread
MAX_INPUT_BYTES = 256 * 1024 * 1024


def _prefix(where: str) -> str:
    return f"{where}: " if where else ""


def _check_regular(p: Path, st: os.stat_result, field: str) -> None:
    if not stat.S_ISREG(st.st_mode):
        raise GraspInputError(field, f"{p}: not a regular file ({file_kind(st.st_mode)})")
    if st.st_size > MAX_INPUT_BYTES:
        raise GraspInputError(field, f"{p}: too large ({st.st_size} bytes; at most {MAX_INPUT_BYTES} are read)")


def _cannot_read(p: Path, field: str, exc: OSError) -> GraspInputError:
    if isinstance(exc, FileNotFoundError):
        return GraspInputError(field, f"{p}: cannot read: no such file")
    return GraspInputError(field, f"{p}: cannot read: {exc.strerror or exc.__class__.__name__}")


def read_bytes(path: str | Path, field: str = "file") -> bytes:
    """The bytes of the regular file at ``path``; a missing, unreadable or special file (FIFO,
    device, directory: checked before opening) or one above MAX_INPUT_BYTES raises
    GraspInputError(field). ``example:NAME`` reads the packaged example NAME (:mod:`.examples`)."""
    p = resolve_input(path, field)
    try:
        _check_regular(p, os.stat(p), field)
        # O_NONBLOCK: should a FIFO take the file's place after the check, opening it does not hang
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except OSError as exc:
        raise _cannot_read(p, field, exc) from None
    try:
        _check_regular(p, os.fstat(fd), field)  # the file opened is the one checked
        chunks, total = [], 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            total += len(chunk)
            if total > MAX_INPUT_BYTES:  # it grew while being read
                raise GraspInputError(field, f"{p}: too large (more than {MAX_INPUT_BYTES} bytes)")
            chunks.append(chunk)
        return b"".join(chunks)
    except OSError as exc:
        raise _cannot_read(p, field, exc) from None
    finally:
        os.close(fd)


def decode_utf8(raw: bytes | str, field: str = "file", where: str = "") -> str:
    """``raw`` as text (UTF-8, a leading byte-order mark dropped); else GraspInputError(field)."""
    if isinstance(raw, str):
        return raw
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise GraspInputError(field, f"{_prefix(where)}not valid UTF-8 text") from None


def read_text(path: str | Path, field: str = "file") -> str:
    """The text (UTF-8) of the file at ``path``; errors as :func:`read_bytes` and :func:`decode_utf8`."""
    return decode_utf8(read_bytes(path, field), field, str(path))


def parse_json(text: str | bytes, field: str = "file", where: str = "", *, one_line: bool = False,
               allow_non_finite: bool = False) -> Any:
    """The JSON value of ``text``; every failure is one GraspInputError naming ``field``, its
    message starting with ``where`` (a file name, a line number...). ``one_line``: ``text`` is
    one line of the input, the line ``where`` names, so a position is its column alone (JSON
    lines); ``allow_non_finite``: see the module docstring.
    """
    text = decode_utf8(text, field, where)

    def non_finite(name: str) -> float:
        if allow_non_finite:
            return float(name)
        raise GraspInputError(field, f"{_prefix(where)}non-finite number {name} is not allowed")

    def unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
        obj = dict(pairs)
        if len(obj) != len(pairs):
            seen: set[str] = set()
            for key, _ in pairs:
                if key in seen:
                    raise GraspInputError(field, f"{_prefix(where)}duplicate key {clip(repr(key))}")
                seen.add(key)
        return obj

    try:
        return json.loads(text, parse_constant=non_finite, object_pairs_hook=unique_keys)
    except GraspInputError:
        raise
    except json.JSONDecodeError as exc:
        at = f"column {exc.colno}" if one_line else f"line {exc.lineno} column {exc.colno}"
        problem = f"{_prefix(where)}malformed JSON at {at}: {exc.msg}"
        raise GraspInputError(field, problem) from None
    except RecursionError:
        raise GraspInputError(field, f"{_prefix(where)}nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise GraspInputError(field, f"{_prefix(where)}{exc}") from None
