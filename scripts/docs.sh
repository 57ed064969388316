#!/usr/bin/env bash
# The documentation site: set up (if needed), then build it with mkdocs in strict mode (every
# warning, a broken link or a docstring mkdocstrings cannot render, fails the build) into site/.
# The examples on the pages are run by the tests (tests/docs), not here.
# Usage: scripts/docs.sh [mkdocs build options]   e.g. scripts/docs.sh --site-dir /tmp/site
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh docs
exec .venv/bin/mkdocs build --strict "$@"
