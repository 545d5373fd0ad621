#!/usr/bin/env bash
# The same sweep on one machine: N tasks at once in one process (default: one per core).
# Each agglomerate is formed or wetted once, before its impacts (`capdem sweep run --jobs`).
#   bash paper/sweep/local_parallel.sh DIR [N]
# Interrupt it at any time; running it again picks up where it stopped.
set -euo pipefail
DIR=${1:?usage: local_parallel.sh SWEEP_DIR [TASKS]}
N=${2:-$(nproc)}
BIN=${CAPDEM:-target/release/capdem}
[ -f "$DIR/plan.json" ] || { echo "no $DIR/plan.json: run 'capdem sweep plan' first" >&2; exit 1; }
"$BIN" sweep run "$DIR" --jobs "$N" 2>&1 | tee -a "$DIR/run.log"
"$BIN" sweep collect "$DIR"
