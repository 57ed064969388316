"""Grasps in Parquet: one row per grasp, columns of numbers read without a Python object per number.

The schema (:data:`SCHEMA_TEXT`, printed by ``quasigrasp batch --schema``)::

    dimension        int64                 2 (planar) or 3 (spatial)
    points           list<list<double>>    one inner list (dimension numbers) per contact
    normals          list<list<double>>    the inward normals, as points
    hand_velocity    list<list<double>>    optional (column or row null: the hand is at rest)
    external_wrench  list<double>          3 (planar) or 6 (spatial) numbers, or null when
    mass             double                   the weight is given instead: mass,
    center_of_mass   list<double>             centre of mass and
    acceleration     list<double>             gravitational acceleration (dimension numbers each)
    inertia          list<double>          optional: [I] planar, or the 3x3 matrix row by row
    name             string                optional, ignored by the analyses
    error            string                optional: a record that could not be converted (the row
                                           is analysed as a bad record with this error)

A row is the grasp-file record ``{"dimension", "contacts": [{"point", "normal", "hand_velocity"}],
"external_wrench" or "gravity": {...}, "name"}`` (the README's "Grasp files", contact form), and
a bad row gets the error that record would get (``contacts[1].point: expected 2 numbers, got 3``),
besides the Parquet ones (``points: is required``, ``normals: expected 3 normals (one per point),
got 2``). Integer and float32 columns are read as float64; other types are refused by name.

:func:`write_parquet` writes such a file from grasp dictionaries, :class:`~quasigrasp.grasp.Grasp`
objects or arrays; :class:`ParquetSource` reads one a batch at a time; :func:`ragged_from_arrow`
turns a batch into :class:`~quasigrasp.files.grasp_columns.RaggedColumns` (one per dimension). pyarrow is the
``dataset`` extra: without it these raise :class:`MissingExtra`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import write_atomic
from ..validation import GraspInputError
from .grasp_columns import ContactColumns, RaggedColumns, columns_from_records, inertia_ok, normals_ok, numbers_ok
from .json_input import _cannot_read

__all__ = ["COLUMNS", "SCHEMA_TEXT", "MissingExtra", "ParquetSource", "grasp_schema", "prefer_steady_memory_pool",
           "ragged_from_arrow", "require_pyarrow", "row_to_dict", "table_from_records", "write_parquet"]

#: the grasp columns, in order
COLUMNS = ("dimension", "points", "normals", "hand_velocity", "external_wrench", "mass", "center_of_mass",
           "acceleration", "inertia", "name", "error")

SCHEMA_TEXT = """\
quasigrasp batch: Parquet input, one row per grasp (pyarrow types)
  dimension        int64                 2 (planar) or 3 (spatial)
  points           list<list<double>>    one inner list (dimension numbers) per contact
  normals          list<list<double>>    the inward normals, one per point
  hand_velocity    list<list<double>>    optional (a null row: the hand is at rest)
  external_wrench  list<double>          3 (planar) or 6 (spatial) numbers; null when the weight is given:
  mass             double                  the object's mass,
  center_of_mass   list<double>            its centre of mass and
  acceleration     list<double>            the gravitational acceleration (dimension numbers each)
  inertia          list<double>          optional: [I] (planar) or the 3x3 matrix row by row (spatial)
  name             string                optional
  error            string                optional: a record that could not be converted (a bad record)
Integer and float32 columns are read as float64. Write one with quasigrasp.files.parquet.write_parquet
or 'quasigrasp batch grasps.jsonl -o grasps.parquet --convert'."""


class MissingExtra(ImportError):
    """An optional package is missing; the message names the extra that brings it
    (``quasigrasp batch needs pyarrow for .parquet: pip install 'quasigrasp[dataset]'``)."""


def require_pyarrow(why: str = "for .parquet") -> Any:
    """The pyarrow module, or :class:`MissingExtra` naming the ``dataset`` extra."""
    try:
        import pyarrow
        import pyarrow.parquet
    except ImportError:
        raise MissingExtra(f"quasigrasp batch needs pyarrow {why}: pip install 'quasigrasp[dataset]'") from None
    return pyarrow


def prefer_steady_memory_pool() -> str | None:
    """Make pyarrow's default memory pool jemalloc (else the system allocator) in a process that reads
    Parquet chunk after chunk (the batch command and its workers); the pool's name, or None without
    pyarrow. Measured on the batch's chunks: a row group read took 22 ms with the default mimalloc
    pool, which gives the pages of each freed chunk back and takes them again for the next, against
    12 ms with jemalloc and 13.5 ms with the system allocator. Not done on import: it is the
    process's choice, so only the command line (and its own workers) make it."""
    try:
        import pyarrow as pa
    except ImportError:
        return None
    for make in ("jemalloc_memory_pool", "system_memory_pool"):
        try:
            pool = getattr(pa, make)()
        except (AttributeError, NotImplementedError, pa.ArrowException):
            continue
        pa.set_memory_pool(pool)
        return str(pool.backend_name)
    return None


def grasp_schema() -> Any:
    """The pyarrow schema of a grasp file (every column nullable)."""
    pa = require_pyarrow()
    vec, vecs = pa.list_(pa.float64()), pa.list_(pa.list_(pa.float64()))
    return pa.schema([("dimension", pa.int64()), ("points", vecs), ("normals", vecs), ("hand_velocity", vecs),
                      ("external_wrench", vec), ("mass", pa.float64()), ("center_of_mass", vec),
                      ("acceleration", vec), ("inertia", vec), ("name", pa.string()), ("error", pa.string())])


# ------------------------------------------------------------------------------ writing
def _nested(pa: Any, values: np.ndarray, rows: int, per_row: int, width: int) -> Any:
    """list<list<double>> of ``rows`` rows of ``per_row`` lists of ``width`` numbers (values flat)."""
    inner = pa.ListArray.from_arrays(pa.array(np.arange(0, rows * per_row * width + 1, width, dtype=np.int32)),
                                     pa.array(np.ascontiguousarray(values, dtype=np.float64).reshape(-1)))
    return pa.ListArray.from_arrays(pa.array(np.arange(0, rows * per_row + 1, per_row, dtype=np.int32)), inner)


def _flat(pa: Any, values: np.ndarray, rows: int, width: int) -> Any:
    return pa.ListArray.from_arrays(pa.array(np.arange(0, rows * width + 1, width, dtype=np.int32)),
                                    pa.array(np.ascontiguousarray(values, dtype=np.float64).reshape(-1)))


def _table_of(cols: ContactColumns) -> Any:
    pa = require_pyarrow()
    schema = grasp_schema()
    b, n, d = len(cols), cols.n_c, cols.dim
    arrays: dict[str, Any] = {
        "dimension": pa.array(np.full(b, d, dtype=np.int64)),
        "points": _nested(pa, cols.points, b, n, d),
        "normals": _nested(pa, cols.normals, b, n, d),
    }
    if cols.hand_velocity is not None:
        arrays["hand_velocity"] = _nested(pa, cols.hand_velocity, b, n, d)
    if cols.external_wrench is not None:
        arrays["external_wrench"] = _flat(pa, cols.external_wrench, b, cols.n_q)
    else:
        assert cols.mass is not None and cols.center_of_mass is not None and cols.acceleration is not None
        arrays["mass"] = pa.array(cols.mass)
        arrays["center_of_mass"] = _flat(pa, cols.center_of_mass, b, d)
        arrays["acceleration"] = _flat(pa, cols.acceleration, b, d)
        if cols.inertia is not None:
            arrays["inertia"] = _flat(pa, cols.inertia, b, 1 if d == 2 else 9)
    if cols.names is not None and any(x is not None for x in cols.names):
        arrays["name"] = pa.array(cols.names, type=pa.string())
    return pa.table([arrays.get(f.name, pa.nulls(b, f.type)) for f in schema], schema=schema)


def table_from_records(records: list[Any], start: int = 0) -> tuple[Any, list[tuple[int, GraspInputError]]]:
    """``(table, bad)``: the contact-form grasps of ``records`` (dictionaries, or Grasp objects) as
    one table in record order; a record that is no valid contact-form grasp is a row of nulls, and
    ``(index, error)`` in ``bad``."""
    from ..grasp import Grasp
    from .grasp_file import grasp_from_dict, grasp_to_dict

    pa = require_pyarrow()
    records = [grasp_to_dict(r) if isinstance(r, Grasp) else r for r in records]
    groups, slow = columns_from_records(records)
    bad: list[tuple[int, GraspInputError]] = []
    fixed: list[Any] = []
    for k in slow:
        rec = records[k]
        try:
            if isinstance(rec, GraspInputError):
                raise rec
            grasp = grasp_from_dict(rec)
            if grasp.points is None or grasp.hand is not None or grasp.normal_jacobian is not None or (
                    grasp.reference_point is not None and np.any(grasp.reference_point)):
                raise GraspInputError("grasp", "has no Parquet form (only the contact form, without a hand, "
                                      "jacobians or a reference point)")
            # a valid grasp the fast path left aside (a large number...): through its own columns
            more, rest = columns_from_records([_plain_dict(grasp, rec)])
            if rest or not more:
                raise GraspInputError("grasp", "has numbers too large for the Parquet form")
            more[0].index = np.array([k])
            fixed.extend(more)
        except GraspInputError as exc:
            bad.append((start + k, exc))
    tables = [_table_of(g) for g in groups + fixed]
    order = np.concatenate([g.index for g in groups + fixed]) if tables else np.zeros(0, dtype=np.int64)
    schema = grasp_schema()
    if bad:
        errors = pa.array([str(exc) for _, exc in bad], type=pa.string())
        tables.append(pa.table([errors if f.name == "error" else pa.nulls(len(bad), f.type) for f in schema],
                               schema=schema))
        order = np.concatenate([order, np.array([i - start for i, _ in bad], dtype=np.int64)])
    if not tables:
        return schema.empty_table(), bad
    table = pa.concat_tables(tables)
    return table.take(pa.array(np.argsort(order, kind="stable"))), bad


def _plain_dict(grasp: Any, rec: Any) -> dict[str, Any]:
    from .grasp_file import grasp_to_dict

    d = grasp_to_dict(grasp)
    if isinstance(rec, dict) and isinstance(rec.get("name"), str):
        d["name"] = rec["name"]
    d.pop("reference_point", None)
    return d


def write_parquet(path: str | Path, grasps: Iterable[Any] | None = None, *, force: bool = False,
                  row_group_size: int = 65536, **arrays: Any) -> int:
    """Write grasps as a Parquet file of the schema above (in one piece: see
    :func:`quasigrasp.atomic.write_atomic`); returns the number of rows.

    ``grasps``: grasp dictionaries (contact form) or :class:`~quasigrasp.grasp.Grasp` objects,
    read ``row_group_size`` at a time; or, instead, the columns as keywords: ``points`` and
    ``normals`` (B, n_c, dim) arrays (or a list of one (n_c, dim) array per grasp), ``hand_velocity``
    likewise, ``external_wrench`` (B, n_q), or ``mass`` (B,), ``center_of_mass`` and
    ``acceleration`` (B, dim) and ``inertia``; ``name`` (B,) strings. A record that is no valid
    contact-form grasp raises GraspInputError naming it.

    >>> import os, tempfile
    >>> f = os.path.join(tempfile.mkdtemp(), "g.parquet")
    >>> write_parquet(f, points=[[[0, 0], [1, 0]]], normals=[[[0, 1], [0, 1]]], external_wrench=[[0, -1, 0]])
    1
    """
    pq = require_pyarrow().parquet
    if grasps is None:
        grasps = _records_from_arrays(**arrays)
    elif arrays:
        raise GraspInputError("write_parquet", "give grasps or arrays, not both")
    count = 0

    def writer(tmp: str) -> None:
        nonlocal count
        # a dictionary for the strings only: the numbers are nearly all distinct (smaller files, read faster)
        with pq.ParquetWriter(tmp, grasp_schema(), use_dictionary=["name", "error"]) as out:
            chunk: list[Any] = []
            for g in grasps:
                chunk.append(g)
                if len(chunk) >= row_group_size:
                    count += _write_chunk(out, chunk, count)
                    chunk = []
            if chunk or not count:
                count += _write_chunk(out, chunk, count)

    write_atomic(path, writer, force=force)
    return count


def _write_chunk(out: Any, chunk: list[Any], start: int) -> int:
    table, bad = table_from_records(chunk, start)
    if bad:
        index, exc = bad[0]
        raise GraspInputError(f"grasp {index}: {exc.field}", exc.problem)
    out.write_table(table)
    return len(chunk)


def _records_from_arrays(points: Any = None, normals: Any = None, hand_velocity: Any = None,
                         external_wrench: Any = None, mass: Any = None, center_of_mass: Any = None,
                         acceleration: Any = None, inertia: Any = None, name: Any = None) -> Iterator[dict]:
    if points is None or normals is None:
        raise GraspInputError("write_parquet", "points and normals are required")
    for k in range(len(points)):
        p = np.asarray(points[k], dtype=np.float64)
        d: dict[str, Any] = {"dimension": int(p.shape[-1]), "contacts": []}
        hv = None if hand_velocity is None else np.asarray(hand_velocity[k], dtype=np.float64)
        for i, (pi, ni) in enumerate(zip(p.tolist(), np.asarray(normals[k], dtype=np.float64).tolist(), strict=True)):
            c: dict[str, Any] = {"point": pi, "normal": ni}
            if hv is not None:
                c["hand_velocity"] = hv[i].tolist()
            d["contacts"].append(c)
        if external_wrench is not None:
            d["external_wrench"] = np.asarray(external_wrench[k], dtype=np.float64).tolist()
        else:
            if mass is None or center_of_mass is None or acceleration is None:
                raise GraspInputError("write_parquet", "give external_wrench, or mass, center_of_mass and acceleration")
            grav: dict[str, Any] = {"mass": float(mass[k]),
                                    "center_of_mass": np.asarray(center_of_mass[k], dtype=np.float64).tolist(),
                                    "acceleration": np.asarray(acceleration[k], dtype=np.float64).tolist()}
            if inertia is not None:
                i_k = np.asarray(inertia[k], dtype=np.float64)
                grav["inertia"] = float(i_k.reshape(-1)[0]) if d["dimension"] == 2 else i_k.reshape(3, 3).tolist()
            d["gravity"] = grav
        if name is not None and name[k] is not None:
            d["name"] = str(name[k])
        yield d


# ------------------------------------------------------------------------------ reading
class ParquetSource:
    """A Parquet grasp file being read: ``num_rows``, :meth:`batches` (streamed, a row group at a
    time) and :meth:`read_range` (any rows). The file is checked to be a regular file and to have
    the grasp columns (GraspInputError("file") naming the problem)."""

    kind = "parquet"

    def __init__(self, path: str | Path) -> None:
        from .batch_records import open_regular

        pa = require_pyarrow()
        self.path = Path(path)
        self._stream = open_regular(self.path)
        try:
            self._file = pa.parquet.ParquetFile(self._stream)
        except (OSError, pa.ArrowException) as exc:
            self._stream.close()
            raise GraspInputError("file", f"{self.path}: not a Parquet file ({_short(exc)})") from None
        self.num_rows = int(self._file.metadata.num_rows)
        self.columns = _check_columns(self._file.schema_arrow, self.path)
        self._group_rows = [self._file.metadata.row_group(i).num_rows for i in range(self._file.num_row_groups)]
        self._group_start = np.concatenate([[0], np.cumsum(self._group_rows)]).astype(np.int64)
        self._cache: tuple[int, Any] | None = None

    def close(self) -> None:
        self._stream.close()

    def __enter__(self) -> ParquetSource:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _group(self, i: int) -> Any:
        if self._cache is not None and self._cache[0] == i:
            return self._cache[1]
        try:
            table = self._file.read_row_group(i, columns=self.columns)
        except (OSError, require_pyarrow().ArrowException) as exc:
            raise _cannot_read(self.path, "file", OSError(str(exc))) from None
        self._cache = (i, table)
        return table

    def read_range(self, start: int, count: int) -> Any:
        """Rows ``start`` .. ``start + count - 1`` as a table (the row groups they are in are read)."""
        pa = require_pyarrow()
        first = int(np.searchsorted(self._group_start, start, side="right")) - 1
        parts, need, at = [], count, start
        g = max(first, 0)
        while need > 0 and g < len(self._group_rows):
            table = self._group(g)
            off = at - int(self._group_start[g])
            take = min(need, self._group_rows[g] - off)
            parts.append(table.slice(off, take))
            need -= take
            at += take
            g += 1
        if not parts:
            return _empty(self.columns)
        return pa.concat_tables(parts) if len(parts) > 1 else parts[0]

    def batches(self, size: int, skip: int = 0) -> Iterator[tuple[int, Any]]:
        """``(start, table)`` of at most ``size`` rows each, from row ``skip`` on, in order."""
        at = skip
        while at < self.num_rows:
            count = min(size, self.num_rows - at)
            yield at, self.read_range(at, count)
            at += count

    def ranges(self, size: int, skip: int = 0) -> Iterator[tuple[int, int]]:
        """``(start, count)`` of the batches :meth:`batches` gives (for workers that read their own)."""
        at = skip
        while at < self.num_rows:
            count = min(size, self.num_rows - at)
            yield at, count
            at += count


def _empty(columns: list[str]) -> Any:
    schema = grasp_schema()
    return require_pyarrow().schema([schema.field(c) for c in columns]).empty_table()


def _short(exc: BaseException) -> str:
    return " ".join(str(exc).split())[:200] or exc.__class__.__name__


def _check_columns(schema: Any, path: Path) -> list[str]:
    """The grasp columns the file has (types checked: castable to the grasp schema's)."""
    pa = require_pyarrow()
    want = grasp_schema()
    have = [c for c in COLUMNS if c in schema.names]
    for required in ("points", "normals", "dimension"):
        if required not in have:
            raise GraspInputError("file", f"{path}: no column {required!r} "
                                  "(quasigrasp batch --schema shows the columns)")
    if "external_wrench" not in have and not {"mass", "center_of_mass", "acceleration"} <= set(have):
        raise GraspInputError("file", f"{path}: no column 'external_wrench' (nor 'mass', 'center_of_mass' and "
                              "'acceleration')")
    for c in have:
        t = schema.field(c).type
        if not _castable(pa, t, want.field(c).type):
            raise GraspInputError("file", f"{path}: column {c!r} has type {t} (expected {want.field(c).type})")
    return have


def _castable(pa: Any, t: Any, want: Any) -> bool:
    types = pa.types
    if types.is_list(want) or types.is_large_list(want):
        return (types.is_list(t) or types.is_large_list(t) or types.is_fixed_size_list(t)) and _castable(
            pa, t.value_type, want.value_type)
    if types.is_floating(want):
        return types.is_floating(t) or types.is_integer(t) or types.is_null(t)
    if types.is_integer(want):
        return types.is_integer(t) or types.is_null(t)
    if types.is_string(want):
        return types.is_string(t) or types.is_large_string(t) or types.is_null(t)
    return False


def _column(table: Any, name: str) -> Any:
    """Column ``name`` as one array of the grasp schema's type (None when absent)."""
    if name not in table.column_names:
        return None
    pa = require_pyarrow()
    col = table.column(name)
    if isinstance(col, pa.ChunkedArray):  # one chunk (a row group, or a slice of one): as it is, not copied
        col = col.chunk(0) if col.num_chunks == 1 else col.combine_chunks()
    want = grasp_schema().field(name).type
    if col.type != want:
        col = col.cast(want)
    return col


class _Nested:
    """A list<list<double>> column as numpy: per row the contacts, per contact the numbers."""

    def __init__(self, col: Any, rows: int) -> None:
        if col is None:
            self.valid = np.zeros(rows, dtype=np.bool_)
            return
        self.valid = _valid(col)
        outer = col.offsets.to_numpy()
        self.n = np.diff(outer).astype(np.int64)
        inner = col.values
        inner_off = inner.offsets.to_numpy()
        self.values = inner.values.to_numpy(zero_copy_only=False)
        c0, c1 = int(outer[0]), int(outer[-1])
        lens = np.diff(inner_off)[c0:c1]
        cvalid = _valid(inner)[c0:c1]
        self.start = inner_off[np.minimum(outer[:-1], len(inner_off) - 1)].astype(np.int64)
        self.contact_row = np.repeat(np.arange(rows), self.n)
        self._lens, self._cvalid = lens, cvalid

    def ok(self, dim: np.ndarray) -> np.ndarray:
        """Rows (valid) whose every contact is a valid list of ``dim`` numbers, with one contact at least."""
        if not self.valid.any():
            return self.valid.copy()
        good = self._cvalid & (self._lens == dim[self.contact_row])
        bad = np.bincount(self.contact_row, weights=~good, minlength=len(self.valid)) if good.size else \
            np.zeros(len(self.valid))
        return self.valid & (self.n >= 1) & (bad == 0)


class _Flat:
    """A list<double> column as numpy."""

    def __init__(self, col: Any, rows: int) -> None:
        if col is None:
            self.valid = np.zeros(rows, dtype=np.bool_)
            return
        self.valid = _valid(col)
        off = col.offsets.to_numpy()
        self.n = np.diff(off).astype(np.int64)
        self.start = off[:-1].astype(np.int64)
        self.values = col.values.to_numpy(zero_copy_only=False)

    def gather(self, rows: np.ndarray, width: int) -> np.ndarray:
        idx = self.start[rows][:, None] + np.arange(width)[None, :]
        return self.values[idx].reshape(len(rows), width)


def _valid(arr: Any) -> np.ndarray:
    if arr.null_count == 0:
        return np.ones(len(arr), dtype=np.bool_)
    return arr.is_valid().to_numpy(zero_copy_only=False)


def _contact_numbers(col: _Nested, rows: np.ndarray, n: np.ndarray, dim: int) -> np.ndarray:
    """The numbers of the contacts of ``rows`` (``n`` contacts each, ``dim`` numbers per contact: rows
    checked by :meth:`_Nested.ok`), one contact per row (C, dim)."""
    per = n * dim
    total = int(per.sum())
    skip = np.repeat(col.start[rows] - (np.cumsum(per) - per), per)
    return col.values[skip + np.arange(total)].reshape(-1, dim)


def ragged_from_arrow(table: Any, start: int = 0) -> tuple[list[RaggedColumns], list[int]]:
    """``(groups, slow)``: the rows of ``table`` (a pyarrow Table or RecordBatch of the grasp schema)
    that are certainly valid, as :class:`~quasigrasp.files.grasp_columns.RaggedColumns` (one per
    dimension, indices ``start + row``), and the rows that are not, for :func:`row_to_dict` and
    ``grasp_from_dict`` (the checks of :mod:`~quasigrasp.files.grasp_columns`). Vectorised over the
    whole table: no Python object per number, nothing per group of rows. A group's ``grasp_dict(k)``
    is :func:`row_to_dict` of its row ``k``."""
    pa = require_pyarrow()
    if isinstance(table, pa.RecordBatch):
        table = pa.Table.from_batches([table])
    rows = table.num_rows
    if rows == 0:
        return [], []
    dim_col = _column(table, "dimension")
    dim = dim_col.to_numpy(zero_copy_only=False) if dim_col is not None else np.zeros(rows)
    dim = np.where(_valid(dim_col), dim, 0).astype(np.int64) if dim_col is not None else np.zeros(rows, np.int64)
    ok = (dim == 2) | (dim == 3)
    pts, nrm = _Nested(_column(table, "points"), rows), _Nested(_column(table, "normals"), rows)
    ok &= pts.ok(dim) & nrm.ok(dim)
    ok &= np.where(ok, pts.n if pts.valid.any() else 0, 0) == np.where(ok, nrm.n if nrm.valid.any() else 0, 0)
    hv = _Nested(_column(table, "hand_velocity"), rows)
    has_hv = hv.valid.copy()
    if has_hv.any():
        ok &= ~has_hv | (hv.ok(dim) & (hv.n == pts.n))
    nq = np.where(dim == 2, 3, 6)
    ext = _Flat(_column(table, "external_wrench"), rows)
    mass_col = _column(table, "mass")
    has_mass = _valid(mass_col) if mass_col is not None else np.zeros(rows, dtype=np.bool_)
    mass = mass_col.to_numpy(zero_copy_only=False) if mass_col is not None else np.zeros(rows)
    com, acc = _Flat(_column(table, "center_of_mass"), rows), _Flat(_column(table, "acceleration"), rows)
    inertia = _Flat(_column(table, "inertia"), rows)
    has_ext = ext.valid
    ok &= has_ext ^ has_mass
    ok &= ~has_ext | (np.where(has_ext, ext.n if has_ext.any() else 0, 0) == nq)
    grav = has_mass & ~has_ext
    if grav.any():
        ok &= ~grav | (com.valid & acc.valid)
        ok &= ~grav | ((np.where(com.valid, com.n if com.valid.any() else 0, -1) == dim)
                       & (np.where(acc.valid, acc.n if acc.valid.any() else 0, -1) == dim))
        # a row with a stray centre of mass or acceleration (no mass) is slow: the record says why
    ok &= ~(has_ext & (com.valid | acc.valid | inertia.valid))
    has_inertia = inertia.valid
    if has_inertia.any():
        ok &= ~has_inertia | (grav & (inertia.n == np.where(dim == 2, 1, 9)))
    error_col = _column(table, "error")
    if error_col is not None and error_col.null_count < rows:
        ok &= ~_valid(error_col)

    def grasp_dict(row: int) -> dict[str, Any]:
        return row_to_dict(table, row)

    groups: list[RaggedColumns] = []
    slow = np.flatnonzero(~ok).tolist()
    for d in (2, 3):
        r = np.flatnonzero(ok & (dim == d))
        if not r.size:
            continue
        n_q = 3 if d == 2 else 6
        n = pts.n[r]
        p, nv = _contact_numbers(pts, r, n, d), _contact_numbers(nrm, r, n, d)
        good_c = numbers_ok(p) & numbers_ok(nv) & normals_ok(nv[:, None, :])
        moving = has_hv[r]
        h = None
        if moving.any():
            h = np.zeros_like(p)
            on = np.repeat(moving, n)
            h[on] = _contact_numbers(hv, r[moving], n[moving], d)
            good_c &= numbers_ok(h)
        first = np.cumsum(n) - n
        good = np.logical_and.reduceat(good_c, first)
        weight = ~has_ext[r]
        wrench = np.zeros((r.size, n_q))
        m, cm, ac = np.zeros(r.size), np.zeros((r.size, d)), np.zeros((r.size, d))
        e = np.flatnonzero(~weight)
        if e.size:
            wrench[e] = ext.gather(r[e], n_q)
            good[e] &= numbers_ok(wrench[e])
        gi = np.flatnonzero(weight)
        if gi.size:
            rg = r[gi]
            m[gi] = mass[rg]
            cm[gi], ac[gi] = com.gather(rg, d), acc.gather(rg, d)
            good[gi] &= numbers_ok(m[gi][:, None]) & (m[gi] > 0.0) & numbers_ok(cm[gi]) & numbers_ok(ac[gi])
            ii = gi[has_inertia[rg]]
            if ii.size:
                raw = inertia.gather(r[ii], 1 if d == 2 else 9)
                fine = numbers_ok(raw)
                shaped = np.where(fine[:, None], raw, 1.0)
                good[ii] &= fine & inertia_ok(shaped[:, 0] if d == 2 else shaped.reshape(-1, 3, 3), d)
        if not good.all():
            slow.extend(r[~good].tolist())
            keep = np.repeat(good, n)
            p, nv, h = p[keep], nv[keep], None if h is None else h[keep]
            r, n, weight, wrench, m, cm, ac = r[good], n[good], weight[good], wrench[good], m[good], cm[good], ac[good]
            if not r.size:
                continue
            first = np.cumsum(n) - n

        def row_dict(k: int, r: np.ndarray = r) -> dict[str, Any]:
            return grasp_dict(int(r[k]))

        groups.append(RaggedColumns(d, (r + start).astype(np.int64), n.astype(np.int64), first.astype(np.int64), p,
                                    nv, h, weight, wrench, m, cm, ac, row_dict))
    slow.sort()
    return groups, slow


def row_to_dict(table: Any, row: int) -> dict[str, Any]:
    """Row ``row`` of a grasp table as the grasp-file record (for ``grasp_from_dict``); a row that
    has no such form (no points, fewer normals than points...) raises GraspInputError naming the column."""
    pa = require_pyarrow()
    if isinstance(table, pa.RecordBatch):
        table = pa.Table.from_batches([table])
    r = table.slice(row, 1).to_pylist()[0]
    if r.get("error") is not None:  # a record that could not be converted, with its error
        field, _, problem = str(r["error"]).partition(": ")
        raise GraspInputError(field, problem)
    d: dict[str, Any] = {}
    if r.get("dimension") is not None:
        d["dimension"] = r["dimension"]
    points, normals, hv = r.get("points"), r.get("normals"), r.get("hand_velocity")
    if points is None:
        raise GraspInputError("points", "is required")
    if normals is None:
        raise GraspInputError("normals", "is required")
    if len(normals) != len(points):
        raise GraspInputError("normals", f"expected {len(points)} normals (one per point), got {len(normals)}")
    if hv is not None and len(hv) != len(points):
        raise GraspInputError("hand_velocity", f"expected {len(points)} velocities (one per point), got {len(hv)}")
    contacts = []
    for i, (p, n) in enumerate(zip(points, normals, strict=True)):
        c: dict[str, Any] = {"point": p, "normal": n}
        if hv is not None:
            c["hand_velocity"] = hv[i]
        contacts.append(c)
    d["contacts"] = contacts
    if r.get("external_wrench") is not None:
        d["external_wrench"] = r["external_wrench"]
    gravity = {k: r[k] for k in ("mass", "center_of_mass", "acceleration", "inertia") if r.get(k) is not None}
    if gravity:
        inertia = gravity.get("inertia")
        if isinstance(inertia, list):
            if len(inertia) == 1:
                gravity["inertia"] = inertia[0]
            elif len(inertia) == 9:
                gravity["inertia"] = [inertia[0:3], inertia[3:6], inertia[6:9]]
        d["gravity"] = gravity
    if r.get("name") is not None:
        d["name"] = r["name"]
    return d
