"""``quasigrasp simulate SCENE``: quasi-static manipulation along a joint trajectory."""

from __future__ import annotations

import json

import click

from ...atomic import writable_output_path
from ...report import round_off
from ...validation import GraspInputError
from ..progress import progress_bar

__all__ = ["simulate"]

_BAR = "{desc}: {percentage:3.0f}%|{bar}| t = {n:.3g} of {total:.3g} [{elapsed}<{remaining}]"


def _vec(a: object) -> str:
    """A pose or twist as ``(x, y, theta)`` text, roundoff printed as 0 (:func:`quasigrasp.report.round_off`)."""
    if a is None:
        return "-"
    return "(" + ", ".join(f"{x:.4g}" for x in round_off(a)) + ")"


@click.command("simulate")
@click.argument("scene_file", metavar="SCENE", type=click.Path(dir_okay=False, path_type=str))
@click.option("--json", "as_json", is_flag=True, help="Print SimulationResult.to_dict() as JSON.")
@click.option("--steps", type=click.IntRange(min=1), default=None, help="Override the scene's number of steps.")
@click.option("--gif", "gif", type=click.Path(dir_okay=False, path_type=str), default=None,
              help="Write an animation of the run to this GIF file.")
@click.option("--table/--no-table", default=True, show_default=True, help="Print the step table (text output).")
@click.option("--force", is_flag=True, help="Overwrite an existing output file (or replace a symbolic link itself).")
def simulate(scene_file: str, as_json: bool, steps: int | None, gif: str | None, table: bool, force: bool) -> int:
    """Simulate SCENE (a scene JSON file, see docs/scenes.md, or example:NAME) and print the outcome: why it
    stopped, the steps, the indeterminate counts and the final pose (or --json)."""
    from ...files.scene_file import load_scene
    from ...simulation import scene as scene_model
    from ...simulation.simulate import simulate as run

    if steps is not None:
        scene_model.check_steps(steps, "--steps")
    if gif is not None:
        writable_output_path(gif, "--gif", (".gif",), force)
    scene = load_scene(scene_file)
    start, span = scene.start_time, scene.end_time - scene.start_time
    with progress_bar(span, "simulate", "s (scene time)", bar_format=_BAR) as bar:
        result = run(scene, steps=steps, progress=lambda t: bar.update(t - start - bar.n))
    if gif is not None:
        try:
            from ...plotting.animate import write_gif
        except ImportError:
            raise click.ClickException("--gif: plotting is not available") from None
        try:
            write_gif(result, scene, gif, force=force)
        except GraspInputError as exc:
            if exc.field != "path":
                raise
            raise GraspInputError("--gif", exc.problem) from None
    if as_json:
        click.echo(json.dumps(result.to_dict()))
        return _exit_status(result)
    if table:
        click.echo(f"{'step':>4}  {'time':>8}  {'pose (x, y, theta)':<30} {'contacts':>8}  {'status':<19} resolution")
        for s in result.steps:
            click.echo(f"{s.index:>4}  {s.time:>8.4f}  {_vec(s.object_pose):<30} {len(s.contact_bodies):>8}  "
                       f"{s.status.value:<19} {s.resolution or ''}")
    click.echo(f"outcome: {result.outcome} ({result.message})")
    click.echo(f"steps: {len(result.steps)}; indeterminate to first order: {result.indeterminate_steps}, "
               f"settled to second order: {result.resolved_steps}")
    if result.ambiguous_contacts:
        click.echo(f"ambiguous vertex-vertex contacts met: {result.ambiguous_contacts} "
                   "(given the bisector of their normal cone)")
    click.echo(f"final pose: {_vec(result.final_pose)}")
    last = result.steps[-1] if result.steps else None
    if last is not None and last.falling_acceleration is not None:
        fall = last.falling_acceleration
        click.echo(f"the fall (Gauss's principle): acceleration {_vec(fall.acceleration)}; contacts that stay "
                   f"{list(fall.staying_contacts)}, break {list(fall.breaking_contacts)}")
    mu_bar, step, why = result.friction_budget()
    click.echo(f"friction budget: {why}" if step is None
               else f"friction budget: mu_bar = {mu_bar:.4g} (step {step}: {why})")
    if gif is not None:
        click.echo(f"animation: {gif}")
    return _exit_status(result)


def _exit_status(result: object) -> int:
    """0, or 2 with one line on stderr when the run ended in ``error`` (a run that could not go on:
    the step budget exhausted, contacts that could not be kept closed)."""
    if getattr(result, "outcome", None) != "error":
        return 0
    message = " ".join(str(getattr(result, "message", "")).split())
    click.echo(f"quasigrasp: error: simulate: the run ended in error: {message}", err=True)
    return 2
