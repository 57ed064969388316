"""The certificate checker rejects tampered certificates: an entry of an equality, or of a tight
inequality, changed by one unit in the last place (slack entries may stay valid)."""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

import pytest

import quasigrasp as qg
from quasigrasp.exact import CertificateError, exact_problem
from quasigrasp.reproduction.paper import figure_five, figure_four, table_one_grasp, table_two_grasp


def _ulp(x: Fraction) -> Fraction:
    return Fraction(math.ulp(float(x)))


def _rejected(grasp, result, cert_path, field, index, delta) -> bool:
    """Does the checker reject ``result`` with entry ``index`` of ``field`` (in the certificate at
    ``cert_path``, a tuple of attribute names) moved by ``delta``?"""
    def tamper(cert, path):
        if not path:
            values = list(getattr(cert, field))
            values[index] += delta
            return dataclasses.replace(cert, **{field: tuple(values)})
        return dataclasses.replace(cert, **{path[0]: tamper(getattr(cert, path[0]), path[1:])})

    bad = dataclasses.replace(result, exact_certificate=tamper(result.exact_certificate, cert_path))
    try:
        qg.check_certificate(grasp, bad)
    except CertificateError:
        return True
    return False


def _both_ways(grasp, result, path, field, index) -> tuple[bool, bool]:
    cert = result.exact_certificate
    for name in path:
        cert = getattr(cert, name)
    x = getattr(cert, field)[index]
    return (_rejected(grasp, result, path, field, index, _ulp(x)),
            _rejected(grasp, result, path, field, index, -_ulp(x)))


CASES = {
    "form closed (Table I 1.2)": (table_one_grasp(1.2), "form"),
    "form open (Table I 1.04)": (table_one_grasp(1.04), "form"),
    "strong (Table II 0.4)": (table_two_grasp(0.4), "strong"),
    "stable (pushed box)": (qg.Grasp.planar([[-1, 0], [1, 0], [-1, 1]], [[0, 1], [0, 1], [1, 0]],
                                            gravity=qg.Gravity(1.0, [0, 1], [-1.0, -9.76]),
                                            hand_velocity=[[0, 0], [0, 0], [0.1, 0]]), "motion"),
    "indeterminate (Fig. 4)": (figure_four(), "motion"),
    "unstable (Fig. 5 off)": (figure_five(0.1), "motion"),
}


def _result(grasp, kind):
    return {"form": qg.form_closure, "strong": qg.strong_force_closure, "motion": qg.predict_motion}[kind](
        grasp, exact=True)


#: (case, path, field): every entry enters an equality, so either change is rejected
EQUALITIES = [
    ("form closed (Table I 1.2)", (), "measure"),
    ("form closed (Table I 1.2)", ("lp",), "x"),
    ("form closed (Table I 1.2)", ("lp",), "row_dual"),
    ("form closed (Table I 1.2)", ("lp",), "col_dual"),
    ("form open (Table I 1.04)", ("lp",), "x"),
    ("strong (Table II 0.4)", (), "row_intensities"),
    ("strong (Table II 0.4)", (), "row_coefficients"),
    ("strong (Table II 0.4)", (), "squeeze_intensities"),
    ("strong (Table II 0.4)", ("lp37",), "x"),
    ("strong (Table II 0.4)", ("lp37",), "row_dual"),
    ("stable (pushed box)", (), "intensities"),
    ("stable (pushed box)", (), "velocity"),
    ("indeterminate (Fig. 4)", (), "velocity"),
]


@pytest.mark.parametrize(("case", "path", "field"), EQUALITIES, ids=lambda v: str(v))
def test_an_entry_of_an_equality_moved_by_one_ulp_is_rejected(case, path, field):
    grasp, kind = CASES[case]
    result = _result(grasp, kind)
    assert qg.check_certificate(grasp, result)
    cert = result.exact_certificate
    for name in path:
        cert = getattr(cert, name)
    values = getattr(cert, field)
    values = values if isinstance(values, tuple) else (values,)
    for i in range(len(values)):
        if isinstance(getattr(cert, field), tuple):
            up, down = _both_ways(grasp, result, path, field, i)
        else:  # a scalar field
            bad = dataclasses.replace(cert, **{field: values[0] + _ulp(values[0])})
            with pytest.raises(CertificateError):
                qg.check_certificate(grasp, dataclasses.replace(result, exact_certificate=bad))
            continue
        if field == "intensities" and values[i] == 0 and case.startswith("stable"):
            assert up or down
        else:
            assert up and down, f"{field}[{i}] = {values[i]} moved by one ulp passed"


#: (case, path, field, W^T-vector of the inequality): a tight inequality W^T v >= 0 (or >= b)
TIGHT = [
    ("form open (Table I 1.04)", (), "twist"),
    ("unstable (Fig. 5 off)", (), "falling_twist"),
    ("indeterminate (Fig. 4)", (), "free_direction"),
]


@pytest.mark.parametrize(("case", "path", "field"), TIGHT, ids=lambda v: str(v))
def test_an_entry_of_a_tight_inequality_moved_by_one_ulp_is_rejected_one_way(case, path, field):
    grasp, kind = CASES[case]
    result = _result(grasp, kind)
    v = getattr(result.exact_certificate, field)
    w = exact_problem(grasp).W
    wtv = [sum((w[k][j] * v[k] for k in range(len(v))), Fraction(0)) for j in range(len(w[0]))]
    tight = [j for j, x in enumerate(wtv) if x == 0]
    assert tight  # the vertex certificates sit on some constraints
    for k in range(len(v)):
        if any(w[k][j] != 0 for j in tight):
            up, down = _both_ways(grasp, result, path, field, k)
            assert up or down, f"{field}[{k}] moved by one ulp either way passed"


def test_status_and_fields_must_match_the_certificate():
    g = table_one_grasp(1.2)
    r = qg.form_closure(g, exact=True)
    with pytest.raises(CertificateError):
        qg.check_certificate(g, dataclasses.replace(r, exact_measure=r.exact_measure + _ulp(r.exact_measure)))
    with pytest.raises(CertificateError):
        qg.check_certificate(g, dataclasses.replace(r, exact_certificate=dataclasses.replace(
            r.exact_certificate, closed=False)))
    with pytest.raises(CertificateError):
        qg.check_certificate(table_one_grasp(1.21), r)  # another grasp
    with pytest.raises(CertificateError):
        qg.check_certificate(g, qg.form_closure(g))  # a floating-point result has none
    m = qg.predict_motion(figure_five(0.1), exact=True)
    with pytest.raises(CertificateError):
        qg.check_certificate(figure_five(0.1), dataclasses.replace(m, exact_certificate=dataclasses.replace(
            m.exact_certificate, status="indeterminate")))
