"""``quasigrasp examples [NAME]``: the example files shipped with the package.

Without NAME, one line per example (its name and what it is), by kind; with NAME, the file
itself, to read or to start a file of one's own from (``quasigrasp examples box_on_floor > my.json``).
Every command that reads a file takes ``example:NAME`` in its place (:mod:`quasigrasp.files.examples`).
"""

from __future__ import annotations

import click

from ...files.examples import KINDS, example_text, examples

__all__ = ["examples_command", "list_text"]

_HEADINGS = {
    "grasp": "grasp files (quasigrasp analyze | plot example:NAME)",
    "scene": "scene files (quasigrasp simulate example:NAME)",
    "batch": "batch files (quasigrasp batch example:NAME)",
}


def list_text() -> str:
    """The listing ``quasigrasp examples`` prints."""
    found = examples()
    width = max(len(e.name) for e in found)
    out: list[str] = []
    for kind in KINDS:
        rows = [e for e in found if e.kind == kind]
        if not rows:
            continue
        if out:
            out.append("")
        out.append(_HEADINGS[kind] + ":")
        out.extend(f"  {e.name:<{width}}  {e.description}" for e in rows)
    return "\n".join(out)


@click.command("examples")
@click.argument("name", required=False)
def examples_command(name: str | None) -> None:
    """List the example files shipped with quasigrasp, or print the example NAME.

    Any command takes an example in place of a file: quasigrasp analyze example:figure5_v_groove."""
    if name is None:
        click.echo(list_text())
    else:
        click.echo(example_text(name, "NAME"), nl=False)
