"""Batch analysis: many grasps in one call, a bad record never losing the good ones.

``analyze_records(records)`` takes parsed grasp dictionaries (the grasp-file form) and
yields one result dictionary per record, in order: ``{"index": i, "ok": true, ...analysis}``
or ``{"index": i, "ok": false, "error": "field: problem"}``.

>>> out = list(analyze_records([{"wrench_matrix": [[1], [0], [0]], "external_wrench": [0, 0, 0]},
...                             {"dimension": 5, "contacts": []}]))
>>> [(r["index"], r["ok"]) for r in out], out[1]["error"]
([(0, True), (1, False)], 'dimension: expected 2 (planar) or 3 (spatial), got 5')
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from typing import Any, TextIO

import numpy as np

from .analysis import analyze
from .io import grasp_from_dict
from .validation import GraspInputError

__all__ = ["analyze_records", "read_json_lines"]


def read_json_lines(stream: TextIO) -> Iterator[tuple[int, Any]]:
    """(line number, parsed object or GraspInputError) for each non-blank line."""
    for lineno, line in enumerate(stream, start=1):
        text = line.strip()
        if not text:
            continue
        try:
            yield lineno, json.loads(text, parse_constant=_reject)
        except GraspInputError as exc:
            yield lineno, exc
        except json.JSONDecodeError as exc:
            yield lineno, GraspInputError("line", f"{lineno}: malformed JSON at column {exc.colno}: {exc.msg}")


def _reject(name: str) -> float:
    raise GraspInputError("line", f"non-finite number {name} is not allowed")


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
        except (RuntimeError, ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            # a numerical failure on one record must not lose the others: report it
            yield {"index": index, "ok": False, "error": f"internal: {exc.__class__.__name__}: {exc}"}
            continue
        out = {"index": index, "ok": True}
        if isinstance(record, dict) and isinstance(record.get("name"), str):
            out["name"] = record["name"]
        if sections:
            result = {k: v for k, v in result.items() if k in sections or k in ("n_q", "n_c")}
        out.update(result)
        yield out
