#!/usr/bin/env bash
# Kill trials (issue 18, item 2): an impact killed with SIGKILL at a random moment, then
# resumed with --resume until it finishes, must write the summary.json of the uninterrupted
# run byte for byte; a --resume of the finished run must leave it unchanged.
#   scripts/kill_trials.sh [TRIALS] [AGGLOMERATE] [VELOCITY]
set -euo pipefail
cd "$(dirname "$0")/.."
trials=${1:-10}
agg=${2:-paper/timestep/agglomerates/dry300.ck}
v=${3:-3}
bin=target/release/capdem
[ -x "$bin" ] || cargo build --release
work=$(mktemp -d)
common=(--velocity "$v" --checkpoint-every 5 --dump-every 0)
"$bin" impact "$agg" "${common[@]}" --output "$work/ref" >/dev/null 2>&1
ref=$(md5sum <"$work/ref/summary.json")
start=$(date +%s%N)
"$bin" impact --resume --output "$work/ref" >/dev/null 2>&1
[ "$(md5sum <"$work/ref/summary.json")" = "$ref" ] || { echo "resume of a finished run changed summary.json"; exit 1; }
wall=$(( ($(date +%s%N) - start) / 1000000 ))
echo "resume of the finished run: summary.json unchanged, ${wall} ms"
pass=0
for k in $(seq 1 "$trials"); do
    d="$work/t$k"
    delay=$(awk -v s="$RANDOM" 'BEGIN { srand(s); printf "%.2f", 0.3 + 6 * rand() }')
    "$bin" impact "$agg" "${common[@]}" --output "$d" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    until [ -f "$d/summary.json" ] && [ -f "$d/checkpoint.ck" ]; do
        if [ -f "$d/checkpoint.ck" ]; then
            "$bin" impact --resume --output "$d" >/dev/null 2>&1
        else
            "$bin" impact "$agg" "${common[@]}" --output "$d" >/dev/null 2>&1
        fi
    done
    if [ "$(md5sum <"$d/summary.json")" = "$ref" ]; then
        pass=$((pass + 1))
        echo "trial $k: killed after ${delay} s: identical"
    else
        echo "trial $k: killed after ${delay} s: DIFFERENT"
    fi
done
echo "$pass of $trials kill trials bit-identical"
rm -rf "$work"
[ "$pass" -eq "$trials" ]
