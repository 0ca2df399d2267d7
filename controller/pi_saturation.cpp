#include "controller/pi_saturation.h"

#include "controller/checks.h"
#include "controller/registry.h"

#include <algorithm>
#include <cmath>

namespace l2d {

namespace {

// Safe-distance rule of the paper: dx_s = max(2 s * dv, 4 m).
constexpr double kSafeTimeS = 2.0;
constexpr double kMinSafeDistanceM = 4.0;

const ParamTable<PiSaturationParams> kParams{{
    {"gamma_m", &PiSaturationParams::gamma_m, 0, 200, "width of the alpha ramp above the safe distance [m]"},
    {"g_l_m", &PiSaturationParams::g_l_m, 0, 1000, "gap below which no catch-up speed is added [m]"},
    {"g_u_m", &PiSaturationParams::g_u_m, 0, 1000, "gap at which the full catch-up speed is added [m]"},
    {"v_catch_mps", &PiSaturationParams::v_catch_mps, 0, 20, "catch-up speed added to U at large gaps [m/s]"},
    {"window_s", &PiSaturationParams::window_s, 0, 3600, "length of the own-speed average U [s]"},
    {"a_min_mps2", &PiSaturationParams::a_min_mps2, -15, 0, "hardest braking applied [m/s^2]"},
    {"a_max_mps2", &PiSaturationParams::a_max_mps2, 0, 10, "strongest acceleration applied [m/s^2]"},
}};

}  // namespace

void validate(const PiSaturationParams& params) {
    require_positive(params.gamma_m, "gamma_m");
    require_non_negative(params.g_l_m, "g_l_m");
    require_positive(params.g_u_m - params.g_l_m, "g_u_m - g_l_m");
    require_non_negative(params.v_catch_mps, "v_catch_mps");
    require_positive(params.window_s, "window_s");
    require_negative(params.a_min_mps2, "a_min_mps2");
    require_positive(params.a_max_mps2, "a_max_mps2");
}

double pi_saturation_command_speed_mps(const PiSaturationParams& params, const Observation& obs,
                                       double average_speed_mps, double previous_command_mps) {
    const double s = obs.gap_m;
    const double dv = obs.leader_speed_mps - obs.speed_mps;
    const double dx_safe_m = std::max(kSafeTimeS * dv, kMinSafeDistanceM);
    const double catch_up = std::clamp((s - params.g_l_m) / (params.g_u_m - params.g_l_m), 0.0, 1.0);
    const double v_target = average_speed_mps + params.v_catch_mps * catch_up;
    const double alpha = std::clamp((s - dx_safe_m) / params.gamma_m, 0.0, 1.0);
    const double beta = 1.0 - 0.5 * alpha;
    return beta * (alpha * v_target + (1.0 - alpha) * obs.leader_speed_mps) +
           (1.0 - beta) * previous_command_mps;
}

static const PiSaturationParams& validated(const PiSaturationParams& params) {
    validate(params);
    return params;
}

PiSaturation::PiSaturation(const PiSaturationParams& params)
    : params_(validated(params)), own_speed_(params.window_s) {}

double PiSaturation::step_mps2(const Observation& obs, double dt_s) {
    // A free road (no leader: its "leader" is the AV's own speed): U, the mean of its own speed,
    // only follows what it already drives, so an AV starting there crept up at about 0.05 m/s^2
    // (a break-it review: trips of 252 s where humans took 98 s, its leader 250-800 m ahead). It
    // accelerates at a_max instead, up to the road's allowed speed, which the bridge caps; U and
    // the command are its current speed (the road, not traffic, set it), so that a leader coming
    // within reach continues from there instead of braking down to an older mean.
    if (obs.gap_m >= 0.99 * kFreeRoadGap_m) {
        own_speed_.reset();
        own_speed_.push(obs.speed_mps, dt_s);
        command_mps_ = obs.speed_mps;
        return params_.a_max_mps2;
    }
    const double average_mps = own_speed_.push(obs.speed_mps, dt_s);
    command_mps_ = pi_saturation_command_speed_mps(params_, obs, average_mps, command_mps_);
    return std::clamp((command_mps_ - obs.speed_mps) / dt_s, params_.a_min_mps2,
                      params_.a_max_mps2);
}

void PiSaturation::reset() {
    own_speed_.reset();
    command_mps_ = 0.0;
}

double PiSaturation::average_speed_mps() const { return own_speed_.mean(); }

L2D_REGISTER_CONTROLLER("pi_saturation",
                        "PI with saturation (Stern et al. 2018): tracks its own mean speed",
                        [](const ControllerConfig& config) {
                            return std::make_unique<PiSaturation>(
                                kParams.read(config, "pi_saturation"));
                        },
                        kParams.describe());

}  // namespace l2d
