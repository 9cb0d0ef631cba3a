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
# The GPT-2 (feature `lm`): libtorch and Hugging Face transformers (the reference) in .venv.
bash scripts/setup_transformers.sh
(. scripts/env.sh && cargo clippy --all-targets --features lm -- -D warnings && cargo test --features lm --no-fail-fast)
