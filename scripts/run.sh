#!/usr/bin/env bash
# The main job: set up (if needed) and reproduce the paper (`quasigrasp paper`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh all
exec .venv/bin/quasigrasp paper "$@"
