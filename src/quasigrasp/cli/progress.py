"""Progress bars on stderr for the commands that run for seconds or more (``paper``, ``study``,
``bench``, ``simulate``).

A bar is drawn (tqdm) only when stderr is a terminal, so that nothing is added to a log, a pipe
or a test's captured output; ``QUASIGRASP_NO_PROGRESS=1`` turns it off on a terminal too. The
bar is cleared when done (``leave=False``): what stays on the screen is the command's output.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["progress_bar", "progress_enabled", "stage_callback"]


def progress_enabled() -> bool:
    """Whether a bar would be drawn: stderr is a terminal and QUASIGRASP_NO_PROGRESS is not set."""
    if os.environ.get("QUASIGRASP_NO_PROGRESS"):
        return False
    stream = sys.stderr
    try:
        return bool(stream is not None and stream.isatty())
    except (AttributeError, ValueError):  # a closed or replaced stream
        return False


@contextmanager
def progress_bar(total: float | None, desc: str, unit: str = "it", **kwargs: Any) -> Iterator[Any]:
    """A tqdm bar on stderr (a no-op one when :func:`progress_enabled` is false), closed on exit."""
    from tqdm import tqdm

    bar = tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, leave=False, dynamic_ncols=True,
               disable=not progress_enabled(), **kwargs)
    try:
        yield bar
    finally:
        bar.close()


def stage_callback(bar: Any) -> Callable[[str], None]:
    """A callback for work done in stages: each call says a stage starts (its name goes beside the
    bar) and counts the one before it as done."""
    started = [False]

    def stage(label: str) -> None:
        if started[0]:
            bar.update(1)
        started[0] = True
        bar.set_postfix_str(label)

    return stage
