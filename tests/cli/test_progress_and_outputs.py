"""Progress bars on stderr (only on a terminal) for the long commands, and bench writes files only
where asked."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from quasigrasp.cli import main
from quasigrasp.cli.commands import bench as bench_command
from quasigrasp.cli.commands import paper as paper_command
from quasigrasp.cli.progress import progress_enabled
from quasigrasp.files.scene_file import load_scene
from quasigrasp.reproduction.study import run_study
from quasigrasp.simulation import simulate


class Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_no_bar_unless_stderr_is_a_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("QUASIGRASP_NO_PROGRESS", raising=False)
    monkeypatch.setattr("sys.stderr", io.StringIO())
    assert not progress_enabled()
    monkeypatch.setattr("sys.stderr", Terminal())
    assert progress_enabled()
    monkeypatch.setenv("QUASIGRASP_NO_PROGRESS", "1")
    assert not progress_enabled()


def test_simulate_draws_a_bar_on_a_terminal_only(monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.delenv("QUASIGRASP_NO_PROGRESS", raising=False)
    assert main(["simulate", "example:box_push_level_palm", "--no-table"]) == 0
    captured = capsys.readouterr()
    assert captured.err == "" and "outcome: completed" in captured.out
    terminal = Terminal()
    monkeypatch.setattr("sys.stderr", terminal)
    assert main(["simulate", "example:box_push_level_palm", "--no-table"]) == 0
    assert "simulate:" in terminal.getvalue() and "%|" in terminal.getvalue()
    assert "simulate:" not in capsys.readouterr().out  # the output itself is unchanged


def test_study_and_simulate_report_progress() -> None:
    done: list[int] = []
    run_study(2, 3, 0, progress=done.append)
    assert done == [1, 2]
    scene = load_scene("example:box_push_level_palm")
    times: list[float] = []
    result = simulate(scene, progress=times.append)
    assert len(times) == len(result.steps) - 1 and times == sorted(times) and times[-1] == scene.end_time


def test_paper_reports_each_section(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(paper_command, "experiment_summary", lambda quick: "experiment")
    monkeypatch.setattr(paper_command, "study_summary", lambda quick: "study")
    labels: list[str] = []
    text = paper_command.paper_report(progress=labels.append)
    assert labels == [label for label, _ in paper_command.paper_parts()]
    assert labels[:2] == ["Table I", "Table II"] and text.endswith("experiment\n\nstudy")


def test_bench_writes_nothing_unless_asked(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    results = []
    real = bench_command.run_experiment

    def recording(**kwargs):  # type: ignore[no-untyped-def]
        results.append(real(**kwargs))
        return results[-1]

    monkeypatch.setattr(bench_command, "run_experiment", recording)
    assert main(["bench", "--quick", "--per-nc", "1"]) == 0
    out = capsys.readouterr().out
    assert "Timing experiment" in out and "plot:" not in out
    assert list(tmp_path.iterdir()) == [], "bench wrote into the working directory unasked"
    # asked: -o (or --plot) and --json, each written where named
    pytest.importorskip("matplotlib")
    monkeypatch.setattr(bench_command, "run_experiment", lambda **kwargs: results[0])
    assert main(["bench", "--quick", "--per-nc", "1", "-o", "timing.png", "--json", "timing.json"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["timing.json", "timing.png"]
    assert json.loads((tmp_path / "timing.json").read_text())["rows"]
    assert main(["bench", "--quick", "--per-nc", "1", "--plot", "timing.png"]) == 2  # exists: --force
    assert "--plot" in capsys.readouterr().err
