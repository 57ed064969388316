"""Writing output files in one piece: every whole file the program writes goes through here.

:func:`write_atomic` writes to a temporary file in the target's folder, flushes it to disk
(fsync) and renames it over the target (:func:`os.replace`), so a reader sees the old file or
the new one, never half of one, and an interrupted write leaves the old file as it was and no
temporary file behind. It never writes through a symbolic link: a link is refused, and with
``force`` the link itself is replaced by the new file (its target is left untouched). An
existing target is refused unless ``force`` (the command line's ``--force``).
:func:`check_output_target` makes the same checks before any work is done.

>>> import tempfile, os
>>> f = os.path.join(tempfile.mkdtemp(), "out.txt")
>>> write_atomic(f, "one\\n").read_text()
'one\\n'
>>> write_atomic(f, "two\\n", field="-o")
Traceback (most recent call last):
...
quasigrasp.validation.GraspInputError: -o: ...out.txt: exists (use --force to overwrite)
>>> write_atomic(f, b"two\\n", force=True).read_text()
'two\\n'
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path

from .validation import GraspInputError, clip

__all__ = ["check_output_target", "file_kind", "writable_output_path", "write_atomic"]

#: what :func:`write_atomic` writes: text (UTF-8), bytes, or a function that writes the file
#: whose path (a str, with the target's suffix) it is given
Payload = str | bytes | Callable[[str], object]


def file_kind(mode: int) -> str:
    """What a file that is not a regular one is, for messages ("a FIFO", "a directory", ...)."""
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "of an unknown kind"


def check_output_target(path: str | Path, field: str = "path", force: bool = False) -> Path:
    """``path`` as a Path if a new file may be put there: its folder exists, and the path is
    free, or (with ``force``) a regular file, a symbolic link or a FIFO, which is replaced
    without being opened; a directory or a device is always refused. Else GraspInputError(field).
    Nothing is opened or created."""
    p = Path(path)
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise GraspInputError(field, f"directory {str(parent)!r} does not exist")
    try:
        st = os.lstat(p)
    except FileNotFoundError:
        return p
    except OSError as exc:
        raise GraspInputError(field, f"{p}: cannot write: {exc.strerror or exc.__class__.__name__}") from None
    mode = st.st_mode
    if stat.S_ISLNK(mode):
        if not force:
            raise GraspInputError(field, f"{p}: is a symbolic link (use --force to replace the link itself)")
        return p
    if not (stat.S_ISREG(mode) or stat.S_ISFIFO(mode)):
        raise GraspInputError(field, f"{p}: not a regular file ({file_kind(mode)})")
    if not force:
        raise GraspInputError(field, f"{p}: exists (use --force to overwrite)")
    return p


def write_atomic(path: str | Path, data: Payload, force: bool = False, field: str = "path") -> Path:
    """Write ``data`` to ``path`` in one piece (see the module docstring) and return the Path.

    ``data``: a str (written as UTF-8), bytes, or a callable ``writer(tmp_path)`` that writes
    the whole file at ``tmp_path`` (a matplotlib ``savefig``, a GIF writer...). Every refusal
    and every OSError raises GraspInputError(field); whatever happens, the temporary file is
    removed unless it became the target.
    """
    p = check_output_target(path, field, force)
    parent = p.parent if str(p.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name[:100]}.", suffix=".tmp" + p.suffix, dir=parent)
    except OSError as exc:
        raise GraspInputError(field, f"{p} cannot be written ({exc.strerror or exc.__class__.__name__})") from None
    try:
        if callable(data):
            os.close(fd)
            fd = -1
            data(tmp)
            fd = os.open(tmp, os.O_RDONLY)
        else:
            raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
            view = memoryview(raw)
            while view:
                view = view[os.write(fd, view):]
        os.fsync(fd)
        os.close(fd)
        fd = -1
        os.chmod(tmp, 0o666 & ~_umask())
        check_output_target(p, field, force)  # again: something may have appeared meanwhile
        os.replace(tmp, p)
        tmp = ""
        _fsync_dir(parent)
    except OSError as exc:
        raise GraspInputError(field, f"{p} cannot be written ({exc.strerror or exc.__class__.__name__})") from None
    finally:
        if fd >= 0:
            os.close(fd)
        if tmp:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
    return p


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        with contextlib.suppress(OSError):
            os.fsync(fd)
    finally:
        os.close(fd)


def writable_output_path(path: str | Path, field: str, suffixes: tuple[str, ...], force: bool = False) -> Path:
    """An output file path with one of ``suffixes`` whose directory exists and is writable,
    and which is free (or, with ``force``, may be replaced: see
    :func:`check_output_target`), checked before any work is done;
    else GraspInputError naming ``field``. The target itself is never opened or created.

    >>> writable_output_path("out.jpg", "--gif", (".gif",))
    Traceback (most recent call last):
    ...
    quasigrasp.validation.GraspInputError: --gif: unsupported suffix '.jpg' (use .gif)
    """
    p = Path(str(path))
    if p.suffix.lower() not in suffixes:
        shown = repr(clip(p.suffix)) if p.suffix else "none"
        raise GraspInputError(field, f"unsupported suffix {shown} (use {', '.join(suffixes)})")
    check_output_target(p, field, force)
    parent = p.parent if str(p.parent) else Path(".")
    try:  # really try: permissions say little for root or on special file systems
        with tempfile.TemporaryFile(dir=parent):
            pass
    except OSError as exc:
        raise GraspInputError(field, f"{p} cannot be written ({exc.strerror or exc.__class__.__name__})") from None
    return p
