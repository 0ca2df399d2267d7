// Safety filter applied to the AV's commanded acceleration after its controller. Reads gap s [m],
// own speed v, leader speed v_l [m/s] and the command a_cmd [m/s^2] each tick of length dt [s];
// returns min(a_cmd, a_safe) [m/s^2]: it only ever lowers the command, and only as far as needed
// to keep the one-tick-ahead stopping condition below. It is not a controller (not registered).
//
// Rule. A command a is admissible if after one tick, integrated like the engines (semi-implicit
// Euler: speed first, then the gap with the new speed, leader speed held over the tick),
//   v' = max(0, v + a dt),   s' = s + (v_l - v') dt,
// the AV could still stop behind a leader braking at leader_decel from v_l:
//   s' - margin >= v'^2 / (2 av_decel) - v_l^2 / (2 leader_decel).
// With C = s - margin + v_l dt + v_l^2/(2 leader_decel) this is v'^2/(2 av_decel) + v' dt <= C, so
// the largest admissible speed is v'_max = 2C / (dt + sqrt(dt^2 + 2C/av_decel)) for C >= 0 (the
// positive root, rationalised to avoid cancellation) and none for C < 0. Then
//   a_safe = max((v'_max - v)/dt, -max_decel, -v/dt)   (-v/dt: braking to a stop, never reversing;
//   when C < 0 only the two floors remain: the filter brakes as hard as it may).
#pragma once

#include "controller/car_following.h"

namespace l2d {

struct SafetyFilterParams {
    double av_decel_mps2 = 6.0;      ///< braking the AV is assumed able to sustain [m/s^2]
    double leader_decel_mps2 = 9.0;  ///< worst-case leader emergency braking [m/s^2]
    double margin_m = 2.0;           ///< gap to keep after both have stopped [m]
    double max_decel_mps2 = 9.0;     ///< hardest braking the filter may command [m/s^2]
};

/// Throws ControllerError naming the bad field (decelerations > 0, margin >= 0, all finite).
void validate(const SafetyFilterParams& params);

class SafetyFilter {
public:
    explicit SafetyFilter(const SafetyFilterParams& params = {});
    /// The filtered acceleration [m/s^2] (rule above). Throws ControllerError unless dt_s is
    /// finite and > 0.
    double filter_mps2(const Observation& obs, double a_cmd_mps2, double dt_s);
    /// Ticks since construction or reset() where the command was lowered by more than 1e-9.
    long long interventions() const { return interventions_; }
    /// Whether the last filter_mps2 call lowered the command by more than 1e-9.
    bool last_intervened() const { return last_intervened_; }
    void reset();
    const SafetyFilterParams& params() const { return params_; }

private:
    SafetyFilterParams params_;
    long long interventions_ = 0;
    bool last_intervened_ = false;
};

}  // namespace l2d
