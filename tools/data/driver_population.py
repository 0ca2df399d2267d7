#!/usr/bin/python3
"""A population of calibrated human drivers: one IDM driver row (d1, d2, ...) per I-24 session.

Reads the per-session fits that tools/data/calibrate_i24_drivers.sh left in --work (one
`learn2drive calibrate` output per train session: SESSION.csv with its '*' row, SESSION.md with
its RMSE table row), and writes

  --out (CSV, read by `run --idm-params`, `platoon-benchmark --idm-params`, `l2d-train
      --follower-idm`): '*' = the '*' row of --pooled (the human-IDM AV, AVs driven by idm), and
      one driver row d1..dN per session in session order; in a platoon or ring the k-th human from
      the front takes driver k mod N (bridge/scenario.h, ScenarioOptions::driver_idm), so the
      humans behind the benchmark's AV at v2 are d1, d2, ... in platoon order; no random draw.
  --out with .md: per driver its session, parameters, spacing RMSE fitted / held out and the
      default IDM's, and the linear string-stability criterion lambda [1/s^2] at 2-30 m/s
      (bench/smoothing_bound/string_stability.py; lambda < 0: long waves grow from human to human).

Both files are written to temporary names first and renamed only when both are written, so a
failure leaves no half-written file (an unwritable --out: one message, exit 2).
    tools/data/driver_population.py --work DIR --split SPLIT.csv --pooled PARAMS.csv --out OUT.csv
"""
import argparse
import csv
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench", "smoothing_bound"))
from bench_input import IDM_HEADER, fail, idm_rows  # noqa: E402
from string_stability import criterion_cells  # noqa: E402

SPEEDS_MPS = [2.0, 5.0, 10.0, 20.0, 30.0]


def train_sessions(split_path):
    """Train sessions of split.csv in time order (session names are timestamps)."""
    try:
        with open(split_path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{split_path}: {e.strerror}")
    if not rows or not {"file", "session", "split"} <= set(rows[0]):
        fail(f"{split_path}: needs the columns file,session,split")
    return sorted({r["session"] for r in rows if r["split"] == "train"})


def rmse_cells(md_path):
    """(fit RMSE, held-out RMSE, default IDM fit / held-out, seconds fit / held out) of the v2 row."""
    try:
        with open(md_path) as f:
            lines = [l for l in f if l.startswith("| v2 |")]
    except OSError as e:
        fail(f"{md_path}: {e.strerror}")
    if len(lines) != 1:
        fail(f"{md_path}: expected one '| v2 |' table row, found {len(lines)}")
    cells = [c.strip() for c in lines[0].strip().strip("|").split("|")]
    if len(cells) != 12:
        fail(f"{md_path}: the v2 row has {len(cells)} cells, expected 12")
    return cells[8:12]


def drivers(work, sessions):
    """[(session, params, rmse cells)] of the sessions calibrate fitted (the others had no records)."""
    out = []
    for s in sessions:
        path = os.path.join(work, s + ".csv")
        if not os.path.exists(path):
            continue
        star = [p for v, p in idm_rows(path) if v == "*"]
        if len(star) != 1:
            fail(f"{path}: expected one '*' row")
        out.append((s, star[0], rmse_cells(os.path.join(work, s + ".md"))))
    if not out:
        fail(f"{work}: no per-session fit (run tools/data/calibrate_i24_drivers.sh)")
    return out


def write_all(files):
    """Writes every (path, text) to a temporary file beside it, then renames them all; on an error
    removes the temporaries and fails naming the path."""
    temps = []
    try:
        for path, text in files:
            fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp",
                                       dir=os.path.dirname(os.path.abspath(path)))
            temps.append(tmp)
            with os.fdopen(fd, "w") as f:
                f.write(text)
            os.chmod(tmp, 0o644)
    except OSError as e:
        for tmp in temps:
            os.unlink(tmp)
        fail(f"{path}: cannot write ({e.strerror})")
    for (path, _), tmp in zip(files, temps):
        os.replace(tmp, path)


def csv_text(fitted, pooled_star, pooled_path, out_csv):
    lines = [
        "# IDM per human driver of the CIRCLES I-24 train split (learn2drive calibrate on each session alone)",
        f"# made by: tools/data/calibrate_i24_drivers.sh; table: {out_csv[:-4]}.md",
        f"# '*' = the pooled fit ({pooled_path}); d1..d{len(fitted)}: the drivers in session order (table: driver k = d<k>)",
        "# platoon and ring scenarios: the k-th human from the front (k = 0, 1, ...) takes driver d<k mod N + 1>",
        ",".join(IDM_HEADER),
        "*," + ",".join(f"{x:.4f}" for x in pooled_star),
    ]
    for k, (_, p, _) in enumerate(fitted):
        lines.append(f"d{k + 1}," + ",".join(f"{x:.4f}" for x in p))
    return "\n".join(lines) + "\n"


def md_text(fitted, out_csv):
    head = ["driver", "session", "v0", "a_max", "b", "s0", "tau", "delta", "spacing RMSE fit (m)", "held-out (m)",
            "default IDM fit / held-out (m)", "fit / held-out (s)"] + [f"lambda at {v:g} m/s" for v in SPEEDS_MPS] + ["string-stable"]
    rows = []
    unstable = 0
    for i, (s, p, rmse) in enumerate(fitted):
        lam, stable = criterion_cells(p, SPEEDS_MPS)
        unstable += not stable
        rows.append([str(i + 1), s] + [f"{x:.2f}" for x in p] + rmse + lam + ["yes" if stable else "no"])
    table = "\n".join("| " + " | ".join(r) + " |" for r in [head, ["---"] * len(head)] + rows)
    return (f"# I-24 human drivers, one IDM each (`{out_csv}`)\n\n"
            "Each train session of `data/circles-i24-train/split.csv` fitted alone by `learn2drive calibrate --vehicles 2 "
            "--v0-max 45 --dt 0.0333333333333333 --file <its drives> --grid-points 5` (first 70 % of the session's "
            "following records fitted, the rest held out; open loop; bounds as for `circles_i24.csv`). "
            "lambda [1/s^2]: linear string-stability criterion at that equilibrium speed "
            "(`bench/smoothing_bound/string_stability.py`; < 0: long waves grow from human to human).\n\n"
            f"{table}\n\n"
            f"String-unstable at some speed: {unstable} of {len(fitted)} drivers. "
            "Made by `tools/data/calibrate_i24_drivers.sh`.\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", required=True, help="directory of the per-session calibrate outputs")
    ap.add_argument("--split", required=True, help="split.csv of the I-24 drives")
    ap.add_argument("--pooled", required=True, help="pooled IDM parameter file; its '*' row becomes '*'")
    ap.add_argument("--out", required=True, help="population file to write (.csv); the table goes beside it (.md)")
    a = ap.parse_args()
    if not a.out.endswith(".csv"):
        fail(f"--out: must end in .csv, got '{a.out}'")
    fitted = drivers(a.work, train_sessions(a.split))
    pooled = [p for v, p in idm_rows(a.pooled) if v == "*"]
    if len(pooled) != 1:
        fail(f"{a.pooled}: expected one '*' row")
    csv_out, md_out = csv_text(fitted, pooled[0], a.pooled, a.out), md_text(fitted, a.out)
    write_all([(a.out, csv_out), (a.out[:-4] + ".md", md_out)])
    print(f"wrote {a.out} ({len(fitted)} drivers) and {a.out[:-4]}.md")


if __name__ == "__main__":
    main()
