// Training tool (libtorch): the L_svo gradient reaches the network through the IDM follower
// rollout, the closed-loop pass computes what deployment computes (features, safety filter,
// network step, engine integration), and a tiny 4-epoch training lowers its imitation loss and writes a
// model the Eigen side loads.
#include "controller/lstm_model.h"
#include "controller/safety_filter.h"
#include "tools/train/svo_trainer.h"
#include "controller/idm.h"
#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/error.h"

#include <gtest/gtest.h>

#include <limits>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

namespace l2d::train {
namespace {

constexpr double kPi2 = 1.5707963267948966;

// Issue 11 point 5: U_coll alone (the followers' speed deviation, no AV term) has a gradient in
// the network's weights, and it comes through the follower platoon: follower 4 (the last of 5)
// has a gradient of its own, and with follower 0 made blind to the AV (1e9 m gap) next to none
// arrives.
TEST(PlatoonRollout, CollectiveUtilityGradientReachesTheNetworkThroughEveryFollower) {
    torch::manual_seed(3);
    SvoNet net(0.0);
    const std::int64_t R = 4, T = 600;  // 20 s at 1/30 s
    IdmParams human;
    human.v0_mps = 33.0;
    const std::vector<IdmParams> fp(5, human);
    const IdmTensors followers(fp);
    RolloutPolicy pol{&net, torch::full({R}, 1.0f), torch::zeros({kLstmInputs}), torch::full({kLstmInputs}, 0.1f),
                      human, LstmEnvelope{}, 0.0};
    const auto start = follower_start(torch::full({R}, 30.0f), torch::full({R}, 20.0f), fp);
    auto lead = torch::full({R, T + 1}, 20.0f);
    torch::Tensor h = torch::zeros({R, kLstmHidden}), c = torch::zeros({R, kLstmHidden});
    const auto ro = platoon_rollout(pol, start, lead, followers, human, SafetyFilterParams{}, 1.0 / 30.0, h, c);
    ASSERT_EQ(ro.f_speed_mps.size(2), 5);
    // Follower 4 only: its speed depends on the AV only through followers 0-3.
    const auto u_last = 0.5 * (ro.f_speed_mps.select(2, 4) - human.v0_mps).pow(2).mean();
    u_last.backward();
    const auto g = net->lstm->named_parameters()["weight_ih_l0"].grad();
    ASSERT_TRUE(g.defined());
    const double coupled = g.abs().sum().item<double>();
    EXPECT_GT(coupled, 0.0);
    EXPECT_GT(net->out->weight.grad().abs().sum().item<double>(), 0.0);
    // Control: with follower 0 1e9 m behind, the AV's speed reaches it only through s*/s ~ 1e-8,
    // so (next to nothing) reaches the network from the followers.
    net->zero_grad();
    auto far = start;
    far.f_gap_m = far.f_gap_m.clone();
    far.f_gap_m.select(1, 0).fill_(1e9);
    torch::Tensor h2 = torch::zeros({R, kLstmHidden}), c2 = torch::zeros({R, kLstmHidden});
    const auto ro2 = platoon_rollout(pol, far, lead, followers, human, SafetyFilterParams{}, 1.0 / 30.0, h2, c2);
    (0.5 * (ro2.f_speed_mps - human.v0_mps).pow(2).mean()).backward();
    const auto g2 = net->lstm->named_parameters()["weight_ih_l0"].grad();
    EXPECT_TRUE(!g2.defined() || g2.abs().sum().item<double>() < 1e-6 * coupled)
        << g2.abs().sum().item<double>() << " vs " << coupled;
}

// The follower platoon is the engines' IDM: a follower's step equals idm_acceleration_mps2 and
// the semi-implicit Euler update.
TEST(PlatoonRollout, FollowersStepLikeTheEngines) {
    IdmParams human;
    human.v0_mps = 33.0;
    const std::vector<IdmParams> fp(2, human);
    const std::int64_t R = 1, T = 90;
    RolloutPolicy pol;  // the human model drives the AV
    pol.phi = torch::zeros({R});
    const auto start = follower_start(torch::full({R}, 25.0f), torch::full({R}, 15.0f), fp);
    std::vector<float> lead;
    for (int t = 0; t <= T; ++t) lead.push_back(static_cast<float>(std::max(0.0, 15.0 - 0.1 * t)));
    torch::Tensor h, c;
    torch::NoGradGuard no_grad;
    const auto ro = platoon_rollout(pol, start, torch::tensor(lead).reshape({R, T + 1}), IdmTensors(fp), human,
                                    SafetyFilterParams{}, 1.0 / 30.0, h, c);
    const double dt = 1.0 / 30.0;
    double v_av = 15.0, fv0 = 15.0, fv1 = 15.0;
    double g0 = start.f_gap_m[0][0].item<double>(), g1 = start.f_gap_m[0][1].item<double>();
    EXPECT_NEAR(g0, idm_equilibrium_gap_m(human, 15.0), 1e-3);
    for (int t = 0; t < T; ++t) {
        const double a0 = std::max(-9.0, idm_acceleration_mps2(human, g0, fv0, v_av));
        const double a1 = std::max(-9.0, idm_acceleration_mps2(human, g1, fv1, fv0));
        const double a_av = ro.av_accel[0][t].item<double>();
        const double nv_av = std::max(0.0, v_av + a_av * dt), nf0 = std::max(0.0, fv0 + a0 * dt),
                     nf1 = std::max(0.0, fv1 + a1 * dt);
        g0 += (nv_av - nf0) * dt;
        g1 += (nf0 - nf1) * dt;
        v_av = nv_av, fv0 = nf0, fv1 = nf1;
        EXPECT_NEAR(ro.f_speed_mps[0][t][0].item<double>(), fv0, 1e-3) << "tick " << t;
        EXPECT_NEAR(ro.f_speed_mps[0][t][1].item<double>(), fv1, 1e-3) << "tick " << t;
        EXPECT_NEAR(ro.f_gap_m[0][t][1].item<double>(), g1, 1e-2) << "tick " << t;
    }
}

TEST(GapBand, PenalisesOnlyOutsideTheBand) {
    const GapBand band;  // [3 + 1.0 v, 15 + 3 v]
    const auto v = torch::tensor({20.0f, 20.0f, 20.0f, 0.0f});
    const auto s = torch::tensor({23.0f, 40.0f, 76.0f, 1.0f});
    const auto p = gap_band_penalty_t(s, v, band);
    EXPECT_NEAR(p[0].item<double>(), 0.0, 1e-6);  // exactly at s_min
    EXPECT_NEAR(p[1].item<double>(), 0.0, 1e-6);  // inside
    EXPECT_NEAR(p[2].item<double>(), 1.0, 1e-4);  // 1 m beyond s_max = 75 m
    EXPECT_NEAR(p[3].item<double>(), 2.0, 1e-4);  // 2 m short of s_min = 3 m at standstill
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
    const LstmNetwork eigen(parse_lstm_model(format_lstm_model(d), "closed-loop test"));
    const std::vector<double> phis = {0.0, 0.7, kPi2};
    // Leader: braking hard from 12 m/s, then accelerating again.
    std::vector<std::vector<float>> lead(R);
    for (std::int64_t r = 0; r < R; ++r)
        for (std::int64_t t = 0; t <= T; ++t)
            lead[static_cast<std::size_t>(r)].push_back(static_cast<float>(std::max(0.0, 12.0 - 0.25 * t + (t > 30 ? 0.4 * (t - 30) : 0.0))));
    std::vector<float> lead_flat;
    for (const auto& l : lead) lead_flat.insert(lead_flat.end(), l.begin(), l.end());
    const std::vector<float> gap0 = {6.0f, 20.0f, 3.0f}, v0 = {12.0f, 10.0f, 13.0f};
    std::vector<float> phi_f(phis.begin(), phis.end());
    const std::vector<IdmParams> fp(2, IdmParams{});
    RolloutPolicy pol{&net, torch::tensor(phi_f), torch::tensor(mean), 1.0 / torch::tensor(sd), d.feature_idm,
                      LstmEnvelope{}, 0.0};
    torch::NoGradGuard no_grad;
    torch::Tensor h = torch::zeros({R, kLstmHidden}), c = torch::zeros({R, kLstmHidden});
    const auto start = follower_start(torch::tensor(gap0), torch::tensor(v0), fp);
    const auto w = platoon_rollout(pol, start, torch::tensor(lead_flat).reshape({R, T + 1}), IdmTensors(fp), IdmParams{},
                                   SafetyFilterParams{}, dt, h, c);
    int filtered = 0;
    for (std::int64_t r = 0; r < R; ++r) {
        LstmState state;
        SafetyFilter filter;
        double s = gap0[static_cast<std::size_t>(r)], v = v0[static_cast<std::size_t>(r)];
        for (std::int64_t t = 0; t < T; ++t) {
            const Observation obs{s, v, lead[static_cast<std::size_t>(r)][static_cast<std::size_t>(t)]};
            EXPECT_NEAR(w.av_gap_m[r][t].item<double>(), s, 1e-3) << "row " << r << " tick " << t;
            const double a_cmd = eigen.step(obs, phis[static_cast<std::size_t>(r)], state);
            const double a = filter.filter_mps2(obs, a_cmd, dt);
            EXPECT_NEAR(w.net_accel[r][t].item<double>(), a_cmd, 1e-4) << "row " << r << " tick " << t;
            EXPECT_NEAR(w.av_accel[r][t].item<double>(), a, 1e-3) << "row " << r << " tick " << t;
            v = std::max(0.0, v + a * dt);
            s += (lead[static_cast<std::size_t>(r)][static_cast<std::size_t>(t + 1)] - v) * dt;
        }
        filtered += static_cast<int>(filter.interventions());
    }
    EXPECT_GT(filtered, 0);  // row 2 starts 3 m behind a braking leader: the filter acts
}

// Gradients flow through the AV's own dynamics: a loss on the last tick's gap reaches the
// network's recurrent weights.
TEST(ClosedLoopPass, GradientFlowsThroughTheAvsOwnMotion) {
    torch::manual_seed(9);
    SvoNet net(0.0);
    const std::int64_t R = 4, T = 15;
    const std::vector<IdmParams> fp(2, IdmParams{});
    RolloutPolicy pol{&net, torch::full({R}, 0.5f), torch::zeros({kLstmInputs}), torch::full({kLstmInputs}, 0.1f),
                      IdmParams{}, LstmEnvelope{}, 0.0};
    torch::Tensor h = torch::zeros({R, kLstmHidden}), c = torch::zeros({R, kLstmHidden});
    const auto w = platoon_rollout(pol, follower_start(torch::full({R}, 20.0f), torch::full({R}, 10.0f), fp),
                                   torch::full({R, T + 1}, 10.0f), IdmTensors(fp), IdmParams{}, SafetyFilterParams{},
                                   1.0 / 30.0, h, c);
    w.av_gap_m.select(1, T - 1).sum().backward();
    EXPECT_GT(net->out->weight.grad().abs().sum().item<double>(), 0.0);
    EXPECT_GT(net->lstm->named_parameters()["weight_hh_l0"].grad().abs().sum().item<double>(), 0.0);
    EXPECT_EQ(w.av_accel.size(1), T);
}

// The one-tick step() used in the rollout is the sequence module's arithmetic.
TEST(ClosedLoopPass, CellStepEqualsTheSequenceModule) {
    torch::manual_seed(2);
    SvoNet net(0.0);
    net->eval();
    const std::int64_t B = 3, T = 20;
    const auto x = torch::randn({B, T, kLstmInputs});
    torch::NoGradGuard no_grad;
    auto h = torch::zeros({1, B, kLstmHidden}), c = torch::zeros({1, B, kLstmHidden});
    const auto z_seq = net->forward(x, h, c);
    auto h1 = torch::zeros({B, kLstmHidden}), c1 = torch::zeros({B, kLstmHidden});
    for (std::int64_t t = 0; t < T; ++t)
        EXPECT_LT((net->step(x.select(1, t), h1, c1) - z_seq.select(1, t)).abs().max().item<double>(), 1e-5);
}

// A short seeded run (4 epochs of 8 pieces of 9 s: 4 optimiser steps) learns: its imitation term
// L_pred falls from the first epoch to the last. (The whole objective is no test at this size: the
// gap and social terms swing with the first steps, and model selection may restore epoch 1.) The
// model it writes loads on the Eigen side.
// Ring lanes: ring_start keeps every ring's length through the human warm-up and forms waves
// (the wave-forming set is unstable on the Tucson ring's density), and in ring_rollout the AV's
// leader is the last human: its speed is the AV's leader speed each tick, and the gap closes the ring.
TEST(RingRollout, WarmUpFormsWavesAndTheAvFollowsTheLastHuman) {
    torch::manual_seed(5);
    const IdmParams human;  // the wave-forming set
    const int N = 22;
    const std::vector<double> rings = {230.0, 260.0, 300.0};
    const double dt = 0.1;
    const RolloutStart st = ring_start(rings, N, 5.0, human, 0.5, 3000, SafetyFilterParams{}, dt);
    ASSERT_EQ(st.f_gap_m.size(1), N - 1);
    for (std::size_t k = 0; k < rings.size(); ++k) {
        const auto r = static_cast<std::int64_t>(k);
        const double length = st.av_gap_m[r].item<double>() + st.f_gap_m[r].sum().item<double>() + N * 5.0;
        EXPECT_NEAR(length, rings[k], 0.05) << rings[k] << " m ring";
        // Speeds differ around the ring after 300 s: a wave (from +-0.5 m of perturbation).
        EXPECT_GT(st.f_speed_mps[r].std().item<double>(), 0.5) << rings[k] << " m ring";
    }
    EXPECT_THROW(ring_start({150.0}, N, 5.0, human, 0.5, 0, SafetyFilterParams{}, dt), std::invalid_argument);
    // 30 s with the human driving the AV: the leader it reads is the last human.
    RolloutPolicy pol;
    pol.phi = torch::zeros({3});
    pol.env.a_min_mps2 = -9.0;
    const IdmTensors humans(std::vector<IdmParams>(N - 1, human));
    torch::Tensor h, c;
    const auto ro = ring_rollout(pol, st, 300, humans, human, SafetyFilterParams{}, dt, h, c);
    EXPECT_TRUE(torch::allclose(ro.lead_speed_mps.select(1, 0), st.f_speed_mps.select(1, N - 2)));
    EXPECT_TRUE(torch::allclose(ro.lead_speed_mps.narrow(1, 1, 299), ro.f_speed_mps.select(2, N - 2).narrow(1, 0, 299)));
    const auto length_end = ro.end.av_gap_m + ro.end.f_gap_m.sum(1) + N * 5.0;
    EXPECT_TRUE(torch::allclose(length_end, torch::tensor({230.0f, 260.0f, 300.0f}), 0.0, 0.05)) << length_end;
}

// The ring's social term reaches the network: the humans' speed variance has a gradient in the
// weights, and the AV's first command depends on the last human's speed and on no other's.
TEST(RingRollout, HumansVarianceGradientReachesTheNetwork) {
    torch::manual_seed(6);
    SvoNet net(0.0);
    const IdmParams human;
    const int N = 10;
    const RolloutStart warm = ring_start({120.0, 130.0}, N, 5.0, human, 0.5, 600, SafetyFilterParams{}, 0.1);
    RolloutStart st = warm;
    st.f_speed_mps = warm.f_speed_mps.clone().set_requires_grad(true);
    RolloutPolicy pol{&net, torch::full({2}, 1.0f), torch::zeros({kLstmInputs}), torch::full({kLstmInputs}, 0.1f),
                      human, LstmEnvelope{}, 0.0};
    const IdmTensors humans(std::vector<IdmParams>(N - 1, human));
    torch::Tensor h = torch::zeros({2, kLstmHidden}), c = torch::zeros({2, kLstmHidden});
    const auto ro = ring_rollout(pol, st, 200, humans, human, SafetyFilterParams{}, 0.1, h, c);
    const auto first = torch::autograd::grad({ro.net_accel.select(1, 0).sum()}, {st.f_speed_mps}, {}, true, false, true)[0];
    ASSERT_TRUE(first.defined());
    EXPECT_GT(first.select(1, N - 2).abs().sum().item<double>(), 0.0);
    EXPECT_EQ(first.narrow(1, 0, N - 2).abs().sum().item<double>(), 0.0);
    ro.f_speed_mps.var(1, false).mean().backward();
    const auto g = net->lstm->named_parameters()["weight_ih_l0"].grad();
    ASSERT_TRUE(g.defined());
    EXPECT_GT(g.abs().sum().item<double>(), 0.0);
}

// The smoke runs' data (one OpenACC file, 3 followers) and options (90-tick pieces, quiet).
PlatoonData smoke_data() {
    const std::string src = L2D_SOURCE_DIR;
    TrainingDataSpec spec;
    spec.openacc_files = {src + "/data/openacc-zalazone/handling_part22.csv"};
    spec.circles_split_csv = "";
    spec.followers = 3;
    return load_training_data(spec);
}

TrainOptions smoke_options(int epochs, std::size_t pieces) {
    TrainOptions opt;
    opt.max_epochs = epochs;
    opt.max_train_pieces = pieces;
    opt.piece_ticks = 90;
    opt.ring_weight = 0.0;  // the ring lanes have their own smoke test
    opt.verbose = false;
    return opt;
}

// Reduce-on-plateau halves lr after more than lr_patience epochs without improvement, early
// stopping counts every such epoch, and a restart (the ring phase's first epoch) undoes both.
TEST(SvoTraining, PlateauScheduleHalvesOnAPlateauAndARestartUndoesIt) {
    PlateauSchedule p{3e-3, 0.5, 1e-5, 2, 4};
    EXPECT_FALSE(p.after_epoch(true));
    EXPECT_FALSE(p.after_epoch(false));
    EXPECT_FALSE(p.after_epoch(false));
    EXPECT_DOUBLE_EQ(p.lr, 3e-3);
    EXPECT_TRUE(p.after_epoch(false));  // the third epoch without improvement
    EXPECT_DOUBLE_EQ(p.lr, 1.5e-3);
    EXPECT_EQ(p.since_best, 3);
    EXPECT_FALSE(p.stop());
    EXPECT_TRUE(p.restart());
    EXPECT_DOUBLE_EQ(p.lr, 3e-3);
    EXPECT_EQ(p.since_best, 0);
    EXPECT_EQ(p.since_lr, 0);
    EXPECT_FALSE(p.restart());  // nothing left to undo
    for (int k = 0; k < 3; ++k) p.after_epoch(false);
    EXPECT_FALSE(p.stop());
    p.after_epoch(false);
    EXPECT_TRUE(p.stop());
    // lr never goes below min_lr
    PlateauSchedule q{2e-5, 0.5, 1e-5, 0, 100};
    for (int k = 0; k < 5; ++k) q.after_epoch(false);
    EXPECT_DOUBLE_EQ(q.lr, 1e-5);
}

// With ring lanes on, training runs them from ring_from_epoch on and writes their validation
// figures (the humans' speed std relative to a human AV's) into the epoch CSV from epoch 1.
TEST(SvoTraining, RingLanesTrainAndReportTheirValidationRatio) {
    const PlatoonData data = smoke_data();
    TrainOptions opt = smoke_options(2, 4);
    opt.ring_weight = 1.0;
    opt.ring_lanes = 4;
    opt.ring_from_epoch = 2;  // epoch 1 on the platoons alone, epoch 2 with ring rows
    opt.ring_train_starts = 4;
    opt.ring_val_starts = 2;
    opt.ring_warm_s = 30.0;
    const auto dir = std::filesystem::temp_directory_path() / "l2d_train_ring_smoke";
    std::filesystem::create_directories(dir);
    const TrainSummary s = train_svo(data, opt, (dir / "ring.l2dm").string(), dir.string(), "", "test");
    EXPECT_EQ(s.epochs_run, 2);
    EXPECT_TRUE(std::isfinite(s.final_objective));
    std::ifstream in(dir / "ring_epochs.csv");
    std::string header, row, row2;
    ASSERT_TRUE(std::getline(in, header) && std::getline(in, row) && std::getline(in, row2));
    const auto column = [](const std::string& line, int k) {
        std::stringstream ss(line);
        std::string cell;
        for (int i = 0; i <= k && std::getline(ss, cell, ','); ++i) {}
        return cell;
    };
    int ratio_col = -1, train_col = -1;
    for (int k = 0; k < 40; ++k) {
        if (column(header, k) == "val_ring_std_ratio_pi2") ratio_col = k;
        if (column(header, k) == "train_ring_svo") train_col = k;
    }
    ASSERT_GE(ratio_col, 0) << header;
    ASSERT_GE(train_col, 0) << header;
    // The ring rows train from epoch 2 only.
    EXPECT_EQ(std::stod(column(row, train_col)), 0.0) << row;
    EXPECT_GT(std::stod(column(row2, train_col)), 0.0) << row2;
    const double ratio = std::stod(column(row, ratio_col));
    EXPECT_TRUE(std::isfinite(ratio) && ratio > 0.0 && ratio < 10.0) << ratio;
}

/// smoke_options(1, 4) with a few small ring lanes from epoch 1 (seed selection needs rings).
TrainOptions seed_selection_options() {
    TrainOptions opt = smoke_options(1, 4);
    opt.ring_weight = 1.0;
    opt.ring_lanes = 4;
    opt.ring_from_epoch = 1;
    opt.ring_train_starts = 4;
    opt.ring_val_starts = 2;
    opt.ring_warm_s = 30.0;
    return opt;
}

// Seed selection: one run per seed, all kept under seeds/<seed>/, and the one choose_seed picks
// from the table's figures (validation-ring ratio at pi/2, filter share) written as the model (byte
// for byte) with its report; the table names every seed and marks that one.
TEST(SvoTraining, SeedSelectionKeepsEveryRunAndWritesTheLowestValidationRingRatio) {
    const PlatoonData data = smoke_data();
    TrainOptions opt = seed_selection_options();
    const auto dir = std::filesystem::temp_directory_path() / "l2d_train_seeds_smoke";
    std::filesystem::remove_all(dir);
    const std::vector<unsigned long> seeds = {11, 12, 13};
    const TrainSummary s = train_svo_seeds(data, opt, seeds, (dir / "m.l2dm").string(), dir.string(),
                                           (dir / "m_golden.txt").string(), "test");
    ASSERT_EQ(s.val_ring_ratio.size(), 5u);
    std::ifstream in(dir / "m_seeds.csv");
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, "seed,val_ring_ratio_pi2,val_ring_filtered_share_max,best_epoch,epochs_run,minutes,chosen");
    std::vector<TrainSummary> table;  // the table's figures per seed, in order, for choose_seed
    std::vector<int> marks;
    for (std::size_t k = 0; k < seeds.size(); ++k) {
        ASSERT_TRUE(std::getline(in, line));
        const std::vector<std::string> cells = split_csv_line(line);
        ASSERT_EQ(cells.size(), 7u) << line;
        EXPECT_EQ(cells[0], std::to_string(seeds[k]));
        TrainSummary row;
        row.val_ring_ratio = {std::stod(cells[1])};
        row.val_ring_filtered_share = {std::stod(cells[2])};
        EXPECT_GE(row.val_ring_filtered_share[0], 0.0);
        EXPECT_LE(row.val_ring_filtered_share[0], 1.0);
        table.push_back(row);
        marks.push_back(std::stoi(cells[6]));
        EXPECT_TRUE(std::filesystem::exists(dir / "seeds" / cells[0] / "m.l2dm"));
        EXPECT_TRUE(std::filesystem::exists(dir / "seeds" / cells[0] / "m_report.md"));
    }
    const std::size_t chosen = choose_seed(table).index;
    int marked = 0;
    for (int m : marks) marked += m;
    EXPECT_EQ(marked, 1);
    EXPECT_EQ(marks[chosen], 1);
    EXPECT_NEAR(s.val_ring_ratio.back(), table[chosen].val_ring_ratio[0], 1e-5 * table[chosen].val_ring_ratio[0]);
    EXPECT_EQ(s.val_ring_filtered_share.size(), 5u);
    // The seeds give different models (the selection has something to choose from).
    const auto seed_dir = [&](std::size_t k) { return dir / "seeds" / std::to_string(seeds[k]); };
    EXPECT_NE(read_whole_file(seed_dir(0) / "m.l2dm"), read_whole_file(seed_dir(1) / "m.l2dm"));
    EXPECT_EQ(read_whole_file(dir / "m.l2dm"), read_whole_file(seed_dir(chosen) / "m.l2dm"));
    EXPECT_EQ(read_whole_file(dir / "m_report.md"), read_whole_file(seed_dir(chosen) / "m_report.md"));
    EXPECT_EQ(read_whole_file(dir / "m_golden.txt"), read_whole_file(seed_dir(chosen) / "m_golden.txt"));
    // One seed, a repeated seed, or no ring lanes: refused.
    EXPECT_THROW(train_svo_seeds(data, opt, {11}, (dir / "x.l2dm").string(), dir.string(), "", "test"), std::invalid_argument);
    EXPECT_THROW(train_svo_seeds(data, opt, {11, 11}, (dir / "x.l2dm").string(), dir.string(), "", "test"), std::invalid_argument);
    opt.ring_weight = 0.0;
    EXPECT_THROW(train_svo_seeds(data, opt, {11, 12}, (dir / "x.l2dm").string(), dir.string(), "", "test"), std::invalid_argument);
    EXPECT_FALSE(std::filesystem::exists(dir / "x.l2dm"));
}

/// The lines of a file that start with none of `skip` (a model's meta lines carry the run's times,
/// its checksum line covers them, a golden file's model line is that checksum).
std::string lines_without(const std::filesystem::path& path, std::initializer_list<const char*> skip) {
    std::ifstream in(path);
    std::string out, line;
    while (std::getline(in, line))
        if (std::none_of(skip.begin(), skip.end(), [&](const char* p) { return line.rfind(p, 0) == 0; })) out += line + "\n";
    return out;
}

/// A CSV file with column `drop` of every row removed (the last one when drop < 0).
std::string without_column(const std::filesystem::path& path, int drop) {
    std::ifstream in(path);
    std::string out, line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells = split_csv_line(line);
        const int at = drop < 0 ? static_cast<int>(cells.size()) - 1 : drop;
        if (at >= 0 && at < static_cast<int>(cells.size())) cells.erase(cells.begin() + at);
        out += csv_line(cells);
    }
    return out;
}
std::string without_last_column(const std::filesystem::path& path) { return without_column(path, -1); }

// --seed-workers 2: the seeds train two at a time in forked processes (common/process.h
// start_function), each logging to seeds/<seed>/train.log; every seed's model and epoch rows,
// the seeds table (but its minutes) and the chosen model are those of the one-after-another run.
TEST(SvoTraining, SeedsInForkedWorkersGiveTheSameModelsAsOneAfterAnother) {
    const PlatoonData data = smoke_data();
    TrainOptions opt = seed_selection_options();
    opt.verbose = false;
    const std::vector<unsigned long> seeds = {11, 12};
    std::vector<std::filesystem::path> dirs;
    std::vector<TrainSummary> summaries;
    for (int workers : {1, 2}) {
        dirs.push_back(std::filesystem::temp_directory_path() / ("l2d_train_seed_workers_" + std::to_string(workers)));
        std::filesystem::remove_all(dirs.back());
        opt.seed_workers = workers;
        summaries.push_back(train_svo_seeds(data, opt, seeds, (dirs.back() / "m.l2dm").string(), dirs.back().string(),
                                            (dirs.back() / "m_golden.txt").string(), "test"));
    }
    const auto& [one, two] = std::pair(dirs[0], dirs[1]);
    EXPECT_EQ(summaries[0].best_epoch, summaries[1].best_epoch);
    EXPECT_EQ(summaries[0].val_ring_ratio, summaries[1].val_ring_ratio) << "bit for bit through summary.csv";
    EXPECT_EQ(summaries[0].val_ring_filtered_share, summaries[1].val_ring_filtered_share);
    const std::initializer_list<const char*> model_times = {"meta", "checksum"};
    EXPECT_EQ(lines_without(one / "m.l2dm", model_times), lines_without(two / "m.l2dm", model_times));
    EXPECT_EQ(lines_without(one / "m_golden.txt", {"model "}), lines_without(two / "m_golden.txt", {"model "}));
    for (unsigned long seed : seeds) {
        const std::string s = std::to_string(seed);
        EXPECT_EQ(lines_without(one / "seeds" / s / "m.l2dm", model_times), lines_without(two / "seeds" / s / "m.l2dm", model_times))
            << s;
        EXPECT_EQ(without_last_column(one / "seeds" / s / "m_epochs.csv"), without_last_column(two / "seeds" / s / "m_epochs.csv"))
            << s << ": the epoch rows but their seconds";
        EXPECT_TRUE(std::filesystem::exists(two / "seeds" / s / "train.log")) << s;
        EXPECT_TRUE(std::filesystem::exists(two / "seeds" / s / "summary.csv")) << s;
    }
    EXPECT_EQ(without_column(one / "m_seeds.csv", 5), without_column(two / "m_seeds.csv", 5)) << "all but the minutes";
    EXPECT_NE(without_column(two / "m_seeds.csv", 5).find("\n11,"), std::string::npos);
}

// A forked seed that fails (here its model path is a directory, so its model cannot be written):
// train_svo_seeds throws naming that seed's log, writes no chosen model or seeds table, and the
// other seed's finished run stays in seeds/<seed>/.
TEST(SvoTraining, AForkedSeedThatFailsIsNamedAndNoModelIsChosen) {
    const PlatoonData data = smoke_data();
    TrainOptions opt = seed_selection_options();
    opt.verbose = false;
    opt.seed_workers = 2;
    const auto dir = std::filesystem::temp_directory_path() / "l2d_train_seed_fails";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "seeds" / "12" / "m.l2dm" / "occupied");
    try {
        train_svo_seeds(data, opt, {11, 12}, (dir / "m.l2dm").string(), dir.string(), (dir / "m_golden.txt").string(),
                        "test");
        ADD_FAILURE() << "a failed seed was not reported";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find((dir / "seeds" / "12" / "train.log").string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "m.l2dm"));
    EXPECT_FALSE(std::filesystem::exists(dir / "m_seeds.csv"));
    EXPECT_TRUE(std::filesystem::exists(dir / "seeds" / "11" / "m.l2dm")) << "the finished seed's run is kept";
    EXPECT_FALSE(read_whole_file(dir / "seeds" / "12" / "train.log").empty()) << "the failure is in its log";
}

// The seed rule: the lowest validation-ring ratio among the runs that keep the safety filter within
// 1 % of the validation rings' ticks at every phi; only when none does, the lowest of all.
TEST(SvoTraining, SeedChoicePrefersRunsThatDampWithoutTheFilter) {
    const auto run = [](double ratio_pi2, std::vector<double> filtered) {
        TrainSummary r;
        r.val_ring_ratio = {1.0, 1.0, 1.0, 1.0, ratio_pi2};
        r.val_ring_filtered_share = std::move(filtered);
        return r;
    };
    const std::vector<double> idle(5, 0.0), busy = {0.0, 0.0, 0.02, 0.0, 0.0};
    // The lowest ratio (0.5) leans on the filter at one phi: the next lowest wins.
    SeedChoice c = choose_seed({run(0.9, idle), run(0.5, busy), run(0.7, idle)});
    EXPECT_EQ(c.index, 2u);
    EXPECT_TRUE(c.within_filter_limit);
    // Exactly at the limit counts as within it; ties go to the earlier run.
    c = choose_seed({run(0.8, {0.01, 0, 0, 0, 0}), run(0.8, idle)});
    EXPECT_EQ(c.index, 0u);
    EXPECT_TRUE(c.within_filter_limit);
    // None within the limit: the lowest ratio of all, and the choice says so.
    c = choose_seed({run(0.9, busy), run(0.6, busy)});
    EXPECT_EQ(c.index, 1u);
    EXPECT_FALSE(c.within_filter_limit);
    // A run within the limit beats a lower one that is not, wherever it stands.
    c = choose_seed({run(0.3, busy), run(0.95, idle)});
    EXPECT_EQ(c.index, 1u);
    EXPECT_THROW(choose_seed({}), std::invalid_argument);
    EXPECT_THROW(choose_seed({TrainSummary{}}), std::invalid_argument);
}

TEST(SvoTraining, ShortSmokeRunLowersTheLossAndWritesALoadableModel) {
    const PlatoonData data = smoke_data();
    TrainOptions opt = smoke_options(4, 8);
    opt.early_stop_patience = 100;
    const auto dir = std::filesystem::temp_directory_path() / "l2d_train_smoke";
    std::filesystem::create_directories(dir);
    const std::string model = (dir / "smoke.l2dm").string();
    const TrainSummary s = train_svo(data, opt, model, dir.string(), (dir / "smoke_golden.txt").string(), "test");
    EXPECT_EQ(s.epochs_run, 4);
    ASSERT_EQ(s.train_pred_per_epoch.size(), 4u);
    EXPECT_LT(s.train_pred_per_epoch.back(), 0.9 * s.train_pred_per_epoch.front());
    EXPECT_TRUE(std::isfinite(s.final_objective));
    EXPECT_NO_THROW(LstmNetwork::load(model));
    EXPECT_TRUE(std::filesystem::exists(dir / "smoke_report.md"));
    EXPECT_TRUE(std::filesystem::exists(dir / "smoke_epochs.csv"));
}

}  // namespace
}  // namespace l2d::train

namespace l2d::train {
namespace {

// --follower-idm: follower k of the rollout takes row v<k+3> (else '*'); the labels and the
// human-AV baseline keep --human-idm's '*' row; a row for no follower is refused naming the file.
TEST(TrainingData, FollowerFileSetsEachRolloutFollowerAndLeavesTheLabels) {
    const std::string src = L2D_SOURCE_DIR;
    const auto dir = std::filesystem::temp_directory_path() / "l2d_follower_idm";
    std::filesystem::create_directories(dir);
    const std::string file = (dir / "followers.csv").string();
    {
        std::ofstream f(file);
        f << "# test\nvehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,35,2,2,3,1.5,4\nv4,36,1,1.5,2,1,4\n";
    }
    TrainingDataSpec spec;
    spec.openacc_files = {src + "/data/openacc-zalazone/handling_part22.csv"};
    spec.circles_split_csv = "";
    spec.followers = 3;
    spec.human_idm_path = src + "/data/idm_params/circles_i24.csv";
    const PlatoonData plain = load_training_data(spec);
    spec.follower_idm_path = file;
    const PlatoonData d = load_training_data(spec);
    ASSERT_EQ(d.follower_idm.size(), 3u);
    EXPECT_DOUBLE_EQ(d.follower_idm[0].v0_mps, 35.0);
    EXPECT_DOUBLE_EQ(d.follower_idm[1].v0_mps, 36.0);
    EXPECT_DOUBLE_EQ(d.follower_idm[1].a_max_mps2, 1.0);
    EXPECT_DOUBLE_EQ(d.follower_idm[2].v0_mps, 35.0);
    EXPECT_DOUBLE_EQ(d.label_idm.v0_mps, plain.label_idm.v0_mps);
    EXPECT_DOUBLE_EQ(d.label_idm.tau_s, plain.label_idm.tau_s);
    EXPECT_NE(d.follower_source.find("v4"), std::string::npos) << d.follower_source;
    {
        std::ofstream f(file, std::ios::app);
        f << "v9,36,1,1.5,2,1,4\n";
    }
    try {
        (void)load_training_data(spec);
        ADD_FAILURE() << "a row for vehicle v9 of a 3-follower rollout was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("v9"), std::string::npos) << e.what();
    }
}

// --follower-idm with a population (driver rows d1..dN, data/idm_params/circles_i24_drivers.csv):
// follower k takes driver k mod N unless it has a row of its own, as in the platoon scenario.
TEST(TrainingData, FollowerFileWithDriverRowsGivesFollowerKDriverKModN) {
    const auto dir = std::filesystem::temp_directory_path() / "l2d_follower_drivers";
    std::filesystem::create_directories(dir);
    const std::string file = (dir / "drivers.csv").string();
    {
        std::ofstream f(file);
        f << "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,35,2,2,3,1.5,4\nd1,31,1,1.5,2,1,4\n"
             "d2,32,1,1.5,2,1,4\nv5,36,1,1.5,2,1,4\n";
    }
    TrainingDataSpec spec;
    spec.openacc_files = {std::string(L2D_SOURCE_DIR) + "/data/openacc-zalazone/handling_part22.csv"};
    spec.circles_split_csv = "";
    spec.followers = 4;
    spec.follower_idm_path = file;
    const PlatoonData d = load_training_data(spec);
    ASSERT_EQ(d.follower_idm.size(), 4u);
    const double expect_v0[] = {31, 32, 36, 32};  // v3 = d1, v4 = d2, v5 its own row, v6 = d2 (k = 3)
    for (std::size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(d.follower_idm[k].v0_mps, expect_v0[k]) << k;
    EXPECT_NE(d.follower_source.find("rows d1, d2, v5, d2"), std::string::npos) << d.follower_source;
    spec.human_idm_path = file;  // driver rows are for the followers, not the labels
    try {
        (void)load_training_data(spec);
        ADD_FAILURE() << "--human-idm with driver rows was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("drivers.csv:3: --human-idm takes the '*' row only"), std::string::npos)
            << e.what();
    }
}

// Issue 11 point 1: the I-24 drives enter training split by drive (split.csv), and together with
// OpenACC they cover 0-36 m/s.
TEST(TrainingData, CirclesDrivesAreSplitByDriveAndCoverFreewaySpeeds) {
    const std::string src = L2D_SOURCE_DIR;
    TrainingDataSpec spec;
    spec.circles_split_csv = src + "/data/circles-i24-train/split.csv";
    const PlatoonData data = load_training_data(spec);
    ASSERT_FALSE(data.train.empty());
    ASSERT_FALSE(data.validation.empty());
    ASSERT_FALSE(data.test.empty());
    const auto files_of = [](const std::vector<PlatoonRun>& runs) {
        std::set<std::string> out;
        for (const auto& r : runs) out.insert(r.source.substr(0, r.source.find(' ')));
        return out;
    };
    const auto tr = files_of(data.train), va = files_of(data.validation), te = files_of(data.test);
    for (const auto& f : te) {
        EXPECT_EQ(tr.count(f), 0u) << f;
        EXPECT_EQ(va.count(f), 0u) << f;
    }
    for (const auto& f : va) EXPECT_EQ(tr.count(f), 0u) << f;
    double v_max = 0.0, v_min = 1e9;
    for (const auto& r : data.train)
        for (double v : r.av_speed_mps) v_max = std::max(v_max, v), v_min = std::min(v_min, v);
    EXPECT_GT(v_max, 33.0);  // km/h converted: freeway speeds, not 120 "m/s"
    EXPECT_LT(v_max, 40.0);
    EXPECT_LT(v_min, 1.0);   // and stop-and-go down to a standstill
}

}  // namespace
}  // namespace l2d::train

namespace l2d::train {
namespace {

// Model selection (svo_trainer.h): an epoch within --select-max-lag beats any that lags more, then
// holding trends beats not holding them, then the lower validation objective wins; with the option
// off every epoch is lag_ok and the order is the one g1 was selected by.
TEST(ModelSelection, LagThenTrendsThenObjective) {
    const EpochStanding none{false, false, std::numeric_limits<double>::infinity()};  // before epoch 1
    EXPECT_TRUE(better_epoch({false, false, 50.0}, none));
    EXPECT_TRUE(better_epoch({true, false, 50.0}, {false, true, 1.0})) << "a lagging epoch never beats a non-lagging one";
    EXPECT_FALSE(better_epoch({false, true, 1.0}, {true, false, 50.0}));
    EXPECT_TRUE(better_epoch({true, true, 9.0}, {true, false, 1.0}));
    EXPECT_FALSE(better_epoch({true, false, 1.0}, {true, true, 9.0}));
    EXPECT_TRUE(better_epoch({true, true, 4.0}, {true, true, 5.0}));
    EXPECT_FALSE(better_epoch({true, true, 5.0}, {true, true, 5.0 + 5e-7})) << "ties within 1e-6 keep the earlier epoch";
}

}  // namespace
}  // namespace l2d::train
