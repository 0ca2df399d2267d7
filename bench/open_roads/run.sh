#!/usr/bin/env bash
# Open-road benchmark (issue 12 point 4): the freeway with an on-ramp and the two-lane ring, humans
# only and with FollowerStopper, PI with saturation and the LSTM (phi = pi/2) at 1, 5 and 10 %
# penetration. Every run: SUMO, --step-length 0.1 (the LSTM's own rate; 3x fewer ticks than 1/30 s),
# seed 1, timeseries every 1 s. Then summarize.py writes the table and learn2drive plot the
# time-space diagrams per lane (one colour scale per scenario).
#   bench/open_roads/run.sh [OUT_DIR (default out/open_roads)] [JOBS (default 2)]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$here/../.."
bin="${L2D_BIN:-$root/build/tools/learn2drive}"
out="${1:-$root/out/open_roads}"
jobs="${2:-2}"
mkdir -p "$out/freeway" "$out/ring2"
runs=()
for scenario in freeway ring2; do
  runs+=("$scenario humans idm 0")
  for controller in follower_stopper pi_saturation lstm; do
    for p in 0.01 0.05 0.10; do runs+=("$scenario $controller-$p $controller $p"); done
  done
done
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -L 1 bash -c '
  scenario=$0 label=$1 controller=$2 p=$3
  dir='"$out"'/$scenario/$label
  [ -f "$dir/manifest.json" ] && exit 0
  duration=900; [ "$scenario" = ring2 ] && duration=600
  args=(run --scenario "$scenario" --duration "$duration" --step-length 0.1 --seed 1 --timeseries-dt 1 --out "$dir")
  if [ "$p" != 0 ]; then args+=(--controller "$controller" --penetration "$p" --phi pi/2); fi
  # FollowerStopper with its desired speed r the 30 s mean of its leader'"'"'s speed (as in the platoon
  # benchmark): its fixed default r = 4 m/s is a ring setting and would crawl on a freeway.
  [ "$controller" = follower_stopper ] && args+=(--controller-param r_window_s=30)
  [ "$scenario" = ring2 ] && args+=(--timespace-every 1)  # ring positions wrapped into [0, L)
  '"$bin"' "${args[@]}" > "$dir.log" 2>&1 || { rc=$?; [ $rc = 3 ] || { echo "failed: $dir (exit $rc)"; exit 1; }; }
  echo "done: $scenario $label"'
python3 "$here/summarize.py" "$out" > "$out/open_roads.md"
for scenario in freeway ring2; do
  dirs=("$out/$scenario/humans" "$out/$scenario/follower_stopper-0.10" "$out/$scenario/pi_saturation-0.10" "$out/$scenario/lstm-0.10")
  "$bin" plot "${dirs[@]}" --time-space "$out/$scenario/timespace.png" --dpi 110 \
      --labels "humans only,FollowerStopper 10 %,PI with saturation 10 %,LSTM pi/2 10 %" > /dev/null
done
cat "$out/open_roads.md"
