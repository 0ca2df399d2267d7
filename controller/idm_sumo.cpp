#include "controller/idm_sumo.h"

#include "controller/registry.h"

#include <algorithm>
#include <cmath>

namespace l2d {

double idm_sumo_acceleration_mps2(const IdmParams& params, double gap_m, double speed_mps, double leader_speed_mps) {
    // v tau + v (v - v_l) / (2 sqrt(a_max b)) >= 0 exactly when v_l <= v + 2 tau sqrt(a_max b) (or
    // v = 0): SUMO's clamp is the paper's law with the leader's speed capped there, where the
    // dynamic part is 0 and s* = s0.
    const double cap_mps = speed_mps + 2.0 * params.tau_s * std::sqrt(params.a_max_mps2 * params.b_mps2);
    return idm_acceleration_mps2(params, gap_m, speed_mps, std::min(leader_speed_mps, cap_mps));
}

IdmSumoController::IdmSumoController(const IdmParams& params) : params_(params) { validate(params_); }

double IdmSumoController::step_mps2(const Observation& obs, double /*dt_s*/) {
    return idm_sumo_acceleration_mps2(params_, obs.gap_m, std::max(0.0, obs.speed_mps), obs.leader_speed_mps);  // v >= 0: as idm
}

L2D_REGISTER_CONTROLLER("idm_sumo",
                        "SUMO's IDM (s* >= s0): a human-like AV that does not brake for a faster vehicle cutting in",
                        [](const ControllerConfig& config) {
                            return std::make_unique<IdmSumoController>(idm_param_table().read(config, "idm_sumo"));
                        },
                        idm_param_table().describe(), idm_controller_params);

}  // namespace l2d
