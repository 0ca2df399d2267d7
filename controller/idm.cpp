#include "controller/idm.h"

#include "common/format.h"

#include <string>

#include "controller/checks.h"
#include "controller/registry.h"

#include <algorithm>
#include <cmath>

namespace l2d {

const ParamTable<IdmParams>& idm_param_table() {
    static const ParamTable<IdmParams> table{{
    {"v0_mps", &IdmParams::v0_mps, 0, 70, "desired free-road speed v0 [m/s]"},
    {"a_max_mps2", &IdmParams::a_max_mps2, 0.05, 10, "maximum acceleration a_max [m/s^2]"},
    {"b_mps2", &IdmParams::b_mps2, 0.05, 10, "comfortable deceleration b [m/s^2]"},
    {"s0_m", &IdmParams::s0_m, 0, 20, "jam distance s0 [m]"},
    {"tau_s", &IdmParams::tau_s, 0, 10, "desired time headway tau [s]"},
    {"delta", &IdmParams::delta, 1, 20, "free-road acceleration exponent delta [-]"},
    }};
    return table;
}

void validate(const IdmParams& params) {
    require_positive(params.v0_mps, "v0_mps");
    require_positive(params.a_max_mps2, "a_max_mps2");
    require_positive(params.b_mps2, "b_mps2");
    require_positive(params.s0_m, "s0_m");
    require_positive(params.tau_s, "tau_s");
    require_positive(params.delta, "delta");
}

void validate_plausible(const IdmParams& params) {
    validate(params);
    idm_param_table().check_ranges(params, "");
}

double idm_equilibrium_gap_m(const IdmParams& params, double speed_mps) {
    if (!(speed_mps >= 0.0 && speed_mps < params.v0_mps)) {
        throw ControllerError("idm_equilibrium_gap_m: speed_mps must be in [0, v0_mps)");
    }
    return idm_equilibrium_gap_law_m(params, speed_mps);
}

double idm_equilibrium_speed_mps(const IdmParams& params, double gap_m) {
    if (std::isnan(gap_m)) throw ControllerError("idm_equilibrium_speed_mps: gap_m is NaN");
    if (gap_m <= params.s0_m) return 0.0;
    // At equal speeds the acceleration falls strictly with v: positive at v = 0 (gap > s0),
    // negative at v = v0. Its root is the equilibrium, with no sqrt domain to worry about.
    double lo_mps = 0.0;
    double hi_mps = params.v0_mps;
    // 100 halvings shrink [0, v0] below double resolution for any v0; a tolerance-based stop
    // could spin forever once v0 is so large that 1e-12 is under one ulp.
    for (int halving = 0; halving < 100; ++halving) {
        const double mid_mps = 0.5 * (lo_mps + hi_mps);
        if (idm_acceleration_mps2(params, gap_m, mid_mps, mid_mps) > 0.0) {
            lo_mps = mid_mps;
        } else {
            hi_mps = mid_mps;
        }
    }
    return 0.5 * (lo_mps + hi_mps);
}

std::map<std::string, double> idm_controller_params(const IdmParams& params) {
    std::map<std::string, double> out;
    for (const auto& field : idm_param_table().fields) out[field.name] = params.*field.member;
    return out;
}

IdmController::IdmController(const IdmParams& params) : params_(params) { validate(params_); }

double IdmController::step_mps2(const Observation& obs, double /*dt_s*/) {
    // The law needs v >= 0 ((v/v0)^delta of a v below 0 is NaN for a delta like 4.5); a speed
    // measured with sensor noise near a standstill may be a little below 0, and the review's
    // Python call with v = -1 returned NaN.
    return idm_acceleration_mps2(params_, obs.gap_m, std::max(0.0, obs.speed_mps), obs.leader_speed_mps);
}

L2D_REGISTER_CONTROLLER("idm", "Intelligent Driver Model, the seed paper's human driver",
                        [](const ControllerConfig& config) {
                            return std::make_unique<IdmController>(idm_param_table().read(config, "idm"));
                        },
                        idm_param_table().describe(), idm_controller_params);

}  // namespace l2d
