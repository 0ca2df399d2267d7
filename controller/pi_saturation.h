// PI controller with saturation (Stern et al. 2018). Reads gap s [m], own speed v and leader speed
// v_l [m/s] each tick of length dt [s]; returns a = clip((v_cmd - v)/dt, a_min, a_max) [m/s^2].
// State: U, the mean of its own speed over the last window_s, and the previous command v_cmd:
//   v_cmd(t) = beta (alpha v_target + (1 - alpha) v_l) + (1 - beta) v_cmd(t - dt).
// A free road (gap >= 99 % of kFreeRoadGap_m: no leader) returns a_max with U and the command set
// to the own speed: the AV accelerates to whatever speed the road allows (the engine caps it).
#pragma once

#include "car_following.h"
#include "running_mean.h"

#include <cstddef>
#include <string>
#include <vector>

namespace l2d {

struct PiSaturationParams {
    double gamma_m = 2.0;      ///< width of the alpha ramp above the safe distance dx_s [m]
    double g_l_m = 7.0;        ///< gap below which no catch-up speed is added [m]
    double g_u_m = 30.0;       ///< gap at which the full catch-up speed is added [m]
    double v_catch_mps = 1.0;  ///< catch-up speed added to U at large gaps [m/s]
    double window_s = 38.0;    ///< length of the speed average U [s]
    double a_min_mps2 = -3.0;  ///< hardest braking applied [m/s^2]
    double a_max_mps2 = 1.5;   ///< strongest acceleration applied [m/s^2]
};

/// Throws ControllerError naming the bad field (non-finite, wrong sign, or g_u_m <= g_l_m).
void validate(const PiSaturationParams& params);

/// One update of the commanded speed [m/s], pure. With dv = v_l - v:
///   dx_s = max(2 s * dv, 4 m), alpha = clip((s - dx_s)/gamma, 0, 1), beta = 1 - alpha/2,
///   v_target = U + v_catch clip((s - g_l)/(g_u - g_l), 0, 1),
///   returns beta (alpha v_target + (1 - alpha) v_l) + (1 - beta) previous_command_mps.
double pi_saturation_command_speed_mps(const PiSaturationParams& params, const Observation& obs,
                                       double average_speed_mps, double previous_command_mps);

/// Registered as "pi_saturation"; params keys: the PiSaturationParams field names.
/// U is a RunningMean of its own speed (running_mean.h): the samples received so far until
/// window_s is covered, the current tick included; ticks do not allocate while dt stays the same.
/// Leader change: U and the previous command are carried over (both are the AV's own speed
/// history, which a new leader does not change).
class PiSaturation : public CarFollowingController {
public:
    explicit PiSaturation(const PiSaturationParams& params = {});
    /// Back to U undefined and v_cmd = 0; the buffer's memory is kept for the next episode.
    void reset() override;
    std::string name() const override { return "pi_saturation"; }
    const PiSaturationParams& params() const { return params_; }
    /// U [m/s] as used by the last call (0 before any call).
    double average_speed_mps() const;
    /// v_cmd [m/s] of the last call (0 before any call).
    double commanded_speed_mps() const { return command_mps_; }

protected:
    /// The law; acceleration_mps2 (car_following.h) has checked obs and dt_s.
    double step_mps2(const Observation& obs, double dt_s) override;

private:
    PiSaturationParams params_;
    RunningMean own_speed_;  // U
    double command_mps_ = 0.0;
};

}  // namespace l2d
