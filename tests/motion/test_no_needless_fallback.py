"""An answer of the compiled motion core is never mistaken for numerical trouble.

The motion core's status 3 (infeasible) has the same number as the simplex's iteration limit;
before ``run_core`` took the caller's trouble codes, every infeasible grasp was solved twice,
the second time on HiGHS.
"""

from __future__ import annotations

import numpy as np
import pytest

import quasigrasp as qg
import quasigrasp.core.jit as jit_module
from quasigrasp.core.jit import HAVE_NUMBA


@pytest.mark.skipif(not HAVE_NUMBA, reason="the compiled engine needs numba")
def test_infeasible_grasp_is_not_rerun_on_highs(monkeypatch: pytest.MonkeyPatch) -> None:
    # a box pressed from both sides by fingers moving towards each other: kinematically infeasible
    g = qg.Grasp.planar([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], external_wrench=[0, -1, 0],
                        hand_normal_velocity=[1.0, 1.0])
    calls: list[str] = []
    original = jit_module.interpreted

    def spy(func, *args, **kwargs):  # type: ignore[no-untyped-def]
        calls.append(func.__name__)
        return original(func, *args, **kwargs)

    monkeypatch.setattr(jit_module, "interpreted", spy)
    result = qg.predict_motion(g, engine="fast")
    assert result.status is qg.MotionStatus.INFEASIBLE
    assert "motion_single" not in calls
    assert result.crushing_intensities is not None and np.all(result.crushing_intensities >= 0)
