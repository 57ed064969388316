"""The reproduction's results follow the one result convention: records whose JSON keys are
their field names (``quasigrasp study --json``, ``quasigrasp bench --json``)."""

from __future__ import annotations

import dataclasses
import json
import math

from quasigrasp.reproduction.experiment import ExperimentResult, ExperimentRow
from quasigrasp.reproduction.study import PAPER_INDETERMINATE_FRACTION, StudyResult
from quasigrasp.results import Record


def _keys(record: Record) -> list[str]:
    return [f.name for f in dataclasses.fields(record) if f.metadata.get("json", True)]  # type: ignore[arg-type]


def _row(n_c: int) -> ExperimentRow:
    return ExperimentRow(n_c=n_c, count=10, fast=1e-6, fast_all_cores=5e-7, reference=1e-4, classical=2e-5,
                         classical_square=1e-5, naive=3e-4, form_fast=1e-6, form_naive=2e-4, strong_fast=2e-6,
                         strong_naive=4e-4, statuses={"unstable": 7, "indeterminate": 3},
                         samples={"reference": 2, "classical": 10}, agree_classical=(10, 10),
                         agree_reference=(2, 2), agree_naive=(9, 10))


def test_experiment_to_dict_keys_are_the_field_names() -> None:
    result = ExperimentResult((_row(3), _row(4)), 1e-5, 6e-6, 20, 0.01, 1.1, None, 1992, True, ("a note",))
    assert isinstance(result, Record) and isinstance(result.rows[0], Record)
    d = result.to_dict()
    assert list(d) == _keys(result) == ["rows", "total_fast_one_core", "total_fast_all_cores", "total_grasps",
                                        "slope_us_per_contact", "loglog_slope", "analyze_seconds", "seed", "quick",
                                        "notes"]
    assert list(d["rows"][0]) == _keys(result.rows[0])
    assert d["rows"][1]["n_c"] == 4 and d["rows"][0]["agree_naive"] == [9, 10]
    assert d["rows"][0]["statuses"] == {"unstable": 7, "indeterminate": 3}
    assert d["notes"] == ["a note"] and d["analyze_seconds"] is None
    assert json.loads(json.dumps(d, allow_nan=False)) == d


def test_experiment_unmeasured_numbers_read_null() -> None:
    one = ExperimentResult((_row(3),), 1e-5, 6e-6, 10, math.nan, math.nan, None, 1, True)
    d = one.to_dict()
    assert d["slope_us_per_contact"] is None and d["loglog_slope"] is None  # strict JSON: no NaN
    json.dumps(d, allow_nan=False)


def test_study_to_dict_keys_are_the_field_names() -> None:
    r = StudyResult(2, 3, 0, "draw", 0.25, 8, {"indeterminate": 2, "first_order_stable": 6}, {"completed": 2}, 2, 1,
                    {"unresolved": 1, "higher_order_stable": 1}, 0, 1, 1.5)
    assert isinstance(r, Record)
    d = r.to_dict()
    assert list(d) == _keys(r) == [
        "n_objects", "n_steps", "seed", "draw", "max_tilt", "total_steps", "status_counts", "outcome_counts",
        "indeterminate_steps", "resolved_steps", "resolution_counts", "indeterminate_few_contacts",
        "runs_with_indeterminate", "elapsed_seconds", "fraction_indeterminate", "paper_fraction"]
    assert d["fraction_indeterminate"] == r.fraction_indeterminate == 0.25
    assert d["paper_fraction"] == r.paper_fraction == PAPER_INDETERMINATE_FRACTION
    assert StudyResult(1, 1, 0, "", 0.0, 0, {}, {}, 0, 0, {}, 0, 0).fraction_indeterminate == 0.0
