"""Batch analysis of records in memory: the full analysis record by record, or the compiled kernels
on stacked arrays, shape by shape (``--fast``).

``analyze_records(records)`` takes parsed grasp dictionaries (the grasp-file form) and
yields one result dictionary per record, in order: ``{"index": i, "ok": true, ...analysis}``
or ``{"index": i, "ok": false, "error": "field: problem"}``.

>>> out = list(analyze_records([{"wrench_matrix": [[1], [0], [0]], "external_wrench": [0, 0, 0]},
...                             {"dimension": 5, "contacts": []}]))
>>> [(r["index"], r["ok"]) for r in out], out[1]["error"]
([(0, True), (1, False)], 'dimension: expected 2 (planar) or 3 (spatial), got 5')
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

import numpy as np

from .. import batch_kernels as bk
from ..analysis import analyze
from ..closure.size import COMPILED_UP_TO, check_contacts
from ..core.jit import HAVE_NUMBA, interpreted
from ..core.scaling import contact_arrays_into
from ..files.batch_output import ResultBlock, merge_results
from ..files.grasp_columns import ContactColumns, RaggedColumns, columns_from_records, finish_groups
from ..files.grasp_file import grasp_from_dict
from ..grasp import Grasp
from ..motion import predict_motion
from ..tolerances import DEFAULT_TOLERANCES
from ..validation import GraspInputError

__all__ = ["analyze_columns", "analyze_records", "analyze_records_fast", "error_result", "kernel_arrays",
           "kernel_stacks", "over_size"]

#: the sections the compiled kernels answer (``--fast``)
FAST_SECTIONS = ("form_closure", "strong_force_closure", "closure", "motion")
_ALWAYS = ("index", "ok", "n_q", "n_c", "engine")

#: told before each unit of kernel work (a shape group, or one grasp) the indices of its records, and
#: handed the blocks and results finished so far (the supervised runs of ``--record-timeout``)
Watch = Callable[[Sequence[int] | np.ndarray, list[ResultBlock], dict[int, dict]], None]


def error_result(index: int, exc: BaseException, where: dict[str, int] | None = None) -> dict[str, Any]:
    """The result of a bad record: ``{"index", "ok": false, "error"}`` (and its line or row)."""
    if isinstance(exc, GraspInputError):
        message = str(exc)
    else:
        message = f"internal: {exc.__class__.__name__}: {exc}"
    out: dict[str, Any] = {"index": index, "ok": False, "error": message}
    if where:
        out.update(where)
    return out


def analyze_records(records: Iterable[Any], engine: str = "highs", sections: tuple[str, ...] = (),
                    start: int = 0, max_contacts: int | None = None) -> Iterator[dict]:
    """Analyse each record; errors become records with ``ok: false`` (never raised). Indices
    count from ``start``; a grasp of more than ``max_contacts`` contacts is refused
    (``contacts: ... exceed max_contacts ...``, :func:`~quasigrasp.closure.size.check_contacts`)."""
    for index, record in enumerate(records, start=start):
        if isinstance(record, BaseException):
            yield error_result(index, record)
            continue
        try:
            grasp = record if isinstance(record, Grasp) else grasp_from_dict(record)
            result = analyze(grasp, engine=engine, max_contacts=max_contacts).to_dict()
        except Exception as exc:  # one record's failure must not lose the others: report it
            yield error_result(index, exc)
            continue
        out = {"index": index, "ok": True}
        if isinstance(record, dict) and isinstance(record.get("name"), str):
            out["name"] = record["name"]
        if sections:
            result = {k: v for k, v in result.items() if k in sections or k in ("n_q", "n_c")}
        out.update(result)
        yield out


def analyze_records_fast(records: Sequence[Any] | Iterable[Any], sections: tuple[str, ...] = (),
                         start: int = 0, max_contacts: int | None = None) -> list[dict]:
    """The core keys (closure and motion) for every record, through the compiled batch kernels.

    Plain contact-form records are checked and stacked per shape (n_q, n_c) at once
    (:mod:`quasigrasp.files.grasp_columns`); every other record is parsed by
    :func:`~quasigrasp.files.grasp_file.grasp_from_dict` (bad ones become ``ok: false`` records,
    with the same errors either way). Each shape group is analysed by one call of
    :func:`~quasigrasp.batch_kernels.predict_motion_batch`,
    :func:`~quasigrasp.batch_kernels.form_closure_batch` and
    :func:`~quasigrasp.batch_kernels.strong_force_closure_batch` (only those the ``sections``
    need), each grasp normalised as :meth:`~quasigrasp.grasp.Grasp.normalized` does: moments
    about the contacts' centroid, the length scale of the contacts. Indeterminate grasps are
    re-run through :func:`~quasigrasp.predict_motion` for its tie-break (least norm about the
    reference point, or least kinetic energy). Each result: ``form_closure`` (form_closure,
    measure), ``strong_force_closure`` (strong_force_closure, objective), ``closure`` (as
    :func:`~quasigrasp.analysis.closure_type`: "none" where no compressive forces balance g_ext)
    and ``motion`` (status, object_velocity, contact_forces, contact_modes), in input order. A
    grasp's answer does not depend on the other records (a shape group whose kernels fail is halved
    until the grasps at fault are found; they get the full analysis). A grasp of more than
    ``max_contacts`` contacts is an error record (:func:`over_size`), and reaches no kernel.
    """
    records = records if isinstance(records, Sequence) else list(records)
    groups, slow = columns_from_records(records, start=start)
    objects: list[tuple[int, Grasp]] = []
    out: dict[int, dict] = {}
    for k in slow:
        record = records[k]
        try:
            if isinstance(record, BaseException):
                raise record
            objects.append((start + k, record if isinstance(record, Grasp) else grasp_from_dict(record)))
        except Exception as exc:  # never lose the other records
            out[start + k] = error_result(start + k, exc)
    groups, objects, refused = over_size(groups, objects, max_contacts)
    for i, exc in refused:
        out[i] = error_result(i, exc)
    blocks, more = analyze_columns(groups, objects, sections, max_contacts)
    out.update(more)
    return merge_results(blocks, out)


def over_size(groups: list[ContactColumns], objects: list[tuple[int, Grasp]], max_contacts: int | None = None
              ) -> tuple[list[ContactColumns], list[tuple[int, Grasp]], list[tuple[int, GraspInputError]]]:
    """``(groups, objects, refused)``: the grasps of more contacts than ``max_contacts`` (default
    :data:`~quasigrasp.closure.size.MAX_CONTACTS`) taken out before any kernel sees them, each with its
    index and the error of :func:`~quasigrasp.closure.size.check_contacts` (checked once per number of
    contacts: nothing per grasp for the columns)."""
    errors: dict[int, GraspInputError | None] = {}

    def refusal(n_c: int) -> GraspInputError | None:
        return _refusal(n_c, max_contacts, errors)

    refused: list[tuple[int, GraspInputError]] = []
    kept: list[ContactColumns] = []
    for c in groups:
        exc = refusal(c.n_c)
        if exc is None:
            kept.append(c)
        else:
            refused.extend((i, exc) for i in c.index.tolist())
    fit: list[tuple[int, Grasp]] = []
    for index, grasp in objects:
        exc = refusal(grasp.n_c)
        if exc is None:
            fit.append((index, grasp))
        else:
            refused.append((index, exc))
    return kept, fit, refused


def _refusal(n_c: int, max_contacts: int | None, errors: dict[int, GraspInputError | None]) -> GraspInputError | None:
    """The error of :func:`~quasigrasp.closure.size.check_contacts` for ``n_c`` contacts (None: fine),
    remembered in ``errors``."""
    if n_c not in errors:
        try:
            check_contacts(n_c, max_contacts)
            errors[n_c] = None
        except GraspInputError as exc:
            errors[n_c] = exc
    return errors[n_c]


# ------------------------------------------------------------------------------ the columns
def kernel_arrays(c: ContactColumns) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(W, g, b, L, S)`` of the grasps of ``c`` for the batch kernels (:func:`kernel_stacks` of its
    one shape: W (B, n_q, n_c), g (B, n_q), b (B, n_c), L (B,), S (B, n_q, n_q))."""
    ((_, _, arrays),) = kernel_stacks(c.ragged())
    return arrays


def kernel_stacks(r: RaggedColumns) -> list[tuple[int, np.ndarray, tuple[np.ndarray, ...]]]:
    """The kernel inputs of the grasps of ``r``, one stack per number of contacts:
    ``(n_c, rows, (W, g, b, L, S))`` with ``rows`` the grasps' positions in ``r`` (in order), W
    (B, n_q, n_c), g (B, n_q), b (B, n_c), L (B,) and S (B, n_q, n_q), as
    :meth:`~quasigrasp.grasp.Grasp.centered_arrays` gives them: W and g with moments about the
    contacts' centroid, b = J_n theta_dot, L the length scale and S the wrench shift, whose
    transpose maps a twist about the centroid back to the reference point (the origin). Made by
    :func:`quasigrasp.core.scaling.contact_arrays_into` (compiled where numba is), straight into
    the stacks."""
    nb, d, n_q = len(r), r.dim, r.n_q
    if nb == 0:
        return []
    order = np.argsort(r.n_c, kind="stable")
    sizes = r.n_c[order]
    per = sizes * n_q
    w_at = np.cumsum(per) - per
    w = np.empty(int(per.sum()))
    b = np.empty(int(sizes.sum()))
    g, length, center = np.empty((nb, n_q)), np.empty(nb), np.empty((nb, d))
    f = contact_arrays_into if HAVE_NUMBA else interpreted(contact_arrays_into)
    c = np.ascontiguousarray
    hand = np.zeros((0, d)) if r.hand_velocity is None else c(r.hand_velocity, dtype=np.float64)
    f(c(r.points, dtype=np.float64), c(r.normals, dtype=np.float64), hand, c(r.first, dtype=np.int64),
      c(r.n_c, dtype=np.int64), c(r.gravity, dtype=np.bool_), c(r.external_wrench, dtype=np.float64),
      c(r.mass, dtype=np.float64), c(r.center_of_mass, dtype=np.float64), c(r.acceleration, dtype=np.float64),
      order.astype(np.int64), w_at.astype(np.int64), DEFAULT_TOLERANCES.roundoff, w, b, g, length, center)
    s = np.zeros((nb, n_q, n_q))
    s[:, np.arange(n_q), np.arange(n_q)] = 1.0
    if d == 2:
        s[:, 2, 0], s[:, 2, 1] = center[:, 1], -center[:, 0]
    else:
        cx, cy, cz = center[:, 0], center[:, 1], center[:, 2]  # the moment rows: m - c x f
        s[:, 3, 1], s[:, 3, 2] = cz, -cy
        s[:, 4, 0], s[:, 4, 2] = -cz, cx
        s[:, 5, 0], s[:, 5, 1] = cy, -cx
    values, counts = np.unique(sizes, return_counts=True)
    out = []
    at = at_w = at_b = 0
    for n_c, count in zip(values.tolist(), counts.tolist(), strict=True):
        end = at + count
        out.append((n_c, order[at:end], (w[at_w:at_w + count * n_q * n_c].reshape(count, n_q, n_c), g[at:end],
                                          b[at_b:at_b + count * n_c].reshape(count, n_c), length[at:end], s[at:end])))
        at, at_w, at_b = end, at_w + count * n_q * n_c, at_b + count * n_c
    return out


class _Stack:
    """The kernel inputs of one shape, from columns and from Grasp objects."""

    def __init__(self) -> None:
        self.parts: list[tuple[np.ndarray, ...]] = []
        self.index: list[np.ndarray] = []
        self.grasp_of: list[Any] = []  # per part: columns (grasps made on demand) or a list of Grasps
        self.prepared = True  # every part made from checked columns (the kernels need not check them again)

    def add_columns(self, c: ContactColumns) -> None:
        self.parts.append(kernel_arrays(c))
        self.index.append(c.index)
        self.grasp_of.append(c)

    def add_ragged(self, r: RaggedColumns, rows: np.ndarray, arrays: tuple[np.ndarray, ...]) -> None:
        """The grasps ``rows`` of ``r``, their kernel inputs ``arrays`` (a stack of :func:`kernel_stacks`)."""
        self.parts.append(arrays)
        self.index.append(r.index[rows])
        self.grasp_of.append(lambda k, rows=rows: grasp_from_dict(r.grasp_dict(int(rows[k]))))

    def add_grasps(self, items: list[tuple[int, Grasp]]) -> None:
        self.prepared = False
        arrays = [g.centered_arrays() for _, g in items]
        w = np.stack([a[0] for a in arrays])
        gx = np.stack([a[1] for a in arrays])
        b = np.stack([a[2] for a in arrays])
        length = np.array([g.normalized().length_scale for _, g in items])
        s = np.stack([a[4] for a in arrays])
        self.parts.append((np.ascontiguousarray(w), gx, b, length, s))
        self.index.append(np.array([i for i, _ in items], dtype=np.int64))
        self.grasp_of.append([g for _, g in items])

    def grasp(self, k: int) -> Grasp:
        for part, idx in zip(self.grasp_of, self.index, strict=True):
            if k < len(idx):
                if isinstance(part, ContactColumns):
                    return grasp_from_dict(part.grasp_dict(k))
                return part[k] if isinstance(part, list) else part(k)
            k -= len(idx)
        raise IndexError(k)

    def arrays(self) -> tuple[np.ndarray, ...]:
        if len(self.parts) == 1:
            return self.parts[0]
        return tuple(np.concatenate([p[j] for p in self.parts]) for j in range(5))

    def all_index(self) -> np.ndarray:
        return np.concatenate(self.index) if self.index else np.zeros(0, dtype=np.int64)


class _Rows:
    """Some rows of a stack (a half of one whose kernels failed)."""

    def __init__(self, stack: _Stack | _Rows, rows: np.ndarray) -> None:
        self._stack, self._rows = stack, rows
        self.prepared = stack.prepared
        self._arrays = tuple(a[rows] for a in stack.arrays())
        self._index = stack.all_index()[rows]

    def arrays(self) -> tuple[np.ndarray, ...]:
        return self._arrays

    def all_index(self) -> np.ndarray:
        return self._index

    def grasp(self, k: int) -> Grasp:
        return self._stack.grasp(int(self._rows[k]))


def analyze_columns(groups: list[ContactColumns], objects: list[tuple[int, Grasp]],
                    sections: tuple[str, ...] = (), max_contacts: int | None = None,
                    watch: Watch | None = None, ragged: Sequence[RaggedColumns] = ()
                    ) -> tuple[list[ResultBlock], dict[int, dict]]:
    """The ``--fast`` results of checked columns (``groups``, and ``ragged``: any numbers of
    contacts) and of Grasp objects: blocks of arrays, one per shape (or part of one), and
    dictionaries (index -> result) for the grasps the kernels could not take, which got the full
    analysis (with ``max_contacts``; the callers take the grasps of ``groups`` and ``objects`` over it
    out first, :func:`over_size`; those of ``ragged`` get their error here). ``watch``: told of each
    unit of work before it starts (:data:`Watch`)."""
    stacks: dict[tuple[int, int], _Stack] = {}
    for c in finish_groups(groups):
        stacks.setdefault((c.n_q, c.n_c), _Stack()).add_columns(c)
    out: dict[int, dict] = {}
    blocks: list[ResultBlock] = []
    refusals: dict[int, GraspInputError | None] = {}
    for r in ragged:  # the grasps over max_contacts refused, and those over COMPILED_UP_TO, before any input is made
        fit = np.ones(len(r), dtype=np.bool_)
        for n_c in np.unique(r.n_c).tolist():
            exc = _refusal(n_c, max_contacts, refusals)
            if exc is not None:
                at = r.n_c == n_c
                fit &= ~at
                for i in r.index[at].tolist():
                    out[i] = error_result(i, exc)
        big = fit & (r.n_c > COMPILED_UP_TO)
        if big.any():  # the dense kernels grow as n_c^2: one by one to HiGHS, sparse
            over = r.take(big)
            one = _Stack()
            one.grasp_of.append(lambda k, over=over: grasp_from_dict(over.grasp_dict(k)))
            one.index.append(over.index)
            _one_by_one(one, sections, out, blocks, max_contacts, watch)
            fit &= ~big
        if not fit.all():
            r = r.take(fit)
        for n_c, rows, arrays in kernel_stacks(r):
            stacks.setdefault((r.n_q, n_c), _Stack()).add_ragged(r, rows, arrays)
    by_shape: dict[tuple[int, int], list[tuple[int, Grasp]]] = {}
    for index, grasp in objects:
        by_shape.setdefault((grasp.n_q, grasp.n_c), []).append((index, grasp))
    for key, items in by_shape.items():
        try:
            stacks.setdefault(key, _Stack()).add_grasps(items)
        except Exception:  # (a grasp whose arrays cannot be made: the full analysis says why)
            odd = _Stack()
            odd.grasp_of.append([g for _, g in items])
            odd.index.append(np.array([i for i, _ in items], dtype=np.int64))
            _one_by_one(odd, sections, out, blocks, max_contacts, watch)
    for (_, n_c), stack in stacks.items():
        if n_c > COMPILED_UP_TO:  # the dense kernels grow as n_c^2: big grasps go one by one to HiGHS, sparse
            _one_by_one(stack, sections, out, blocks, max_contacts, watch)
        else:
            _fast_or_halves(stack, sections, blocks, out, max_contacts, watch)
    return blocks, out


def _fast_or_halves(stack: _Stack | _Rows, sections: tuple[str, ...], blocks: list[ResultBlock],
                    out: dict[int, dict], max_contacts: int | None = None, watch: Watch | None = None) -> None:
    """The kernels on a stack; should they fail, on each half, down to single grasps, which then get
    the full analysis: a grasp's answer never depends on the others in its chunk."""
    if watch is not None:
        watch(stack.all_index(), blocks, out)
    try:
        _fast_stack(stack, sections, blocks)
        return
    except Exception:
        pass
    n = len(stack.all_index())
    if n <= 1:
        _one_by_one(stack, sections, out, blocks, max_contacts, watch)
        return
    for rows in (np.arange(n // 2), np.arange(n // 2, n)):
        _fast_or_halves(_Rows(stack, rows), sections, blocks, out, max_contacts, watch)


def _one_by_one(stack: _Stack | _Rows, sections: tuple[str, ...], out: dict[int, dict],
                blocks: list[ResultBlock], max_contacts: int | None = None, watch: Watch | None = None) -> None:
    """The full analysis of each grasp of a stack (its core keys, as the kernels give them)."""
    index = stack.all_index().tolist()
    for k, i in enumerate(index):
        if watch is not None:
            watch([i], blocks, out)
        try:
            grasp = stack.grasp(k)
            full = analyze(grasp, max_contacts=max_contacts).to_dict()
            result = {"index": i, "ok": True, "n_q": grasp.n_q, "n_c": grasp.n_c,
                      **{key: full[key] for key in FAST_SECTIONS}, "engine": "highs"}
            if sections:
                result = {key: v for key, v in result.items() if key in sections or key in _ALWAYS}
            out[i] = result
        except Exception as exc:
            out[i] = error_result(i, exc)


def _closures_checked(w: np.ndarray, g: np.ndarray, length: np.ndarray) -> tuple[np.ndarray, ...]:
    return bk.closures_batch(w, g, length_scale=length)


def _motion_checked(w: np.ndarray, g: np.ndarray, b: np.ndarray, length: np.ndarray) -> bk.MotionBatch:
    return bk.predict_motion_batch(w, g, b, length_scale=length)


def _fast_stack(stack: _Stack | _Rows, sections: tuple[str, ...], blocks: list[ResultBlock]) -> None:
    """One shape's grasps through the kernels the sections need: one more block of results (or an
    exception, and no block)."""
    w, gx, b, length, s = stack.arrays()
    _, n_q, n_c = w.shape
    want = set(sections) if sections else set(FAST_SECTIONS)
    need_fc = bool(want & {"form_closure", "closure"})
    need_sfc = bool(want & {"strong_force_closure", "closure"})
    need_closure = need_fc and need_sfc
    block = ResultBlock(stack.all_index(), n_q, n_c, tuple(sections), bk.MOTION_STATUS_NAMES)
    # made here from checked columns: not checked again
    closures, motion_of = (bk._closures_prepared, bk._predict_motion_prepared) if stack.prepared else \
        (_closures_checked, _motion_checked)
    if need_fc and need_sfc:  # one pass: Theorem 3 decides form closure first
        block.form_closure, block.measure, block.strong_force_closure, block.objective = closures(w, gx, length)
    elif need_fc:
        block.form_closure, block.measure = bk.form_closure_batch(w, length_scale=length)
    elif need_sfc:
        block.strong_force_closure, block.objective = bk.strong_force_closure_batch(w, gx, length_scale=length)
    if "motion" in want or need_closure:  # (closure: "none" without equilibrium)
        motion = motion_of(w, gx, b, length)
        block.status = motion.status
        block.q_dot = np.einsum("bji,bj->bi", s, motion.object_velocity)  # twists about the reference point
        block.forces, block.maintained = motion.contact_forces, motion.maintained
        for k in np.flatnonzero(motion.status == bk.INDETERMINATE).tolist():
            # the tie-break (least norm about the reference point, or least kinetic energy)
            ref = predict_motion(stack.grasp(k))
            block.q_dot[k], block.forces[k] = ref.object_velocity, ref.contact_forces
            block.maintained[k] = [m == "maintained" for m in ref.contact_modes or ()]
        if need_closure:  # does some c >= 0 balance g_ext? (13) bounded; where (3') is infeasible, the hand at rest
            balanced = (motion.status == bk.FIRST_ORDER_STABLE) | (motion.status == bk.INDETERMINATE)
            assert block.form_closure is not None and block.strong_force_closure is not None
            # (only where the closure is not form or strong force closure already)
            infeasible = np.flatnonzero((motion.status == bk.INFEASIBLE_MOTION) & ~block.form_closure
                                        & ~block.strong_force_closure)
            if infeasible.size:
                again = motion_of(w[infeasible], gx[infeasible], np.zeros((infeasible.size, n_c)), length[infeasible])
                balanced[infeasible] = (again.status == bk.FIRST_ORDER_STABLE) | (again.status == bk.INDETERMINATE)
            block.closure = np.where(block.form_closure, 0, np.where(block.strong_force_closure, 1,
                                                                       np.where(balanced, 2, 3)))
    blocks.append(block)
