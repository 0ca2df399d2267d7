#!/usr/bin/env bash
# Sweep throughput: points per minute of `learn2drive sweep` with 1 and 2 worker processes, and
# the speedup. Each point is a full SUMO co-simulation of the shipped 10-vehicle platoon (AVs at 2 and 6) behind the
# OpenACC lead profile (whole profile, 320 s simulated); fresh sweep directories each time. The
# axis is the seed: a phi axis would be one run (linear_acc reads no phi, tools/sweep/shared_runs.h).
#   sweep_throughput.sh LEARN2DRIVE [POINTS_PER_AXIS]      (cmake --build B --target bench_sweep)
set -euo pipefail
bin="$1"
n="${2:-8}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d /tmp/l2d-bench-sweep-XXXXXX)"
trap 'rm -rf "$work"' EXIT
cat > "$work/grid.txt" <<GRID
scenario = platoon
engine = sumo
lead-profile = $root/data/lead_profiles/openacc_part22_lead.csv
vehicles = 10
av = "2,6"
controller = linear_acc
seed = 1..$n
GRID
declare -A rate
for w in 1 2; do
  start=$(date +%s.%N)
  "$bin" sweep --grid "$work/grid.txt" --out "$work/w$w" --workers "$w" --progress lines > "$work/w$w.log" 2>&1
  end=$(date +%s.%N)
  secs=$(echo "$end - $start" | bc -l)
  rate[$w]=$(echo "$n * 60 / $secs" | bc -l)
  printf 'sweep of %d SUMO points, %d worker(s): %6.1f s wall, %6.1f points/min\n' "$n" "$w" "$secs" "${rate[$w]}"
done
cmp -s "$work/w1/results.csv" "$work/w2/results.csv" && same="identical" || same="DIFFERENT"
printf 'speedup 2 vs 1 workers: %.2fx (results.csv %s; %d cores, load average %s)\n' \
  "$(echo "${rate[2]} / ${rate[1]}" | bc -l)" "$same" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)"
