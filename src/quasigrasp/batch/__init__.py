"""Batch analysis: many grasps in one call, a bad record never losing the good ones.

* :func:`analyze_records` and :func:`analyze_records_fast` (:mod:`.records`): parsed grasp
  dictionaries in memory, the full analysis or the compiled kernels' core keys;
* :func:`analyze_file` (:mod:`.run`): a whole file (JSON lines, a JSON list, Parquet), streamed a
  chunk at a time, into JSON lines or Parquet, resumable, on local processes or a Dask cluster
  (``quasigrasp batch``); :func:`convert_file` writes a JSON batch as Parquet;
* :func:`analyze_partition`: one pandas or pyarrow partition, for Dask dataframes.

Batch files are read by :mod:`quasigrasp.files.batch_records` and
:mod:`quasigrasp.files.parquet` (a record that does not parse is a
:class:`~quasigrasp.validation.GraspInputError` in its place, reported here as an error record).

>>> out = list(analyze_records([{"wrench_matrix": [[1], [0], [0]], "external_wrench": [0, 0, 0]},
...                             {"dimension": 5, "contacts": []}]))
>>> [(r["index"], r["ok"]) for r in out], out[1]["error"]
([(0, True), (1, False)], 'dimension: expected 2 (planar) or 3 (spatial), got 5')
"""

from __future__ import annotations

from .records import analyze_columns, analyze_records, analyze_records_fast
from .run import DEFAULT_CHUNK, BatchSummary, analyze_file, analyze_partition, convert_file, result_meta

__all__ = ["DEFAULT_CHUNK", "BatchSummary", "analyze_columns", "analyze_file", "analyze_partition",
           "analyze_records", "analyze_records_fast", "convert_file", "result_meta"]
