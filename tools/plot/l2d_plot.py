#!/usr/bin/python3
"""Plots of learn2drive sweeps and of `learn2drive reproduce` (Python 3 + Debian's matplotlib).

    l2d_plot.py reproduce --dir DIR --out PLOTS   all plots of a reproduce (or sweep) directory
    l2d_plot.py check-png FILE... [--min-kb K]    exit 1 unless each file is a non-blank PNG
    l2d_plot.py time-space --vmin 0 --vmax V [--av-ids v2,v27] --plot CSV PNG TITLE [--plot ...]
                                                  time-space diagrams (position against time, coloured
                                                  by speed on ONE fixed scale [vmin, vmax] for all plots)

Reads DIR/results.csv (learn2drive sweep's merged table: the point's options as columns, then
summary.csv's columns) and the points' DIR/points/<point_id>/timeseries.csv. Writes:
    profiles_<n>veh.png   speed and spacing over time per phi (AV-to-front spacing highlighted)
    bars_<n>veh.png       energy indicator and mean speed per vehicle and phi
    headway_bars.png      mean time headway per vehicle and phi, one panel per platoon size
    phi_transition.png    followers' mean speed and the AV's energy over phi (the densest phi grid)
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TABLE_PHIS = ("0", "pi/4", "pi/2")
AV_COLOUR = "#d62728"


def phi_value(text):
    """A phi option as radians: a number, or [k*]pi[/n] as learn2drive run accepts it."""
    s = text.replace(" ", "")
    if "pi" not in s:
        return float(s)
    before, after = s.split("pi", 1)
    k = -1.0 if before == "-" else float(before[:-1]) if before else 1.0
    n = float(after[1:]) if after else 1.0
    return k * math.pi / n


def phi_label(text):
    """'phi = pi/4' with the angle as a multiple of pi when it is one."""
    x = phi_value(text)
    for den in (1, 2, 3, 4, 6, 8, 12, 24):
        num = x * den / math.pi
        if abs(num - round(num)) < 1e-9:
            num = int(round(num))
            if num == 0:
                return "φ = 0"
            top = "π" if num == 1 else f"{num}π"
            return f"φ = {top}" if den == 1 else f"φ = {top}/{den}"
    return f"φ = {x:.3f}"


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def group_points(rows):
    """{vehicles: {phi text: [rows of that point, vehicle order]}} (one point per size and phi)."""
    out = {}
    for r in rows:
        size = r.get("vehicles") or "all"
        out.setdefault(size, {}).setdefault(r.get("phi", "0"), []).append(r)
    for by_phi in out.values():
        for phi in list(by_phi):
            ids = {r["point_id"] for r in by_phi[phi]}
            if len(ids) > 1:  # several points share size and phi: keep the first (e.g. seeds)
                first = by_phi[phi][0]["point_id"]
                by_phi[phi] = [r for r in by_phi[phi] if r["point_id"] == first]
    return out


def table_phis(by_phi):
    chosen = [p for p in TABLE_PHIS if p in by_phi]
    if len(chosen) < 2:
        chosen = sorted(by_phi, key=phi_value)
    return chosen


def sizes_sorted(groups):
    return sorted(groups, key=lambda s: (not s.isdigit(), int(s) if s.isdigit() else 0))


def read_timeseries(path):
    """{vehicle: {'role', 't', 'speed', 'gap'}} in first-seen vehicle order."""
    series = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            v = series.setdefault(r["vehicle"], {"role": r["role"], "t": [], "speed": [], "gap": []})
            v["t"].append(float(r["t_s"]))
            v["speed"].append(number(r["speed_mps"]))
            v["gap"].append(number(r["gap_m"]))
    return series


def plot_profiles(size, by_phi, points_dir, out_dir):
    phis = table_phis(by_phi)
    fig, axes = plt.subplots(2, len(phis), figsize=(5 * len(phis), 7), sharex=True, sharey="row", squeeze=False)
    for col, phi in enumerate(phis):
        ts = read_timeseries(os.path.join(points_dir, by_phi[phi][0]["point_id"], "timeseries.csv"))
        human_colours = iter(plt.cm.viridis([i / max(1, len(ts)) for i in range(len(ts))]))
        for vid, s in ts.items():
            is_av = s["role"] == "av"
            colour = AV_COLOUR if is_av else next(human_colours)
            style = dict(color=colour, lw=2.2 if is_av else 0.9, zorder=3 if is_av else 2)
            axes[0][col].plot(s["t"], s["speed"], label=f"{vid} ({s['role']})", **style)
            if s["role"] != "lead":
                label = f"{vid}: AV-to-front spacing" if is_av else f"{vid} ({s['role']})"
                axes[1][col].plot(s["t"], s["gap"], label=label, **style)
        axes[0][col].set_title(f"{size} vehicles, {phi_label(phi)}")
        axes[1][col].set_xlabel("time (s)")
    axes[0][0].set_ylabel("speed (m/s)")
    axes[1][0].set_ylabel("spacing to the vehicle in front (m)")
    axes[0][-1].legend(fontsize=7, loc="upper right", ncol=2)
    axes[1][-1].legend(fontsize=7, loc="upper right", ncol=2)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out_dir, f"profiles_{size}veh.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def grouped_bars(ax, by_phi, phis, column, vehicles=None):
    vehicles = vehicles or [r["vehicle"] for r in by_phi[phis[0]]]
    width = 0.8 / len(phis)
    colours = plt.cm.plasma([0.15 + 0.7 * i / max(1, len(phis) - 1) for i in range(len(phis))])
    for i, phi in enumerate(phis):
        values = {r["vehicle"]: number(r.get(column)) for r in by_phi[phi]}
        xs = [j + (i - (len(phis) - 1) / 2) * width for j in range(len(vehicles))]
        ax.bar(xs, [values.get(v, float("nan")) for v in vehicles], width, label=phi_label(phi), color=colours[i])
    roles = {r["vehicle"]: r["role"] for r in by_phi[phis[0]]}
    ax.set_xticks(range(len(vehicles)))
    ax.set_xticklabels([f"{v}\n({roles.get(v, '')})" for v in vehicles])
    ax.grid(axis="y", alpha=0.3)


def plot_bars(size, by_phi, out_dir):
    phis = table_phis(by_phi)
    fig, (ax_e, ax_v) = plt.subplots(1, 2, figsize=(12, 4.5))
    grouped_bars(ax_e, by_phi, phis, "energy_indicator_m2ps4")
    ax_e.set_ylabel("energy indicator (m²/s⁴)")
    ax_e.set_title(f"Acceleration energy, {size} vehicles")
    grouped_bars(ax_v, by_phi, phis, "mean_speed_mps")
    ax_v.set_ylabel("mean speed (m/s)")
    ax_v.set_title(f"Mean speed, {size} vehicles")
    for ax in (ax_e, ax_v):
        ax.set_xlabel("vehicle")
        ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out_dir, f"bars_{size}veh.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_headway(groups, out_dir):
    sizes = sizes_sorted(groups)
    fig, axes = plt.subplots(1, len(sizes), figsize=(5.5 * len(sizes), 4.5), squeeze=False)
    for ax, size in zip(axes[0], sizes):
        by_phi = groups[size]
        phis = table_phis(by_phi)
        followers = [r["vehicle"] for r in by_phi[phis[0]] if r["role"] != "lead"]
        grouped_bars(ax, by_phi, phis, "mean_time_headway_s", followers)
        ax.set_title(f"{size} vehicles")
        ax.set_xlabel("vehicle")
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("mean time headway (s)")
    fig.tight_layout()
    path = os.path.join(out_dir, "headway_bars.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_transition(groups, out_dir):
    size = max(groups, key=lambda s: len(groups[s]))  # the densest phi grid
    by_phi = groups[size]
    phis = sorted(by_phi, key=phi_value)
    xs = [phi_value(p) for p in phis]
    first = by_phi[phis[0]]
    fig, (ax_v, ax_e) = plt.subplots(1, 2, figsize=(12, 4.5))
    followers = [r["vehicle"] for r in first if r["role"] == "human"]
    avs = [r["vehicle"] for r in first if r["role"] == "av"]
    for v in followers:
        ys = [next((number(r["mean_speed_mps"]) for r in by_phi[p] if r["vehicle"] == v), float("nan")) for p in phis]
        ax_v.plot(xs, ys, marker="o", label=v)
    for v in avs:
        ys = [next((number(r["energy_indicator_m2ps4"]) for r in by_phi[p] if r["vehicle"] == v), float("nan")) for p in phis]
        ax_e.plot(xs, ys, marker="s", color=AV_COLOUR, label=f"{v} (AV)")
    ticks = [p * math.pi / 12 for p in range(0, 7)]
    for ax in (ax_v, ax_e):
        ax.set_xticks(ticks)
        ax.set_xticklabels(["0", "π/12", "π/6", "π/4", "π/3", "5π/12", "π/2"])
        ax.set_xlabel("social value orientation φ (rad)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    ax_v.set_ylabel("follower mean speed (m/s)")
    ax_v.set_title(f"Followers' mean speed over φ, {size} vehicles")
    ax_e.set_ylabel("AV energy indicator (m²/s⁴)")
    ax_e.set_title(f"AV acceleration energy over φ, {size} vehicles")
    fig.tight_layout()
    path = os.path.join(out_dir, "phi_transition.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def reproduce(args):
    rows = read_csv(os.path.join(args.dir, "results.csv"))
    if not rows:
        sys.exit(f"l2d_plot: {args.dir}/results.csv has no rows")
    os.makedirs(args.out, exist_ok=True)
    groups = group_points(rows)
    points_dir = os.path.join(args.dir, "points")
    made = []
    for size in sizes_sorted(groups):
        made.append(plot_profiles(size, groups[size], points_dir, args.out))
        made.append(plot_bars(size, groups[size], args.out))
    made.append(plot_headway(groups, args.out))
    made.append(plot_transition(groups, args.out))
    for p in made:
        print(p)


def check_png(args):
    import matplotlib.image as mpimg

    bad = 0
    for path in args.files:
        with open(path, "rb") as f:
            head = f.read(8)
        size_kb = os.path.getsize(path) / 1024
        problem = None
        if head != b"\x89PNG\r\n\x1a\n":
            problem = "no PNG signature"
        elif size_kb < args.min_kb:
            problem = f"only {size_kb:.1f} KB"
        else:
            img = mpimg.imread(path)
            if img.ndim < 2 or img.shape[0] < 100 or img.shape[1] < 100:
                problem = f"tiny image {img.shape}"
            elif float(img.reshape(-1, img.shape[-1] if img.ndim == 3 else 1).std(axis=0).max()) < 1e-3:
                problem = "a single colour"
        if problem:
            bad += 1
            print(f"{path}: {problem}")
        else:
            print(f"{path}: ok ({size_kb:.0f} KB)")
    sys.exit(1 if bad else 0)


def time_space(args):
    """Each --plot CSV (t_s,vehicle,position_m or ring_position_m,speed_mps; run --timespace-every)
    becomes a PNG: one line per vehicle, coloured by speed, AVs (--av-ids) drawn over them in black."""
    from matplotlib.collections import LineCollection
    import numpy as np

    av_ids = set(filter(None, (args.av_ids or "").split(",")))
    cmap = plt.get_cmap("viridis_r")
    norm = matplotlib.colors.Normalize(vmin=args.vmin, vmax=args.vmax)
    for csv_path, png, title in args.plot:
        tracks = {}
        with open(csv_path, newline="") as f:
            reader = csv.DictReader(f)
            pos_col = "position_m" if "position_m" in reader.fieldnames else "ring_position_m"
            for row in reader:
                tracks.setdefault(row["vehicle"], []).append(
                    (float(row["t_s"]), float(row[pos_col]), float(row["speed_mps"])))
        if not tracks:
            sys.exit(f"l2d_plot: {csv_path}: no samples")
        fig, ax = plt.subplots(figsize=(10, 6), dpi=110)
        segments, colours, av_lines = [], [], []
        t_max = 0.0
        for vid, samples in tracks.items():
            a = np.asarray(samples)
            t_max = max(t_max, a[-1, 0])
            pts = a[:, :2]
            if len(pts) < 2:
                continue
            segments.extend(np.stack([pts[:-1], pts[1:]], axis=1))
            colours.extend(0.5 * (a[:-1, 2] + a[1:, 2]))
            if vid in av_ids:
                av_lines.append(pts)
        lc = LineCollection(segments, cmap=cmap, norm=norm, linewidths=0.6, rasterized=True)
        lc.set_array(np.asarray(colours))
        ax.add_collection(lc)
        for k, pts in enumerate(av_lines):
            ax.plot(pts[:, 0], pts[:, 1], color="black", lw=0.9, label="AVs" if k == 0 else None)
        ax.autoscale()
        ax.set_xlim(0, t_max)
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("position along the lane (m)" if pos_col == "position_m" else "position on the ring (m)")
        ax.set_title(title, fontsize=10)
        if av_lines:
            ax.legend(loc="upper left", fontsize=8)
        fig.colorbar(lc, ax=ax, label=f"speed (m/s), fixed scale {args.vmin:g}-{args.vmax:g}")
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(png)), exist_ok=True)
        fig.savefig(png)
        plt.close(fig)
        print(png)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("reproduce", help="all plots of a reproduce/sweep directory")
    p.add_argument("--dir", required=True, help="directory with results.csv and points/")
    p.add_argument("--out", required=True, help="directory of the PNG files")
    p.set_defaults(fn=reproduce)
    c = sub.add_parser("check-png", help="check PNG files are valid and not blank")
    c.add_argument("files", nargs="+")
    c.add_argument("--min-kb", type=float, default=10)
    c.set_defaults(fn=check_png)
    ts = sub.add_parser("time-space", help="time-space diagrams on one fixed speed colour scale")
    ts.add_argument("--plot", nargs=3, action="append", required=True, metavar=("CSV", "PNG", "TITLE"))
    ts.add_argument("--vmin", type=float, default=0.0, help="speed at the bottom of the colour scale (m/s)")
    ts.add_argument("--vmax", type=float, required=True, help="speed at the top of the colour scale (m/s)")
    ts.add_argument("--av-ids", default="", help="vehicles drawn in black, comma separated (v2,v27)")
    ts.set_defaults(fn=time_space)
    args = parser.parse_args()
    args.fn(args)


if __name__ == "__main__":
    main()
