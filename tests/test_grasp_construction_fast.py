"""Building a grasp fast (``Grasp.planar`` / ``Grasp.spatial`` from contacts).

Plain input -- float arrays, or lists of lists of Python numbers -- takes a fast path (one
vectorised check of all the contact matrices, Python floats for a few planar contacts, no second
round of checks in ``__post_init__``). These tests hold it to:

* the arrays of a straightforward reference written here (W_n columns ``(n_i/|n_i|, (p_i - r) x
  n_i/|n_i|)``, g_ext from the external wrench or gravity, ``J_n theta_dot = n . v`` with its
  roundoff dropped), on thousands of random planar and spatial grasps;
* the very arrays, bit for bit and in the same memory order, of the checking path (the same
  input as tuples, which the fast path leaves to it);
* the same refusals of bad input, ``GraspInputError`` naming the field.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quasigrasp.grasp import Grasp, Gravity
from quasigrasp.tolerances import Tolerances
from quasigrasp.validation import MAX_MAGNITUDE, GraspInputError

HYP = settings(derandomize=True, max_examples=60, deadline=None)
NAN, INF = float("nan"), float("inf")
ARRAYS = ("wrench_matrix", "external_wrench", "hand_normal_velocity", "points", "normals", "hand_velocity",
          "reference_point")


# ------------------------------------------------------------------------------- the reference
def reference(points, normals, external_wrench=None, gravity=None, hand_velocity=None, reference_point=None,
              hand_normal_velocity=None):
    """W_n, g_ext and J_n theta_dot, straight from the definitions (numpy, no shortcuts)."""
    p = np.array(points, dtype=float)
    nrm = np.array(normals, dtype=float)
    dim = p.shape[1]
    r = np.zeros(dim) if reference_point is None else np.array(reference_point, dtype=float)
    u = nrm / np.linalg.norm(nrm, axis=1)[:, None]
    rel = p - r
    if dim == 2:
        moments = (rel[:, 0] * u[:, 1] - rel[:, 1] * u[:, 0])[None, :]
    else:
        moments = np.cross(rel, u).T
    w = np.vstack([u.T, moments]) + 0.0
    if gravity is not None:
        f = gravity.mass * gravity.acceleration
        arm = gravity.center_of_mass - r
        g = np.array([f[0], f[1], arm[0] * f[1] - arm[1] * f[0]]) if dim == 2 else np.concatenate([f, np.cross(arm, f)])
        g = g + 0.0
    else:
        g = np.array(external_wrench, dtype=float)
    if hand_velocity is not None:
        v = np.array(hand_velocity, dtype=float)
        b = np.einsum("ij,ij->i", u, v)
        b = np.where(np.abs(b) <= 1e-12 * np.linalg.norm(v, axis=1), 0.0, b) + 0.0  # roundoff of tangent motion
    elif hand_normal_velocity is not None:
        b = np.array(hand_normal_velocity, dtype=float)
    else:
        b = np.zeros(len(p))
    return {"wrench_matrix": w, "external_wrench": g, "hand_normal_velocity": b, "normals": u, "points": p,
            "reference_point": r}


def assert_close_to_reference(grasp, ref):
    """Bit for bit, or within 1 ulp where the reference sums in another order."""
    for name, want in ref.items():
        got = getattr(grasp, name)
        assert got.shape == want.shape and got.dtype == np.float64, name
        np.testing.assert_array_max_ulp(got, want, maxulp=1)
    assert not np.signbit(grasp.wrench_matrix[grasp.wrench_matrix == 0.0]).any(), "W_n holds -0.0"


def assert_same_arrays(a, b):
    """The same arrays bit for bit (signed zeros too), with the same memory order and flags."""
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        if x is None or y is None:
            assert x is y, name
            continue
        assert x.dtype == y.dtype and x.shape == y.shape, name
        assert x.tobytes(order="A") == y.tobytes(order="A"), name
        # the same memory order (strides of axes of length 1 are arbitrary)
        assert strides(x) == strides(y), name
        assert x.flags.writeable == y.flags.writeable, name
    for name in ("gravity", "hand", "normal_jacobian", "joint_velocity", "tolerances"):
        assert getattr(a, name) is getattr(b, name), name


def strides(x):
    return [s for s, k in zip(x.strides, x.shape, strict=True) if k > 1]


def as_tuples(x):
    """The same numbers as nested tuples: valid input the fast path leaves to the checking path."""
    return tuple(map(tuple, np.asarray(x).tolist())) if np.ndim(x) == 2 else tuple(np.asarray(x).tolist())


# ------------------------------------------------------------------------------ random grasps
def random_case(rng, dim):
    n = int(rng.choice([1, 2, 3, 4, 6, 8, 9, 10, 11, 12, 14, 15, 16, 20, 33]))

    def values(*shape):
        x = rng.normal(size=shape) * 10.0 ** rng.integers(-6, 7, size=shape)
        x[rng.random(shape) < 0.12] = 0.0
        x[rng.random(shape) < 0.08] = -0.0
        return x

    points, normals = values(n, dim), values(n, dim)
    normals[np.all(normals == 0.0, axis=1)] = 1.0
    kw = {}
    if rng.random() < 0.7:
        kw["external_wrench"] = values(3 if dim == 2 else 6)
    else:
        kw["gravity"] = Gravity(float(rng.uniform(0.1, 5.0)), values(dim), values(dim))
    r = rng.random()
    if r < 0.45:
        kw["hand_velocity"] = values(n, dim)
    elif r < 0.55:  # tangent to the surface: the normal velocity is roundoff, dropped to 0
        t = normals[:, ::-1] * ([1, -1] if dim == 2 else [1, 0, -1]) * rng.normal(size=(n, 1))
        kw["hand_velocity"] = t
    elif r < 0.75:
        kw["hand_normal_velocity"] = values(n)
    if rng.random() < 0.3:
        kw["reference_point"] = values(dim)
    form = rng.choice(["lists", "arrays", "int lists", "float32"])
    if form == "int lists":
        points, normals = np.round(points * 4), np.round(normals * 4)
        normals[np.all(normals == 0.0, axis=1)] = 1.0
    if form == "float32":
        points, normals = points.astype(np.float32).astype(float), normals.astype(np.float32).astype(float)
    return n, points, normals, kw, form


def convert(x, form):
    if form == "lists":
        return np.asarray(x).tolist()
    if form == "int lists":
        return np.asarray(x).astype(int).tolist() if np.ndim(x) == 2 else np.asarray(x).tolist()
    if form == "float32":
        return np.asarray(x, dtype=np.float32) if np.ndim(x) == 2 else np.asarray(x)
    return np.array(x)


@pytest.mark.parametrize("dim", [2, 3])
def test_random_grasps_match_the_reference_and_the_checking_path(dim):
    rng = np.random.default_rng(20240 + dim)
    for _ in range(700 if dim == 2 else 500):  # 1200 grasps in all
        _, points, normals, kw, form = random_case(rng, dim)
        given_kw = {k: (convert(v, form) if isinstance(v, np.ndarray) else v) for k, v in kw.items()}
        make = Grasp.planar if dim == 2 else Grasp.spatial
        grasp = make(convert(points, form), convert(normals, form), **given_kw)
        ref = reference(convert(points, form), convert(normals, form), **given_kw)  # the numbers the grasp got
        assert_close_to_reference(grasp, ref)
        # the checking path (tuples): the same arrays, bit for bit, in the same memory order
        slow_kw = {k: (as_tuples(v) if isinstance(v, np.ndarray | list) else v) for k, v in given_kw.items()}
        slow = make(as_tuples(convert(points, form)), as_tuples(convert(normals, form)), **slow_kw)
        assert_same_arrays(grasp, slow)


@pytest.mark.parametrize("n", [1, 2, 8, 10, 11, 14, 15, 40])
@pytest.mark.parametrize("form", ["lists", "arrays"])
def test_planar_every_path_bit_for_bit(n, form):
    """Python floats (a few contacts) and numpy (many) give the same grasp as the checking path."""
    rng = np.random.default_rng(n)
    angles = rng.uniform(0, 2 * np.pi, n)
    points = np.column_stack([np.cos(angles), np.sin(angles)]) * rng.uniform(0.1, 3.0, (n, 1))
    points[0] = [-0.0, 0.0]
    normals = -points * rng.uniform(0.5, 2.0, (n, 1))
    normals[0] = [0.0, -2.0]
    hv = rng.normal(size=(n, 2))
    hv[-1] = normals[-1][::-1] * [1, -1]  # tangent
    cases = [dict(external_wrench=[0.0, -9.81, 0.0], hand_velocity=hv),
             dict(gravity=Gravity(2.0, [0.1, -0.2], [0.0, -9.81]), reference_point=[0.5, -1.0]),
             dict(external_wrench=np.array([1.0, 0.0, -0.5]), hand_normal_velocity=rng.normal(size=n)),
             dict(external_wrench=[0, 0, 0])]
    conv = (lambda x: np.asarray(x).tolist()) if form == "lists" else np.array
    for kw in cases:
        fast_kw = {k: (conv(v) if isinstance(v, np.ndarray) and k != "external_wrench" else v) for k, v in kw.items()}
        grasp = Grasp.planar(conv(points), conv(normals), **fast_kw)
        slow_kw = {k: (as_tuples(v) if isinstance(v, np.ndarray | list) else v) for k, v in kw.items()}
        assert_same_arrays(grasp, Grasp.planar(as_tuples(points), as_tuples(normals), **slow_kw))
        assert_close_to_reference(grasp, reference(points, normals, **kw))


def test_fast_path_is_taken_for_plain_input_only(monkeypatch):
    """Lists and float arrays skip __post_init__ (already checked); other valid input takes it."""
    calls = []
    original = Grasp.__post_init__
    monkeypatch.setattr(Grasp, "__post_init__", lambda self: (calls.append(1), original(self))[1])
    pts, nrm = [[0.0, 0.0], [1.0, 0.0], [0, 1]], [[0, 1], [0.0, 1.0], [1.0, 0.0]]
    Grasp.planar(pts, nrm, external_wrench=[0, -1, 0], hand_velocity=[[0, 1]] * 3)
    Grasp.planar(np.array(pts, float), np.array(nrm, float), external_wrench=np.zeros(3))
    Grasp.spatial([[0, 0, 0]] * 20, [[0, 0, 1]] * 20, external_wrench=[0] * 6, reference_point=[1, 2, 3])
    assert calls == []
    Grasp.planar(as_tuples(pts), nrm, external_wrench=[0, -1, 0])
    Grasp.planar(np.asfortranarray(np.array(pts, float)), np.array(nrm, float), external_wrench=[0, -1, 0])
    assert len(calls) == 2


def test_fast_grasp_is_a_complete_grasp():
    hand, jn, jv = object(), np.eye(2), np.array([0.5])
    tol = Tolerances()
    g = Grasp.planar([[0, 0], [1, 0]], [[0, 1], [0, 1]], external_wrench=[0, -1, 0], hand=hand,
                     normal_jacobian=jn, joint_velocity=jv, tolerances=tol)
    # every field is set, and to what the checking path (tuples) sets it
    slow = Grasp.planar(((0, 0), (1, 0)), ((0, 1), (0, 1)), external_wrench=(0, -1, 0), hand=hand,
                        normal_jacobian=jn, joint_velocity=jv, tolerances=tol)
    for f in dataclasses.fields(Grasp):
        fast_value, slow_value = getattr(g, f.name), getattr(slow, f.name)
        if isinstance(slow_value, np.ndarray):
            assert fast_value.tobytes() == slow_value.tobytes() and fast_value.shape == slow_value.shape, f.name
        else:
            assert fast_value is slow_value or fast_value == slow_value, f.name
    np.testing.assert_array_equal(g.wrench_matrix, [[0, 0], [1, 1], [0, 1]])  # (n, x n_y - y n_x)
    assert g.hand is hand and g.normal_jacobian is jn and g.joint_velocity is jv and g.tolerances is tol
    assert repr(g) == repr(slow) and repr(g).startswith("Grasp(")
    assert (g.n_q, g.n_c, g.dimension) == (3, 2, 2)
    with pytest.raises(dataclasses.FrozenInstanceError):
        g.points = None  # type: ignore[misc]


def test_inputs_are_copied_and_left_alone():
    pts = np.array([[0.0, 0.0], [1.0, 0.5]])
    nrm = np.array([[0.0, 2.0], [-1.0, 0.0]])
    hv = np.array([[0.1, 0.2], [0.3, -0.1]])
    ext = np.array([0.0, -1.0, 0.0])
    lists = [[0.0, 0.0], [1.0, 0.5]]
    g = Grasp.planar(pts, nrm, external_wrench=ext, hand_velocity=hv)
    h = Grasp.planar(lists, nrm.tolist(), external_wrench=ext.tolist())
    for a in (pts, nrm, hv, ext):
        assert a.flags.writeable
    before = (g.points.copy(), g.normals.copy(), g.hand_velocity.copy(), g.external_wrench.copy())
    pts[:] = 7.0
    nrm[:] = 7.0
    hv[:] = 7.0
    ext[:] = 7.0
    lists[0][0] = 7.0
    for got, want in zip((g.points, g.normals, g.hand_velocity, g.external_wrench), before, strict=True):
        np.testing.assert_array_equal(got, want)
    assert h.points[0, 0] == 0.0
    for name in ("wrench_matrix", "external_wrench", "hand_normal_velocity"):
        assert not getattr(g, name).flags.writeable
    assert g.points.flags.writeable and g.normals.flags.writeable


# ------------------------------------------------------------------------------- bad input
P2 = [[0.0, 0.0], [1.0, 0.5], [-1.0, 2.0]]
N2 = [[0.0, 1.0], [-1.0, 0.0], [0.6, -0.8]]
V2 = [[0.1, 0.2], [0.0, 0.0], [-0.3, 0.1]]
P3 = [[0.0, 0.0, 0.0], [1.0, 0.5, 0.2], [-1.0, 2.0, 3.0]]
N3 = [[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.6, -0.8, 0.0]]
V3 = [[0.1, 0.2, 0.0], [0.0, 0.0, 0.0], [-0.3, 0.1, 0.5]]

#: (what, the value put in, field of the error)
BAD_NUMBERS = [
    ("bool", True, None), ("numpy bool", np.bool_(False), None), ("nan", NAN, None), ("inf", INF, None),
    ("-inf", -INF, None), ("1e200", 1e200, None), ("above MAX_MAGNITUDE", 2 * MAX_MAGNITUDE, None),
    ("huge int", 10**400, None), ("string", "1", None), ("None", None, None), ("list", [1.0], None),
    ("complex", 1j, None),
]
FIELDS = {  # keyword (or argument) -> the field named in the error
    "points": "contacts.point", "normals": "contacts.normal", "hand_velocity": "contacts.hand_velocity",
    "external_wrench": "external_wrench", "reference_point": "reference_point",
    "hand_normal_velocity": "hand_normal_velocity",
}


def build(dim, form="lists", **changes):
    """Grasp.planar/spatial of a good 3-contact grasp with some arguments replaced."""
    args = {"points": P2 if dim == 2 else P3, "normals": N2 if dim == 2 else N3,
            "external_wrench": [0.0, -1.0, 0.0] if dim == 2 else [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]}
    args.update(changes)
    if form == "arrays":
        args = {k: (np.array(v) if isinstance(v, list) else v) for k, v in args.items()}
    make = Grasp.planar if dim == 2 else Grasp.spatial
    return make(args.pop("points"), args.pop("normals"), **args)


def put(base, value, row=1, col=0):
    out = [list(r) for r in base]
    out[row][col] = value
    return out


def error_of(fn):
    with pytest.raises(GraspInputError) as info:
        fn()
    return str(info.value)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("what, value, _", BAD_NUMBERS, ids=[b[0] for b in BAD_NUMBERS])
@pytest.mark.parametrize("where", list(FIELDS))
def test_bad_number_anywhere_names_the_field(dim, what, value, _, where):
    good = {"points": P2 if dim == 2 else P3, "normals": N2 if dim == 2 else N3,
            "hand_velocity": V2 if dim == 2 else V3,
            "external_wrench": [0.0, -1.0, 0.0] if dim == 2 else [0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
            "reference_point": [0.0] * dim, "hand_normal_velocity": [0.0, 0.5, 1.0]}
    bad = put(good[where], value) if isinstance(good[where][0], list) else [good[where][0], value, *good[where][2:]]
    msg = error_of(lambda: build(dim, **{where: bad}))
    assert msg.startswith(FIELDS[where] + ": "), msg
    # the message is the checking path's, word for word
    as_tuple = tuple(map(tuple, bad)) if isinstance(bad[0], list) else tuple(bad)
    assert msg == error_of(lambda: build(dim, **{where: as_tuple}))


def test_bad_number_messages():
    assert error_of(lambda: build(2, points=put(P2, True))) == "contacts.point: expected numbers, got a boolean"
    assert error_of(lambda: build(2, normals=put(N2, NAN))) == \
        "contacts.normal: contains a non-finite number (nan or inf)"
    assert error_of(lambda: build(2, hand_velocity=put(V2, 1e200))) == \
        f"contacts.hand_velocity: contains a number of magnitude above {MAX_MAGNITUDE:g}"
    assert error_of(lambda: build(3, external_wrench=[0, 0, True, 0, 0, 0])) == \
        "external_wrench: expected numbers, got a boolean"
    assert error_of(lambda: build(2, form="arrays", points=np.array(P2) > 0)) == \
        "contacts.point: expected numbers, got booleans"
    assert error_of(lambda: build(2, form="arrays", points=np.array(put(P2, INF)))).startswith(
        "contacts.point: contains")


@pytest.mark.parametrize("n", [3, 12, 30])  # Python floats, and numpy
@pytest.mark.parametrize("form", ["lists", "arrays"])
@pytest.mark.parametrize("dim", [2, 3])
def test_zero_normal_names_the_contact(n, form, dim):
    pts = [[float(i)] + [0.0] * (dim - 1) for i in range(n)]
    nrm = [[0.0] * (dim - 1) + [1.0] for _ in range(n)]
    for i in (0, 2, n - 1):
        bad = put(nrm, 0.0, row=i, col=dim - 1)
        assert error_of(lambda: build(dim, form, points=pts, normals=bad)) == f"contacts[{i}].normal: is zero"  # noqa: B023
    tiny = put(nrm, 1e-170, row=1, col=dim - 1)  # its square underflows: zero
    assert error_of(lambda: build(dim, form, points=pts, normals=tiny)) == "contacts[1].normal: is zero"


@pytest.mark.parametrize("form", ["lists", "arrays"])
@pytest.mark.parametrize("dim", [2, 3])
def test_wrong_shapes_name_the_field(form, dim):
    P, N, V = (P2, N2, V2) if dim == 2 else (P3, N3, V3)
    other = 3 if dim == 2 else 2
    cases = [
        (dict(normals=N[:2]), "contacts.normal"),
        (dict(points=P[:2]), "contacts.normal"),
        (dict(hand_velocity=V[:2]), "contacts.hand_velocity"),
        (dict(hand_velocity=[r[:-1] for r in V]), "contacts.hand_velocity"),
        (dict(external_wrench=[0.0] * (3 if dim == 3 else 6)), "external_wrench"),
        (dict(hand_normal_velocity=[0.0, 1.0]), "hand_normal_velocity"),
        (dict(reference_point=[0.0] * other), "reference_point"),
        (dict(points=[[0.0] * other] * 3, normals=[[1.0] * other] * 3), "contacts.point"),  # wrong dimension
        (dict(normals=[[1.0] * other] * 3), "contacts.normal"),
        (dict(points=[], normals=[]), "contacts.point"),
        (dict(points=P[0], normals=N[0]), "contacts.point"),
    ]
    for changes, field in cases:
        msg = error_of(lambda: build(dim, form, **changes))  # noqa: B023
        assert msg.startswith(field + ": "), (changes, msg)
    assert error_of(lambda: build(dim, form, points=np.zeros((0, dim)), normals=np.zeros((0, dim)))) == \
        "contacts: at least one contact is required"


@pytest.mark.parametrize("dim", [2, 3])
def test_ragged_strings_and_containers_name_the_field(dim):
    P = P2 if dim == 2 else P3
    ragged = [P[0] + [1.0], P[1][:-1], P[2]]  # as many numbers in all, unevenly
    for bad in (ragged, [P[0], P[1][:-1], P[2]], "abc", {"a": 1}, [dict.fromkeys(range(dim), 0)] * 3,
                [set(range(dim))] * 3, [str(r) for r in P], None, 3.0):
        assert error_of(lambda: build(dim, points=bad)).startswith("contacts.point: "), bad  # noqa: B023
        assert error_of(lambda: build(dim, normals=bad)).startswith("contacts.normal: "), bad  # noqa: B023


def test_load_and_velocity_conflicts_name_the_field():
    assert error_of(lambda: Grasp.planar(P2, N2)).startswith("external_wrench: ")
    g = Gravity(1.0, [0, 0], [0, -1])
    assert error_of(lambda: Grasp.planar(P2, N2, external_wrench=[0, 0, 0], gravity=g)).startswith("external_wrench: ")
    assert error_of(lambda: Grasp.planar(P2, N2, gravity={"mass": 1})) == "gravity: expected a quasigrasp.Gravity"
    assert error_of(lambda: Grasp.spatial(P3, N3, gravity=g)).startswith("gravity.center_of_mass: ")
    assert error_of(lambda: build(2, hand_velocity=V2, hand_normal_velocity=[0, 0, 0])).startswith("hand_velocity: ")
    assert error_of(lambda: build(2, tolerances="x")).startswith("tolerances: ")
    with pytest.raises(TypeError, match="unexpected keyword argument 'bogus'"):
        build(2, bogus=1)


def test_results_above_the_magnitude_limit_name_the_field():
    """Inputs within MAX_MAGNITUDE whose moments or normal velocities exceed it (as before)."""
    big = MAX_MAGNITUDE
    assert error_of(lambda: build(2, points=[[big, -big]] * 3, normals=[[0.6, 0.8]] * 3)) == \
        f"wrench_matrix: contains a number of magnitude above {big:g}"
    assert error_of(lambda: build(2, hand_velocity=[[big, -big]] * 3)) == \
        f"hand_normal_velocity: contains a number of magnitude above {big:g}"
    heavy = Gravity(big, [big, big], [0.0, -big])
    assert error_of(lambda: Grasp.planar(P2, N2, gravity=heavy)).startswith("external_wrench: ")
    # at the limit itself, fine
    assert build(2, points=[[big, 0.0]] * 3, normals=[[1.0, 0.0]] * 3).points[0, 0] == big


@HYP
@given(dim=st.sampled_from([2, 3]), where=st.sampled_from(["points", "normals", "hand_velocity"]),
       row=st.integers(0, 2), col=st.integers(0, 2), form=st.sampled_from(["lists", "arrays"]),
       value=st.sampled_from([NAN, INF, -INF, 1e151, -1e300]))
def test_non_finite_or_huge_anywhere_names_the_field(dim, where, row, col, form, value):
    good = {"points": P2 if dim == 2 else P3, "normals": N2 if dim == 2 else N3,
            "hand_velocity": V2 if dim == 2 else V3}
    bad = put(good[where], value, row=row, col=col % dim)
    msg = error_of(lambda: build(dim, form, **{where: bad}))
    assert msg.startswith(FIELDS[where] + ": contains "), msg


# ------------------------------------------------------------- Grasp(...) itself still checks
def test_direct_construction_still_validates():
    w = np.array([[0.0, 1.0], [1.0, 0.0], [0.0, 0.5]])
    ok = Grasp(w, np.zeros(3), np.zeros(2))
    assert not ok.wrench_matrix.flags.writeable
    bad_w = w.copy()
    bad_w[2, 1] = NAN
    assert error_of(lambda: Grasp(bad_w, np.zeros(3), np.zeros(2))).startswith("wrench_matrix: ")
    assert error_of(lambda: Grasp([*w.tolist(), [0, 0]], np.zeros(4), np.zeros(2))).startswith("wrench_matrix: ")
    zero = w.copy()
    zero[:2, 1] = 0.0
    assert error_of(lambda: Grasp(zero, np.zeros(3), np.zeros(2))) == \
        "wrench_matrix column 1: has a zero force part (zero normal)"
    assert error_of(lambda: Grasp(w, [0, True, 0], np.zeros(2))).startswith("external_wrench: ")
    assert error_of(lambda: Grasp(w, np.zeros(3), [0.0])).startswith("hand_normal_velocity: ")
    assert error_of(lambda: Grasp(w, np.zeros(3), np.zeros(2), tolerances=1)).startswith("tolerances: ")
    assert error_of(lambda: Grasp.from_matrices([[1e200], [0], [0]], [0, 0, 0])).startswith("wrench_matrix: ")


def test_gravity_still_validates_and_its_wrench_is_exact():
    assert error_of(lambda: Gravity(True, [0, 0], [0, -1])).startswith("gravity.mass: ")
    assert error_of(lambda: Gravity(1.0, [0, 0, 0, 0], [0, -1])).startswith("gravity.center_of_mass: ")
    assert error_of(lambda: Gravity(1.0, [0, 0], [0, NAN])).startswith("gravity.acceleration: ")
    rng = np.random.default_rng(7)
    for _ in range(300):
        dim = int(rng.choice([2, 3]))
        grav = Gravity(float(rng.uniform(0.1, 9)), rng.normal(size=dim) * 10.0 ** rng.integers(-5, 5),
                       rng.normal(size=dim))
        ref = rng.normal(size=dim)
        f = grav.mass * grav.acceleration
        arm = grav.center_of_mass - ref
        want = (np.array([f[0], f[1], arm[0] * f[1] - arm[1] * f[0]]) if dim == 2
                else np.concatenate([f, np.cross(arm, f)])) + 0.0
        got = grav.wrench(ref)
        assert got.tobytes() == want.tobytes()


def test_integer_lists_convert_like_as_matrix():
    """Ints go through int64 in as_matrix: the fast path gives the same floats, and steps aside
    for ints beyond int64 (which as_matrix refuses, or takes through uint64)."""
    big = 2**53 + 1  # not a double: rounds
    g = Grasp.planar([[big, 3], [0, 1]], [[0, 1], [1, 0]], external_wrench=[0, 0, 0])
    assert g.points[0, 0] == float(big)
    for huge in (2**63 - 1, 2**63, 2**64):
        pts = [[huge, 3.5], [0.0, 1.0]]
        try:
            want = Grasp.planar(as_tuples(np.array(pts, dtype=object)), N2[:2], external_wrench=[0, 0, 0])
        except GraspInputError as exc:
            assert error_of(lambda: Grasp.planar(pts, N2[:2], external_wrench=[0, 0, 0])) == str(exc)  # noqa: B023
        else:
            assert_same_arrays(Grasp.planar(pts, N2[:2], external_wrench=[0, 0, 0]), want)
    # a flat list of ints beyond int64 is fine (a vector), a row of them is not (as before)
    assert Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[10**20, 0, 0]).external_wrench.tolist() == [1e20, 0, 0]
    assert error_of(lambda: Grasp.planar([[10**20, 0]], [[0, 1]], external_wrench=[0, 0, 0])).startswith(
        "contacts.point: expected a rectangular array")
