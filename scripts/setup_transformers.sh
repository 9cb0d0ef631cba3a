#!/usr/bin/env bash
# Installs Hugging Face `transformers` into the project venv `.venv` (idempotent): the
# reference the GPT-2 tests compare against. Needs torch there (scripts/setup_libtorch.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup_libtorch.sh"
py="$root/.venv/bin/python"
if ! "$py" -c "import transformers" 2>/dev/null; then
    echo "setup_transformers: installing transformers into .venv" >&2
    "$py" -m pip install --quiet "transformers>=4.46,<6"
fi
