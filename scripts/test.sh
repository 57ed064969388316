#!/usr/bin/env bash
# The tests: set up (if needed), lint, then the test suite (unit tests and doctests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh test
.venv/bin/ruff check src tests benchmarks
.venv/bin/python -m pytest -n 2 "$@"
