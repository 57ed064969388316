"""Hypothesis strategies for the fuzz suite: arbitrary JSON values, and valid files mutated.

A mutation replaces the value at a random path of a valid document (a packaged example) by an
arbitrary JSON value, deletes a key, or adds one: most mutants are still nearly valid, so that
the readers' deep checks are reached, not only the first type check.
"""

from __future__ import annotations

import copy
import json
import os
from typing import Any

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from quasigrasp.files.examples import example_text

#: every fuzz test: no deadline (the first call may compile or import), a bounded number of examples
#: (the whole folder runs in well under 20 s), the same ones at each run; QUASIGRASP_FUZZ_EXAMPLES=N
#: runs N random ones instead (a longer hunt)
_HUNT = os.environ.get("QUASIGRASP_FUZZ_EXAMPLES", "").strip()
FUZZ = settings(deadline=None, max_examples=int(_HUNT) if _HUNT else 40, derandomize=not _HUNT, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

#: the words of the file formats, so that random keys hit real fields
WORDS = ["dimension", "contacts", "point", "normal", "gravity", "mass", "center_of_mass", "acceleration",
         "inertia", "external_wrench", "hand", "palm", "fingers", "finger", "link", "joint_angles",
         "joint_velocities", "hand_velocity", "hand_normal_velocity", "object", "polygon", "polyhedron",
         "density", "tolerance", "fingertip", "radius", "mu", "description", "wrench_matrix",
         "reference_point", "name", "trajectory", "time", "steps", "step_size", "contact_tolerance",
         "start", "end", "thickness", "base_pose", "link_lengths", "pose", "mesh", "x"]

numbers = st.one_of(
    st.integers(min_value=-10, max_value=10),
    st.integers(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-5, max_value=5),
    st.sampled_from([0, 1, -1, 0.5, 1e-300, 1e300, 10**400, 2**63]),
)
scalars = st.one_of(st.none(), st.booleans(), numbers, st.text(max_size=8), st.sampled_from(WORDS))
keys = st.one_of(st.sampled_from(WORDS), st.text(max_size=6))


def json_values(max_leaves: int = 12) -> st.SearchStrategy[Any]:
    return st.recursive(scalars, lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(keys, inner, max_size=4)), max_leaves=max_leaves)


def _paths(doc: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


@st.composite
def mutants(draw: st.DrawFn, names: list[str], rounds: int = 2) -> Any:
    """A packaged example (by name) with up to ``rounds`` random mutations."""
    doc = copy.deepcopy(json.loads(example_text(draw(st.sampled_from(names)))))
    for _ in range(draw(st.integers(min_value=1, max_value=rounds))):
        paths = _paths(doc)
        path = draw(st.sampled_from(paths))
        action = draw(st.sampled_from(["replace", "replace", "delete", "add"]))
        if not path:
            if action == "replace":
                doc = draw(json_values())
            continue
        parent = doc
        for p in path[:-1]:
            parent = parent[p]
        last = path[-1]
        if action == "replace":
            parent[last] = draw(json_values())
        elif action == "delete":
            del parent[last]
        elif isinstance(parent, dict):
            parent[draw(keys)] = draw(json_values())
        else:
            parent.insert(last, draw(json_values()))
    return doc


GRASP_EXAMPLES = ["box_on_floor", "cube_form_closure", "cube_in_corner", "figure4_palm", "figure5_v_groove",
                  "finger_pushes_box", "table1_alpha_1.2"]
HAND_EXAMPLES = ["finger_pushes_box"]
OBJECT_EXAMPLES = ["pentagon_with_object"]
SCENE_EXAMPLES = ["box_push_level_palm", "box_on_tilted_palm", "box_into_tilted_corner"]


def field_named(exc: BaseException) -> bool:
    """A GraspInputError that names a field, its problem in one line. The field is the offending key
    as written (the command line prints it on one line), so it is empty, or holds a line break, only
    when that key does: ``{"": 1}`` gives ``: unknown key``."""
    field = getattr(exc, "field", None)
    problem = str(getattr(exc, "problem", ""))
    if not isinstance(field, str) or "\n" in problem:
        return False
    return field.strip() != "" or problem.startswith("unknown key")
