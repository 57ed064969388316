"""The ``object`` section of grasp files: the grasped object's shape, and what follows from it.

Contact-form grasp files may describe the object, in the grasp's frame::

    "object": {"polygon": [[x, y], ...]}              # dimension 2: a convex polygon
            | {"polyhedron": [[x, y, z], ...]}        # dimension 3: the convex hull of the points
            | {"mesh": "part.stl"}                    # dimension 3: a triangle mesh (STL, OBJ, PLY, ...
                                                      #   read by trimesh), relative to the grasp file
    optional in each: "density": 2.7,                 # uniform density: the mass properties
                      "tolerance": 1e-6               # contact tolerance (a length)

With an object:

* a contact may be a **fingertip** instead of a point and normal: ``{"fingertip": [x, y],
  "radius": 0.05}`` (radius default 0, a sharp fingertip). Its contact point and inward normal
  are those of :meth:`~quasigrasp.geometry.shape.GraspObject.fingertip_contact` (the package's
  geometry functions); it must touch the object within the tolerance. A sharp fingertip on a
  vertex (or, in space, an edge) has no unique normal: give ``"normal"`` (one of the admissible
  ones) or a radius. The other keys of a contact (``hand_velocity``, ``finger``, ``mu``, ...)
  stay as they are. With a hand section, a contact that names only its ``finger`` is that
  finger's fingertip (its position at the section's joint angles, its ``fingertip_radius``).
* a contact given by ``point`` must lie on the surface (within the tolerance), and its
  ``normal``, when given, must be the inward normal there (or one of the admissible ones at a
  vertex or edge); without ``normal`` it is the surface's.
* ``gravity`` may leave out ``mass``, ``center_of_mass`` and ``inertia``: they are taken from
  the object at uniform density (``mass`` needs ``density``; a given centre of mass moves the
  inertia there by the parallel-axis theorem). Values the file gives win. A centre of mass
  outside the object is an error.

The tolerance defaults to :meth:`~quasigrasp.geometry.shape.GraspObject.default_tolerance`:
:attr:`quasigrasp.tolerances.GeometryTolerances.contact` times the object's size (at least 1),
and for a single-precision mesh (STL) at least the resolution of its coordinates.

Errors name the field: ``object.polygon[3]``, ``contacts[2].point: 0.013 from the object's
surface (tolerance 1e-09)``. :func:`object_to_dict` writes the section back (a mesh by its
resolved, absolute path).

>>> g = {"dimension": 2, "object": {"polygon": [[0, 0], [1, 0], [1, 1], [0, 1]], "density": 2.0},
...      "contacts": [{"fingertip": [0.5, -0.1], "radius": 0.1}, {"point": [0.0, 0.5]}],
...      "gravity": {"acceleration": [0, -9.81]}}
>>> data, obj = apply_object_section(g, 2)
>>> data["contacts"], data["gravity"]["mass"], data["gravity"]["inertia"]
([{'point': [0.5, 0.0], 'normal': [0.0, 1.0]}, {'point': [0.0, 0.5], 'normal': [1.0, 0.0]}], 2.0, 0.333...)
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ..geometry.contact import Contact
from ..geometry.polygon import ConvexPolygon
from ..geometry.polyhedron import ConvexPolyhedron
from ..geometry.shape import GraspObject
from ..validation import GraspInputError, as_number, as_positive_number, as_vector, check_keys

__all__ = ["OBJECT_KEYS", "apply_object_section", "object_from_dict", "object_to_dict", "relative_to"]

#: the keys of the section
OBJECT_KEYS = frozenset({"polygon", "polyhedron", "mesh", "density", "tolerance"})
_SHAPES = ("polygon", "polyhedron", "mesh")
#: the keys of a fingertip contact
FINGERTIP_KEYS = frozenset({"fingertip", "radius", "normal", "hand_velocity", "jacobian", "finger", "link", "mu"})


def _vertex_rows(value: Any, field: str, dim: int) -> np.ndarray:
    if not isinstance(value, list | tuple):
        raise GraspInputError(field, f"expected a list of vertices [{', '.join('xyz'[:dim])}]")
    return np.array([as_vector(v, f"{field}[{i}]", length=dim) for i, v in enumerate(value)]).reshape(-1, dim)


def _polygon(value: Any) -> ConvexPolygon:
    v = _vertex_rows(value, "object.polygon", 2)
    n = v.shape[0]
    clockwise = n >= 3 and float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - v[:, 1] * np.roll(v[:, 0], -1))) < 0.0
    try:
        return ConvexPolygon(v)
    except GraspInputError as exc:
        problem = exc.problem
        m = re.search(r"at vertex (\d+)", problem)
        if m:  # the index in the checked (counter-clockwise) outline, back to the file's order
            i = int(m.group(1))
            i = (n - i) % n if clockwise else i
            raise GraspInputError(f"object.polygon[{i}]", problem.replace(m.group(0), "at this vertex")) from None
        m = re.match(r"vertices (\d+) and (\d+) coincide", problem)
        if m:
            raise GraspInputError(f"object.polygon[{m.group(2)}]", f"coincides with object.polygon[{m.group(1)}]") \
                from None
        raise GraspInputError("object.polygon", problem) from None


def _polyhedron(value: Any) -> ConvexPolyhedron:
    v = _vertex_rows(value, "object.polyhedron", 3)
    try:
        return ConvexPolyhedron(v)
    except GraspInputError as exc:
        raise GraspInputError("object.polyhedron", exc.problem) from None


def _mesh(value: Any, base: Path | None) -> tuple[Any, str, Path]:
    if not isinstance(value, str) or not value:
        raise GraspInputError("object.mesh", "expected the name of a mesh file (STL, OBJ, PLY, ...)")
    path = Path(value).expanduser()
    if not path.is_absolute() and base is not None:
        path = Path(base) / path
    path = path.resolve()
    try:
        from ..geometry.mesh import load_mesh

        mesh = load_mesh(path)
    except ImportError as exc:
        raise GraspInputError("object.mesh", str(exc)) from None
    except GraspInputError as exc:
        raise GraspInputError("object.mesh", exc.problem) from None
    return mesh, value, path


def object_from_dict(data: Any, dim: int, base: str | Path | None = None) -> GraspObject:
    """The :class:`~quasigrasp.geometry.shape.GraspObject` of an ``object`` section of a grasp
    of ``dim`` dimensions; ``base``: the directory a relative mesh path starts from (default
    the working directory)."""
    d = check_keys(data, "object", set(OBJECT_KEYS))
    given = [k for k in _SHAPES if k in d]
    if len(given) != 1:
        raise GraspInputError("object", "give exactly one of polygon, polyhedron and mesh")
    kind = given[0]
    if (kind == "polygon") != (dim == 2):
        need = "dimension 2" if kind == "polygon" else "dimension 3"
        raise GraspInputError(f"object.{kind}", f"a {kind} needs {need} (the grasp has dimension {dim})")
    density = None if d.get("density") is None else as_positive_number(d["density"], "object.density")
    tolerance = None if d.get("tolerance") is None else as_positive_number(d["tolerance"], "object.tolerance")
    if kind == "polygon":
        return GraspObject(_polygon(d["polygon"]), density, tolerance)
    if kind == "polyhedron":
        return GraspObject(_polyhedron(d["polyhedron"]), density, tolerance)
    mesh, source, path = _mesh(d["mesh"], None if base is None else Path(base))
    return GraspObject(mesh, density, tolerance, source=source, path=path)


def object_to_dict(obj: GraspObject) -> dict[str, Any]:
    """The ``object`` section of ``obj`` (a mesh by its absolute path)."""
    if not isinstance(obj, GraspObject):
        raise GraspInputError("object", f"expected a quasigrasp.geometry.shape.GraspObject, got {type(obj).__name__}")
    out: dict[str, Any]
    if obj.kind == "mesh":
        out = {"mesh": str(obj.path if obj.path is not None else obj.source)}
    else:
        out = {obj.kind: obj.vertices.tolist()}
    if obj.density is not None:
        out["density"] = obj.density
    if obj.tolerance is not None:
        out["tolerance"] = obj.tolerance
    return out


# ------------------------------------------------------------------------------ contacts
def _fmt(v: Any) -> str:
    return "(" + ", ".join(f"{float(x):.4g}" for x in np.asarray(v).ravel()) + ")"


def _normal_fits(contact: Contact, normal: np.ndarray, tol: float, size: float) -> bool:
    """Whether ``normal`` is the contact's inward normal (one of its cone at a vertex or edge);
    a unique normal may be off by the angle ``tol / size`` (the tolerance over the object)."""
    if contact.admits(normal):
        return True
    if contact.normal is None:
        return False
    cos = float(np.dot(normal, contact.normal)) / float(np.linalg.norm(normal))
    return bool(cos > 0.0 and np.arccos(min(1.0, cos)) <= tol / max(size, 1.0))


def _feature(contact: Contact) -> str:
    return {"vertex": "a vertex", "edge": "an edge", "face": "a face"}.get(contact.kind, contact.kind)


def _fingertip_contact(c: Mapping[str, Any], i: int, obj: GraspObject, dim: int) -> dict[str, Any]:
    field = f"contacts[{i}]"
    if "point" in c:
        raise GraspInputError(f"{field}.point", "give point (and normal) or fingertip, not both")
    check_keys(c, field, set(FINGERTIP_KEYS), {"fingertip"})
    center = as_vector(c["fingertip"], f"{field}.fingertip", length=dim)
    radius = as_number(c.get("radius", 0.0), f"{field}.radius")
    if radius < 0.0:
        raise GraspInputError(f"{field}.radius", f"must be >= 0, got {radius:g}")
    tol = obj.contact_tolerance
    contact = obj.fingertip_contact(center, radius, tol)
    if contact is None:
        gap = obj.signed_distance(center) - radius
        raise GraspInputError(f"{field}.fingertip", f"{gap:.3g} from the object's surface (tolerance {tol:.3g}): "
                              "it does not touch the object")
    if contact.penetrating:
        raise GraspInputError(f"{field}.fingertip", f"overlaps the object by {-contact.gap:.3g} "
                              f"(tolerance {tol:.3g})")
    if "normal" in c:
        n = as_vector(c["normal"], f"{field}.normal", length=dim)
        if not np.any(n):
            raise GraspInputError(f"{field}.normal", "is zero")
        if not _normal_fits(contact, n, tol, obj.size):
            raise GraspInputError(f"{field}.normal", f"{_fmt(n)} is not an inward normal of the object where the "
                                  f"fingertip touches it ({_fmt(contact.point)}, on {_feature(contact)})")
        normal = n / np.linalg.norm(n)
    elif contact.normal is None:
        raise GraspInputError(f"{field}.fingertip", f"touches {_feature(contact)} of the object at "
                              f"{_fmt(contact.point)}, where the normal is not unique: give a radius or a normal")
    else:
        normal = np.asarray(contact.normal, float)
    out = {k: v for k, v in c.items() if k not in ("fingertip", "radius")}
    return {"point": (np.asarray(contact.point, float) + 0.0).tolist(), "normal": (normal + 0.0).tolist(), **out}


def _point_contact(c: Mapping[str, Any], i: int, obj: GraspObject, dim: int) -> dict[str, Any]:
    field = f"contacts[{i}]"
    point = as_vector(c["point"], f"{field}.point", length=dim)
    tol = obj.contact_tolerance
    distance, contact = obj.surface_contact(point, tol)
    if contact is None:
        where = "from" if distance > 0.0 else "inside"
        raise GraspInputError(f"{field}.point", f"{abs(distance):.3g} {where} the object's surface "
                              f"(tolerance {tol:.3g})")
    out = dict(c)
    if "normal" in c:
        n = as_vector(c["normal"], f"{field}.normal", length=dim)
        if np.any(n) and not _normal_fits(contact, n, tol, obj.size):  # (a zero normal: the parser says so)
            expected = (f"the inward normal there is {_fmt(contact.normal)}" if contact.normal is not None
                        else f"the point is on {_feature(contact)}, whose admissible normals do not include it")
            raise GraspInputError(f"{field}.normal", f"{_fmt(n)} is not the object's inward normal at the contact "
                                  f"({expected})")
    elif contact.normal is None:
        raise GraspInputError(f"{field}.normal", f"is required: the point is on {_feature(contact)} of the object, "
                              "where the normal is not unique")
    else:
        out = {"point": c["point"], "normal": (np.asarray(contact.normal, float) + 0.0).tolist(),
               **{k: v for k, v in c.items() if k != "point"}}
    return out


def _hand_fingertip(c: Mapping[str, Any], i: int, hand: Any) -> Mapping[str, Any]:
    """A contact ``{"finger": k}`` (no point) of a grasp with a hand section: the fingertip of finger k
    at the section's joint angles, with its radius (the contact on its last link)."""
    finger = c["finger"]
    if hand is None or finger == "palm" or isinstance(finger, bool) or not isinstance(finger, int):
        return c  # the grasp-file parser names what is missing
    from .hand_section import GRASP_HAND_KEYS, hand_model_from_dict

    model, _, d = hand_model_from_dict(hand, "hand", GRASP_HAND_KEYS, GRASP_HAND_KEYS)
    if not 0 <= finger < len(model.fingers):
        return c
    if "link" in c and c["link"] != model.fingers[finger].n_joints - 1:
        raise GraspInputError(f"contacts[{i}].point", "is required for a contact on a link other than the last")
    theta = as_vector(d["joint_angles"], "hand.joint_angles", length=model.n_theta)
    tip = model.fingers[finger].fingertip(model.finger_theta(theta, finger))
    return {**c, "fingertip": (np.asarray(tip, float) + 0.0).tolist(), "radius": model.fingers[finger].fingertip_radius}


# ------------------------------------------------------------------------------ gravity
def _gravity(g: Mapping[str, Any], obj: GraspObject, dim: int) -> dict[str, Any]:
    out = dict(g)
    com = None
    if "center_of_mass" in g:
        com = as_vector(g["center_of_mass"], "gravity.center_of_mass", length=dim)
        if not obj.contains(com):
            raise GraspInputError("gravity.center_of_mass", f"{_fmt(com)} lies outside the object")
    if {"mass", "center_of_mass", "inertia"} <= g.keys():
        return out
    mass = None if "mass" not in g else as_positive_number(g["mass"], "gravity.mass")
    if mass is None and obj.density is None:
        raise GraspInputError("gravity.mass", "is required (or give the object a density: object.density)")
    m, c, inertia = obj.mass_properties(mass, com)
    out.setdefault("mass", m)
    out.setdefault("center_of_mass", (c + 0.0).tolist())
    out.setdefault("inertia", float(inertia) if dim == 2 else (np.asarray(inertia) + 0.0).tolist())
    return out


# ------------------------------------------------------------------------------ the hook
_BASE: ContextVar[Path | None] = ContextVar("quasigrasp_grasp_file_directory", default=None)


@contextmanager
def relative_to(directory: str | Path) -> Iterator[None]:
    """Within the block, a relative mesh path of an ``object`` section starts from ``directory``
    (:func:`quasigrasp.files.grasp_file.load_grasp` reads a file within one for its directory)."""
    token = _BASE.set(Path(directory))
    try:
        yield
    finally:
        _BASE.reset(token)


def apply_object_section(data: Mapping[str, Any], dim: int, base: str | Path | None = None
                         ) -> tuple[dict[str, Any], GraspObject]:
    """``(data', object)``: the grasp file's dictionary with its fingertip contacts turned into
    points and normals, its point contacts checked against the object (and given the surface's
    normal where they have none), and its gravity completed from the object; and the object.

    ``dim`` is the grasp's (validated) dimension; ``base`` the directory a relative mesh path
    starts from (default: that of :func:`relative_to`, else the working directory).
    """
    obj = object_from_dict(data["object"], dim, _BASE.get() if base is None else base)
    out = dict(data)
    contacts = data.get("contacts")
    if isinstance(contacts, list):
        resolved, tips = [], []
        for i, c in enumerate(contacts):
            if isinstance(c, Mapping) and "point" not in c and "fingertip" not in c and "finger" in c:
                c = _hand_fingertip(c, i, data.get("hand"))  # the fingertip of a finger of the hand section
            if isinstance(c, Mapping) and "fingertip" in c:
                given = c
                c = _fingertip_contact(c, i, obj, dim)  # (validates the fingertip and its radius)
                tips.append((i, np.asarray(given["fingertip"], float), float(given.get("radius", 0.0))))
            elif isinstance(c, Mapping) and "point" in c:
                c = _point_contact(c, i, obj, dim)
            resolved.append(c)
        out["contacts"] = resolved
        obj = replace(obj, fingertips=tuple(tips))
    if isinstance(data.get("gravity"), Mapping):
        out["gravity"] = _gravity(data["gravity"], obj, dim)
    return out, obj
