// FollowerStopper (Stern et al. 2018, Tucson ring field test). Reads gap s [m], own speed v and
// leader speed v_l [m/s] each tick of length dt [s]; returns a = clip((v_cmd - v)/dt, a_min, a_max)
// [m/s^2], where v_cmd blends 0, vbar = min(max(v_l, 0), r) and r over three gap windows
// dx_k = dx0_k + min(v_l - v, 0)^2 / (2 d_k) (equations in follower_stopper_command_speed_mps).
// Desired speed r: the fixed r_mps, or, with r_window_s > 0, r(t) = the mean of the leader speeds
// it measured over the last r_window_s seconds (causal: only what the AV senses, this tick
// included; over the ticks so far until the window is covered). With r_window_s > 0 a free road
// (gap >= 99 % of kFreeRoadGap_m: no leader) adds nothing to that mean and returns a_max: the AV
// accelerates to whatever speed the road allows (the engine caps it).
#pragma once

#include "car_following.h"
#include "running_mean.h"

#include <optional>

#include <string>

namespace l2d {

struct FollowerStopperParams {
    /// Desired speed r [m/s]. The field test set r a little under the speed the ring could
    /// sustain; 4.0 sits just under the 4.82 m/s uniform-flow bound of 22 IDM vehicles on the
    /// 260 m ring (controllers.md). Set it per scenario.
    double r_mps = 4.0;
    double dx0_1_m = 4.5;     ///< stop window edge [m]
    double dx0_2_m = 5.25;    ///< follow-leader window edge [m]
    double dx0_3_m = 6.0;     ///< desired-speed window edge [m]
    double d1_mps2 = 1.5;     ///< deceleration widening window 1 when closing in [m/s^2]
    double d2_mps2 = 1.0;     ///< same for window 2 [m/s^2]
    double d3_mps2 = 0.5;     ///< same for window 3 [m/s^2]
    double a_min_mps2 = -3.0; ///< hardest braking applied [m/s^2]
    double a_max_mps2 = 1.5;  ///< strongest acceleration applied [m/s^2]
    /// 0: r = r_mps, fixed. > 0: r(t) = running mean of max(v_l, 0) over the last r_window_s [s]
    /// (a speed the traffic ahead actually sustains, as the CIRCLES deployments' speed planners
    /// aim at; 30 s in learn2drive platoon-benchmark); r_mps is then unused.
    double r_window_s = 0.0;
};

/// Throws ControllerError naming the bad field. Besides finiteness and signs it requires
/// dx0_1 < dx0_2 < dx0_3 and d1 >= d2 >= d3 > 0: together they keep dx_1 < dx_2 < dx_3 for any
/// dv, so neither interpolation divides by zero.
void validate(const FollowerStopperParams& params);

/// The paper's commanded speed [m/s]. With dv- = min(v_l - v, 0), dx_k = dx0_k + dv-^2/(2 d_k),
/// vbar = min(max(v_l, 0), r):
///   v_cmd = 0                                        if s <= dx_1
///         = vbar (s - dx_1)/(dx_2 - dx_1)            if s <= dx_2
///         = vbar + (r - vbar)(s - dx_2)/(dx_3 - dx_2) if s <= dx_3
///         = r                                        otherwise.
/// The third region uses (r - vbar) as in the paper, not the (r - v) of a common open-source port.
double follower_stopper_command_speed_mps(const FollowerStopperParams& params,
                                          const Observation& obs);

/// Registered as "follower_stopper"; params keys: the FollowerStopperParams field names.
/// With r_window_s = 0 stateless: the commanded speed depends on the current observation only.
/// With r_window_s > 0 its state is the leader-speed RunningMean (running_mean.h); reset() empties it.
/// Leader change: the running mean is carried over (it estimates the speed of the traffic ahead,
/// which a new leader in the same stream shares).
class FollowerStopper : public CarFollowingController {
public:
    explicit FollowerStopper(const FollowerStopperParams& params = {});
    void reset() override;
    std::string name() const override { return "follower_stopper"; }
    const FollowerStopperParams& params() const { return params_; }
    /// The desired speed r [m/s] of the last call (r_mps before any call).
    double desired_speed_mps() const { return r_mps_; }

protected:
    /// The law; acceleration_mps2 (car_following.h) has checked obs and dt_s.
    double step_mps2(const Observation& obs, double dt_s) override;

private:
    FollowerStopperParams params_;
    std::optional<RunningMean> leader_speed_;  // engaged when r_window_s > 0
    double r_mps_;
};

}  // namespace l2d
