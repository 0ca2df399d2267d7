// LSTM SVO controller: model-file format and its errors, envelope, registry, and parity with the
// libtorch training forward through the shipped golden file (no libtorch needed here).
#include "controller/lstm_controller.h"
#include "controller/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>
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
    text.replace(0, 6, "L2DM 4");
    EXPECT_NE(error_of(text).find("'m.l2dm': unknown format version '4' (this build reads version 3)"),
              std::string::npos)
        << error_of(text);
    text.replace(0, 6, "L2DM 1");  // version 1 had other features: refused, not misread
    EXPECT_NE(error_of(text).find("unknown format version '1'"), std::string::npos) << error_of(text);
    text.replace(0, 6, "L2DM 2");  // version 2's feature 9 had a fixed v0: refused, not misread
    EXPECT_NE(error_of(text).find("unknown format version '2'"), std::string::npos) << error_of(text);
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
    d.envelope.a_max_gain_mps2 = 1.1;  // 1.5 + 1.1 > 2.5
    EXPECT_NE(error_of(format_lstm_model(d)).find("envelope"), std::string::npos);
    d = random_model();
    d.envelope.a_min_mps2 = -5.0;  // below -4.5
    EXPECT_NE(error_of(format_lstm_model(d)).find("envelope"), std::string::npos);
    d = random_model();
    d.envelope.a_min_mps2 = 0.1;  // no braking at all
    EXPECT_NE(error_of(format_lstm_model(d)).find("envelope"), std::string::npos);
    d = random_model();
    d.envelope = paper_envelope();  // the reproduction's envelope stays loadable
    EXPECT_EQ(error_of(format_lstm_model(d)), "no error");
}

// Issue 13 F11: values finite in double but not in float, and denormal normalisation, are refused.
TEST(LstmModel, ValuesThatAreNotFiniteAsFloatAreRejected) {
    LstmModelData d = random_model();
    std::string text = format_lstm_model(d);
    const std::size_t at = text.find("tensor out.b 1 1\n") + std::string("tensor out.b 1 1\n").size();
    text.replace(at, text.find('\n', at) - at, "1e39");
    text.erase(text.rfind("checksum "));
    char buf[64];
    std::snprintf(buf, sizeof buf, "checksum fnv1a64 %016llx\n", static_cast<unsigned long long>(fnv1a64(text)));
    EXPECT_NE(error_of(text + buf).find("'1e39' is not finite as a 32-bit float"), std::string::npos)
        << error_of(text + buf);
    d = random_model();
    d.norm_std[2] = 1e-45f;
    EXPECT_NE(error_of(format_lstm_model(d)).find("denormal"), std::string::npos) << error_of(format_lstm_model(d));
}

TEST(LstmModel, FeatureIdmLineIsRequiredAndChecked) {
    LstmModelData d = random_model();
    d.feature_idm.tau_s = -1.0;
    EXPECT_NE(error_of(format_lstm_model(d)).find("'m.l2dm': feature_idm: "), std::string::npos)
        << error_of(format_lstm_model(d));
    EXPECT_NE(error_of(format_lstm_model(d)).find("tau_s"), std::string::npos) << error_of(format_lstm_model(d));
    // Remove the line (and re-seal the checksum, so that only the missing line is wrong).
    std::string text = format_lstm_model(random_model());
    const std::size_t at = text.find("feature_idm ");
    text.erase(at, text.find('\n', at) - at + 1);
    text.erase(text.rfind("checksum "));
    char buf[64];
    std::snprintf(buf, sizeof buf, "checksum fnv1a64 %016llx\n", static_cast<unsigned long long>(fnv1a64(text)));
    EXPECT_NE(error_of(text + buf).find("missing feature_idm line"), std::string::npos) << error_of(text + buf);
}

TEST(LstmFeatures, IdmFeatureIsTheClippedInteractionTermWithoutADesiredSpeed) {
    IdmParams p;  // defaults: v0 30, a 1, b 1.5, s0 2, T 1, delta 4
    float f[kLstmInputs];
    lstm_features({30.0, 20.0, 18.0}, 0.5, p, f);
    EXPECT_NEAR(f[9], idm_interaction_acceleration_mps2(p, 30.0, 20.0, 18.0), 1e-6);
    // Issue 11 point 3: at freeway speed on a long gap the prior does not brake, whatever v0 is.
    lstm_features({200.0, 33.0, 33.0}, 0.5, p, f);
    EXPECT_GT(f[9], 0.0f);
    p.v0_mps = 10.0;  // a slow data set's desired speed changes nothing
    float g[kLstmInputs];
    lstm_features({200.0, 33.0, 33.0}, 0.5, p, g);
    EXPECT_EQ(f[9], g[9]);
    lstm_features({30.0, 20.0, 18.0}, 0.5, p, f);
    EXPECT_NEAR(f[3], 0.5f, 1e-7);
    EXPECT_NEAR(f[4], std::cos(0.5), 1e-7);
    EXPECT_NEAR(f[8], -2.0 / 30.0, 1e-7);
    lstm_features({0.5, 20.0, 10.0}, 0.0, p, f);  // far too close: IDM brakes beyond -9
    EXPECT_EQ(f[9], static_cast<float>(kLstmIdmFeatureFloorMps2));
    lstm_features({500.0, 0.0, 0.0}, 0.0, p, f);  // free road from standstill: a_max
    EXPECT_NEAR(f[9], 1.0f - 1.6e-5f, 1e-6);  // (s0 / s)^2 = (2 / 500)^2
}

/// Textbook LSTM step in double precision, straight from the row-major tensors.
double reference_step(const LstmModelData& d, const double* x, std::vector<double>& h, std::vector<double>& c) {
    const auto at = [&](const char* name, int r, int col) {
        const auto& t = d.tensors.at(name);
        return static_cast<double>(t.values[static_cast<std::size_t>(r) * t.cols + col]);
    };
    std::vector<double> z(kLstmGates);
    for (int r = 0; r < kLstmGates; ++r) {
        z[r] = at("lstm.b_ih", r, 0) + at("lstm.b_hh", r, 0);
        for (int k = 0; k < kLstmInputs; ++k) z[r] += at("lstm.w_ih", r, k) * x[k];
        for (int k = 0; k < kLstmHidden; ++k) z[r] += at("lstm.w_hh", r, k) * h[k];
    }
    const auto sig = [](double u) { return 1.0 / (1.0 + std::exp(-u)); };
    for (int k = 0; k < kLstmHidden; ++k) {
        c[k] = sig(z[kLstmHidden + k]) * c[k] + sig(z[k]) * std::tanh(z[2 * kLstmHidden + k]);
        h[k] = sig(z[3 * kLstmHidden + k]) * std::tanh(c[k]);
    }
    std::vector<double> y1(kLstmFf), y2(kLstmFf);
    for (int r = 0; r < kLstmFf; ++r) {
        y1[r] = at("ff1.b", r, 0);
        for (int k = 0; k < kLstmHidden; ++k) y1[r] += at("ff1.w", r, k) * h[k];
        y1[r] = std::max(y1[r], 0.0);
    }
    double out = at("out.b", 0, 0);
    for (int r = 0; r < kLstmFf; ++r) {
        y2[r] = at("ff2.b", r, 0);
        for (int k = 0; k < kLstmFf; ++k) y2[r] += at("ff2.w", r, k) * y1[k];
        out += at("out.w", 0, r) * std::max(y2[r], 0.0);
    }
    return out;
}

TEST(LstmNetwork, SimdKernelMatchesTheTextbookStepInDouble) {
    // One-step errors from the kernel's own state (output and new h, c), with realistic weights and
    // with 5x larger ones that saturate the gates (tanh/sigmoid tails); then a 500-step trajectory
    // with realistic weights, where errors could accumulate through the carried state.
    for (float scale : {0.2f, 1.0f}) {
        LstmModelData d = random_model(11);
        for (auto& [name, t] : d.tensors)
            for (float& v : t.values) v *= scale / 0.2f;
        const LstmNetwork net(d);
        LstmState state;
        double max_err = 0.0, max_state_err = 0.0;
        for (int t = 0; t < 500; ++t) {
            Eigen::Matrix<float, kLstmInputs, 1> x;
            double xd[kLstmInputs];
            for (int k = 0; k < kLstmInputs; ++k) xd[k] = x(k) = static_cast<float>(2.0 * std::sin(0.037 * t * (k + 1)));
            std::vector<double> h(state.h.data(), state.h.data() + kLstmHidden);
            std::vector<double> c(state.c.data(), state.c.data() + kLstmHidden);
            const double ref = reference_step(d, xd, h, c);
            const double out = net.step_normalised(x, state);
            max_err = std::max(max_err, std::abs(out - ref) / std::max(1.0, std::abs(ref)));
            for (int k = 0; k < kLstmHidden; ++k)
                max_state_err = std::max({max_state_err, std::abs(state.h(k) - h[k]), std::abs(state.c(k) - c[k])});
        }
        // Float sums of 74, 64 and 32 products of unit-size terms: about 1e-6 relative at scale 0.2,
        // some 1e-5 at scale 1 (two layers amplify the gates' rounding); h and c stay near 1e-7.
        EXPECT_LT(max_err, scale < 0.5f ? 1e-5 : 1e-4) << "weight scale " << scale;
        EXPECT_LT(max_state_err, 1e-5) << "weight scale " << scale;
        EXPECT_GT(max_err, 0.0);  // float arithmetic: the comparison is live
    }
    const LstmModelData d = random_model(12);
    const LstmNetwork net(d);
    LstmState state;
    std::vector<double> h(kLstmHidden, 0.0), c(kLstmHidden, 0.0);
    double max_err = 0.0;
    for (int t = 0; t < 500; ++t) {
        Eigen::Matrix<float, kLstmInputs, 1> x;
        double xd[kLstmInputs];
        for (int k = 0; k < kLstmInputs; ++k) xd[k] = x(k) = static_cast<float>(std::sin(0.021 * t * (k + 1)));
        const double ref = reference_step(d, xd, h, c);
        max_err = std::max(max_err, std::abs(static_cast<double>(net.step_normalised(x, state)) - ref));
    }
    EXPECT_LT(max_err, 1e-5);
}

TEST(LstmNetwork, BothKernelCopiesAgree) {
    const LstmModelData d = random_model(14);
    const LstmNetwork chosen(d);
    ::setenv("L2D_LSTM_KERNEL", "baseline", 1);
    const LstmNetwork baseline(d);
    ::unsetenv("L2D_LSTM_KERNEL");
    EXPECT_STREQ(baseline.kernel_instruction_set(), "baseline");
    LstmState s1, s2;
    double max_diff = 0.0;
    for (int t = 0; t < 300; ++t) {
        const Observation obs{15.0 + 5.0 * std::sin(0.05 * t), 10.0 + std::sin(0.03 * t), 10.5};
        max_diff = std::max(max_diff, std::abs(chosen.step(obs, 0.7, s1) - baseline.step(obs, 0.7, s2)));
    }
    // Same operations in the same order; only FMA contraction and vector width may differ.
    EXPECT_LT(max_diff, 1e-5) << "chosen copy: " << chosen.kernel_instruction_set();
}

TEST(LstmNetwork, EnvelopeKeepsZeroAndNeverShrinksWithPhi) {
    const LstmNetwork net(random_model());
    for (double phi : {0.0, 0.4, std::numbers::pi / 2}) EXPECT_EQ(net.envelope_acceleration_mps2(0.0f, phi), 0.0);
    EXPECT_NEAR(net.envelope_acceleration_mps2(20.0f, 0.0), 1.5, 1e-9);                 // a_hi(0)
    EXPECT_NEAR(net.envelope_acceleration_mps2(20.0f, std::numbers::pi / 2), 2.0, 1e-9);  // a_hi(pi/2)
    EXPECT_NEAR(net.envelope_acceleration_mps2(-20.0f, 0.7), -3.0, 1e-9);               // comfort braking
    for (float z : {-2.0f, -0.3f, 0.2f, 1.5f}) {
        double prev = 0.0;
        for (int k = 0; k <= 10; ++k) {
            const double a = std::abs(net.envelope_acceleration_mps2(z, k * std::numbers::pi / 20));
            EXPECT_GE(a, prev - 1e-12) << "z " << z << " k " << k;
            prev = a;
        }
    }
}

TEST(LstmModel, SharedLoadParsesOncePerFileContent) {
    const std::string path = ::testing::TempDir() + "shared_load.l2dm";
    const auto write = [&](unsigned seed) { std::ofstream(path, std::ios::binary) << format_lstm_model(random_model(seed)); };
    write(7);
    const auto a = LstmNetwork::load_shared(path);
    EXPECT_EQ(LstmNetwork::load_shared(path), a) << "same path and bytes: the parsed network is shared";
    write(8);  // same path, other weights: parsed again
    const auto b = LstmNetwork::load_shared(path);
    EXPECT_NE(b, a);
    LstmState sa, sb;
    const Observation obs{30.0, 20.0, 19.0};
    EXPECT_NE(a->step(obs, 0.5, sa), b->step(obs, 0.5, sb));
    std::ofstream(path, std::ios::binary | std::ios::trunc) << "not a model";  // every call still checks the file
    EXPECT_THROW(LstmNetwork::load_shared(path), ControllerError);
    std::remove(path.c_str());
    EXPECT_THROW(LstmNetwork::load_shared(path), ControllerError);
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
        EXPECT_GE(lo, -3.0);
        EXPECT_LE(hi, 1.5 + 0.5 * std::sin(phi) + 1e-12);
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
    EXPECT_NO_THROW(c.acceleration_mps2(obs, 0.033));                // SUMO's 1 % off
    EXPECT_THROW(LstmController(std::make_shared<const LstmNetwork>(net), 1.6), ControllerError);
}

// Issue 14 point 4: the network steps at its own rate whatever the engine's tick.
TEST(LstmController, StepsTheNetworkAtItsOwnRateOrRefuses) {
    LstmModelData d = random_model();
    d.dt_s = 0.1;  // the shipped model's step
    const auto net = std::make_shared<const LstmNetwork>(parse_lstm_model(format_lstm_model(d), "m"));
    EXPECT_EQ(lstm_rate_ratio(0.1, 0.1), 1);
    EXPECT_EQ(lstm_rate_ratio(0.033, 0.1), -3);   // SUMO's default tick: every third tick
    EXPECT_EQ(lstm_rate_ratio(0.2, 0.1), 2);
    EXPECT_THROW(lstm_rate_ratio(1.0, 0.1), ControllerError);   // SUMO's 1 s: refused
    EXPECT_THROW(lstm_rate_ratio(0.15, 0.1), ControllerError);  // no whole ratio
    LstmController c(net, 0.7);
    EXPECT_NO_THROW(c.check_step(0.033));
    try {
        c.check_step(1.0);
        FAIL() << "1 s accepted";
    } catch (const ControllerError& e) {
        EXPECT_NE(std::string(e.what()).find("engine step 1 s does not fit the model's step 0.1 s"), std::string::npos)
            << e.what();
    }
    // At 0.033 s the command is computed on ticks 0, 3, 6 ... and held in between; the network
    // sees what it would see stepped at 0.1 s on those ticks' observations.
    LstmState ref;
    std::vector<double> held;
    for (int k = 0; k < 9; ++k) {
        const Observation obs{20.0 + k, 10.0, 10.5};
        const double a = c.acceleration_mps2(obs, 0.033);
        if (k % 3 == 0) EXPECT_EQ(a, net->step(obs, 0.7, ref)) << "tick " << k;
        else EXPECT_EQ(a, held.back()) << "tick " << k;
        held.push_back(a);
    }
    // At 0.2 s the network takes two steps on the tick's observation; the command is their mean.
    LstmController c2(net, 0.7);
    LstmState ref2;
    const Observation obs{25.0, 12.0, 11.0};
    const double a1 = net->step(obs, 0.7, ref2), a2 = net->step(obs, 0.7, ref2);
    EXPECT_NEAR(c2.acceleration_mps2(obs, 0.2), 0.5 * (a1 + a2), 1e-12);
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

namespace l2d {
namespace {

// Issue 12 point 2: on a leader change (cut-in, lane change) the LSTM zeroes its recurrent state
// and steps at the next tick, so its output equals a fresh controller's from there on, whatever
// it had seen before; without the change it carries its state (the output differs).
TEST(LstmController, LeaderChangeStartsFromAZeroStateLikeAFreshController) {
    const auto net = std::make_shared<const LstmNetwork>(LstmNetwork::load(
        std::string(L2D_SOURCE_DIR) + "/data/models/lstm_svo.l2dm"));
    LstmController followed(net, 0.8), carried(net, 0.8), fresh(net, 0.8);
    for (int k = 0; k < 50; ++k) {  // 5 s behind the old leader, 40 m ahead
        const Observation old_leader{40.0 - 0.2 * k, 20.0, 19.0};
        followed.acceleration_mps2(old_leader, 0.1);
        carried.acceleration_mps2(old_leader, 0.1);
    }
    followed.leader_changed();
    for (int k = 0; k < 20; ++k) {  // a vehicle cut in 12 m ahead
        const Observation cut_in{12.0 + 0.1 * k, 20.0, 21.0};
        const double a = followed.acceleration_mps2(cut_in, 0.1);
        EXPECT_EQ(a, fresh.acceleration_mps2(cut_in, 0.1)) << k;
        if (k == 0) {
            EXPECT_NE(a, carried.acceleration_mps2(cut_in, 0.1)) << "the state carried over changes the output";
        }
    }
}

}  // namespace
}  // namespace l2d
