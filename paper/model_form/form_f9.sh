#!/usr/bin/env bash
# F9, the agglomerate's structure: forms seeds 1–3 of the thesis scene at insertion packings
# 0.2, 0.3 and 0.35 (the solid fraction of the insertion sphere; 0.3 is capdem's default).
# 0.3 is formed again rather than taken from paper/sweep/thesis_dry: today's build forms seed 1
# with 5363 bonds where the committed agglomerate has 5362 (the last bits of the formation
# moved since, README.md "F9"), so each packing is compared with one formed by the same build. Writes agglomerates/packing_<P>/dry_seed<N>.agg with
# the formation's characterisation (porosities, coordination) beside it as .agg.json.
# Usage: bash paper/model_form/form_f9.sh [CAPDEM]   (PACKINGS, SEEDS: the lists to form)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
capdem="${1:-$here/../../target/release/capdem}"
for p in ${PACKINGS:-0.2 0.3 0.35}; do
  mkdir -p "$here/agglomerates/packing_$p"
  for seed in ${SEEDS:-1 2 3}; do
    out="$here/agglomerates/packing_$p/dry_seed$seed.agg"
    [ -f "$out" ] && continue
    start=$SECONDS
    RAYON_NUM_THREADS=1 "$capdem" form --scene "$here/scenes/as_stated.toml" --seed "$seed" \
      --insertion-packing "$p" --output "$out.tmp" --report "$out.json.tmp" > /dev/null
    mv "$out.json.tmp" "$out.json" && mv "$out.tmp" "$out"
    echo "packing $p seed $seed formed in $((SECONDS - start)) s"
  done
done
# The structures side by side (structure.md): the characterisation of every formed agglomerate.
python3 - "$here" <<'PY'
import json, glob, os, sys
here = sys.argv[1]
rows = ["| insertion packing | seed | bonds | mean coordination | porosity (R_g, √(5/3)) [%] | porosity (core ball R/2) [%] | equivalent radius [µm] |",
        "| --- | --- | --- | --- | --- | --- | --- |"]
for path in sorted(glob.glob(f"{here}/agglomerates/packing_*/dry_seed*.agg.json")):
    c = json.load(open(path))["characterisation"]
    p = path.split("packing_")[1].split("/")[0]
    seed = os.path.basename(path).split("seed")[1].split(".")[0]
    rows.append(f"| {p} | {seed} | {c['bonds']} | {c['mean_coordination']:.3f} | {100 * c['porosity_gyration']:.2f} | "
                f"{100 * c['porosity_core']:.2f} | {c['equivalent_radius_m'] * 1e6:.1f} |")
text = ("# F9: the formed agglomerates (form_f9.sh)\n\nThe thesis's Table 3:4 gives a porosity of 52 % "
        "without its definition; capdem reports two readings: the sphere of radius √(5/3) R_g, and a core ball "
        "of half the equivalent radius (paper/README.md, 'What was reproduced').\n\n"
        + "\n".join(rows) + "\n")
tmp = f"{here}/agglomerates/.structure.md"
open(tmp, "w").write(text)
os.replace(tmp, f"{here}/agglomerates/structure.md")
PY
