#!/usr/bin/python3
"""Checks bench/smoothing_bound/bound.py on lead profiles whose answer is known.

- A constant-speed lead: the smoothest AV drives at that speed, speed std 0.
- A lead oscillating by +-1 m/s with a 60 s period: the position swing (+-9.5 m) fits in the band
  (17 m + 2 s v wide), so the AV can drive at constant speed: std ~ 0 while the lead's is 0.71.
- A lead that drives 30 s at 10 m/s and then 30 s at 30 m/s: no AV can stay inside the band
  without changing speed, so the bound's std must be well above 0, and below the lead's.
Every optimal profile must keep the band (the script asserts it too) and be written when asked.
Usage: smoothing_bound_test.py BOUND_PY
"""
import math
import os
import subprocess
import sys
import tempfile


def write_profile(path, speeds, dt=0.1):
    with open(path, "w") as f:
        f.write("t_s,speed_mps\n")
        for k, v in enumerate(speeds):
            f.write(f"{k * dt:.4f},{v:.4f}\n")


def main():
    bound = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        n = 600
        cases = {
            "constant.csv": [20.0] * n,
            "slow_wave.csv": [20.0 + math.sin(2 * math.pi * k * 0.1 / 60.0) for k in range(n)],
            "step.csv": [10.0] * (n // 2) + [30.0] * (n // 2),
        }
        for name, speeds in cases.items():
            write_profile(os.path.join(d, name), speeds)
        out = subprocess.run([sys.executable, bound, "--out-profile", os.path.join(d, "opt")] +
                             [os.path.join(d, name) for name in cases], capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(f"bound.py failed: {out.stderr}")
        rows = {}
        for line in out.stdout.splitlines():
            parts = line.split()
            if parts and parts[0] in cases:
                rows[parts[0]] = (float(parts[2]), float(parts[3]))  # lead std, min AV std
        failures = []
        if set(rows) != set(cases):
            failures.append(f"rows for {sorted(rows)}, expected {sorted(cases)}:\n{out.stdout}")
        else:
            if rows["constant.csv"][1] > 1e-3:
                failures.append(f"constant lead: AV std {rows['constant.csv'][1]} > 1e-3")
            lead, av = rows["slow_wave.csv"]
            if not (abs(lead - 0.707) < 0.01 and av < 0.02):
                failures.append(f"slow wave: lead std {lead} (expected 0.707), AV std {av} (expected < 0.02)")
            lead, av = rows["step.csv"]
            if not (1.0 < av < lead):
                failures.append(f"step: AV std {av} not in (1, lead std {lead})")
            for name in cases:
                if not os.path.isfile(os.path.join(d, "opt", name)):
                    failures.append(f"no optimal profile written for {name}")
        if failures:
            sys.exit("\n".join(failures))
        print(out.stdout, end="")


if __name__ == "__main__":
    main()
