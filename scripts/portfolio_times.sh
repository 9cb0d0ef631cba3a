#!/usr/bin/env bash
# Times one search alone on every task of an IPC set, for replaying portfolio weightings
# with scripts/portfolio_replay.py. One line per task: domain, problem, outcome,
# expansions, wall seconds (the whole `roblm solve` process: parse, ground, search).
#
#   bash scripts/portfolio_times.sh ipc-more 20 'lazy_greedy([ff()], preferred=[ff()])' > ff.tsv
#
# Arguments: the set (a folder of ../shared/benchmarks with a tasks.tsv, or an absolute
# path to any folder with one), the time limit
# in seconds, the search string of `roblm solve --search`. Uses target/release/roblm
# (`cargo build --release`), or the binary in $ROBLM.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
case "$1" in
    /*) set_dir="$1" ;;
    *) set_dir="$root/../shared/benchmarks/$1" ;;
esac
limit="$2"
spec="$3"
roblm="${ROBLM:-$root/target/release/roblm}"
[ -f "$set_dir/tasks.tsv" ] || { echo "no $set_dir/tasks.tsv" >&2; exit 2; }
[ -x "$roblm" ] || { echo "no $roblm: cargo build --release first" >&2; exit 2; }
tail -n +2 "$set_dir/tasks.tsv" | while IFS=$'\t' read -r domain domain_file problem_file; do
    start=$(date +%s.%N)
    json=$(timeout $((limit + 15)) "$roblm" solve --search "$spec" --time-limit "$limit" \
        --json "$set_dir/$domain_file" "$set_dir/$problem_file" 2>/dev/null || true)
    end=$(date +%s.%N)
    result=$(printf '%s' "$json" | python3 -c 'import json, sys
try:
    d = json.load(sys.stdin)
    print(d["outcome"], d["expanded"], sep="\t")
except (ValueError, KeyError):
    print("error\t-")')
    printf '%s\t%s\t%s\t%.3f\n' "$domain" "$(basename "$problem_file" .pddl)" "$result" \
        "$(echo "$end - $start" | bc)"
done
