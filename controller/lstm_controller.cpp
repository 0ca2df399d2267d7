#include "controller/lstm_controller.h"

#include "controller/checks.h"
#include "controller/registry.h"

#include <cmath>
#include <numbers>

namespace l2d {

std::string default_lstm_model_path() {
    return std::string(L2D_SOURCE_DIR) + "/data/models/lstm_svo.l2dm";
}

LstmController::LstmController(std::shared_ptr<const LstmNetwork> network, double phi_rad)
    : network_(std::move(network)), phi_rad_(phi_rad), phi_terms_(phi_rad) {
    if (!(phi_rad >= 0.0 && phi_rad <= std::numbers::pi / 2 + 1e-12))
        throw ControllerError("controller 'lstm': phi_rad must be in [0, pi/2] (got " +
                              std::to_string(phi_rad) + ")");
}

double LstmController::acceleration_mps2(const Observation& obs, double dt_s) {
    require_positive(dt_s, "lstm: dt_s");
    if (std::abs(dt_s / network_->dt_s() - 1.0) > 0.02)
        throw ControllerError("controller 'lstm': engine dt " + std::to_string(dt_s) +
                              " s differs from the model's training dt " +
                              std::to_string(network_->dt_s()) + " s by more than 2 %");
    return network_->step(obs, phi_terms_, state_);
}

L2D_REGISTER_CONTROLLER(
    "lstm", "LSTM social-value-orientation AV (seed paper), Eigen inference; --phi, --model",
    [](const ControllerConfig& config) {
        ParamReader in(config, "lstm");
        in.reject_unknown();
        const std::string path =
            config.model_path.empty() ? default_lstm_model_path() : config.model_path;
        return std::make_unique<LstmController>(
            std::make_shared<const LstmNetwork>(LstmNetwork::load(path)), config.phi_rad);
    });

}  // namespace l2d
