#!/usr/bin/env bash
# Runs the project's tests on a fresh machine: sets up what they need (Fast Downward in
# .venv), checks formatting and lints, and runs the test suites.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup_venv.sh
bash scripts/setup_fast_downward.sh >/dev/null
cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
cargo test --no-fail-fast
# The GPT-2 suite (feature `lm`, libtorch) runs with ROBLM_TEST_LM=1 (or directly:
# bash scripts/test_lm.sh).
if [ "${ROBLM_TEST_LM:-0}" = "1" ]; then
    bash scripts/test_lm.sh
fi
