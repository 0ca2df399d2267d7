#!/usr/bin/python3
"""The smoothest AV that keeps a sensible gap: a lower bound on the AV's speed std per lead profile.

Issue 11 point 7 asks for followers' speed std at phi = pi/2 of at most 0.9 x that behind a human
AV, while the AV lags (gap > 3 s v + 20 m) on at most 5 % of ticks. Behind a lead profile p(t) the
AV's speed v(t) can only leave the lead's speed for as long as its gap stays inside the band, so
how smooth any AV can be is bounded. This script computes that bound exactly (a convex program):

    minimise   Var(v) = (1/N) sum_k (v_k - mean v)^2,  v_k = (x_{k+1} - x_k) / dt      [m^2/s^2]
    subject to g_min_m + t_min_s v_k  <=  p_k - x_k  <=  g_max_m + t_max_s v_k        (every k)

with p_k the lead's rear bumper [m] (its speed profile integrated, Euler, the profile's own dt),
x_k the AV's front bumper, defaults g_min 3 m, t_min 1.0 s (the training's lower band edge) and
g_max 20 m, t_max 3 s (the lagging threshold: never lagging at all, a stricter rule than the 5 %
the target allows). No acceleration limit, no v >= 0 and a free start and end: each dropped rule
only lowers the minimum, so the result is a lower bound on the speed std of every AV that never
lags and never gets closer than the band's lower edge, whatever its controller.

Solved by a log-barrier interior-point method with damped Newton steps (the Hessian is tridiagonal
plus a rank-one term from the mean, solved by scipy's banded Cholesky and Sherman-Morrison); stops at a
duality gap below 1e-6 of N Var. Prints one line per profile; --out-profile DIR writes the optimal
AV speed profile as DIR/<profile name> (t_s,speed_mps), to drive a platoon of humans behind it with
`learn2drive run --lead-profile` and measure the followers' std behind the smoothest feasible AV.

    bench/smoothing_bound/bound.py [--t-max 3 --g-max 20 ...] PROFILE.csv ...
"""
import argparse
import csv
import os
import sys

import numpy as np
from scipy.linalg import solveh_banded


def read_profile(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    if rows[0] != ["t_s", "speed_mps"]:
        sys.exit(f"{path}: header must be t_s,speed_mps (got {','.join(rows[0])})")
    t = np.array([float(r[0]) for r in rows[1:]])
    v = np.array([float(r[1]) for r in rows[1:]])
    dt = float(np.median(np.diff(t)))
    if not np.allclose(np.diff(t), dt, rtol=1e-3, atol=1e-6):
        sys.exit(f"{path}: times are not evenly spaced")
    return t, v, dt


class Band:
    """The two linear constraints per tick, c1 = p - x - g_min - t_min v >= 0 and
    c2 = g_max + t_max v - (p - x) >= 0, as functions of (x_k, x_{k+1})."""

    def __init__(self, p, dt, g_min, t_min, g_max, t_max):
        self.p, self.dt = p, dt
        self.g_min, self.t_min, self.g_max, self.t_max = g_min, t_min, g_max, t_max
        # d c / d x_k and d c / d x_{k+1}
        self.a1 = (t_min / dt - 1.0, -t_min / dt)
        self.a2 = (1.0 - t_max / dt, t_max / dt)

    def slacks(self, x):
        v = np.diff(x) / self.dt
        gap = self.p - x[:-1]
        return gap - self.g_min - self.t_min * v, self.g_max + self.t_max * v - gap


def objective(x, dt):
    v = np.diff(x) / dt
    n = v.size
    return float(np.sum(v * v) - np.sum(v) ** 2 / n)  # n Var(v)


def newton_direction(x, t, band, dt):
    """Newton step of t F(x) - sum log c1 - sum log c2."""
    n = x.size - 1
    v = np.diff(x) / dt
    c1, c2 = band.slacks(x)
    grad = np.zeros(n + 1)
    # t F: F = sum v^2 - (sum v)^2 / n
    dv = 2.0 * t * (v - np.sum(v) / n) / dt
    grad[:-1] -= dv
    grad[1:] += dv
    # barrier
    for a, c in ((band.a1, c1), (band.a2, c2)):
        grad[:-1] -= a[0] / c
        grad[1:] -= a[1] / c
    # banded part B (upper form for solveh_banded: row 0 superdiagonal, row 1 diagonal)
    diag = np.zeros(n + 1)
    off = np.zeros(n)
    w = 2.0 * t / dt**2
    diag[:-1] += w
    diag[1:] += w
    off -= w
    for a, c in ((band.a1, c1), (band.a2, c2)):
        inv2 = 1.0 / c**2
        diag[:-1] += a[0] * a[0] * inv2
        diag[1:] += a[1] * a[1] * inv2
        off += a[0] * a[1] * inv2
    ab = np.zeros((2, n + 1))
    ab[0, 1:] = off
    # A shift of the whole trajectory is held by the barrier alone, which is tiny next to t F at a
    # large t: the matrix goes numerically singular (a constant lead). Damping the Newton system by
    # 1e-10 of its largest diagonal changes the step, not the optimum (the line search decides).
    ab[1, :] = diag + 1e-10 * diag.max()
    # H = B - k u u^T, u = (e_n - e_0) / dt, k = 2 t / n (the mean's rank-one term)
    u = np.zeros(n + 1)
    u[0], u[-1] = -1.0 / dt, 1.0 / dt
    k = 2.0 * t / n
    binv_g = solveh_banded(ab, -grad)
    binv_u = solveh_banded(ab, u)
    step = binv_g + binv_u * (k * (u @ binv_g)) / (1.0 - k * (u @ binv_u))
    return step, grad


def barrier_value(x, t, band, dt):
    c1, c2 = band.slacks(x)
    if np.any(c1 <= 0) or np.any(c2 <= 0):
        return np.inf
    return t * objective(x, dt) - np.sum(np.log(c1)) - np.sum(np.log(c2))


def feasible_start(p, dt, band):
    """The lead's own path shifted back in time by d ticks and in space by s metres, the first
    (d, s) whose slacks are all positive."""
    n = p.size
    v_lead = np.diff(p) / dt
    for delay_ticks in (10, 15, 20, 25, 30, 40):
        for shift_m in (5.0, 8.0, 12.0, 16.0):
            idx = np.arange(n + 1) - delay_ticks
            ext = np.concatenate([p, [p[-1] + v_lead[-1] * dt]])
            x = np.where(idx >= 0, ext[np.clip(idx, 0, n)], p[0] + v_lead[0] * dt * idx) - shift_m
            c1, c2 = band.slacks(x)
            if np.all(c1 > 0) and np.all(c2 > 0):
                return x
    return None


def minimise(p, dt, band, rel_gap=1e-6):
    x = feasible_start(p, dt, band)
    if x is None:
        return None
    m = 2 * p.size  # constraints
    t = 1.0
    while True:
        for _ in range(200):
            step, grad = newton_direction(x, t, band, dt)
            decrement = -(grad @ step)
            if decrement / 2.0 < 1e-9:
                break
            f0 = barrier_value(x, t, band, dt)
            s = 1.0
            while barrier_value(x + s * step, t, band, dt) > f0 - 0.25 * s * decrement:
                s *= 0.5
                if s < 1e-12:
                    break
            x = x + s * step
        if m / t < rel_gap * max(objective(x, dt), 1e-9):
            return x
        t *= 8.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("profiles", nargs="+", help="lead profiles (t_s,speed_mps)")
    ap.add_argument("--g-min", type=float, default=3.0, help="band's lower edge at standstill [m]")
    ap.add_argument("--t-min", type=float, default=1.0, help="band's lower time gap [s]")
    ap.add_argument("--g-max", type=float, default=20.0, help="lagging threshold at standstill [m]")
    ap.add_argument("--t-max", type=float, default=3.0, help="lagging threshold's time gap [s]")
    ap.add_argument("--out-profile", help="folder for the optimal AV speed profiles")
    args = ap.parse_args()
    print(f"band: {args.g_min:g} m + {args.t_min:g} s v <= gap <= {args.g_max:g} m + {args.t_max:g} s v")
    print(f"{'profile':40s} {'ticks':>6s} {'lead std':>9s} {'min AV std':>10s} {'ratio':>6s}")
    for path in args.profiles:
        t_s, v_lead, dt = read_profile(path)
        p = np.concatenate([[0.0], np.cumsum(v_lead[:-1] * dt)])
        band = Band(p, dt, args.g_min, args.t_min, args.g_max, args.t_max)
        x = minimise(p, dt, band)
        name = os.path.basename(path)
        if x is None:
            print(f"{name:40s} no strictly feasible start found")
            continue
        v = np.diff(x) / dt
        c1, c2 = band.slacks(x)
        assert np.all(c1 > 0) and np.all(c2 > 0)
        lead_std = float(np.std(v_lead[:-1]))
        av_std = float(np.std(v))
        ratio = f"{av_std / lead_std:6.3f}" if lead_std > 0 else f"{'-':>6s}"
        print(f"{name:40s} {v.size:6d} {lead_std:9.4f} {av_std:10.4f} {ratio}")
        if args.out_profile:
            os.makedirs(args.out_profile, exist_ok=True)
            with open(os.path.join(args.out_profile, name), "w") as f:
                f.write("t_s,speed_mps\n")
                for tk, vk in zip(t_s[:-1], v):
                    f.write(f"{tk:.4f},{max(vk, 0.0):.4f}\n")


if __name__ == "__main__":
    main()
