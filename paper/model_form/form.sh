#!/usr/bin/env bash
# F9, the agglomerate's structure: forms seeds 1–3 of the thesis scene at insertion packings
# 0.2, 0.3 and 0.35 (the solid fraction of the insertion sphere; 0.3 is capdem's default).
# 0.3 is formed again rather than taken from paper/sweep/thesis_dry: today's build forms seed 1
# with 5363 bonds where the committed agglomerate, formed by an earlier build, has 5362
# (README.md, "What ran"), so each packing is compared with one formed by the same build.
# Writes agglomerates/packing_<P>/dry_seed<N>.agg with the formation's characterisation
# (porosities, coordination) beside it as .agg.json, and agglomerates/structure.md.
# Also forms seeds 1–3 with thesis_like.toml (its conventions act in the formation too) into
# agglomerates/thesis_like/: the thesis_like_formed runs, the map's check against agglomerates
# formed with its own model rather than the study's common geometry (README.md).
# Usage: bash paper/model_form/form.sh [CAPDEM]   (PACKINGS, SEEDS: the lists to form)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
capdem="${1:-$here/../../target/release/capdem}"
form() { # scene packing folder
  mkdir -p "$here/agglomerates/$3"
  for seed in ${SEEDS:-1 2 3}; do
    local out="$here/agglomerates/$3/dry_seed$seed.agg" start=$SECONDS
    [ -f "$out" ] && continue
    RAYON_NUM_THREADS=1 "$capdem" form --scene "$1" --seed "$seed" \
      --insertion-packing "$2" --output "$out.tmp" --report "$out.json.tmp" > /dev/null
    mv "$out.json.tmp" "$out.json" && mv "$out.tmp" "$out"
    echo "$3 seed $seed formed in $((SECONDS - start)) s"
  done
}
for p in ${PACKINGS:-0.2 0.3 0.35}; do
  form "$here/scenes/as_stated.toml" "$p" "packing_$p"
done
form "$here/thesis_like.toml" 0.3 thesis_like
# The structures side by side (structure.md): the characterisation of every formed agglomerate.
python3 - "$here" <<'PY'
import json, glob, os, sys
here = sys.argv[1]
rows = ["| folder (insertion packing) | seed | bonds | mean coordination | porosity (R_g, √(5/3)) [%] | porosity (core ball R/2) [%] | equivalent radius [µm] |",
        "| --- | --- | --- | --- | --- | --- | --- |"]
for path in sorted(glob.glob(f"{here}/agglomerates/*/dry_seed*.agg.json")):
    c = json.load(open(path))["characterisation"]
    p = path.split("/")[-2]
    seed = os.path.basename(path).split("seed")[1].split(".")[0]
    rows.append(f"| {p} | {seed} | {c['bonds']} | {c['mean_coordination']:.3f} | {100 * c['porosity_gyration']:.2f} | "
                f"{100 * c['porosity_core']:.2f} | {c['equivalent_radius_m'] * 1e6:.1f} |")
text = ("# The formed agglomerates of form.sh (F9's packings; thesis_like's, at 0.3)\n\nThe thesis's Table 3:4 gives a porosity of 52 % "
        "without its definition; capdem reports two readings: the sphere of radius √(5/3) R_g, and a core ball "
        "of half the equivalent radius (paper/README.md, 'What was reproduced').\n\n"
        + "\n".join(rows) + "\n")
tmp = f"{here}/agglomerates/.structure.md"
open(tmp, "w").write(text)
os.replace(tmp, f"{here}/agglomerates/structure.md")
PY
