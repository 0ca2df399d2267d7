// Intelligent Driver Model (Treiber, Hennecke & Helbing 2000), the human-driver model of the seed
// paper. Reads gap s [m], own speed v [m/s], leader speed v_l [m/s]; returns acceleration [m/s^2],
// stateless, so any dt works:  a = a_max [1 - (v/v0)^delta - (s*/s)^2],
//   s* = s0 + v tau + v (v - v_l) / (2 sqrt(a_max b)).
#pragma once

#include "car_following.h"
#include "number_ops.h"

#include <map>
#include <string>
#include <type_traits>

namespace l2d {

/// Defaults are the common wave-forming human set of controllers.md (vehicle length 5 m): a
/// homogeneous ring with it forms stop-and-go waves from small perturbations.
struct IdmParams {
    double v0_mps = 30.0;     ///< desired free-road speed [m/s]
    double a_max_mps2 = 1.0;  ///< maximum acceleration [m/s^2]
    double b_mps2 = 1.5;      ///< comfortable deceleration [m/s^2]
    double s0_m = 2.0;        ///< jam distance [m]
    double tau_s = 1.0;       ///< desired time headway [s]
    double delta = 4.0;       ///< free-road acceleration exponent [-]
};

/// Throws ControllerError naming the first field that is non-finite or <= 0.
void validate(const IdmParams& params);

/// Physical ranges of a human driver's parameters, for parameters a user gives (`run --idm-params`):
///   v0 (0, 70] m/s, a_max and b [0.05, 10] m/s^2, s0 (0, 20] m, tau (0, 10] s, delta [1, 20]
/// (the ranges of the `idm` controller's parameter table, which `--controller-param` is checked
/// against too and `--list-controllers` prints).
/// Outside them SUMO's IDM can stall (a = b = 1e-300 never lets a vehicle be inserted). Throws
/// ControllerError naming the field, its value and its range.
void validate_plausible(const IdmParams& params);

/// The seed paper's IDM form, exactly: s* = s0 + v tau + v (v - v_l) / (2 sqrt(a_max b)), nothing
/// clamped; kept so that results reproduce the paper.
///
/// SUMO's IDM, which drives the humans of the SUMO engine (the Euler engine uses this function),
/// clamps instead, the sum v tau + dynamic term, not the dynamic term alone: MSCFModel_IDM::_v computes
/// s = MAX2(0., v * headwayTime + v * (v - v_l) / myTwoSqrtAccelDecel) and then adds minGap, i.e.
/// s* = s0 + max(0, v tau + v (v - v_l) / (2 sqrt(a_max b))) >= s0 (read in SUMO's
/// src/microsim/cfmodels/MSCFModel_IDM.cpp). The two agree whenever v tau + v (v - v_l) /
/// (2 sqrt(a_max b)) >= 0, i.e. unless the leader is faster by more than 2 tau sqrt(a_max b)
/// (2.45 m/s for the defaults). With a faster leader than that, s* here falls below s0: for
/// -s0 < s* < s0 this IDM brakes less (accelerates more) than SUMO's, and for s* < -s0 it brakes
/// more, growing with the speed difference. Defaults, v = 10 m/s, s = 20 m: v_l = 13 gives s* =
/// -0.25 m, a = 0.988 here against 0.978 m/s^2 in SUMO; v_l = 15 gives s* = -8.4 m, a = 0.811
/// against 0.978; at s = 10 m, v_l = 20 gives s* = -28.8 m and a = -7.32 against +0.948 m/s^2.
/// gap_m <= 0.01 m (contact, or a noisy measurement below 0) is evaluated at s = 0.01 m, which
/// keeps the output finite while still commanding hard braking.
/// Precondition: speed_mps >= 0 (non-integer delta makes (v/v0)^delta NaN for v < 0).
///
/// Written once for every number type (controller/number_ops.h): T = double here and in the
/// bridge, T = torch::Tensor (elementwise over a batch) in training (tools/train/svo_tensors.h
/// idm_accel_t). P has IdmParams' fields, each a double or a T (training's per-vehicle IdmTensors).
template <class T, class P = IdmParams>
T idm_acceleration_mps2(const P& params, const T& gap_m, const T& speed_mps, const T& leader_speed_mps);

/// The IDM's interaction part alone, a_int = a_max [1 - (s*/s)^2] [m/s^2], with s* and the gap
/// floor as in idm_acceleration_mps2: the IDM with an infinite desired speed (v0 and delta are not
/// read). A car-following prior that holds at any speed: it accelerates on a long gap and brakes on
/// a short or closing one, and never brakes because v exceeds some data set's desired speed.
/// Precondition: speed_mps >= 0.
/// Templated like idm_acceleration_mps2 (the LSTM's feature 9 in both number types).
template <class T, class P = IdmParams>
T idm_interaction_acceleration_mps2(const P& params, const T& gap_m, const T& speed_mps, const T& leader_speed_mps);

/// Gap [m] at which a vehicle following a leader of equal speed v keeps that speed:
/// s_e(v) = (s0 + v tau) / sqrt(1 - (v/v0)^delta). Throws ControllerError unless 0 <= v < v0.
double idm_equilibrium_gap_m(const IdmParams& params, double speed_mps);

/// The formula of idm_equilibrium_gap_m without its check, for any number type T (training's
/// followers start at it, tools/train/svo_tensors.h follower_start). Precondition: 0 <= v < v0.
template <class T>
T idm_equilibrium_gap_law_m(const IdmParams& params, const T& speed_mps);

/// Inverse of idm_equilibrium_gap_m: the uniform-flow speed [m/s] at equal gaps gap_m (on a ring
/// of N vehicles of length l and circumference L, gap_m = L/N - l). Returns 0 for gap_m <= s0 and
/// approaches v0 for large gaps. Solved by bisection on [0, v0] to double precision. Throws
/// ControllerError for a NaN gap.
double idm_equilibrium_speed_mps(const IdmParams& params, double gap_m);

/// The `idm` controller's parameters (ControllerConfig::params: key -> value, the IdmParams field
/// names, units in the keys) that make it drive with `params`: every field, so none is left at its
/// default. The one translation of a human's IdmParams into the controller's (registered as the
/// `idm` controller's human form, controller/registry.h: the human-IDM AV of `run`, bridge/run.h,
/// and of `platoon-benchmark`).
std::map<std::string, double> idm_controller_params(const IdmParams& params);

/// IDM as a registered controller ("idm"); params keys: the IdmParams field names. Reads an
/// Observation at any dt, returns idm_acceleration_mps2 of it with the own speed taken as at least 0.
class IdmController : public CarFollowingController {
public:
    explicit IdmController(const IdmParams& params = {});
    std::string name() const override { return "idm"; }
    const IdmParams& params() const { return params_; }

protected:
    /// The law; acceleration_mps2 (car_following.h) has checked obs and dt_s.
    double step_mps2(const Observation& obs, double dt_s) override;

private:
    IdmParams params_;
};

// ---- The templated laws (declared above) ----

/// Gaps at or below this [m] (contact, a noisy measurement below 0) are evaluated at it: the
/// (s*/s)^2 term would overflow towards infinity at s = 0.
inline constexpr double kIdmMinGapM = 0.01;

/// (s*/s)^2 of the paper's IDM, s evaluated at no less than kIdmMinGapM.
template <class T, class P>
T idm_interaction_ratio2(const P& params, const T& gap_m, const T& speed_mps, const T& leader_speed_mps) {
    using ParamOps = NumberOps<std::decay_t<decltype(params.a_max_mps2)>>;
    const T& v = speed_mps;
    const T s_star = params.s0_m + v * params.tau_s +
                     v * (v - leader_speed_mps) / (2.0 * ParamOps::sqrt(params.a_max_mps2 * params.b_mps2));
    return NumberOps<T>::square(s_star / NumberOps<T>::clamp_min(gap_m, kIdmMinGapM));
}

template <class T, class P>
T idm_acceleration_mps2(const P& params, const T& gap_m, const T& speed_mps, const T& leader_speed_mps) {
    const T interaction = idm_interaction_ratio2(params, gap_m, speed_mps, leader_speed_mps);
    return params.a_max_mps2 * (1.0 - NumberOps<T>::pow(speed_mps / params.v0_mps, params.delta) - interaction);
}

template <class T, class P>
T idm_interaction_acceleration_mps2(const P& params, const T& gap_m, const T& speed_mps, const T& leader_speed_mps) {
    return params.a_max_mps2 * (1.0 - idm_interaction_ratio2(params, gap_m, speed_mps, leader_speed_mps));
}

template <class T>
T idm_equilibrium_gap_law_m(const IdmParams& params, const T& speed_mps) {
    const T free_term = NumberOps<T>::pow(speed_mps / params.v0_mps, params.delta);
    return (params.s0_m + speed_mps * params.tau_s) / NumberOps<T>::sqrt(1.0 - free_term);
}

}  // namespace l2d
