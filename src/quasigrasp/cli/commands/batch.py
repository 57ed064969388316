"""``quasigrasp batch INPUT``: analyse every grasp of a dataset, streamed, resumable, in parallel."""

from __future__ import annotations

import sys

import click

from ...validation import GraspInputError

__all__ = ["batch"]

SECTIONS = ["form_closure", "strong_force_closure", "closure", "motion", "forces", "sensitivity"]


@click.command("batch")
@click.argument("input_path", metavar="INPUT", required=False,
                type=click.Path(dir_okay=True, path_type=str, allow_dash=True))
@click.option("-o", "--output", metavar="OUTPUT", default=None,
              help="Write the results to OUTPUT (.jsonl or .parquet), a whole chunk at a time "
                   "(default: JSON lines on stdout).")
@click.option("--fast", "use_kernels", is_flag=True,
              help="The core keys only (closure and motion), through the compiled batch kernels.")
@click.option("--only", "sections", multiple=True, type=click.Choice(SECTIONS),
              help="Keep only these sections of each result (repeatable).")
@click.option("--engine", type=click.Choice(["highs", "fast"]), default="highs", show_default=True,
              help="LP engine of the full analysis.")
@click.option("--resume", is_flag=True, help="Go on with an interrupted run's OUTPUT: analyse only what it lacks.")
@click.option("--force", is_flag=True, help="Overwrite an existing OUTPUT (and start again).")
@click.option("--workers", type=click.IntRange(min=1), default=1, show_default=True, metavar="N",
              help="Analyse chunks in N local processes.")
@click.option("--dask", "dask_address", metavar="ADDRESS", default=None,
              help="Send the chunks to a Dask scheduler (tcp://host:8786), or 'local' for a LocalCluster "
                   "of --workers processes.")
@click.option("--chunk-size", type=click.IntRange(min=1), default=10_000, show_default=True, metavar="K",
              help="Records per chunk (the unit of work, of memory and of resuming).")
@click.option("--max-contacts", type=click.IntRange(min=1), default=None, metavar="N",
              help="A record of more than N contacts is an error record, and the run goes on "
                   "(default 200,000).")
@click.option("--record-timeout", type=click.FloatRange(min=0.0, min_open=True), default=None, metavar="SECONDS",
              help="A record whose analysis takes more than SECONDS is an error record, and the run goes on "
                   "(the chunks then run in supervised child processes; not with --dask).")
@click.option("--quiet", "-q", is_flag=True, help="No progress bar.")
@click.option("--convert", is_flag=True, help="Write the grasps of a JSON INPUT as OUTPUT.parquet; no analysis.")
@click.option("--schema", "show_schema", is_flag=True, help="Print the Parquet columns (input and output), and exit.")
def batch(input_path: str | None, output: str | None, use_kernels: bool, sections: tuple[str, ...], engine: str,
          resume: bool, force: bool, workers: int, dask_address: str | None, chunk_size: int,
          max_contacts: int | None, record_timeout: float | None, quiet: bool, convert: bool,
          show_schema: bool) -> int:
    """Analyse each grasp of INPUT and write one result per grasp, in order.

    INPUT: JSON lines (one grasp-file object per line), one JSON list of them, a .parquet file
    (one row per grasp: see --schema), or '-' for stdin. Each result is {"index": i, "ok": true,
    ...analysis} or, for a bad record, {"index": i, "ok": false, "error": ..., "line": n}: a bad
    record never stops the others, and the exit status is then 2.

    Budgets: a record of more than --max-contacts contacts, or whose analysis
    takes more than --record-timeout seconds, is a bad record too.

    With -o the results are committed a whole chunk at a time; after a crash or a signal the same
    command with --resume analyses only the records OUTPUT lacks. SIGTERM and SIGINT stop after
    the chunks under way. A progress bar shows on stderr when it is a terminal (not with --quiet),
    and a summary line at the end.

    \b
    quasigrasp batch grasps.jsonl --fast > results.jsonl
    quasigrasp batch grasps.jsonl -o grasps.parquet --convert
    quasigrasp batch grasps.parquet -o results.parquet --fast --workers 2
    quasigrasp batch grasps.parquet -o results.parquet --fast --dask tcp://scheduler:8786
    quasigrasp batch grasps.jsonl -o results.jsonl --max-contacts 5000 --record-timeout 10
    """
    from ...files.parquet import MissingExtra

    try:
        return _batch(input_path, output, use_kernels, sections, engine, resume, force, workers, dask_address,
                      chunk_size, max_contacts, record_timeout, quiet, convert, show_schema)
    except MissingExtra as exc:
        click.echo(str(exc), err=True)
        return 2


def _batch(input_path: str | None, output: str | None, use_kernels: bool, sections: tuple[str, ...], engine: str,
           resume: bool, force: bool, workers: int, dask_address: str | None, chunk_size: int,
           max_contacts: int | None, record_timeout: float | None, quiet: bool, convert: bool,
           show_schema: bool) -> int:
    from ...batch import analyze_file, convert_file

    if show_schema:
        from ...files.batch_output import RESULT_COLUMNS_TEXT
        from ...files.parquet import SCHEMA_TEXT

        click.echo(SCHEMA_TEXT + "\n\n" + RESULT_COLUMNS_TEXT)
        return 0
    if input_path is None:
        raise click.UsageError("Missing argument 'INPUT'.")
    for name, suffix in (("INPUT", input_path), ("OUTPUT", output or "")):
        if suffix.lower().endswith(".parquet"):
            from ...files.parquet import prefer_steady_memory_pool, require_pyarrow

            require_pyarrow()
            prefer_steady_memory_pool()  # (this process reads or writes chunk after chunk)
        del name
    if resume and force:
        raise GraspInputError("--resume", "give --resume or --force, not both")
    if resume and not output:
        raise GraspInputError("--resume", "needs -o OUTPUT (results on stdout cannot be resumed)")
    if convert:
        if not output:
            raise GraspInputError("--convert", "needs -o OUTPUT.parquet")
        summary = convert_file(input_path, output, force=force, chunk_size=chunk_size)
        click.echo(f"quasigrasp: {summary.records} records written to {output}"
                   + (f"; {summary.bad} of them could not be converted (their rows hold the error)"
                      if summary.bad else ""),
                   err=True)
        return 2 if summary.bad else 0
    if dask_address is not None and not dask_address.strip():
        raise GraspInputError("--dask", "expected a scheduler address (tcp://host:8786) or 'local'")
    summary = analyze_file(input_path, output, fast=use_kernels, sections=sections, engine=engine, resume=resume,
                           force=force, workers=workers, dask=dask_address, chunk_size=chunk_size,
                           max_contacts=max_contacts, record_timeout=record_timeout,
                           progress=False if quiet else None)
    if summary.stopped:
        how = "; to finish, run the same command with --resume" if summary.resumable else \
            " (give -o OUTPUT to make a run resumable)"
        click.echo(f"quasigrasp: stopped by {summary.stopped} after {summary.records} records"
                   f" ({summary.bad} with errors){how}", err=True)
        return 130 if summary.stopped == "SIGINT" else 143
    if summary.bad:
        late = f" ({summary.timed_out} over --record-timeout)" if summary.timed_out else ""
        click.echo(f"quasigrasp: {summary.bad} of {summary.records} records had errors{late}", err=True)
        return 2
    if summary.records:
        rate = f" in {summary.seconds:.1f} s ({summary.rate:,.0f} records/s)" if summary.computed else \
            " (all there already)"
        click.echo(f"quasigrasp: {summary.records} records, no errors{rate}", err=True)
    sys.stdout.flush()
    return 0
