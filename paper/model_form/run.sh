#!/usr/bin/env bash
# Runs the model-form study's impacts (README.md): every variant scene in scenes/ strikes the
# committed agglomerates of paper/sweep/ (the same geometry for every variant), one thread per
# run, JOBS runs at a time. Cases already done (runs/<variant>/<case>/summary.json) are skipped,
# so the script resumes. Order: seed 1 of every variant first, then seed 2, then seed 3, so that
# a partial run covers every factor.
# Usage: JOBS=2 bash paper/model_form/run.sh [CAPDEM] [WORK]
#   CAPDEM: the binary (default target/release/capdem), WORK: scratch folder for the full
#   outputs (default /tmp/capdem_model_form); summary.json and timeseries.csv.gz are kept here.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
capdem="${1:-$here/../../target/release/capdem}"
work="${2:-/tmp/capdem_model_form}"
sweep="$here/../sweep"
mkdir -p "$work"

# A variant's dry agglomerates (the folder of dry_seed<N>.agg) and its scene: paper/sweep's
# with scenes/<variant>.toml, except the variants that strike their own formations (form.sh).
source_of() { # variant
  case "$1" in
    f9_packing*) echo "$here/agglomerates/packing_${1#f9_packing} $here/scenes/as_stated.toml" ;;
    thesis_like_formed) echo "$here/agglomerates/thesis_like $here/thesis_like.toml" ;;
    thesis_like) echo "$sweep/thesis_dry/agglomerates $here/thesis_like.toml" ;;
    *) echo "$sweep/thesis_dry/agglomerates $here/scenes/$1.toml" ;;
  esac
}
dry_agg() { # seed variant
  local folder
  read -r folder _ <<< "$(source_of "$2")"
  echo "$folder/dry_seed$1.agg"
}
wet_agg() { # content seed
  case "$2" in
    1) if [ "$1" = 0.001 ]; then echo "$sweep/thesis_wet_iterative_0.1/agglomerates/wet0.001_seed1.agg";
       else echo "$sweep/thesis_wet_iterative/agglomerates/wet$1_seed1.agg"; fi ;;
    *) echo "$sweep/thesis_wet_seed$2/agglomerates/wet$1_seed$2.agg" ;;
  esac
}

DRY_VARIANTS="${DRY_VARIANTS-as_stated f10_w0.5 f10_w0.25 f10_w0.1 f1_net f1_elastic_hertz f4_zero_overlap f4_max_tension f2_no_dashpot_in_tension f3_no_tangential_in_tension f5_pp_rolling_0}"
WET_VARIANTS="${WET_VARIANTS-as_stated f6_water_viscosity f7_no_viscous_in_overlap f8_reduced_radius}"
DRY_VELOCITIES="${DRY_VELOCITIES:-1 1.5 2 3}"
WET_VELOCITIES="${WET_VELOCITIES:-3 5.2}"
WET_CONTENTS="${WET_CONTENTS:-0.001 0.01}"
SEEDS="${SEEDS:-1 2 3}"

# Dry velocities of the variants not in FULL_VARIANTS (which run DRY_VELOCITIES).
FULL_VARIANTS="${FULL_VARIANTS:-as_stated f10_w0.5 f10_w0.25 f10_w0.1}"
SHORT_VELOCITIES="${SHORT_VELOCITIES:-1.5 2 3}"

cases() {
  for seed in $SEEDS; do
    for v in $DRY_VARIANTS; do
      local vels="$SHORT_VELOCITIES"
      case " $FULL_VARIANTS " in *" $v "*) vels="$DRY_VELOCITIES" ;; esac
      for vel in $vels; do
        echo "$v dry_v${vel}_seed$seed $(dry_agg "$seed" "$v") $vel"
      done
    done
    for v in $WET_VARIANTS; do for c in $WET_CONTENTS; do for vel in $WET_VELOCITIES; do
      echo "$v wet${c}_v${vel}_seed$seed $(wet_agg "$c" "$seed") $vel"
    done; done; done
  done
}

one() { # variant case agglomerate velocity
  local variant="$1" id="$2" agg="$3" vel="$4"
  local keep="$here/runs/$variant/$id" out="$work/$variant/$id"
  [ -f "$keep/summary.json" ] && return 0
  # Another runner has it (its process is alive).
  if [ -f "$keep/running" ] && kill -0 "$(cat "$keep/running")" 2>/dev/null; then return 0; fi
  local extra=()
  # Wet: the implicit viscous treatment at the dry step, CG 1e-4, as paper/sweep's wet runs.
  case "$id" in wet*) extra=(--viscous-integration implicit_global_iterative --cg-tolerance 1e-4) ;; esac
  rm -rf "$out"; mkdir -p "$out" "$keep"
  echo $$ > "$keep/running"
  local start=$SECONDS
  local scene
  read -r _ scene <<< "$(source_of "$variant")"
  if RAYON_NUM_THREADS=1 "$capdem" impact "$agg" --scene "$scene" \
       --velocity "$vel" --dump-every 0 --checkpoint-every 0 "${extra[@]}" \
       --output "$out" > "$out/stdout.json" 2> "$out/log.txt"; then
    gzip -9 -c "$out/timeseries.csv" > "$keep/.timeseries.csv.gz" && mv "$keep/.timeseries.csv.gz" "$keep/timeseries.csv.gz"
    cp "$out/summary.json" "$keep/.summary.json" && mv "$keep/.summary.json" "$keep/summary.json"
    echo "$variant $id done in $((SECONDS - start)) s: $(grep -o '"fragmented_particles": [0-9]*' "$keep/summary.json")"
  else
    echo "$variant $id FAILED after $((SECONDS - start)) s: $(tail -1 "$out/log.txt")"
    cp "$out/log.txt" "$keep/failed.log"
  fi
  rm -f "$keep/running"
}
export -f one
export here work capdem sweep
export -f source_of
cases | xargs -P "${JOBS:-2}" -L 1 bash -c 'one "$@"' _
