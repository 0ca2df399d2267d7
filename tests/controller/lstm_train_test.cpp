// Training tool (libtorch): the L_svo gradient reaches the network through the IDM follower
// rollout, the closed-loop pass computes what deployment computes (features, safety filter,
// network step, engine integration), and a tiny 2-epoch training lowers the loss and writes a
// model the Eigen side loads.
#include "controller/lstm_model.h"
#include "controller/safety_filter.h"
#include "tools/train/svo_trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

namespace l2d::train {
namespace {

constexpr double kPi2 = 1.5707963267948966;

TEST(SvoRollout, CollectiveUtilityGradientReachesTheNetwork) {
    torch::manual_seed(3);
    SvoNet net(0.0);
    const std::int64_t B = 4, F = 3;
    auto h = torch::zeros({1, B, kLstmHidden});
    auto c = torch::zeros({1, B, kLstmHidden});
    const auto phi = torch::full({B}, 1.0f);
    const auto a = envelope_accel(net->forward(torch::randn({B, kSeqLen, kLstmInputs}), h, c), phi, LstmEnvelope{});
    const FollowerIdmTensors idm{std::vector<IdmParams>(static_cast<std::size_t>(F))};
    const auto ro = svo_rollout(a, torch::full({B}, 10.0f), torch::full({B, F}, 10.0f), torch::full({B, F}, 15.0f),
                                idm, 1.0 / 30.0, 75);
    ro.u_coll.sum().backward();  // U_coll only: the gradient can come only through the followers
    const auto g = net->lstm->named_parameters()["weight_ih_l0"].grad();
    ASSERT_TRUE(g.defined());
    EXPECT_GT(g.abs().sum().item<double>(), 0.0);
    EXPECT_GT(net->out->weight.grad().abs().sum().item<double>(), 0.0);
}

/// States with short, long and negative gaps, standing and fast AVs, closing and opening leaders.
std::vector<Observation> sample_states() {
    std::vector<Observation> out = {{0.3, 0.0, 0.0}, {-0.5, 3.0, 1.0}, {2.5, 12.0, 4.0}, {40.0, 8.0, 15.0},
                                    {7.0, 0.2, 0.0}, {120.0, 25.0, 20.0}, {15.0, 14.0, 14.0}};
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> gap(-1.0, 60.0), speed(0.0, 25.0);
    for (int i = 0; i < 40; ++i) out.push_back({gap(rng), speed(rng), speed(rng)});
    return out;
}

torch::Tensor column(const std::vector<Observation>& obs, double Observation::*field) {
    std::vector<float> v;
    for (const auto& o : obs) v.push_back(static_cast<float>(o.*field));
    return torch::tensor(v);
}

TEST(ClosedLoopPass, TorchFeaturesEqualTheControllersFeatures) {
    const auto obs = sample_states();
    IdmParams idm;
    idm.s0_m = 4.9;
    idm.tau_s = 0.54;
    idm.delta = 3.09;
    idm.v0_mps = 17.3;
    std::vector<float> phis;
    for (std::size_t i = 0; i < obs.size(); ++i) phis.push_back(static_cast<float>(0.04 * static_cast<double>(i % 40)));
    const auto f = lstm_features_t(column(obs, &Observation::gap_m), column(obs, &Observation::speed_mps),
                                   column(obs, &Observation::leader_speed_mps),
                                   phi_feature_columns(torch::tensor(phis)), idm);
    ASSERT_EQ(f.size(0), static_cast<std::int64_t>(obs.size()));
    ASSERT_EQ(f.size(1), kLstmInputs);
    for (std::size_t i = 0; i < obs.size(); ++i) {
        float ref[kLstmInputs];
        lstm_features(obs[i], LstmPhiTerms(phis[i]), idm, ref);
        for (int k = 0; k < kLstmInputs; ++k)
            EXPECT_NEAR(f[static_cast<std::int64_t>(i)][k].item<double>(), ref[k], 1e-4 * (1.0 + std::abs(ref[k])))
                << "state " << i << " feature " << kLstmFeatureNames[k];
    }
}

TEST(ClosedLoopPass, TorchSafetyFilterEqualsTheController) {
    const auto obs = sample_states();
    const SafetyFilterParams params;
    const double dt = 1.0 / 30.0;
    std::vector<float> cmd;
    for (std::size_t i = 0; i < obs.size(); ++i) cmd.push_back(static_cast<float>(i % 2 ? 1.0 : -0.6));
    const auto a = safety_filter_t(column(obs, &Observation::gap_m), column(obs, &Observation::speed_mps),
                                   column(obs, &Observation::leader_speed_mps), torch::tensor(cmd), params, dt);
    int lowered = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
        SafetyFilter filter(params);
        const double ref = filter.filter_mps2(obs[i], cmd[i], dt);
        lowered += filter.last_intervened() ? 1 : 0;
        EXPECT_NEAR(a[static_cast<std::int64_t>(i)].item<double>(), ref, 1e-3 * (1.0 + std::abs(ref))) << "state " << i;
    }
    EXPECT_GT(lowered, 3);  // the sample reaches the filter's region, not only the free road
}

// The closed-loop pass in training steps the network exactly as the bridge does in deployment:
// the same network exported to the model file and stepped by the Eigen controller, with the
// safety filter and the engines' semi-implicit Euler update, gives the same accelerations and gaps.
TEST(ClosedLoopPass, MatchesTheEigenControllerSteppedLikeTheEngines) {
    torch::manual_seed(5);
    SvoNet net(0.0);
    net->eval();
    const double dt = 1.0 / 30.0;
    const std::int64_t R = 3, T = 45;
    std::vector<float> mean(kLstmInputs, 0.0f), sd(kLstmInputs, 1.0f);
    mean[0] = 15.0f, sd[0] = 8.0f, mean[2] = 10.0f, sd[2] = 4.0f;
    LstmModelData d = export_model(net, mean, sd, LstmEnvelope{}, dt, {});
    d.feature_idm.v0_mps = 17.3;
    const LstmNetwork eigen(parse_lstm_model(format_lstm_model(d), "closed-loop test"));
    const std::vector<double> phis = {0.0, 0.7, kPi2};
    // Leader: braking from 12 m/s, then accelerating again.
    std::vector<std::vector<float>> lead(R);
    for (std::int64_t r = 0; r < R; ++r)
        for (std::int64_t t = 0; t <= T; ++t)
            lead[static_cast<std::size_t>(r)].push_back(static_cast<float>(std::max(0.0, 12.0 - 0.25 * t + (t > 30 ? 0.4 * (t - 30) : 0.0))));
    std::vector<float> lead_flat;
    for (const auto& l : lead) lead_flat.insert(lead_flat.end(), l.begin(), l.end());
    const std::vector<float> gap0 = {6.0f, 20.0f, 3.0f}, v0 = {12.0f, 10.0f, 13.0f};
    ClosedLoopState st{torch::tensor(gap0), torch::tensor(v0), torch::zeros({1, R, kLstmHidden}),
                       torch::zeros({1, R, kLstmHidden})};
    std::vector<float> phi_f(phis.begin(), phis.end());
    torch::NoGradGuard no_grad;
    const auto w = closed_loop_window(net, st, torch::tensor(lead_flat).reshape({R, T + 1}), torch::tensor(phi_f),
                                      torch::tensor(mean), 1.0 / torch::tensor(sd), d.feature_idm, LstmEnvelope{},
                                      SafetyFilterParams{}, dt, 0.0);
    int filtered = 0;
    for (std::int64_t r = 0; r < R; ++r) {
        LstmState state;
        SafetyFilter filter;
        double s = gap0[static_cast<std::size_t>(r)], v = v0[static_cast<std::size_t>(r)];
        for (std::int64_t t = 0; t < T; ++t) {
            const Observation obs{s, v, lead[static_cast<std::size_t>(r)][static_cast<std::size_t>(t)]};
            EXPECT_NEAR(w.gap_m[r][t].item<double>(), s, 1e-3) << "row " << r << " tick " << t;
            const double a_cmd = eigen.step(obs, phis[static_cast<std::size_t>(r)], state);
            const double a = filter.filter_mps2(obs, a_cmd, dt);
            EXPECT_NEAR(w.net_accel[r][t].item<double>(), a_cmd, 1e-4) << "row " << r << " tick " << t;
            EXPECT_NEAR(w.accel[r][t].item<double>(), a, 1e-3) << "row " << r << " tick " << t;
            v = std::max(0.0, v + a * dt);
            s += (lead[static_cast<std::size_t>(r)][static_cast<std::size_t>(t + 1)] - v) * dt;
        }
        filtered += static_cast<int>(filter.interventions());
    }
    EXPECT_GT(filtered, 0);  // row 2 starts 3 m behind a braking leader: the filter acts
    EXPECT_NEAR(st.gap_m[0].item<double>(), w.gap_m[0][T - 1].item<double>() +
                                                 (lead[0][T] - st.speed_mps[0].item<double>()) * dt, 1e-4);
}

// Gradients flow through the AV's own dynamics: a loss on the last tick's gap reaches the
// network's weights, and so does one on the follower rollout driven by the closed-loop motion.
TEST(ClosedLoopPass, GradientFlowsThroughTheAvsOwnMotion) {
    torch::manual_seed(9);
    SvoNet net(0.0);
    const std::int64_t R = 4;
    ClosedLoopState st{torch::full({R}, 20.0f), torch::full({R}, 10.0f), torch::zeros({1, R, kLstmHidden}),
                       torch::zeros({1, R, kLstmHidden})};
    const auto w = closed_loop_window(net, st, torch::full({R, kSeqLen + 1}, 10.0f), torch::full({R}, 0.5f),
                                      torch::zeros({kLstmInputs}), torch::full({kLstmInputs}, 0.1f), IdmParams{},
                                      LstmEnvelope{}, SafetyFilterParams{}, 1.0 / 30.0, 0.0);
    st.gap_m.sum().backward();
    EXPECT_GT(net->out->weight.grad().abs().sum().item<double>(), 0.0);
    EXPECT_GT(net->lstm->named_parameters()["weight_hh_l0"].grad().abs().sum().item<double>(), 0.0);
    EXPECT_EQ(w.accel.size(1), kSeqLen);
}

TEST(SvoTraining, TwoEpochSmokeRunLowersTheLossAndWritesALoadableModel) {
    const std::string src = L2D_SOURCE_DIR;
    const PlatoonData data =
        load_platoon_data({src + "/data/openacc-zalazone/handling_part22.csv"}, 1.0 / 30.0, 3, "");
    TrainOptions opt;
    opt.max_epochs = 2;
    opt.max_train_pieces = 8;
    opt.piece_windows = 4;
    opt.verbose = false;
    const auto dir = std::filesystem::temp_directory_path() / "l2d_train_smoke";
    std::filesystem::create_directories(dir);
    const std::string model = (dir / "smoke.l2dm").string();
    const TrainSummary s = train_svo(data, opt, model, dir.string(), (dir / "smoke_golden.txt").string(), "test");
    EXPECT_EQ(s.epochs_run, 2);
    EXPECT_LT(s.final_objective, s.initial_objective);
    EXPECT_NO_THROW(LstmNetwork::load(model));
    EXPECT_TRUE(std::filesystem::exists(dir / "smoke_report.md"));
    EXPECT_TRUE(std::filesystem::exists(dir / "smoke_epochs.csv"));
}

}  // namespace
}  // namespace l2d::train
