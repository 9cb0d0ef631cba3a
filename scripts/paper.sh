#!/usr/bin/env bash
# The RobLM paper's experiments, each a `roblm eval` run, on ALFRED valid_seen and on the
# train trajectories training holds out; then `roblm paper` writes the tables and figures.
#
#   scripts/paper.sh [--quick] [--only fig5,table3,table4,fig6] [--splits valid_seen,train-held-out]
#                    [--runs DIR] [--out DIR] [--fresh]
#
# Figure 5 compares the four contexts, greedy as the paper decodes, on the shipped graph
# model's schedule (sixteen epochs: target/models/paper-{none,scene,full}-16 and the shipped
# models/gpt2-graph) and on a two-epoch one (fig5short: target/models/paper-{none,scene,
# graph,full}); docs/paper/README.md has the commands that train them. Table 2 comes from
# the first set's runs and Table 4's Fast Downward run; Table 3 decodes the shipped model
# with beams and samplings; Table 4 times Fast Downward, the language model and the pipeline on the same samples
# one after another; Figure 6 gives each request its first step instruction.
#
# A report already in the run folder is kept (rerun with --fresh to redo everything), so
# an interrupted run resumes. --quick runs every experiment on one trajectory per split
# with the shipped models (a few minutes; part of the tests) into target/paper-quick.
# ROBLM names the binary (default: target/release/roblm, built with `lm`, with its
# roblm-lm, if either is missing).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

quick=0
only="fig5,table3,table4,fig6"
splits="valid_seen,train-held-out"
runs=""
out=""
fresh=0
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) quick=1 ;;
        --only) only="$2"; shift ;;
        --splits) splits="$2"; shift ;;
        --runs) runs="$2"; shift ;;
        --out) out="$2"; shift ;;
        --fresh) fresh=1 ;;
        -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
        *) echo "paper.sh: unknown option $1" >&2; exit 2 ;;
    esac
    shift
done
if [ "$quick" = 1 ]; then
    runs="${runs:-target/paper-quick/runs}"
    out="${out:-target/paper-quick/docs}"
else
    runs="${runs:-target/paper-runs}"
    out="${out:-docs/paper}"
fi

shared="${ROBLM_SHARED:-$root/../shared}"
alfred="$shared/alfred"
if [ ! -d "$alfred/json_2.1.0/valid_seen" ]; then
    echo "paper.sh: no ALFRED data at $alfred (set ROBLM_SHARED)" >&2
    exit 2
fi

if [ -z "${ROBLM:-}" ]; then
    bash scripts/setup_venv.sh
    # shellcheck source=/dev/null
    . scripts/env.sh
    ROBLM=target/release/roblm
    if [ ! -x "$ROBLM" ] || [ ! -x target/release/roblm-lm ]; then
        cargo build --release --features lm --bins
    fi
fi
if [ -z "${FAST_DOWNWARD:-}" ] && [ -x .venv/bin/python ]; then
    bash scripts/setup_fast_downward.sh >/dev/null || true
fi

shipped=models/gpt2-graph
if [ "$quick" = 1 ]; then
    limit=(--limit 1)
    table3_limit=(--limit 1)
    speed_limit=(--limit 1)
    # The shipped models stand in for the trained contexts; no short schedule.
    fig5_runs=(none:models/gpt2-none graph-shipped:$shipped)
    fig5short_runs=()
    none_model=models/gpt2-none
else
    limit=()
    table3_limit=(--limit 40)
    speed_limit=(--limit 20)
    # Figure 5 on the shipped graph model's schedule (sixteen epochs from gpt2-none),
    # and on the short one (two epochs), label:model, in order.
    fig5_runs=(none:target/models/paper-none-16 scene:target/models/paper-scene-16
               graph-shipped:$shipped full:target/models/paper-full-16)
    fig5short_runs=(none:target/models/paper-none scene:target/models/paper-scene
                    graph:target/models/paper-graph full:target/models/paper-full)
    none_model=target/models/paper-none
fi

wants() { [[ ",$only," == *",$1,"* ]]; }

# eval_run DIR NAME MODEL [eval options...]: one report into DIR/NAME.json (the split from
# split_args), kept when already there, skipped when MODEL has no weights or its training
# stopped before the end.
eval_run() {
    local dir="$1" name="$2" model="$3"
    shift 3
    local file="$dir/$name.json"
    if [ "$fresh" = 0 ] && [ -s "$file" ]; then
        echo "paper.sh: $file is there (kept)" >&2
        return 0
    fi
    if [ ! -f "$model/model.safetensors" ]; then
        echo "paper.sh: skipped $name: no model at $model (see docs/paper/README.md to train it)" >&2
        return 0
    fi
    if grep -Eq '"stopped_early": *true' "$model/training.json" 2>/dev/null; then
        echo "paper.sh: skipped $name: $model stopped at its time limit (rerun its training command to finish it)" >&2
        return 0
    fi
    echo "paper.sh: $name ($model)" >&2
    # The paper's pipeline: one model, no goal reader, whatever the model folder names.
    "$ROBLM" eval --model "$model" "${split_args[@]}" --layouts "$alfred/layouts" \
        --goal-model none --goal-reader none --quiet --out "$file" "$@" >/dev/null
}

# context_runs DIR EXPERIMENT LABEL:MODEL...: one greedy run per model, numbered in
# order, its context the label's (`graph-shipped` is the graph context).
context_runs() {
    local dir="$1" experiment="$2" k=1 run label
    shift 2
    for run in "$@"; do
        label="${run%%:*}"
        eval_run "$dir" "$experiment-$k-$label" "${run#*:}" --context "${label%-shipped}" \
            "${greedy[@]}"
        k=$((k + 1))
    done
}

for split in ${splits//,/ }; do
    dir="$runs/$split"
    mkdir -p "$dir"
    if [ "$fresh" = 1 ]; then
        rm -f "$dir"/*.json
    fi
    case "$split" in
        valid_seen) split_args=(--split "$alfred/json_2.1.0/valid_seen") ;;
        train-held-out) split_args=(--split "$alfred/json_2.1.0/train" --held-out) ;;
        *) echo "paper.sh: unknown split $split (valid_seen, train-held-out)" >&2; exit 2 ;;
    esac
    greedy=(--beams 1 --baselines none "${limit[@]}")
    if wants fig5; then
        context_runs "$dir" fig5 "${fig5_runs[@]}"
        if [ "${#fig5short_runs[@]}" -gt 0 ]; then
            context_runs "$dir" fig5short "${fig5short_runs[@]}"
        fi
    fi
    if wants table3; then
        t3=(--baselines none "${table3_limit[@]}")
        eval_run "$dir" table3-1-greedy "$shipped" --beams 1 "${t3[@]}"
        eval_run "$dir" table3-2-beams=8 "$shipped" --beams 8 "${t3[@]}"
        k=3
        for s in "top-k=10" "top-k=50" "top-p=0.9" "top-k=10,top-p=0.92"; do
            eval_run "$dir" "table3-$k-$s" "$shipped" --sample "$s" --num-samples 8 --seed 0 "${t3[@]}"
            k=$((k + 1))
        done
        eval_run "$dir" "table3-$k-top-k=10,t=0.7" "$shipped" --sample top-k=10 --temperature 0.7 \
            --num-samples 8 --seed 0 "${t3[@]}"
        k=$((k + 1))
        eval_run "$dir" "table3-$k-top-k=10,t=1.5" "$shipped" --sample top-k=10 --temperature 1.5 \
            --num-samples 8 --seed 0 "${t3[@]}"
    fi
    if wants table4; then
        # One after another on the same samples: Fast Downward and the native solver on
        # the whole task with the shipped graph model's pipeline, then the context-free
        # model's.
        # One worker, so that nothing runs beside what is timed.
        eval_run "$dir" table4-1-graph "$shipped" --baselines fast-downward,native --jobs 1 \
            "${speed_limit[@]}"
        eval_run "$dir" table4-2-none "$none_model" --context none --baselines none \
            --jobs 1 "${speed_limit[@]}"
    fi
    if wants fig6; then
        # Without the instruction it is Figure 5's shipped run: reused when there.
        shipped_run=$(ls "$dir"/fig5-*-graph-shipped.json 2>/dev/null | head -1 || true)
        if [ -n "$shipped_run" ] && [ ! -s "$dir/fig6-1-graph-shipped.json" ]; then
            cp "$shipped_run" "$dir/fig6-1-graph-shipped.json"
        fi
        eval_run "$dir" fig6-1-graph-shipped "$shipped" "${greedy[@]}"
        eval_run "$dir" fig6-2-first-instruction "$shipped" --first-instruction "${greedy[@]}"
    fi
done

mkdir -p "$out"
"$ROBLM" paper "$runs" --out "$out"
