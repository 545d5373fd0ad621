#!/usr/bin/env bash
# Two builds on the same host (performance.md §10): A and B side by side, one per core, on a
# timed grid's own agglomerates (GRID/agglomerates), R rounds of a 100 µs dry and a 30 µs wet
# impact (1 %, CG 1e-4) at 2 m/s and a 15 µs wetting at 1 %, all of seed 1, one thread each.
#   bash paper/sweep/same_host_ab.sh A B R GRID   -> lines "round task A_user B_user B/A"
set -u
A=$1; B=$2; R=${3:-2}; GRID=${4:?usage: same_host_ab.sh A B R GRID}
G=$GRID/agglomerates
T=$(mktemp -d)
run() { # bin tag args... ; user seconds into $T/tag.t
  local bin=$1 tag=$2; shift 2
  mkdir -p $T/$tag
  /usr/bin/time -f "%U" -o $T/$tag.t env RAYON_NUM_THREADS=1 "$bin" "$@" >/dev/null 2>&1
}
for r in $(seq 1 $R); do
  for task in dry wet wetting; do
    case $task in
      dry) args=(impact $G/dry_seed1.agg --velocity 2 --max-time 100e-6 --dump-every 0 --checkpoint-every 0);;
      wet) args=(impact $G/wet0.01_seed1.agg --velocity 2 --max-time 30e-6 --viscous-integration implicit_global_iterative --cg-tolerance 1e-4 --dump-every 0 --checkpoint-every 0);;
      wetting) args=(wet $G/dry_seed1.agg --liquid-content 0.01 --max-time 15e-6);;
    esac
    if [ $task = wetting ]; then oa=(--output $T/a$r$task/w.agg); ob=(--output $T/b$r$task/w.agg);
    else oa=(--output $T/a$r$task/o); ob=(--output $T/b$r$task/o); fi
    run $A a$r$task "${args[@]}" "${oa[@]}" & run $B b$r$task "${args[@]}" "${ob[@]}"; wait
    a=$(tail -1 $T/a$r$task.t); b=$(tail -1 $T/b$r$task.t)
    echo "$r $task $a $b $(python3 -c "print(round($b/$a,3))")"
  done
done
