#!/usr/bin/env bash
# One IDM per human driver of the CIRCLES I-24 train split, written as a population file (one
# driver row each) and its table: data/idm_params/circles_i24_drivers.{csv,md}.
#
# A session of data/circles-i24-train/ is one outing of the human-driven test vehicle (its two
# drives, masterArray_0 and _1, pooled; PROVENANCE.md does not say who drove, so a "driver" is one
# session's driving); `learn2drive calibrate` fits that driver alone (first 70 % of its following records
# fitted, the rest held out, open loop at dt 1/30 s, grid 5 per parameter, v0 up to 45 m/s, as the
# pooled fit circles_i24.csv). Only train sessions are used: the benchmarks drive the test split.
# driver_population.py then writes the population file (driver rows d1..dN in session order: the
# k-th human of a platoon or ring takes driver k mod N; '*' = the pooled fit of circles_i24.csv,
# which drives the human-IDM AV) and its table with each driver's string-stability criterion
# (bench/smoothing_bound/string_stability.py).
#   tools/data/calibrate_i24_drivers.sh [WORK_DIR (default out/i24_drivers)]   (from the repository root)
# A session whose SESSION.csv and SESSION.md are already in WORK_DIR is reused ("cached"): delete
# WORK_DIR to refit with another build. A session without car-following records is skipped; any
# other calibrate failure stops the script with its log and exit code.
# Deterministic: calibrate draws no random numbers, so the same build writes the same files.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
bin="${L2D_BIN:-build/tools/learn2drive}"
work="${1:-out/i24_drivers}"
split=data/circles-i24-train/split.csv
mkdir -p "$work"
sessions=$(awk -F, 'NR > 1 && $3 == "train" { print $2 }' "$split" | sort -u)
for s in $sessions; do
  files=()
  for f in $(awk -F, -v s="$s" 'NR > 1 && $2 == s { print $1 }' "$split"); do
    files+=(--file "data/circles-i24-train/$f")
  done
  if [ -f "$work/$s.csv" ] && [ -f "$work/$s.md" ]; then
    echo "$s: cached ($work/$s.csv)"
    continue
  fi
  code=0
  "$bin" calibrate --vehicles 2 --v0-max 45 --dt 0.0333333333333333 "${files[@]}" --grid-points 5 \
    --threads 2 --out "$work/$s.csv" > "$work/$s.log" 2>&1 || code=$?
  if [ "$code" -eq 0 ]; then
    echo "$s: $(grep -o 'refined.*' "$work/$s.log")"
  elif [ "$code" -eq 2 ] && grep -q "no vehicle with a measured follower" "$work/$s.log"; then
    # 2021-03-31 has no RelativeVelocity, so no car-following records: not a driver of the population.
    echo "$s: skipped ($(tail -1 "$work/$s.log"))"
  else
    cat "$work/$s.log" >&2
    exit "$code"
  fi
done
tools/data/driver_population.py --work "$work" --split "$split" --pooled data/idm_params/circles_i24.csv \
  --out data/idm_params/circles_i24_drivers.csv
