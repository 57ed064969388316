"""Grasp files (JSON, or YAML) and their dictionary form (the README's "Grasp files").

Contact form::

    {"dimension": 2,
     "contacts": [{"point": [x, y], "normal": [nx, ny], "hand_velocity": [vx, vy]}, ...],
     "external_wrench": [fx, fy, mz]        # or "gravity": {"mass", "center_of_mass",
                                            #   "acceleration", "inertia" (optional)}
     "reference_point": [x, y]}             # optional, default the origin

Hand form: instead of ``hand_velocity`` every contact may carry its hand point
Jacobian ``"jacobian"`` (d x n_theta, the velocity of the hand's material point at the
contact per unit joint velocity), with a top-level ``"joint_velocity"`` (n_theta): then
row i of J_n is ``n_i^T J_i`` and ``J_n theta_dot`` is the right-hand side of (3).

Matrix form (the paper's examples)::

    {"wrench_matrix": [[...], ...], "external_wrench": [...], "hand_normal_velocity": [...]}

Optional everywhere: ``"name"`` and ``"description"`` (strings, ignored by the analyses).
Contact form: ``"object"``, the object's shape - its fingertip contacts, surface checks and mass
properties are :mod:`.object_section`'s.
Any number may be written as a decimal string, ``"0.1"`` or ``"1/3"``: exact mode takes it
literally (1/10, 1/3), the floating-point analyses as the nearest float.

Friction (contact form only): a contact may carry ``"mu"``, its Coulomb friction coefficient
(a number >= 0), and a top-level ``"mu"`` sets every contact that carries none; without any, the
grasp is frictionless (the paper's model). Only :mod:`quasigrasp.friction` reads it.

>>> d = {"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}],
...      "external_wrench": [0, -1, 0]}
>>> grasp_from_dict(d).n_c
1
>>> grasp_from_dict({"dimension": 2, "contacts": []})
Traceback (most recent call last):
...
quasigrasp.validation.GraspInputError: contacts: at least one contact is required
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import write_atomic
from ..exact.data import NumberStringError, attach_exact_input, split_decimal_strings
from ..grasp import Grasp, Gravity, clean_roundoff, register_dict_form
from ..validation import GraspInputError, as_matrix, as_number, as_vector, check_keys, clip
from .json_input import parse_json, read_text

__all__ = ["grasp_from_dict", "grasp_to_dict", "load_grasp", "read_grasp_data", "save_grasp"]

_CONTACT_FORM = {"dimension", "contacts", "external_wrench", "gravity", "reference_point",
                 "joint_velocity", "hand", "name", "description", "mu", "object"}
_MATRIX_FORM = {"wrench_matrix", "external_wrench", "hand_normal_velocity", "name", "description"}
_CONTACT_KEYS = {"point", "normal", "hand_velocity", "jacobian", "finger", "link", "mu"}
_GRAVITY_KEYS = {"mass", "center_of_mass", "acceleration", "inertia"}


def _gravity_from_dict(data: Any, dim: int) -> Gravity:
    check_keys(data, "gravity", _GRAVITY_KEYS, {"mass", "center_of_mass", "acceleration"})
    com = as_vector(data["center_of_mass"], "gravity.center_of_mass", length=dim)
    acc = as_vector(data["acceleration"], "gravity.acceleration", length=dim)
    return Gravity(data["mass"], com, acc, data.get("inertia"))


def _check_text(data: Mapping[str, Any], key: str) -> None:
    if key in data and not isinstance(data[key], str):
        raise GraspInputError(key, "expected a string")


def grasp_from_dict(data: Any) -> Grasp:
    """A :class:`~quasigrasp.grasp.Grasp` from the file's dictionary; bad input raises
    :class:`~quasigrasp.validation.GraspInputError` naming the field.

    Numbers may also be decimal strings ("0.1", "1/3", "2.5e-3"): converted to the nearest float
    here, and kept exact for exact mode (:func:`quasigrasp.exact.data.split_decimal_strings`; a
    file without them is read as before, at no cost)."""
    try:
        return _grasp_from_dict(data)
    except GraspInputError:
        try:
            split = split_decimal_strings(data)
        except NumberStringError as exc:
            raise GraspInputError(exc.field, exc.problem) from None
        if split is None:
            raise
    return attach_exact_input(_grasp_from_dict(split[0]), split[1])


def _grasp_from_dict(data: Any) -> Grasp:
    if not isinstance(data, Mapping):
        raise GraspInputError("grasp", f"expected a JSON object, got {type(data).__name__}")
    for key in ("name", "description"):
        _check_text(data, key)
    if "wrench_matrix" in data:
        if "mu" in data:
            raise GraspInputError("mu", "friction needs the contact form (points and normals), not wrench_matrix")
        check_keys(data, "", _MATRIX_FORM, {"wrench_matrix", "external_wrench"})
        w = as_matrix(data["wrench_matrix"], "wrench_matrix")
        if w.shape[0] not in (3, 6):
            raise GraspInputError("wrench_matrix", f"expected 3 (planar) or 6 (spatial) rows, got {w.shape[0]}")
        if w.shape[1] == 0:
            raise GraspInputError("wrench_matrix", "has no columns (no contacts)")
        g = as_vector(data["external_wrench"], "external_wrench", length=w.shape[0])
        b = data.get("hand_normal_velocity")
        b = None if b is None else as_vector(b, "hand_normal_velocity", length=w.shape[1])
        return Grasp.from_matrices(w, g, b)

    check_keys(data, "", _CONTACT_FORM, {"dimension", "contacts"})
    dim = data["dimension"]
    if type(dim) is not int or dim not in (2, 3):
        raise GraspInputError("dimension", f"expected 2 (planar) or 3 (spatial), got {clip(repr(dim))}")
    shape = None
    if "object" in data:  # the object's shape: fingertips become contacts, its mass gravity's (.object_section)
        from .object_section import apply_object_section

        data, shape = apply_object_section(data, dim)
    contacts = data["contacts"]
    if not isinstance(contacts, list):
        raise GraspInputError("contacts", "expected a list of contacts")
    if not contacts:
        raise GraspInputError("contacts", "at least one contact is required")
    points, normals, hand_v, jacobians = [], [], [], []
    default_mu = _friction_coefficient(data["mu"], "mu") if "mu" in data else None
    mus: list[float | None] = []
    for i, c in enumerate(contacts):
        check_keys(c, f"contacts[{i}]", _CONTACT_KEYS, {"point", "normal"})
        mus.append(_friction_coefficient(c["mu"], f"contacts[{i}].mu") if "mu" in c else default_mu)
        points.append(as_vector(c["point"], f"contacts[{i}].point", length=dim))
        n = as_vector(c["normal"], f"contacts[{i}].normal", length=dim)
        if not np.any(n):
            raise GraspInputError(f"contacts[{i}].normal", "is zero")
        normals.append(n)
        if "hand_velocity" in c and "jacobian" in c:
            raise GraspInputError(f"contacts[{i}]", "give hand_velocity or jacobian, not both")
        hv = c.get("hand_velocity")
        hand_v.append(np.zeros(dim) if hv is None else as_vector(hv, f"contacts[{i}].hand_velocity", dim))
        jacobians.append(c.get("jacobian"))
    has_jac = [j is not None for j in jacobians]
    if any(has_jac) and not all(has_jac):
        i = has_jac.index(False)
        raise GraspInputError(f"contacts[{i}].jacobian", "is missing (all contacts or none carry one)")
    if "external_wrench" in data and "gravity" in data:
        raise GraspInputError("external_wrench", "give external_wrench or gravity, not both")
    if "external_wrench" not in data and "gravity" not in data:
        raise GraspInputError("external_wrench", "give external_wrench or gravity")
    kwargs: dict[str, Any] = {}
    if "gravity" in data:
        kwargs["gravity"] = _gravity_from_dict(data["gravity"], dim)
    else:
        kwargs["external_wrench"] = data["external_wrench"]
    if "reference_point" in data:
        kwargs["reference_point"] = as_vector(data["reference_point"], "reference_point", dim)
    pts, nrm = np.array(points), np.array(normals)
    if "hand" in data:
        if dim != 2:
            raise GraspInputError("hand", "the hand model is planar (dimension 2)")
        if any(has_jac) or "joint_velocity" in data or any(np.any(h) for h in hand_v):
            raise GraspInputError("hand", "give a hand, or per-contact jacobians/hand velocities, not both")
        from .hand_section import hand_from_dict  # the hand model is loaded only for a file that has one

        hand = hand_from_dict(data["hand"], contacts)
        unit = nrm / np.linalg.norm(nrm, axis=1)[:, None]
        kwargs["normal_jacobian"] = hand.normal_jacobian(pts, unit)
        kwargs["joint_velocity"] = hand.joint_velocities
        jn = kwargs["normal_jacobian"]
        palm_speed = 0.0 if hand.model.palm is None else float(np.abs(hand.model.palm.twist).sum())
        scale = np.abs(jn) @ np.abs(hand.joint_velocities) + palm_speed * (1.0 + np.abs(pts).sum(axis=1))
        kwargs["hand_normal_velocity"] = clean_roundoff(hand.hand_normal_velocity(pts, unit), scale)
        kwargs["hand"] = hand
    elif any("finger" in c or "link" in c for c in contacts):
        i = next(i for i, c in enumerate(contacts) if "finger" in c or "link" in c)
        raise GraspInputError(f"contacts[{i}].finger", "needs a top-level hand section")
    elif all(has_jac):
        if "joint_velocity" not in data:
            raise GraspInputError("joint_velocity", "is required when contacts carry a jacobian")
        theta_dot = as_vector(data["joint_velocity"], "joint_velocity")
        rows = []
        for i, j in enumerate(jacobians):
            jac = as_matrix(j, f"contacts[{i}].jacobian", rows=dim, cols=theta_dot.shape[0])
            rows.append((nrm[i] / np.linalg.norm(nrm[i])) @ jac)
        jn = np.array(rows)
        kwargs["hand_normal_velocity"] = clean_roundoff(jn @ theta_dot, np.abs(jn) @ np.abs(theta_dot))
        kwargs["normal_jacobian"] = jn
        kwargs["joint_velocity"] = theta_dot
    else:
        if "joint_velocity" in data:
            raise GraspInputError("joint_velocity", "needs a jacobian on every contact")
        if any(hv is not None and np.any(hv) for hv in hand_v):
            kwargs["hand_velocity"] = np.array(hand_v)
    if any(m is not None for m in mus):
        kwargs["mu"] = np.array([0.0 if m is None else m for m in mus])
    if shape is not None:
        kwargs["object"] = shape
    factory = Grasp.planar if dim == 2 else Grasp.spatial
    return factory(pts, nrm, **kwargs)


def _friction_coefficient(value: Any, field: str) -> float:
    x = as_number(value, field)
    if x < 0:
        raise GraspInputError(field, f"must be >= 0, got {x:g}")
    return x


def grasp_to_dict(grasp: Grasp) -> dict[str, Any]:
    """The file form of ``grasp`` (contact form when it has points, else matrix form)."""
    if grasp.points is None or grasp.normals is None:
        return {
            "wrench_matrix": grasp.wrench_matrix.tolist(),
            "external_wrench": grasp.external_wrench.tolist(),
            "hand_normal_velocity": grasp.hand_normal_velocity.tolist(),
        }
    out: dict[str, Any] = {"dimension": grasp.dimension, "contacts": []}
    for i in range(grasp.n_c):
        c: dict[str, Any] = {"point": grasp.points[i].tolist(), "normal": grasp.normals[i].tolist()}
        if grasp.hand_velocity is not None:
            c["hand_velocity"] = grasp.hand_velocity[i].tolist()
        out["contacts"].append(c)
    hand = grasp.hand
    if hand is not None and hasattr(hand, "contact_links") and len(hand.contact_links) == grasp.n_c:
        for c, (finger, link) in zip(out["contacts"], hand.contact_links, strict=True):
            c["finger"] = "palm" if finger is None else finger
            if link is not None:
                c["link"] = link
        out["hand"] = hand.source
    elif grasp.normal_jacobian is not None and grasp.joint_velocity is not None:
        # the per-contact Jacobians are not kept: J_i = n_i J_n[i] gives n_i^T J_i = J_n[i]
        for i, c in enumerate(out["contacts"]):
            c["jacobian"] = np.outer(grasp.normals[i], grasp.normal_jacobian[i]).tolist()
        out["joint_velocity"] = grasp.joint_velocity.tolist()
    elif grasp.hand_velocity is None and np.any(grasp.hand_normal_velocity):
        for i, c in enumerate(out["contacts"]):
            c["hand_velocity"] = (grasp.normals[i] * grasp.hand_normal_velocity[i]).tolist()
    if grasp.gravity is not None:
        gv = grasp.gravity
        gd: dict[str, Any] = {"mass": gv.mass, "center_of_mass": gv.center_of_mass.tolist(),
                              "acceleration": gv.acceleration.tolist()}
        if gv.inertia is not None:
            gd["inertia"] = np.asarray(gv.inertia).tolist()
        out["gravity"] = gd
    else:
        out["external_wrench"] = grasp.external_wrench.tolist()
    if grasp.reference_point is not None and np.any(grasp.reference_point):
        out["reference_point"] = grasp.reference_point.tolist()
    if grasp.mu is not None and np.any(grasp.mu):
        if np.all(grasp.mu == grasp.mu[0]):
            out["mu"] = float(grasp.mu[0])
        else:
            for c, m in zip(out["contacts"], grasp.mu.tolist(), strict=True):
                c["mu"] = m
    if grasp.object is not None:
        from .object_section import object_to_dict

        out["object"] = object_to_dict(grasp.object)
    return out


def read_grasp_data(path: str | Path) -> Any:
    """The parsed content of a grasp file (JSON, or YAML for .yaml/.yml); an unreadable file
    or malformed content raises GraspInputError("file") (:mod:`.json_input`)."""
    p = Path(path)
    text = read_text(p)
    if p.suffix.lower() in (".yaml", ".yml"):
        import yaml

        try:
            return yaml.load(text, Loader=_strict_yaml_loader())  # a SafeLoader
        except _YamlRefused as exc:
            raise GraspInputError("file", f"{p}: {exc}") from None
        except yaml.YAMLError as exc:
            line = getattr(getattr(exc, "problem_mark", None), "line", None)
            where = f" at line {line + 1}" if line is not None else ""
            raise GraspInputError("file", f"{p}: malformed YAML{where}") from None
        except RecursionError:
            raise GraspInputError("file", f"{p}: nested too deeply") from None
    return parse_json(text, "file", str(p))


def load_grasp(path: str | Path) -> Grasp:
    """Read a grasp file (the format of the README's "Grasp files").

    >>> import tempfile, os
    >>> f = os.path.join(tempfile.mkdtemp(), "g.json")
    >>> g = Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[0, -1, 0])
    >>> save_grasp(g, f); load_grasp(f).wrench_matrix.shape
    (3, 1)
    """
    from .examples import resolve_input
    from .object_section import relative_to

    with relative_to(resolve_input(path).parent):  # an object's mesh file is named relative to the grasp file
        return grasp_from_dict(read_grasp_data(path))


def save_grasp(grasp: Grasp, path: str | Path, force: bool = False) -> None:
    """Write ``grasp`` as JSON (or YAML for .yaml/.yml), in one piece
    (:func:`quasigrasp.atomic.write_atomic`: an existing file is replaced only with ``force``)."""
    p = Path(path)
    data = grasp_to_dict(grasp)
    if p.suffix.lower() in (".yaml", ".yml"):
        import yaml

        write_atomic(p, yaml.safe_dump(data, sort_keys=False), force)
    else:
        write_atomic(p, json.dumps(data, indent=2) + "\n", force)


class _YamlRefused(Exception):
    """A YAML grasp file whose aliases expand too far, or with a duplicate key."""


#: the most nodes the aliases of a YAML file may add when expanded (a "billion laughs" file
#: of a few hundred bytes expands to billions); anchors and aliases within this are fine
MAX_YAML_ALIAS_EXPANSION = 100_000


def _yaml_expanded_size(root: Any) -> tuple[int, int]:
    """(distinct nodes, nodes once every alias is expanded) of a composed YAML graph, without
    recursion; a node met again on its own path (a self-reference) counts once."""
    import yaml

    size: dict[int, int] = {}
    stack: list[tuple[Any, bool]] = [(root, False)]
    on_path: set[int] = set()
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            on_path.discard(key)
            children: list[Any] = []
            if isinstance(node, yaml.SequenceNode):
                children = list(node.value)
            elif isinstance(node, yaml.MappingNode):
                children = [n for pair in node.value for n in pair]
            size[key] = 1 + sum(size.get(id(c), 1) for c in children)
            continue
        if key in size or key in on_path:
            continue
        on_path.add(key)
        stack.append((node, True))
        if isinstance(node, yaml.SequenceNode):
            stack.extend((c, False) for c in node.value)
        elif isinstance(node, yaml.MappingNode):
            stack.extend((c, False) for pair in node.value for c in pair)
    return len(size), size.get(id(root), 0)


def _strict_yaml_loader() -> type:
    """A yaml.SafeLoader that refuses a document whose aliases expand to more than
    MAX_YAML_ALIAS_EXPANSION extra nodes (checked on the composed graph, before anything is
    built) and duplicate keys, each naming the problem."""
    import yaml

    class StrictLoader(yaml.SafeLoader):
        anchors_seen = False

        def compose_document(self) -> Any:
            node = super().compose_document()
            if self.anchors_seen:
                distinct, expanded = _yaml_expanded_size(node)
                if expanded - distinct > MAX_YAML_ALIAS_EXPANSION:
                    raise _YamlRefused(f"YAML aliases expand to more than {MAX_YAML_ALIAS_EXPANSION} extra nodes "
                                       f"({expanded} in all, {distinct} written)")
            return node

        def compose_node(self, parent: Any, index: Any) -> Any:
            if self.check_event(yaml.AliasEvent):
                self.anchors_seen = True
            return super().compose_node(parent, index)

        def construct_mapping(self, node: Any, deep: bool = False) -> Any:
            seen: set[Any] = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=True)
                try:
                    duplicate = key in seen
                    seen.add(key)
                except TypeError:  # an unhashable key: the constructor says so
                    break
                if duplicate:
                    raise _YamlRefused(f"duplicate key {clip(repr(key))} (line {key_node.start_mark.line + 1})")
            return super().construct_mapping(node, deep=deep)

    return StrictLoader


register_dict_form(grasp_from_dict, grasp_to_dict)  # behind Grasp.from_dict and Grasp.to_dict
