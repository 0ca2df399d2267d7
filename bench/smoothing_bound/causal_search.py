#!/usr/bin/python3
"""How smooth a tuned causal AV gets behind real drives, with and without a preview of the road ahead.

bound.py gives the smoothest speed profile any AV could drive inside the gap band when it knows the
whole drive ahead (median 0.61 x the followers' std behind the human-IDM AV on the four I-24 test
drives). Issue 11 asks 0.9 x of a controller that senses only its gap, its speed and its leader's
speed. This script measures what such a controller reaches when it is tuned for exactly that
ratio: a small causal family, fitted by Nelder-Mead on the training drives, judged on drives the fit
never saw. It is a search, not a bound: a better causal controller may exist. The same family with a
preview of the lead's speed P seconds ahead (what downstream traffic information, as in the CIRCLES
variant with downstream speeds, could supply) shows how much of the gap to the bound is information
rather than control.

The platoon (as the platoon benchmark's 5-vehicle runs): the lead replays a drive's speed profile,
then the AV, then three humans (IDM, the '*' row of --humans), 5 m vehicles, semi-implicit Euler at
dt = 0.1 s (v then x; speeds clipped at 0), everyone starting at the lead's first speed with the
humans' IDM equilibrium gap. The AV's law, at every tick, reads gap s [m], own speed v [m/s], leader
speed v_l [m/s] and r [m/s], the exponential mean (time constant tau [s]) of the lead's speed
P seconds ahead (P = 0: of the leader's current speed, which the AV senses):

    a_ctrl = k_r (r - v) + k_s (s - g - h v) + k_v (v_l - v)                         [m/s^2]
    a_safe = 1.5 [1 - (s* / s)^2],  s* = 3 + max(0, 1.0 v + v (v - v_l) / (2 sqrt(1.5 * 3)))
    a      = clip(min(a_ctrl, a_safe), -3, 2)

a_safe is IDM's interaction term with the training's lower band edge (3 m + 1.0 s v), so no tuned
law can tailgate; [-3, 2] m/s^2 is the LSTM's default envelope at phi = pi/2. Parameters
(k_r [1/s], k_s [1/s^2], k_v [1/s], g [m], h [s], ln tau) are fitted to minimise, over the fit drives,

    J = mean(ratio) + 5 mean(max(0, lag - 0.04)) + 0.2 mean(max(0, 4 m - min gap))

with ratio = the followers' speed std (mean over the three, std over every tick) / the same behind
the human-IDM AV (the '*' row driving the AV) on that drive, lag = share of ticks with
s > 3 s v + 20 m (the benchmark's lagging rule). Nelder-Mead from two fixed starts, --evals each
(and --random-starts more, drawn from a box of plausible laws by a generator seeded with --seed,
printed in the first line). Prints, per preview P, the fitted law and for every report drive
ratio, lag share and minimum gap.

Input: speed profiles, either `t_s,speed_mps` (data/lead_profiles) or the CIRCLES layout
(`Time,Velocity,...`, Velocity in km/h; resampled to 0.1 s by linear interpolation). Needs numpy and
scipy (Debian python3-numpy, python3-scipy).

    bench/smoothing_bound/causal_search.py --humans CSV --fit F1,F2,... --report R1,R2,... [--preview 0,30,60]
"""
import argparse
import math

import numpy as np
from scipy.optimize import minimize

from bench_input import csv_rows, fail, idm_rows, number_list

DT_S = 0.1
LENGTH_M = 5.0
FOLLOWERS = 3
A_MIN, A_MAX = -3.0, 2.0
STARTS = ((0.1, 0.01, 0.5, 10.0, 1.8, math.log(20.0)), (0.05, 0.02, 0.2, 15.0, 1.0, math.log(40.0)))


def read_speeds(path):
    """The drive's speed [m/s] every DT_S seconds."""
    rows = csv_rows(path)
    head = rows[0]
    try:
        if head[:2] == ["t_s", "speed_mps"]:
            t = np.array([float(r[0]) for r in rows[1:]])
            v = np.array([float(r[1]) for r in rows[1:]])
        elif head[:2] == ["Time", "Velocity"]:
            t = np.array([float(r[0]) for r in rows[1:]])
            v = np.array([float(r[1]) for r in rows[1:]]) / 3.6  # km/h (data/circles-i24-train/PROVENANCE.md)
        else:
            fail(f"{path}: header must start t_s,speed_mps or Time,Velocity (got {','.join(head[:2])})")
    except (ValueError, IndexError):
        fail(f"{path}: a row is not two numbers")
    if t.size < 100 or np.any(np.diff(t) <= 0):
        fail(f"{path}: needs at least 100 rows with increasing times")
    grid = np.arange(t[0], t[-1], DT_S)
    return np.interp(grid, t, v)


def read_humans(path):
    """The '*' row of an IDM parameter file: (v0, a_max, b, s0, tau, delta)."""
    star = [p for vehicle, p in idm_rows(path) if vehicle == "*"]
    if not star:
        fail(f"{path}: no '*' row (the humans' parameters)")
    return star[0]


class Drives:
    """Several drives side by side (one column each), padded with their last speed."""

    def __init__(self, speeds, preview_s):
        n = max(len(s) for s in speeds)
        self.lead = np.stack([np.concatenate([s, np.full(n - len(s), s[-1])]) for s in speeds], 1)
        self.mask = np.stack([np.arange(n) < len(s) for s in speeds], 1)
        shift = int(round(preview_s / DT_S))
        self.ahead = np.concatenate([self.lead[shift:], np.repeat(self.lead[-1:], shift, 0)], 0)


def idm(p, v, s, vl):
    v0, a, b, s0, tau, delta = p
    star = s0 + np.maximum(0.0, v * tau + v * (v - vl) / (2.0 * math.sqrt(a * b)))
    return a * (1.0 - (v / v0) ** delta - (star / np.maximum(s, 0.1)) ** 2)


def simulate(drives, humans, law):
    """Followers' speed std [m/s] (mean over the followers), AV lag share and AV minimum gap [m],
    per drive. law(v, s, vl, r) is the AV's acceleration, or None for the human-IDM AV."""
    v0, _, _, s0, tau, delta = humans
    lead, mask = drives.lead, drives.mask
    d = lead.shape[1]
    v_init = lead[0]
    gap0 = (s0 + v_init * tau) / np.sqrt(np.maximum(1e-3, 1.0 - (v_init / v0) ** delta))
    x = -np.arange(FOLLOWERS + 2)[:, None] * (LENGTH_M + gap0)[None, :]
    v = np.tile(v_init, (FOLLOWERS + 2, 1))
    r = drives.ahead[0].copy()
    s1 = np.zeros((FOLLOWERS, d))
    s2 = np.zeros((FOLLOWERS, d))
    lag = np.zeros(d)
    min_gap = np.full(d, np.inf)
    rate = 1.0 / law.tau_s if law is not None else 0.0
    acc = np.zeros_like(v)  # row 0 (the lead replays its profile) stays 0
    for k in range(lead.shape[0]):
        v[0] = lead[k]
        r += (drives.ahead[k] - r) * DT_S * rate
        gaps = x[:-1] - x[1:] - LENGTH_M
        acc[1] = idm(humans, v[1], gaps[0], v[0]) if law is None else law(v[1], gaps[0], v[0], r)
        acc[2:] = idm(humans, v[2:], gaps[1:], v[1:-1])
        m = mask[k]
        s1 += v[2:] * m
        s2 += v[2:] ** 2 * m
        lag += (gaps[0] > 3.0 * v[1] + 20.0) * m
        min_gap = np.where(m, np.minimum(min_gap, gaps[0]), min_gap)
        v = np.maximum(0.0, v + acc * DT_S)
        v[0] = lead[k]
        x = x + v * DT_S
    n = mask.sum(0)
    std = np.sqrt(np.maximum(0.0, s2 / n - (s1 / n) ** 2)).mean(0)
    return std, lag / n, min_gap


class Law:
    """The causal family of the module doc, one parameter vector."""

    def __init__(self, theta):
        self.k_r, self.k_s, self.k_v, self.g_m, self.h_s, log_tau = theta
        self.tau_s = math.exp(min(max(log_tau, math.log(0.5)), math.log(600.0)))

    def __call__(self, v, s, vl, r):
        a = self.k_r * (r - v) + self.k_s * (s - self.g_m - self.h_s * v) + self.k_v * (vl - v)
        star = 3.0 + np.maximum(0.0, 1.0 * v + v * (v - vl) / (2.0 * math.sqrt(1.5 * 3.0)))
        return np.clip(np.minimum(a, 1.5 * (1.0 - (star / np.maximum(s, 0.1)) ** 2)), A_MIN, A_MAX)


def starts_of(fixed, random_starts, seed):
    """The Nelder-Mead starts: the two fixed ones (if fixed) and random_starts drawn uniformly
    from a box of plausible laws by a generator seeded with seed."""
    out = list(STARTS) if fixed else []
    rng = np.random.default_rng(seed)
    lo = np.array([0.0, 0.0, 0.0, 3.0, 0.5, math.log(5.0)])
    hi = np.array([0.3, 0.05, 2.0, 20.0, 2.5, math.log(200.0)])
    out += [tuple(lo + (hi - lo) * rng.random(6)) for _ in range(random_starts)]
    return out


def fit(drives, humans, base_std, evals, starts):
    def objective(theta):
        std, lag, min_gap = simulate(drives, humans, Law(theta))
        ratio = std / base_std
        return float(np.mean(ratio) + 5.0 * np.mean(np.maximum(0.0, lag - 0.04)) +
                     0.2 * np.mean(np.maximum(0.0, 4.0 - min_gap)))

    best = None
    for start in starts:
        res = minimize(objective, np.array(start), method="Nelder-Mead",
                       options={"maxfev": evals, "xatol": 1e-4, "fatol": 1e-5})
        if best is None or res.fun < best.fun:
            best = res
    return best.x


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--humans", required=True, help="IDM parameter file; its '*' row drives the humans and the human-IDM AV")
    ap.add_argument("--fit", required=True, help="drives to tune the law on, comma separated")
    ap.add_argument("--report", required=True, help="drives to judge it on, comma separated")
    ap.add_argument("--preview", default="0,30,60", help="previews P [s] of the lead's speed, comma separated")
    ap.add_argument("--evals", type=int, default=200, help="Nelder-Mead evaluations per start")
    ap.add_argument("--random-starts", type=int, default=0, help="extra Nelder-Mead starts drawn at random (seeded by --seed)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the random starts")
    ap.add_argument("--no-fixed-starts", action="store_true", help="only the random starts")
    a = ap.parse_args()
    previews = number_list(a.preview, "--preview")
    if any(not (0.0 <= p <= 600.0) for p in previews):
        fail("--preview: every preview must lie in [0, 600] s")
    if a.evals < 1:
        fail("--evals: must be at least 1")
    if a.random_starts < 0 or (a.no_fixed_starts and a.random_starts == 0):
        fail("--random-starts: must be >= 0, and >= 1 with --no-fixed-starts")
    starts = starts_of(not a.no_fixed_starts, a.random_starts, a.seed)
    humans = read_humans(a.humans)
    fit_names = [f for f in a.fit.split(",") if f]
    report_names = [f for f in a.report.split(",") if f]
    if not fit_names or not report_names:
        fail("--fit and --report each need at least one drive")
    fit_speeds = [read_speeds(f) for f in fit_names]
    report_speeds = [read_speeds(f) for f in report_names]
    print(f"# causal_search.py: fitted on {len(fit_names)} drives, reported on {len(report_names)}; "
          f"{a.evals} Nelder-Mead evaluations per start, {len(starts)} starts "
          f"({0 if a.no_fixed_starts else len(STARTS)} fixed, {a.random_starts} random, seed {a.seed})")
    print("preview_s | tau_s | k_r | k_s | k_v | g_m | h_s | fit median ratio | fit max lag | "
          "drive | human-AV followers' std (m/s) | ratio | lag share | AV min gap (m)")
    # The human-IDM AV reads no preview: one baseline for every preview.
    fit_base = simulate(Drives(fit_speeds, 0.0), humans, None)[0]
    report_base = simulate(Drives(report_speeds, 0.0), humans, None)[0]
    for preview in previews:
        fit_drives, report_drives = Drives(fit_speeds, preview), Drives(report_speeds, preview)
        law = Law(fit(fit_drives, humans, fit_base, a.evals, starts))
        std, lag, _ = simulate(fit_drives, humans, law)
        head = (f"{preview:g} | {law.tau_s:.1f} | {law.k_r:.4f} | {law.k_s:.4f} | {law.k_v:.4f} | {law.g_m:.2f} | "
                f"{law.h_s:.3f} | {np.median(std / fit_base):.3f} | {lag.max():.3f}")
        std, lag, min_gap = simulate(report_drives, humans, law)
        for i, name in enumerate(report_names):
            print(f"{head} | {name} | {report_base[i]:.3f} | {std[i] / report_base[i]:.3f} | {lag[i]:.3f} | {min_gap[i]:.2f}")
        print(f"{head} | median over report drives | - | {np.median(std / report_base):.3f} | {lag.max():.3f} (max) | "
              f"{min_gap.min():.2f} (min)", flush=True)


if __name__ == "__main__":
    main()
