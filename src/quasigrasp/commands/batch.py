"""``quasigrasp batch FILE``: analyse every grasp of a JSON-lines file (or a JSON list)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import click

from ..batch import analyze_records, analyze_records_fast, read_json_lines
from ..validation import GraspInputError

__all__ = ["batch"]


@click.command("batch")
@click.argument("file", type=click.Path(dir_okay=False, path_type=str, allow_dash=True))
@click.option("--engine", type=click.Choice(["highs", "fast"]), default="highs", show_default=True,
              help="LP engine of the full analysis.")
@click.option("--fast", "use_kernels", is_flag=True,
              help="The SPEC's core keys only (closure and motion), through the compiled batch kernels.")
@click.option("--only", "sections", multiple=True,
              type=click.Choice(["form_closure", "strong_force_closure", "closure", "motion", "forces", "sensitivity"]),
              help="Keep only these sections of each result (repeatable).")
def batch(file: str, engine: str, use_kernels: bool, sections: tuple[str, ...]) -> int:
    """Analyse each grasp in FILE (one JSON object per line, or one JSON list; '-' reads
    stdin) and print one JSON result per line. A bad record gives {"ok": false, "error": ...}
    and does not stop the others; the exit status is 2 if any record was bad."""
    if file == "-":
        data = sys.stdin.buffer.read() if hasattr(sys.stdin, "buffer") else sys.stdin.read().encode("utf-8")
    else:
        path = Path(file)
        if not path.is_file():
            raise GraspInputError("file", f"{file}: no such file")
        try:
            data = path.read_bytes()
        except OSError as exc:
            raise GraspInputError("file", f"{file}: cannot be read ({exc.__class__.__name__})") from None
    items = _records(data)
    bad = 0
    results = analyze_records_fast(items, sections) if use_kernels else analyze_records(items, engine, sections)
    for result in results:
        bad += not result["ok"]
        click.echo(json.dumps(result, allow_nan=False))
    if bad:
        click.echo(f"quasigrasp: {bad} of {len(items)} records had errors", err=True)
        return 2
    return 0


def _records(data: bytes) -> list[Any]:
    """The records of a batch file: one JSON list when the whole file is one, else JSON lines.

    Either way each record is parsed on its own, so one that does not parse (bad UTF-8,
    malformed, nested too deeply) is an error record and no good record is lost.
    """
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


def _parse_element(k: int, text: str) -> Any:
    try:
        return json.loads(text)
    except RecursionError:
        return GraspInputError(f"record {k}", "nested too deeply")
    except ValueError as exc:  # malformed, or an integer of more than 4300 digits
        return GraspInputError(f"record {k}", f"malformed JSON ({exc.__class__.__name__}: {exc})")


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
