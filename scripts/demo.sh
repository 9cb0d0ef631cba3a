#!/usr/bin/env bash
# The README's main command: plans a household request end to end in the kitchen the
# project ships (domains/household/scenes/), no network needed after set-up. The planner
# reads the request's goal itself and checks its plan against it.
#
#   bash scripts/demo.sh ["REQUEST" [MODEL]]
#
# MODEL is a model folder, by default the shipped models/gpt2-graph (roblm is then built
# with the `lm` feature; libtorch is set up in .venv if it is missing), `rules` (the
# rule-based proposer, no libtorch), or `auto`: a shipped GPT-2 model when libtorch is
# already in .venv, else `rules`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
default_request="Put a washed apple on the table."
request="${1:-$default_request}"
model="${2:-models/gpt2-graph}"
scene="domains/household/scenes/demo/pick_clean_then_place_in_recep-Apple-None-DiningTable-90/trial_demo_kitchen/traj_data.json"
layouts="domains/household/scenes/layouts"
out="target/demo"
mkdir -p "$out"

if [ "$model" = "auto" ]; then
    model="rules"
    if [ -x .venv/bin/python ] && .venv/bin/python -c "import torch" >/dev/null 2>&1; then
        for m in models/gpt2-graph models/gpt2-none; do
            if [ -f "$m/model.safetensors" ]; then
                model="$m"
                break
            fi
        done
    fi
fi

if [ "$model" = "rules" ]; then
    cargo build --release --bin roblm
    context=(--context graph)
else
    bash scripts/setup_libtorch.sh
    # shellcheck source=/dev/null
    . scripts/env.sh
    cargo build --release --features lm --bin roblm
    context=()
fi
roblm=./target/release/roblm
echo "== the demo kitchen as a PDDL problem: $out/kitchen.pddl"
"$roblm" alfred convert "$scene" --layouts "$layouts" --out "$out/kitchen.pddl"
echo "== roblm plan: \"$request\" with $model"
set +e
"$roblm" plan --model "$model" --traj "$scene" --layouts "$layouts" --goal "$request" "${context[@]}"
code=$?
set -e
echo "== the same plan as robot actions (--json)"
"$roblm" plan --model "$model" --traj "$scene" --layouts "$layouts" --goal "$request" "${context[@]}" --json || true
exit "$code"
