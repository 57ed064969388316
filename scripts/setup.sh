#!/usr/bin/env bash
# Create .venv (if missing) and install quasigrasp into it with the given extras.
# Usage: scripts/setup.sh [extras]   e.g. scripts/setup.sh all   or   scripts/setup.sh test
set -euo pipefail
cd "$(dirname "$0")/.."
extras="${1:-all}"
PY="${PYTHON:-}"
if [ -z "$PY" ]; then
  for cand in python3.11 python3 python; do
    if command -v "$cand" >/dev/null 2>&1; then PY="$cand"; break; fi
  done
fi
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
stamp=".venv/.quasigrasp-installed-$extras"
want="$(cat pyproject.toml | sha256sum | cut -c1-16)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  .venv/bin/python -m pip install -q --disable-pip-version-check --upgrade pip >/dev/null
  .venv/bin/python -m pip install -q --disable-pip-version-check -e ".[$extras]"
  echo "$want" > "$stamp"
fi
# test set-ups only: the exact-mode tests (tests/exact) compare with cddlib's GMP rational LP,
# pycddlib, which builds against Debian's libcdd-dev and libgmp-dev; optional (those tests skip
# without it) and kept out of the package's dependencies
if [ "$extras" = "test" ] && ! .venv/bin/python -c "import cdd.gmp" >/dev/null 2>&1; then
  if command -v apt-get >/dev/null 2>&1 && ! dpkg -s libcdd-dev libgmp-dev >/dev/null 2>&1; then
    SUDO=""
    if [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null 2>&1; then SUDO="sudo"; fi
    { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq libcdd-dev libgmp-dev; } >/dev/null 2>&1 || true
  fi
  .venv/bin/python -m pip install -q --disable-pip-version-check pycddlib >/dev/null 2>&1 \
    || echo "setup: pycddlib not installed; the cddlib comparisons of tests/exact will be skipped" >&2
fi
