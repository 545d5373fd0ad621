#!/usr/bin/env bash
# Two builds on the same host (performance.md §10): A and B side by side, one per core, on a
# timed grid's own agglomerates (GRID/agglomerates), R rounds of a 100 µs dry and a 30 µs wet
# impact (1 %, CG 1e-4) at 2 m/s and a 15 µs wetting at 1 %, all of seed 1, one thread each.
# Side by side rather than in turn (farm-bench) because the grid runs two tasks at once.
#   bash paper/sweep/same_host_ab.sh A B R GRID
# Prints "round task A_user B_user B/A" per pair, then each task's median B/A and range.
set -euo pipefail
A=$1; B=$2; R=${3:-2}; GRID=${4:?usage: same_host_ab.sh A B R GRID}
G=$GRID/agglomerates
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
run() { # bin tag args...: user seconds into $T/tag.t; a failed run stops the comparison
  # (the capped wetting ends on purpose with "hit the time cap before rest")
  local bin=$1 tag=$2; shift 2
  mkdir -p "$T/$tag"
  /usr/bin/time -f "%U" -o "$T/$tag.t" env RAYON_NUM_THREADS=1 "$bin" "$@" >/dev/null 2>"$T/$tag.err" \
    || grep -q "hit the time cap before rest" "$T/$tag.err" \
    || { echo "$bin $* failed:" >&2; tail -3 "$T/$tag.err" >&2; return 1; }
}
for r in $(seq 1 "$R"); do
  for task in dry wet wetting; do
    case $task in
      dry) args=(impact "$G/dry_seed1.agg" --velocity 2 --max-time 100e-6 --dump-every 0 --checkpoint-every 0);;
      wet) args=(impact "$G/wet0.01_seed1.agg" --velocity 2 --max-time 30e-6 --viscous-integration implicit_global_iterative --cg-tolerance 1e-4 --dump-every 0 --checkpoint-every 0);;
      wetting) args=(wet "$G/dry_seed1.agg" --liquid-content 0.01 --max-time 15e-6);;
    esac
    out=o; [ $task = wetting ] && out=w.agg
    run "$A" "a$r$task" "${args[@]}" --output "$T/a$r$task/$out" & pid=$!
    run "$B" "b$r$task" "${args[@]}" --output "$T/b$r$task/$out"
    wait $pid
    echo "$r $task $(tail -1 "$T/a$r$task.t") $(tail -1 "$T/b$r$task.t")"
  done
done | tee "$T/pairs" | awk '{printf "%s %s %s %s %.3f\n", $1, $2, $3, $4, $4 / $3}'
python3 - "$T/pairs" <<'EOF'
import statistics, sys
ratios = {}
for line in open(sys.argv[1]):
    _, task, a, b = line.split()
    ratios.setdefault(task, []).append(float(b) / float(a))
for task, r in ratios.items():
    print(f"{task}: median B/A {statistics.median(r):.3f} ({min(r):.3f}-{max(r):.3f}, {len(r)} pairs)")
EOF
