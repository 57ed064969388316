"""``quasigrasp plot GRASP -o FILE``: writes the image, prints one line; bad input is one stderr line, exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

import quasigrasp as qg
from quasigrasp.cli import main
from quasigrasp.paper import figure_five


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def fig5_file(tmp_path: Path) -> str:
    path = tmp_path / "fig5.json"
    qg.save_grasp(figure_five(0.0), path)
    return str(path)


def test_plot_writes_png_and_says_so(fig5_file: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out_png = tmp_path / "grasp.png"
    code, out, err = run(["plot", fig5_file, "-o", str(out_png), "--dpi", "40"], capsys)
    assert code == 0, err
    assert out.count("\n") == 1 and str(out_png) in out
    assert "indeterminate" in out and "(0, 1)" in out  # the free direction's ICR
    with Image.open(out_png) as im:
        assert im.format == "PNG" and im.size[0] > 50


def test_plot_unstable_reports_icr(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "g.json"
    qg.save_grasp(figure_five(0.2), path)
    code, out, err = run(["plot", str(path), "-o", str(tmp_path / "g.svg")], capsys)
    assert code == 0, err
    assert "unstable" in out and "ICR (0, 1)" in out
    assert (tmp_path / "g.svg").read_text().lstrip().startswith("<?xml")


def test_no_motion(fig5_file: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["plot", fig5_file, "-o", str(tmp_path / "n.png"), "--no-motion", "--dpi", "30"], capsys)
    assert code == 0, err
    assert "not predicted" in out and "ICR" not in out
    assert (tmp_path / "n.png").exists()


def test_bad_grasp_file_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 0]}],
                               "external_wrench": [0, -1, 0]}))
    code, out, err = run(["plot", str(bad), "-o", str(tmp_path / "b.png")], capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "normal" in err and "Traceback" not in err
    assert not (tmp_path / "b.png").exists()


def test_bad_output_suffix_names_the_option(fig5_file: str, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["plot", fig5_file, "-o", str(tmp_path / "g.jpg")], capsys)
    assert out == ""
    assert code == 2 and err.count("\n") == 1
    assert "-o: unsupported suffix" in err
    code, _, err = run(["plot", fig5_file, "-o", str(tmp_path / "missing" / "g.png")], capsys)
    assert code == 2 and "-o:" in err and err.count("\n") == 1


def test_missing_output_option_is_a_usage_error(fig5_file: str, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["plot", fig5_file], capsys)
    assert code == 2 and err.count("\n") == 1
