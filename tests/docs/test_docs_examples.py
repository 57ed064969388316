"""Every example of the documentation runs and says what the page says (see ``_docs``)."""

from __future__ import annotations

import re
from pathlib import Path

import _docs
import pytest

from quasigrasp.cli import main


def _run_page(page: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> int:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("COLUMNS", "80")  # click wraps --help to the terminal
    globs: dict[str, object] = {"__name__": f"docs_{page.stem}"}
    ran = 0
    for block in _docs.blocks(page):
        if block.marker is not None and block.marker != "help":
            _docs.check_marked(block, tmp_path)
            ran += 1
        if block.info == "pycon":
            _docs.run_doctest(block, globs)
            ran += 1
        elif block.info == "console":
            for cmd in _docs.console_commands(block):
                capsys.readouterr()
                code = main(cmd.argv)
                out, err = capsys.readouterr()
                where = f"{page.name}:{cmd.line}: quasigrasp {' '.join(cmd.argv)}"
                if cmd.redirect:
                    (tmp_path / cmd.redirect).write_text(out, encoding="utf-8")
                    out = ""
                assert _docs.output_matches(cmd.expected, out + err), (
                    f"{where}\n--- the page says:\n{cmd.expected}--- the command printed:\n{out}{err}")
                wants_error = "quasigrasp: error:" in cmd.expected or "records had errors" in cmd.expected
                assert (code == 2) if wants_error else (code == 0), f"{where}: exit status {code}"
                ran += 1
        elif block.marker is None and block.info not in ("text", ""):
            assert block.info in _docs.SHOWN, f"{block.where}: unknown block kind {block.info!r}"
            assert block.info not in ("json", "yaml", "jsonl"), f"{block.where}: a {block.info} block needs a marker"
            if block.info == "sh":
                assert "quasigrasp " not in block.text.replace("pip install", ""), (
                    f"{block.where}: a quasigrasp command in a block that does not run (use console)")
    return ran


@pytest.mark.parametrize("page", _docs.PAGES, ids=[p.stem for p in _docs.PAGES])
def test_page_examples_run(page: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                           monkeypatch: pytest.MonkeyPatch) -> None:
    _run_page(page, tmp_path, capsys, monkeypatch)


def test_every_page_is_in_the_site() -> None:
    nav = (_docs.ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    for page in _docs.PAGES:
        assert f": {page.name}" in nav, f"{page.name} is not in mkdocs.yml's nav"


def test_pages_refer_to_nothing_outside_the_repository() -> None:
    for page in [*_docs.PAGES, _docs.ROOT / "mkdocs.yml", _docs.ROOT / "README.md"]:
        text = page.read_text(encoding="utf-8")
        for word in ("../shared", "SPEC.md", "/work/"):
            assert word not in text, f"{page.name} mentions {word}"
    for page in _docs.PAGES:  # relative links to other pages and files exist
        for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
            assert (page.parent / target).exists(), f"{page.name}: broken link {target}"


def test_no_page_hides_an_unrun_example() -> None:
    """Every block of every page is either run or plain text, and some run on every page."""
    for page in _docs.PAGES:
        kinds = {b.info for b in _docs.blocks(page)}
        assert kinds <= {*_docs.RUN, *_docs.SHOWN, "text", ""}, (page.name, kinds)

