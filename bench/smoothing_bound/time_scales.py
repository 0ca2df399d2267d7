#!/usr/bin/python3
"""At which time scales the followers' speed variance lies: what smoothing the waves alone can buy.

Issue 11 point 7 asks for the followers' speed std at phi = pi/2 to be at most 0.9 x that behind a
human AV. The std is taken over a whole drive (12-13 min), so it holds the drive's slow speed
changes as well as its short waves. This script splits each follower's speed v(t), in runs with the
human-IDM AV, into a slow part, the centred moving average M_W(t) over W seconds, and the rest
v - M_W (for W = 30 s that rest is the benchmark's "followers' oscillation"), over the ticks whose
window lies inside the run, and prints per drive and W

    remaining = std(M_W) / std(v)                                         [1]

averaged over the followers (std(v) over every tick, as the benchmark's followers' speed std):
the followers' std ratio that an AV would reach if it removed every speed change faster than W
and left the slower ones as they are. If `remaining` is above 0.9 at some W, the target needs
the AV to absorb speed changes slower than W, which takes gap swings of the order of the speed
change times W.

Input: run folders of `learn2drive run --scenario platoon ... --controller idm` (their
timeseries.csv: t_s, vehicle, role, ..., speed_mps); followers are the humans behind the first AV.
Only the Python standard library.

    bench/smoothing_bound/time_scales.py [--windows 30,60,120,240] RUN_DIR ...
"""
import argparse
import csv
import math
import os

from bench_input import fail, number_list


def read_run(run_dir):
    """Returns (dt_s, {vehicle: [speeds]}) of the followers behind the first AV, in vehicle order."""
    path = os.path.join(run_dir, "timeseries.csv")
    if not os.path.isfile(path):
        fail(f"{path}: no such file (give run folders of learn2drive run)")
    speeds, roles, times = {}, {}, []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        for col in ("t_s", "vehicle", "role", "speed_mps"):
            if col not in (reader.fieldnames or []):
                fail(f"{path}: no column '{col}'")
        for row in reader:
            vid = row["vehicle"]
            if vid not in speeds:
                speeds[vid], roles[vid] = [], row["role"]
            speeds[vid].append(float(row["speed_mps"]))
            if not times or times[-1] != row["t_s"]:
                times.append(row["t_s"])
    if len(times) < 3:
        fail(f"{path}: fewer than 3 ticks")
    dt = float(times[1]) - float(times[0])
    order = list(speeds)
    avs = [i for i, v in enumerate(order) if roles[v] == "av"]
    if not avs:
        fail(f"{path}: no AV")
    followers = [v for v in order[avs[0] + 1:] if roles[v] == "human"]
    if not followers:
        fail(f"{path}: no human behind the first AV")
    return dt, {v: speeds[v] for v in followers}


def std(xs):
    m = sum(xs) / len(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / len(xs))


def moving_average(v, w):
    """Centred mean over w ticks (w odd) at the ticks whose window lies inside the run."""
    h = w // 2
    s = sum(v[:w])
    out = [s / w]
    for i in range(h + 1, len(v) - h):
        s += v[i + h] - v[i - h - 1]
        out.append(s / w)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--windows", default="30,60,120,240", help="moving-average windows W [s], comma separated")
    ap.add_argument("runs", nargs="+", help="run folders (timeseries.csv inside)")
    a = ap.parse_args()
    windows = number_list(a.windows, "--windows")
    if any(not (w > 0) for w in windows):
        fail("--windows: every window must be > 0 s")
    print("run | followers | followers' speed std (m/s) | " +
          " | ".join(f"remaining W={w:g} s" for w in windows))
    for run in a.runs:
        dt, followers = read_run(run)
        stds = {vid: std(v) for vid, v in followers.items()}
        total = sum(stds.values()) / len(stds)
        cells = []
        for w_s in windows:
            w = int(round(w_s / dt)) | 1
            ratios = []
            for vid, v in followers.items():
                if w >= len(v):
                    fail(f"{run}: window {w_s:g} s is longer than the run")
                ratios.append(std(moving_average(v, w)) / stds[vid])
            cells.append(f"{sum(ratios) / len(ratios):.3f}")
        print(f"{os.path.basename(os.path.normpath(run))} | {len(followers)} | {total:.3f} | " + " | ".join(cells))


if __name__ == "__main__":
    main()
