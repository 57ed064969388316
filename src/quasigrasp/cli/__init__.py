"""The ``quasigrasp`` command line.

Subcommands live in :mod:`quasigrasp.cli.commands` and are imported only when run, so that
``quasigrasp analyze`` starts fast. Every error caused by the input is printed as one line
on stderr with exit status 2, never a traceback.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from collections.abc import Sequence
from typing import Any

import click

from ..validation import GraspInputError

__all__ = ["main"]

#: name -> (module, attribute, one-line help)
COMMANDS: dict[str, tuple[str, str, str]] = {
    "analyze": ("quasigrasp.cli.commands.analyze", "analyze", "Analyse one grasp file: closure, motion, forces."),
    "paper": ("quasigrasp.cli.commands.paper", "paper", "Reproduce the paper's tables, figures and experiment."),
    "bench": ("quasigrasp.cli.commands.bench", "bench", "The paper's timing experiment, reproduced and beaten."),
    "batch": ("quasigrasp.cli.commands.batch", "batch", "Analyse many grasps (JSON lines, JSON list, Parquet)."),
    "plot": ("quasigrasp.cli.commands.plot", "plot", "Draw a grasp: contacts, forces, predicted motion."),
    "simulate": ("quasigrasp.cli.commands.simulate", "simulate", "Quasi-static manipulation along a joint trajectory."),
    "study": ("quasigrasp.cli.commands.study", "study", "The paper's simulation study on random polygons."),
    "examples": ("quasigrasp.cli.commands.examples", "examples_command",
                 "List the packaged example files (inputs: example:NAME)."),
}


class LazyGroup(click.Group):
    """A group whose subcommands are imported on first use."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return [name for name, (mod, _, _) in COMMANDS.items() if importlib.util.find_spec(mod)]

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in COMMANDS:
            return None
        module_name, attr, _ = COMMANDS[cmd_name]
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name == module_name:
                return None
            raise
        return getattr(module, attr)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, COMMANDS[name][2]) for name in self.list_commands(ctx)]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="quasigrasp")
def cli() -> None:
    """quasigrasp: stability and instantaneous velocity of grasped frictionless objects
    (J. C. Trinkle, IEEE T-RA 1992, and beyond)."""


#: the modules of the optional extras (pyproject.toml) and the extra that brings each
OPTIONAL_EXTRAS = {"matplotlib": "plot", "PIL": "plot", "trimesh": "geometry"}


def _one_line(message: str) -> str:
    return " ".join(str(message).split())


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        result: Any = cli.main(args=args, prog_name="quasigrasp", standalone_mode=False)
    except GraspInputError as exc:
        click.echo(f"quasigrasp: error: {_one_line(str(exc))}", err=True)
        return 2
    except click.exceptions.NoArgsIsHelpError as exc:
        click.echo(exc.ctx.get_help() if exc.ctx else str(exc))
        return 0
    except click.UsageError as exc:
        hint = f" (see 'quasigrasp {exc.ctx.info_name} --help')" if exc.ctx and exc.ctx.parent else ""
        click.echo(f"quasigrasp: error: {_one_line(exc.format_message())}{hint}", err=True)
        return 2
    except click.exceptions.Abort:
        click.echo("quasigrasp: aborted", err=True)
        return 1
    except click.exceptions.Exit as exc:
        return int(exc.exit_code)
    except click.ClickException as exc:
        click.echo(f"quasigrasp: error: {_one_line(exc.format_message())}", err=True)
        return exc.exit_code if exc.exit_code else 1
    except ModuleNotFoundError as exc:
        top = (exc.name or "").split(".")[0]
        if top not in OPTIONAL_EXTRAS:
            if os.environ.get("QUASIGRASP_DEBUG"):
                raise
            click.echo(f"quasigrasp: internal error: {exc.__class__.__name__}: {_one_line(str(exc))} "
                       "(set QUASIGRASP_DEBUG=1 for the traceback)", err=True)
            return 1
        click.echo(f"quasigrasp: error: this needs {top}, an optional extra: "
                   f"pip install 'quasigrasp[{OPTIONAL_EXTRAS[top]}]'", err=True)
        return 2  # as bad input: the user can mend it
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        return 130
    except Exception as exc:  # a bug or a numerical failure: one line, unless debugging
        if os.environ.get("QUASIGRASP_DEBUG"):
            raise
        click.echo(f"quasigrasp: internal error: {exc.__class__.__name__}: {_one_line(str(exc))} "
                   "(set QUASIGRASP_DEBUG=1 for the traceback)", err=True)
        return 1
    if isinstance(result, int):
        return result
    return 0
