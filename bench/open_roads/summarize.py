#!/usr/bin/env python3
"""Table of the open-road benchmark (bench/open_roads/run.sh): per scenario and run, from each run's
summary.csv and timeseries.csv (rows every 1 s):
  vehicles        vehicles that entered the network; arrived: of them, those that left it
  travel_s        mean time in the network of the vehicles that arrived [s]
  speed_mps       mean speed over every vehicle-second
  wave_std_mps    freeway: std of the speed of the vehicle-seconds 1500-2900 m (upstream of the
                  merge, where the waves travel) after 300 s; ring2: std over every vehicle-second
                  after 120 s. Falls when the waves are damped.
  fuel_l_100km    total fuel / total distance, litres per 100 km (fuel density 0.745 kg/l)
  humans_std_mps  mean over the humans of each one's speed std (summary.csv)
  avs             AVs among the vehicles; collisions over all
  cutins_per_av_h cut-ins per AV-hour: between two samples of an AV in the same lane, a new leader
                  with the gap more than 10 m shorter (a vehicle changed into the AV's gap)
Usage: summarize.py OUT_DIR (prints Markdown; also writes OUT_DIR/open_roads.csv)."""
import csv
import math
import os
import sys

ORDER = ["humans"] + [f"{c}-{p}" for c in ("follower_stopper", "pi_saturation", "lstm") for p in ("0.01", "0.05", "0.10")]
NAMES = {"follower_stopper": "FollowerStopper", "pi_saturation": "PI with saturation", "lstm": "LSTM pi/2"}


def run_figures(scenario, run_dir):
    summary = list(csv.DictReader(open(os.path.join(run_dir, "summary.csv"))))
    arrived = [r for r in summary if r["arrive_s"]]
    fuel_g = sum(float(r["total_fuel_g"] or 0) for r in summary)
    n = s = s2 = 0
    w_n = w_s = w_s2 = 0
    distance_m = 0.0
    last_pos = {}
    av_prev = {}  # AV id -> (t_s, lane, leader, gap_m) of its previous sample
    av_s = 0.0
    cutins = 0
    for r in csv.DictReader(open(os.path.join(run_dir, "timeseries.csv"))):
        v, t, x = float(r["speed_mps"]), float(r["t_s"]), float(r["position_m"])
        n += 1
        s += v
        in_window = (1500 <= x < 2900 and t >= 300) if scenario == "freeway" else t >= 120
        if in_window:
            w_n += 1
            w_s += v
            w_s2 += v * v
        vid = r["vehicle"]
        if vid in last_pos:
            distance_m += max(0.0, x - last_pos[vid])
        last_pos[vid] = x
        if r["role"] == "av":
            gap = float(r["gap_m"]) if r["gap_m"] else None
            prev = av_prev.get(vid)
            if prev is not None:
                av_s += t - prev[0]
                if (r["lane"] == prev[1] and r["leader"] and prev[2] and r["leader"] != prev[2]
                        and gap is not None and prev[3] is not None and gap < prev[3] - 10.0):
                    cutins += 1
            av_prev[vid] = (t, r["lane"], r["leader"], gap)
    wave_mean = w_s / w_n if w_n else float("nan")
    humans = [float(r["speed_std_mps"]) for r in summary if r["role"] == "human"]
    return {
        "vehicles": len(summary),
        "arrived": len(arrived),
        "avs": sum(1 for r in summary if r["role"] == "av"),
        "travel_s": sum(float(r["time_in_network_s"]) for r in arrived) / len(arrived) if arrived else float("nan"),
        "speed_mps": s / n,
        "wave_std_mps": math.sqrt(max(0.0, w_s2 / w_n - wave_mean ** 2)) if w_n else float("nan"),
        "fuel_l_100km": (fuel_g / 745.0) / (distance_m / 1e5) if distance_m > 0 else float("nan"),
        "humans_std_mps": sum(humans) / len(humans),
        "collisions": sum(int(r["collisions"]) for r in summary),
        "cutins_per_av_h": cutins / av_s * 3600.0 if av_s > 0 else float("nan"),
    }


def main():
    out = sys.argv[1]
    cols = ["vehicles", "arrived", "avs", "travel_s", "speed_mps", "wave_std_mps", "fuel_l_100km", "humans_std_mps", "collisions",
            "cutins_per_av_h"]
    rows = []
    for scenario in ("freeway", "ring2"):
        for label in ORDER:
            d = os.path.join(out, scenario, label)
            if os.path.exists(os.path.join(d, "manifest.json")):
                rows.append((scenario, label, run_figures(scenario, d)))
    with open(os.path.join(out, "open_roads.csv"), "w") as f:
        f.write("scenario,run," + ",".join(cols) + "\n")
        for scenario, label, m in rows:
            f.write(f"{scenario},{label}," + ",".join(f"{m[c]:.6g}" for c in cols) + "\n")
    for scenario in ("freeway", "ring2"):
        print(f"\n**{scenario}**\n")
        print("| run | vehicles | arrived | AVs | travel time s | mean speed m/s | wave speed std m/s | fuel l/100 km | humans' speed std m/s | collisions | cut-ins per AV-hour |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for sc, label, m in rows:
            if sc != scenario:
                continue
            name = "humans only" if label == "humans" else f"{NAMES[label.split('-')[0]]} {float(label.split('-')[1]) * 100:.0f} %"
            print(f"| {name} | {m['vehicles']} | {m['arrived']} | {m['avs']} | {m['travel_s']:.1f} | {m['speed_mps']:.2f} | "
                  f"{m['wave_std_mps']:.2f} | {m['fuel_l_100km']:.2f} | {m['humans_std_mps']:.2f} | {m['collisions']} | "
                  + ("-" if m["avs"] == 0 else f"{m['cutins_per_av_h']:.1f}") + " |")


if __name__ == "__main__":
    main()
