#!/usr/bin/python3
"""Checks tools/data/driver_population.py on a made-up work directory of two calibrated sessions.

The population file has the pooled '*' row and one driver row d1, d2 per train session in session
order (a validation session and a train session without a fit are left out); the table gives each
driver's RMSE cells and the string-stability verdict of bench/smoothing_bound/string_stability.py
(a stiff driver stable, a sluggish one not). A work directory without fits, or a fit without its
table, exits 2 naming the file and writes nothing.
Usage: driver_population_test.py DRIVER_POPULATION_PY
"""
import os
import subprocess
import sys
import tempfile

HEADER = "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n"
STIFF = "34.8518,3.0000,3.0000,2.6966,2.5000,4.8409"    # lambda > 0 at every speed
SLUGGISH = "45.0000,0.3000,0.7139,0.5000,1.9085,6.0000"  # lambda < 0 up to 30 m/s


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def fit_files(work, session, params, fit_rmse):
    write(os.path.join(work, session + ".csv"), "# fit\n" + HEADER + f"v2,{params}\n*,{params}\n")
    write(os.path.join(work, session + ".md"),
          "| veh | data vehicle | v0 | a_max | b | s0 | tau | delta | spacing RMSE (m) | held-out RMSE (m) | "
          "default IDM RMSE fit / held-out (m) | fit / held-out (s) |\n|---|\n"
          f"| v2 | ego | 1 | 1 | 1 | 1 | 1 | 1 | {fit_rmse} | 9.50 | 30.00 / 31.00 | 700.0 / 300.0 |\n")


def run(script, work, split, pooled, out):
    return subprocess.run([sys.executable, script, "--work", work, "--split", split, "--pooled", pooled,
                           "--out", out], capture_output=True, text=True)


def main():
    script = sys.argv[1]
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        work = os.path.join(tmp, "work")
        os.mkdir(work)
        split = os.path.join(tmp, "split.csv")
        write(split, "file,session,split\nb_0.csv,2021-03-09,train\nb_1.csv,2021-03-09,train\n"
                     "a_0.csv,2021-03-08,train\nv_0.csv,2021-03-10,validation\nn_0.csv,2021-03-31,train\n")
        pooled = os.path.join(tmp, "pooled.csv")
        write(pooled, "# pooled\n" + HEADER + "v2,38.7660,3.0000,2.9998,4.1572,1.8561,6.0000\n"
                      "*,38.7660,3.0000,2.9998,4.1572,1.8561,6.0000\n")
        out = os.path.join(tmp, "drivers.csv")
        r = run(script, work, split, pooled, out)
        check(r.returncode == 2 and "no per-session fit" in r.stderr, f"empty work dir: {r.returncode} {r.stderr}")
        check(not os.path.exists(out), "empty work dir wrote a file")
        fit_files(work, "2021-03-09", SLUGGISH, "10.41")
        fit_files(work, "2021-03-08", STIFF, "13.68")
        fit_files(work, "2021-03-10", STIFF, "99.99")  # a validation session: not a driver
        os.remove(os.path.join(work, "2021-03-08.md"))
        r = run(script, work, split, pooled, out)
        check(r.returncode == 2 and "2021-03-08.md" in r.stderr, f"missing table: {r.returncode} {r.stderr}")
        check(not os.path.exists(out), "missing table wrote a file")
        fit_files(work, "2021-03-08", STIFF, "13.68")
        r = run(script, work, split, pooled, out)
        check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
        with open(out) as f:
            rows = [l.strip() for l in f if not l.startswith("#")]
        check(rows == [HEADER.strip(), "*,38.7660,3.0000,2.9998,4.1572,1.8561,6.0000", f"d1,{STIFF}", f"d2,{SLUGGISH}"],
              f"rows: {rows}")
        with open(out[:-4] + ".md") as f:
            md = f.read()
        lines = [l for l in md.splitlines() if l.startswith("| 1 |") or l.startswith("| 2 |")]
        check(len(lines) == 2, f"table rows: {lines}")
        if len(lines) == 2:
            check("| 2021-03-08 |" in lines[0] and "| 13.68 | 9.50 | 30.00 / 31.00 |" in lines[0]
                  and lines[0].endswith("| yes |"), f"driver 1: {lines[0]}")
            check("| 2021-03-09 |" in lines[1] and lines[1].endswith("| no |"), f"driver 2: {lines[1]}")
        check("99.99" not in md, "the validation session became a driver")
        check("String-unstable at some speed: 1 of 2 drivers." in md, md)
        check(not [n for n in os.listdir(tmp) if n.endswith(".tmp")], "temporary file left")
        r = run(script, work, split, pooled, os.path.join(tmp, "missing", "drivers.csv"))
        check(r.returncode == 2 and "missing/drivers.csv: cannot write" in r.stderr and "Traceback" not in r.stderr,
              f"unwritable --out: {r.returncode} {r.stderr}")

    if failures:
        print("\n".join("FAIL: " + f for f in failures))
        sys.exit(1)
    print("driver_population: all checks passed")


if __name__ == "__main__":
    main()
