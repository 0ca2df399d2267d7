#!/usr/bin/env python3
"""Per-session statistics of the CIRCLES I-24 drives (data/circles-i24-train/SPLIT.md).

Usage: tools/data/circles_session_stats.py [DIR]   (default: data/circles-i24-train)
A session is the timestamp prefix of the file name (YYYY-MM-DD-hh-mm-ss); its files are its drives.
Speeds are Velocity/3.6 [m/s] (Velocity is km/h, see PROVENANCE.md); durations are the sum over the
drives of (last Time - first Time); "below 10 m/s" is the share of samples with speed < 10 m/s.
Prints a Markdown table, one row per session, in time order, and, when DIR/split.csv exists, one
row per split (train, validation, test). Standard library only.
"""
import csv
import os
import sys
from collections import defaultdict


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "data/circles-i24-train"
    sessions = defaultdict(lambda: {"files": 0, "duration_s": 0.0, "speeds": []})
    splits = defaultdict(lambda: {"files": 0, "duration_s": 0.0, "speeds": [], "sessions": set()})
    split_of = {}
    if os.path.exists(os.path.join(folder, "split.csv")):
        with open(os.path.join(folder, "split.csv"), newline="") as f:
            split_of = {r["file"]: r["split"] for r in csv.DictReader(f)}
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".csv") or "_masterArray_" not in name:
            continue
        with open(os.path.join(folder, name), newline="") as f:
            rows = list(csv.DictReader(f))
        s = sessions[name.split("_masterArray_")[0]]
        s["files"] += 1
        s["duration_s"] += float(rows[-1]["Time"]) - float(rows[0]["Time"])
        s["speeds"] += [float(r["Velocity"]) / 3.6 for r in rows if r["Velocity"]]
        if name in split_of:
            p = splits[split_of[name]]
            p["files"] += 1
            p["duration_s"] += float(rows[-1]["Time"]) - float(rows[0]["Time"])
            p["speeds"] += [float(r["Velocity"]) / 3.6 for r in rows if r["Velocity"]]
            p["sessions"].add(name.split("_masterArray_")[0])
    print("| session | drives | duration (s) | mean speed (m/s) | min (m/s) | max (m/s) | share below 10 m/s |")
    print("|---|---|---|---|---|---|---|")
    for key in sorted(sessions):
        s = sessions[key]
        v = s["speeds"]
        below = sum(1 for x in v if x < 10.0) / len(v)
        print(f"| {key} | {s['files']} | {s['duration_s']:.1f} | {sum(v) / len(v):.2f} | {min(v):.2f} | "
              f"{max(v):.2f} | {100 * below:.1f} % |")

    if splits:
        print()
        print("| split | sessions | drives | duration (s) | mean speed (m/s) | share below 10 m/s |")
        print("|---|---|---|---|---|---|")
        for key in ("train", "validation", "test"):
            p = splits[key]
            v = p["speeds"]
            below = sum(1 for x in v if x < 10.0) / len(v)
            print(f"| {key} | {len(p['sessions'])} | {p['files']} | {p['duration_s']:.1f} | {sum(v) / len(v):.2f} | "
                  f"{100 * below:.1f} % |")


if __name__ == "__main__":
    main()
