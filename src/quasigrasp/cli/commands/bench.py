"""``quasigrasp bench``: the paper's timing experiment, reproduced and beaten."""

from __future__ import annotations

import json

import click

from ...atomic import writable_output_path, write_atomic
from ...reproduction.experiment import format_table, run_experiment, write_plot

__all__ = ["bench"]


@click.command("bench")
@click.option("--quick", is_flag=True, help="A smaller draw (under a minute).")
@click.option("--per-nc", type=click.IntRange(1, 100_000), default=None,
              help="Grasps per number of contacts (default 625: 10,000 in all; quick: 60).")
@click.option("--seed", type=int, default=1992, show_default=True)
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default="bench.png", show_default=True,
              help="Where to write the log-scale plot (PNG).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False), default=None,
              help="Also write the numbers as JSON.")
@click.option("--force", is_flag=True, help="Overwrite an existing output file (or replace a symbolic link itself).")
def bench(quick: bool, per_nc: int | None, seed: int, plot_path: str, json_path: str | None, force: bool) -> None:
    """Time predict_motion (exact status) against the classical approach and scipy on random
    planar grasps with 3 to 18 contacts (see quasigrasp.reproduction.experiment_draw for the draw)."""
    writable_output_path(plot_path, "--plot", (".png",), force)
    if json_path:
        writable_output_path(json_path, "--json", (".json",), force)
    if quick:
        result = run_experiment(per_nc=per_nc or 60, seed=seed, classical_budget=0.6, naive_samples=60,
                                reference_samples=30, closure_samples=60, quick=True,
                                progress=lambda s: click.echo(s, err=True))
    else:
        result = run_experiment(per_nc=per_nc or 625, seed=seed, progress=lambda s: click.echo(s, err=True))
    click.echo(format_table(result))
    out = write_plot(result, plot_path, force, field="--plot")
    click.echo(f"plot: {out}")
    if json_path:
        write_atomic(json_path, json.dumps(result.to_dict(), indent=2), force, field="--json")
        click.echo(f"numbers: {json_path}")
