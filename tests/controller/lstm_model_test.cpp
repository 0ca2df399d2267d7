// LSTM SVO controller: model-file format and its errors, envelope, registry, and parity with the
// libtorch training forward through the shipped golden file (no libtorch needed here).
#include "controller/lstm_controller.h"
#include "controller/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

namespace l2d {
namespace {

const std::string kModelPath = std::string(L2D_SOURCE_DIR) + "/data/models/lstm_svo.l2dm";
const std::string kGoldenPath = std::string(L2D_SOURCE_DIR) + "/data/models/lstm_svo_golden.txt";

/// A valid model with small seeded random weights.
LstmModelData random_model(unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.0f, 0.2f);
    LstmModelData d;
    for (const char* name : kLstmFeatureNames) d.feature_names.push_back(name);
    d.norm_mean.assign(kLstmInputs, 0.5f);
    d.norm_std.assign(kLstmInputs, 2.0f);
    d.meta = {{"note", "unit test"}};
    const auto add = [&](const char* name, int rows, int cols) {
        LstmModelData::Tensor t;
        t.rows = rows;
        t.cols = cols;
        for (int i = 0; i < rows * cols; ++i) t.values.push_back(n(rng));
        d.tensors[name] = t;
    };
    add("lstm.w_ih", kLstmGates, kLstmInputs);
    add("lstm.w_hh", kLstmGates, kLstmHidden);
    add("lstm.b_ih", kLstmGates, 1);
    add("lstm.b_hh", kLstmGates, 1);
    add("ff1.w", kLstmFf, kLstmHidden);
    add("ff1.b", kLstmFf, 1);
    add("ff2.w", kLstmFf, kLstmFf);
    add("ff2.b", kLstmFf, 1);
    add("out.w", 1, kLstmFf);
    add("out.b", 1, 1);
    return d;
}

std::string error_of(const std::string& text) {
    try {
        parse_lstm_model(text, "m.l2dm");
    } catch (const ControllerError& e) {
        return e.what();
    }
    return "no error";
}

TEST(LstmModel, RoundTripIsExact) {
    const LstmModelData d = random_model();
    const LstmModelData back = parse_lstm_model(format_lstm_model(d), "m.l2dm");
    EXPECT_EQ(back.tensors.at("lstm.w_hh").values, d.tensors.at("lstm.w_hh").values);
    EXPECT_EQ(back.norm_std, d.norm_std);
    EXPECT_EQ(back.meta, d.meta);
    EXPECT_EQ(format_lstm_model(back), format_lstm_model(d));
}

TEST(LstmModel, UnknownVersionIsNamed) {
    std::string text = format_lstm_model(random_model());
    text.replace(0, 6, "L2DM 2");
    EXPECT_NE(error_of(text).find("'m.l2dm': unknown format version '2'"), std::string::npos) << error_of(text);
    EXPECT_NE(error_of("hello\n").find("not an L2DM model file"), std::string::npos);
}

TEST(LstmModel, TruncatedFileIsRejected) {
    const std::string text = format_lstm_model(random_model());
    for (std::size_t keep : {text.size() / 3, text.size() / 2, text.size() - 30}) {
        const std::string e = error_of(text.substr(0, keep));
        EXPECT_NE(e.find("m.l2dm"), std::string::npos) << e;
        EXPECT_TRUE(e.find("truncated") != std::string::npos || e.find("checksum") != std::string::npos) << e;
    }
}

TEST(LstmModel, CorruptByteFailsTheChecksum) {
    std::string text = format_lstm_model(random_model());
    const std::size_t at = text.find("tensor lstm.w_hh") + 40;
    text[at] = text[at] == '1' ? '2' : '1';
    EXPECT_NE(error_of(text).find("checksum mismatch"), std::string::npos) << error_of(text);
}

TEST(LstmModel, WrongDimensionsAreRejected) {
    LstmModelData d = random_model();
    d.hidden = 32;
    EXPECT_NE(error_of(format_lstm_model(d)).find("wrong dimensions: file has inputs 10 hidden 32"), std::string::npos)
        << error_of(format_lstm_model(d));
    d = random_model();
    d.tensors["ff1.w"].rows = 16;
    d.tensors["ff1.w"].values.resize(16 * kLstmHidden);
    EXPECT_NE(error_of(format_lstm_model(d)).find("tensor ff1.w is 16x64, this build needs 32x64"), std::string::npos)
        << error_of(format_lstm_model(d));
    d = random_model();
    d.feature_names[6] = "time_gap";
    EXPECT_NE(error_of(format_lstm_model(d)).find("feature 6 is 'time_gap'"), std::string::npos);
    d = random_model();
    d.norm_mean.pop_back();
    EXPECT_NE(error_of(format_lstm_model(d)).find("norm_mean"), std::string::npos);
}

TEST(LstmModel, EnvelopeOutsideTheBoundsIsRejected) {
    LstmModelData d = random_model();
    d.envelope.a_max_gain_mps2 = 0.6;  // 0.5 + 0.6 > 1.0
    EXPECT_NE(error_of(format_lstm_model(d)).find("envelope"), std::string::npos);
    d = random_model();
    d.envelope.a_min_mps2 = -1.0;
    EXPECT_NE(error_of(format_lstm_model(d)).find("envelope"), std::string::npos);
}

TEST(LstmModel, MissingFileNamesIt) {
    try {
        LstmNetwork::load("/nonexistent/x.l2dm");
        FAIL() << "no error";
    } catch (const ControllerError& e) {
        EXPECT_NE(std::string(e.what()).find("'/nonexistent/x.l2dm': cannot open"), std::string::npos);
    }
}

TEST(LstmController, OutputStaysInThePhiEnvelopeAndStateCarries) {
    const LstmNetwork net(parse_lstm_model(format_lstm_model(random_model()), "m"));
    for (double phi : {0.0, 0.4, std::numbers::pi / 4, 1.3, std::numbers::pi / 2}) {
        LstmState state;
        double lo = 1e9, hi = -1e9;
        for (int k = 0; k < 300; ++k) {
            const Observation obs{20.0 + 15.0 * std::sin(0.05 * k), 10.0 + 3.0 * std::sin(0.03 * k), 11.0};
            const double a = net.step(obs, phi, state);
            lo = std::min(lo, a);
            hi = std::max(hi, a);
        }
        EXPECT_GE(lo, -0.6);
        EXPECT_LE(hi, 0.5 + 0.5 * std::sin(phi) + 1e-12);
        EXPECT_GT(state.h.norm(), 0.0f);
    }
    // Same inputs after reset give the same outputs: the state is all the controller remembers.
    LstmController c(std::make_shared<const LstmNetwork>(net), 0.5);
    const Observation obs{15.0, 8.0, 9.0};
    const double first = c.acceleration_mps2(obs, 1.0 / 30.0);
    const double second = c.acceleration_mps2(obs, 1.0 / 30.0);
    c.reset();
    EXPECT_EQ(c.acceleration_mps2(obs, 1.0 / 30.0), first);
    EXPECT_NE(first, second);
    EXPECT_THROW(c.acceleration_mps2(obs, 0.1), ControllerError);  // not the model's dt
    EXPECT_NO_THROW(c.acceleration_mps2(obs, 0.033));                // SUMO's 1 % off
    EXPECT_THROW(LstmController(std::make_shared<const LstmNetwork>(net), 1.6), ControllerError);
}

TEST(LstmController, RegisteredWithTheShippedModel) {
    ControllerConfig config;
    config.phi_rad = 0.7;
    const auto c = ControllerRegistry::instance().create("lstm", config);
    EXPECT_EQ(c->name(), "lstm");
    config.model_path = "/nonexistent/m.l2dm";
    EXPECT_THROW(ControllerRegistry::instance().create("lstm", config), ControllerError);
    config.model_path.clear();
    config.params = {{"x", 1.0}};
    EXPECT_THROW(ControllerRegistry::instance().create("lstm", config), ControllerError);
}

// The golden file holds real test-split sequences at several phi with the accelerations of the
// libtorch training forward (windows of 15 ticks, state carried across windows). Stepping the Eigen
// network tick by tick must reproduce them: same network, same hidden-state semantics.
TEST(LstmParity, EigenMatchesLibtorchOnTheGoldenFile) {
    std::ifstream in(kGoldenPath);
    ASSERT_TRUE(in) << kGoldenPath;
    const LstmNetwork net = LstmNetwork::load(kModelPath);
    std::string line, word;
    std::getline(in, line);
    ASSERT_EQ(line, "L2DG 1");
    double max_err = 0.0;
    std::size_t steps = 0, sequences = 0;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        ls >> word;
        if (word != "sequence") continue;
        double phi = 0;
        std::size_t n = 0;
        ls >> phi >> n;
        LstmState state;
        for (std::size_t i = 0; i < n; ++i) {
            ASSERT_TRUE(std::getline(in, line));
            std::istringstream row(line);
            Observation obs;
            double a_torch = 0;
            row >> obs.gap_m >> obs.speed_mps >> obs.leader_speed_mps >> a_torch;
            max_err = std::max(max_err, std::abs(net.step(obs, phi, state) - a_torch));
            ++steps;
        }
        ++sequences;
    }
    EXPECT_GE(sequences, 3u);
    EXPECT_GE(steps, 200u * sequences);
    EXPECT_LE(max_err, 1e-5) << "over " << steps << " steps";
    std::cout << "parity: max |Eigen - libtorch| = " << max_err << " m/s^2 over " << steps << " steps\n";
}

}  // namespace
}  // namespace l2d
