#!/usr/bin/env bash
# A causal AV law tuned for the followers' speed std (causal_search.py): fitted on the 20 I-24
# training drives of data/circles-i24-train/split.csv, judged on the 4 validation and the 4 test
# drives (the platoon benchmark's lead profiles), humans of circles_i24.csv, previews 0, 30, 60 s
# (one process per preview).
#   bench/smoothing_bound/causal_search.sh [EVALS (default 200)]
# (bench/results/causal_search.txt also holds two runs with random starts, commands in its comments.)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
evals="${1:-200}"
cd "$root"  # the table names files relative to the repository
fit="$(awk -F, '$3 == "train" { printf "%sdata/circles-i24-train/%s", sep, $1; sep = "," }' data/circles-i24-train/split.csv)"
report="$(ls data/lead_profiles/circles_validation_*.csv data/lead_profiles/circles_test_*.csv | paste -sd,)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
pids=()
for p in 0 30 60; do
  "$here/causal_search.py" --humans data/idm_params/circles_i24.csv --fit "$fit" --report "$report" \
    --preview "$p" --evals "$evals" > "$tmp/$p.txt" &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid"; done
head -2 "$tmp/0.txt"
for p in 0 30 60; do tail -n +3 "$tmp/$p.txt"; done
