#!/usr/bin/env bash
# The time scales of the followers' speed variance behind the human-IDM AV on the four I-24 test
# drives (time_scales.py): the platoon benchmark's 5-vehicle human-AV runs (AV at v2 driven by the
# IDM of circles_i24.csv's '*' row, no safety filter, SUMO, seed 0, whole drives), rerun with their
# timeseries, then the table.
#   bench/smoothing_bound/time_scales.sh [OUT_DIR (default out/time_scales)]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$here/../.."
bin="${L2D_BIN:-$root/build/tools/learn2drive}"
out="${1:-$root/out/time_scales}"
params="$root/data/idm_params/circles_i24.csv"
# The '*' row as controller parameters, exactly as the platoon benchmark passes them.
IFS=, read -r _ v0 a b s0 tau delta < <(grep '^\*,' "$params")
dirs=()
for lead in "$root"/data/lead_profiles/circles_test_*.csv; do
  name="$(basename "$lead" .csv)"
  dir="$out/$name"
  dirs+=("$dir")
  [ -f "$dir/manifest.json" ] && continue
  "$bin" run --scenario platoon --engine sumo --lead-profile "$lead" --idm-params "$params" --vehicles 5 --av 2 \
    --controller idm --controller-param "v0_mps=$v0" --controller-param "a_max_mps2=$a" \
    --controller-param "b_mps2=$b" --controller-param "s0_m=$s0" --controller-param "tau_s=$tau" \
    --controller-param "delta=$delta" --no-safety-filter --seed 0 --out "$dir" > /dev/null
done
"$here/time_scales.py" "${dirs[@]}"
