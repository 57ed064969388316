"""The help blocks of docs/cli.md: generated from the commands' own ``--help``, checked by the tests.

Each block is marked ``<!-- help: NAME -->`` (NAME a command, or ``quasigrasp`` for the top
level) and is a console block ``$ quasigrasp [NAME] --help`` followed by the help text, at a
fixed width of 80 columns. After changing a command, rewrite them::

    .venv/bin/python tests/docs/cli_reference.py
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CLI_PAGE = ROOT / "docs" / "cli.md"
_BLOCK = re.compile(r"(<!-- help: (?P<name>[a-z-]+) -->\n```console\n)(?P<body>.*?)(```)", re.S)


def help_argv(name: str) -> list[str]:
    return ["--help"] if name == "quasigrasp" else [name, "--help"]


def help_text(name: str) -> str:
    """``quasigrasp NAME --help`` as printed at 80 columns."""
    from quasigrasp.cli import main

    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "80"
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out):
            code = main(help_argv(name))
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    assert code == 0, f"quasigrasp {' '.join(help_argv(name))}: exit status {code}"
    return out.getvalue()


def block_body(name: str) -> str:
    return f"$ quasigrasp {' '.join(help_argv(name))}\n" + "\n".join(
        line.rstrip() for line in help_text(name).rstrip("\n").splitlines()) + "\n"


def help_blocks(text: str) -> dict[str, str]:
    """NAME -> the body of its help block in ``text``."""
    return {m.group("name"): m.group("body") for m in _BLOCK.finditer(text)}


def rewrite(text: str) -> str:
    return _BLOCK.sub(lambda m: m.group(1) + block_body(m.group("name")) + m.group(4), text)


def main() -> int:
    sys.path.insert(0, str(ROOT / "src"))
    old = CLI_PAGE.read_text(encoding="utf-8")
    new = rewrite(old)
    if new != old:
        CLI_PAGE.write_text(new, encoding="utf-8")
        print(f"rewrote the help blocks of {CLI_PAGE.relative_to(ROOT)}")
    else:
        print(f"{CLI_PAGE.relative_to(ROOT)} is up to date")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
