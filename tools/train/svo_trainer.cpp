#include "tools/train/svo_trainer.h"

#include "tools/data/atomic_write.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

namespace l2d::train {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kWeightFloor = 1e-2;
const std::vector<double> kReportPhis = {0.0, kPi / 6, kPi / 4, kPi / 3, kPi / 2};
const std::vector<double> kGridPhis = kReportPhis;

std::string fmt(double v, const char* f = "%.6g") {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

/// Runs cut into pieces of P ticks, as tensors.
struct Pieces {
    torch::Tensor x;         ///< [N, P, 10] normalised features at phi = 0 (phi columns replaced later)
    torch::Tensor target;    ///< [N, P] human acceleration
    torch::Tensor av_speed;  ///< [N, P]
    torch::Tensor f_speed;   ///< [N, P, F]
    torch::Tensor f_gap;     ///< [N, P, F]
    torch::Tensor av_gap;    ///< [N, P] the human AV's gap [m]
    torch::Tensor lead_speed;  ///< [N, P] [m/s]
    std::int64_t n = 0;
};

/// The input transform: raw features (with the reference IDM of feature 9) and their normalisation.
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
    // phi is uniform on [0, pi/2] in training: exact moments of phi, cos phi, sin phi.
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
    std::vector<float> x, target, av_speed, f_speed, f_gap, av_gap, lead_speed;
    std::int64_t n = 0;
    std::int64_t F = runs.empty() ? 0 : static_cast<std::int64_t>(runs.front().follower_speed_mps.size());
    for (const auto& r : runs) {
        for (std::size_t b = 0; b + P <= r.size(); b += step) {
            if (max_pieces && static_cast<std::size_t>(n) >= max_pieces) break;
            for (std::size_t i = b; i < b + P; ++i) {
                const auto f = raw_features(r, i, norm.feature_idm);
                for (int k = 0; k < kLstmInputs; ++k) x.push_back((f[k] - norm.mean[k]) * (1.0f / norm.std_dev[k]));
                target.push_back(static_cast<float>(r.av_accel_mps2[i]));
                av_speed.push_back(static_cast<float>(r.av_speed_mps[i]));
                av_gap.push_back(static_cast<float>(r.av_gap_m[i]));
                lead_speed.push_back(static_cast<float>(r.lead_speed_mps[i]));
                for (std::int64_t j = 0; j < F; ++j) {
                    f_speed.push_back(static_cast<float>(r.follower_speed_mps[j][i]));
                    f_gap.push_back(static_cast<float>(r.follower_gap_m[j][i]));
                }
            }
            ++n;
        }
    }
    Pieces p;
    p.n = n;
    p.x = torch::tensor(x).reshape({n, P, kLstmInputs});
    p.target = torch::tensor(target).reshape({n, P});
    p.av_speed = torch::tensor(av_speed).reshape({n, P});
    p.f_speed = torch::tensor(f_speed).reshape({n, P, F});
    p.f_gap = torch::tensor(f_gap).reshape({n, P, F});
    p.av_gap = torch::tensor(av_gap).reshape({n, P});
    p.lead_speed = torch::tensor(lead_speed).reshape({n, P});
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
    double pred = 1, svo = 1, smooth = 1, trend = 1;
};

struct Accum {
    double total = 0, pred = 0, svo = 0, smooth = 0, trend = 0, windows = 0;
    // per row group: squared error sum, counts, U sums (raw units)
    std::vector<double> sq_err, count, u_self, u_coll, u_windows;
    /// Closed-loop pass: sum of the AV's gaps [m] (per tick), its minimum, and the ticks where the
    /// safety filter lowered the command.
    std::vector<double> cl_gap_sum, cl_gap_min, cl_filtered;
    explicit Accum(std::size_t groups)
        : sq_err(groups), count(groups), u_self(groups), u_coll(groups), u_windows(groups), cl_gap_sum(groups),
          cl_gap_min(groups, std::numeric_limits<double>::infinity()), cl_filtered(groups) {}
};

struct Context {
    SvoNet net{nullptr};
    const Norm* norm = nullptr;
    const FollowerIdmTensors* idm = nullptr;
    LstmEnvelope env;
    double dt_s = 0;
    double ref_self = 1, ref_coll = 1;
    SafetyFilterParams filter;
    TrainOptions opt;
};

/// One round: `lanes` pieces processed window by window with carried state. group_phi[g] < 0 means
/// "the lane's own phi" (lane_phi). with_trend: groups 1..3 are phi = 0, pi/4, pi/2.
/// optimizer != nullptr: training (noise, dropout, updates).
void run_round(Context& ctx, const Pieces& pieces, const std::vector<std::int64_t>& lanes,
               const std::vector<float>& lane_phi, const std::vector<double>& group_phi, bool with_trend,
               const LossWeights& w, torch::optim::Optimizer* optimizer, Accum& acc,
               std::vector<std::vector<float>>* record_accel = nullptr) {
    const auto L = static_cast<std::int64_t>(lanes.size());
    const auto G = static_cast<std::int64_t>(group_phi.size());
    const auto idx = torch::tensor(lanes, torch::kLong);
    const auto x_l = pieces.x.index_select(0, idx);
    const auto tgt_l = pieces.target.index_select(0, idx);
    const auto vav_l = pieces.av_speed.index_select(0, idx);
    const auto vf_l = pieces.f_speed.index_select(0, idx);
    const auto gf_l = pieces.f_gap.index_select(0, idx);
    std::vector<torch::Tensor> phis;
    for (double g : group_phi)
        phis.push_back(g < 0 ? torch::tensor(lane_phi) : torch::full({L}, static_cast<float>(g)));
    const auto phi_all = torch::cat(phis);
    const auto P = pieces.x.size(1);
    auto h = torch::zeros({1, L * G, kLstmHidden});
    auto c = torch::zeros({1, L * G, kLstmHidden});
    const bool train = optimizer != nullptr;
    const bool closed = ctx.opt.closed_loop;
    // The closed-loop AV starts each piece from the human's measured gap and speed.
    torch::Tensor gap_h, lead_v;  // [R, P]
    ClosedLoopState cl;
    if (closed) {
        gap_h = pieces.av_gap.index_select(0, idx).repeat({G, 1});
        lead_v = pieces.lead_speed.index_select(0, idx).repeat({G, 1});
        cl.gap_m = gap_h.select(1, 0).clone();
        cl.speed_mps = vav_l.select(1, 0).repeat({G});
        if (train && ctx.opt.start_perturb_share > 0) {
            // Exploration (training only): a share of the lanes starts off the human's state, with
            // the gap scaled by e^U(-0.7, 1) (0.5x to 2.7x) and the speed by U(0, 1), so that the
            // AV meets (and learns to recover from) lags and standstills the human data rarely
            // shows. The same lane starts alike in every phi group.
            const auto pick = (torch::rand({L}) < ctx.opt.start_perturb_share).to(torch::kFloat);
            const auto gap_f = torch::exp(-0.7 + 1.7 * torch::rand({L}));
            const auto speed_f = torch::rand({L});
            cl.gap_m = cl.gap_m * (1.0 + pick * (gap_f - 1.0)).repeat({G});
            cl.speed_mps = cl.speed_mps * (1.0 + pick * (speed_f - 1.0)).repeat({G});
        }
        cl.h = torch::zeros({1, L * G, kLstmHidden});
        cl.c = torch::zeros({1, L * G, kLstmHidden});
    }
    ctx.net->train(train);
    for (std::int64_t w0 = 0; w0 + kSeqLen <= P; w0 += kSeqLen) {
        const auto xw = x_l.narrow(1, w0, kSeqLen);
        std::vector<torch::Tensor> xs;
        for (std::int64_t g = 0; g < G; ++g) xs.push_back(with_phi(xw, phis[g], *ctx.norm));
        auto x = torch::cat(xs);
        if (train) x = x + ctx.opt.input_noise_std * torch::randn_like(x);
        const auto z = ctx.net->forward(x, h, c);
        const auto a = envelope_accel(z, phi_all, ctx.env);
        const auto target = tgt_l.narrow(1, w0, kSeqLen).repeat({G, 1});
        const auto err2 = (a - target).pow(2);
        // Open loop: the human's states and acceleration. Closed loop: the AV's own states, where
        // the calibrated human model (feature 9) stands in for the human's answer.
        torch::Tensor l_pred = err2.mean();
        torch::Tensor a_av = a;                                   // the AV's accelerations for the U terms
        torch::Tensor v_av0 = vav_l.select(1, w0).repeat({G});   // its speed at the window start
        auto gap_f0 = gf_l.select(1, w0).repeat({G, 1});
        if (closed) {
            const std::int64_t n_lead = std::min<std::int64_t>(kSeqLen + 1, P - w0);
            auto lead_w = lead_v.narrow(1, w0, n_lead);
            if (n_lead < kSeqLen + 1) lead_w = torch::cat({lead_w, lead_w.narrow(1, n_lead - 1, 1)}, 1);
            v_av0 = cl.speed_mps;
            // Follower 0 keeps its measured position: its gap to the AV shifts by the AV's drift.
            const auto drift = (gap_h.select(1, w0) - cl.gap_m).unsqueeze(1);
            gap_f0 = torch::cat({gap_f0.narrow(1, 0, 1) + drift, gap_f0.narrow(1, 1, gap_f0.size(1) - 1)}, 1);
            const auto clw = closed_loop_window(ctx.net, cl, lead_w, phi_all, ctx.norm->mean_t, ctx.norm->inv_t,
                                              ctx.norm->feature_idm, ctx.env, ctx.filter, ctx.dt_s,
                                              train ? ctx.opt.input_noise_std : 0.0);
            const double share = ctx.opt.closed_loop_pred_share;
            l_pred = (1.0 - share) * l_pred + share * (clw.net_accel - clw.idm_accel).pow(2).mean();
            a_av = clw.accel;
            const auto gd = clw.gap_m.detach().reshape({G, L * kSeqLen});
            const auto filtered = (clw.accel.detach() < clw.net_accel.detach() - 1e-9).to(torch::kFloat).reshape({G, L * kSeqLen});
            for (std::int64_t g = 0; g < G; ++g) {
                acc.cl_gap_sum[g] += gd[g].sum().item<double>();
                acc.cl_gap_min[g] = std::min(acc.cl_gap_min[g], gd[g].min().item<double>());
                acc.cl_filtered[g] += filtered[g].sum().item<double>();
            }
        }
        const auto a_roll = train ? a_av + ctx.opt.accel_noise_std * torch::randn_like(a_av) : a_av;
        const auto ro = svo_rollout(a_roll, v_av0, vf_l.select(1, w0).repeat({G, 1}), gap_f0, *ctx.idm, ctx.dt_s,
                                    ctx.opt.tail_ticks);
        const auto us = ro.u_self / ctx.ref_self;
        const auto uc = ro.u_coll / ctx.ref_coll;
        const auto l_svo = (torch::cos(phi_all) * us + torch::sin(phi_all) * uc).mean();
        const auto jerk = (a_av.narrow(1, 1, kSeqLen - 1) - a_av.narrow(1, 0, kSeqLen - 1)) / ctx.dt_s;
        const auto l_smooth = jerk.pow(2).mean();
        torch::Tensor l_trend = torch::zeros({});
        if (with_trend) {
            // On log U: scale-free, so a margin m means "at least a factor e^m apart".
            const auto gm = [&](const torch::Tensor& u, int g) { return torch::log(u.narrow(0, g * L, L).mean() + 1e-9); };
            const auto s0 = gm(us, 1), s4 = gm(us, 2), s2 = gm(us, 3);
            const auto c0 = gm(uc, 1), c4 = gm(uc, 2), c2 = gm(uc, 3);
            const double ms = ctx.opt.trend_margin_self, mc = ctx.opt.trend_margin_coll;
            l_trend = torch::relu(s0 - s4 + ms) + torch::relu(s4 - s2 + ms) + torch::relu(s0 - s2 + ms) +
                      torch::relu(c4 - c0 + mc) + torch::relu(c2 - c4 + mc) + torch::relu(c2 - c0 + mc);
        }
        const auto total = ctx.opt.alpha * w.pred * l_pred + ctx.opt.beta * w.svo * l_svo +
                           ctx.opt.gamma * (w.smooth * l_smooth + w.trend * l_trend);
        if (train) {
            optimizer->zero_grad();
            total.backward();
            torch::nn::utils::clip_grad_norm_(ctx.net->parameters(), ctx.opt.grad_clip);
            optimizer->step();
        }
        h = h.detach();
        c = c.detach();
        if (closed) {
            cl.gap_m = cl.gap_m.detach();
            cl.speed_mps = cl.speed_mps.detach();
            cl.h = cl.h.detach();
            cl.c = cl.c.detach();
        }
        acc.total += total.item<double>();
        acc.pred += l_pred.item<double>();
        acc.svo += l_svo.item<double>();
        acc.smooth += l_smooth.item<double>();
        acc.trend += l_trend.item<double>();
        acc.windows += 1;
        const auto err_g = err2.detach().reshape({G, L * kSeqLen}).sum(1);
        const auto us_g = ro.u_self.detach().reshape({G, L}).sum(1);
        const auto uc_g = ro.u_coll.detach().reshape({G, L}).sum(1);
        for (std::int64_t g = 0; g < G; ++g) {
            acc.sq_err[g] += err_g[g].item<double>();
            acc.count[g] += static_cast<double>(L * kSeqLen);
            acc.u_self[g] += us_g[g].item<double>();
            acc.u_coll[g] += uc_g[g].item<double>();
            acc.u_windows[g] += static_cast<double>(L);
        }
        if (record_accel) {
            const auto ad = a.detach().contiguous();
            for (std::int64_t r = 0; r < L * G; ++r)
                for (int t = 0; t < kSeqLen; ++t)
                    (*record_accel)[static_cast<std::size_t>(r)].push_back(ad[r][t].item<float>());
        }
    }
}

/// Whether U_self (per-window mean) never falls and U_coll never rises over the groups, in order.
struct Trends {
    bool self_up = true, coll_down = true;
    bool both() const { return self_up && coll_down; }
};
Trends trends_of(const Accum& a) {
    Trends t;
    for (std::size_t g = 1; g < a.u_windows.size(); ++g) {
        t.self_up = t.self_up && a.u_self[g] / a.u_windows[g] >= a.u_self[g - 1] / a.u_windows[g - 1];
        t.coll_down = t.coll_down && a.u_coll[g] / a.u_windows[g] <= a.u_coll[g - 1] / a.u_windows[g - 1];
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
        run_round(ctx, pieces, lanes, std::vector<float>(lanes.size(), 0.0f), group_phi, with_trend, w, nullptr,
                  acc);
    }
    return acc;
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

}  // namespace

SvoNetImpl::SvoNetImpl(double dropout) {
    lstm = register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(kLstmInputs, kLstmHidden).batch_first(true)));
    ff1 = register_module("ff1", torch::nn::Linear(kLstmHidden, kLstmFf));
    ff2 = register_module("ff2", torch::nn::Linear(kLstmFf, kLstmFf));
    out = register_module("out", torch::nn::Linear(kLstmFf, 1));
    drop = register_module("drop", torch::nn::Dropout(dropout));
}

torch::Tensor SvoNetImpl::forward(const torch::Tensor& x, torch::Tensor& h, torch::Tensor& c) {
    auto [seq, state] = lstm->forward(x, std::make_tuple(h, c));
    h = std::get<0>(state);
    c = std::get<1>(state);
    auto y = drop->forward(torch::relu(ff1->forward(seq)));
    y = drop->forward(torch::relu(ff2->forward(y)));
    return out->forward(y).squeeze(-1);
}

torch::Tensor envelope_upper(const torch::Tensor& phi, const LstmEnvelope& env) {
    return env.a_max0_mps2 + env.a_max_gain_mps2 * torch::sin(phi);
}

torch::Tensor envelope_accel_upper(const torch::Tensor& z, const torch::Tensor& a_hi, const LstmEnvelope& env) {
    const auto t = torch::tanh(z);
    return torch::where(t >= 0, a_hi.unsqueeze(1) * t, -env.a_min_mps2 * t);
}

torch::Tensor envelope_accel(const torch::Tensor& z, const torch::Tensor& phi, const LstmEnvelope& env) {
    return envelope_accel_upper(z, envelope_upper(phi, env), env);
}

torch::Tensor phi_feature_columns(const torch::Tensor& phi) {
    return torch::stack({phi, torch::cos(phi), torch::sin(phi)}, 1);
}

torch::Tensor lstm_features_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl,
                              const torch::Tensor& phi_cols, const IdmParams& p) {
    const auto dv = vl - v;
    const auto s_floor = s.clamp_min(1.0);
    const auto vp = v.clamp_min(0.0);
    // idm_acceleration_mps2 (controller/idm.cpp) with its 0.01 m gap floor, clipped like feature 9.
    const auto s_star = p.s0_m + vp * p.tau_s + vp * (vp - vl) / (2.0 * std::sqrt(p.a_max_mps2 * p.b_mps2));
    const auto a_idm = p.a_max_mps2 * (1.0 - torch::pow(vp / p.v0_mps, p.delta) - (s_star / s.clamp_min(0.01)).pow(2));
    const auto rest = torch::stack({(s.clamp_min(0.0) / v.clamp_min(0.5)).clamp_max(10.0), 1.0 / s_floor, dv / s_floor,
                                    a_idm.clamp(kLstmIdmFeatureFloorMps2, p.a_max_mps2)},
                                   1);
    return torch::cat({torch::stack({s, dv, v}, 1), phi_cols, rest}, 1);
}

torch::Tensor safety_filter_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl,
                              const torch::Tensor& a_cmd, const SafetyFilterParams& q, double dt_s) {
    const auto budget = s - q.margin_m + vl * dt_s + vl.pow(2) / (2.0 * q.leader_decel_mps2);
    const auto a_floor = torch::maximum(torch::full_like(v, -q.max_decel_mps2), -v / dt_s);
    // With the budget clamped at 0 the root is v'_max = 0, whose (0 - v)/dt never beats the floor:
    // this is the rule's "no admissible speed" case without a branch (and without sqrt of < 0).
    const auto b = budget.clamp_min(0.0);
    const auto v_next_max = 2.0 * b / (dt_s + torch::sqrt(dt_s * dt_s + 2.0 * b / q.av_decel_mps2));
    return torch::minimum(a_cmd, torch::maximum(a_floor, (v_next_max - v) / dt_s));
}

ClosedLoopWindow closed_loop_window(SvoNet& net, ClosedLoopState& st, const torch::Tensor& lead_speed,
                                    const torch::Tensor& phi, const torch::Tensor& mean, const torch::Tensor& inv_std,
                                    const IdmParams& feature_idm, const LstmEnvelope& env,
                                    const SafetyFilterParams& filter, double dt_s, double noise_std) {
    const auto T = lead_speed.size(1) - 1;
    // What depends on phi alone, once per window (phi is constant over a piece).
    const auto a_hi = envelope_upper(phi, env);
    const auto phi_cols = phi_feature_columns(phi);
    std::vector<torch::Tensor> applied, command, label, gaps;
    for (std::int64_t t = 0; t < T; ++t) {
        const auto vl = lead_speed.select(1, t);
        const auto raw = lstm_features_t(st.gap_m, st.speed_mps, vl, phi_cols, feature_idm);
        auto x = (raw - mean) * inv_std;
        if (noise_std > 0) x = x + noise_std * torch::randn_like(x);
        const auto a_cmd = envelope_accel_upper(net->forward(x.unsqueeze(1), st.h, st.c), a_hi, env).squeeze(1);
        const auto a = safety_filter_t(st.gap_m, st.speed_mps, vl, a_cmd, filter, dt_s);
        gaps.push_back(st.gap_m);
        // The closest command the envelope allows to the calibrated human's answer.
        label.push_back(torch::minimum(raw.select(1, 9).clamp_min(env.a_min_mps2), a_hi).detach());
        command.push_back(a_cmd);
        applied.push_back(a);
        st.speed_mps = (st.speed_mps + a * dt_s).clamp_min(0.0);
        st.gap_m = st.gap_m + (lead_speed.select(1, t + 1) - st.speed_mps) * dt_s;
    }
    return {torch::stack(applied, 1), torch::stack(command, 1), torch::stack(label, 1), torch::stack(gaps, 1)};
}

FollowerIdmTensors::FollowerIdmTensors(const std::vector<IdmParams>& p) {
    const auto column = [&](double IdmParams::*field) {
        std::vector<float> out;
        for (const auto& q : p) out.push_back(static_cast<float>(q.*field));
        return torch::tensor(out);
    };
    v0 = column(&IdmParams::v0_mps);
    a_max = column(&IdmParams::a_max_mps2);
    b = column(&IdmParams::b_mps2);
    s0 = column(&IdmParams::s0_m);
    tau = column(&IdmParams::tau_s);
    delta = column(&IdmParams::delta);
}

RolloutResult svo_rollout(const torch::Tensor& a, const torch::Tensor& v_av0, const torch::Tensor& v_f0,
                          const torch::Tensor& gap_f0, const FollowerIdmTensors& idm, double dt_s, int tail_ticks) {
    const auto B = a.size(0);
    const auto T = a.size(1);
    const auto F = v_f0.size(1);
    constexpr std::int64_t kSub = kRolloutSubTicks;
    const double dt_roll = kSub * dt_s;
    // AV: its speed integrates the predicted accelerations tick by tick, then is held for the tail.
    const auto v_av = (v_av0.unsqueeze(1) + dt_s * torch::cumsum(a, 1)).clamp_min(0.0);  // [B, T]
    const auto v_start = torch::cat({v_av0.unsqueeze(1), v_av.narrow(1, 0, T - 1)}, 1);  // speed at tick start
    const std::int64_t k_window = T / kSub;
    const std::int64_t k_tail = tail_ticks / kSub;
    const auto v_end = v_av.select(1, T - 1).unsqueeze(1);
    // Per rollout step: the AV's speed at the step start (IDM input of follower 0) and its displacement.
    const auto lead_speed = torch::cat({v_start.reshape({B, k_window, kSub}).select(2, 0), v_end.expand({B, k_tail})}, 1);
    const auto lead_disp = torch::cat({v_av.reshape({B, k_window, kSub}).sum(2) * dt_s, v_end.expand({B, k_tail}) * dt_roll}, 1);
    const auto sqrt_ab = 2.0 * torch::sqrt(idm.a_max * idm.b);
    const auto inv_v0 = 1.0 / idm.v0;
    auto v_f = v_f0;
    // Measured gaps can be slightly negative (GNSS noise): start the rollout from at least 1 m.
    auto gap = gap_f0.clamp_min(1.0);
    std::vector<torch::Tensor> speeds;
    for (std::int64_t k = 0; k < k_window + k_tail; ++k) {
        const auto v_lead = torch::cat({lead_speed.narrow(1, k, 1), v_f.narrow(1, 0, F - 1)}, 1);
        const auto s_star = idm.s0 + v_f * idm.tau + v_f * (v_f - v_lead) / sqrt_ab;
        const auto a_f = idm.a_max * (1.0 - torch::pow(v_f * inv_v0, idm.delta) - (s_star / gap.clamp_min(0.5)).pow(2));
        v_f = (v_f + a_f * dt_roll).clamp_min(0.0);
        const auto leader_disp = torch::cat({lead_disp.narrow(1, k, 1), v_f.narrow(1, 0, F - 1) * dt_roll}, 1);
        gap = gap + leader_disp - v_f * dt_roll;
        speeds.push_back(v_f);
    }
    const auto dev = 0.5 * (torch::stack(speeds, 1) - idm.v0).pow(2);  // [B, K, F]
    return {0.5 * a.pow(2).mean(1), dev.mean({1, 2})};
}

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

TrainSummary train_svo(const PlatoonData& data, const TrainOptions& opt, const std::string& model_path,
                       const std::string& report_dir, const std::string& golden_path,
                       const std::string& command_line) {
    const auto t_start = std::chrono::steady_clock::now();
    const auto elapsed_s = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    };
    torch::manual_seed(opt.seed);
    torch::set_num_threads(opt.threads);
    std::mt19937_64 rng(opt.seed);
    if (data.train.empty() || data.validation.empty() || data.test.empty())
        throw std::runtime_error("training data: empty train, validation or test split");
    const double dt_s = data.train.front().dt_s;
    const int P = opt.piece_windows * kSeqLen;
    const Norm norm = make_norm(data.train, data.av_idm);
    const Pieces train = make_pieces(data.train, P, opt.max_train_pieces, norm, opt.train_piece_stride);
    const Pieces val = make_pieces(data.validation, P, opt.max_train_pieces, norm, opt.val_piece_stride);
    const Pieces test = make_pieces(data.test, P, opt.max_train_pieces, norm);
    if (train.n == 0 || val.n == 0 || test.n == 0)
        throw std::runtime_error("training data: a split has no piece of " + std::to_string(P) + " ticks");
    const FollowerIdmTensors idm(data.follower_idm);

    Context ctx;
    ctx.net = SvoNet(opt.dropout);
    ctx.norm = &norm;
    ctx.idm = &idm;
    ctx.dt_s = dt_s;
    ctx.opt = opt;

    // Normalisers of U: mean values with the human's own accelerations on the training set.
    {
        torch::NoGradGuard no_grad;
        double su = 0, sc = 0, n = 0;
        for (std::int64_t w0 = 0; w0 + kSeqLen <= P; w0 += kSeqLen) {
            const auto ro = svo_rollout(train.target.narrow(1, w0, kSeqLen), train.av_speed.select(1, w0),
                                        train.f_speed.select(1, w0), train.f_gap.select(1, w0), idm, dt_s,
                                        opt.tail_ticks);
            su += ro.u_self.sum().item<double>();
            sc += ro.u_coll.sum().item<double>();
            n += static_cast<double>(train.n);
        }
        ctx.ref_self = std::max(su / n, 1e-9);
        ctx.ref_coll = std::max(sc / n, 1e-9);
    }
    const std::vector<double> train_groups = {-1.0, 0.0, kPi / 4, kPi / 2};
    // Floors: a term's mean counts as at least kWeightFloor and at least 10 % of its initial mean,
    // so a term that training drives towards 0 (jerk, hinge) gains at most 10x weight.
    Accum floors(train_groups.size());
    floors.windows = 1;
    floors.pred = floors.svo = floors.smooth = floors.trend = kWeightFloor;
    const auto weights_from = [&floors](const Accum& a) {
        const double n = std::max(a.windows, 1.0);
        LossWeights w;
        w.pred = 1.0 / std::max(a.pred / n, floors.pred);
        w.svo = 1.0 / std::max(a.svo / n, floors.svo);
        w.smooth = 1.0 / std::max(a.smooth / n, floors.smooth);
        w.trend = 1.0 / std::max(a.trend / n, floors.trend);
        return w;
    };
    const Accum initial = evaluate(ctx, train, train_groups, true, LossWeights{});
    floors.pred = std::max(kWeightFloor, 0.1 * initial.pred / initial.windows);
    floors.svo = std::max(kWeightFloor, 0.1 * initial.svo / initial.windows);
    // Jerk is judged at the human's scale: the untrained network's output is nearly constant, so
    // 10 % of its initial jerk would make smoothness outweigh imitation.
    const auto human_jerk = (train.target.narrow(1, 1, P - 1) - train.target.narrow(1, 0, P - 1)) / dt_s;
    const double human_jerk_ms = human_jerk.pow(2).mean().item<double>();
    floors.smooth = std::max({kWeightFloor, 0.1 * initial.smooth / initial.windows, human_jerk_ms});
    floors.trend = std::max(kWeightFloor, 0.1 * initial.trend / initial.windows);
    // The epoch-1 (and validation) weights use these floors too: before, they were taken with the
    // bare 0.01 floor, so the untrained net's near-zero jerk gave L_smooth a weight of 100 that froze
    // the output to a constant in epoch 1 and made the validation objective reject any responsive model.
    const LossWeights w_fixed = weights_from(initial);
    TrainSummary summary;
    {
        const Accum ini = evaluate(ctx, train, train_groups, true, w_fixed);
        summary.initial_objective = ini.total / ini.windows;
    }
    LossWeights w = w_fixed;

    torch::optim::AdamW optimizer(ctx.net->parameters(),
                                  torch::optim::AdamWOptions(opt.lr).weight_decay(opt.weight_decay));
    double lr = opt.lr;
    double best_val = std::numeric_limits<double>::infinity();
    bool best_trend_ok = false;
    int best_epoch = 0, since_best = 0, since_lr = 0;
    std::vector<torch::Tensor> best = snapshot(ctx.net);
    std::ostringstream csv;
    csv << "epoch,lr,train_total,train_pred,train_svo,train_smooth,train_trend,w_pred,w_svo,w_smooth,w_trend,"
           "val_objective,val_rmse_mps2,val_trends_hold,"
           "val_u_self_0,val_u_self_pi6,val_u_self_pi4,val_u_self_pi3,val_u_self_pi2,"
           "val_u_coll_0,val_u_coll_pi6,val_u_coll_pi4,val_u_coll_pi3,val_u_coll_pi2,seconds\n";
    std::uniform_real_distribution<double> uni(0.0, kPi / 2);
    std::string stop_reason = "max_epochs";
    for (int epoch = 1; epoch <= opt.max_epochs; ++epoch) {
        std::vector<std::int64_t> order(static_cast<std::size_t>(train.n));
        for (std::int64_t i = 0; i < train.n; ++i) order[static_cast<std::size_t>(i)] = i;
        std::shuffle(order.begin(), order.end(), rng);
        const std::int64_t rounds = (train.n + kBatchLanes - 1) / kBatchLanes;
        Accum acc(train_groups.size());
        for (std::int64_t r = 0; r < rounds; ++r) {
            std::vector<std::int64_t> lanes;
            std::vector<float> lane_phi;
            for (int k = 0; k < kBatchLanes; ++k) {
                lanes.push_back(order[static_cast<std::size_t>((r * kBatchLanes + k) % train.n)]);
                const bool grid = (rng() & 1) == 0;
                lane_phi.push_back(static_cast<float>(grid ? kGridPhis[rng() % kGridPhis.size()] : uni(rng)));
            }
            run_round(ctx, train, lanes, lane_phi, train_groups, true, w, &optimizer, acc);
        }
        const Accum va = evaluate(ctx, val, train_groups, true, w_fixed);
        const double val_obj = va.total / va.windows;
        const double val_rmse = std::sqrt(va.sq_err[1] / va.count[1] + va.sq_err[2] / va.count[2] +
                                          va.sq_err[3] / va.count[3]) / std::sqrt(3.0);
        // Both trends on the validation split at the report grid (model selection, below).
        const Accum v5 = evaluate(ctx, val, kReportPhis, false, w_fixed);
        const bool val_trends = trends_of(v5).both();
        const double n = acc.windows;
        csv << epoch << ',' << fmt(lr) << ',' << fmt(acc.total / n) << ',' << fmt(acc.pred / n) << ','
            << fmt(acc.svo / n) << ',' << fmt(acc.smooth / n) << ',' << fmt(acc.trend / n) << ',' << fmt(w.pred)
            << ',' << fmt(w.svo) << ',' << fmt(w.smooth) << ',' << fmt(w.trend) << ',' << fmt(val_obj) << ','
            << fmt(val_rmse) << ',' << (val_trends ? 1 : 0) << ',';
        for (std::size_t g = 0; g < kReportPhis.size(); ++g) csv << fmt(v5.u_self[g] / v5.u_windows[g]) << ',';
        for (std::size_t g = 0; g < kReportPhis.size(); ++g) csv << fmt(v5.u_coll[g] / v5.u_windows[g]) << ',';
        csv << fmt(elapsed_s(), "%.1f") << '\n';
        summary.train_total_per_epoch.push_back(acc.total / n);
        summary.train_pred_per_epoch.push_back(acc.pred / n);
        summary.epochs_run = epoch;
        if (opt.verbose) {
            std::cerr << "epoch " << epoch << " lr " << lr << " train " << acc.total / n << " pred "
                      << acc.pred / n << " svo " << acc.svo / n << " smooth " << acc.smooth / n << " trend "
                      << acc.trend / n << " val " << val_obj << " val_rmse " << val_rmse << " val_trends "
                      << (val_trends ? "hold" : "fail") << " (U_self";
            for (std::size_t g = 0; g < kReportPhis.size(); ++g) std::cerr << ' ' << v5.u_self[g] / v5.u_windows[g];
            std::cerr << "; U_coll";
            for (std::size_t g = 0; g < kReportPhis.size(); ++g) std::cerr << ' ' << v5.u_coll[g] / v5.u_windows[g];
            std::cerr << ") t " << elapsed_s() << " s\n";
        }
        w = weights_from(acc);
        // Selection: an epoch whose validation trends hold beats any whose do not; among equals the
        // lower validation objective wins. Reduce-on-plateau and early stopping count from the best.
        const bool better = (val_trends && !best_trend_ok) ||
                            (val_trends == best_trend_ok && val_obj < best_val - 1e-6);
        if (better) {
            best_val = val_obj;
            best_trend_ok = val_trends;
            best_epoch = epoch;
            best = snapshot(ctx.net);
            since_best = since_lr = 0;
        } else {
            ++since_best;
            if (++since_lr > opt.lr_patience && lr > opt.min_lr) {
                lr = std::max(lr * opt.lr_factor, opt.min_lr);
                for (auto& group : optimizer.param_groups())
                    static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
                since_lr = 0;
            }
        }
        if (since_best >= opt.early_stop_patience) {
            stop_reason = "early stopping (no validation improvement for " + std::to_string(since_best) + " epochs)";
            break;
        }
        if (elapsed_s() > opt.max_minutes * 60.0) {
            stop_reason = "time limit";
            break;
        }
    }
    restore(ctx.net, best);
    summary.best_epoch = best_epoch;
    {
        const Accum fin = evaluate(ctx, train, train_groups, true, w_fixed);
        summary.final_objective = fin.total / fin.windows;
    }
    const double train_seconds = elapsed_s();

    // Test split at the report grid.
    const Accum te = evaluate(ctx, test, kReportPhis, false, w_fixed);
    std::vector<double> rmse, u_self, u_coll;
    for (std::size_t g = 0; g < kReportPhis.size(); ++g) {
        rmse.push_back(std::sqrt(te.sq_err[g] / te.count[g]));
        u_self.push_back(te.u_self[g] / te.u_windows[g]);
        u_coll.push_back(te.u_coll[g] / te.u_windows[g]);
    }
    const Trends test_trends = trends_of(te);
    const LstmEnvelope env = ctx.env;
    std::vector<std::pair<std::string, std::string>> meta = {
        {"trained_by", "tools/train l2d-train (libtorch " L2D_TORCH_VERSION ")"},
        {"command", command_line},
        {"seed", std::to_string(opt.seed)},
        {"data_train_ticks", std::to_string(train.n * P)},
        {"train_piece_stride_ticks", std::to_string(opt.train_piece_stride > 0 ? opt.train_piece_stride : P)},
        {"data_validation_ticks", std::to_string(val.n * P)},
        {"data_test_ticks", std::to_string(test.n * P)},
        {"follower_idm", data.idm_source},
        {"seq_len", std::to_string(kSeqLen)},
        {"batch_lanes", std::to_string(kBatchLanes)},
        {"rollout_horizon_ticks", std::to_string(kSeqLen + opt.tail_ticks)},
        {"closed_loop", opt.closed_loop ? "1" : "0"},
        {"start_perturb_share", fmt(opt.start_perturb_share)},
        {"closed_loop_pred_share", fmt(opt.closed_loop_pred_share)},
        {"loss_alpha_beta_gamma", fmt(opt.alpha) + " " + fmt(opt.beta) + " " + fmt(opt.gamma)},
        {"u_self_ref_m2ps4", fmt(ctx.ref_self)},
        {"u_coll_ref_m2ps2", fmt(ctx.ref_coll)},
        {"epochs_run", std::to_string(summary.epochs_run)},
        {"best_epoch", std::to_string(best_epoch)},
        {"test_rmse_mps2_phi_pi4", fmt(rmse[2])},
        {"train_seconds", fmt(train_seconds, "%.1f")},
    };
    LstmModelData model = export_model(ctx.net, norm.mean, norm.std_dev, env, dt_s, meta);
    model.feature_idm = norm.feature_idm;
    const std::string model_text = format_lstm_model(model);
    data::write_file_atomically(model_path, model_text);

    const std::string stem = std::filesystem::path(model_path).stem().string();
    if (!report_dir.empty()) {
        std::filesystem::create_directories(report_dir);
        data::write_file_atomically(report_dir + "/" + stem + "_epochs.csv", csv.str());
        std::ostringstream md;
        md << "# Training report: " << std::filesystem::path(model_path).filename().string() << "\n\n"
           << "Written by `l2d-train` (tools/train). Command: `" << command_line << "`\n\n"
           << "- Data: " << data.train.size() << " train / " << data.validation.size() << " validation / "
           << data.test.size() << " test stretches (chronological per file 70/15/15 %), dt = " << fmt(dt_s)
           << " s; pieces of " << P << " ticks: " << train.n << " train, " << val.n << " validation, " << test.n
           << " test (training pieces start every "
           << (opt.train_piece_stride > 0 ? opt.train_piece_stride : P) << " ticks, so they overlap when that is below "
           << P << "; " << (train.n + kBatchLanes - 1) / kBatchLanes * opt.piece_windows
           << " optimiser steps per epoch; lr patience " << opt.lr_patience << " epochs).\n"
           << "- Followers' IDM: " << data.idm_source << ".\n"
           << "- Training pass: "
           << (opt.closed_loop ? "closed loop (the AV driven by the network from its own gap and speed, envelope and "
                                 "safety filter, state carried over the piece; " +
                                     fmt(100.0 * opt.start_perturb_share, "%.0f") +
                                     " % of the training lanes start off the human's state; share of L_pred on the AV's "
                                     "own states " + fmt(opt.closed_loop_pred_share) + ")"
                               : std::string("open loop (the human's states)"))
           << ".\n"
           << "- Sequence length " << kSeqLen << ", batch " << kBatchLanes << " lanes (x4 phi groups), rollout horizon H = "
           << kSeqLen + opt.tail_ticks << " ticks (" << fmt((kSeqLen + opt.tail_ticks) * dt_s, "%.2f") << " s).\n"
           << "- Loss weights alpha, beta, gamma = " << opt.alpha << ", " << opt.beta << ", " << opt.gamma
           << "; AdamW lr " << opt.lr << " wd " << opt.weight_decay << ", clip " << opt.grad_clip
           << ", noise " << opt.input_noise_std << " (inputs) / " << opt.accel_noise_std << " m/s^2, dropout "
           << opt.dropout << ", seed " << opt.seed << ".\n"
           << "- Epochs run: " << summary.epochs_run << " (" << stop_reason << "), best (restored) epoch "
           << best_epoch << ", best validation objective " << fmt(best_val) << " (selection: lowest validation "
              "objective among epochs whose validation trends hold over the report grid; that epoch's hold: "
           << (best_trend_ok ? "yes" : "no, none did") << "; validation pieces start every "
           << (opt.val_piece_stride > 0 ? opt.val_piece_stride : P) << " ticks; L_trend margins on log U: "
           << opt.trend_margin_self << " (U_self), " << opt.trend_margin_coll << " (U_coll)).\n"
           << "- Reference IDM of feature 9 (idm_accel_mps2, the AV-role human v2): v0 " << fmt(norm.feature_idm.v0_mps)
           << " m/s, a " << fmt(norm.feature_idm.a_max_mps2) << " m/s^2, b " << fmt(norm.feature_idm.b_mps2)
           << " m/s^2, s0 " << fmt(norm.feature_idm.s0_m) << " m, T " << fmt(norm.feature_idm.tau_s) << " s, delta "
           << fmt(norm.feature_idm.delta) << ".\n"
           << "- Training time: " << fmt(train_seconds, "%.1f") << " s wall clock on " << opt.threads
           << " threads (" << fmt(train_seconds / 60.0, "%.2f") << " min).\n\n"
           << "## Test split\n\n"
           << "U_self = mean a_AV^2/2 [m^2/s^4] over the windows; U_coll = mean (v_f - v0_f)^2/2 [m^2/s^2] over the "
              "followers of the closed-loop IDM rollout (H ticks per window).\n\n"
           << (opt.closed_loop
                   ? "U_self, U_coll, the gaps and the filter share come from the closed-loop pass (the AV driven by "
                     "the network from the measured start of each piece; safety filter on); the RMSE from the open-loop "
                     "pass on the human's states.\n\n"
                   : "Open-loop training: U_self and U_coll from the network's accelerations on the human's states.\n\n")
           << "| phi | prediction RMSE (m/s^2) | U_self | U_coll | AV mean gap (m) | AV min gap (m) | filtered ticks |\n"
              "|---|---|---|---|---|---|---|\n";
        const char* names[] = {"0", "pi/6", "pi/4", "pi/3", "pi/2"};
        for (std::size_t g = 0; g < kReportPhis.size(); ++g) {
            md << "| " << names[g] << " | " << fmt(rmse[g], "%.4f") << " | " << fmt(u_self[g], "%.5f") << " | "
               << fmt(u_coll[g], "%.4f") << " | ";
            if (opt.closed_loop)
                md << fmt(te.cl_gap_sum[g] / te.count[g], "%.2f") << " | " << fmt(te.cl_gap_min[g], "%.2f") << " | "
                   << fmt(100.0 * te.cl_filtered[g] / te.count[g], "%.1f") << " % |\n";
            else
                md << "- | - | - |\n";
        }
        md << "\nU_self non-decreasing in phi: " << (test_trends.self_up ? "yes" : "NO")
           << "; U_coll non-increasing in phi: " << (test_trends.coll_down ? "yes" : "NO") << ".\n\n"
           << "Per-epoch losses: `" << stem << "_epochs.csv`.\n";
        data::write_file_atomically(report_dir + "/" + stem + "_report.md", md.str());
    }

    if (!golden_path.empty()) {
        // Real test sequences at several phi through the training forward (windows of 15, carried state).
        torch::NoGradGuard no_grad;
        const std::vector<double> golden_phis = {0.0, 0.3, kPi / 4, 1.2, kPi / 2};
        std::vector<std::vector<float>> rec(golden_phis.size());
        Accum dummy(golden_phis.size());
        run_round(ctx, test, {0}, {0.0f}, golden_phis, false, w_fixed, nullptr, dummy, &rec);
        const PlatoonRun* first = nullptr;  // the run test piece 0 was cut from
        for (const auto& run : data.test)
            if (run.size() >= static_cast<std::size_t>(P)) {
                first = &run;
                break;
            }
        const PlatoonRun& r = *first;
        std::ostringstream g;
        char buf[160];
        std::snprintf(buf, sizeof buf, "model %s fnv1a64 %016llx\n",
                      std::filesystem::path(model_path).filename().string().c_str(),
                      static_cast<unsigned long long>(fnv1a64(model_text)));
        g << "L2DG 1\n# Parity golden of the LSTM SVO model: inputs of a real test sequence and libtorch outputs\n"
          << "# of the training forward (windows of 15 ticks, state carried). Lines: gap_m speed_mps "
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
        data::write_file_atomically(golden_path, g.str());
    }
    summary.seconds = elapsed_s();
    return summary;
}

}  // namespace l2d::train
