#!/usr/bin/python3
"""Checks bench/smoothing_bound/string_stability.py against an independent computation.

lambda = f_v^2/2 - f_l^2/2 - f_s from central finite differences of the IDM acceleration itself
(at the equilibrium gap found by bisection, not by the script's closed form) for the wave-forming
set (IdmParams' defaults) and the I-24 calibration, at 2, 10 and 25 m/s: within 1e-4 of the
script's closed form. The wave-forming set is string-unstable at 10 m/s, the I-24 calibration
stable at every speed; the printed table says so. A file with a bad header exits 2 naming it.
Usage: string_stability_test.py STRING_STABILITY_PY
"""
import importlib.util
import math
import os
import subprocess
import sys
import tempfile

WAVE = (30.0, 1.0, 1.5, 2.0, 1.0, 4.0)
I24 = (38.766, 3.0, 2.9998, 4.1572, 1.8561, 6.0)


def idm(p, s, v, vl):
    v0, a, b, s0, tau, delta = p
    star = s0 + max(0.0, v * tau + v * (v - vl) / (2 * math.sqrt(a * b)))
    return a * (1 - (v / v0) ** delta - (star / s) ** 2)


def equilibrium_gap(p, v):
    lo, hi = 0.1, 1e4
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if idm(p, mid, v, v) < 0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def numeric(p, v, h=1e-4):
    s = equilibrium_gap(p, v)
    f_s = (idm(p, s + h, v, v) - idm(p, s - h, v, v)) / (2 * h)
    f_v = (idm(p, s, v + h, v) - idm(p, s, v - h, v)) / (2 * h)
    f_l = (idm(p, s, v, v + h) - idm(p, s, v, v - h)) / (2 * h)
    return f_v ** 2 / 2 - f_l ** 2 / 2 - f_s


def main():
    script = sys.argv[1]
    spec = importlib.util.spec_from_file_location("string_stability", script)
    mod = importlib.util.module_from_spec(spec)
    sys.path.insert(0, os.path.dirname(os.path.abspath(script)))  # its bench_input module
    spec.loader.exec_module(mod)
    checks = []
    for name, p in (("wave-forming", WAVE), ("I-24", I24)):
        for v in (2.0, 10.0, 25.0):
            want, got = numeric(p, v), mod.criterion(p, v)
            checks.append((abs(want - got) < 1e-4, f"{name} at {v} m/s: closed form {got:.6f}, finite differences {want:.6f}"))
    checks.append((mod.criterion(WAVE, 10.0) < 0 < mod.criterion(I24, 10.0), "signs at 10 m/s"))
    with tempfile.TemporaryDirectory() as d:
        good = os.path.join(d, "p.csv")
        with open(good, "w") as f:
            f.write("# c\nvehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,38.766,3.0,2.9998,4.1572,1.8561,6.0\n"
                    "v3,30,1.0,1.5,2.0,1.0,4.0\n")
        out = subprocess.run([sys.executable, script, "--speeds", "10,35", good], capture_output=True, text=True)
        rows = [line.split(" | ") for line in out.stdout.splitlines()[1:]]
        ok = out.returncode == 0 and len(rows) == 2 and rows[0][4] == "yes" and rows[1][4] == "no" and rows[1][3] == "above v0"
        checks.append((ok, f"table: exit {out.returncode}, rows {rows}"))
        bad = os.path.join(d, "bad.csv")
        with open(bad, "w") as f:
            f.write("id,v0\n")
        out = subprocess.run([sys.executable, script, bad], capture_output=True, text=True)
        checks.append((out.returncode == 2 and "bad.csv" in out.stderr, f"bad header: exit {out.returncode}, {out.stderr!r}"))
    failed = [msg for ok, msg in checks if not ok]
    for msg in failed:
        print("FAIL:", msg)
    if failed:
        sys.exit(1)
    print(f"ok: {len(checks)} checks")


if __name__ == "__main__":
    main()
