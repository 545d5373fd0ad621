#!/usr/bin/env bash
# Writes one scene file per model-form variant into scenes/, each the thesis scene
# (`capdem scene thesis`, Table 3:1 as stated) with one factor changed (README.md, "Factors").
# Usage: bash paper/model_form/make_scenes.sh [CAPDEM]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
capdem="${1:-$here/../../target/release/capdem}"
out="$here/scenes"
mkdir -p "$out"
base="$(mktemp)"
trap 'rm -f "$base"' EXIT
"$capdem" scene thesis > "$base"
# variant: sed expressions applied to the thesis scene (empty: as stated).
variant() {
  local name="$1"; shift
  local tmp="$out/.$name.tmp"
  cp "$base" "$tmp"
  for e in "$@"; do sed -i -E "$e" "$tmp"; done
  if [ $# -gt 0 ] && cmp -s "$base" "$tmp"; then
    echo "variant $name changed nothing: check its expressions" >&2; exit 1
  fi
  "$capdem" scene check "$tmp" > /dev/null 2>&1 || { "$capdem" scene check "$tmp"; exit 1; }
  mv "$tmp" "$out/$name.toml"
}
# Scale both works of adhesion (particle and wall) by $1: a pair's W = √(W_i W_j) scales alike.
scale_w() {
  local k="$1"
  awk -v k="$k" '/^work_of_adhesion = / { split($0, a, " "); printf "work_of_adhesion = %.10g", a[3] * k; sub(/^[^#]*/, ""); print "  " $0; next } { print }'
}
variant as_stated
variant f1_net 's/^friction_limit = "total_plus_pull_off"/friction_limit = "net"/'
variant f1_elastic_hertz 's/^friction_limit = "total_plus_pull_off"/friction_limit = "elastic_hertz"/'
variant f2_no_dashpot_in_tension 's/^dashpot_in_tension = true/dashpot_in_tension = false/'
variant f3_no_tangential_in_tension 's/^tangential_in_tension = true/tangential_in_tension = false/'
variant f4_zero_overlap 's/^jkr_break = "critical_overlap"/jkr_break = "zero_overlap"/'
variant f4_max_tension 's/^jkr_break = "critical_overlap"/jkr_break = "max_tension"/'
# Only the particle-particle rolling friction: the first rolling_friction line is [particle_particle]'s.
variant f5_pp_rolling_0 '0,/^rolling_friction = 0.02/s//rolling_friction = 0.0/'
variant f6_water_viscosity 's/^viscosity = 0.1 /viscosity = 0.001 /'
variant f7_no_viscous_in_overlap 's/^viscous_in_overlap = true/viscous_in_overlap = false/'
variant f8_reduced_radius 's/^contact_force_radius = "capillary"/contact_force_radius = "reduced"/'
# Beyond F1-F10: the lubrication cut-off H_min (thesis 3.3.2.2 prints 10^-3 R*), alone and with
# water's viscosity; and the wet combinations of F6 with F7 and F8 (README.md, "Combinations").
variant f11_hmin_0.01 's/^min_separation_ratio = 0.001 /min_separation_ratio = 0.01 /'
variant c_f6_f11 's/^viscosity = 0.1 /viscosity = 0.001 /' 's/^min_separation_ratio = 0.001 /min_separation_ratio = 0.01 /'
variant c_f6_f7 's/^viscosity = 0.1 /viscosity = 0.001 /' 's/^viscous_in_overlap = true/viscous_in_overlap = false/'
variant c_f6_f7_f11 's/^viscosity = 0.1 /viscosity = 0.001 /' 's/^viscous_in_overlap = true/viscous_in_overlap = false/' 's/^min_separation_ratio = 0.001 /min_separation_ratio = 0.01 /'
# The dry conventions that moved most, together (no parameter changed).
variant c_f1_f4 's/^friction_limit = "total_plus_pull_off"/friction_limit = "net"/' 's/^jkr_break = "critical_overlap"/jkr_break = "zero_overlap"/'
# The same with twice the time cap (c_f1_f4's 2 and 3 m/s runs end at 12 (gap + R)/V with the
# count still moving): how far below the settled count those runs are.
variant c_f1_f4_cap24 's/^friction_limit = "total_plus_pull_off"/friction_limit = "net"/' 's/^jkr_break = "critical_overlap"/jkr_break = "zero_overlap"/' 's/^max_time_factor = 12.0 /max_time_factor = 24.0 /'
for k in 0.5 0.25 0.1; do
  scale_w "$k" < "$base" > "$out/.f10_w$k.tmp"
  "$capdem" scene check "$out/.f10_w$k.tmp" > /dev/null 2>&1
  mv "$out/.f10_w$k.tmp" "$out/f10_w$k.toml"
done
# F10 on the particle-particle pairs only: W_p x k and W_wall / k keep the particle-wall pair's
# sqrt(W_p W_w) (eq 58), so the wall pull-off per captured particle stays as stated.
for k in 0.25; do
  awk -v k="$k" 'BEGIN { n = 0 }
    /^work_of_adhesion = / { n++; split($0, a, " "); f = (n == 1) ? k : 1 / k;
      printf "work_of_adhesion = %.10g", a[3] * f; sub(/^[^#]*/, ""); print "  " $0; next } { print }' \
    < "$base" > "$out/.f10pp_w$k.tmp"
  "$capdem" scene check "$out/.f10pp_w$k.tmp" > /dev/null 2>&1
  mv "$out/.f10pp_w$k.tmp" "$out/f10pp_w$k.toml"
done
# The combination closest to the thesis by score.md's rule (README.md, "The closest
# combination"): F1 net and F4 zero overlap (dry), with F6, F7 and F11 (wet).
# check_f10pp_f6_f7_f11: the first candidate (F10pp with the same wet changes), kept for the
# check that a combination's runs are its parts' runs.
sed -E -e 's/^viscosity = 0.1 /viscosity = 0.001 /' \
  -e 's/^viscous_in_overlap = true/viscous_in_overlap = false/' \
  -e 's/^min_separation_ratio = 0.001 /min_separation_ratio = 0.01 /' \
  < "$out/f10pp_w0.25.toml" > "$out/.check.tmp"
"$capdem" scene check "$out/.check.tmp" > /dev/null 2>&1
mv "$out/.check.tmp" "$out/check_f10pp_f6_f7_f11.toml"
sed -E -e 's/^viscosity = 0.1 /viscosity = 0.001 /' \
  -e 's/^viscous_in_overlap = true/viscous_in_overlap = false/' \
  -e 's/^min_separation_ratio = 0.001 /min_separation_ratio = 0.01 /' \
  < "$out/c_f1_f4.toml" > "$out/.thesis_like.tmp"
"$capdem" scene check "$out/.thesis_like.tmp" > /dev/null 2>&1
mv "$out/.thesis_like.tmp" "$here/thesis_like.toml"
ls "$out"
