"""The paper's timing experiment as a script: ``python benchmarks/paper_timing.py [--quick]``.

Same as ``quasigrasp bench``; prints the table, writes ``benchmarks/paper_timing.png`` and
``benchmarks/paper_timing.json``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from quasigrasp.cli import main

if __name__ == "__main__":
    here = Path(__file__).resolve().parent
    args = ["bench", "--plot", str(here / "paper_timing.png"), "--json", str(here / "paper_timing.json")]
    sys.exit(main(args + sys.argv[1:]))
