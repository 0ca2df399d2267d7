#!/usr/bin/env python3
"""ctest python.traci_platoon_matches_bridge: the LSTM AV stepped from the Python bindings, SUMO
driven through TraCI (a separate sumo process), against the C++ bridge (libsumo in-process) on the
same 5-vehicle platoon (AV at v2, OpenACC part 22 lead, seed 0).

The loop replicates bridge/cosim.cpp tick by tick: read every vehicle's position (departPos +
getDistance), speed and acceleration; give the lead the profile's speed at t + dt; give the AV
v = max(0, v + a dt) with a = SafetyFilter(LSTM(gap, v, v_leader, dt)); step SUMO. The lead and the
AV run with speedMode 32, dt is SUMO's own (1/30 s requested, 0.033 s granted), the network comes
from the sources `learn2drive run --write-sumo-sources` writes, built with netconvert's options of
bridge/sumo_network.cpp. Compares every vehicle's position, speed, acceleration and gap at every
tick with the bridge's timeseries.csv (written with 6 decimals).

Tolerance: TOLERANCE below (1e-5 m, m/s, m/s^2 on every value). Measured here (SUMO 1.15, 60 s,
9095 rows): the largest difference was 5e-07 on position, speed, acceleration and gap, which is the
CSV's own rounding to 6 decimals: all 34561 compared values were equal after that rounding, so the
two runs agree to the precision the bridge writes (TraCI sends doubles unchanged; libsumo and the
sumo binary are one SUMO build). The tolerance is 20 times that rounding; a self-check runs the
Python AV at phi +- 0.05 rad and must exceed it (measured: 0.048 m/s of speed at 60 s with the
model shipped on 2026-12-21; 0.064 with the one before).

usage: traci_platoon_test.py (installed as traci_platoon.py) --cli BUILD/tools/learn2drive --work DIR [--duration S] [--phi PHI]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

TOLERANCE = 1e-5  # [m], [m/s], [m/s^2]: the largest accepted difference of any compared value

sys.path.append(os.path.join(os.environ.get("SUMO_HOME", "/usr/share/sumo"), "tools"))
import traci  # noqa: E402  (Debian: sumo-tools)
import learn2drive as l2d  # noqa: E402  (the module under test; PYTHONPATH set by ctest)


class LeadProfile:
    """bridge/lead_profile.cpp: t_s,speed_mps, clock starting at 0, linear, held at both ends."""

    def __init__(self, path):
        with open(path) as f:
            rows = [(float(r["t_s"]), float(r["speed_mps"])) for r in csv.DictReader(f)]
        t0 = rows[0][0]
        self.t = [t - t0 for t, _ in rows]
        self.v = [v for _, v in rows]
        self.k = 0

    def speed_mps(self, t):
        if t <= 0.0:
            return self.v[0]
        if t >= self.t[-1]:
            return self.v[-1]
        if self.k + 1 >= len(self.t) or self.t[self.k] > t:
            self.k = 0
        while self.t[self.k + 1] < t:
            self.k += 1
        t0, t1 = self.t[self.k], self.t[self.k + 1]
        w = (t - t0) / (t1 - t0)
        return self.v[self.k] + w * (self.v[self.k + 1] - self.v[self.k])


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--phi", default="pi/4")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    cpp_dir = os.path.join(args.work, "cpp")
    src_dir = os.path.join(args.work, "sources")
    common = ["--controller", "lstm", "--phi", args.phi, "--duration", str(args.duration), "--seed", "0"]

    # 1. The C++ bridge's run, and the same run's SUMO sources.
    run([args.cli, "run", *common, "--out", cpp_dir])
    run([args.cli, "run", *common, "--write-sumo-sources", src_dir])
    manifest = json.load(open(os.path.join(cpp_dir, "manifest.json")))
    lead = LeadProfile(manifest["lead_profile"])
    nodes, edges, routes = (os.path.join(src_dir, "platoon" + ext) for ext in (".nod.xml", ".edg.xml", ".rou.xml"))
    net = os.path.join(src_dir, "platoon.net.xml")
    run(["netconvert", "--node-files", nodes, "--edge-files", edges, "--output-file", net,
         "--no-internal-links", "true", "--no-turnarounds", "true", "--offset.disable-normalization", "true",
         "--no-warnings", "true"])

    # Vehicles front to back as the routes list them; v1 replays the lead profile, v2 is the AV.
    vehicles = ET.parse(routes).getroot().findall("vehicle")
    ids = [v.get("id") for v in vehicles]
    x0 = {v.get("id"): float(v.get("departPos")) for v in vehicles}
    depart_speed = {v.get("id"): float(v.get("departSpeed")) for v in vehicles}
    lead_id, av_id = ids[0], ids[1]
    assert [v.get("type") for v in vehicles[:2]] == ["lead", "av"], "v1, v2 must be the lead (vType lead) and the AV (vType av)"

    cpp_rows = []
    with open(os.path.join(cpp_dir, "timeseries.csv")) as f:
        cpp_rows = list(csv.DictReader(f))
    cpp_interventions = None
    with open(os.path.join(cpp_dir, "summary.csv")) as f:
        for r in csv.DictReader(f):
            if r["vehicle"] == av_id:
                cpp_interventions = int(r["safety_filter_interventions"])
    sumo_cmd = ["sumo", "-n", net, "-r", routes, "--step-length", "%.9g" % (1.0 / 30.0), "--begin", "0",
                "--collision.action", "warn", "--collision.mingap-factor", "0", "--time-to-teleport", "-1",
                "--seed", "0", "--no-step-log", "true", "--duration-log.disable", "true", "--no-warnings", "true"]
    scenario = dict(ids=ids, x0=x0, depart_speed=depart_speed, lead_id=lead_id, av_id=av_id, lead=lead,
                    duration=args.duration, sumo_cmd=sumo_cmd)

    # 2. The same run through TraCI with the AV from the bindings, compared row by row.
    phi = l2d.parse_angle(args.phi)
    rows, interventions, dt = traci_run(scenario, phi)
    worst, where, same_text = compare(rows, cpp_rows)
    print(f"python.traci_platoon_matches_bridge: {len(cpp_rows)} rows ({len(ids)} vehicles, dt {dt} s, "
          f"{args.duration} s); safety-filter interventions: python {interventions}, c++ {cpp_interventions}")
    for col, d in worst.items():
        print(f"  max |python - c++| {col}: {d:.3g}" + (f" (t = {where[col][0]} s, {where[col][1]})" if col in where else ""))
    print(f"  values equal after the bridge's 6-decimal rounding: {same_text[0]} of {same_text[1]}")
    bad = {c: d for c, d in worst.items() if not d <= TOLERANCE}
    if bad:
        sys.exit(f"FAIL: differences above the tolerance {TOLERANCE}: {bad}")
    if interventions != cpp_interventions:
        sys.exit(f"FAIL: safety-filter interventions differ: python {interventions}, c++ {cpp_interventions}")

    # 3. The comparison can fail: the same loop with the AV at phi + 0.05 rad must differ by more.
    rows_off, _, _ = traci_run(scenario, phi + 0.05 if phi + 0.05 <= math.pi / 2 else phi - 0.05)
    worst_off, _, _ = compare(rows_off, cpp_rows)
    print(f"  self-check, python AV at phi +- 0.05 rad: max speed difference {worst_off['speed_mps']:.3g} m/s")
    if not max(worst_off.values()) > TOLERANCE:
        sys.exit("FAIL: a different phi went unnoticed: the comparison is not sensitive to the AV")
    print(f"OK: every difference <= {TOLERANCE}")


def traci_run(sc, phi_rad):
    """bridge/cosim.cpp's loop through TraCI; rows[(t, id)] = (position, speed, accel, gap)."""
    ids, lead_id, av_id = sc["ids"], sc["lead_id"], sc["av_id"]
    lead = sc["lead"]
    lead.k = 0
    traci.start(sc["sumo_cmd"])
    av = l2d.Controller("lstm", phi_rad=phi_rad)
    safety = l2d.SafetyFilter()
    rows = {}
    try:
        traci.simulationStep()  # vehicles departing at 0 are inserted here: that state is t = 0
        t0 = traci.simulation.getTime()
        dt = traci.simulation.getDeltaT()
        assert len(traci.vehicle.getIDList()) == len(ids)
        av.check_step(dt)
        for vid in (lead_id, av_id):
            traci.vehicle.setSpeedMode(vid, 32)
            traci.vehicle.setSpeed(vid, sc["depart_speed"][vid])
        length = {vid: traci.vehicle.getLength(vid) for vid in ids}
        ticks = round(sc["duration"] / dt)
        t = 0.0
        for k in range(ticks + 1):
            pos = {vid: sc["x0"][vid] + traci.vehicle.getDistance(vid) for vid in ids}
            speed = {vid: traci.vehicle.getSpeed(vid) for vid in ids}
            for i, vid in enumerate(ids):
                gap = pos[ids[i - 1]] - length[ids[i - 1]] - pos[vid] if i > 0 else math.nan
                rows[(round(t, 6), vid)] = (pos[vid], speed[vid], traci.vehicle.getAcceleration(vid), gap)
            if k == ticks:
                break
            traci.vehicle.setSpeed(lead_id, lead.speed_mps(t + dt))
            gap_av = pos[lead_id] - length[lead_id] - pos[av_id]
            a = av.step(gap_av, speed[av_id], speed[lead_id], dt)
            a = safety.filter(gap_av, speed[av_id], speed[lead_id], a, dt)
            traci.vehicle.setSpeed(av_id, max(0.0, speed[av_id] + a * dt))
            traci.simulationStep()
            t = traci.simulation.getTime() - t0
    finally:
        traci.close()
    return rows, safety.interventions, dt


def compare(rows, cpp_rows):
    """Largest |python - c++| per column, where it occurred, and (values equal in the bridge's
    6-decimal rounding, values compared)."""
    worst = {"position_m": 0.0, "speed_mps": 0.0, "accel_mps2": 0.0, "gap_m": 0.0}
    where = {}
    same = total = 0
    for r in cpp_rows:
        key = (round(float(r["t_s"]), 6), r["vehicle"])
        if key not in rows:
            sys.exit(f"FAIL: the Python run has no row for t = {key[0]} s, {key[1]}")
        py = dict(zip(worst, rows[key]))
        for col in worst:
            if col == "gap_m" and r[col] == "":
                continue
            d = abs(py[col] - float(r[col]))
            total += 1
            same += round(py[col] * 1e6) == round(float(r[col]) * 1e6)  # the bridge's micro units
            if d > worst[col]:
                worst[col], where[col] = d, key
    if len(cpp_rows) != len(rows):
        sys.exit(f"FAIL: {len(cpp_rows)} rows in timeseries.csv, {len(rows)} in the Python run")
    return worst, where, (same, total)


if __name__ == "__main__":
    main()
