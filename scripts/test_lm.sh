#!/usr/bin/env bash
# The GPT-2 test suite (feature `lm`): sets up libtorch and Hugging Face transformers
# (the reference) in .venv, then lints and tests with the feature on.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup_venv.sh
bash scripts/setup_transformers.sh
# shellcheck source=/dev/null
. scripts/env.sh
cargo clippy --all-targets --features lm -- -D warnings
cargo test --features lm --no-fail-fast
