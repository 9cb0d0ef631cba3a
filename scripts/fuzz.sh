#!/usr/bin/env bash
# Runs every fuzz target of fuzz/ for SECONDS each (default 60), one after the other,
# and prints for each the inputs it tried and whether it found anything.
#
#   bash scripts/fuzz.sh 600            # ten minutes per target
#   bash scripts/fuzz.sh 60 scene_json  # only the targets named
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`); stable Rust is enough, RUSTC_BOOTSTRAP=1
# lets it use the nightly flags it needs. Each target keeps its corpus in
# fuzz/corpus/TARGET (grown from fuzz/seeds/TARGET) and writes what it finds to
# fuzz/artifacts/TARGET; the log of the last run is fuzz/logs/TARGET.log.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
cd "$root/fuzz"
if ! cargo fuzz --help >/dev/null 2>&1; then
    echo "fuzz.sh: cargo-fuzz is missing: cargo install cargo-fuzz" >&2
    exit 2
fi
export RUSTC_BOOTSTRAP=1
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    mapfile -t targets < <(cargo fuzz list)
fi
mkdir -p logs
status=0
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "artifacts/$t"
    seeds=()
    [ -d "seeds/$t" ] && seeds=("seeds/$t")
    log="logs/$t.log"
    start=$(date +%s)
    # One job on one core: the machine is shared.
    if cargo fuzz run "$t" "corpus/$t" "${seeds[@]}" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -artifact_prefix="artifacts/$t/" >"$log" 2>&1; then
        result="no findings"
    else
        result="FINDING (see $log and artifacts/$t/)"
        status=1
    fi
    # libFuzzer's last status line: "#N DONE cov: ... exec/s: ..." or the crash's.
    runs=$(grep -Eo '^#[0-9]+' "$log" | tail -1 | tr -d '#')
    # The time includes building the target; a finding ends the run early.
    printf '%-14s %ss  %s inputs  %s\n' "$t" "$(($(date +%s) - start))" "${runs:-?}" "$result"
done
exit $status
