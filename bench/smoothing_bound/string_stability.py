#!/usr/bin/python3
"""Whether a platoon of IDM humans amplifies speed waves: the linear string-stability criterion.

A wave the AV does not absorb reaches the humans behind it; whether it grows on its way down a
long platoon (the 200-vehicle runs of the platoon benchmark) depends on the humans alone. Linearise
a = f(s, v, v_l) about IDM's equilibrium at speed v (gap s_e(v), v_l = v), with partial derivatives
f_s [1/s^2], f_v and f_l [1/s] (own and leader speed). A follower's speed answers its leader's at
angular frequency w with |H(w)|^2 = (f_s^2 + w^2 f_l^2) / ((f_s - w^2)^2 + w^2 f_v^2), and
|H| <= 1 for the long waves (w -> 0) iff

    lambda = f_v^2 / 2 - f_l^2 / 2 - f_s >= 0                                          [1/s^2]

(lambda < 0: waves grow from human to human). For IDM, a = a_max [1 - (v/v0)^delta - (s*/s)^2],
s* = s0 + v tau + v (v - v_l) / (2 sqrt(a_max b)), at equilibrium (s* = s0 + v tau,
s_e = s* / sqrt(1 - (v/v0)^delta)):

    f_s = 2 a_max s*^2 / s_e^3
    f_l = a_max s* v / (s_e^2 sqrt(a_max b))
    f_v = -a_max delta v^(delta-1) / v0^delta - 2 a_max (s* / s_e^2) (tau + v / (2 sqrt(a_max b)))

Prints lambda per row of an IDM parameter file (learn2drive calibrate's format) and speed.

    bench/smoothing_bound/string_stability.py [--speeds 2,5,10,20,30] PARAMS.csv ...
"""
import argparse
import math

from bench_input import fail, idm_rows, number_list


def criterion(p, v):
    """lambda [1/s^2] of IDM parameters p = (v0, a_max, b, s0, tau, delta) at speed v [m/s] (< v0)."""
    v0, a, b, s0, tau, delta = p
    star = s0 + v * tau
    gap = star / math.sqrt(1.0 - (v / v0) ** delta)
    root = math.sqrt(a * b)
    f_s = 2.0 * a * star ** 2 / gap ** 3
    f_l = a * star * v / (gap ** 2 * root)
    f_v = -a * delta * v ** (delta - 1.0) / v0 ** delta - 2.0 * a * star / gap ** 2 * (tau + v / (2.0 * root))
    return f_v ** 2 / 2.0 - f_l ** 2 / 2.0 - f_s


def criterion_cells(p, speeds):
    """(table cells of lambda at each speed, '+0.1234' or 'above v0'; whether lambda >= 0 at every
    speed below v0) for IDM parameters p."""
    values = [criterion(p, s) if s < p[0] else float("nan") for s in speeds]
    cells = ["above v0" if math.isnan(x) else f"{x:+.4f}" for x in values]
    return cells, all(x >= 0 for x in values if not math.isnan(x))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--speeds", default="2,5,10,20,30", help="equilibrium speeds [m/s], comma separated")
    ap.add_argument("files", nargs="+", help="IDM parameter files")
    a = ap.parse_args()
    speeds = number_list(a.speeds, "--speeds")
    if any(not (s > 0) for s in speeds):
        fail("--speeds: every speed must be > 0 m/s")
    tables = [(path, idm_rows(path)) for path in a.files]  # every file read before anything is printed
    print("file | vehicle | " + " | ".join(f"lambda at {s:g} m/s (1/s^2)" for s in speeds) + " | string-stable at every speed")
    for path, rows in tables:
        for vehicle, p in rows:
            cells, stable = criterion_cells(p, speeds)
            print(f"{path} | {vehicle} | {' | '.join(cells)} | {'yes' if stable else 'no'}")


if __name__ == "__main__":
    main()
