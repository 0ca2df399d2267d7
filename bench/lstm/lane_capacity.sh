#!/usr/bin/env bash
# The gap each car-following model settles at behind a lead at a constant speed, and the lane
# capacity that gap allows: two-vehicle platoons (Euler engine, 600 s) behind a lead holding 5, 10,
# 15, 20, 25 or 30 m/s; the follower (v2) is the shipped LSTM at phi 0 and pi/2, the calibrated I-24
# human (controller idm with data/idm_params/circles_i24.csv) or idm_sumo (SUMO's IDM with the
# paper's human parameters, tau 1 s, but v0 = 40 m/s so that it can hold 30 m/s), all with the
# safety filter as `run` applies it. Prints, per speed and model, the gap at the end [m], the time
# gap gap / v [s] and the flow a lane of such vehicles carries, q = 3600 v / (gap + 5 m) [veh/h]
# (5 m: the vehicle length of the generated platoon).
#   bench/lstm/lane_capacity.sh [OUT_DIR (default out/lane_capacity)]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$here/../.."
bin="${L2D_BIN:-$root/build/tools/learn2drive}"
out="${1:-$root/out/lane_capacity}"
mkdir -p "$out"
speeds="5 10 15 20 25 30"
for v in $speeds; do
  lead="$out/lead_$v.csv"
  awk -v v="$v" 'BEGIN { print "t_s,speed_mps"; for (k = 0; k <= 6000; ++k) printf "%.1f,%s\n", k * 0.1, v }' > "$lead"
  for model in lstm lstm_pi2 human idm_sumo; do
    dir="$out/${model}_$v"
    [ -f "$dir/manifest.json" ] && continue
    case $model in
      lstm) args=(--controller lstm) ;;
      lstm_pi2) args=(--controller lstm --phi pi/2) ;;
      human) args=(--controller idm --idm-params "$root/data/idm_params/circles_i24.csv") ;;
      idm_sumo) args=(--controller idm_sumo --controller-param v0_mps=40) ;;
    esac
    "$bin" run --engine euler --vehicles 2 --av 2 "${args[@]}" --lead-profile "$lead" --duration 600 \
        --out "$dir" > "$dir.log" 2>&1
  done
done
python3 - "$out" $speeds <<'PY'
import csv, sys
out, speeds = sys.argv[1], [int(v) for v in sys.argv[2:]]
print("| lead speed m/s | " + " | ".join(f"{m} gap m / time gap s / veh/h" for m in ("LSTM phi 0", "LSTM pi/2", "I-24 human", "idm_sumo")) + " |")
print("|---|---|---|---|---|")
for v in speeds:
    cells = []
    for model in ("lstm", "lstm_pi2", "human", "idm_sumo"):
        rows = [r for r in csv.DictReader(open(f"{out}/{model}_{v}/timeseries.csv")) if r["vehicle"] == "v2"]
        gap, speed = float(rows[-1]["gap_m"]), float(rows[-1]["speed_mps"])
        cells.append(f"{gap:.1f} / {gap / v:.2f} / {3600 * speed / (gap + 5):.0f}")
    print(f"| {v} | " + " | ".join(cells) + " |")
PY
