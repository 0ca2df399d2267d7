// Safety filter applied to the AV's commanded acceleration after its controller. Reads gap s [m],
// own speed v, leader speed v_l [m/s] and the command a_cmd [m/s^2] each tick of length dt [s];
// returns min(a_cmd, a_safe) [m/s^2]: it only ever lowers the command, and only as far as needed
// to keep the one-tick-ahead stopping condition below. It is not a controller (not registered).
//
// Rule. A command a is admissible if after one tick, integrated like the engines (semi-implicit
// Euler: speed first, then the gap with the new speeds), with the leader braking at leader_decel
// from now on (it may brake within the tick: v_l' is its speed after it),
//   v' = max(0, v + a dt),   v_l' = max(0, v_l - leader_decel dt),   s' = s + (v_l' - v') dt,
// the AV could still stop behind that leader:
//   s' - margin >= v'^2 / (2 av_decel) - v_l'^2 / (2 leader_decel).
// (Until 2026-12-25 the leader's speed was held over the tick, v_l' = v_l: that credited it with
// travel it need not make, v_l dt + leader_decel dt^2 / 2 while v_l >= leader_decel dt, else
// v_l dt + v_l^2 / (2 leader_decel): 0.67 m at 20 m/s and dt = 1/30 s, 10.6 m at 7.5 m/s and
// dt = 1 s, where a break-it review's AVs behind a braking leader collided.)
// With C = s - margin + v_l' dt + v_l'^2/(2 leader_decel) this is v'^2/(2 av_decel) + v' dt <= C, so
// the largest admissible speed is v'_max = 2C / (dt + sqrt(dt^2 + 2C/av_decel)) for C >= 0 (the
// positive root, rationalised to avoid cancellation) and none for C < 0. Then
//   a_safe = max((v'_max - v)/dt, -d, -v/dt)   (-v/dt: braking to a stop, never reversing;
//   when C < 0 only the two floors remain: the filter brakes as hard as it may),
// with d = max_decel while the AV closes on its leader (v >= v_l), and d = min(max_decel, av_decel)
// while the leader pulls away (v < v_l): the gap is opening, and the AV responds at the braking
// the rule assumes of it rather than with an emergency stop (RSS's "proper response" to a cut-in,
// in the spirit of Shalev-Shwartz et al. 2017; a break-it review: a car cutting in 6.8 m ahead at
// 33.7 m/s made an AV at 30 m/s brake at -9 m/s^2, and its followers behind it).
#pragma once

#include "car_following.h"
#include "number_ops.h"

namespace l2d {

struct SafetyFilterParams {
    double av_decel_mps2 = 6.0;      ///< braking the AV is assumed able to sustain [m/s^2]
    double leader_decel_mps2 = 9.0;  ///< worst-case leader emergency braking [m/s^2]
    double margin_m = 2.0;           ///< gap to keep after both have stopped [m]
    double max_decel_mps2 = 9.0;     ///< hardest braking the filter may command [m/s^2]
};

/// Throws ControllerError naming the bad field (decelerations > 0, margin >= 0, all finite).
void validate(const SafetyFilterParams& params);

/// The rule above as a pure law, min(a_cmd, a_safe) [m/s^2] for a tick of dt_s, written once for
/// every number type T (controller/number_ops.h): double in SafetyFilter, torch::Tensor
/// (elementwise over a batch) in training (tools/train/svo_tensors.h safety_filter_t). Without a
/// branch: with C clamped at 0 the root is v'_max = 0, whose (0 - v)/dt never beats the floor
/// -v/dt, which is the rule's "none for C < 0" case (and no sqrt of a negative C). No checks:
/// params validated, dt_s > 0.
template <class T>
T safety_filter_law_mps2(const SafetyFilterParams& params, const T& gap_m, const T& speed_mps,
                         const T& leader_speed_mps, const T& a_cmd_mps2, double dt_s) {
    using Ops = NumberOps<T>;
    const T& v = speed_mps;
    const T& v_l = leader_speed_mps;
    const T v_l_next_mps = Ops::clamp_min(v_l - params.leader_decel_mps2 * dt_s, 0.0);
    const T budget_m = gap_m - params.margin_m + v_l_next_mps * dt_s + Ops::square(v_l_next_mps) / (2.0 * params.leader_decel_mps2);
    const double opening_decel_mps2 = params.max_decel_mps2 < params.av_decel_mps2 ? params.max_decel_mps2 : params.av_decel_mps2;
    const T a_floor_mps2 = Ops::where_nonneg(v - v_l, Ops::maximum(-params.max_decel_mps2, -v / dt_s),
                                             Ops::maximum(-opening_decel_mps2, -v / dt_s));
    const T c_m = Ops::clamp_min(budget_m, 0.0);
    const T v_next_max_mps = 2.0 * c_m / (dt_s + Ops::sqrt(dt_s * dt_s + 2.0 * c_m / params.av_decel_mps2));
    return Ops::minimum(a_cmd_mps2, Ops::maximum(a_floor_mps2, (v_next_max_mps - v) / dt_s));
}

class SafetyFilter {
public:
    explicit SafetyFilter(const SafetyFilterParams& params = {});
    /// The filtered acceleration [m/s^2] (rule above). A command that is not finite (NaN or +-inf:
    /// a faulty controller) is taken as 0 before the rule and counts as an intervention. Throws ControllerError unless
    /// dt_s is in [kMinStepLength_s, kMaxStepLength_s] = [0.001, 10] s, as for the controllers and in
    /// Python, and obs is valid (controller/checks.h require_valid_observation).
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
