// "lstm": the seed paper's learned AV controller, a = f_LSTM(s, dv, v, phi), libtorch-free inference
// of a model trained by tools/train (network, features, envelope and file format: lstm_model.h).
// Reads each tick gap s [m], own speed v and leader speed v_l [m/s]; returns the acceleration
// [m/s^2] inside the model's phi-dependent envelope (shipped: [-0.6, 0.5 + 0.5 sin(phi)]).
// State: the LSTM hidden and cell vectors, carried tick to tick from zero (reset() zeroes them);
// every tick is the same fixed-size, allocation-free work.
// dt: the recurrence was trained on data resampled to the model's dt_s (1/30 s); a tick whose
// dt_s differs from it by more than 2 % (SUMO's 0.033 s is 1 % off) throws ControllerError.
// Config: phi_rad any value in [0, pi/2]; model_path "" = data/models/lstm_svo.l2dm of the
// source tree; no params.
#pragma once

#include "controller/lstm_model.h"

#include <memory>
#include <string>

namespace l2d {

/// Path of the shipped model (L2D_SOURCE_DIR/data/models/lstm_svo.l2dm).
std::string default_lstm_model_path();

class LstmController : public CarFollowingController {
public:
    /// Throws ControllerError for phi outside [0, pi/2] or any model-file problem.
    LstmController(std::shared_ptr<const LstmNetwork> network, double phi_rad);
    double acceleration_mps2(const Observation& obs, double dt_s) override;
    void reset() override { state_.reset(); }
    std::string name() const override { return "lstm"; }
    double phi_rad() const { return phi_rad_; }

private:
    std::shared_ptr<const LstmNetwork> network_;
    double phi_rad_;
    LstmPhiTerms phi_terms_;
    LstmState state_;
};

}  // namespace l2d
