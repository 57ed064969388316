"""``quasigrasp plot GRASP -o FILE``: writes the image, prints one line; bad input is one stderr line, exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

import quasigrasp as qg
from quasigrasp.cli import main
from quasigrasp.reproduction.paper import figure_five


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
    # Fig. 5: at rest (least-kinetic-energy q_dot = 0), free to turn about the normals' intersection (0, 1)
    assert out == f"wrote {out_png}: status indeterminate; at rest; free-direction ICR (0, 1)\n"
    with Image.open(out_png) as im:
        assert im.format == "PNG" and 200 < im.size[0] < 600 and 100 < im.size[1] < 400  # cropped, at 40 dpi


def test_plot_unstable_reports_icr(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "g.json"
    qg.save_grasp(figure_five(0.2), path)
    code, out, err = run(["plot", str(path), "-o", str(tmp_path / "g.svg")], capsys)
    assert code == 0, err
    # the COM beside the normals' intersection: it falls turning about that point
    assert out == f"wrote {tmp_path / 'g.svg'}: status unstable; falling motion ICR (0, 1)\n"
    assert (tmp_path / "g.svg").read_text().lstrip().startswith("<?xml")


def test_no_motion(fig5_file: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["plot", fig5_file, "-o", str(tmp_path / "n.png"), "--no-motion", "--dpi", "30"], capsys)
    assert code == 0, err
    assert out == f"wrote {tmp_path / 'n.png'}: status not predicted (--no-motion)\n"
    assert (tmp_path / "n.png").exists()


def test_bad_grasp_file_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 0]}],
                               "external_wrench": [0, -1, 0]}))
    code, out, err = run(["plot", str(bad), "-o", str(tmp_path / "b.png")], capsys)
    assert code == 2 and out == ""
    assert err == "quasigrasp: error: contacts[0].normal: is zero\n"
    assert not (tmp_path / "b.png").exists()


def test_bad_output_suffix_names_the_option(fig5_file: str, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["plot", fig5_file, "-o", str(tmp_path / "g.jpg")], capsys)
    assert out == ""
    assert code == 2 and err == "quasigrasp: error: -o: unsupported suffix '.jpg' (use .png, .svg or .pdf)\n"
    code, _, err = run(["plot", fig5_file, "-o", str(tmp_path / "missing" / "g.png")], capsys)
    assert code == 2 and err == f"quasigrasp: error: -o: directory '{tmp_path / 'missing'}' does not exist\n"


def test_missing_output_option_is_a_usage_error(fig5_file: str, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["plot", fig5_file], capsys)
    assert code == 2 and err == "quasigrasp: error: Missing option '-o' / '--output'. (see 'quasigrasp plot --help')\n"


def test_matrix_form_grasp_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "m.json"
    path.write_text(json.dumps({"wrench_matrix": [[0, 0, 1], [1, 1, 0], [-1, 0, 1.75]], "external_wrench": [0, -1, 0]}))
    code, out, err = run(["plot", str(path), "-o", str(tmp_path / "m.png")], capsys)
    assert code == 2 and out == ""
    assert err == ("quasigrasp: error: grasp: nothing to draw: the grasp is given in matrix form "
                   "(W_n without contact points)\n")
    assert not (tmp_path / "m.png").exists()


def test_plot_a_grasp_with_an_object(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    example = Path(__file__).resolve().parents[2] / "examples" / "pentagon_with_object.json"
    code, out, err = run(["plot", str(example), "-o", str(tmp_path / "p.png"), "--dpi", "40"], capsys)
    assert code == 0, err
    assert out == f"wrote {tmp_path / 'p.png'}: status first_order_stable; ICR (0.4, 0.53)\n"
