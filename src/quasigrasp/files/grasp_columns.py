"""Grasp records as columns: many contact-form grasps of one shape as stacked arrays, checked at once.

The batch analysis (:mod:`quasigrasp.batch`) reads thousands of records a second; building a
:class:`~quasigrasp.grasp.Grasp` for each (:func:`~quasigrasp.files.grasp_file.grasp_from_dict`) costs
more than analysing it with the compiled kernels. Here the records of the *plain* contact form::

    {"dimension": 2 or 3, "contacts": [{"point": [...], "normal": [...], "hand_velocity": [...]}, ...],
     "external_wrench": [...]  or  "gravity": {"mass", "center_of_mass", "acceleration", "inertia"},
     "name": "...", "description": "..."}

(every contact with ``hand_velocity`` or none) are gathered per shape (dimension, number of
contacts) into :class:`ContactColumns`: one ``(B, n_c, dim)`` array of points, one of normals...,
checked with one vectorised test per shape group. A record is *fast* when it is certainly valid:
every number a plain finite float or int of magnitude at most :data:`FAST_BOUND`, no zero (or
vanishing) normal, a positive mass, a symmetric positive definite inertia. Anything else - a bad
record, the matrix or hand form, a reference point, a value near a limit - is *slow*: the caller
gives it to ``grasp_from_dict``, which decides and names the problem exactly as for a grasp file.
So the same bad record gets the same error whichever path it takes, and a fast record is the
grasp ``grasp_from_dict`` would build.

Records parsed by orjson (:func:`columns_from_records` with ``raws``) also carry the number of
``:`` in their text: a fast record must have exactly as many keys, else it may hide a duplicate
key (orjson keeps the last) and is slow (the standard parser then names the duplicate).

Parquet batches (:mod:`.parquet`) are checked the same way by :func:`~.parquet.ragged_from_arrow`,
a whole batch at once, into :class:`RaggedColumns` (one per dimension, any numbers of contacts),
without a Python object per number; :meth:`ContactColumns.ragged` gives a group the same form, from
which the batch makes the kernels' inputs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from itertools import chain
from operator import itemgetter
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..validation import largest_magnitude

__all__ = ["FAST_BOUND", "ContactColumns", "RaggedColumns", "columns_from_records", "finish_groups"]

FloatArray = NDArray[np.float64]

#: the largest magnitude of a number on the fast path: below 2**63, where a float read by orjson
#: and an integer read by the standard parser give the same grasp (larger integers are checked
#: by the slow path), and far below the 1e149 that keeps every product finite
FAST_BOUND = 9223372036854774784.0
#: squared normal lengths below this are slow (they underflow when normalised)
_TINY_NORMAL2 = 1e-280

_TOP_KEYS = frozenset(("dimension", "contacts", "external_wrench", "gravity", "name", "description"))
_GRAVITY2 = frozenset(("mass", "center_of_mass", "acceleration"))
_GRAVITY3 = frozenset(("mass", "center_of_mass", "acceleration", "inertia"))
_PLAIN = frozenset((float, int))
_LIST = {list}
_DICT = {dict}
_STR = str
_P_N = itemgetter("point", "normal")
_P_N_H = itemgetter("point", "normal", "hand_velocity")


@dataclass
class ContactColumns:
    """B checked contact-form grasps of one shape (``dim``, ``n_c``), as stacked arrays.

    ``index`` the records' indices; ``points`` and ``normals`` (B, n_c, dim) as written (normals not
    unit); ``hand_velocity`` (B, n_c, dim) or None (all zero); either ``external_wrench`` (B, n_q)
    or gravity: ``mass`` (B,), ``center_of_mass`` and ``acceleration`` (B, dim), and ``inertia``
    (B,) planar or (B, 3, 3) spatial, or None. Every array is float64 and C-ordered.
    """

    dim: int
    n_c: int
    index: NDArray[np.int64]
    points: FloatArray
    normals: FloatArray
    hand_velocity: FloatArray | None = None
    external_wrench: FloatArray | None = None
    mass: FloatArray | None = None
    center_of_mass: FloatArray | None = None
    acceleration: FloatArray | None = None
    inertia: FloatArray | None = None
    names: list[str | None] | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return int(self.index.shape[0])

    @property
    def n_q(self) -> int:
        return 3 if self.dim == 2 else 6

    def take(self, rows: NDArray[np.int64] | NDArray[np.bool_]) -> ContactColumns:
        """The grasps at ``rows`` (positions or a mask), as new columns."""
        def pick(a: Any) -> Any:
            return None if a is None else np.ascontiguousarray(a[rows])

        names = None
        if self.names is not None:
            pos = np.flatnonzero(rows) if np.asarray(rows).dtype == np.bool_ else np.asarray(rows)
            names = [self.names[int(i)] for i in pos]
        return ContactColumns(self.dim, self.n_c, self.index[rows], pick(self.points), pick(self.normals),
                              pick(self.hand_velocity), pick(self.external_wrench), pick(self.mass),
                              pick(self.center_of_mass), pick(self.acceleration), pick(self.inertia), names)

    def grasp_dict(self, k: int) -> dict[str, Any]:
        """Grasp ``k`` in the grasp-file form (what ``grasp_from_dict`` reads)."""
        contacts = []
        for i in range(self.n_c):
            c: dict[str, Any] = {"point": self.points[k, i].tolist(), "normal": self.normals[k, i].tolist()}
            if self.hand_velocity is not None:
                c["hand_velocity"] = self.hand_velocity[k, i].tolist()
            contacts.append(c)
        out: dict[str, Any] = {"dimension": self.dim, "contacts": contacts}
        if self.external_wrench is not None:
            out["external_wrench"] = self.external_wrench[k].tolist()
        else:
            assert self.mass is not None and self.center_of_mass is not None and self.acceleration is not None
            gravity: dict[str, Any] = {"mass": float(self.mass[k]), "center_of_mass": self.center_of_mass[k].tolist(),
                                       "acceleration": self.acceleration[k].tolist()}
            if self.inertia is not None:
                gravity["inertia"] = self.inertia[k].tolist()
            out["gravity"] = gravity
        return out

    def ragged(self) -> RaggedColumns:
        """The same grasps as :class:`RaggedColumns` (what the batch kernels' inputs are made from)."""
        nb, n_c = len(self), self.n_c
        gravity = self.external_wrench is None
        n_q = self.n_q
        zeros_r, zeros_rd = np.zeros(nb), np.zeros((nb, self.dim))
        return RaggedColumns(
            self.dim, self.index, np.full(nb, n_c, dtype=np.int64), np.arange(0, nb * n_c, n_c, dtype=np.int64),
            self.points.reshape(nb * n_c, self.dim), self.normals.reshape(nb * n_c, self.dim),
            None if self.hand_velocity is None else self.hand_velocity.reshape(nb * n_c, self.dim),
            np.full(nb, gravity), np.zeros((nb, n_q)) if gravity else self.external_wrench,
            zeros_r if self.mass is None else self.mass,
            zeros_rd if self.center_of_mass is None else self.center_of_mass,
            zeros_rd if self.acceleration is None else self.acceleration, self.grasp_dict)


@dataclass
class RaggedColumns:
    """R checked contact-form grasps of one dimension and any numbers of contacts, as ragged arrays.

    ``index`` (R,) the records' indices; grasp ``k`` has ``n_c[k]`` contacts, rows ``first[k]`` ..
    ``first[k] + n_c[k] - 1`` of ``points`` and ``normals`` (C, dim) (normals as written) and of
    ``hand_velocity`` (C, dim; zero where a grasp's hand is at rest; None: every hand at rest);
    ``gravity`` (R,) says which grasps give their weight (``mass`` (R,), ``center_of_mass`` and
    ``acceleration`` (R, dim)) and which an ``external_wrench`` (R, n_q) (the other form's entries
    are zero). ``grasp_dict(k)``: grasp ``k`` in the grasp-file form, for ``grasp_from_dict``.
    """

    dim: int
    index: NDArray[np.int64]
    n_c: NDArray[np.int64]
    first: NDArray[np.int64]
    points: FloatArray
    normals: FloatArray
    hand_velocity: FloatArray | None
    gravity: NDArray[np.bool_]
    external_wrench: FloatArray
    mass: FloatArray
    center_of_mass: FloatArray
    acceleration: FloatArray
    grasp_dict: Callable[[int], dict[str, Any]] = field(repr=False)

    def __len__(self) -> int:
        return int(self.index.shape[0])

    @property
    def n_q(self) -> int:
        return 3 if self.dim == 2 else 6

    def take(self, rows: NDArray[np.bool_]) -> RaggedColumns:
        """The grasps where ``rows`` (a mask) is True, as new columns (in order)."""
        contacts = np.repeat(rows, self.n_c)
        n = self.n_c[rows]
        at = np.flatnonzero(rows)
        source = self.grasp_dict

        def grasp_dict(k: int) -> dict[str, Any]:
            return source(int(at[k]))

        return RaggedColumns(self.dim, self.index[rows], n, np.cumsum(n) - n, self.points[contacts],
                             self.normals[contacts],
                             None if self.hand_velocity is None else self.hand_velocity[contacts], self.gravity[rows],
                             self.external_wrench[rows], self.mass[rows], self.center_of_mass[rows],
                             self.acceleration[rows], grasp_dict)


# ------------------------------------------------------------------------------ checks
def numbers_ok(values: FloatArray, bound: float = FAST_BOUND) -> NDArray[np.bool_]:
    """Per row of ``values`` (B, ...): every entry finite with magnitude at most ``bound`` (nan fails)."""
    flat = values.reshape(values.shape[0], -1)
    if not flat.shape[1] or largest_magnitude(flat) <= bound:  # all of them (NaN fails: it is NaN then)
        return np.ones(flat.shape[0], dtype=np.bool_)
    return (np.abs(flat) <= bound).all(axis=1)


def normals_ok(normals: FloatArray) -> NDArray[np.bool_]:
    """Per grasp: no normal of (squared) length too small to normalise."""
    n2 = np.add.reduce(normals * normals, axis=2)
    if n2.size and float(n2.min()) >= _TINY_NORMAL2:  # all (NaN fails)
        return np.ones(n2.shape[0], dtype=np.bool_)
    return (n2 >= _TINY_NORMAL2).all(axis=1)


def inertia_ok(inertia: FloatArray, dim: int) -> NDArray[np.bool_]:
    """Per grasp: the inertia ``Gravity`` accepts (planar: positive; spatial: symmetric positive definite)."""
    if dim == 2:
        return inertia > 0.0
    scale = np.abs(inertia).reshape(len(inertia), 9).max(axis=1)
    sym = np.abs(inertia - np.swapaxes(inertia, 1, 2)) <= (1e-12 * scale)[:, None, None] + 1e-9 * np.abs(
        np.swapaxes(inertia, 1, 2))
    good = sym.reshape(len(inertia), 9).all(axis=1) & (scale > 0.0)
    if good.any():  # eigvalsh reads the lower triangle, as Gravity's check
        eig = np.full(len(inertia), -1.0)
        eig[good] = np.linalg.eigvalsh(inertia[good]).min(axis=1)
        good &= eig > 0.0
    return good


def gravity_ok(mass: FloatArray) -> NDArray[np.bool_]:
    return mass > 0.0


# ------------------------------------------------------------------------------ records
class _Group:
    """The records of one shape and form, gathered (their contacts' dictionaries, as parsed) before
    the arrays are made and checked, all at once."""

    __slots__ = ("contacts", "dim", "extra", "idx", "kind", "n_c", "n_keys", "names")

    def __init__(self, dim: int, n_c: int, n_keys: int, kind: int) -> None:
        self.dim, self.n_c, self.n_keys, self.kind = dim, n_c, n_keys, kind
        self.idx: list[int] = []
        self.contacts: list[Any] = []  # every record's contacts, one after the other
        self.extra: list[Any] = []  # per record: the external wrench, or (mass, com, acc[, inertia])
        self.names: list[str | None] = []

    def part(self, lo: int, hi: int) -> _Group:
        sub = _Group(self.dim, self.n_c, self.n_keys, self.kind)
        sub.idx, sub.extra, sub.names = self.idx[lo:hi], self.extra[lo:hi], self.names[lo:hi]
        sub.contacts = self.contacts[lo * self.n_c:hi * self.n_c]
        return sub


def columns_from_records(records: Sequence[Any], start: int = 0, colons: Sequence[int] | None = None,
                         positions: Sequence[int] | None = None) -> tuple[list[ContactColumns], list[int]]:
    """``(groups, slow)``: the fast records of ``records`` as :class:`ContactColumns`, one per shape
    and form, and the positions (in ``records``) of the slow ones, for ``grasp_from_dict``.

    Record ``k`` gets index ``start + k`` (or ``start + positions[k]``). ``colons``: the number of
    ``:`` in each record's JSON text (-1: not counted), when it was parsed by a parser that keeps
    the last of duplicate keys (orjson); a fast record must have that many keys.

    Each record's own checks are a few dictionary look-ups; its contacts and numbers are checked
    with those of its whole group at once (a group that fails is halved until the records at
    fault are found).
    """
    groups: dict[tuple[int, int, int, int], _Group] = {}
    slow: list[int] = []
    for k, d in enumerate(records):
        try:
            if type(d) is not dict or not _TOP_KEYS.issuperset(d):
                raise LookupError
            dim = d["dimension"]
            contacts = d["contacts"]
            if type(dim) is not int or (dim != 2 and dim != 3) or type(contacts) is not list or not contacts:
                raise LookupError
            first = contacts[0]
            if type(first) is not dict:
                raise LookupError
            n_c, nk = len(contacts), len(first)
            n_keys = len(d) + n_c * nk
            name = None
            if n_keys > n_c * nk + 3:  # a name or a description: strings (a null too is refused, by the slow path)
                if "name" in d:
                    name = d["name"]
                    if type(name) is not _STR:
                        raise LookupError
                if "description" in d and type(d["description"]) is not _STR:
                    raise LookupError
            if "external_wrench" in d:
                extra = d["external_wrench"]
                if "gravity" in d or type(extra) is not list or len(extra) != (3 if dim == 2 else 6):
                    raise LookupError
                kind = 0
            else:
                grav = d["gravity"]
                if type(grav) is not dict:
                    raise LookupError
                n_keys += len(grav)
                com, acc = grav["center_of_mass"], grav["acceleration"]
                if type(com) is not list or type(acc) is not list or len(com) != dim or len(acc) != dim:
                    raise LookupError
                mass = grav["mass"]
                if type(mass) not in _PLAIN:
                    raise LookupError
                keys = grav.keys()
                if keys == _GRAVITY2:
                    kind, extra = 1, [mass, *com, *acc]
                elif keys == _GRAVITY3:
                    inertia = grav["inertia"]
                    if dim == 2:
                        if type(inertia) not in _PLAIN:
                            raise LookupError
                        extra = [mass, *com, *acc, inertia]
                    else:
                        if type(inertia) is not list or len(inertia) != 3 or set(map(type, inertia)) != _LIST \
                                or set(map(len, inertia)) != {3}:
                            raise LookupError
                        extra = [mass, *com, *acc, *chain.from_iterable(inertia)]
                    kind = 2
                else:
                    raise LookupError
            if colons is not None and colons[k] >= 0 and colons[k] != n_keys:
                raise LookupError  # perhaps a duplicate key: the standard parser will say
        except (LookupError, TypeError):
            slow.append(k)
            continue
        key = (dim, n_c, nk, kind)
        g = groups.get(key)
        if g is None:
            g = groups[key] = _Group(dim, n_c, nk, kind)
        g.idx.append(k)
        g.contacts.extend(contacts)
        g.extra.append(extra)
        g.names.append(name)
    out: list[ContactColumns] = []
    for g in groups.values():
        if g.n_keys not in (2, 3):
            slow.extend(g.idx)
            continue
        for cols in _finish(g, slow):
            cols.index = np.asarray(cols.index, dtype=np.int64)
            if positions is not None:
                cols.index = np.asarray(positions, dtype=np.int64)[cols.index]
            cols.index = cols.index + start
            out.append(cols)
    slow.sort()
    return out, slow


def _finish(g: _Group, slow: list[int]) -> list[ContactColumns]:
    """The checked arrays of one gathered group; the positions of its records that fail go to ``slow``."""
    nb, n_c, dim = len(g.idx), g.n_c, g.dim
    try:
        contacts = g.contacts
        if set(map(type, contacts)) != _DICT or set(map(len, contacts)) != {g.n_keys}:
            raise LookupError
        vecs = [*chain.from_iterable(map(_P_N if g.n_keys == 2 else _P_N_H, contacts))]
        if set(map(type, vecs)) != _LIST or set(map(len, vecs)) != {dim}:
            raise LookupError
        flat = [*chain.from_iterable(vecs)]
        extra = [*chain.from_iterable(g.extra)]
        if not (_PLAIN.issuperset(map(type, flat)) and _PLAIN.issuperset(map(type, extra))):
            raise LookupError
        # per record, contact after contact: point, normal (, hand velocity)
        a = np.array(flat, dtype=np.float64).reshape(nb, n_c, g.n_keys, dim)
        e = np.array(extra, dtype=np.float64).reshape(nb, -1)
    except (LookupError, TypeError, OverflowError, ValueError):
        # something in the group is not plain (a string, a boolean, a missing key, a huge integer):
        # halve it until the records at fault are found
        if nb == 1:
            slow.append(g.idx[0])
            return []
        half = nb // 2
        return _finish(g.part(0, half), slow) + _finish(g.part(half, nb), slow)
    hv = g.n_keys == 3
    ok = numbers_ok(a) & numbers_ok(e) & normals_ok(a[:, :, 1])
    cols = ContactColumns(dim, n_c, np.asarray(g.idx), np.ascontiguousarray(a[:, :, 0]),
                          np.ascontiguousarray(a[:, :, 1]), np.ascontiguousarray(a[:, :, 2]) if hv else None,
                          names=g.names)
    if g.kind == 0:
        cols.external_wrench = e
    else:
        cols.mass = np.ascontiguousarray(e[:, 0])
        cols.center_of_mass = np.ascontiguousarray(e[:, 1:1 + dim])
        cols.acceleration = np.ascontiguousarray(e[:, 1 + dim:1 + 2 * dim])
        ok &= gravity_ok(cols.mass)
        if g.kind == 2:
            cols.inertia = np.ascontiguousarray(e[:, 1 + 2 * dim]) if dim == 2 else \
                np.ascontiguousarray(e[:, 1 + 2 * dim:].reshape(nb, 3, 3))
            ok &= inertia_ok(cols.inertia, dim)
    if ok.all():
        return [cols]
    slow.extend(g.idx[i] for i in np.flatnonzero(~ok).tolist())
    if not ok.any():
        return []
    return [cols.take(ok)]


def finish_groups(groups: list[ContactColumns]) -> list[ContactColumns]:
    """``groups`` with those of the same shape and form merged (index order kept within each)."""
    merged: dict[tuple[int, int, bool, int], list[ContactColumns]] = {}
    for g in groups:
        kind = 0 if g.external_wrench is not None else (2 if g.inertia is not None else 1)
        merged.setdefault((g.dim, g.n_c, g.hand_velocity is not None, kind), []).append(g)
    out = []
    for parts in merged.values():
        if len(parts) == 1:
            out.append(parts[0])
            continue

        def cat(name: str, parts: list[ContactColumns] = parts) -> Any:
            values = [getattr(p, name) for p in parts]
            return None if values[0] is None else np.concatenate(values)

        names = None if any(p.names is None for p in parts) else [n for p in parts for n in p.names or ()]
        first = parts[0]
        out.append(ContactColumns(first.dim, first.n_c, cat("index"), cat("points"), cat("normals"),
                                  cat("hand_velocity"), cat("external_wrench"), cat("mass"), cat("center_of_mass"),
                                  cat("acceleration"), cat("inertia"), names))
    return out
