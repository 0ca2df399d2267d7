"""Input plumbing shared by the bench/smoothing_bound scripts: one clear message and exit code 2
for a bad file or option, comment lines (#) skipped, IDM parameter files in learn2drive
calibrate's format, comma-separated number options. Only the Python standard library."""
import csv
import os
import sys

IDM_HEADER = ["vehicle", "v0_mps", "a_max_mps2", "b_mps2", "s0_m", "tau_s", "delta"]


def fail(msg):
    """'<script>: msg' on stderr, exit 2."""
    print(f"{os.path.basename(sys.argv[0])}: {msg}", file=sys.stderr)
    sys.exit(2)


def csv_rows(path):
    """The file's CSV rows, blank and '#' lines dropped; fails naming the file if it cannot be read
    or holds no row."""
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: empty file")
    return rows


def idm_rows(path):
    """[(vehicle, (v0 [m/s], a_max [m/s^2], b [m/s^2], s0 [m], tau [s], delta))] of an IDM parameter file."""
    rows = csv_rows(path)
    if rows[0][:7] != IDM_HEADER:
        fail(f"{path}: header must be {','.join(IDM_HEADER)}")
    out = []
    for r in rows[1:]:
        try:
            if len(r) < 7:
                raise ValueError
            out.append((r[0], tuple(float(x) for x in r[1:7])))
        except ValueError:
            fail(f"{path}: row '{','.join(r)}' is not a vehicle and six numbers")
    if not out:
        fail(f"{path}: no parameter rows")
    return out


def number_list(text, option):
    """The numbers of a comma-separated option value; fails naming the option."""
    try:
        return [float(x) for x in text.split(",")]
    except ValueError:
        fail(f"{option}: not a list of numbers: '{text}'")
