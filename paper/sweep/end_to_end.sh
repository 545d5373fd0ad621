#!/usr/bin/env bash
# The timed end-to-end run of performance.md §5 and §8: the thesis grid (4 liquid contents ×
# 7 velocities × 4000 particles) for one seed or several (SEED: comma separated, `1,2,3` for
# §8's), from formation to Tables 4:1/4:2, with the validated wet settings (implicit CG viscous
# damping at tolerance 1e-4), one task per core.
#   bash paper/sweep/end_to_end.sh DIR [SEED]
# Writes DIR/run.log (each task's wall time), DIR/time.txt (/usr/bin/time -v) and DIR/cpu.txt
# (lscpu: hosts differ by 1.5x, §10). Not for CI: about half an hour a seed on 2 idle cores
# (§9: 1 h 12 min for three; §10: 1 h 43 min on a slower host).
set -euo pipefail
DIR=${1:?usage: end_to_end.sh DIR [SEED]}
SEED=${2:-1}
BIN=${CAPDEM:-target/release/capdem}
[ -x "$BIN" ] || cargo build --release
[ -e "$DIR" ] && { echo "$DIR exists: the timed run starts from nothing" >&2; exit 1; }
"$BIN" sweep plan --preset thesis --seeds "$SEED" \
  --viscous-integration implicit_global_iterative --cg-tolerance 1e-4 --output "$DIR"
/usr/bin/time -v -o "$DIR/time.txt" "$BIN" sweep run "$DIR" --jobs "$(nproc)" 2> "$DIR/run.log"
"$BIN" sweep collect "$DIR" > /dev/null
lscpu > "$DIR/cpu.txt" 2>/dev/null || true
grep -E "Elapsed|User time|System time|Maximum resident" "$DIR/time.txt"
