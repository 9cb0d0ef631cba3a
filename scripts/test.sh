#!/usr/bin/env bash
# Runs the project's tests on a fresh machine: sets up what they need (Fast Downward,
# libtorch and transformers in .venv), checks formatting and lints, and runs the test
# suites, the GPT-2 one (feature `lm`) included.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup_venv.sh
bash scripts/setup_fast_downward.sh >/dev/null
cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
cargo test --no-fail-fast
# The GPT-2 suite: feature `lm`, with libtorch and `transformers` set up in .venv.
bash scripts/test_lm.sh
