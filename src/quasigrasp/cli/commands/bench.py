"""``quasigrasp bench``: the paper's timing experiment, reproduced and beaten."""

from __future__ import annotations

import json

import click

from ...atomic import writable_output_path, write_atomic
from ...reproduction.experiment import format_table, run_experiment, write_plot
from ..progress import progress_bar, stage_callback

__all__ = ["bench"]

#: the numbers of contacts the experiment draws grasps with (run_experiment's default)
CONTACTS = tuple(range(3, 19))


@click.command("bench")
@click.option("--quick", is_flag=True, help="A smaller draw (under a minute).")
@click.option("--per-nc", type=click.IntRange(1, 100_000), default=None,
              help="Grasps per number of contacts (default 625: 10,000 in all; quick: 60).")
@click.option("--seed", type=int, default=1992, show_default=True)
@click.option("-o", "--plot", "plot_path", type=click.Path(dir_okay=False), default=None,
              help="Also draw the log-scale plot into this PNG file (nothing is written unless asked).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False), default=None,
              help="Also write the numbers as JSON to this file.")
@click.option("--force", is_flag=True, help="Overwrite an existing output file (or replace a symbolic link itself).")
def bench(quick: bool, per_nc: int | None, seed: int, plot_path: str | None, json_path: str | None,
          force: bool) -> None:
    """Time predict_motion (exact status) against the classical approach and scipy on random
    planar grasps with 3 to 18 contacts (see quasigrasp.reproduction.experiment_draw for the draw)
    and print the table; files only with -o/--plot and --json."""
    if plot_path:
        writable_output_path(plot_path, "--plot", (".png",), force)
    if json_path:
        writable_output_path(json_path, "--json", (".json",), force)
    with progress_bar(len(CONTACTS), "bench", "n_c") as bar:
        progress = stage_callback(bar)  # told as each number of contacts starts
        if quick:
            result = run_experiment(per_nc=per_nc or 60, contacts=CONTACTS, seed=seed, classical_budget=0.6,
                                    naive_samples=60, reference_samples=30, closure_samples=60, quick=True,
                                    progress=progress)
        else:
            result = run_experiment(per_nc=per_nc or 625, contacts=CONTACTS, seed=seed, progress=progress)
    click.echo(format_table(result))
    if plot_path:
        out = write_plot(result, plot_path, force, field="--plot")
        click.echo(f"plot: {out}")
    if json_path:
        write_atomic(json_path, json.dumps(result.to_dict(), indent=2), force, field="--json")
        click.echo(f"numbers: {json_path}")
