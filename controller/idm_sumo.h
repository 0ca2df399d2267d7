// SUMO's form of the Intelligent Driver Model, the human-like AV of SUMO roads. Reads gap s [m],
// own speed v [m/s], leader speed v_l [m/s]; returns acceleration [m/s^2], stateless, so any dt
// works:  a = a_max [1 - (v/v0)^delta - (s*/s)^2],
//   s* = s0 + max(0, v tau + v (v - v_l) / (2 sqrt(a_max b))),
// the clamp of SUMO's MSCFModel_IDM::_v (controller/idm.h compares the two forms).
//
// Why a second IDM: the seed paper's form (`idm`, controller/idm.h) lets s* go far below zero
// when the leader is much faster, and (s*/s)^2 then brakes the harder the faster the leader is.
// On single-lane platoons and rings that needs a leader pulling away fast from a short gap and
// stays mild; on multi-lane SUMO roads it is what a close cut-in by a faster vehicle is. With the
// IdmParams defaults, an AV at 26.8 m/s with a 38.4 m/s vehicle cutting in 3 m ahead gets s* =
// -98.1 m and a = -1069 m/s^2 from the paper's form: it stands still after one tick, and the
// humans behind run into it (seen on a user-style freeway with an on-ramp). This form keeps
// s* >= s0 and gives a = -0.08 m/s^2, as SUMO's own IDM humans do. It is the default AV
// controller of `run` on SUMO roads (bridge/run.h default_av_controller).
#pragma once

#include "car_following.h"
#include "idm.h"

#include <string>

namespace l2d {

/// The law above, pure, computed as the paper's idm_acceleration_mps2 with the leader's speed capped
/// at v + 2 tau sqrt(a_max b), where the clamped part is 0 (the same s* up to rounding).
/// gap_m <= kIdmMinGapM is evaluated at kIdmMinGapM, as in the paper's form.
/// Precondition: speed_mps >= 0.
double idm_sumo_acceleration_mps2(const IdmParams& params, double gap_m, double speed_mps, double leader_speed_mps);

/// Registered as "idm_sumo"; params keys: the IdmParams field names, with the `idm` controller's
/// ranges and human form (controller/registry.h idm_param_table): with --idm-params it drives
/// each AV with its human row, like `idm`.
class IdmSumoController : public CarFollowingController {
public:
    explicit IdmSumoController(const IdmParams& params = {});
    std::string name() const override { return "idm_sumo"; }
    const IdmParams& params() const { return params_; }

protected:
    /// The law; acceleration_mps2 (car_following.h) has checked obs and dt_s.
    double step_mps2(const Observation& obs, double dt_s) override;

private:
    IdmParams params_;
};

}  // namespace l2d
