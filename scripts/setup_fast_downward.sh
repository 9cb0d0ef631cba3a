#!/usr/bin/env bash
# Installs Fast Downward (the PyPI package `up-fast-downward`, which ships the `downward`
# search binary and the `fast-downward.py` driver) into the project venv `.venv`
# (idempotent). Prints the driver's path; `FastDownward::discover()` finds it there.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup_venv.sh"
python="$root/.venv/bin/python"
locate='import importlib.util, pathlib
spec = importlib.util.find_spec("up_fast_downward")
if spec is None or not spec.submodule_search_locations:
    raise SystemExit(1)
print(pathlib.Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py")'
if ! driver="$("$python" -c "$locate" 2>/dev/null)" || [ ! -f "$driver" ]; then
    "$python" -m pip install --quiet "up-fast-downward>=1.0,<2"
    driver="$("$python" -c "$locate")"
fi
echo "$driver"
