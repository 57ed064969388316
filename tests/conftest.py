"""Test set-up: the tests' own helper modules (``_gen``, ``_random_grasps``) are importable.

pytest runs with ``--import-mode=importlib`` and the test folders are not packages, so the
folders that hold shared helpers go on ``sys.path`` here, once.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
for folder in (HERE / "motion", HERE / "closure"):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))


def pytest_configure(config):  # type: ignore[no-untyped-def]
    config.addinivalue_line("markers", "regression(reason): a bug found in review and fixed; the test guards it")
