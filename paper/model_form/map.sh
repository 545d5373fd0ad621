#!/usr/bin/env bash
# The regime map of one variant's runs (Tables 4:1/4:2, Figs 4:5–4:7, borders), made by
# `capdem sweep figures` as paper/sweep/thesis is, from runs/<variant>/<case>/summary.json.
# A sweep-shaped folder (plan.json of the thesis grid, cases/<id>/summary.json) is put
# together in a scratch folder; cases not run yet are left out and counted in the table.
# Usage: bash paper/model_form/map.sh VARIANT [CAPDEM]   (writes map_<VARIANT>/)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
variant="${1:?usage: map.sh VARIANT [CAPDEM]}"
capdem="${2:-$here/../../target/release/capdem}"
runs="$here/runs/$variant"
[ -d "$runs" ] || { echo "map.sh: no runs of variant '$variant' in $runs" >&2; exit 1; }
sweep="$(mktemp -d)"
trap 'rm -rf "$sweep"' EXIT
# The wet runs' integration as run.sh's (the plan records it; the dry runs ignore it).
"$capdem" sweep plan --preset thesis --viscous-integration implicit_global_iterative \
  --cg-tolerance 1e-4 --output "$sweep" > /dev/null
for id in $(python3 -c "import json,sys; print(' '.join(c['id'] for c in json.load(open(sys.argv[1]))['cases']))" "$sweep/plan.json"); do
  if [ -f "$runs/$id/summary.json" ]; then
    mkdir -p "$sweep/cases/$id"
    cp "$runs/$id/summary.json" "$sweep/cases/$id/summary.json"
  fi
done
cd "$here/../.."
out="paper/model_form/map_$variant"
mkdir -p "$out"
"$capdem" sweep figures --output "$out" "$sweep"
# The scratch folder's name means nothing once it is gone: name the runs instead.
sed -i "s|$sweep|paper/model_form/runs/$variant (via map.sh)|g" "$out"/*.md "$out"/*.csv "$out"/*.svg
echo "map of $variant: $(ls "$sweep/cases" | wc -l) of 84 cases, in $out"
