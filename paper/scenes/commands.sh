#!/usr/bin/env bash
# Scene checks of issue 13, run from the repository root:
#   bash paper/scenes/commands.sh [CAPDEM]
# 1. One 300-particle agglomerate struck at 2 m/s with the thesis's scene and with the work of
#    adhesion halved (particle and wall): Δ should rise by 2^(5/3) = 3.1748.
# 2. A user's own material (examples/scenes/glass_beads_water.toml): formed, wetted, struck.
set -euo pipefail
capdem=${1:-target/release/capdem}
out=paper/scenes
work=$(mktemp -d)
"$capdem" scene thesis --output "$out/thesis.toml"
sed -e 's/^work_of_adhesion = 0.09995 /work_of_adhesion = 0.049975 /' \
    -e 's/^work_of_adhesion = 0.0803 /work_of_adhesion = 0.04015 /' \
    "$out/thesis.toml" > "$out/half_adhesion.toml"
"$capdem" form --particles 300 --seed 1 --output "$work/dry300.agg" > "$out/form300.log"
"$capdem" impact "$work/dry300.agg" --velocity 2 --dump-every 0 --checkpoint-every 0 \
    --output "$out/impact300_thesis" > /dev/null 2> "$out/impact300_thesis.log"
"$capdem" impact "$work/dry300.agg" --velocity 2 --dump-every 0 --checkpoint-every 0 \
    --scene "$out/half_adhesion.toml" --output "$out/impact300_half_adhesion" \
    > /dev/null 2> "$out/impact300_half_adhesion.log"
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
a = json.load(open(f"{out}/impact300_thesis/summary.json"))
b = json.load(open(f"{out}/impact300_half_adhesion/summary.json"))
print(f"delta thesis {a['delta']:.6g}, half adhesion {b['delta']:.6g}, "
      f"ratio {b['delta'] / a['delta']:.12g} (2^(5/3) = {2 ** (5 / 3):.12g})")
for k in ["fragmented_particles", "fragments", "capture_ratio", "damage_ratio"]:
    print(f"{k}: thesis {a[k]}, half adhesion {b[k]}")
PY
start=$(date +%s)
"$capdem" form --scene examples/scenes/glass_beads_water.toml --output "$work/glass.agg" \
    > "$out/glass_form.log"
"$capdem" wet "$work/glass.agg" --liquid-content 0.001 --output "$work/glass_wet.agg" \
    > "$out/glass_wet.log"
"$capdem" impact "$work/glass_wet.agg" --velocity 3 --dump-every 0 --checkpoint-every 0 \
    --output "$out/glass_impact" > /dev/null 2> "$out/glass_impact.log"
echo "glass beads: formed, wetted and struck in $(( $(date +%s) - start )) s wall"
rm -rf "$work"
