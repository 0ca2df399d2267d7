#include "controller/linear_acc.h"

#include "controller/checks.h"
#include "controller/registry.h"

#include <algorithm>

namespace l2d {

namespace {

const ParamTable<LinearAccParams> kParams{{
    {"k_gap_ps2", &LinearAccParams::k_gap_ps2, 0, 10, "gain on the spacing error [1/s^2]"},
    {"k_speed_ps", &LinearAccParams::k_speed_ps, 0, 10, "gain on the speed difference v_l - v [1/s]"},
    {"time_gap_s", &LinearAccParams::time_gap_s, 0, 10, "desired time gap T [s]"},
    {"s0_m", &LinearAccParams::s0_m, 0, 20, "desired standstill gap [m]"},
    {"a_min_mps2", &LinearAccParams::a_min_mps2, -15, 0, "hardest braking applied [m/s^2]"},
    {"a_max_mps2", &LinearAccParams::a_max_mps2, 0, 10, "strongest acceleration applied [m/s^2]"},
}};

}  // namespace

void validate(const LinearAccParams& params) {
    require_positive(params.k_gap_ps2, "k_gap_ps2");
    require_non_negative(params.k_speed_ps, "k_speed_ps");
    require_non_negative(params.time_gap_s, "time_gap_s");
    require_non_negative(params.s0_m, "s0_m");
    require_negative(params.a_min_mps2, "a_min_mps2");
    require_positive(params.a_max_mps2, "a_max_mps2");
}

double linear_acc_acceleration_mps2(const LinearAccParams& params, const Observation& obs) {
    const double spacing_error_m =
        obs.gap_m - params.s0_m - params.time_gap_s * obs.speed_mps;
    const double a = params.k_gap_ps2 * spacing_error_m +
                     params.k_speed_ps * (obs.leader_speed_mps - obs.speed_mps);
    return std::clamp(a, params.a_min_mps2, params.a_max_mps2);
}

LinearAcc::LinearAcc(const LinearAccParams& params) : params_(params) { validate(params_); }

double LinearAcc::step_mps2(const Observation& obs, double /*dt_s*/) {
    return linear_acc_acceleration_mps2(params_, obs);
}

L2D_REGISTER_CONTROLLER("linear_acc", "Constant-time-gap linear ACC (Milanes & Shladover 2014)",
                        [](const ControllerConfig& config) {
                            return std::make_unique<LinearAcc>(kParams.read(config, "linear_acc"));
                        },
                        kParams.describe());

}  // namespace l2d
