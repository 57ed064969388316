"""``quasigrasp batch FILE``: analyse every grasp of a JSON-lines file (or a JSON list)."""

from __future__ import annotations

import json
import sys

import click

from ...batch import analyze_records, analyze_records_fast
from ...files.batch_records import read_batch_file, read_records

__all__ = ["batch"]


@click.command("batch")
@click.argument("file", type=click.Path(dir_okay=False, path_type=str, allow_dash=True))
@click.option("--engine", type=click.Choice(["highs", "fast"]), default="highs", show_default=True,
              help="LP engine of the full analysis.")
@click.option("--fast", "use_kernels", is_flag=True,
              help="The core keys only (closure and motion), through the compiled batch kernels.")
@click.option("--only", "sections", multiple=True,
              type=click.Choice(["form_closure", "strong_force_closure", "closure", "motion", "forces", "sensitivity"]),
              help="Keep only these sections of each result (repeatable).")
def batch(file: str, engine: str, use_kernels: bool, sections: tuple[str, ...]) -> int:
    """Analyse each grasp in FILE (one JSON object per line, or one JSON list; '-' reads
    stdin) and print one JSON result per line. A bad record gives {"ok": false, "error": ...}
    and does not stop the others; the exit status is 2 if any record was bad."""
    if file == "-":
        data = sys.stdin.buffer.read() if hasattr(sys.stdin, "buffer") else sys.stdin.read().encode("utf-8")
        items = read_records(data)
    else:
        items = read_batch_file(file)
    bad = 0
    results = analyze_records_fast(items, sections) if use_kernels else analyze_records(items, engine, sections)
    for result in results:
        bad += not result["ok"]
        click.echo(json.dumps(result, allow_nan=False))
    if bad:
        click.echo(f"quasigrasp: {bad} of {len(items)} records had errors", err=True)
        return 2
    return 0
