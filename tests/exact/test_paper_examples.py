"""The paper's examples in exact mode (Table I at every alpha, Table II, Fig. 4, Fig. 5), every
certificate checked, the measures checked against cddlib's GMP rational LP."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from _exact_helpers import cdd_form_measure, cdd_lp, needs_cdd

import quasigrasp as qg
from quasigrasp.closure import closure_type
from quasigrasp.exact import exact_problem
from quasigrasp.reproduction.paper import (
    TABLE_ONE,
    TABLE_TWO,
    figure_five,
    figure_four,
    table_one_grasp,
    table_two_grasp,
)


@pytest.mark.parametrize(("alpha", "printed"), TABLE_ONE)
def test_table_one_exact(alpha, printed):
    g = table_one_grasp(alpha)
    r = qg.form_closure(g, exact=True)
    assert qg.check_certificate(g, r)
    f = qg.form_closure(g)
    assert r.exact and isinstance(r.exact_measure, Fraction)
    assert r.form_closure == f.form_closure == (math.atan(7 / 4) < alpha < math.pi / 2)
    assert r.measure == float(r.exact_measure) and abs(r.measure - f.measure) < 1e-12
    assert round(r.measure, 2 if printed else 3) == pytest.approx(printed, abs=0.011)
    if alpha == 1.5707:  # printed as 0: exactly 9.63e-5 (the float alpha's W_n, taken as exact)
        assert 9.6e-5 < r.exact_measure < 9.7e-5


@needs_cdd
@pytest.mark.parametrize("alpha", [a for a, _ in TABLE_ONE])
def test_table_one_measure_is_cddlibs(alpha):
    g = table_one_grasp(alpha)
    r = qg.form_closure(g, exact=True)
    assert r.exact_certificate.measure == cdd_form_measure(exact_problem(g).W)


@pytest.mark.parametrize(("a", "objective", "kind", "null"), TABLE_TWO)
def test_table_two_exact(a, objective, kind, null):
    g = table_two_grasp(a)
    fc = qg.form_closure(g, exact=True)
    r = qg.strong_force_closure(g, form=fc, exact=True)
    assert qg.check_certificate(g, fc) and qg.check_certificate(g, r)
    assert closure_type(fc, r) == kind
    if r.lp_feasible:
        assert r.exact_objective == Fraction(objective).limit_denominator(10)
        assert r.null_intensities.tolist() == pytest.approx(list(null), abs=1e-12)
    assert r.strong_force_closure == (kind == "strong_force")


@needs_cdd
@pytest.mark.parametrize("a", [a for a, *_ in TABLE_TWO])
def test_table_two_lp37_is_cddlibs(a):
    g = table_two_grasp(a)
    r = qg.strong_force_closure(g, exact=True)
    p = exact_problem(g)
    lower = [max(Fraction(0), -v) for v in r.exact_certificate.row_intensities]
    status, opt = cdd_lp([-1] * 4, p.W, [0] * 3, [0] * 3, lower, [1] * 4)
    assert status == ("optimal" if r.lp_feasible else "infeasible")
    if r.lp_feasible:
        assert -opt == r.exact_objective


def test_figure_four_is_indeterminate_exactly():
    g = figure_four()
    r = qg.predict_motion(g, exact=True)
    assert qg.check_certificate(g, r)
    assert r.status is qg.MotionStatus.INDETERMINATE
    cert = r.exact_certificate
    assert cert.free_direction[0] < 0 and cert.free_direction[1:] == (0, 0)  # faster to the left
    assert r.exact_forces[2] == 0 and r.active_contacts == (0, 1)  # the finger carries nothing
    assert r.active_contacts_independent  # Corollary 5.3: the forces are unique
    f = qg.predict_motion(g)
    assert f.status is r.status and f.borderline


@pytest.mark.parametrize(("offset", "status"), [(0.0, "indeterminate"), (0.1, "unstable"), (-0.1, "unstable")])
def test_figure_five_exact(offset, status):
    g = figure_five(offset)
    r = qg.predict_motion(g, exact=True)
    assert qg.check_certificate(g, r)
    assert r.status.value == status
    if status == "indeterminate":  # the rotation about the point where the normals meet, (0, 1)
        vx, vy, w = r.exact_certificate.free_direction
        assert vy == 0 and vx == w  # v = w x (p - (0, 1)) at the origin: (w, 0)
    assert qg.predict_motion(g).status.value == status


@needs_cdd
@pytest.mark.parametrize("grasp", [figure_four(), figure_five(), figure_five(0.1)], ids=["fig4", "fig5", "fig5-off"])
def test_figure_force_formulation_is_cddlibs(grasp):
    p = exact_problem(grasp)
    r = qg.predict_motion(grasp, exact=True)
    status, opt = cdd_lp([-v for v in p.b], p.W, [-v for v in p.g], [-v for v in p.g], [0] * p.n_c, [None] * p.n_c)
    if r.status.value == "unstable":
        assert status == "infeasible"
    else:
        assert status == "optimal"
        assert opt == -sum((bi * ci for bi, ci in zip(p.b, r.exact_forces, strict=True)), Fraction(0))
