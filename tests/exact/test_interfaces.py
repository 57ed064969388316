"""Exact mode at the interfaces: decimal strings in grasp files, Fractions as "p/q" in the JSON,
``quasigrasp analyze --exact`` and the borderline hint of the plain report."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

import quasigrasp as qg
from quasigrasp.cli import main
from quasigrasp.exact import exact_problem, parse_number

FIG5_NEAR = {"dimension": 2,
             "contacts": [{"point": [-1, 0], "normal": [1, 1]}, {"point": [1, 0], "normal": [-1, 1]}],
             "gravity": {"mass": 1, "center_of_mass": ["1e-15", "0.5"], "acceleration": [0, "-9.81"],
                         "inertia": "1/2"}}


def _run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(args)
    return code, capsys.readouterr().out


@pytest.mark.parametrize(("text", "value"), [
    ("0.1", Fraction(1, 10)), ("1/3", Fraction(1, 3)), ("-2.5e-3", Fraction(-1, 400)), (" 7 / 4 ", Fraction(7, 4)),
    ("1e-15", Fraction(1, 10**15)), ("3", 3)])
def test_decimal_strings(text, value):
    assert parse_number(text) == value


@pytest.mark.parametrize("text", ["nan", "inf", "0x10", "1/0", "abc", "1e999", "", "1//2"])
def test_what_is_not_a_decimal_string(text):
    with pytest.raises(ValueError):
        parse_number(text)


def test_a_grasp_file_keeps_its_decimal_strings_exact(tmp_path: Path):
    path = tmp_path / "g.json"
    path.write_text(json.dumps(FIG5_NEAR))
    g = qg.load_grasp(path)
    assert g.gravity.center_of_mass.tolist() == [1e-15, 0.5]  # the floats
    p = exact_problem(g)
    assert p.g == (0, Fraction(-981, 100), Fraction(-981, 100) * Fraction(1, 10**15))  # the exact moment
    plain = qg.Grasp.from_dict({**FIG5_NEAR, "gravity": {**FIG5_NEAR["gravity"], "center_of_mass": [1e-15, 0.5],
                                                        "acceleration": [0, -9.81]}})
    assert exact_problem(plain).g[2] == Fraction(-9.81) * Fraction(1e-15)  # floats: their binary values


def test_yaml_fractions(tmp_path: Path):
    path = tmp_path / "g.yaml"
    path.write_text("wrench_matrix: [[0, 0, 1, -4], [1, 1, 0, -7], [-1, 0, 7/4, 0]]\nexternal_wrench: [0, 0, 0]\n")
    g = qg.load_grasp(path)
    assert exact_problem(g).W[2][2] == Fraction(7, 4)
    r = qg.form_closure(g, exact=True)
    assert not r.form_closure and r.exact_measure == 0 and qg.check_certificate(g, r)


def test_a_bad_string_names_its_field():
    bad = {**FIG5_NEAR, "contacts": [{"point": ["one", 0], "normal": [1, 1]}, FIG5_NEAR["contacts"][1]]}
    with pytest.raises(qg.GraspInputError, match=r"contacts\[0\]\.point"):
        qg.Grasp.from_dict(bad)


def test_exact_fields_are_p_over_q_strings_in_json():
    g = qg.Grasp.from_dict(FIG5_NEAR)
    d = qg.form_closure(g, exact=True).to_dict()
    assert d["exact"] is True and d["exact_measure"] == "0/1"
    assert d["exact_certificate"]["kind"] == "form_closure" and d["exact_certificate"]["rank"] == 2
    m = qg.predict_motion(g, exact=True).to_dict()
    assert m["status"] == "unstable"
    assert all(isinstance(v, str) and "/" in v for v in m["exact_certificate"]["falling_twist"])
    f = qg.form_closure(g).to_dict()
    assert f["exact"] is False and f["exact_measure"] is None and f["exact_certificate"] is None


def test_analyze_exact_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    path = tmp_path / "g.json"
    path.write_text(json.dumps(FIG5_NEAR))
    code, out = _run(["analyze", "--exact", "--json", str(path)], capsys)
    assert code in (0, None)
    d = json.loads(out)
    assert d["motion"]["status"] == "unstable" and d["motion"]["exact"] is True
    assert d["strong_force_closure"]["exact_certificate"]["kind"] == "strong_force_closure"
    code, out = _run(["analyze", "--exact", str(path)], capsys)
    assert "certificate checked: yes" in out and "unstable" in out


def test_analyze_prints_the_borderline_hint(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    path = tmp_path / "g.json"
    path.write_text(json.dumps(FIG5_NEAR))
    _, out = _run(["analyze", str(path)], capsys)
    assert "borderline" in out and "--exact" in out
    d = json.loads(_run(["analyze", "--json", str(path)], capsys)[1])
    assert d["motion"]["borderline"] is True and d["motion"]["status"] == "indeterminate"


def test_analysis_passes_exact_through():
    g = qg.Grasp.from_dict(FIG5_NEAR)
    a = qg.analyze(g, exact=True)
    assert a.form.exact and a.strong.exact and a.motion.exact
    assert all(qg.check_certificate(g, r) for r in (a.form, a.strong, a.motion))
