#!/usr/bin/env python3
"""Writes data/lead_profiles/synthetic_smooth.csv: a benign, smooth lead speed profile
v(t) = 10 + 3 sin(2 pi t / 40) m/s for 0 <= t <= 120 s, sampled every 0.5 s. Used by the tests
that compare the engines (no stops, accelerations below 0.5 m/s^2)."""
import math
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "data/lead_profiles/synthetic_smooth.csv"
with open(out, "w") as f:
    f.write("t_s,speed_mps\n")
    for k in range(241):
        t = 0.5 * k
        f.write(f"{t:.1f},{10.0 + 3.0 * math.sin(2.0 * math.pi * t / 40.0):.6f}\n")
