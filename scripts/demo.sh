#!/usr/bin/env bash
# The README's main command: plans a household request end to end in the kitchen the
# project ships (domains/household/scenes/), no network needed after set-up.
#
#   bash scripts/demo.sh ["REQUEST" [MODEL]]
#
# MODEL is `rules` (the rule-based proposer, default: no libtorch needed) or a model
# folder such as models/gpt2-none (then libtorch is set up and roblm is built with the
# `lm` feature).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
request="${1:-Put a washed apple on the table.}"
model="${2:-rules}"
scene="domains/household/scenes/demo/pick_clean_then_place_in_recep-Apple-None-DiningTable-90/trial_demo_kitchen/traj_data.json"
layouts="domains/household/scenes/layouts"
domain="domains/household/domain.pddl"
out="target/demo"
mkdir -p "$out"

if [ "$model" = "rules" ]; then
    cargo build --release --bin roblm
else
    bash scripts/setup_libtorch.sh
    # shellcheck source=/dev/null
    . scripts/env.sh
    cargo build --release --features lm --bin roblm
fi
roblm=./target/release/roblm
echo "== the demo kitchen as a PDDL problem"
"$roblm" alfred convert "$scene" --layouts "$layouts" --out "$out/kitchen.pddl"
echo "== roblm plan: \"$request\" with $model"
set +e
"$roblm" plan --model "$model" --domain "$domain" --problem "$out/kitchen.pddl" --goal "$request"
code=$?
set -e
echo "== the same plan as robot actions (--json)"
"$roblm" plan --model "$model" --domain "$domain" --problem "$out/kitchen.pddl" --goal "$request" --json || true
exit "$code"
