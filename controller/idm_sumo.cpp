#include "controller/idm_sumo.h"

#include "controller/registry.h"

#include <algorithm>
#include <cmath>

namespace l2d {

double idm_sumo_acceleration_mps2(const IdmParams& params, double gap_m, double speed_mps, double leader_speed_mps) {
    const double v = speed_mps;
    const double dynamic_m =
        v * params.tau_s + v * (v - leader_speed_mps) / (2.0 * std::sqrt(params.a_max_mps2 * params.b_mps2));
    const double s_star_m = params.s0_m + std::max(0.0, dynamic_m);
    const double ratio = s_star_m / std::max(gap_m, kIdmMinGapM);
    return params.a_max_mps2 * (1.0 - std::pow(v / params.v0_mps, params.delta) - ratio * ratio);
}

IdmSumoController::IdmSumoController(const IdmParams& params) : params_(params) { validate(params_); }

double IdmSumoController::acceleration_mps2(const Observation& obs, double /*dt_s*/) {
    return idm_sumo_acceleration_mps2(params_, obs.gap_m, obs.speed_mps, obs.leader_speed_mps);
}

L2D_REGISTER_CONTROLLER("idm_sumo",
                        "SUMO's IDM (s* >= s0): a human-like AV that does not brake for a faster vehicle cutting in",
                        [](const ControllerConfig& config) {
                            return std::make_unique<IdmSumoController>(idm_param_table().read(config, "idm_sumo"));
                        },
                        idm_param_table().describe(), idm_controller_params);

}  // namespace l2d
