"""The one tolerance policy: every tolerance of the package lives in ``quasigrasp.tolerances``.

The rule, checked on the source with ``ast`` and ``tokenize``: outside ``tolerances.py`` no
module of ``src/quasigrasp`` holds a numeric literal ``x`` with ``0 < |x| < 1e-3``, nor one
written with a negative exponent (``1e-3``, ``5e-2``): a threshold that decides zero, equality,
roundoff, convergence or degeneracy is a named field of a policy there, with its role in the
docstring. ``ALLOWED`` lists, with the reason, the few literals that are not tolerances;
``PENDING`` the ones that are, waiting for the owner of the file they are in (the field that
replaces each is named). An entry that matches nothing any more must be struck
(``test_every_listed_literal_still_exists``).
"""

from __future__ import annotations

import ast
import dataclasses
import io
import re
import tokenize
from pathlib import Path

import numpy as np
import pytest

import quasigrasp
from quasigrasp import tolerances as policy

PACKAGE = Path(quasigrasp.__file__).resolve().parent
LIMIT = 1e-3

#: (file relative to the package, the literal as written, text of its line) -> why it is no tolerance
ALLOWED: dict[tuple[str, str, str], str] = {
    ("cli/commands/paper.py", "1e-3", "if r.d >= 1e-3 else fmt(r.d, 2)"):
        "display, not a tolerance: a d below 1e-3 would read 0.000 with the table's three decimals, so it is "
        "printed in scientific notation",
    ("batch/run.py", "1e-9", "rate = records / max(time.perf_counter() - self.start, 1e-9)"):
        "a floor on an elapsed time (seconds) so that the progress rate is finite, not a tolerance",
    ("files/grasp_columns.py", "1e-280", "_TINY_NORMAL2 = 1e-280"):
        "the range of IEEE doubles, not a tolerance: a squared normal length below it underflows when the "
        "normal is normalised, so the fast reader leaves that grasp to the checking path",
}

#: literals that are tolerances, in files whose owner has not moved them yet -> the policy field to use
PENDING: dict[tuple[str, str, str], str] = {
    ("closure/form.py", "1e-9", 'engine: str = "auto", rtol: float = 1e-9'):
        "DEFAULT_TOLERANCES.rank (the function compares rtol with it already)",
    ("closure/strong_force.py", "1e-9", 'engine: str = "auto", tol: float = 1e-9'):
        "DEFAULT_TOLERANCES.positive (the core's squeezable_single takes tol_pos)",
    ("closure/strong_force.py", "1e-12", "def _clean(x: FloatArray, tiny: float = 1e-12)"):
        "DEFAULT_TOLERANCES.roundoff",
    ("files/scene_file.py", "1e-12", "tol=1e-12 * float(np.abs(vertices).max())"):
        "GEOMETRY_TOLERANCES.degenerate (a centre of mass within it of the outline is inside)",
    ("files/scene_file.py", "1e-9", "t - times[-1] < 1e-9 * max(1.0, abs(t))"):
        "SIMULATION_TOLERANCES.duration (waypoints closer than it are one)",
    ("files/grasp_columns.py", "1e-12", "<= (1e-12 * scale)[:, None, None]"):
        "DEFAULT_TOLERANCES.roundoff (Gravity's inertia check in grasp.py, which this mirrors)",
    ("files/grasp_columns.py", "1e-9", "+ 1e-9 * np.abs("):
        "DEFAULT_TOLERANCES.symmetry (Gravity's inertia check in grasp.py, which this mirrors)",
}


def tolerance_literals(source: str) -> list[tuple[int, str]]:
    """(line, literal as written) of every number in ``source`` that looks like a tolerance:
    ``0 < |x| < LIMIT``, or written with a negative exponent. Strings and docstrings (doctests)
    are not numbers and are not looked at."""
    tree = ast.parse(source)
    small = {
        (node.lineno, node.col_offset)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant) and type(node.value) in (float, complex)
        and 0.0 < abs(node.value) < LIMIT
    }
    found = []
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type != tokenize.NUMBER:
            continue
        if tok.start in small or re.search(r"[eE]-", tok.string):
            found.append((tok.start[0], tok.string))
    return found


def _sources() -> list[tuple[str, str]]:
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).as_posix()
        if rel != "tolerances.py":
            out.append((rel, path.read_text(encoding="utf-8")))
    return out


def _listed(rel: str, literal: str, line: str) -> tuple[str, str, str] | None:
    for key in (*ALLOWED, *PENDING):
        if key[0] == rel and key[1] == literal and key[2] in line:
            return key
    return None


def _scan() -> tuple[list[str], set[tuple[str, str, str]]]:
    violations, matched = [], set()
    for rel, source in _sources():
        lines = source.splitlines()
        for lineno, literal in tolerance_literals(source):
            key = _listed(rel, literal, lines[lineno - 1])
            if key is None:
                violations.append(f"src/quasigrasp/{rel}:{lineno}: {literal}  | {lines[lineno - 1].strip()}")
            else:
                matched.add(key)
    return violations, matched


def test_no_tolerance_literal_outside_the_policy() -> None:
    violations, _ = _scan()
    assert not violations, ("numeric tolerances outside quasigrasp/tolerances.py (name them in a policy there, "
                            "or list them in ALLOWED with the reason):\n" + "\n".join(violations))


def test_every_listed_literal_still_exists() -> None:
    _, matched = _scan()
    gone = [key for key in (*ALLOWED, *PENDING) if key not in matched]
    assert not gone, f"strike these from ALLOWED/PENDING, they are gone: {gone}"


def test_the_lists_stay_short() -> None:
    assert len(ALLOWED) <= 5


SYNTHETIC = '''
"""A docstring with 1e-12 in a doctest:

>>> f(1e-9)
"""
import math

LABEL = "tol 1e-9"           # a string: not a number
HALF = 0.5
COUNT = 12
BIG = 1e6
EPS = 1e-9
def f(x, tol=2.5e-7):        # a default
    if abs(x) < 0.0005:      # a small decimal
        return -3E-4 * x     # negative, upper-case exponent
    return x * 1e-3          # not below the limit, but written as a tolerance
GRID = 0.001                 # the limit itself, as a decimal: a plain number
'''


def test_the_scan_finds_violations_in_a_synthetic_source() -> None:
    found = tolerance_literals(SYNTHETIC)
    lines = SYNTHETIC.splitlines()
    by_text = {text: lines[lineno - 1].split("#")[0].strip() for lineno, text in found}
    assert set(by_text) == {"1e-9", "2.5e-7", "0.0005", "3E-4", "1e-3"}, found
    assert by_text["1e-9"] == "EPS = 1e-9"
    assert by_text["0.0005"] == "if abs(x) < 0.0005:"
    assert by_text["3E-4"] == "return -3E-4 * x"


def test_a_new_literal_in_a_package_file_would_fail(monkeypatch: pytest.MonkeyPatch) -> None:
    """The real scan, on the package with one literal added, reports it by file and line."""
    sources = _sources()
    before, _ = _scan()
    rel, text = next((r, s) for r, s in sources if r == "report.py")
    doctored = text + "\n\ndef _is_zero(x: float) -> bool:\n    return abs(x) < 1e-10\n"
    monkeypatch.setitem(globals(), "_sources", lambda: [(r, doctored if r == rel else s) for r, s in sources])
    after, _ = _scan()
    line = doctored.splitlines().index("    return abs(x) < 1e-10") + 1
    assert [v for v in after if v not in before] == [f"src/quasigrasp/report.py:{line}: 1e-10  | return abs(x) < 1e-10"]


# ----------------------------------------------------------------------------- the policies
POLICIES = [policy.GeometryTolerances, policy.SimulationTolerances, policy.DisplayTolerances,
            policy.SimplexTolerances, policy.FrictionTolerances]


@pytest.mark.parametrize("cls", POLICIES, ids=lambda c: c.__name__)
def test_every_field_of_a_policy_has_its_role_in_the_docstring(cls: type) -> None:
    assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen  # type: ignore[attr-defined]
    for f in dataclasses.fields(cls):
        assert f"``{f.name}``" in (cls.__doc__ or ""), f"{cls.__name__}.{f.name} has no role in the docstring"


def test_every_field_of_tolerances_has_its_role_in_the_module_docstring() -> None:
    doc = policy.__doc__ or ""
    for f in dataclasses.fields(policy.Tolerances):
        first = f.name.split("_")[0]
        assert f"``{f.name}``" in doc or f"``{first}_" in doc, f"Tolerances.{f.name} has no role in the table"


def test_the_core_array_is_unchanged_by_the_fields_after_it() -> None:
    names = [f.name for f in dataclasses.fields(policy.Tolerances)]
    assert names[:9] == ["rank", "feasibility", "positive", "optimality", "equilibrium", "pinv_cutoff", "roundoff",
                         "no_length", "twist_roundoff"]
    assert policy.N_FLOATS == 11 and policy.TWIST_ROUNDOFF == 8 and policy.CONDITIONING == 9 and policy.LP_MARGIN == 10
    t = policy.Tolerances(symmetry=1e-6, same_twist=1e-6, nnls_iterations_per_variable=3)
    assert np.array_equal(t.as_array(), policy.DEFAULT_TOLERANCES.as_array())


@pytest.mark.parametrize(("cls", "field", "bad"), [
    (policy.Tolerances, "symmetry", 0.0), (policy.Tolerances, "same_twist", 1.5),
    (policy.Tolerances, "lp_margin", 1e-9),  # below the LP engines' feasibility tolerances: no certificate
    (policy.Tolerances, "nnls_iterations_per_variable", 0), (policy.GeometryTolerances, "contact", float("nan")),
    (policy.SimulationTolerances, "max_halvings", 2.5), (policy.SimulationTolerances, "flat", -1e-6),
    (policy.DisplayTolerances, "printed", True), (policy.FrictionTolerances, "max_bisections", 0),
    (policy.FrictionTolerances, "conic_accuracy", float("inf")), (policy.FrictionTolerances, "grid_ratio", 1.0),
])
def test_a_policy_refuses_bad_values(cls: type, field: str, bad: object) -> None:
    with pytest.raises(ValueError, match=field):
        cls(**{field: bad})


@pytest.mark.parametrize(("field", "other"), [("grid_high", "grid_ratio"), ("grid_ratio", "grid_high")])
def test_the_friction_grid_error_names_only_the_bad_field(field: str, other: str) -> None:
    with pytest.raises(ValueError) as exc:
        policy.FrictionTolerances(**{field: 0.5})
    assert str(exc.value) == f"FrictionTolerances.{field} must be above 1, got 0.5"
    assert other not in str(exc.value)


def test_the_defaults_of_the_layers_are_the_policies() -> None:
    from quasigrasp.geometry import DEFAULT_CONTACT_TOLERANCE
    from quasigrasp.grasp import clean_roundoff
    from quasigrasp.hand.kinematics import project_pose
    from quasigrasp.motion.second_order import resolve_indeterminate
    from quasigrasp.simulation.scene import DEFAULT_SCENE_TOLERANCE

    assert policy.GEOMETRY_TOLERANCES.contact == DEFAULT_CONTACT_TOLERANCE
    assert policy.SIMULATION_TOLERANCES.contact == DEFAULT_SCENE_TOLERANCE
    assert clean_roundoff.__defaults__ == (policy.DEFAULT_TOLERANCES.roundoff,)
    assert project_pose.__defaults__[0] == policy.SIMULATION_TOLERANCES.projection_iterations  # type: ignore[index]
    assert resolve_indeterminate.__kwdefaults__["eps"] == policy.SIMULATION_TOLERANCES.displacement
    assert resolve_indeterminate.__kwdefaults__["flat_tol"] == policy.SIMULATION_TOLERANCES.flat
    from quasigrasp.friction import _programs, bound, closure

    friction = policy.FRICTION_TOLERANCES
    assert friction.max_bisections == closure.MAX_BISECTIONS == bound.MAX_BISECTIONS
    assert (friction.grid_high, friction.grid_ratio, 1.0 / friction.grid_high) == (
        bound.GRID_HIGH, bound.GRID_RATIO, bound.GRID_LOW)
    assert friction.conic_accuracy == _programs.CONIC_ACCURACY


# ------------------------------------------------------------------------- one slack rule
def test_the_classical_slack_rule_is_the_cores() -> None:
    """The classical approach's per-contact slack tolerance (numpy, over all combinations at
    once) is :func:`quasigrasp.core.motion.slack_tolerance`, entry for entry."""
    from quasigrasp.core import motion as core_motion
    from quasigrasp.core.jit import interpreted
    from quasigrasp.motion.classical import _slack_tol

    rule = interpreted(core_motion.slack_tolerance)
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(5, 3)), rng.normal(size=5)
    q = rng.normal(size=(4, 3))
    tol = policy.DEFAULT_TOLERANCES.feasibility
    many, one = _slack_tol(a, q, b, tol), _slack_tol(a, q[0], b, tol)
    assert many.shape == (4, 5) and one.shape == (5,)
    for n in range(4):
        expected = [rule(np.ascontiguousarray(a.T), i, q[n], float(b[i]), tol) for i in range(5)]
        np.testing.assert_allclose(many[n], expected, rtol=1e-14)
    np.testing.assert_allclose(one, many[0], rtol=1e-14)
