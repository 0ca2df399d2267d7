#include "tools/train/svo_trainer.h"

#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/error.h"
#include "common/format.h"
#include "common/signals.h"
#include "tools/sweep/process_pool.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <sstream>

namespace l2d::train {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kWeightFloor = 1e-2;
const std::vector<double> kReportPhis = {0.0, kPi / 6, kPi / 4, kPi / 3, kPi / 2};
const std::vector<double> kGridPhis = kReportPhis;
const char* const kReportPhiNames[] = {"0", "pi/6", "pi/4", "pi/3", "pi/2"};
/// Rows of a training batch: the lanes' own phi (< 0), then phi = 0, pi/4, pi/2 for L_trend.
const std::vector<double> kTrainGroups = {-1.0, 0.0, kPi / 4, kPi / 2};
/// Ring lanes: vehicle length [m] (the ring scenarios') and the initial position perturbation
/// (+- m, the ring benchmark's).
constexpr double kRingVehicleLengthM = 5.0, kRingPerturbM = 0.5;
/// The lagging threshold: gap > 3 s v + 20 m.
constexpr double kLagTimeGapS = 3.0, kLagGapM = 20.0;

/// Runs cut into pieces of P ticks (P + 1 leader samples), as tensors.
struct Pieces {
    torch::Tensor x;           ///< [N, P, 10] normalised features of the human's states (phi columns replaced later)
    torch::Tensor target;      ///< [N, P] the human's acceleration [m/s^2]
    torch::Tensor av_speed;    ///< [N, P] [m/s]
    torch::Tensor av_gap;      ///< [N, P] the human's gap [m]
    torch::Tensor lead_speed;  ///< [N, P + 1] [m/s]
    std::int64_t n = 0;
};

/// The input transform: raw features (reference IDM of feature 9) and their normalisation.
struct Norm {
    IdmParams feature_idm;
    std::vector<float> mean, std_dev;
    torch::Tensor mean_t, inv_t;  ///< [10]
};

std::vector<float> raw_features(const PlatoonRun& r, std::size_t i, const IdmParams& feature_idm) {
    Observation obs{r.av_gap_m[i], r.av_speed_mps[i], r.lead_speed_mps[i]};
    std::vector<float> f(kLstmInputs);
    lstm_features(obs, 0.0, feature_idm, f.data());
    return f;
}

/// Moments over the training runs (which span 0-36 m/s with the I-24 drives); phi's columns take
/// the exact moments of phi uniform on [0, pi/2].
Norm make_norm(const std::vector<PlatoonRun>& runs, const IdmParams& feature_idm) {
    std::vector<double> sum(kLstmInputs, 0.0), sq(kLstmInputs, 0.0);
    double n = 0;
    for (const auto& r : runs)
        for (std::size_t i = 0; i < r.size(); ++i) {
            const auto f = raw_features(r, i, feature_idm);
            for (int k = 0; k < kLstmInputs; ++k) {
                sum[k] += f[k];
                sq[k] += static_cast<double>(f[k]) * f[k];
            }
            n += 1;
        }
    Norm norm;
    norm.feature_idm = feature_idm;
    for (int k = 0; k < kLstmInputs; ++k) {
        const double m = sum[k] / n;
        norm.mean.push_back(static_cast<float>(m));
        norm.std_dev.push_back(static_cast<float>(std::sqrt(std::max(sq[k] / n - m * m, 1e-6))));
    }
    const double h = kPi / 2;
    norm.mean[3] = static_cast<float>(h / 2);
    norm.std_dev[3] = static_cast<float>(h / std::sqrt(12.0));
    norm.mean[4] = norm.mean[5] = static_cast<float>(2.0 / kPi);
    norm.std_dev[4] = norm.std_dev[5] = static_cast<float>(std::sqrt(0.5 - 4.0 / (kPi * kPi)));
    norm.mean_t = torch::tensor(norm.mean);
    std::vector<float> inv;
    for (float s : norm.std_dev) inv.push_back(1.0f / s);
    norm.inv_t = torch::tensor(inv);
    return norm;
}

Pieces make_pieces(const std::vector<PlatoonRun>& runs, int P, std::size_t max_pieces, const Norm& norm,
                   int stride = 0) {
    const std::size_t step = stride > 0 ? static_cast<std::size_t>(stride) : static_cast<std::size_t>(P);
    std::vector<float> x, target, av_speed, av_gap, lead_speed;
    std::int64_t n = 0;
    for (const auto& r : runs) {
        for (std::size_t b = 0; b + P + 1 <= r.size(); b += step) {
            if (max_pieces && static_cast<std::size_t>(n) >= max_pieces) break;
            for (std::size_t i = b; i < b + P; ++i) {
                const auto f = raw_features(r, i, norm.feature_idm);
                for (int k = 0; k < kLstmInputs; ++k) x.push_back((f[k] - norm.mean[k]) * (1.0f / norm.std_dev[k]));
                target.push_back(static_cast<float>(r.av_accel_mps2[i]));
                av_speed.push_back(static_cast<float>(r.av_speed_mps[i]));
                av_gap.push_back(static_cast<float>(r.av_gap_m[i]));
            }
            for (std::size_t i = b; i <= b + P; ++i) lead_speed.push_back(static_cast<float>(r.lead_speed_mps[i]));
            ++n;
        }
    }
    Pieces p;
    p.n = n;
    if (n == 0) return p;
    p.x = torch::tensor(x).reshape({n, P, kLstmInputs});
    p.target = torch::tensor(target).reshape({n, P});
    p.av_speed = torch::tensor(av_speed).reshape({n, P});
    p.av_gap = torch::tensor(av_gap).reshape({n, P});
    p.lead_speed = torch::tensor(lead_speed).reshape({n, P + 1});
    return p;
}

/// Replaces the phi columns (3, 4, 5) of normalised inputs x [B, T, 10] by phi [B].
torch::Tensor with_phi(const torch::Tensor& x, const torch::Tensor& phi, const Norm& norm) {
    const auto B = x.size(0), T = x.size(1);
    auto cols = phi_feature_columns(phi);
    cols = (cols - norm.mean_t.narrow(0, 3, 3)) * norm.inv_t.narrow(0, 3, 3);
    return torch::cat({x.narrow(2, 0, 3), cols.unsqueeze(1).expand({B, T, 3}), x.narrow(2, 6, 4)}, 2);
}

struct LossWeights {
    double pred = 1, svo = 1, smooth = 1, trend = 1, gap = 1, ring = 1;
};

/// Reference values of the utilities: the human-AV baseline (svo_trainer.h).
struct UtilityRefs {
    double self = 1, coll = 1, energy = 1, variance = 1;
};

/// The weights of the social term's parts next to U_coll/ref (TrainOptions social_energy, social_variance).
struct SocialWeights {
    double energy = 0, variance = 0;
};

SocialWeights social_weights(const TrainOptions& o) { return {o.social_energy, o.social_variance}; }

/// Sums over a pass; per-group entries are raw (unnormalised) sums.
struct Accum {
    double total = 0, pred = 0, svo = 0, smooth = 0, trend = 0, gap = 0, rounds = 0;
    double ring_svo = 0;  ///< L_svo,ring summed over rounds (0 without ring rows)
    std::vector<double> sq_err, ticks, u_self, u_coll, e_f, v_f, lanes, f_speed_std, gap_sum, gap_min, filtered, lagging,
        band_out;
    explicit Accum(std::size_t groups)
        : sq_err(groups), ticks(groups), u_self(groups), u_coll(groups), e_f(groups), v_f(groups), lanes(groups),
          f_speed_std(groups), gap_sum(groups), gap_min(groups, std::numeric_limits<double>::infinity()),
          filtered(groups), lagging(groups), band_out(groups) {}
    double social(std::size_t g, const UtilityRefs& r, const SocialWeights& w) const {
        return (u_coll[g] / r.coll + w.energy * e_f[g] / r.energy + w.variance * v_f[g] / r.variance) / lanes[g];
    }
};

/// The ring lanes' starts (ring_start) and their human-AV references.
struct RingSet {
    RolloutStart start;
    std::int64_t n = 0;
    UtilityRefs refs;           ///< self, energy, variance of the human AV (coll unused)
    double human_std_mps = 0;   ///< humans' speed std with the human AV (mean over humans and starts)
};

/// The ring rows of one round: which starts, at which phi.
struct RingBatch {
    const RingSet* set = nullptr;
    std::vector<std::int64_t> rows;
    std::vector<float> phi;
};

struct Context {
    SvoNet net{nullptr};
    const Norm* norm = nullptr;
    const IdmTensors* followers = nullptr;
    std::vector<IdmParams> follower_params;
    IdmParams label_idm;
    double dt_s = 0;
    UtilityRefs refs;
    TrainOptions opt;
    std::unique_ptr<IdmTensors> ring_humans;  ///< set when opt.ring_weight > 0
    const RingSet* ring_train = nullptr;      ///< the training rings (null when off)
};

/// The utilities of one rollout, per row [R].
struct Utilities {
    torch::Tensor u_self, u_coll, e_f;
    torch::Tensor v_f;  ///< the followers' speed variance over the piece [m^2/s^2], mean over followers
};

Utilities utilities_of(const RolloutResult& ro, const IdmTensors& followers) {
    return {0.5 * ro.av_accel.pow(2).mean(1), 0.5 * (ro.f_speed_mps - followers.v0_mps).pow(2).mean({1, 2}),
            0.5 * ro.f_accel.pow(2).mean({1, 2}), ro.f_speed_mps.var(1, false).mean(1)};
}

/// Closed-loop start of the lanes' rows: the human's measured gap and speed at the piece start, and
/// in training a share of the lanes perturbed (the same lane alike in every phi group).
RolloutStart start_of(const Context& ctx, const Pieces& p, const torch::Tensor& idx, std::int64_t G, bool train) {
    auto gap = p.av_gap.index_select(0, idx).select(1, 0).clone();
    auto speed = p.av_speed.index_select(0, idx).select(1, 0).clone();
    if (train && ctx.opt.start_perturb_share > 0) {
        const auto L = idx.size(0);
        const auto pick = (torch::rand({L}) < ctx.opt.start_perturb_share).to(torch::kFloat);
        gap = gap * (1.0 + pick * (torch::exp(-0.7 + 1.7 * torch::rand({L})) - 1.0));
        speed = speed * (1.0 + pick * (torch::rand({L}) - 1.0));
    }
    return follower_start(gap.clamp_min(1.0).repeat({G}), speed.repeat({G}), ctx.follower_params);
}

/// 1 where the safety filter cut the rollout's command (by more than 1e-6 m/s^2), else 0; [R, T], detached.
torch::Tensor filter_cut(const RolloutResult& ro) {
    return (ro.av_accel.detach() < ro.net_accel.detach() - 1e-6).to(torch::kFloat);
}

/// Per-group statistics of a round into acc.
void accumulate(Accum& acc, std::int64_t G, std::int64_t L, const torch::Tensor& err2, const Utilities& u,
                const RolloutResult& ro) {
    const auto T = ro.av_accel.size(1);
    const auto by_group = [&](const torch::Tensor& t) { return t.detach().reshape({G, -1}); };
    const auto err_g = by_group(err2).sum(1);
    const auto us = by_group(u.u_self).sum(1), uc = by_group(u.u_coll).sum(1), ef = by_group(u.e_f).sum(1);
    const auto vf = by_group(u.v_f).sum(1);
    const auto f_std = by_group(ro.f_speed_mps.detach().std(1, false).mean(1)).sum(1);
    const auto gap = by_group(ro.av_gap_m), speed = by_group(ro.av_speed_mps);
    const auto filtered = by_group(filter_cut(ro)).sum(1);
    const auto lag = (gap > kLagGapM + kLagTimeGapS * speed).to(torch::kFloat).sum(1);
    for (std::int64_t g = 0; g < G; ++g) {
        acc.sq_err[g] += err_g[g].item<double>();
        acc.ticks[g] += static_cast<double>(L * T);
        acc.u_self[g] += us[g].item<double>();
        acc.u_coll[g] += uc[g].item<double>();
        acc.e_f[g] += ef[g].item<double>();
        acc.v_f[g] += vf[g].item<double>();
        acc.lanes[g] += static_cast<double>(L);
        acc.f_speed_std[g] += f_std[g].item<double>();
        acc.gap_sum[g] += gap[g].sum().item<double>();
        acc.gap_min[g] = std::min(acc.gap_min[g], gap[g].min().item<double>());
        acc.filtered[g] += filtered[g].item<double>();
        acc.lagging[g] += lag[g].item<double>();
    }
}

/// L_trend on log lane means at groups 1..3 (phi = 0, pi/4, pi/2).
torch::Tensor trend_loss(const torch::Tensor& us, const torch::Tensor& soc, std::int64_t L, const TrainOptions& o) {
    const auto gm = [&](const torch::Tensor& u, int g) { return torch::log(u.narrow(0, g * L, L).mean() + 1e-9); };
    const auto s0 = gm(us, 1), s4 = gm(us, 2), s2 = gm(us, 3);
    const auto c0 = gm(soc, 1), c4 = gm(soc, 2), c2 = gm(soc, 3);
    const double ms = o.trend_margin_self, mc = o.trend_margin_social;
    return torch::relu(s0 - s4 + ms) + torch::relu(s4 - s2 + ms) + torch::relu(s0 - s2 + ms) + torch::relu(c4 - c0 + mc) +
           torch::relu(c2 - c4 + mc) + torch::relu(c2 - c0 + mc);
}

/// L_gap of a rollout: the distance outside the gap band (after a recovery allowance), the part of
/// the command the safety filter cut, and (closing_decel_mps2 > 0) the braking needed to stop
/// closing in beyond that limit.
torch::Tensor gap_loss(const Context& ctx, const RolloutResult& ro) {
    const auto T = ro.av_accel.size(1);
    // The band counts after a recovery allowance (a lane may start far outside it: exploration,
    // or a measured start behind a distant radar target).
    const auto warm = std::min<std::int64_t>(T / 4, std::llround(ctx.opt.gap_band_recovery_s / ctx.dt_s));
    return gap_band_penalty_t(ro.av_gap_m.narrow(1, warm, T - warm), ro.av_speed_mps.narrow(1, warm, T - warm),
                              ctx.opt.gap_band)
               .mean() +
           (ro.net_accel - ro.av_accel).pow(2).mean() +
           (ctx.opt.closing_decel_mps2 > 0
                ? torch::relu(closing_decel_t(ro.av_gap_m, ro.av_speed_mps, ro.lead_speed_mps, 2.0) -
                              ctx.opt.closing_decel_mps2)
                      .pow(2)
                      .mean()
                : torch::zeros({}));
}

RolloutStart select_rows(const RolloutStart& st, const torch::Tensor& idx) {
    return {st.av_gap_m.index_select(0, idx), st.av_speed_mps.index_select(0, idx), st.f_gap_m.index_select(0, idx),
            st.f_speed_mps.index_select(0, idx)};
}

/// The ring terms of one batch (svo_trainer.h "ring"): L_svo,ring per row [R], L_gap,ring and
/// L_smooth,ring (scalars), and the humans' speed std per row [R] [m/s] (detached).
struct RingTerms {
    torch::Tensor svo_rows, gap, smooth, humans_std;  ///< svo_rows [R]: L_svo,ring of each row
    torch::Tensor filtered_share;  ///< [R] share of the row's ticks where the filter cut the command (evaluation only)
};

RingTerms ring_terms(Context& ctx, const RingBatch& rb, bool train) {
    const auto idx = torch::tensor(rb.rows, torch::kLong);
    const auto phi = torch::tensor(rb.phi);
    RolloutPolicy pol{&ctx.net, phi, ctx.norm->mean_t, ctx.norm->inv_t, ctx.norm->feature_idm, ctx.opt.envelope,
                      train ? ctx.opt.input_noise_std : 0.0};
    const auto R = idx.size(0);
    auto h = torch::zeros({R, kLstmHidden}), c = torch::zeros({R, kLstmHidden});
    const auto ro = ring_rollout(pol, select_rows(rb.set->start, idx), ctx.opt.piece_ticks, *ctx.ring_humans,
                                 ctx.opt.ring_human, ctx.opt.filter, ctx.dt_s, h, c);
    const auto& r = rb.set->refs;
    const auto us = 0.5 * ro.av_accel.pow(2).mean(1) / r.self;
    const auto soc = ctx.opt.social_energy * 0.5 * ro.f_accel.pow(2).mean({1, 2}) / r.energy +
                     ctx.opt.social_variance * ro.f_speed_mps.var(1, false).mean(1) / r.variance;
    const auto T = ro.av_accel.size(1);
    const auto jerk = (ro.av_accel.narrow(1, 1, T - 1) - ro.av_accel.narrow(1, 0, T - 1)) / ctx.dt_s;
    RingTerms out{torch::cos(phi) * us + torch::sin(phi) * soc, gap_loss(ctx, ro), jerk.pow(2).mean(),
                  ro.f_speed_mps.detach().std(1, false).mean(1), torch::Tensor()};
    if (!train) out.filtered_share = filter_cut(ro).mean(1);
    return out;
}

/// The ring's share of a round's loss (TrainOptions ring_weight).
torch::Tensor ring_loss(const Context& ctx, const RingTerms& rt, const LossWeights& w) {
    return ctx.opt.ring_weight * (ctx.opt.beta * w.ring * rt.svo_rows.mean() + ctx.opt.gamma * w.smooth * rt.smooth +
                                  ctx.opt.delta * w.gap * rt.gap);
}

/// One round: `lanes` pieces through both passes. group_phi[g] < 0 means the lane's own phi
/// (lane_phi). with_trend: groups 1..3 are phi = 0, pi/4, pi/2. optimizer != nullptr: training
/// (noise, dropout, exploration starts, an update). record_accel: the open-loop accelerations.
void run_round(Context& ctx, const Pieces& pieces, const std::vector<std::int64_t>& lanes,
               const std::vector<float>& lane_phi, const std::vector<double>& group_phi, bool with_trend,
               const LossWeights& w, torch::optim::Optimizer* optimizer, Accum& acc,
               std::vector<std::vector<float>>* record_accel = nullptr, const RingBatch* ring = nullptr) {
    const auto L = static_cast<std::int64_t>(lanes.size());
    const auto G = static_cast<std::int64_t>(group_phi.size());
    const auto idx = torch::tensor(lanes, torch::kLong);
    const bool train = optimizer != nullptr;
    std::vector<torch::Tensor> phis;
    for (double g : group_phi) phis.push_back(g < 0 ? torch::tensor(lane_phi) : torch::full({L}, static_cast<float>(g)));
    const auto phi_all = torch::cat(phis);
    ctx.net->train(train);
    // Open loop: the human's states.
    const auto x_l = pieces.x.index_select(0, idx);
    std::vector<torch::Tensor> xs;
    for (std::int64_t g = 0; g < G; ++g) xs.push_back(with_phi(x_l, phis[g], *ctx.norm));
    auto x = torch::cat(xs);
    if (train) x = x + ctx.opt.input_noise_std * torch::randn_like(x);
    auto h = torch::zeros({1, L * G, kLstmHidden}), c = torch::zeros({1, L * G, kLstmHidden});
    const auto a_open = envelope_accel(ctx.net->forward(x, h, c), phi_all, ctx.opt.envelope);
    const auto err2 = (a_open - pieces.target.index_select(0, idx).repeat({G, 1})).pow(2);
    // Closed loop: the AV and its followers.
    RolloutPolicy pol{&ctx.net, phi_all, ctx.norm->mean_t, ctx.norm->inv_t, ctx.norm->feature_idm, ctx.opt.envelope,
                      train ? ctx.opt.input_noise_std : 0.0};
    auto h2 = torch::zeros({L * G, kLstmHidden}), c2 = torch::zeros({L * G, kLstmHidden});
    const auto ro = platoon_rollout(pol, start_of(ctx, pieces, idx, G, train),
                                    pieces.lead_speed.index_select(0, idx).repeat({G, 1}), *ctx.followers, ctx.label_idm,
                                    ctx.opt.filter, ctx.dt_s, h2, c2);
    const double share = ctx.opt.closed_loop_pred_share;
    const auto l_pred = (1.0 - share) * err2.mean() + share * (ro.net_accel - ro.label_accel).pow(2).mean();
    const Utilities u = utilities_of(ro, *ctx.followers);
    const auto us = u.u_self / ctx.refs.self;
    const auto soc = u.u_coll / ctx.refs.coll + ctx.opt.social_energy * u.e_f / ctx.refs.energy +
                     ctx.opt.social_variance * u.v_f / ctx.refs.variance;
    const auto l_svo = (torch::cos(phi_all) * us + torch::sin(phi_all) * soc).mean();
    const auto T = ro.av_accel.size(1);
    const auto jerk = (ro.av_accel.narrow(1, 1, T - 1) - ro.av_accel.narrow(1, 0, T - 1)) / ctx.dt_s;
    const auto l_smooth = jerk.pow(2).mean();
    const auto l_gap = gap_loss(ctx, ro);
    const torch::Tensor l_trend = with_trend ? trend_loss(us, soc, L, ctx.opt) : torch::zeros({});
    auto total = ctx.opt.alpha * w.pred * l_pred + ctx.opt.beta * w.svo * l_svo +
                 ctx.opt.gamma * (w.smooth * l_smooth + w.trend * l_trend) + ctx.opt.delta * w.gap * l_gap;
    if (ring) {
        const RingTerms rt = ring_terms(ctx, *ring, train);
        total = total + ring_loss(ctx, rt, w);
        acc.ring_svo += rt.svo_rows.mean().item<double>();
    }
    if (train) {
        optimizer->zero_grad();
        total.backward();
        torch::nn::utils::clip_grad_norm_(ctx.net->parameters(), ctx.opt.grad_clip);
        optimizer->step();
    }
    acc.total += total.item<double>();
    acc.pred += l_pred.item<double>();
    acc.svo += l_svo.item<double>();
    acc.smooth += l_smooth.item<double>();
    acc.trend += l_trend.item<double>();
    acc.gap += l_gap.item<double>();
    acc.rounds += 1;
    accumulate(acc, G, L, err2, u, ro);
    {
        const auto band = (gap_band_penalty_t(ro.av_gap_m, ro.av_speed_mps, ctx.opt.gap_band).detach() > 0)
                              .to(torch::kFloat)
                              .reshape({G, -1})
                              .sum(1);
        for (std::int64_t g = 0; g < G; ++g) acc.band_out[g] += band[g].item<double>();
    }
    if (record_accel) {
        const auto ad = a_open.detach().contiguous();
        for (std::int64_t r = 0; r < L * G; ++r)
            for (std::int64_t t = 0; t < ad.size(1); ++t)
                (*record_accel)[static_cast<std::size_t>(r)].push_back(ad[r][t].item<float>());
    }
}

/// Whether U_self never falls and the social term S never rises over the groups, in order.
struct Trends {
    bool self_up = true, social_down = true;
    bool both() const { return self_up && social_down; }
};
Trends trends_of(const Accum& a, const UtilityRefs& refs, const SocialWeights& sw) {
    Trends t;
    for (std::size_t g = 1; g < a.lanes.size(); ++g) {
        t.self_up = t.self_up && a.u_self[g] / a.lanes[g] >= a.u_self[g - 1] / a.lanes[g - 1];
        t.social_down = t.social_down && a.social(g, refs, sw) <= a.social(g - 1, refs, sw);
    }
    return t;
}

/// Evaluation over all pieces (no updates) at the given groups.
Accum evaluate(Context& ctx, const Pieces& pieces, const std::vector<double>& group_phi, bool with_trend,
               const LossWeights& w) {
    torch::NoGradGuard no_grad;
    Accum acc(group_phi.size());
    for (std::int64_t b = 0; b < pieces.n; b += kBatchLanes) {
        std::vector<std::int64_t> lanes;
        for (std::int64_t i = b; i < std::min(pieces.n, b + kBatchLanes); ++i) lanes.push_back(i);
        run_round(ctx, pieces, lanes, std::vector<float>(lanes.size(), 0.0f), group_phi, with_trend, w, nullptr, acc);
    }
    return acc;
}

/// The ring terms over every start of `set` at each phi of `phis` (no updates): the means of the
/// terms over starts and phis, and per phi the humans' speed std [m/s] (mean over humans and starts).
struct RingEval {
    double svo = 0, gap = 0, smooth = 0;
    std::vector<double> humans_std_mps;
    std::vector<double> filtered_share;  ///< per phi: share of the AV's ticks where the safety filter cut its command
};

RingEval evaluate_ring(Context& ctx, const RingSet& set, const std::vector<double>& phis) {
    torch::NoGradGuard no_grad;
    ctx.net->train(false);
    RingBatch rb;
    rb.set = &set;
    for (double p : phis)
        for (std::int64_t i = 0; i < set.n; ++i) {
            rb.rows.push_back(i);
            rb.phi.push_back(static_cast<float>(p));
        }
    const RingTerms rt = ring_terms(ctx, rb, false);
    RingEval out{rt.svo_rows.mean().item<double>(), rt.gap.item<double>(), rt.smooth.item<double>(), {}, {}};
    const auto P = static_cast<std::int64_t>(phis.size());
    const auto by_phi = rt.humans_std.reshape({P, set.n}).mean(1);
    const auto filtered_by_phi = rt.filtered_share.reshape({P, set.n}).mean(1);
    for (std::int64_t k = 0; k < P; ++k) {
        out.humans_std_mps.push_back(by_phi[k].item<double>());
        out.filtered_share.push_back(filtered_by_phi[k].item<double>());
    }
    return out;
}

/// Ring starts of the given lengths after the warm-up, with the human AV's references over one
/// horizon from them.
std::unique_ptr<RingSet> make_ring_set(const Context& ctx, const std::vector<double>& lengths_m) {
    const TrainOptions& o = ctx.opt;
    auto set = std::make_unique<RingSet>();
    set->start = ring_start(lengths_m, o.ring_vehicles, kRingVehicleLengthM, o.ring_human, kRingPerturbM,
                            std::llround(o.ring_warm_s / ctx.dt_s), o.filter, ctx.dt_s);
    set->n = static_cast<std::int64_t>(lengths_m.size());
    torch::NoGradGuard no_grad;
    torch::Tensor h, c;
    const auto ro = ring_rollout(human_policy(set->n, o.ring_human), set->start, o.piece_ticks, *ctx.ring_humans, o.ring_human, o.filter,
                                 ctx.dt_s, h, c);
    set->refs.self = std::max(0.5 * ro.av_accel.pow(2).mean().item<double>(), 1e-9);
    set->refs.energy = std::max(0.5 * ro.f_accel.pow(2).mean().item<double>(), 1e-9);
    set->refs.variance = std::max(ro.f_speed_mps.var(1, false).mean().item<double>(), 1e-9);
    set->human_std_mps = ro.f_speed_mps.std(1, false).mean().item<double>();
    return set;
}

std::vector<torch::Tensor> snapshot(SvoNet& net) {
    std::vector<torch::Tensor> out;
    for (const auto& p : net->parameters()) out.push_back(p.detach().clone());
    return out;
}

void restore(SvoNet& net, const std::vector<torch::Tensor>& saved) {
    torch::NoGradGuard no_grad;
    auto params = net->parameters();
    for (std::size_t i = 0; i < params.size(); ++i) params[i].copy_(saved[i]);
}

LstmModelData::Tensor to_tensor(const torch::Tensor& t) {
    const auto c = t.detach().to(torch::kFloat).contiguous();
    LstmModelData::Tensor out;
    out.rows = static_cast<int>(c.size(0));
    out.cols = c.dim() > 1 ? static_cast<int>(c.size(1)) : 1;
    out.values.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    return out;
}

/// Step 1: the utilities' references, with the calibrated human model driving the AV.
UtilityRefs human_av_refs(Context& ctx, const Pieces& train) {
    torch::NoGradGuard no_grad;
    double su = 0, sc = 0, se = 0, sv = 0, n = 0;
    for (std::int64_t b = 0; b < train.n; b += kBatchLanes) {
        const auto len = std::min<std::int64_t>(kBatchLanes, train.n - b);
        const auto idx = torch::arange(b, b + len, torch::kLong);
        RolloutPolicy pol;  // net == nullptr: the human model drives
        pol.phi = torch::zeros({len});
        pol.env = ctx.opt.envelope;
        torch::Tensor h, c;
        const auto ro = platoon_rollout(pol, start_of(ctx, train, idx, 1, false), train.lead_speed.index_select(0, idx),
                                        *ctx.followers, ctx.label_idm, ctx.opt.filter, ctx.dt_s, h, c);
        const Utilities u = utilities_of(ro, *ctx.followers);
        su += u.u_self.sum().item<double>();
        sc += u.u_coll.sum().item<double>();
        se += u.e_f.sum().item<double>();
        sv += u.v_f.sum().item<double>();
        n += static_cast<double>(len);
    }
    return {std::max(su / n, 1e-9), std::max(sc / n, 1e-9), std::max(se / n, 1e-9), std::max(sv / n, 1e-9)};
}

/// Step 2: the loss weights' floors and the epoch-1 (and validation) weights.
struct WeightScheme {
    LossWeights floors;
    LossWeights fixed;
    LossWeights from(const Accum& a) const {
        const double n = std::max(a.rounds, 1.0);
        return {1.0 / std::max(a.pred / n, floors.pred), 1.0 / std::max(a.svo / n, floors.svo),
                1.0 / std::max(a.smooth / n, floors.smooth), 1.0 / std::max(a.trend / n, floors.trend),
                1.0 / std::max(a.gap / n, floors.gap), 1.0 / std::max(a.ring_svo / n, floors.ring)};
    }
};

WeightScheme calibrate_loss_weights(Context& ctx, const Pieces& train) {
    const Accum initial = evaluate(ctx, train, kTrainGroups, true, LossWeights{});
    const double n = initial.rounds;
    WeightScheme ws;
    ws.floors.pred = std::max(kWeightFloor, 0.1 * initial.pred / n);
    ws.floors.svo = std::max(kWeightFloor, 0.1 * initial.svo / n);
    // Jerk is judged at the human's scale: the untrained network's output is nearly constant, so
    // 10 % of its initial jerk would make smoothness outweigh imitation.
    const auto P = train.target.size(1);
    const auto human_jerk = (train.target.narrow(1, 1, P - 1) - train.target.narrow(1, 0, P - 1)) / ctx.dt_s;
    ws.floors.smooth = std::max({kWeightFloor, 0.1 * initial.smooth / n, human_jerk.pow(2).mean().item<double>()});
    ws.floors.trend = std::max(kWeightFloor, 0.1 * initial.trend / n);
    ws.floors.gap = std::max(kWeightFloor, 0.1 * initial.gap / n);
    ws.floors.ring = kWeightFloor;
    ws.fixed = ws.from(initial);
    if (ctx.ring_train) {
        const double ring0 = evaluate_ring(ctx, *ctx.ring_train, kReportPhis).svo;
        ws.floors.ring = std::max(kWeightFloor, 0.1 * ring0);
        ws.fixed.ring = 1.0 / std::max(ring0, ws.floors.ring);
    }
    return ws;
}

/// Per-epoch record (CSV row and the log line).
struct EpochRecord {
    int epoch = 0;
    double lr = 0, val_objective = 0, val_rmse = 0, seconds = 0;
    bool val_trends = false;
    Accum train{kTrainGroups.size()};
    Accum val_grid{kReportPhis.size()};
    LossWeights w;
    /// Validation rings at the report grid (ring lanes on), humans' speed std with a human AV.
    std::optional<RingEval> val_ring;
    double ring_human_std_mps = 0;
    double ring_ratio(std::size_t g) const { return val_ring->humans_std_mps[g] / ring_human_std_mps; }
};

const char* const kEpochCsvHeader =
    "epoch,lr,train_total,train_pred,train_svo,train_smooth,train_trend,train_gap,w_pred,w_svo,w_smooth,w_trend,w_gap,"
    "val_objective,val_rmse_mps2,val_trends_hold,"
    "val_u_self_0,val_u_self_pi6,val_u_self_pi4,val_u_self_pi3,val_u_self_pi2,"
    "val_social_0,val_social_pi6,val_social_pi4,val_social_pi3,val_social_pi2,"
    "val_lag_share_0,val_lag_share_pi2,train_ring_svo,val_ring_std_ratio_0,val_ring_std_ratio_pi2,seconds\n";

std::string epoch_csv_row(const EpochRecord& e, const UtilityRefs& refs, const SocialWeights& ew) {
    std::ostringstream csv;
    const Accum& a = e.train;
    const double n = a.rounds;
    csv << e.epoch << ',' << format_significant(e.lr, 6) << ',' << format_significant(a.total / n, 6) << ','
        << format_significant(a.pred / n, 6) << ',' << format_significant(a.svo / n, 6) << ','
        << format_significant(a.smooth / n, 6) << ',' << format_significant(a.trend / n, 6) << ','
        << format_significant(a.gap / n, 6) << ',' << format_significant(e.w.pred, 6) << ','
        << format_significant(e.w.svo, 6) << ',' << format_significant(e.w.smooth, 6) << ','
        << format_significant(e.w.trend, 6) << ',' << format_significant(e.w.gap, 6) << ','
        << format_significant(e.val_objective, 6) << ',' << format_significant(e.val_rmse, 6) << ','
        << (e.val_trends ? 1 : 0) << ',';
    const Accum& v = e.val_grid;
    for (std::size_t g = 0; g < kReportPhis.size(); ++g) csv << format_significant(v.u_self[g] / v.lanes[g], 6) << ',';
    for (std::size_t g = 0; g < kReportPhis.size(); ++g) csv << format_significant(v.social(g, refs, ew), 6) << ',';
    csv << format_significant(v.lagging[0] / v.ticks[0], 6) << ',' << format_significant(v.lagging[4] / v.ticks[4], 6)
        << ',';
    if (e.val_ring)
        csv << format_significant(a.ring_svo / n, 6) << ',' << format_significant(e.ring_ratio(0), 6) << ','
            << format_significant(e.ring_ratio(4), 6);
    else csv << ",,";
    csv << ',' << format_fixed(e.seconds, 1) << '\n';
    return csv.str();
}

void log_epoch(const EpochRecord& e, const UtilityRefs& refs, const SocialWeights& ew) {
    const Accum& a = e.train;
    const double n = a.rounds;
    std::cerr << "epoch " << e.epoch << " lr " << e.lr << " train " << a.total / n << " pred " << a.pred / n << " svo "
              << a.svo / n << " smooth " << a.smooth / n << " trend " << a.trend / n << " gap " << a.gap / n
              << " val " << e.val_objective << " val_rmse " << e.val_rmse << " val_trends "
              << (e.val_trends ? "hold" : "fail") << " (U_self";
    for (std::size_t g = 0; g < kReportPhis.size(); ++g) std::cerr << ' ' << e.val_grid.u_self[g] / e.val_grid.lanes[g];
    std::cerr << "; S";
    for (std::size_t g = 0; g < kReportPhis.size(); ++g) std::cerr << ' ' << e.val_grid.social(g, refs, ew);
    std::cerr << "; lag " << e.val_grid.lagging[0] / e.val_grid.ticks[0] << ' '
              << e.val_grid.lagging[4] / e.val_grid.ticks[4] << ")";
    if (e.val_ring)
        std::cerr << " ring " << a.ring_svo / n << " (humans' std / human AV's: " << e.ring_ratio(0) << " at 0, "
                  << e.ring_ratio(4) << " at pi/2)";
    std::cerr << " t " << e.seconds << " s\n";
}

/// Step 3: one training epoch over shuffled pieces, each lane at a seeded phi.
Accum train_epoch(Context& ctx, const Pieces& train, const LossWeights& w, torch::optim::Optimizer& optimizer,
                  std::mt19937_64& rng, bool with_ring) {
    std::vector<std::int64_t> order(static_cast<std::size_t>(train.n));
    for (std::int64_t i = 0; i < train.n; ++i) order[static_cast<std::size_t>(i)] = i;
    std::shuffle(order.begin(), order.end(), rng);
    std::uniform_real_distribution<double> uni(0.0, kPi / 2);
    const std::int64_t rounds = (train.n + kBatchLanes - 1) / kBatchLanes;
    Accum acc(kTrainGroups.size());
    for (std::int64_t r = 0; r < rounds; ++r) {
        std::vector<std::int64_t> lanes;
        std::vector<float> lane_phi;
        for (int k = 0; k < kBatchLanes; ++k) {
            lanes.push_back(order[static_cast<std::size_t>((r * kBatchLanes + k) % train.n)]);
            const bool grid = (rng() & 1) == 0;
            lane_phi.push_back(static_cast<float>(grid ? kGridPhis[rng() % kGridPhis.size()] : uni(rng)));
        }
        RingBatch ring;
        if (with_ring) {
            ring.set = ctx.ring_train;
            for (int k = 0; k < ctx.opt.ring_lanes; ++k) {
                ring.rows.push_back(static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(ctx.ring_train->n)));
                ring.phi.push_back(lane_phi[static_cast<std::size_t>(k) % lane_phi.size()]);
            }
        }
        const auto t0 = std::chrono::steady_clock::now();
        run_round(ctx, train, lanes, lane_phi, kTrainGroups, true, w, &optimizer, acc, nullptr,
                  with_ring ? &ring : nullptr);
        if (ctx.opt.verbose)
            std::cerr << "  round " << r + 1 << "/" << rounds << " "
                      << format_fixed(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1)
                      << " s\n";
    }
    return acc;
}

}  // namespace

bool better_epoch(const EpochStanding& e, const EpochStanding& best) {
    if (e.lag_ok != best.lag_ok) return e.lag_ok;
    if (e.trends_ok != best.trends_ok) return e.trends_ok;
    return e.objective < best.objective - 1e-6;
}

bool PlateauSchedule::after_epoch(bool improved) {
    if (improved) {
        since_best = since_lr = 0;
        return false;
    }
    ++since_best;
    if (++since_lr <= lr_patience || lr <= min_lr) return false;
    lr = std::max(lr * factor, min_lr);
    since_lr = 0;
    return true;
}

bool PlateauSchedule::restart() {
    since_best = since_lr = 0;
    const bool changed = lr != initial_lr;
    lr = initial_lr;
    return changed;
}

namespace {

/// Step 4: the epoch loop with model selection; leaves the selected weights in ctx.net.
struct SelectionResult {
    int epochs_run = 0, best_epoch = 0;
    double best_val = std::numeric_limits<double>::infinity();
    bool best_trend_ok = false;
    bool best_lag_ok = false;
    std::string stop_reason = "max_epochs";
    std::string csv;
    std::string ring_restart;  ///< what the ring phase's restart changed ("" when nothing)
};

void set_lr(torch::optim::AdamW& optimizer, double lr) {
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
}

/// The ring phase's restart of the lr schedule (TrainOptions::ring_phase_restart); returns what it
/// changed for the report ("" when nothing: lr was still the initial one).
std::string restart_for_ring_phase(PlateauSchedule& plateau, torch::optim::AdamW& optimizer, int epoch) {
    const double before = plateau.lr;
    if (!plateau.restart()) return "";
    set_lr(optimizer, plateau.lr);
    return "the ring phase (epoch " + std::to_string(epoch) + ") set the lr back to " +
           format_significant(plateau.lr, 6) + " from " + format_significant(before, 6);
}

SelectionResult run_epochs(Context& ctx, const Pieces& train, const Pieces& val, const RingSet* ring_val,
                           const WeightScheme& ws, std::mt19937_64& rng, const std::function<double()>& elapsed_s, TrainSummary& summary) {
    const TrainOptions& opt = ctx.opt;
    torch::optim::AdamW optimizer(ctx.net->parameters(), torch::optim::AdamWOptions(opt.lr).weight_decay(opt.weight_decay));
    PlateauSchedule plateau{opt.lr, opt.lr_factor, opt.min_lr, opt.lr_patience, opt.early_stop_patience};
    std::vector<torch::Tensor> best = snapshot(ctx.net);
    SelectionResult sel;
    sel.csv = kEpochCsvHeader;
    LossWeights w = ws.fixed;
    for (int epoch = 1; epoch <= opt.max_epochs; ++epoch) {
        const bool with_ring = ctx.ring_train && epoch >= opt.ring_from_epoch;
        if (with_ring && epoch == opt.ring_from_epoch && opt.ring_phase_restart) {
            sel.ring_restart = restart_for_ring_phase(plateau, optimizer, epoch);
            if (opt.verbose && !sel.ring_restart.empty()) std::cerr << "l2d-train: " << sel.ring_restart << "\n";
        }
        EpochRecord e;
        e.epoch = epoch;
        e.lr = plateau.lr;
        e.w = w;
        e.train = train_epoch(ctx, train, w, optimizer, rng, with_ring);
        const Accum va = evaluate(ctx, val, kTrainGroups, true, ws.fixed);
        e.val_objective = va.total / va.rounds;
        if (ring_val) {
            e.val_ring = evaluate_ring(ctx, *ring_val, kReportPhis);
            e.ring_human_std_mps = ring_val->human_std_mps;
            e.val_objective += opt.ring_weight * (opt.beta * ws.fixed.ring * e.val_ring->svo +
                                                  opt.gamma * ws.fixed.smooth * e.val_ring->smooth +
                                                  opt.delta * ws.fixed.gap * e.val_ring->gap);
        }
        e.val_rmse = std::sqrt((va.sq_err[1] + va.sq_err[2] + va.sq_err[3]) / (va.ticks[1] + va.ticks[2] + va.ticks[3]));
        e.val_grid = evaluate(ctx, val, kReportPhis, false, ws.fixed);
        e.val_trends = trends_of(e.val_grid, ctx.refs, social_weights(opt)).both();
        e.seconds = elapsed_s();
        sel.csv += epoch_csv_row(e, ctx.refs, social_weights(opt));
        if (opt.verbose) log_epoch(e, ctx.refs, social_weights(opt));
        summary.train_total_per_epoch.push_back(e.train.total / e.train.rounds);
        summary.train_pred_per_epoch.push_back(e.train.pred / e.train.rounds);
        sel.epochs_run = epoch;
        w = ws.from(e.train);
        if (!with_ring) w.ring = ws.fixed.ring;  // no ring rows this epoch: keep the initial scale
        // With select_max_lag, an epoch that lags on at most that share of the validation ticks (at
        // phi 0 and pi/2) beats any that lags more; then an epoch whose validation trends hold beats
        // any whose do not; among equals the lower validation objective wins. Reduce-on-plateau and
        // early stopping count from the best.
        const bool lag_ok = opt.select_max_lag <= 0.0 ||
                            (e.val_grid.lagging[0] / e.val_grid.ticks[0] <= opt.select_max_lag &&
                             e.val_grid.lagging[4] / e.val_grid.ticks[4] <= opt.select_max_lag);
        const bool improved =
            better_epoch({lag_ok, e.val_trends, e.val_objective}, {sel.best_lag_ok, sel.best_trend_ok, sel.best_val});
        if (improved) {
            sel.best_val = e.val_objective;
            sel.best_lag_ok = lag_ok;
            sel.best_trend_ok = e.val_trends;
            sel.best_epoch = epoch;
            best = snapshot(ctx.net);
        }
        if (plateau.after_epoch(improved)) set_lr(optimizer, plateau.lr);
        if (plateau.stop()) {
            sel.stop_reason =
                "early stopping (no validation improvement for " + std::to_string(plateau.since_best) + " epochs)";
            break;
        }
        if (elapsed_s() > opt.max_minutes * 60.0) {
            // Early stopping and max_epochs end a seeded run at the same epoch on every machine; the
            // wall-time limit does not, so say so where the result is read.
            sel.stop_reason = "time limit of " + format_significant(opt.max_minutes, 6) +
                              " min: the epoch count, and so the restored model, depends on this machine's speed, "
                              "so the same command reproduces this model only where it also stops after epoch " +
                              std::to_string(sel.epochs_run);
            if (opt.verbose) std::cerr << "l2d-train: stopped by the " << sel.stop_reason << "\n";
            break;
        }
    }
    restore(ctx.net, best);
    return sel;
}

/// Step 5: the Markdown report.
std::string report_markdown(const std::string& model_name, const std::string& command_line, const PlatoonData& data,
                            const TrainOptions& opt, const Context& ctx, const Pieces& train, const Pieces& val,
                            const Pieces& test, const SelectionResult& sel, double train_seconds, const Accum& te,
                            const std::string& ring_md) {
    const Trends tt = trends_of(te, ctx.refs, social_weights(opt));
    const int P = opt.piece_ticks;
    std::ostringstream md;
    md << "# Training report: " << model_name << "\n\n"
       << "Written by `l2d-train` (tools/train). Command: `" << command_line << "`\n\n"
       << "- Data: " << data.describe << "; " << data.train.size() << " train / " << data.validation.size()
       << " validation / " << data.test.size() << " test runs, dt = " << format_significant(ctx.dt_s, 6)
       << " s; pieces of " << P << " ticks (" << format_fixed(P * ctx.dt_s, 1) << " s): " << train.n << " train, "
       << val.n << " validation, " << test.n << " test.\n"
       << "- Followers of the closed-loop rollout: " << ctx.follower_params.size() << " IDM humans ("
       << data.follower_source << "); human model for labels and the human-AV baseline: " << data.label_source << ".\n"
       << "- Envelope [" << format_significant(opt.envelope.a_min_mps2, 6) << ", "
       << format_significant(opt.envelope.a_max0_mps2, 6) << " + "
       << format_significant(opt.envelope.a_max_gain_mps2, 6)
       << " sin(phi)] m/s^2; gap band s_min = " << format_significant(opt.gap_band.min_gap_m, 6) << " m + "
       << format_significant(opt.gap_band.min_time_gap_s, 6)
       << " s v, s_max = " << format_significant(opt.gap_band.max_gap_m, 6) << " m + "
       << format_significant(opt.gap_band.max_time_gap_s, 6) << " s v; social term U_coll + "
       << format_significant(opt.social_energy, 6) << " E_f + " << format_significant(opt.social_variance, 6)
       << " V_f (followers' speed variance over the piece).\n"
       << "- Loss weights alpha, beta, gamma, delta = " << opt.alpha << ", " << opt.beta << ", " << opt.gamma << ", "
       << opt.delta << "; AdamW lr " << opt.lr << " wd " << opt.weight_decay << ", clip " << opt.grad_clip << ", noise "
       << opt.input_noise_std << ", dropout " << opt.dropout << ", seed " << opt.seed << ", exploration share "
       << opt.start_perturb_share << ", closed-loop L_pred share " << opt.closed_loop_pred_share << ".\n"
       << "- Human-AV references: U_self " << format_significant(ctx.refs.self, 6) << " m^2/s^4, U_coll "
       << format_significant(ctx.refs.coll, 6) << " m^2/s^2, E_f " << format_significant(ctx.refs.energy, 6)
       << " m^2/s^4, V_f " << format_significant(ctx.refs.variance, 6) << " m^2/s^2.\n"
       << "- Epochs run: " << sel.epochs_run << " (" << sel.stop_reason << "), best (restored) epoch " << sel.best_epoch
       << ", validation objective " << format_significant(sel.best_val, 6)
       << ", its validation trends hold: " << (sel.best_trend_ok ? "yes" : "no, none did") << ".\n"
       << (sel.ring_restart.empty() ? "" : "- Learning rate: " + sel.ring_restart + " (`--ring-phase-restart`).\n")
       << ring_md << "- Training time: " << format_fixed(train_seconds, 1) << " s wall clock on " << opt.threads
       << " threads (" << format_fixed(train_seconds / 60.0, 2) << " min).\n\n"
       << "## Test split (closed loop, safety filter on, " << ctx.follower_params.size() << " followers)\n\n"
       << "RMSE: open loop on the human's states. U_self = mean a_AV^2/2, U_coll = mean (v_f - v0_f)^2/2, E_f = mean "
          "a_f^2/2; followers' speed std: per follower over the piece, mean over followers and pieces; lagging: ticks "
          "with gap > 3 s v + 20 m; band: ticks outside the training gap band; filtered: ticks where the safety filter "
          "lowered the command.\n\n"
       << "| phi | RMSE (m/s^2) | U_self | U_coll | E_f | followers' speed std (m/s) | AV mean gap (m) | AV min gap "
          "(m) "
          "| lagging | outside band | filtered |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t g = 0; g < kReportPhis.size(); ++g)
        md << "| " << kReportPhiNames[g] << " | " << format_fixed(std::sqrt(te.sq_err[g] / te.ticks[g]), 4) << " | "
           << format_fixed(te.u_self[g] / te.lanes[g], 5) << " | " << format_fixed(te.u_coll[g] / te.lanes[g], 3)
           << " | " << format_fixed(te.e_f[g] / te.lanes[g], 5) << " | "
           << format_fixed(te.f_speed_std[g] / te.lanes[g], 3) << " | " << format_fixed(te.gap_sum[g] / te.ticks[g], 1)
           << " | " << format_fixed(te.gap_min[g], 2) << " | " << format_fixed(100.0 * te.lagging[g] / te.ticks[g], 2)
           << " % | " << format_fixed(100.0 * te.band_out[g] / te.ticks[g], 2) << " % | "
           << format_fixed(100.0 * te.filtered[g] / te.ticks[g], 2) << " % |\n";
    md << "\nU_self non-decreasing in phi: " << (tt.self_up ? "yes" : "NO")
       << "; social term non-increasing in phi: " << (tt.social_down ? "yes" : "NO") << ".\n\n"
       << "Per-epoch losses: `" << std::filesystem::path(model_name).stem().string() << "_epochs.csv`.\n";
    return md.str();
}

/// Step 6: the parity golden file: a real test piece at several phi through the training forward.
std::string golden_text(Context& ctx, const Pieces& test, const PlatoonData& data, const std::string& model_name,
                        const std::string& model_text, const WeightScheme& ws) {
    torch::NoGradGuard no_grad;
    const std::vector<double> golden_phis = {0.0, 0.3, kPi / 4, 1.2, kPi / 2};
    std::vector<std::vector<float>> rec(golden_phis.size());
    Accum dummy(golden_phis.size());
    run_round(ctx, test, {0}, {0.0f}, golden_phis, false, ws.fixed, nullptr, dummy, &rec);
    const int P = ctx.opt.piece_ticks;
    const PlatoonRun* first = nullptr;  // the run test piece 0 was cut from
    for (const auto& run : data.test)
        if (run.size() >= static_cast<std::size_t>(P) + 1) {
            first = &run;
            break;
        }
    const PlatoonRun& r = *first;
    std::ostringstream g;
    char buf[160];
    std::snprintf(buf, sizeof buf, "model %s fnv1a64 %016llx\n", model_name.c_str(),
                  static_cast<unsigned long long>(fnv1a64(model_text)));
    g << "L2DG 1\n# Parity golden of the LSTM SVO model: inputs of a real test sequence and libtorch outputs\n"
      << "# of the training forward (open loop, state carried over the piece). Lines: gap_m speed_mps "
         "leader_speed_mps accel_mps2\n"
      << buf;
    for (std::size_t k = 0; k < golden_phis.size(); ++k) {
        std::snprintf(buf, sizeof buf, "sequence %.17g %zu\n", golden_phis[k], rec[k].size());
        g << buf;
        for (std::size_t i = 0; i < rec[k].size(); ++i) {
            std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.9g\n", r.av_gap_m[i], r.av_speed_mps[i],
                          r.lead_speed_mps[i], rec[k][i]);
            g << buf;
        }
    }
    return g.str();
}

}  // namespace

LstmModelData export_model(SvoNet& net, const std::vector<float>& mean, const std::vector<float>& std_dev,
                           const LstmEnvelope& env, double dt_s,
                           std::vector<std::pair<std::string, std::string>> meta) {
    LstmModelData d;
    for (int i = 0; i < kLstmInputs; ++i) d.feature_names.push_back(kLstmFeatureNames[i]);
    d.dt_s = dt_s;
    d.envelope = env;
    d.norm_mean = mean;
    d.norm_std = std_dev;
    d.meta = std::move(meta);
    auto lp = net->lstm->named_parameters();
    d.tensors["lstm.w_ih"] = to_tensor(lp["weight_ih_l0"]);
    d.tensors["lstm.w_hh"] = to_tensor(lp["weight_hh_l0"]);
    d.tensors["lstm.b_ih"] = to_tensor(lp["bias_ih_l0"]);
    d.tensors["lstm.b_hh"] = to_tensor(lp["bias_hh_l0"]);
    d.tensors["ff1.w"] = to_tensor(net->ff1->weight);
    d.tensors["ff1.b"] = to_tensor(net->ff1->bias);
    d.tensors["ff2.w"] = to_tensor(net->ff2->weight);
    d.tensors["ff2.b"] = to_tensor(net->ff2->bias);
    d.tensors["out.w"] = to_tensor(net->out->weight);
    d.tensors["out.b"] = to_tensor(net->out->bias);
    return d;
}

/// The model file's meta lines: how it was trained, on what, with which settings.
std::vector<std::pair<std::string, std::string>> model_meta(const TrainOptions& opt, const Context& ctx,
                                                            const PlatoonData& data, const std::string& command_line,
                                                            std::int64_t train_pieces, std::int64_t val_pieces,
                                                            std::int64_t test_pieces, const SelectionResult& sel,
                                                            double train_seconds) {
    const int P = opt.piece_ticks;
    return {
        {"trained_by", "tools/train l2d-train (libtorch " L2D_TORCH_VERSION ")"},
        {"command", command_line},
        {"seed", std::to_string(opt.seed)},
        {"data", data.describe},
        {"data_train_ticks", std::to_string(train_pieces * P)},
        {"data_validation_ticks", std::to_string(val_pieces * P)},
        {"data_test_ticks", std::to_string(test_pieces * P)},
        {"follower_idm", data.follower_source},
        {"label_idm", data.label_source},
        {"rollout_followers", std::to_string(data.follower_idm.size())},
        {"rollout_horizon_ticks", std::to_string(P)},
        {"gap_band", format_significant(opt.gap_band.min_gap_m, 6) + " " +
                         format_significant(opt.gap_band.min_time_gap_s, 6) + " " +
                         format_significant(opt.gap_band.max_gap_m, 6) + " " +
                         format_significant(opt.gap_band.max_time_gap_s, 6)},
        {"social_energy", format_significant(opt.social_energy, 6)},
        {"social_variance", format_significant(opt.social_variance, 6)},
        {"u_refs", format_significant(ctx.refs.self, 6) + " " + format_significant(ctx.refs.coll, 6) + " " +
                       format_significant(ctx.refs.energy, 6) + " " + format_significant(ctx.refs.variance, 6)},
        {"ring_lanes", opt.ring_weight > 0
                           ? "weight " + format_significant(opt.ring_weight, 6) + " rows " +
                                 std::to_string(opt.ring_lanes) + " from epoch " + std::to_string(opt.ring_from_epoch) +
                                 " rings " + format_significant(opt.ring_min_m, 6) + "-" +
                                 format_significant(opt.ring_max_m, 6) + " m of " + std::to_string(opt.ring_vehicles) +
                                 " warm " + format_significant(opt.ring_warm_s, 6) + " s"
                           : std::string("off")},
        {"epochs_run", std::to_string(sel.epochs_run)},
        {"best_epoch", std::to_string(sel.best_epoch)},
        {"train_seconds", format_fixed(train_seconds, 1)},
    };
}

namespace {

/// The training and validation rings (both null when ring lanes are off); sets ctx's ring humans
/// and training rings. Training lengths are drawn from rng, validation ones evenly spaced.
struct RingSets {
    std::unique_ptr<RingSet> train, val;
};

RingSets make_ring_sets(Context& ctx, std::mt19937_64& rng) {
    const TrainOptions& opt = ctx.opt;
    RingSets rings;
    if (!(opt.ring_weight > 0)) return rings;
    ctx.ring_humans = std::make_unique<IdmTensors>(
        std::vector<IdmParams>(static_cast<std::size_t>(opt.ring_vehicles - 1), opt.ring_human));
    std::uniform_real_distribution<double> length(opt.ring_min_m, opt.ring_max_m);
    std::vector<double> train_m, val_m;
    for (int k = 0; k < opt.ring_train_starts; ++k) train_m.push_back(length(rng));
    for (int k = 0; k < opt.ring_val_starts; ++k)
        val_m.push_back(opt.ring_min_m + (opt.ring_max_m - opt.ring_min_m) * (k + 0.5) / opt.ring_val_starts);
    rings.train = make_ring_set(ctx, train_m);
    rings.val = make_ring_set(ctx, val_m);
    ctx.ring_train = rings.train.get();
    return rings;
}

/// The report's ring line for the final model ("" when ring lanes are off).
std::string ring_report(Context& ctx, const RingSets& rings, std::vector<double>& ratios,
                        std::vector<double>& filtered_share) {
    if (!rings.val) return "";
    const TrainOptions& o = ctx.opt;
    const RingSet& tr = *rings.train;
    const RingSet& va = *rings.val;
    const RingEval re = evaluate_ring(ctx, va, kReportPhis);
    std::string md = "- Ring lanes (weight " + format_significant(o.ring_weight, 6) + ", " +
                     std::to_string(o.ring_lanes) + " rows per round from epoch " + std::to_string(o.ring_from_epoch) +
                     "): " + std::to_string(o.ring_train_starts) + " training and " +
                     std::to_string(o.ring_val_starts) + " validation rings of " + std::to_string(o.ring_vehicles) +
                     " vehicles, " + format_significant(o.ring_min_m, 6) + "-" + format_significant(o.ring_max_m, 6) +
                     " m, after " + format_significant(o.ring_warm_s, 6) +
                     " s of human-only driving; human-AV references U_self " + format_significant(tr.refs.self, 6) +
                     " m^2/s^4, E_h " + format_significant(tr.refs.energy, 6) + " m^2/s^4, V_h " +
                     format_significant(tr.refs.variance, 6) +
                     " m^2/s^2. Validation rings, humans' speed std over the horizon / the human AV's (" +
                     format_fixed(va.human_std_mps, 3) + " m/s), phi = 0, pi/6, pi/4, pi/3, pi/2:";
    for (double v : re.humans_std_mps) {
        ratios.push_back(v / va.human_std_mps);
        md += " " + format_fixed(ratios.back(), 3);
    }
    filtered_share = re.filtered_share;
    md += "; share of the AV's ticks where the safety filter cut its command:";
    for (double f : filtered_share) md += " " + format_fixed(f, 4);
    return md + ".\n";
}

}  // namespace

TrainSummary train_svo(const PlatoonData& data, const TrainOptions& opt, const std::string& model_path,
                       const std::string& report_dir, const std::string& golden_path,
                       const std::string& command_line) {
    const auto t_start = std::chrono::steady_clock::now();
    const std::function<double()> elapsed_s = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    };
    torch::manual_seed(opt.seed);
    torch::set_num_threads(opt.threads);
    std::mt19937_64 rng(opt.seed);
    if (data.train.empty() || data.validation.empty() || data.test.empty())
        throw std::runtime_error("training data: empty train, validation or test split");
    if (data.follower_idm.size() < 2) throw std::runtime_error("training data: the rollout needs at least 2 followers");
    const double dt_s = data.train.front().dt_s;
    const int P = opt.piece_ticks;
    const Norm norm = make_norm(data.train, data.feature_idm);
    const Pieces train = make_pieces(data.train, P, opt.max_train_pieces, norm, opt.train_piece_stride);
    const Pieces val = make_pieces(data.validation, P, opt.max_train_pieces, norm, opt.val_piece_stride);
    const Pieces test = make_pieces(data.test, P, opt.max_train_pieces, norm);
    if (train.n == 0 || val.n == 0 || test.n == 0)
        throw std::runtime_error("training data: a split has no piece of " + std::to_string(P + 1) + " ticks");
    const IdmTensors followers(data.follower_idm);

    Context ctx;
    ctx.net = SvoNet(opt.dropout);
    ctx.norm = &norm;
    ctx.followers = &followers;
    ctx.follower_params = data.follower_idm;
    ctx.label_idm = data.label_idm;
    ctx.dt_s = dt_s;
    ctx.opt = opt;
    ctx.refs = human_av_refs(ctx, train);
    const RingSets rings = make_ring_sets(ctx, rng);
    const WeightScheme ws = calibrate_loss_weights(ctx, train);
    TrainSummary summary;
    {
        const Accum ini = evaluate(ctx, train, kTrainGroups, true, ws.fixed);
        summary.initial_objective = ini.total / ini.rounds;
    }
    const SelectionResult sel = run_epochs(ctx, train, val, rings.val.get(), ws, rng, elapsed_s, summary);
    summary.epochs_run = sel.epochs_run;
    summary.best_epoch = sel.best_epoch;
    {
        const Accum fin = evaluate(ctx, train, kTrainGroups, true, ws.fixed);
        summary.final_objective = fin.total / fin.rounds;
    }
    const double train_seconds = elapsed_s();
    const Accum te = evaluate(ctx, test, kReportPhis, false, ws.fixed);
    const std::string ring_md = ring_report(ctx, rings, summary.val_ring_ratio, summary.val_ring_filtered_share);
    const auto meta = model_meta(opt, ctx, data, command_line, train.n, val.n, test.n, sel, train_seconds);
    LstmModelData model = export_model(ctx.net, norm.mean, norm.std_dev, opt.envelope, dt_s, meta);
    model.feature_idm = norm.feature_idm;
    const std::string model_text = format_lstm_model(model);
    if (const auto parent = std::filesystem::path(model_path).parent_path(); !parent.empty())
        std::filesystem::create_directories(parent);
    write_file_atomically(model_path, model_text);
    const std::string model_name = std::filesystem::path(model_path).filename().string();
    const std::string stem = std::filesystem::path(model_path).stem().string();
    if (!report_dir.empty()) {
        std::filesystem::create_directories(report_dir);
        write_file_atomically(report_dir + "/" + stem + "_epochs.csv", sel.csv);
        write_file_atomically(report_dir + "/" + stem + "_report.md",
                                    report_markdown(model_name, command_line, data, opt, ctx, train, val, test, sel,
                                                    train_seconds, te, ring_md));
    }
    if (!golden_path.empty())
        write_file_atomically(golden_path, golden_text(ctx, test, data, model_name, model_text, ws));
    summary.seconds = elapsed_s();
    return summary;
}

double max_filtered_share(const TrainSummary& run) {
    double m = 0.0;
    for (double f : run.val_ring_filtered_share) m = std::max(m, f);
    return m;
}

SeedChoice choose_seed(const std::vector<TrainSummary>& runs) {
    if (runs.empty()) throw std::invalid_argument("choose_seed: no run");
    SeedChoice best{0, false};
    for (std::size_t k = 0; k < runs.size(); ++k) {
        if (runs[k].val_ring_ratio.empty()) throw std::invalid_argument("choose_seed: a run has no validation rings");
        const bool within = max_filtered_share(runs[k]) <= kSeedMaxFilteredShare;
        const bool lower = runs[k].val_ring_ratio.back() < runs[best.index].val_ring_ratio.back();
        if (k == 0 || (within && !best.within_filter_limit) || (within == best.within_filter_limit && lower))
            best = {k, within};
    }
    return best;
}

void check_seed_selection(const TrainOptions& options, const std::vector<unsigned long>& seeds) {
    if (options.ring_weight <= 0.0)
        throw std::invalid_argument("--seeds selects by the validation rings: it needs ring lanes (--ring-weight > 0)");
    if (seeds.size() < 2 || std::set<unsigned long>(seeds.begin(), seeds.end()).size() != seeds.size())
        throw std::invalid_argument("--seeds needs at least 2 distinct seeds");
}

namespace {

/// What seed selection needs of a seed's run, as "field,value" rows (values round-trip exactly):
/// a forked seed's hand-back to the parent (train_svo_seeds with seed_workers > 1).
std::string summary_csv(const TrainSummary& s) {
    std::string out = csv_line({"field", "value"});
    const auto row = [&](const std::string& name, double v) { out += csv_line({name, format_significant(v, 17)}); };
    row("epochs_run", s.epochs_run);
    row("best_epoch", s.best_epoch);
    row("seconds", s.seconds);
    row("initial_objective", s.initial_objective);
    row("final_objective", s.final_objective);
    for (double v : s.val_ring_ratio) row("val_ring_ratio", v);
    for (double v : s.val_ring_filtered_share) row("val_ring_filtered_share", v);
    return out;
}

/// summary_csv's fields back (the per-epoch training losses are not handed back: seed selection
/// does not use them). Throws InternalError naming the file when a value is not a number or the
/// validation rings are missing: the child that wrote it is this program.
TrainSummary read_summary_csv(const std::string& path) {
    const TextTable t = read_text_csv(path, {"field", "value"}, "seed summary");
    TrainSummary s;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
        const auto& r = t.rows[i];
        char* end = nullptr;
        const double v = std::strtod(r[1].c_str(), &end);
        if (r[1].empty() || *end != '\0')
            throw InternalError(path + ":" + std::to_string(t.line_numbers[i]) + ": not a number: '" + r[1] + "'");
        if (r[0] == "epochs_run") s.epochs_run = static_cast<int>(v);
        else if (r[0] == "best_epoch") s.best_epoch = static_cast<int>(v);
        else if (r[0] == "seconds") s.seconds = v;
        else if (r[0] == "initial_objective") s.initial_objective = v;
        else if (r[0] == "final_objective") s.final_objective = v;
        else if (r[0] == "val_ring_ratio") s.val_ring_ratio.push_back(v);
        else if (r[0] == "val_ring_filtered_share") s.val_ring_filtered_share.push_back(v);
    }
    if (s.val_ring_ratio.empty() || s.val_ring_ratio.size() != s.val_ring_filtered_share.size())
        throw InternalError(path + ": no validation rings in a seed's summary");
    return s;
}

/// Runs train_one(k) for every index k of seeds, `workers` at a time in forked processes (each
/// writing <dir(k)>/summary.csv, logging to <dir(k)>/train.log), and returns the summaries in
/// seed order; throws std::runtime_error naming the log of a seed that failed.
std::vector<TrainSummary> train_forked(const std::vector<unsigned long>& seeds, int workers,
                                       const std::function<std::filesystem::path(std::size_t)>& dir,
                                       const std::function<TrainSummary(std::size_t)>& train_one, bool verbose) {
    const std::size_t n = seeds.size();
    std::size_t next = 0;
    std::vector<std::string> failed;
    sweep::ProcessPool pool(workers);
    const bool finished = pool.run(
        [&]() -> std::optional<sweep::ChildJob> {
            if (next >= n) return std::nullopt;
            const std::size_t k = next++;
            std::filesystem::create_directories(dir(k));
            sweep::ChildJob job;
            job.log_path = (dir(k) / "train.log").string();
            job.tag = k;
            job.body = [&, k] {
                write_file_atomically(dir(k) / "summary.csv", summary_csv(train_one(k)));
                return 0;
            };
            if (verbose) std::cerr << "l2d-train: seed " << seeds[k] << " (" << k + 1 << " of " << n << ") started, log " << job.log_path << "\n";
            return job;
        },
        [&](const sweep::ChildResult& r) {
            const std::string log = (dir(r.tag) / "train.log").string();
            if (r.exit_code != 0) failed.push_back(log + " (exit " + std::to_string(r.exit_code) + ", signal " + std::to_string(r.signal) + ")");
            if (verbose)
                std::cerr << "l2d-train: seed " << seeds[r.tag] << " ended (exit " << r.exit_code << ") after "
                          << format_fixed(r.seconds / 60.0, 1) << " min\n";
        });
    if (!finished) throw Interrupted(pool.interrupt_signal());
    if (!failed.empty()) throw std::runtime_error("a seed's training failed; see " + failed.front());
    std::vector<TrainSummary> runs;
    for (std::size_t k = 0; k < n; ++k) runs.push_back(read_summary_csv((dir(k) / "summary.csv").string()));
    return runs;
}

}  // namespace

TrainSummary train_svo_seeds(const PlatoonData& data, const TrainOptions& options, const std::vector<unsigned long>& seeds,
                             const std::string& model_path, const std::string& report_dir,
                             const std::string& golden_path, const std::string& command_line) {
    check_seed_selection(options, seeds);
    namespace fs = std::filesystem;
    const fs::path model_name = fs::path(model_path).filename();
    const std::string stem = fs::path(model_path).stem().string();
    const fs::path golden_name = golden_path.empty() ? fs::path() : fs::path(golden_path).filename();
    std::string csv = csv_line({"seed", "val_ring_ratio_pi2", "val_ring_filtered_share_max", "best_epoch", "epochs_run",
                                "minutes", "chosen"});
    const auto dir = [&](std::size_t k) { return fs::path(report_dir) / "seeds" / std::to_string(seeds[k]); };
    const auto train_one = [&](std::size_t k) {
        TrainOptions opt = options;
        opt.seed = seeds[k];
        return train_svo(data, opt, (dir(k) / model_name).string(), dir(k).string(),
                         golden_name.empty() ? "" : (dir(k) / golden_name).string(), command_line);
    };
    std::vector<TrainSummary> runs;
    if (options.seed_workers > 1) {
        runs = train_forked(seeds, options.seed_workers, dir, train_one, options.verbose);
    } else {
        for (std::size_t k = 0; k < seeds.size(); ++k) {
            if (options.verbose) std::cerr << "l2d-train: seed " << seeds[k] << " (" << k + 1 << " of " << seeds.size() << ") into " << dir(k).string() << "\n";
            runs.push_back(train_one(k));
        }
    }
    const SeedChoice choice = choose_seed(runs);
    const std::size_t chosen = choice.index;
    for (std::size_t k = 0; k < seeds.size(); ++k)
        csv += csv_line({std::to_string(seeds[k]), format_significant(runs[k].val_ring_ratio.back(), 6),
                         format_significant(max_filtered_share(runs[k]), 6), std::to_string(runs[k].best_epoch),
                         std::to_string(runs[k].epochs_run), format_fixed(runs[k].seconds / 60.0, 2),
                         k == chosen ? "1" : "0"});
    const fs::path from = fs::path(report_dir) / "seeds" / std::to_string(seeds[chosen]);
    write_file_atomically(model_path, read_whole_file(from / model_name));
    for (const std::string suffix : {"_epochs.csv", "_report.md"})
        write_file_atomically(fs::path(report_dir) / (stem + suffix), read_whole_file(from / (stem + suffix)));
    if (!golden_path.empty()) write_file_atomically(golden_path, read_whole_file(from / golden_name));
    write_file_atomically(fs::path(report_dir) / (stem + "_seeds.csv"), csv);
    if (options.verbose)
        std::cerr << "l2d-train: chose seed " << seeds[chosen] << " (validation rings "
                  << format_fixed(runs[chosen].val_ring_ratio.back(), 3) << " x the human AV's at pi/2"
                  << (choice.within_filter_limit ? ""
                                                 : "; no seed kept the safety filter within the limit, so among all")
                  << ")\n";
    return runs[chosen];
}

}  // namespace l2d::train
