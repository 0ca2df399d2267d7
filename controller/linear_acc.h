// Constant-time-gap linear ACC (gains of Milanes & Shladover 2014). Reads gap s [m], own speed v
// and leader speed v_l [m/s]; returns acceleration [m/s^2], stateless, so any dt works:
//   a = clip(k_gap (s - s0 - T v) + k_speed (v_l - v), a_min, a_max).
// The comfort floor a_min cannot avoid a crash behind a leader's emergency stop; pair it with
// SafetyFilter (controller/safety_filter.h), which is what that floor is designed around.
#pragma once

#include "car_following.h"

#include <string>

namespace l2d {

struct LinearAccParams {
    double k_gap_ps2 = 0.23;   ///< gain on the spacing error [1/s^2]
    double k_speed_ps = 0.07;  ///< gain on the speed difference v_l - v [1/s]
    double time_gap_s = 1.5;   ///< desired time gap T [s]
    double s0_m = 2.0;         ///< desired standstill gap [m]
    double a_min_mps2 = -3.0;  ///< hardest braking applied (comfort bound) [m/s^2]
    double a_max_mps2 = 1.5;   ///< strongest acceleration applied [m/s^2]
};

/// Throws ControllerError naming the bad field (k_gap_ps2 > 0; k_speed_ps, time_gap_s, s0_m >= 0;
/// a_min_mps2 < 0 < a_max_mps2; all finite).
void validate(const LinearAccParams& params);

/// The clipped control law above, pure.
double linear_acc_acceleration_mps2(const LinearAccParams& params, const Observation& obs);

/// Registered as "linear_acc"; params keys: the LinearAccParams field names.
class LinearAcc : public CarFollowingController {
public:
    explicit LinearAcc(const LinearAccParams& params = {});
    std::string name() const override { return "linear_acc"; }
    const LinearAccParams& params() const { return params_; }

protected:
    /// The law; acceleration_mps2 (car_following.h) has checked obs and dt_s.
    double step_mps2(const Observation& obs, double dt_s) override;

private:
    LinearAccParams params_;
};

}  // namespace l2d
