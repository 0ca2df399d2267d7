#include "controller/follower_stopper.h"

#include "controller/checks.h"
#include "controller/registry.h"

#include <algorithm>

namespace l2d {

namespace {

const ParamTable<FollowerStopperParams> kParams{{
    {"r_mps", &FollowerStopperParams::r_mps, 0, 70, "desired speed r [m/s] (unused when r_window_s > 0)"},
    {"dx0_1_m", &FollowerStopperParams::dx0_1_m, 0, 200, "stop window edge [m]"},
    {"dx0_2_m", &FollowerStopperParams::dx0_2_m, 0, 200, "follow-leader window edge [m]"},
    {"dx0_3_m", &FollowerStopperParams::dx0_3_m, 0, 200, "desired-speed window edge [m]"},
    {"d1_mps2", &FollowerStopperParams::d1_mps2, 0.05, 15, "deceleration widening window 1 when closing in [m/s^2]"},
    {"d2_mps2", &FollowerStopperParams::d2_mps2, 0.05, 15, "same for window 2 [m/s^2]"},
    {"d3_mps2", &FollowerStopperParams::d3_mps2, 0.05, 15, "same for window 3 [m/s^2]"},
    {"a_min_mps2", &FollowerStopperParams::a_min_mps2, -15, 0, "hardest braking applied [m/s^2]"},
    {"a_max_mps2", &FollowerStopperParams::a_max_mps2, 0, 10, "strongest acceleration applied [m/s^2]"},
    {"r_window_s", &FollowerStopperParams::r_window_s, 0, 3600, "0: r = r_mps; > 0: r = running mean of the leader speed over this window [s]"},
}};

}  // namespace

void validate(const FollowerStopperParams& params) {
    require_non_negative(params.r_mps, "r_mps");
    require_non_negative(params.dx0_1_m, "dx0_1_m");
    require_positive(params.dx0_2_m - params.dx0_1_m, "dx0_2_m - dx0_1_m");
    require_positive(params.dx0_3_m - params.dx0_2_m, "dx0_3_m - dx0_2_m");
    require_positive(params.d3_mps2, "d3_mps2");
    require_non_negative(params.d2_mps2 - params.d3_mps2, "d2_mps2 - d3_mps2");
    require_non_negative(params.d1_mps2 - params.d2_mps2, "d1_mps2 - d2_mps2");
    require_negative(params.a_min_mps2, "a_min_mps2");
    require_positive(params.a_max_mps2, "a_max_mps2");
    require_non_negative(params.r_window_s, "r_window_s");
}

double follower_stopper_command_speed_mps(const FollowerStopperParams& params,
                                          const Observation& obs) {
    const double dv_closing = std::min(obs.leader_speed_mps - obs.speed_mps, 0.0);
    const double widening_m2ps2 = dv_closing * dv_closing;
    const double dx1 = params.dx0_1_m + widening_m2ps2 / (2.0 * params.d1_mps2);
    const double dx2 = params.dx0_2_m + widening_m2ps2 / (2.0 * params.d2_mps2);
    const double dx3 = params.dx0_3_m + widening_m2ps2 / (2.0 * params.d3_mps2);
    const double vbar = std::min(std::max(obs.leader_speed_mps, 0.0), params.r_mps);
    const double s = obs.gap_m;
    if (s <= dx1) return 0.0;
    if (s <= dx2) return vbar * (s - dx1) / (dx2 - dx1);
    if (s <= dx3) return vbar + (params.r_mps - vbar) * (s - dx2) / (dx3 - dx2);
    return params.r_mps;
}

FollowerStopper::FollowerStopper(const FollowerStopperParams& params) : params_(params), r_mps_(params.r_mps) {
    validate(params_);
    if (params_.r_window_s > 0.0) leader_speed_.emplace(params_.r_window_s, "r_window_s");
}

void FollowerStopper::reset() {
    if (leader_speed_) leader_speed_->reset();
    r_mps_ = params_.r_mps;
}

double FollowerStopper::step_mps2(const Observation& obs, double dt_s) {
    FollowerStopperParams now = params_;
    // With r from the leader's speed, a free road (no leader: its "leader" is the AV's own speed)
    // gives no speed to average, and an AV standing there never started (a break-it review on
    // SUMO's game network "square": an AV stood for the whole run and blocked its lane). It
    // accelerates at a_max instead, up to the road's allowed speed, which the bridge caps.
    if (leader_speed_ && obs.gap_m >= 0.99 * kFreeRoadGap_m) return now.a_max_mps2;
    if (leader_speed_) now.r_mps = leader_speed_->push(std::max(obs.leader_speed_mps, 0.0), dt_s);
    r_mps_ = now.r_mps;
    const double v_cmd = follower_stopper_command_speed_mps(now, obs);
    return std::clamp((v_cmd - obs.speed_mps) / dt_s, now.a_min_mps2, now.a_max_mps2);
}

L2D_REGISTER_CONTROLLER("follower_stopper",
                        "FollowerStopper (Stern et al. 2018): speed command from gap windows",
                        [](const ControllerConfig& config) {
                            return std::make_unique<FollowerStopper>(
                                kParams.read(config, "follower_stopper"));
                        },
                        kParams.describe());

}  // namespace l2d
