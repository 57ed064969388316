"""Shared set-up of the exact-mode tests: their helper module (``_exact_helpers``: the cddlib
reference, skipped where pycddlib is not installed, and random grasps) is importable."""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))
