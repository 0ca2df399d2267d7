#!/usr/bin/env python3
"""Time-space diagrams of ring runs: position on the ring [m] against time [s], coloured by speed.

usage: ring_time_space.py CSV TITLE [CSV TITLE ...]
Each CSV (t_s,vehicle,ring_position_m,speed_mps, written by `learn2drive ring-benchmark`) becomes
CSV with .png in place of .csv."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot(path, title):
    t, x, v = [], [], []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t.append(float(row["t_s"]))
            x.append(float(row["ring_position_m"]))
            v.append(float(row["speed_mps"]))
    if not t:
        raise SystemExit(f"{path}: no samples")
    fig, ax = plt.subplots(figsize=(9, 4.5), dpi=110)
    points = ax.scatter(t, x, c=v, s=1.0, cmap="viridis_r", vmin=0.0, vmax=max(v) if max(v) > 0 else 1.0,
                        rasterized=True)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("position on the ring (m)")
    ax.set_title(title, fontsize=10)
    ax.set_xlim(min(t), max(t))
    fig.colorbar(points, ax=ax, label="speed (m/s)")
    fig.tight_layout()
    out = path[:-4] + ".png" if path.endswith(".csv") else path + ".png"
    fig.savefig(out)
    plt.close(fig)


def main(argv):
    if len(argv) < 3 or len(argv) % 2 == 0:
        raise SystemExit(__doc__)
    for k in range(1, len(argv), 2):
        plot(argv[k], argv[k + 1])


if __name__ == "__main__":
    main(sys.argv)
