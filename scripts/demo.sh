#!/usr/bin/env bash
# The README's main command: plans a household request end to end with a shipped model
# on the kitchen the project ships (domains/household/scenes/), no network needed after
# set-up. On a fresh machine it first sets up libtorch (scripts/setup_libtorch.sh) and
# builds roblm with the `lm` feature.
#
#   bash scripts/demo.sh ["REQUEST" [MODEL_DIR]]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
request="${1:-Put a washed apple on the table.}"
model="${2:-models/roblm-graph}"
scene="domains/household/scenes/demo/pick_clean_then_place_in_recep-Apple-None-DiningTable-90/trial_demo_kitchen/traj_data.json"
layouts="domains/household/scenes/layouts"

bash scripts/setup_libtorch.sh
# shellcheck source=/dev/null
. scripts/env.sh
cargo build --release --features lm --bin roblm
echo "== roblm plan: \"$request\" with $model in the demo kitchen"
set +e
./target/release/roblm plan --model "$model" --traj "$scene" --layouts "$layouts" --goal "$request"
code=$?
set -e
echo "== the same plan as robot actions (--json)"
./target/release/roblm plan --model "$model" --traj "$scene" --layouts "$layouts" --goal "$request" --json || true
exit "$code"
