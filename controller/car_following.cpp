#include "controller/car_following.h"

#include "controller/checks.h"

namespace l2d {

double CarFollowingController::acceleration_mps2(const Observation& obs, double dt_s) {
    require_valid_observation(obs);
    require_step_length(dt_s, "dt_s");
    return step_mps2(obs, dt_s);
}

}  // namespace l2d
