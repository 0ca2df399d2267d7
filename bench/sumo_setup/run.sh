#!/usr/bin/env bash
# SUMO set-up time against vehicle count (issue 13 point 9, F17): `run` of the platoon with N
# vehicles for 0.1 s (3 ticks), no timeseries, so its wall time is the set-up: the scenario, the
# network sources and netconvert, SUMO loading the routes and inserting every vehicle at t = 0, the
# bridge admitting them, then the outputs. Prints seconds, and milliseconds per vehicle, per N; a
# linear set-up keeps ms/vehicle about flat, a quadratic one grows it with N.
#   bench/sumo_setup/run.sh [N ...]          (default 100 1000 5000 20000)
#   bench/sumo_setup/run.sh --ring [N ...]   the ring instead, 10 m of lane per vehicle (default
#                                            1000 4000 8000 10000; --ring-length is capped at 100 km)
#   L2D_BIN=path/to/learn2drive bench/sumo_setup/run.sh   (another build, e.g. an older commit)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${L2D_BIN:-$here/../../build/tools/learn2drive}"
scenario=(--scenario platoon)
ring=0
if [ "${1:-}" = "--ring" ]; then ring=1; shift; fi
sizes=("$@")
if [ ${#sizes[@]} -eq 0 ]; then
  if [ $ring = 1 ]; then sizes=(1000 4000 8000 10000); else sizes=(100 1000 5000 20000); fi
fi
scratch="$(mktemp -d "${TMPDIR:-/tmp}/l2d-sumo-setup.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT
printf '%8s %10s %14s\n' vehicles "wall [s]" "ms / vehicle"
for n in "${sizes[@]}"; do
  start=$(date +%s.%N)
  if [ $ring = 1 ]; then scenario=(--scenario ring --ring-length $((n * 10))); fi
  "$bin" run "${scenario[@]}" --vehicles "$n" --duration 0.1 --no-timeseries --out "$scratch/run_$n" > /dev/null
  end=$(date +%s.%N)
  awk -v n="$n" -v a="$start" -v b="$end" 'BEGIN { printf "%8d %10.2f %14.3f\n", n, b - a, 1000 * (b - a) / n }'
  rm -rf "$scratch/run_$n"
done
