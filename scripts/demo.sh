#!/usr/bin/env bash
# The README's main command: plans a household request end to end in the kitchen the
# project ships (domains/household/scenes/kitchen.json, a scene JSON written by hand),
# no network needed after set-up. The planner reads the request's goal itself and
# checks its plan against it.
#
#   bash scripts/demo.sh ["REQUEST" [MODEL]]
#
# MODEL is a model folder, by default the shipped models/gpt2-graph (roblm is then built
# with the `lm` feature; libtorch is set up in .venv if it is missing, and the sentence
# encoder of the shipped goal reader in target/), `rules` (the
# rule-based proposer, no libtorch), or `auto`: a shipped GPT-2 model when libtorch is
# already in .venv, else `rules`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
default_request="Put a washed apple on the table."
request="${1:-$default_request}"
model="${2:-models/gpt2-graph}"
scene="domains/household/scenes/kitchen.json"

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
    reader=()
else
    bash scripts/setup_libtorch.sh
    # shellcheck source=/dev/null
    . scripts/env.sh
    cargo build --release --features lm --bins
    context=()
    # The goal reader the model folder names (the shipped models: models/goal-reader,
    # heads on the all-MiniLM-L6-v2 sentence encoder, which set-up unpacks into
    # target/) re-ranks the model's candidates.
    encoder="$(bash scripts/setup_sentence_encoder.sh)"
    reader=(--sentence-encoder "$encoder")
fi
roblm=./target/release/roblm
echo "== roblm plan in $scene: \"$request\" with $model"
set +e
"$roblm" plan --model "$model" --scene "$scene" --goal "$request" "${context[@]}" "${reader[@]}"
code=$?
set -e
echo "== the same plan in the scene's names (--json)"
"$roblm" plan --model "$model" --scene "$scene" --goal "$request" "${context[@]}" "${reader[@]}" --json || true
exit "$code"
