// A user's program on the installed Learn2Drive: a FollowerStopper and the shipped LSTM model
// (found by the library itself, and by the package's Learn2Drive_DATA_DIR) step one observation;
// a lead profile is read through the bridge, and a 60 s platoon behind it runs through the run
// library (the Euler engine, no files). Prints what it computed; exits 1 on any failure.
#include <learn2drive/bridge/lead_profile.h>
#include <learn2drive/bridge/run.h>
#include <learn2drive/bridge/scenario.h>
#include <learn2drive/common/build_info.h>
#include <learn2drive/common/data_path.h>
#include <learn2drive/common/version.h>
#include <learn2drive/controller/follower_stopper.h>
#include <learn2drive/controller/lstm_controller.h>
#include <learn2drive/controller/registry.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <numbers>

// Built with the default flags (no AVX): the package passes the libraries' Eigen alignment on, so
// an LstmState made here has the layout the libraries' 32-byte aligned loads expect.
static_assert(alignof(l2d::LstmState) == 32, "Learn2Drive::controller did not pass its Eigen alignment on");
// The installed version header: the package's version (find_package asked for 0.1).
static_assert(L2D_VERSION_MAJOR == 0 && L2D_VERSION_MINOR == 1, "common/version.h is not 0.1");
static_assert(L2D_VERSION_NUMBER >= L2D_VERSION_ENCODE(0, 1, 0), "L2D_VERSION_NUMBER");

int main() {
    try {
        // The headers compiled here and the library loaded at run time are the same version.
        std::printf("version %s (library %s)\n", L2D_VERSION_STRING, l2d::build_version());
        if (std::strcmp(L2D_VERSION_STRING, l2d::build_version()) != 0) {
            std::fprintf(stderr, "consumer: headers %s, library %s\n", L2D_VERSION_STRING, l2d::build_version());
            return 1;
        }
        const l2d::Observation obs{20.0, 10.0, 9.0};  // gap [m], own and leader speed [m/s]
        l2d::FollowerStopper fs;
        const double a_fs = fs.acceleration_mps2(obs, 0.1);

        // The library's own default (data_path) and the package variable must name the same model.
        const std::string model = l2d::default_lstm_model_path();
        const std::string from_package = std::string(CONSUMER_DATA_DIR) + "/models/lstm_svo.l2dm";
        auto network = std::make_shared<const l2d::LstmNetwork>(l2d::LstmNetwork::load(from_package));
        l2d::LstmController lstm(network, 0.785);
        double a_lstm = 0.0;
        for (int k = 0; k < 30; ++k) a_lstm = lstm.acceleration_mps2(obs, network->dt_s());

        l2d::ControllerConfig config;  // by registry name, default model path
        config.phi_rad = 0.785;
        auto by_name = l2d::ControllerRegistry::instance().create("lstm", config);
        double a_by_name = 0.0;
        for (int k = 0; k < 30; ++k) a_by_name = by_name->acceleration_mps2(obs, network->dt_s());

        const l2d::LeadProfile lead = l2d::LeadProfile::load(l2d::data_path("lead_profiles/synthetic_smooth.csv"));

        // A run through the library (README "Install"): the platoon scenario behind that lead, the
        // LSTM AV at phi = pi/4, in-process (no out_dir), on the Euler engine ("sumo" for SUMO).
        l2d::ScenarioOptions options;
        options.lead_profile = std::make_shared<const l2d::LeadProfile>(lead);
        options.duration_s = 60.0;
        l2d::RunSpec spec;
        spec.scenario = l2d::ScenarioRegistry::instance().create("platoon", options);
        spec.controller = "lstm";
        spec.controller_config.phi_rad = std::numbers::pi / 4;
        spec.engine = "euler";
        spec.print = false;
        const l2d::RunResult result = l2d::run(spec);
        double slowest_mps = 1e9;
        for (const auto& v : result.summary) slowest_mps = std::min(slowest_mps, v.mean_speed_mps);

        std::printf("follower_stopper %.6f\nlstm %.6f\nlstm_by_name %.6f\nmodel %s\nlead_duration_s %.3f\n", a_fs,
                    a_lstm, a_by_name, model.c_str(), lead.duration_s());
        std::printf("run %zu vehicles, slowest mean speed %.3f m/s, outcome %s\n", result.summary.size(), slowest_mps,
                    result.outcome.c_str());
        if (!std::isfinite(a_fs) || !std::isfinite(a_lstm) || a_lstm != a_by_name || lead.duration_s() <= 0.0 ||
            result.summary.size() < 2 || !(slowest_mps > 0.0) || result.exit_code != 0) {
            std::fprintf(stderr, "consumer: inconsistent results\n");
            return 1;
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "consumer: %s\n", e.what());
        return 1;
    }
}
