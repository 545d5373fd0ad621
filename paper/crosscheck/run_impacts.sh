#!/usr/bin/env bash
# The 9 impact cross-checks of paper/crosscheck/README.md: seeds 1-3 (the thesis_dry sweep's
# agglomerates) at 1.5, 2 and 3 m/s, one at a time, each code on one thread.
# Needs scripts/ensure-lammps.sh and a release build. Skips finished cases.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${CAPDEM_BIN:-target/release/capdem}
for v in 2 1.5 3; do
  for seed in 1 2 3; do
    out=paper/crosscheck/impact/seed${seed}_v${v}
    [ -f "$out/comparison.json" ] && continue
    echo "== seed $seed, $v m/s ($(date -u +%H:%M:%S))"
    "$bin" crosscheck lammps impact paper/sweep/thesis_dry/agglomerates/dry_seed${seed}.agg \
      --velocity "$v" --output "$out"
  done
done
