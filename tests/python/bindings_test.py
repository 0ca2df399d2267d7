#!/usr/bin/env python3
"""ctest python.bindings: the learn2drive module's controllers, safety filter and model loader
against what the C++ headers promise (PYTHONPATH set by ctest to the built module)."""
import math
import sys
import warnings

import learn2drive as l2d

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


names = l2d.controller_names()
for expected in ("idm", "follower_stopper", "pi_saturation", "linear_acc", "lstm"):
    check(expected in names, f"controller '{expected}' not registered: {names}")

# Every controller by name: a finite acceleration, and reset() restores the first answer.
for name in names:
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        c = l2d.Controller(name, phi_rad=0.5)
    # A phi the controller does not read is said (run says it too), once; lstm reads it.
    unread = [str(w.message) for w in said if "reads no phi" in str(w.message)]
    check(unread == ([] if name == "lstm" else [f"controller '{name}' reads no phi: phi_rad = 0.5 has no effect"]),
          f"{name}: warnings at phi_rad=0.5: {[str(w.message) for w in said]}")
    check(c.name == name, f"{name}: name() is {c.name}")
    first = [c.step(20.0, 10.0, 9.0, 0.1) for _ in range(5)]
    c.reset()
    again = [c.step(20.0, 10.0, 9.0, 0.1) for _ in range(5)]
    check(all(math.isfinite(a) for a in first), f"{name}: non-finite acceleration {first}")
    check(first == again, f"{name}: reset() does not restore the state: {first} vs {again}")

# Each controller's parameters and phi flag, as the C++ registry has them (a review: Python had
# neither); leader_changed() is there and keeps the controller running.
for name in names:
    params = l2d.controller_params(name)
    check(all(set(p) == {"name", "default", "min", "max", "description"} for p in params), f"{name}: {params}")
    check(all(p["min"] <= p["default"] <= p["max"] for p in params), f"{name}: a default outside its range {params}")
    check(l2d.controller_reads_phi(name) == (name == "lstm"), f"{name}: reads_phi {l2d.controller_reads_phi(name)}")
    c = l2d.Controller(name)
    c.step(20.0, 10.0, 9.0, 0.1)
    c.leader_changed()
    check(math.isfinite(c.step(15.0, 10.0, 9.0, 0.1)), f"{name}: step after leader_changed")
check([p["name"] for p in l2d.controller_params("follower_stopper")].count("r_mps") == 1,
      f"follower_stopper's params: {l2d.controller_params('follower_stopper')}")
# A bool is no gap (pybind11 took True as 1 m); NumPy-free floats and ints still work.
try:
    l2d.Controller("idm").step(True, 10.0, 9.0, 0.1)
    check(False, "step(True, ...) raised nothing")
except TypeError:
    pass
check(math.isfinite(l2d.Controller("idm").step(20, 10, 9, 0.1)), "step with ints")
for call in (lambda: l2d.SafetyFilter().filter(True, 10.0, 9.0, 0.5, 0.1),
             lambda: l2d.LstmNetwork.load(l2d.default_lstm_model_path()).step(l2d.LstmState(), 20.0, 10.0, 9.0, False)):
    try:
        call()
        check(False, "a bool argument raised nothing")
    except TypeError:
        pass
try:
    l2d.controller_params("no_such")
    check(False, "controller_params of an unknown name raised nothing")
except l2d.InputError:
    pass

# idm is the paper's formula (controller/idm.h), parameters by name.
p = dict(v0_mps=30.0, a_max_mps2=1.0, b_mps2=1.5, s0_m=2.0, tau_s=1.0, delta=4.0)
idm = l2d.Controller("idm", params={"v0_mps": 25.0})
s, v, vl = 20.0, 10.0, 9.0
s_star = p["s0_m"] + v * p["tau_s"] + v * (v - vl) / (2 * math.sqrt(p["a_max_mps2"] * p["b_mps2"]))
expected = p["a_max_mps2"] * (1 - (v / 25.0) ** p["delta"] - (s_star / s) ** 2)
check(abs(idm.step(s, v, vl, 0.1) - expected) < 1e-12, f"idm: {idm.step(s, v, vl, 0.1)} vs formula {expected}")

# Bad input raises InputError (a ValueError and a learn2drive.Error) with the C++ message.
for bad, part in (((lambda: l2d.Controller("no_such")), "unknown controller 'no_such'"),
                  ((lambda: l2d.Controller("idm", params={"v0": 1.0})), "unknown parameter 'v0'"),
                  ((lambda: l2d.Controller("lstm", phi_rad=2.0)), "phi_rad must be in [0, pi/2]"),
                  ((lambda: l2d.Controller("idm", phi_rad=99.0)), "phi_rad must be in [0, pi/2]"),
                  ((lambda: l2d.Controller("lstm", model_path="/no/such.l2dm")), "/no/such.l2dm"),
                  ((lambda: l2d.LstmNetwork.load("/no/such.l2dm")), "/no/such.l2dm"),
                  ((lambda: l2d.Controller("lstm").check_step(1.0)), "does not fit the model's step"),
                  ((lambda: l2d.SafetyFilter(margin_m=-1.0)), "margin"),
                  ((lambda: l2d.parse_angle("pie")), "pie"),
                  # Found by a break-it review: NaN came back as NaN (or stayed in PI's memory for
                  # good), a dt of 0 or below ran, and LstmNetwork skipped the phi range.
                  ((lambda: l2d.Controller("pi_saturation").step(float("nan"), 10.0, 10.0, 0.1)),
                   "gap_m must be finite"),
                  ((lambda: l2d.Controller("idm").step(20.0, float("inf"), 10.0, 0.1)), "speed_mps must be finite"),
                  # idm.step at 1e308 m/s returned -inf (the IDM's (v/v0)^delta overflowed).
                  ((lambda: l2d.Controller("idm").step(20.0, 1e308, 10.0, 0.1)), "speed_mps must be within"),
                  ((lambda: l2d.Controller("idm").step(20.0, 10.0, 10.0, 0.0)), "dt_s must be in [0.001, 10] s"),
                  ((lambda: l2d.Controller("linear_acc").check_step(float("nan"))), "dt_s must be in [0.001, 10] s"),
                  # A second build-on-it review: 1e-9 s raised MemoryError (FollowerStopper's 10 s
                  # window asked for 10^10 samples); the range is run --step-length's.
                  ((lambda: l2d.Controller("follower_stopper", params={"r_window_s": 10.0}).step(20.0, 10.0, 9.0, 1e-9)),
                   "dt_s must be in [0.001, 10] s"),
                  ((lambda: l2d.SafetyFilter(l2d.SafetyFilterParams())), None),
                  # A third review: an unknown name's summary was "", the filter took dt 1e-9 and 1e6.
                  ((lambda: l2d.controller_summary("nope")), "unknown controller 'nope'"),
                  ((lambda: l2d.data_path("/etc/passwd")), "is not a path below the data folder"),
                  ((lambda: l2d.data_path("models/../../x")), "is not a path below the data folder"),
                  ((lambda: l2d.data_path("models/lstm_svo.l2dm")), None),
                  ((lambda: l2d.SafetyFilter().filter(20.0, 10.0, 9.0, 1.0, 1e-9)), "dt_s must be in [0.001, 10] s"),
                  ((lambda: l2d.Controller("lstm", phi_rad=1.57085)), None),
                  ((lambda: l2d.Controller("lstm", phi_rad=1.5709 + 1e-3)), "phi_rad must be in [0, pi/2]"),
                  ((lambda: l2d.SafetyFilter().filter(float("nan"), 30.0, 0.0, 1.0, 0.1)), "gap_m must be finite"),
                  ((lambda: l2d.LstmNetwork.load(l2d.default_lstm_model_path()).step(
                      l2d.LstmState(), 20.0, 10.0, 10.0, float("nan"))), "phi_rad must be in [0, pi/2]"),
                  ((lambda: l2d.LstmNetwork.load(l2d.default_lstm_model_path()).envelope_mps2(9.0)),
                   "phi_rad must be in [0, pi/2]")):
    try:
        bad()
        if part is not None:
            failures.append(f"no error (expected '{part}')")
    except l2d.InputError as e:
        check(isinstance(e, ValueError) and isinstance(e, l2d.Error), "InputError is not a ValueError and an Error")
        check(part is not None and part in str(e), f"message '{e}' lacks '{part}'")
# 1.5708 is pi/2 here as in run --phi (it was refused), and the IDM's own speed a little below 0
# (sensor noise) gives a number, not NaN.
check(l2d.Controller("lstm", phi_rad=1.5708).step(20.0, 10.0, 10.0, 0.1) ==
      l2d.Controller("lstm", phi_rad=math.pi / 2).step(20.0, 10.0, 10.0, 0.1), "phi 1.5708 is not pi/2")
for name in ("idm", "idm_sumo"):
    a = l2d.Controller(name).step(20.0, -1.0, 9.0, 0.1)
    check(math.isfinite(a), f"{name} at v = -1 m/s: {a}")
# SafetyFilterParams is checked when set (a break-it review: margin_m = nan was taken and raised only
# at SafetyFilter(params)); a refused value leaves the settings as they were.
bad_params = l2d.SafetyFilterParams()
for value in (-1.0, float("nan")):
    try:
        bad_params.margin_m = value
        failures.append(f"SafetyFilterParams.margin_m took {value}")
    except l2d.InputError:
        pass
check(bad_params.margin_m == l2d.SafetyFilterParams().margin_m, "a refused margin_m was kept")
# SafetyFilterParams takes the keywords SafetyFilter takes (it raised TypeError), checked as before.
kw = l2d.SafetyFilterParams(av_decel_mps2=5.0, margin_m=3.0)
check(kw.av_decel_mps2 == 5.0 and kw.margin_m == 3.0 and kw.leader_decel_mps2 == l2d.SafetyFilterParams().leader_decel_mps2,
      "SafetyFilterParams keywords")
try:
    l2d.SafetyFilterParams(margin_m=-1.0)
    failures.append("SafetyFilterParams(margin_m=-1) was taken")
except l2d.InputError:
    pass
# A break-it review of the module: bools were numbers to the constructors, settings and check_step;
# 1.5708 was pi/2 for Controller but refused by LstmNetwork.step, envelope_mps2 and controller; an int
# too large for a float was "not a number"; copy.copy said "cannot pickle"; a controller without
# parameters listed "(known:)"; 10.000001 s was "(got 10)".
import copy
for make, what in ((lambda: l2d.Controller("lstm", phi_rad=True), "Controller phi_rad"),
                   (lambda: l2d.Controller("follower_stopper", params={"r_mps": True}), "params value"),
                   (lambda: l2d.SafetyFilter(av_decel_mps2=True), "SafetyFilter av_decel_mps2"),
                   (lambda: l2d.SafetyFilterParams(margin_m=True), "SafetyFilterParams margin_m"),
                   (lambda: setattr(l2d.SafetyFilterParams(), "av_decel_mps2", True), "SafetyFilterParams setter"),
                   (lambda: l2d.Controller("idm").check_step(True), "check_step"),
                   (lambda: l2d.LstmNetwork.load(l2d.default_lstm_model_path()).envelope_mps2(True), "envelope_mps2"),
                   (lambda: l2d.LstmNetwork.load(l2d.default_lstm_model_path()).controller(True), "controller"),
                   (lambda: copy.copy(l2d.Controller("idm")), "copy.copy"),
                   (lambda: copy.deepcopy(l2d.Controller("idm")), "copy.deepcopy")):
    try:
        make()
        failures.append(f"{what}: no TypeError")
    except TypeError as e:
        check("pickle" not in str(e), f"{what}: '{e}'")
# The setter's TypeError names the field (it said "value must be a number").
try:
    l2d.SafetyFilterParams().margin_m = "3"
    failures.append("SafetyFilterParams.margin_m took a str")
except TypeError as e:
    check("SafetyFilterParams.margin_m must be a number" in str(e), f"setter message '{e}'")
net = l2d.LstmNetwork.load(l2d.default_lstm_model_path())
check(net.envelope_mps2(1.5708) == net.envelope_mps2(math.pi / 2), "envelope_mps2(1.5708) is not pi/2")
check(net.step(l2d.LstmState(), 20.0, 10.0, 10.0, 1.5708) == net.step(l2d.LstmState(), 20.0, 10.0, 10.0, math.pi / 2),
      "LstmNetwork.step at 1.5708 is not pi/2")
check(net.controller(1.5708).step(20.0, 10.0, 10.0, 0.1) == net.controller(math.pi / 2).step(20.0, 10.0, 10.0, 0.1),
      "LstmNetwork.controller(1.5708) is not pi/2")
for bad, part in (((lambda: l2d.Controller("idm").step(10 ** 400, 10.0, 10.0, 0.1)), "gap_m must be finite (got an int too large"),
                  ((lambda: l2d.Controller("lstm", params={"x": 1})), "unknown parameter 'x' (it takes no parameters)"),
                  ((lambda: l2d.Controller("idm").step(20.0, 10.0, 10.0, 10.000001)), "(got 10.000001)")):
    try:
        bad()
        failures.append(f"no error (expected '{part}')")
    except l2d.InputError as e:
        check(part in str(e), f"message '{e}' lacks '{part}'")
# params is a copy: setting NaN on it turned the filter off (the raw +1 m/s^2 came back 5 m behind
# a stopped car at 20 m/s).
guarded = l2d.SafetyFilter()
copied = guarded.params
copied.max_decel_mps2 = 1.0
try:
    guarded.params.max_decel_mps2 = float("nan")  # refused when set now, on the copy too
    failures.append("SafetyFilterParams.max_decel_mps2 took nan")
except l2d.InputError:
    pass
check(guarded.filter(5.0, 20.0, 0.0, 1.0, 0.1) == -9.0, "changing SafetyFilter.params changed the filter")
check(l2d.__version__.count(".") == 2, f"__version__ {l2d.__version__!r}")

# Safety filter: never raises a command, lowers it when closing in fast, counts interventions.
f = l2d.SafetyFilter()
check(f.filter(50.0, 10.0, 10.0, 1.0, 0.1) == 1.0, "filter changed a safe command")
check(l2d.SafetyFilter().filter(50.0, 10.0, 10.0, float("-inf"), 0.1) == 0.0, "an infinite command is held at 0, not passed on")
lowered = f.filter(5.0, 20.0, 0.0, 1.0, 0.1)
check(lowered < 0.0, f"filter did not brake at 5 m closing at 20 m/s: {lowered}")
check(f.interventions == 1 and f.last_intervened, f"interventions {f.interventions}")
f.reset()
check(f.interventions == 0, "reset() kept the intervention count")
# A NaN command (a faulty controller) is held at 0 and lowered as needed: 1 m behind a stopped
# leader at 30 m/s the filter brakes as hard as it may, as it does for a finite command.
nan_cmd = f.filter(1.0, 30.0, 0.0, float("nan"), 0.1)
check(nan_cmd == f.filter(1.0, 30.0, 0.0, 2.0, 0.1) == -9.0, f"NaN command gave {nan_cmd}")
check(f.filter(50.0, 10.0, 10.0, float("nan"), 0.1) == 0.0, "a NaN command on a free road is not held at 0")
check(f.interventions == 3, f"a NaN command is an intervention: {f.interventions}")

# Model loader: the shipped model; its controller equals the registry's lstm at the same phi.
net = l2d.LstmNetwork.load(l2d.default_lstm_model_path())
check(abs(net.dt_s - 0.1) < 1e-12, f"shipped model dt {net.dt_s}")
lo, hi = net.envelope_mps2(math.pi / 2)
check(lo < 0.0 < hi, f"envelope ({lo}, {hi})")
a_reg = l2d.Controller("lstm", phi_rad=math.pi / 4)
a_net = net.controller(math.pi / 4)
state = l2d.LstmState()
for k in range(30):
    x = (20.0 + 0.1 * k, 10.0, 9.5)
    r1, r2 = a_reg.step(*x, net.dt_s), a_net.step(*x, net.dt_s)
    r3 = net.step(state, *x, math.pi / 4)
    check(r1 == r2 == r3, f"tick {k}: registry {r1}, network controller {r2}, network step {r3}")
    check(lo <= r1 <= net.envelope_mps2(math.pi / 4)[1], f"tick {k}: {r1} outside the envelope")

if failures:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)
print(f"python.bindings: OK ({len(names)} controllers: {' '.join(names)})")
