#!/usr/bin/env bash
# Creates the project-local Python environment `.venv` (idempotent).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -x "$root/.venv/bin/python" ]; then
    python3 -m venv "$root/.venv"
    "$root/.venv/bin/python" -m pip install --quiet --upgrade pip
fi
