// "lstm": the seed paper's learned AV controller, a = f_LSTM(s, dv, v, phi), libtorch-free inference
// of a model trained by tools/train (network, features, envelope and file format: lstm_model.h).
// Reads each tick gap s [m], own speed v and leader speed v_l [m/s]; returns the acceleration
// [m/s^2] inside the model's phi-dependent envelope (shipped: [-3.0, 1.5 + 0.5 sin(phi)]).
// State: the LSTM hidden and cell vectors, carried tick to tick from zero (reset() zeroes them);
// every tick is the same fixed-size, allocation-free work.
// Leader change (a cut-in, a lane change, the leader leaving): the hidden and cell vectors are
// zeroed and the network steps on the next tick, as at the start of a run. That is the state the
// model was trained from: every training piece, and every following segment of the data (split
// where the recorded leader changes), starts from zero. Carrying the state over would feed the
// network a gap jump it never saw inside one segment.
// dt: the recurrence was trained on data resampled to the model's dt_s (shipped: 0.1 s), so the network
// always steps at (about) that rate, whatever the engine's tick (ratio r = engine dt / model dt):
//   |r - 1| <= 2 %                 one network step per tick (e.g. SUMO at --step-length 0.1);
//   r within 2 % of k = 2 or 3      k network steps per tick on the tick's observation (held, as a
//                                   sensor read once per tick would be), the command the mean of
//                                   the k (a 1/30 s model at SUMO's 0.1 s: k = 3);
//   1/r within 2 % of k = 2..100    one network step every k ticks, the command held in between
//                                   (SUMO's default 0.033 s: k = 3, 1 % off);
//   anything else (SUMO's 1 s: r = 30) throws ControllerError from check_step() before the run:
//   an AV that senses its leader once a second is not what the model was trained to be.
// Config: phi_rad any value in [0, pi/2]; model_path "" = the shipped models/lstm_svo.l2dm
// (default_lstm_model_path()); no params.
#pragma once

#include "lstm_model.h"

#include <memory>
#include <string>

namespace l2d {

/// Path of the shipped model: data_path("models/lstm_svo.l2dm") (common/data_path.h: $L2D_DATA_DIR,
/// an installed prefix's share/learn2drive/ or the build tree's source data/).
std::string default_lstm_model_path();

class LstmController : public CarFollowingController {
public:
    /// Throws ControllerError for phi outside [0, pi/2] or any model-file problem.
    LstmController(std::shared_ptr<const LstmNetwork> network, double phi_rad);
    void reset() override {
        state_.reset();
        ticks_since_step_ = 0;
        held_mps2_ = 0.0;
    }
    void leader_changed() override {
        state_.reset();
        ticks_since_step_ = 0;
    }
    void check_step(double dt_s) const override;
    std::string name() const override { return "lstm"; }
    double phi_rad() const { return phi_rad_; }

protected:
    /// The law; acceleration_mps2 (car_following.h) has checked obs and dt_s.
    double step_mps2(const Observation& obs, double dt_s) override;

private:
    std::shared_ptr<const LstmNetwork> network_;
    double phi_rad_;
    LstmPhiTerms phi_terms_;
    LstmState state_;
    double ratio_dt_s_ = 0.0;   ///< the engine dt ratio_ was computed for (0 = none yet)
    int ratio_ = 1;             ///< lstm_rate_ratio(ratio_dt_s_, model dt), once per dt, not per tick
    int ticks_since_step_ = 0;  ///< engine ticks since the last network step (engine dt < model dt)
    double held_mps2_ = 0.0;    ///< the command held between network steps
};

/// Network steps per engine tick (> 0) or engine ticks per network step (< 0) for an engine tick
/// of dt_s and a model of model_dt_s (the rule above); throws ControllerError if neither fits.
int lstm_rate_ratio(double dt_s, double model_dt_s);

}  // namespace l2d
