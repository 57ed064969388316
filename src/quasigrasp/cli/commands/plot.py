"""``quasigrasp plot GRASP -o grasp.png [--no-motion]``: draw a grasp and its predicted motion.

Loads the grasp file, runs :func:`~quasigrasp.predict_motion` (unless ``--no-motion``) and
writes the picture of :func:`quasigrasp.plotting.plot_grasp` (PNG, SVG or PDF by the suffix
of ``-o``): the object (or the contacts' hull), the hand, the numbered contacts, forces and load
on one scale, the motion, the closure and d in the title. Prints one line: what was written, the
status and the ICR (or the translation direction). Bad input is a
:class:`~quasigrasp.validation.GraspInputError` naming the field (``-o`` for the output path;
``grasp`` for a grasp in matrix form, which has nothing to draw), which the CLI prints as one
line with exit status 2.
"""

from __future__ import annotations

import click

from ...files.grasp_file import load_grasp
from ...validation import GraspInputError

__all__ = ["describe", "plot"]


def _vec(p: object) -> str:
    import numpy as np

    return "(" + ", ".join(f"{float(x):.6g}" for x in np.asarray(p).ravel()) + ")"


def describe(data: object, path: str) -> str:
    """The one line ``plot`` prints for the PlotData ``data`` written to ``path``."""
    status = getattr(data, "status", None)
    parts = [f"wrote {path}: status {status if status else 'not predicted (--no-motion)'}"]
    if status is not None:
        kind = "falling motion " if getattr(data, "twist_kind", None) in ("unstable_twist", "falling_acceleration") \
            else ""
        if getattr(data, "dimension", 2) == 3:
            twist = getattr(data, "twist", None)
            if twist is not None:
                parts.append(f"{kind}twist {_vec(twist)}" if any(float(x) != 0.0 for x in twist) else "at rest")
            axis = getattr(data, "axis_point", None)
            if axis is not None:
                parts.append(f"screw axis through {_vec(axis)}")
        else:
            icr = getattr(data, "icr", None)
            direction = getattr(data, "translation_direction", None)
            if icr is not None:
                parts.append(f"{kind}ICR {_vec(icr)}")
            elif direction is not None:
                parts.append(f"{kind}translation along {_vec(direction)}")
            elif getattr(data, "twist", None) is not None:
                parts.append("at rest")
            free = [c for c in getattr(data, "free_icrs", ()) if c is not None]
            if free:
                parts.append("free-direction ICR " + ", ".join(_vec(c) for c in free))
    return "; ".join(parts)


@click.command("plot")
@click.argument("grasp_file", metavar="GRASP", type=click.Path(dir_okay=False, path_type=str))
@click.option("-o", "--output", "output", required=True, type=click.Path(dir_okay=False, path_type=str),
              help="Image to write: .png, .svg or .pdf.")
@click.option("--no-motion", is_flag=True, help="Draw only the grasp, without predicting its motion.")
@click.option("--title", default=None, help="Title prefix (the status is always shown).")
@click.option("--dpi", default=120, show_default=True, type=click.IntRange(10, 1200), help="Resolution (PNG).")
@click.option("--engine", type=click.Choice(["highs", "fast"]), default="highs", show_default=True,
              help="LP engine.")
@click.option("--force", is_flag=True, help="Overwrite an existing output file (or replace a symbolic link itself).")
def plot(grasp_file: str, output: str, no_motion: bool, title: str | None, dpi: int, engine: str,
         force: bool) -> None:
    """Draw the grasp in GRASP: object, hand, contacts, forces and gravity on one scale, the predicted motion."""
    from ...atomic import check_output_target
    from ...plotting.grasp_plot import check_drawable, check_image_path, save_grasp_plot

    check_image_path(output, "-o")  # before the (slower) analysis
    check_output_target(output, "-o", force)
    grasp = check_drawable(load_grasp(grasp_file))  # a matrix-form grasp has nothing to draw
    motion = None
    if not no_motion:
        from ...motion import predict_motion

        motion = predict_motion(grasp, engine=engine)
    try:
        data = save_grasp_plot(grasp, output, motion, title=title, dpi=dpi, force=force)
    except GraspInputError as exc:
        if exc.field != "path":
            raise
        raise GraspInputError("-o", exc.problem) from None
    except OSError as exc:
        raise GraspInputError("-o", f"cannot write {output!r}: {exc.strerror or exc}") from exc
    click.echo(describe(data, output))
