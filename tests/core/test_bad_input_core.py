"""Bad input to what the core's layers added: the error names the field."""

from __future__ import annotations

import numpy as np
import pytest

import quasigrasp as qg
from quasigrasp import batch_kernels as bk

W = np.array([[[0.0, 0.0], [1.0, 1.0], [1.0, -1.0]]])
G = np.array([[0.0, -1.0, 0.0]])
B = np.zeros((1, 2))


@pytest.mark.parametrize(("mass", "problem"), [
    (np.eye(3)[None, :2], "expected shape (1, 3, 3)"),
    (-np.eye(3)[None], "positive definite"),
    (np.full((1, 3, 3), np.nan), "non-finite"),
])
def test_batch_mass_matrix_is_checked(mass: np.ndarray, problem: str) -> None:
    with pytest.raises(qg.GraspInputError, match=r"^mass_matrix: .*" + problem.replace("(", r"\(").replace(")", r"\)")):
        bk.predict_motion_batch(W, G, B, mass_matrix=mass)


@pytest.mark.parametrize("call", [
    lambda e: qg.predict_motion(qg.Grasp.from_matrices(W[0], G[0]), engine=e),
    lambda e: qg.form_closure(qg.Grasp.from_matrices(W[0], G[0]), engine=e),
    lambda e: qg.strong_force_closure(qg.Grasp.from_matrices(W[0], G[0]), engine=e),
    lambda e: bk.predict_motion_batch(W, G, B, engine=e),
    lambda e: bk.form_closure_batch(W, engine=e),
])
def test_unknown_engine_is_named(call: object) -> None:
    with pytest.raises(qg.GraspInputError, match=r"^engine: expected one of auto, fast, highs, got 'gpu'"):
        call("gpu")  # type: ignore[operator]
