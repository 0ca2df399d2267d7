#include "controller/lstm_controller.h"

#include "common/data_path.h"
#include "controller/checks.h"
#include "controller/registry.h"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace l2d {

std::string default_lstm_model_path() { return data_path("models/lstm_svo.l2dm"); }

LstmController::LstmController(std::shared_ptr<const LstmNetwork> network, double phi_rad)
    : network_(std::move(network)), phi_rad_(phi_rad), phi_terms_(phi_rad) {
    require_svo_angle(phi_rad, "controller 'lstm': phi_rad");
}

int lstm_rate_ratio(double dt_s, double model_dt_s) {
    require_positive(dt_s, "lstm: dt_s");
    constexpr double kTol = 0.02;
    const double r = dt_s / model_dt_s;
    for (int k = 1; k <= 3; ++k)
        if (std::abs(r / k - 1.0) <= kTol) return k;
    for (int k = 2; k <= 100; ++k)
        if (std::abs(r * k - 1.0) <= kTol) return -k;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "controller 'lstm': engine step %.6g s does not fit the model's step %.6g s (supported: "
                  "about 1, 2 or 3 model steps per engine step, e.g. 0.033 or 0.1 s, or one model step every 2-100 "
                  "engine steps)",
                  dt_s, model_dt_s);
    throw ControllerError(buf);
}

void LstmController::check_step(double dt_s) const { lstm_rate_ratio(dt_s, network_->dt_s()); }

double LstmController::step_mps2(const Observation& obs, double dt_s) {
    if (dt_s != ratio_dt_s_) {  // the engines' dt is fixed: this runs on the first tick only
        ratio_ = lstm_rate_ratio(dt_s, network_->dt_s());
        ratio_dt_s_ = dt_s;
    }
    const int ratio = ratio_;
    if (ratio == 1) return network_->step(obs, phi_terms_, state_);
    if (ratio > 1) {
        double sum = 0.0;
        for (int k = 0; k < ratio; ++k) sum += network_->step(obs, phi_terms_, state_);
        return sum / ratio;
    }
    if (ticks_since_step_ == 0) held_mps2_ = network_->step(obs, phi_terms_, state_);
    ticks_since_step_ = (ticks_since_step_ + 1) % -ratio;
    return held_mps2_;
}

L2D_REGISTER_CONTROLLER(
    "lstm", "LSTM social-value-orientation AV (seed paper), Eigen inference; --phi, --model",
    [](const ControllerConfig& config) {
        ParamReader in(config, "lstm");
        in.reject_unknown();
        const std::string path =
            config.model_path.empty() ? default_lstm_model_path() : config.model_path;
        return std::make_unique<LstmController>(LstmNetwork::load_shared(path), config.phi_rad);
    },
    {},  // phi and the model file come as --phi and --model, not as parameters
    HumanParams{}, /*reads_model_file=*/true, /*reads_phi=*/true);

}  // namespace l2d
