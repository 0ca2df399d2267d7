#!/usr/bin/python3
"""Checks bench/smoothing_bound/causal_search.py on drives whose answer is known.

- Behind a lead driving 20 + 1 sin(2 pi t / 600 s) m/s for 1200 s, the human-IDM AV and its three
  IDM followers (circles_i24-like humans) follow the slow wave with no amplification to speak of:
  the followers' std is the wave's, 1 / sqrt(2) m/s, within 3 %; the IDM equilibrium gap at 20 m/s
  (about 41 m) is never beyond 3 s v + 20 m = 80 m, so the lag share is 0.
- The preview: Drives(..., P).ahead[k] is the lead's speed P seconds later (the last speed beyond
  the end).
- The safety term alone (k_r = k_s = k_v = 0, so a = min(0, a_safe)): behind a lead that brakes
  from 20 to 5 m/s at 2 m/s^2 the AV never collides (minimum gap above 2 m) and the law never
  exceeds the envelope [-3, 2] m/s^2.
- Against an independent implementation: behind the human-IDM AV on the test drive
  circles_test_20210312222057_1 the followers' std is within 1 % of SUMO's 3.157 m/s (1/30 s ticks,
  bench/results/time_scales.txt); a CIRCLES-layout file's Velocity is read as km/h.
- Random starts: the same seed gives the same starts, another seed others, inside the box; the two
  fixed starts come first.
- End to end with 2 evaluations per start: one line per report drive and a median line, ratios
  positive; a missing drive file and a bad --preview each exit 2 with a message naming them.
Usage: causal_search_test.py CAUSAL_SEARCH_PY
"""
import importlib.util
import math
import os
import subprocess
import sys
import tempfile

HUMANS = ("vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n"
          "*,38.766,3.0,2.9998,4.1572,1.8561,6.0\n")


def load(script):
    spec = importlib.util.spec_from_file_location("causal_search", script)
    mod = importlib.util.module_from_spec(spec)
    sys.path.insert(0, os.path.dirname(os.path.abspath(script)))  # its bench_input module
    spec.loader.exec_module(mod)
    return mod


def write_profile(path, speeds, dt=0.1):
    with open(path, "w") as f:
        f.write("t_s,speed_mps\n")
        for k, v in enumerate(speeds):
            f.write(f"{k * dt:.1f},{v:.6f}\n")


def main():
    script = sys.argv[1]
    cs = load(script)
    np = cs.np
    checks = []
    humans = (38.766, 3.0, 2.9998, 4.1572, 1.8561, 6.0)

    wave = 20.0 + np.sin(2.0 * math.pi * np.arange(12000) * 0.1 / 600.0)
    std, lag, min_gap = cs.simulate(cs.Drives([wave], 0.0), humans, None)
    checks.append((abs(std[0] - 1 / math.sqrt(2)) < 0.03 / math.sqrt(2),
                   f"followers' std behind the slow wave {std[0]:.4f}, expected {1 / math.sqrt(2):.4f} +- 3 %"))
    checks.append((lag[0] == 0.0 and 30.0 < min_gap[0] < 60.0, f"lag {lag[0]}, min gap {min_gap[0]:.1f} m (expected 0, about 41 m)"))

    # An independent implementation: SUMO at 1/30 s (bench/results/time_scales.txt, column 3).
    root = os.path.join(os.path.dirname(os.path.abspath(script)), "..", "..")
    drive = os.path.join(root, "data", "lead_profiles", "circles_test_20210312222057_1.csv")
    std, _, _ = cs.simulate(cs.Drives([cs.read_speeds(drive)], 0.0), humans, None)
    checks.append((abs(std[0] / 3.157 - 1.0) < 0.01,
                   f"followers' std behind the human-IDM AV on {os.path.basename(drive)}: {std[0]:.3f} m/s, SUMO 3.157"))

    a5, b5, c6 = cs.starts_of(False, 3, 5), cs.starts_of(False, 3, 5), cs.starts_of(True, 3, 6)
    checks.append((a5 == b5 and len(c6) == 5 and c6[:2] == list(cs.STARTS) and c6[2:] != a5 and
                   all(3.0 <= st[3] <= 20.0 and 0.0 <= st[2] <= 2.0 for st in a5 + c6[2:]),
                   f"random starts: seed 5 twice {a5 == b5}, seed 6 with the fixed ones {len(c6)} starts"))

    ramp = np.arange(50, dtype=float)
    drives = cs.Drives([ramp], 2.0)
    checks.append((drives.ahead[0, 0] == 20.0 and drives.ahead[29, 0] == 49.0 and drives.ahead[49, 0] == 49.0,
                   f"preview 2 s: ahead[0] {drives.ahead[0, 0]}, ahead[29] {drives.ahead[29, 0]}, ahead[49] {drives.ahead[49, 0]}"))

    brake = np.concatenate([np.full(300, 20.0), 20.0 - 0.2 * np.arange(1, 76), np.full(600, 5.0)])
    law = cs.Law((0.0, 0.0, 0.0, 10.0, 1.8, math.log(20.0)))
    _, _, min_gap = cs.simulate(cs.Drives([brake], 0.0), humans, law)
    a = law(np.array([20.0, 0.0, 30.0]), np.array([1.0, 50.0, 5.0]), np.array([0.0, 30.0, 30.0]), np.zeros(3))
    checks.append((min_gap[0] > 2.0, f"safety term alone behind a braking lead: min gap {min_gap[0]:.2f} m, expected > 2 m"))
    checks.append((a.min() >= -3.0 and a.max() <= 2.0 and a[0] == -3.0,
                   f"envelope: accelerations {a.tolist()}, expected within [-3, 2] and -3 when 1 m behind a stopped lead"))

    with tempfile.TemporaryDirectory() as d:
        humans_csv = os.path.join(d, "humans.csv")
        with open(humans_csv, "w") as f:
            f.write(HUMANS)
        fit, rep = os.path.join(d, "fit.csv"), os.path.join(d, "rep.csv")
        write_profile(fit, 20.0 + 3.0 * np.sin(2.0 * math.pi * np.arange(3000) * 0.1 / 60.0))
        write_profile(rep, 20.0 + 2.0 * np.sin(2.0 * math.pi * np.arange(3000) * 0.1 / 40.0))
        out = subprocess.run([sys.executable, script, "--humans", humans_csv, "--fit", fit, "--report", f"{rep},{rep}",
                              "--preview", "0", "--evals", "2"], capture_output=True, text=True)
        rows = [line.split(" | ") for line in out.stdout.splitlines() if not line.startswith(("#", "preview_s"))]
        ok = out.returncode == 0 and len(rows) == 3 and rows[-1][9] == "median over report drives"
        ratios = [float(r[11]) for r in rows] if ok else []
        checks.append((ok and all(x > 0 for x in ratios), f"end to end: exit {out.returncode}, rows {rows}, stderr {out.stderr!r}"))
        circles = os.path.join(d, "circles.csv")
        with open(circles, "w") as f:
            f.write("Time,Velocity,Acceleration\n" + "".join(f"{1e9 + 0.1 * k:.1f},{72 + k % 2 * 36},0\n" for k in range(200)))
        v = cs.read_speeds(circles)
        checks.append((abs(v[0] - 20.0) < 1e-9 and abs(v[1] - 30.0) < 1e-6 and len(v) in (199, 200),
                       f"CIRCLES layout (km/h): speeds {v[:2].tolist()} m/s, {len(v)} samples; expected 20, 30"))
        missing = os.path.join(d, "nothing.csv")
        bad = subprocess.run([sys.executable, script, "--humans", humans_csv, "--fit", missing, "--report", rep],
                             capture_output=True, text=True)
        checks.append((bad.returncode == 2 and "nothing.csv" in bad.stderr, f"missing drive: exit {bad.returncode}, {bad.stderr!r}"))
        bad = subprocess.run([sys.executable, script, "--humans", humans_csv, "--fit", fit, "--report", rep, "--preview", "-5"],
                             capture_output=True, text=True)
        checks.append((bad.returncode == 2 and "--preview" in bad.stderr, f"bad preview: exit {bad.returncode}, {bad.stderr!r}"))

    failed = [msg for ok, msg in checks if not ok]
    for msg in failed:
        print("FAIL:", msg)
    if failed:
        sys.exit(1)
    print(f"ok: {len(checks)} checks")


if __name__ == "__main__":
    main()
