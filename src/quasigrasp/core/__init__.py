"""The analysis core: each piece of the paper's mathematics written once, on plain arrays.

The per-grasp functions (:func:`quasigrasp.predict_motion`, :func:`quasigrasp.form_closure`,
:func:`quasigrasp.strong_force_closure`) and the batch kernels
(:mod:`quasigrasp.batch_kernels`) are thin layers over these functions. They run compiled by
numba or interpreted with HiGHS (:mod:`.jit`); the answers are the same.

* :mod:`.jit` - how the core runs (compiled or interpreted), its on-disk cache;
* :mod:`.linalg` - rank, null spaces, least squares, NNLS, least-distance and least-norm points;
* :mod:`.lp` - the one LP call of the core, its workspace and status codes;
* :mod:`.motion` - the force formulation (15), tight and positive contacts, the uniqueness
  cone, the largest dual support, the certificates, the motion status (Theorems 2, 4, 5);
* :mod:`.closure` - form closure (25)–(28), the squeezable contacts, Theorem 3, LP (37).
"""

from __future__ import annotations

import numpy as np

__all__ = ["warm_up"]


def warm_up() -> None:
    """Compile (or load from the cache) the core by running each entry point on a tiny grasp (or
    LP): the motion and closure entry points, the batch normalisation and the fast LP engine's
    kernels, so that a cold cache is filled in one go, not lazily in front of a user."""
    import importlib

    for name in ("motion", "closure", "scaling"):
        importlib.import_module(f"{__name__}.{name}").warm_up()
    importlib.import_module("quasigrasp.lp._simplex").warm_up()
    linalg = importlib.import_module(f"{__name__}.linalg")
    linalg.zero_force_column(np.ones((1, 3, 1)), 2)  # the batch kernels' input check
