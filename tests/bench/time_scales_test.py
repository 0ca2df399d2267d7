#!/usr/bin/python3
"""Checks bench/smoothing_bound/time_scales.py on a run whose answer is known.

A fake run folder: lead v1, AV v2 and three human followers over 1230 s at dt = 0.1 s. The
followers drive 20 + 3 sin(2 pi t / 600 s) + sin(2 pi t / 10 s) m/s. A 30 s centred mean removes
the 10 s wave (three whole periods) and keeps the 600 s one, damped by the mean's sin(x)/x with
x = pi 30/600, so the remaining share is that damping times (3 / sqrt 2) / std(v);
a 600 s mean (one slow period) removes almost everything. A human ahead of the AV must not
count. A folder without timeseries.csv: exit 2 and a message naming the file.
Usage: time_scales_test.py TIME_SCALES_PY
"""
import math
import os
import subprocess
import sys
import tempfile


def main():
    script = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        run = os.path.join(d, "run")
        os.mkdir(run)
        dt, n = 0.1, 12300  # 1230 s: the 30 s mean's inner ticks span two whole slow periods
        speeds = []
        with open(os.path.join(run, "timeseries.csv"), "w") as f:
            f.write("t_s,vehicle,role,speed_mps\n")
            for k in range(n):
                t = k * dt
                v = 20 + 3 * math.sin(2 * math.pi * t / 600) + math.sin(2 * math.pi * t / 10)
                speeds.append(float(f"{v:.6f}"))
                f.write(f"{t:.1f},v1,lead,30\n{t:.1f},h0,human,{50 + 10 * math.sin(t):.6f}\n{t:.1f},v2,av,20\n")
                for vid in ("v3", "v4", "v5"):
                    f.write(f"{t:.1f},{vid},human,{v:.6f}\n")
        out = subprocess.run([sys.executable, script, "--windows", "30,600", run], capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(f"time_scales.py failed: {out.stderr}")
        row = out.stdout.strip().splitlines()[-1].split(" | ")
        followers, std_all, r30, r600 = int(row[1]), float(row[2]), float(row[3]), float(row[4])
        mean = sum(speeds) / n
        std_direct = math.sqrt(sum((v - mean) ** 2 for v in speeds) / n)
        # The 30 s mean over two whole slow periods: std (sin x / x) 3 / sqrt(2), x = pi 30 / 600.
        x = math.pi * 30 / 600
        expected30 = (math.sin(x) / x) * (3 / math.sqrt(2)) / std_direct
        checks = [
            (followers == 3, f"followers {followers}, expected 3 (the human ahead of the AV does not count)"),
            (abs(std_all - std_direct) < 1e-3, f"followers' std {std_all}, expected {std_direct:.3f}"),
            (abs(r30 - expected30) < 0.01, f"remaining at 30 s {r30}, expected {expected30:.3f}"),
            (r600 < 0.1, f"remaining at 600 s {r600}, expected near 0"),
        ]
        bad = subprocess.run([sys.executable, script, os.path.join(d, "nothing")], capture_output=True, text=True)
        checks.append((bad.returncode == 2 and "nothing/timeseries.csv" in bad.stderr,
                       f"missing input: exit {bad.returncode}, stderr {bad.stderr!r}"))
        failed = [msg for ok, msg in checks if not ok]
        for msg in failed:
            print("FAIL:", msg)
        if failed:
            sys.exit(1)
        print(f"ok: std {std_all:.3f}, remaining {r30:.3f} at 30 s (expected {expected30:.3f}), {r600:.3f} at 600 s")


if __name__ == "__main__":
    main()
