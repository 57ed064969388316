"""A command whose optional extra is missing says which extra to install (one line, exit 2)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize(("hidden", "extra"), [("matplotlib", "plot"), ("PIL", "plot")])
def test_plot_without_its_extra_names_the_extra(tmp_path: Path, hidden: str, extra: str) -> None:
    code = (f"import sys; sys.modules[{hidden!r}] = None\n"
            "from quasigrasp.cli import main\n"
            f"sys.exit(main(['plot', {str(EXAMPLES / 'figure5_v_groove.json')!r}, '-o', "
            f"{str(tmp_path / 'x.png')!r}]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2
    assert out.stderr == (f"quasigrasp: error: this needs {hidden}, an optional extra: "
                          f"pip install 'quasigrasp[{extra}]'\n")
    assert out.stdout == ""
    assert not (tmp_path / "x.png").exists()
