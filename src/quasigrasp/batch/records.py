"""Batch analysis: many grasps in one call, a bad record never losing the good ones.

Batch files are read by :mod:`quasigrasp.files.batch_records` (a record that does not parse
is a :class:`~quasigrasp.validation.GraspInputError` in its place, reported here as an error
record).

``analyze_records(records)`` takes parsed grasp dictionaries (the grasp-file form) and
yields one result dictionary per record, in order: ``{"index": i, "ok": true, ...analysis}``
or ``{"index": i, "ok": false, "error": "field: problem"}``.

>>> out = list(analyze_records([{"wrench_matrix": [[1], [0], [0]], "external_wrench": [0, 0, 0]},
...                             {"dimension": 5, "contacts": []}]))
>>> [(r["index"], r["ok"]) for r in out], out[1]["error"]
([(0, True), (1, False)], 'dimension: expected 2 (planar) or 3 (spatial), got 5')
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np

from . import batch_kernels as bk
from .analysis import analyze
from .files.grasp_file import grasp_from_dict
from .motion import predict_motion
from .validation import GraspInputError

__all__ = ["analyze_records", "analyze_records_fast"]


def analyze_records(records: Iterable[Any], engine: str = "highs", sections: tuple[str, ...] = ()) -> Iterator[dict]:
    """Analyse each record; errors become records with ``ok: false`` (never raised)."""
    for index, record in enumerate(records):
        if isinstance(record, GraspInputError):
            yield {"index": index, "ok": False, "error": str(record)}
            continue
        try:
            grasp = grasp_from_dict(record)
            result = analyze(grasp, engine=engine).to_dict()
        except GraspInputError as exc:
            yield {"index": index, "ok": False, "error": str(exc)}
            continue
        except Exception as exc:  # one record's failure must not lose the others: report it
            yield {"index": index, "ok": False, "error": f"internal: {exc.__class__.__name__}: {exc}"}
            continue
        out = {"index": index, "ok": True}
        if isinstance(record, dict) and isinstance(record.get("name"), str):
            out["name"] = record["name"]
        if sections:
            result = {k: v for k, v in result.items() if k in sections or k in ("n_q", "n_c")}
        out.update(result)
        yield out


def analyze_records_fast(records: Iterable[Any], sections: tuple[str, ...] = ()) -> list[dict]:
    """The core keys (closure and motion) for every record, through the compiled batch kernels.

    Records are parsed (bad ones become ``ok: false`` records), grouped by shape (n_q, n_c)
    and analysed one group per call of :func:`~quasigrasp.batch_kernels.predict_motion_batch`,
    :func:`~quasigrasp.batch_kernels.form_closure_batch` and
    :func:`~quasigrasp.batch_kernels.strong_force_closure_batch`, each grasp normalised exactly
    as :meth:`~quasigrasp.grasp.Grasp.normalized` does. Indeterminate grasps that know their
    inertia are re-run through :func:`~quasigrasp.predict_motion` for the least kinetic energy
    tie-break. Each result: ``form_closure`` (form_closure, measure), ``strong_force_closure``
    (strong_force_closure, objective), ``closure`` and ``motion`` (status, object_velocity,
    contact_forces, contact_modes), in input order.
    """
    out: list[dict | None] = []
    groups: dict[tuple[int, int], list[tuple[int, Any]]] = {}
    for index, record in enumerate(records):
        if isinstance(record, GraspInputError):
            out.append({"index": index, "ok": False, "error": str(record)})
            continue
        try:
            grasp = grasp_from_dict(record)
        except GraspInputError as exc:
            out.append({"index": index, "ok": False, "error": str(exc)})
            continue
        except Exception as exc:  # never lose the other records
            out.append({"index": index, "ok": False, "error": f"internal: {exc.__class__.__name__}: {exc}"})
            continue
        out.append(None)
        groups.setdefault((grasp.n_q, grasp.n_c), []).append((index, grasp))
    for items in groups.values():
        try:
            _fast_group(items, sections, out)
        except Exception:  # a failing group falls back to the full analysis, record by record
            for index, grasp in items:
                try:
                    full = analyze(grasp).to_dict()
                    keep = ("form_closure", "strong_force_closure", "closure", "motion")
                    result = {"index": index, "ok": True, "n_q": grasp.n_q, "n_c": grasp.n_c,
                              **{k: full[k] for k in keep}, "engine": "highs"}
                    if sections:
                        result = {key: v for key, v in result.items()
                                  if key in sections or key in ("index", "ok", "n_q", "n_c", "engine")}
                    out[index] = result
                except Exception as exc:
                    out[index] = {"index": index, "ok": False, "error": f"internal: {exc.__class__.__name__}: {exc}"}
    return [r for r in out if r is not None]


def _fast_group(items: list[tuple[int, Any]], sections: tuple[str, ...], out: list[dict | None]) -> None:
    """One shape group of :func:`analyze_records_fast`, written into ``out``."""
    grasps = [g for _, g in items]
    arrays = [g.centered_arrays() for g in grasps]  # moments about each grasp's centre
    w = np.stack([a[0] for a in arrays])
    gx = np.stack([a[1] for a in arrays])
    b = np.stack([a[2] for a in arrays])
    length = np.array([g.normalized().length_scale for g in grasps])
    motion = bk.predict_motion_batch(w, gx, b, length_scale=length)
    fc, d = bk.form_closure_batch(w, length_scale=length)
    sfc, objective = bk.strong_force_closure_batch(w, gx, length_scale=length)
    names = motion.status_names()
    for k, (index, grasp) in enumerate(items):
        status = names[k]
        q = arrays[k][4].T @ motion.object_velocity[k]  # the twist about the grasp's reference point
        c = motion.contact_forces[k]
        modes = ["maintained" if m else "breaking" for m in motion.maintained[k]]
        ok_motion = status in ("first_order_stable", "indeterminate")
        if status == "indeterminate":  # the tie-break (least norm about the reference point, or KE)
            ref = predict_motion(grasp)
            q, c, modes = ref.object_velocity, ref.contact_forces, list(ref.contact_modes or ())
        result = {
            "index": index, "ok": True, "n_q": grasp.n_q, "n_c": grasp.n_c,
            "form_closure": {"form_closure": bool(fc[k]), "measure": float(d[k])},
            "strong_force_closure": {"strong_force_closure": bool(sfc[k]),
                                     "objective": None if not np.isfinite(objective[k]) else float(objective[k])},
            "closure": "form" if fc[k] else ("strong_force" if sfc[k] else "force"),
            "motion": {"status": status,
                       "object_velocity": np.asarray(q).tolist() if ok_motion else None,
                       "contact_forces": np.asarray(c).tolist() if ok_motion else None,
                       "contact_modes": modes if ok_motion else None},
            "engine": "fast",
        }
        if sections:
            result = {key: v for key, v in result.items()
                      if key in sections or key in ("index", "ok", "n_q", "n_c", "engine")}
        out[index] = result
