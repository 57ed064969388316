"""Grasps built on purpose at a boundary: the exact answers differ from the tolerance decisions
where they should, and the floating-point results say "borderline"."""

from __future__ import annotations

from fractions import Fraction

import pytest

import quasigrasp as qg
from quasigrasp.exact import exact_problem
from quasigrasp.reproduction.paper import figure_five, table_one_grasp

G = qg.Grasp.from_dict


def _table_one_like(x: str | float, y: str | float) -> qg.Grasp:
    """Table I's W_n with the fourth column (x, y, 0) (matrix form, numbers as given)."""
    return G({"wrench_matrix": [[0, 0, 1, x], [1, 1, 0, y], [-1, 0, "7/4", 0]], "external_wrench": [0, 0, 0]})


def test_a_measure_of_order_1e_12_is_form_closure_exactly():
    g = _table_one_like("-1e-12", -1)
    f, e = qg.form_closure(g), qg.form_closure(g, exact=True)
    assert not f.form_closure and f.borderline and "exact=True" in f.message  # below the tolerance 1e-9
    assert e.form_closure and qg.check_certificate(g, e)
    assert 0 < e.exact_measure < Fraction(1, 10**11)
    assert "floating-point test" in e.message  # the exact result says the tolerance decision differs


def test_a_rational_grasp_exactly_on_the_boundary_has_d_zero():
    """alpha = atan(7/4) exactly (column (-4, -7) / sqrt(65), scaled): d = 0, and a twist proves it."""
    for x, y in (("-4", "-7"), ("-0.1", "-0.175"), ("-2/5", "-7/10")):
        g = _table_one_like(x, y)
        e = qg.form_closure(g, exact=True)
        assert qg.check_certificate(g, e)
        assert not e.form_closure and e.exact_measure == 0 and e.exact_certificate.measure == 0
        z = e.exact_certificate.twist
        w = exact_problem(g).W
        assert all(sum((w[k][j] * z[k] for k in range(3)), Fraction(0)) >= 0 for j in range(4))


def test_decimal_strings_are_taken_literally_floats_by_their_binary_value():
    """"0.1" and "0.175" are 1/10 and 7/40 (on the boundary, d = 0); the floats 0.1 and 0.175 are
    other rationals, a hair to one side of it."""
    strings = qg.form_closure(_table_one_like("-0.1", "-0.175"), exact=True)
    floats = qg.form_closure(_table_one_like(-0.1, -0.175), exact=True)
    assert exact_problem(_table_one_like("-0.1", "-0.175")).W[0][3] == Fraction(-1, 10)
    assert exact_problem(_table_one_like(-0.1, -0.175)).W[0][3] == Fraction(-0.1)
    assert strings.exact_certificate.measure == 0
    assert floats.exact_certificate.measure != 0 or floats.exact_certificate.twist != strings.exact_certificate.twist


def test_centre_of_gravity_off_the_normals_meeting_point_by_1e_15():
    """Fig. 5 with the centre of gravity 1e-15 beside the point where the normals meet: to
    tolerance indeterminate (and flagged), exactly unstable; exactly below it: indeterminate."""
    g = figure_five(1e-15)
    f, e = qg.predict_motion(g), qg.predict_motion(g, exact=True)
    assert f.status is qg.MotionStatus.INDETERMINATE and f.borderline
    assert e.status is qg.MotionStatus.UNSTABLE and qg.check_certificate(g, e)
    assert "floating-point answer" in e.message
    on = figure_five(0.0)
    assert qg.predict_motion(on, exact=True).status is qg.MotionStatus.INDETERMINATE


def test_normals_through_one_point_to_within_1e_15_have_full_rank_exactly():
    """Three normals meeting at (0, 1) up to 1e-15: rank 2 to tolerance, 3 exactly."""
    g = G({"dimension": 2, "contacts": [{"point": [-1, 0], "normal": [1, 1]}, {"point": [1, 0], "normal": [-1, 1]},
                                        {"point": ["1e-15", 2], "normal": [0, -1]}],
           "gravity": {"mass": 1, "center_of_mass": [0, "0.5"], "acceleration": [0, "-9.81"]}})
    f, e = qg.form_closure(g), qg.form_closure(g, exact=True)
    assert f.rank == 2 and e.rank == 3 and qg.check_certificate(g, e)
    # the finger's moment about the V's point, 1e-15, forbids any force on it: c_3 = 0 exactly
    m = qg.predict_motion(g, exact=True)
    assert qg.check_certificate(g, m) and m.exact_forces[2] == 0 and m.status is qg.MotionStatus.INDETERMINATE


def test_tolerance_decisions_far_from_a_boundary_are_not_flagged():
    assert not qg.form_closure(table_one_grasp(1.2)).borderline
    assert not qg.form_closure(table_one_grasp(1.5707)).borderline  # d = 9.6e-5 is far above 1e-9
    assert not qg.predict_motion(figure_five(0.1)).borderline


def test_table_two_boundary_a_equals_one_is_strong_force_closure_exactly():
    """a = 1: c_null,3 = 0 and c_row,3 = 0 exactly, so Theorem 3 holds on the boundary."""
    from quasigrasp.reproduction.paper import table_two_grasp

    g = table_two_grasp(1.0)
    r = qg.strong_force_closure(g, exact=True)
    assert r.strong_force_closure and qg.check_certificate(g, r)
    assert r.exact_certificate.row_intensities[2] >= 0 and not r.exact_certificate.squeezable[2]


@pytest.mark.parametrize("engine", ["auto", "highs"])
def test_the_engine_of_the_warm_start_does_not_change_the_answer(engine):
    g = figure_five(1e-15)
    e = qg.predict_motion(g, engine=engine, exact=True)
    assert e.status is qg.MotionStatus.UNSTABLE and qg.check_certificate(g, e)
    t = _table_one_like("-1e-12", -1)
    assert qg.form_closure(t, engine=engine, exact=True).exact_measure == qg.form_closure(t, exact=True).exact_measure
