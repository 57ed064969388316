"""docs/cli.md documents every command and every option of the command line, as they are."""

from __future__ import annotations

import re

import cli_reference
import click
import pytest

from quasigrasp.cli import COMMANDS, cli

FIX = "run: .venv/bin/python tests/docs/cli_reference.py"


def _sections() -> dict[str, str]:
    """Command name -> the text of its section (``## quasigrasp NAME`` to the next heading)."""
    text = cli_reference.CLI_PAGE.read_text(encoding="utf-8")
    parts = re.split(r"^## quasigrasp (\S+)\s*$", text, flags=re.M)
    return dict(zip(parts[1::2], parts[2::2], strict=True))


def _command(name: str) -> click.Command:
    command = cli.get_command(click.Context(cli), name)
    assert command is not None, name
    return command


def test_every_command_has_a_section_and_nothing_else_does() -> None:
    assert set(_sections()) == set(COMMANDS), "docs/cli.md: one '## quasigrasp NAME' section per command"
    blocks = cli_reference.help_blocks(cli_reference.CLI_PAGE.read_text(encoding="utf-8"))
    assert set(blocks) == {"quasigrasp", *COMMANDS}, f"one help block per command; {FIX}"


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_option_and_argument_is_documented(name: str) -> None:
    section = _sections()[name]
    for param in _command(name).params:
        if isinstance(param, click.Option):
            for opt in [*param.opts, *param.secondary_opts]:
                assert re.search(rf"(?<![\w-]){re.escape(opt)}(?![\w-])", section), (
                    f"docs/cli.md, quasigrasp {name}: option {opt} is not documented; {FIX}")
        else:
            metavar = param.human_readable_name.upper()
            assert metavar in section, f"docs/cli.md, quasigrasp {name}: argument {metavar} is not documented"


@pytest.mark.parametrize("name", ["quasigrasp", *sorted(COMMANDS)])
def test_help_blocks_are_the_commands_help(name: str) -> None:
    blocks = cli_reference.help_blocks(cli_reference.CLI_PAGE.read_text(encoding="utf-8"))
    assert blocks.get(name) == cli_reference.block_body(name), f"the help of {name} changed; {FIX}"


def test_every_command_is_in_the_top_level_help() -> None:
    top = cli_reference.help_text("quasigrasp")
    for name, (_, _, line) in COMMANDS.items():
        assert re.search(rf"^  {re.escape(name)}\s", top, flags=re.M), name
        assert line.split(" ")[0] in top
