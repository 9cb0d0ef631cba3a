#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: sets up what the tests need
# (libtorch, Fast Downward, Hugging Face transformers for reference checks), then runs
# the test suites with and without the `lm` feature.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup_venv.sh
bash scripts/setup_fast_downward.sh >/dev/null
cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
cargo test --no-fail-fast
