#!/usr/bin/env bash
# The tests: set up (if needed), lint, then the test suite (unit tests and doctests) twice:
# with numba (the compiled core) and with numba hidden (the same core interpreted on HiGHS,
# what an install without numba runs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
.venv/bin/ruff check src tests benchmarks
# fill the compiled core's on-disk cache once, here, rather than in every pytest worker at once
.venv/bin/python -c "from quasigrasp.core.jit import HAVE_NUMBA, activate; HAVE_NUMBA and activate()"
.venv/bin/python -m pytest -n 2 "$@"
QUASIGRASP_DISABLE_NUMBA=1 .venv/bin/python -m pytest -n 2 "$@"
