#!/usr/bin/python3
"""The plotting tool of Learn2Drive (Python 3 + Debian's matplotlib): every plot of the project.

    l2d_plot.py runs RUN_DIR... [--out DIR] [--profiles FILE] [--time-space FILE]
                [--format png|svg|pdf] [--dpi N] [--vmin V] [--vmax V] [--labels A,B]
        speed and gap profiles and time-space diagrams of `learn2drive run` outputs
        (`learn2drive plot` runs this). Writes DIR/profiles.<format> and DIR/timespace.<format>,
        or the files named by --profiles / --time-space (format from their extension).
    l2d_plot.py reproduce --dir DIR --out PLOTS [--format F] [--dpi N]
        the plots of `learn2drive reproduce` (or a sweep over phi and platoon size)
    l2d_plot.py time-space [--vmin 0] [--vmax V] [--av-ids v2,v27] [--dpi N] --plot CSV OUT TITLE [...]
        one time-space diagram per CSV (`learn2drive ring-benchmark` and `platoon-benchmark`)
    l2d_plot.py check FILE... [--min-kb K]
        exit 1 unless each file is a valid, non-blank PNG, a parseable SVG or a complete PDF

Inputs: timeseries.csv (t_s, vehicle, role, position_m, speed_mps, gap_m, ...) and timespace.csv
(t_s, vehicle, position_m or ring_position_m, speed_mps); either may have a `lane` column, and
time-space diagrams then get one panel per lane. Roles of a timespace.csv-only run come from its
summary.csv. A ring's positions are wrapped in timespace.csv (ring_position_m) but not in
timeseries.csv (distance driven). Time-space diagrams colour position against time by speed on ONE scale for every
diagram of an invocation: [--vmin (default 0), --vmax (default the top speed over all inputs)].
Every AV has its own colour (AV_COLOURS), drawn over the humans. Bad input: one line on stderr
naming the file or option, exit 2.
"""
import argparse
import csv
import math
import os
import signal
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

FORMATS = ("png", "svg", "pdf")
DEFAULT_DPI = 150
TABLE_PHIS = ("0", "pi/4", "pi/2")
# One colour per AV, in platoon order, none of them in the viridis range the humans and the speed
# scale use; after the last one they repeat with a dashed line.
AV_COLOURS = ("#d62728", "#ff7f0e", "#e377c2", "#000000", "#8c564b", "#ff1493", "#800000", "#7f7f7f")
LEAD_COLOUR = "#404040"
HUMAN_CMAP = "viridis"
SPEED_CMAP = "viridis_r"
MAX_LEGEND_VEHICLES = 12  # above this, humans share one legend entry
EXIT_BAD_INPUT = 2


class BadInput(Exception):
    """Bad input: main() prints it as one line and exits 2."""


# ---------------------------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------------------------

def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def require_columns(path, fieldnames, needed):
    missing = [c for c in needed if c not in (fieldnames or [])]
    if missing:
        raise BadInput(f"{path}: no column {', '.join(missing)}")


def vehicle_order(vid):
    """v2 before v10, then other names with a number by prefix and number (h9 before h10; ring2 and
    freeway humans were sorted h0, h1, h10, ...), then the rest alphabetically."""
    stem = vid.rstrip("0123456789")
    digits = vid[len(stem):]
    if not digits:
        return (2, vid, 0)
    return (0 if stem == "v" else 1, stem, int(digits))


def lane_order(lane):
    return (0, int(lane), "") if lane.lstrip("-").isdigit() else (1, 0, lane)


def check_row(path, reader, r):
    """A row with as many cells as the header (a truncated file's last row has fewer: a traceback),
    its time a finite number."""
    if None in r or any(v is None for v in r.values()):
        raise BadInput(f"{path}:{reader.line_num}: a row whose cells do not match the header "
                       f"({len(reader.fieldnames)} columns): a truncated or damaged file")
    t = number(r["t_s"])
    if not math.isfinite(t):
        raise BadInput(f"{path}:{reader.line_num}: t_s '{r['t_s']}' is not a finite number")
    return t


def read_timeseries(path):
    """{vehicle: {'role', 't', 'pos', 'speed', 'gap', 'lane'}} from a timeseries.csv."""
    series = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        require_columns(path, reader.fieldnames, ("t_s", "vehicle", "role", "position_m", "speed_mps", "gap_m"))
        has_lane = "lane" in reader.fieldnames
        for r in reader:
            t = check_row(path, reader, r)
            vid = r["vehicle"]
            s = series.setdefault(vid, {"role": r["role"], "t": [], "pos": [], "speed": [], "gap": [], "lane": []})
            s["t"].append(t)
            s["pos"].append(number(r["position_m"]))
            s["speed"].append(number(r["speed_mps"]))
            s["gap"].append(number(r["gap_m"]))
            s["lane"].append(r["lane"] if has_lane else "")
    if not series:
        raise BadInput(f"{path}: no rows")
    return series


def read_timespace(path, roles=None):
    """{vehicle: {'role', 't', 'pos', 'speed', 'lane'}} from a timespace.csv (run --timespace-every),
    and whether its positions are on a ring."""
    roles = roles or {}
    series = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        fields = reader.fieldnames or []
        pos_col = "position_m" if "position_m" in fields else "ring_position_m"
        require_columns(path, fields, ("t_s", "vehicle", pos_col, "speed_mps"))
        has_lane = "lane" in fields
        for r in reader:
            t = check_row(path, reader, r)
            vid = r["vehicle"]
            s = series.setdefault(vid, {"role": roles.get(vid, "human"), "t": [], "pos": [], "speed": [], "lane": []})
            s["t"].append(t)
            s["pos"].append(number(r[pos_col]))
            s["speed"].append(number(r["speed_mps"]))
            s["lane"].append(r["lane"] if has_lane else "")
    if not series:
        raise BadInput(f"{path}: no samples")
    return series, pos_col == "ring_position_m"


def summary_roles(run_dir):
    path = os.path.join(run_dir, "summary.csv")
    if not os.path.isfile(path):
        return {}
    return {r["vehicle"]: r.get("role", "human") for r in read_csv(path) if "vehicle" in r}


class Run:
    """One run's outputs: profiles from timeseries.csv, time-space tracks from timespace.csv when
    there is one (its own sampling), else from timeseries.csv sampled every `every_s` seconds."""

    def __init__(self, run_dir, label, every_s):
        if not os.path.isdir(run_dir):
            raise BadInput(f"{run_dir}: no such directory")
        self.dir, self.label = run_dir, label
        ts_path = os.path.join(run_dir, "timeseries.csv")
        sp_path = os.path.join(run_dir, "timespace.csv")
        if not os.path.isfile(ts_path) and not os.path.isfile(sp_path):
            raise BadInput(f"{run_dir}: no timeseries.csv or timespace.csv")
        self.profiles = read_timeseries(ts_path) if os.path.isfile(ts_path) else None
        if os.path.isfile(sp_path):
            self.tracks, self.ring = read_timespace(sp_path, summary_roles(run_dir))
        else:
            if every_s is None:  # 1 s, or finer for runs shorter than 300 s
                span = max(s["t"][-1] - s["t"][0] for s in self.profiles.values())
                every_s = min(1.0, span / 300)
            self.tracks, self.ring = subsample(self.profiles, every_s), False

    def top_speed(self):
        return max((v for s in self.tracks.values() for v in s["speed"] if not math.isnan(v)), default=0.0)


def subsample(series, every_s):
    out = {}
    for vid, s in series.items():
        keep, due = [], 0.0
        for k, t in enumerate(s["t"]):
            if t + 1e-9 >= due or k == len(s["t"]) - 1:
                keep.append(k)
                due = t + every_s
        out[vid] = {key: ([s[key][k] for k in keep] if isinstance(s[key], list) else s[key]) for key in s}
    return out


# ---------------------------------------------------------------------------------------------
# Drawing (shared by every subcommand)
# ---------------------------------------------------------------------------------------------

def vehicle_styles(series):
    """{vehicle: line style}: each AV its own colour (thick), the lead dark grey, the humans along
    viridis in id order (platoon position on the generated scenarios, not on a SUMO road)."""
    ids = sorted(series, key=vehicle_order)
    humans = [v for v in ids if series[v]["role"] == "human"]
    styles, k = {}, 0
    for vid in ids:
        role = series[vid]["role"]
        if role == "av":
            styles[vid] = dict(color=AV_COLOURS[k % len(AV_COLOURS)], lw=2.0, zorder=4,
                               ls="-" if k < len(AV_COLOURS) else "--")
            k += 1
        elif role == "lead":
            styles[vid] = dict(color=LEAD_COLOUR, lw=1.2, zorder=3, ls="--")
        else:
            i = humans.index(vid)
            styles[vid] = dict(color=plt.get_cmap(HUMAN_CMAP)(0.9 * i / max(1, len(humans) - 1)), lw=0.9, zorder=2, ls="-")
    return styles


def profile_legend(series, styles):
    """Legend handles: every vehicle for short platoons; else the lead, each AV and one for the humans."""
    ids = sorted(series, key=vehicle_order)
    handles = []
    many = len(ids) > MAX_LEGEND_VEHICLES
    humans = [v for v in ids if series[v]["role"] == "human"]
    for vid in ids:
        role = series[vid]["role"]
        if many and role == "human":
            continue
        label = f"{vid} (AV)" if role == "av" else f"{vid} ({role})"
        handles.append(Line2D([], [], **styles[vid], label=label))
    if many and humans:
        handles.append(Line2D([], [], color=plt.get_cmap(HUMAN_CMAP)(0.45), lw=0.9,
                              label=f"humans {humans[0]}-{humans[-1]} (viridis in id order)"))
    return handles


def draw_profiles(ax_speed, ax_gap, series):
    """Speed and gap to the vehicle in front over time, one line per vehicle."""
    styles = vehicle_styles(series)
    for vid in sorted(series, key=vehicle_order):
        s = series[vid]
        ax_speed.plot(s["t"], s["speed"], **styles[vid])
        if s["role"] != "lead":
            ax_gap.plot(s["t"], s["gap"], **styles[vid])
    for ax in (ax_speed, ax_gap):
        ax.grid(alpha=0.3)
        ax.xaxis.set_major_locator(MaxNLocator(nbins=6))
    ax_gap.set_xlabel("time (s)")
    return profile_legend(series, styles)


def profiles_figure(columns, path, fmt, dpi):
    """columns: [(title, series)]; one column of (speed, gap) panels each, shared axes."""
    n = len(columns)
    fig, axes = plt.subplots(2, n, figsize=(4.8 * n + 1.0, 6.5), sharex="col", sharey="row", squeeze=False,
                             constrained_layout=True)
    handles, labels = [], set()
    for col, (title, series) in enumerate(columns):
        # Every run's vehicles in the legend, each label once (it had the last run's only).
        for h in draw_profiles(axes[0][col], axes[1][col], series) if series else []:
            if h.get_label() not in labels:
                labels.add(h.get_label())
                handles.append(h)
        axes[0][col].set_title(title, fontsize=10)
    axes[0][0].set_ylabel("speed (m/s)")
    axes[1][0].set_ylabel("gap to the vehicle in front (m)")
    axes[0][-1].legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    save(fig, path, fmt, dpi)


def lanes_of(tracks):
    # Lane -1 is off the lanes (a vehicle parked in a parkingArea: no position): no panel of its own.
    lanes = {lane for s in tracks.values() for lane in s["lane"] if lane != "-1"}
    return sorted(lanes, key=lane_order) if len(lanes) > 1 else [None]


def track_segments(s, lane):
    """Line segments of one vehicle in one lane: [(t, pos)] pairs, none across a lane change or a
    wrap of the ring (the position falls by more than 1 m)."""
    segs, speeds = [], []
    for k in range(len(s["t"]) - 1):
        if lane is not None and (s["lane"][k] != lane or s["lane"][k + 1] != lane):
            continue
        if s["pos"][k + 1] < s["pos"][k] - 1.0:
            continue
        segs.append(((s["t"][k], s["pos"][k]), (s["t"][k + 1], s["pos"][k + 1])))
        speeds.append(0.5 * (s["speed"][k] + s["speed"][k + 1]))
    return segs, speeds


def draw_time_space(ax, tracks, norm, lane=None, ring=False):
    """Position against time, humans coloured by speed on `norm`, each AV drawn in its own colour
    over them. Returns the LineCollection (for a colour bar) and legend handles of the AVs."""
    segments, speeds = [], []
    styles = vehicle_styles(tracks)
    av_handles = []
    # Many AVs (a penetration run): one colour and one legend entry; a few: each its own.
    n_avs = sum(1 for t in tracks.values() if t["role"] == "av")
    many = n_avs > MAX_LEGEND_VEHICLES
    for vid in sorted(tracks, key=vehicle_order):
        segs, sp = track_segments(tracks[vid], lane)
        segments.extend(segs)
        speeds.extend(sp)
        if tracks[vid]["role"] == "av":
            style = dict(color=AV_COLOURS[0], ls="-") if many else styles[vid]
            ax.add_collection(LineCollection(segs, colors=style["color"], linewidths=0.7 if many else 1.2,
                                             linestyles=style["ls"], zorder=4))
            if not many:
                av_handles.append(Line2D([], [], color=style["color"], lw=1.2, ls=style["ls"], label=f"{vid} (AV)"))
    if many:
        av_handles = [Line2D([], [], color=AV_COLOURS[0], lw=1.2, label=f"{n_avs} AVs")]
    lc = LineCollection(segments, cmap=SPEED_CMAP, norm=norm, linewidths=0.6, rasterized=len(segments) > 20000, zorder=2)
    lc.set_array(speeds)
    ax.add_collection(lc)
    ax.autoscale()
    t_max = max((s["t"][-1] for s in tracks.values() if s["t"]), default=1.0)
    ax.set_xlim(min((s["t"][0] for s in tracks.values() if s["t"]), default=0.0), t_max)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=6))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("position on the ring (m)" if ring else "position along the road (m)")
    return lc, av_handles


def speed_norm(vmin, vmax, top_speeds):
    for option, value in (("--vmin", vmin), ("--vmax", vmax)):
        if value is not None and not math.isfinite(value):
            raise BadInput(f"{option}: {value:g} is not a finite number")
    top = vmax if vmax is not None else max(1.0, math.ceil(max(top_speeds, default=1.0)))
    if not top > vmin:
        raise BadInput(f"--vmax: {top:g} is not above --vmin {vmin:g}")
    return matplotlib.colors.Normalize(vmin=vmin, vmax=top)


def time_space_figure(panels, norm, path, fmt, dpi, suptitle=None):
    """panels: [(title, tracks, lanes, ring)] side by side (runs), each with one row per lane; one
    colour bar for the whole figure, from `norm`."""
    rows = max(len(lanes) for _, _, lanes, _ in panels)
    cols = len(panels)
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols + 1.5, 3.6 * rows + 0.6), squeeze=False,
                             constrained_layout=True)
    mappable = None
    for c, (title, tracks, lanes, ring) in enumerate(panels):
        for r in range(rows):
            ax = axes[r][c]
            if r >= len(lanes):
                ax.set_visible(False)
                continue
            mappable, av_handles = draw_time_space(ax, tracks, norm, lanes[r], ring)
            ax.set_title(title if lanes[r] is None else f"{title}, lane {lanes[r]}", fontsize=10)
            if r < len(lanes) - 1:
                ax.set_xlabel("")
            if av_handles and r == 0:  # each run's own AVs, once per column
                ax.legend(handles=av_handles, loc="upper left", fontsize=7, ncol=2 if len(av_handles) > 4 else 1)
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    fig.colorbar(mappable, ax=axes, label=f"speed (m/s), fixed scale {norm.vmin:g}-{norm.vmax:g}",
                 shrink=0.9)
    save(fig, path, fmt, dpi)


FINAL_DIR = None  # --final-dir: where the caller moves the files save() draws


def save(fig, path, fmt, dpi):
    # Drawn into a temporary file beside the target and renamed over it: a plot is whole or absent.
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, temp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=folder)
    # mkstemp makes it 0600; a plot gets the mode of any new file (0666 less the umask), as the CSV
    # and Markdown files beside it, so that colleagues on a shared folder can read it.
    mask = os.umask(0)
    os.umask(mask)
    os.fchmod(fd, 0o666 & ~mask)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format=fmt, dpi=dpi, bbox_inches="tight")
        os.replace(temp, path)
    except BaseException:
        if os.path.exists(temp):
            os.unlink(temp)
        raise
    finally:
        plt.close(fig)
    # A command that has its figures drawn into a staging folder names the folder they go to.
    print(os.path.join(FINAL_DIR, os.path.basename(path)) if FINAL_DIR else path)


def check_outputs(jobs, run_dirs):
    """Each plot file a regular file or absent, not a run's own file, and no two the same; one named
    by --profiles / --time-space in a folder that exists (--out's is created). One line, exit 2."""
    seen = {}
    inputs = {os.path.realpath(os.path.join(d, name)) for d in run_dirs
              for name in ("timeseries.csv", "timespace.csv", "summary.csv", "manifest.json")}
    for option, path in jobs:
        if os.path.exists(path) and not os.path.isfile(path):
            raise BadInput(f"{option}: {path} exists and is not a regular file")
        real = os.path.realpath(path)
        if real in seen:
            raise BadInput(f"{option}: {path} is also {seen[real]}")
        if real in inputs:
            raise BadInput(f"{option}: {path} is a file of a run directory given")
        seen[real] = option
    # A file named outside --out goes into a folder that exists (README, as --fcd-output): a typo
    # in the folder's name made new folders.
    for option, path in jobs:
        folder = os.path.dirname(os.path.abspath(path))
        if option != "--out" and not os.path.isdir(folder):
            raise BadInput(f"{option}: {path}: the folder {folder} does not exist")


# ---------------------------------------------------------------------------------------------
# Options shared by the subcommands
# ---------------------------------------------------------------------------------------------

def dpi_value(text):
    try:
        x = float(text)
    except ValueError:
        x = float("nan")
    if not (10 <= x <= 1200):
        raise argparse.ArgumentTypeError(f"'{text}' is not a number in [10, 1200]")
    return x


def output_format(path, fmt_option, option):
    """The format of output `path`: its extension, which must agree with --format when both are given."""
    ext = os.path.splitext(path)[1].lower().lstrip(".")
    if ext in FORMATS:
        if fmt_option and fmt_option != ext:
            raise BadInput(f"{option}: {path} ends in .{ext} but --format is {fmt_option}")
        return ext
    if ext:
        raise BadInput(f"{option}: {path}: unknown extension .{ext} (png, svg or pdf)")
    return fmt_option or "png"


def with_extension(path, fmt):
    return path if os.path.splitext(path)[1] else f"{path}.{fmt}"


def add_format_options(p):
    p.add_argument("--format", choices=FORMATS, help="output format when a file name does not give it (default png)")
    p.add_argument("--dpi", type=dpi_value, default=DEFAULT_DPI, help=f"resolution (default {DEFAULT_DPI})")


# ---------------------------------------------------------------------------------------------
# runs: learn2drive plot
# ---------------------------------------------------------------------------------------------

def runs(args):
    labels = args.labels.split(",") if args.labels else []
    if labels and len(labels) != len(args.run_dirs):
        raise BadInput(f"--labels: {len(labels)} labels for {len(args.run_dirs)} run directories")
    if args.every is not None and not (math.isfinite(args.every) and args.every > 0):
        raise BadInput(f"--every: {args.every:g} is not a finite number above 0")
    if not (args.out or args.profiles or args.time_space):
        raise BadInput("--out: required unless --profiles or --time-space names the files")
    jobs = []  # (kind, path, format)
    named = []  # (option, path) of each job, for check_outputs
    for kind, explicit, option in (("profiles", args.profiles, "--profiles"),
                                   ("timespace", args.time_space, "--time-space")):
        if explicit:
            if os.path.exists(explicit) and not os.path.isfile(explicit):  # before an extension is added
                raise BadInput(f"{option}: {explicit} exists and is not a regular file")
            fmt = output_format(explicit, args.format, option)
            jobs.append((kind, with_extension(explicit, fmt), fmt))
            named.append((option, jobs[-1][1]))
        elif args.out and not (args.profiles or args.time_space):
            fmt = args.format or "png"
            jobs.append((kind, os.path.join(args.out, f"{kind}.{fmt}"), fmt))
            named.append(("--out", jobs[-1][1]))
    check_outputs(named, args.run_dirs)
    loaded = [Run(d, labels[k] if labels else run_label(d), args.every) for k, d in enumerate(args.run_dirs)]
    # The colour scale is checked before any figure is drawn: a bad --vmin/--vmax writes no file.
    norm = speed_norm(args.vmin, args.vmax, [r.top_speed() for r in loaded]) \
        if any(kind == "timespace" for kind, _, _ in jobs) else None
    for kind, path, fmt in jobs:
        if kind == "profiles":
            with_series = [r for r in loaded if r.profiles]
            if not with_series:
                if args.profiles:
                    raise BadInput(f"--profiles: no timeseries.csv in {', '.join(args.run_dirs)}")
                continue
            for r in loaded:  # a run with only timespace.csv dropped out of the profiles unsaid
                if not r.profiles:
                    drawn = "; its time-space panel is drawn" if any(k == "timespace" for k, _, _ in jobs) else ""
                    print(f"{args.prog_label}: {r.dir}: no timeseries.csv, so no profiles column for it "
                          f"(in {path}){drawn}", file=sys.stderr)
            profiles_figure([(r.label, r.profiles) for r in with_series], path, fmt, args.dpi)
        else:
            panels = [(r.label, r.tracks, lanes_of(r.tracks), r.ring) for r in loaded]
            time_space_figure(panels, norm, path, fmt, args.dpi)


def run_label(run_dir):
    return os.path.basename(os.path.normpath(run_dir)) or run_dir


# ---------------------------------------------------------------------------------------------
# reproduce: learn2drive reproduce
# ---------------------------------------------------------------------------------------------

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
    """'φ = π/4' with the angle as a multiple of pi when it is one."""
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


def tick_label(vehicle, role):
    """Short enough that ten of them fit under a panel: 'v2\nAV', 'v1\nlead', 'v3'."""
    return {"av": f"{vehicle}\nAV", "lead": f"{vehicle}\nlead"}.get(role, vehicle)


def grouped_bars(ax, by_phi, phis, column, vehicles=None):
    vehicles = vehicles or [r["vehicle"] for r in by_phi[phis[0]]]
    width = 0.8 / len(phis)
    colours = plt.get_cmap("plasma")([0.15 + 0.7 * i / max(1, len(phis) - 1) for i in range(len(phis))])
    for i, phi in enumerate(phis):
        values = {r["vehicle"]: number(r.get(column)) for r in by_phi[phi]}
        xs = [j + (i - (len(phis) - 1) / 2) * width for j in range(len(vehicles))]
        ax.bar(xs, [values.get(v, float("nan")) for v in vehicles], width, label=phi_label(phi), color=colours[i])
    roles = {r["vehicle"]: r["role"] for r in by_phi[phis[0]]}
    ax.set_xticks(range(len(vehicles)))
    ax.set_xticklabels([tick_label(v, roles.get(v, "")) for v in vehicles], fontsize=8)
    ax.grid(axis="y", alpha=0.3)


def plot_bars(size, by_phi, out_dir, fmt, dpi):
    phis = table_phis(by_phi)
    width = max(12.0, 1.2 * len(by_phi[phis[0]]) + 2)
    fig, (ax_e, ax_v) = plt.subplots(1, 2, figsize=(width, 4.5), constrained_layout=True)
    grouped_bars(ax_e, by_phi, phis, "energy_indicator_m2ps4")
    ax_e.set_ylabel("energy indicator (m²/s⁴)")
    ax_e.set_title(f"Acceleration energy, {size} vehicles")
    grouped_bars(ax_v, by_phi, phis, "mean_speed_mps")
    ax_v.set_ylabel("mean speed (m/s)")
    ax_v.set_title(f"Mean speed, {size} vehicles")
    for ax in (ax_e, ax_v):
        ax.set_xlabel("vehicle")
        ax.legend(fontsize=8)
    path = os.path.join(out_dir, f"bars_{size}veh.{fmt}")
    save(fig, path, fmt, dpi)
    return path


def plot_headway(groups, out_dir, fmt, dpi):
    sizes = sizes_sorted(groups)
    widths = [max(4.0, 0.6 * len(groups[s][table_phis(groups[s])[0]]) + 1) for s in sizes]
    fig, axes = plt.subplots(1, len(sizes), figsize=(sum(widths) + 1, 4.5), squeeze=False, constrained_layout=True,
                             gridspec_kw={"width_ratios": widths})
    for ax, size in zip(axes[0], sizes):
        by_phi = groups[size]
        phis = table_phis(by_phi)
        followers = [r["vehicle"] for r in by_phi[phis[0]] if r["role"] != "lead"]
        grouped_bars(ax, by_phi, phis, "mean_time_headway_s", followers)
        ax.set_title(f"{size} vehicles")
        ax.set_xlabel("vehicle")
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("mean time headway (s)")
    path = os.path.join(out_dir, f"headway_bars.{fmt}")
    save(fig, path, fmt, dpi)
    return path


def plot_transition(groups, out_dir, fmt, dpi):
    size = max(groups, key=lambda s: len(groups[s]))  # the densest phi grid
    by_phi = groups[size]
    phis = sorted(by_phi, key=phi_value)
    xs = [phi_value(p) for p in phis]
    first = by_phi[phis[0]]
    fig, (ax_v, ax_e) = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    roles = {r["vehicle"]: r["role"] for r in first}
    styles = vehicle_styles({v: {"role": role} for v, role in roles.items()})
    for v in (r["vehicle"] for r in first if r["role"] == "human"):
        ys = [next((number(r["mean_speed_mps"]) for r in by_phi[p] if r["vehicle"] == v), float("nan")) for p in phis]
        ax_v.plot(xs, ys, marker="o", color=styles[v]["color"], label=v)
    for v in (r["vehicle"] for r in first if r["role"] == "av"):
        ys = [next((number(r["energy_indicator_m2ps4"]) for r in by_phi[p] if r["vehicle"] == v), float("nan")) for p in phis]
        ax_e.plot(xs, ys, marker="s", color=styles[v]["color"], ls=styles[v]["ls"], label=f"{v} (AV)")
    ticks = [p * math.pi / 12 for p in range(0, 7)]
    for ax in (ax_v, ax_e):
        ax.set_xticks(ticks)
        ax.set_xticklabels(["0", "π/12", "π/6", "π/4", "π/3", "5π/12", "π/2"])
        ax.set_xlabel("social value orientation φ (rad)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, ncol=2)
    ax_v.set_ylabel("follower mean speed (m/s)")
    ax_v.set_title(f"Followers' mean speed over φ, {size} vehicles")
    ax_e.set_ylabel("AV energy indicator (m²/s⁴)")
    ax_e.set_title(f"AV acceleration energy over φ, {size} vehicles")
    path = os.path.join(out_dir, f"phi_transition.{fmt}")
    save(fig, path, fmt, dpi)
    return path


def reproduce(args):
    results = os.path.join(args.dir, "results.csv")
    if not os.path.isfile(results):
        raise BadInput(f"{results}: no such file")
    rows = read_csv(results)
    if not rows:
        raise BadInput(f"{results}: no rows")
    fmt = args.format or "png"
    groups = group_points(rows)
    points_dir = os.path.join(args.dir, "points")
    for size in sizes_sorted(groups):
        by_phi = groups[size]
        columns = [(f"{size} vehicles, {phi_label(phi)}",
                    read_timeseries(os.path.join(points_dir, by_phi[phi][0]["point_id"], "timeseries.csv")))
                   for phi in table_phis(by_phi)]
        profiles_figure(columns, os.path.join(args.out, f"profiles_{size}veh.{fmt}"), fmt, args.dpi)
        plot_bars(size, by_phi, args.out, fmt, args.dpi)
    plot_headway(groups, args.out, fmt, args.dpi)
    plot_transition(groups, args.out, fmt, args.dpi)


# ---------------------------------------------------------------------------------------------
# time-space: the benchmarks' diagrams, one file per CSV, one colour scale for all
# ---------------------------------------------------------------------------------------------

def time_space(args):
    av_ids = set(filter(None, args.av_ids.split(",")))
    loaded = []
    for csv_path, out, title in args.plot:
        if not os.path.isfile(csv_path):
            raise BadInput(f"{csv_path}: no such file")
        fmt = output_format(out, args.format, "--plot")
        tracks, ring = read_timespace(csv_path, summary_roles(os.path.dirname(csv_path)))
        for vid in av_ids & set(tracks):
            tracks[vid]["role"] = "av"
        loaded.append((tracks, ring, with_extension(out, fmt), fmt, title))
    top = [max((v for s in t.values() for v in s["speed"] if not math.isnan(v)), default=0.0) for t, *_ in loaded]
    norm = speed_norm(args.vmin, args.vmax, top)
    for tracks, ring, out, fmt, title in loaded:
        time_space_figure([(title, tracks, lanes_of(tracks), ring)], norm, out, fmt, args.dpi)


# ---------------------------------------------------------------------------------------------
# check: the tests' validity check of written plots
# ---------------------------------------------------------------------------------------------

def check_file(path, min_kb):
    """None when `path` is a valid plot file of its extension, else what is wrong with it."""
    if not os.path.isfile(path):
        return "no such file"
    with open(path, "rb") as f:
        data = f.read()
    ext = os.path.splitext(path)[1].lower()
    if ext == ".png":
        if data[:8] != b"\x89PNG\r\n\x1a\n":
            return "no PNG signature"
        if len(data) < min_kb * 1024:
            return f"only {len(data) / 1024:.1f} KB"
        import matplotlib.image as mpimg

        img = mpimg.imread(path)
        if img.ndim < 2 or img.shape[0] < 100 or img.shape[1] < 100:
            return f"tiny image {img.shape}"
        if float(img.reshape(-1, img.shape[-1] if img.ndim == 3 else 1).std(axis=0).max()) < 1e-3:
            return "a single colour"
        return None
    if ext == ".svg":
        import xml.etree.ElementTree as ET

        try:
            root = ET.fromstring(data)
        except ET.ParseError as e:
            return f"not well-formed XML ({e})"
        if not root.tag.endswith("svg"):
            return f"root element {root.tag}, not svg"
        if len(list(root.iter())) < 50:
            return "almost no elements"
        return None
    if ext == ".pdf":
        if not data.startswith(b"%PDF-"):
            return "no %PDF- header"
        if b"%%EOF" not in data[-1024:]:
            return "no %%EOF trailer (truncated)"
        if len(data) < min_kb * 1024 / 4:
            return f"only {len(data) / 1024:.1f} KB"
        return None
    return f"unknown extension '{ext}'"


def check(args):
    bad = 0
    for path in args.files:
        problem = check_file(path, args.min_kb)
        if problem:
            bad += 1
            print(f"{path}: {problem}")
        else:
            print(f"{path}: ok ({os.path.getsize(path) / 1024:.0f} KB)")
    sys.exit(1 if bad else 0)


# ---------------------------------------------------------------------------------------------

class Parser(argparse.ArgumentParser):
    """Option errors as one line (argparse's own exit code 2), without the usage block."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: {message}\n")


def main():
    argv = sys.argv[1:]
    prog = None  # `--prog NAME` first: messages of `runs` start with NAME (learn2drive plot)
    if argv[:1] == ["--prog"] and len(argv) > 1:
        prog, argv = argv[1], argv[2:]
    parser = Parser(prog="l2d_plot", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    r = sub.add_parser("runs", prog=prog or "l2d_plot runs", help="profiles and time-space diagrams of run output directories")
    r.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    r.add_argument("--out", help="directory for profiles.<format> and timespace.<format>")
    r.add_argument("--profiles", help="file of the speed and gap profiles (its extension gives the format)")
    r.add_argument("--time-space", help="file of the time-space diagrams (its extension gives the format)")
    r.add_argument("--vmin", type=float, default=0.0, help="speed at the bottom of the colour scale (m/s)")
    r.add_argument("--vmax", type=float, help="speed at the top of the colour scale (m/s; default the top speed)")
    r.add_argument("--labels", help="panel titles, comma separated, one per RUN_DIR (default the directory names)")
    r.add_argument("--every", type=float, help="time-space sampling of timeseries.csv (s; default 1, or a "
                   "300th of a run shorter than 300 s)")
    add_format_options(r)
    r.set_defaults(fn=runs)
    p = sub.add_parser("reproduce", help="all plots of a reproduce/sweep directory")
    p.add_argument("--dir", required=True, help="directory with results.csv and points/")
    p.add_argument("--out", required=True, help="directory of the plot files")
    p.add_argument("--final-dir", help="the folder the caller moves them to (printed in place of --out)")
    add_format_options(p)
    p.set_defaults(fn=reproduce)
    ts = sub.add_parser("time-space", help="time-space diagrams on one fixed speed colour scale")
    ts.add_argument("--plot", nargs=3, action="append", required=True, metavar=("CSV", "OUT", "TITLE"))
    ts.add_argument("--vmin", type=float, default=0.0, help="speed at the bottom of the colour scale (m/s)")
    ts.add_argument("--vmax", type=float, help="speed at the top of the colour scale (m/s; default the top speed of all)")
    ts.add_argument("--av-ids", default="", help="AVs, comma separated (v2,v27), besides summary.csv's")
    ts.add_argument("--final-dir", help="the folder the caller moves the files to (printed in place of theirs)")
    add_format_options(ts)
    ts.set_defaults(fn=time_space)
    c = sub.add_parser("check", help="check plot files (PNG, SVG, PDF) are valid and not blank")
    c.add_argument("files", nargs="+")
    c.add_argument("--min-kb", type=float, default=10)
    c.set_defaults(fn=check)
    args = parser.parse_args(argv)
    label = prog if prog and args.command == "runs" else f"l2d_plot {args.command}"
    args.prog_label = label
    global FINAL_DIR
    FINAL_DIR = getattr(args, "final_dir", None)
    # SIGTERM (and SIGHUP) as SystemExit, so that save() removes the file it was drawing (a review:
    # SIGTERM left a 0-byte .profiles.png.XXXX.tmp); Ctrl-C ends quietly with 130, no traceback.
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, lambda number, frame: sys.exit(128 + number))
    try:
        args.fn(args)
    except KeyboardInterrupt:
        sys.exit(128 + signal.SIGINT)
    except BadInput as e:
        print(f"{label}: {e}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
    except OSError as e:
        print(f"{label}: {e.filename or ''}: {e.strerror}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)


if __name__ == "__main__":
    main()
