"""``quasigrasp study``: the paper's simulation study on random convex polygons (Sec. IV-B)."""

from __future__ import annotations

import json
import math

import click

__all__ = ["study"]


def _not_nan(ctx: click.Context, param: click.Parameter, value: float) -> float:
    """click.FloatRange lets NaN through (every comparison with it is false): refuse it here, so
    that the error names the option, as for any other value out of the range."""
    if math.isnan(value):
        raise click.BadParameter(f"{value} is not in the range 0.0<=x<=1.0.", ctx=ctx, param=param)
    return value


@click.command("study")
@click.option("--objects", "n_objects", type=click.IntRange(min=1), default=100, show_default=True,
              help="Number of random polygons.")
@click.option("--steps", "n_steps", type=click.IntRange(min=1), default=30, show_default=True,
              help="Steps per run.")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@click.option("--json", "as_json", is_flag=True, help="Print StudyResult.to_dict() as JSON.")
@click.option("--tilt", "max_tilt", type=click.FloatRange(min=0.0, max=1.0), default=0.25, show_default=True,
              callback=_not_nan, help="Gravity tilted from the palm normal by U(-tilt, tilt) rad (0: a level palm).")
@click.option("--quick", is_flag=True, help="A quick study (8 polygons x 20 steps).")
def study(n_objects: int, n_steps: int, seed: int, as_json: bool, quick: bool, max_tilt: float) -> None:
    """Manipulate random convex polygons with a palm and two fingers and count how often the
    grasps met are first-order indeterminate (the paper: about 5%)."""
    from ...reproduction.study import format_study, run_study
    from ..progress import progress_bar

    if quick:
        n_objects, n_steps = 8, 20
    with progress_bar(n_objects, "study", "polygon") as bar:
        result = run_study(n_objects, n_steps, seed, max_tilt=max_tilt, progress=lambda done: bar.update(done - bar.n))
    click.echo(json.dumps(result.to_dict()) if as_json else format_study(result))
