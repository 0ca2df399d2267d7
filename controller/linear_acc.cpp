#include "controller/linear_acc.h"

#include "controller/checks.h"
#include "controller/registry.h"

#include <algorithm>

namespace l2d {

namespace {

LinearAccParams linear_acc_params_from(const ControllerConfig& config) {
    ParamReader in(config, "linear_acc");
    LinearAccParams p;
    p.k_gap_ps2 = in.get("k_gap_ps2", p.k_gap_ps2);
    p.k_speed_ps = in.get("k_speed_ps", p.k_speed_ps);
    p.time_gap_s = in.get("time_gap_s", p.time_gap_s);
    p.s0_m = in.get("s0_m", p.s0_m);
    p.a_min_mps2 = in.get("a_min_mps2", p.a_min_mps2);
    p.a_max_mps2 = in.get("a_max_mps2", p.a_max_mps2);
    in.reject_unknown();
    return p;
}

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

double LinearAcc::acceleration_mps2(const Observation& obs, double /*dt_s*/) {
    return linear_acc_acceleration_mps2(params_, obs);
}

L2D_REGISTER_CONTROLLER("linear_acc", "Constant-time-gap linear ACC (Milanes & Shladover 2014)",
                        [](const ControllerConfig& config) {
                            return std::make_unique<LinearAcc>(linear_acc_params_from(config));
                        });

}  // namespace l2d
