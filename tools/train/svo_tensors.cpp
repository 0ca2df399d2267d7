#include "tools/train/svo_tensors.h"

#include "controller/kinematics.h"
#include "tools/train/torch_number_ops.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace l2d::train {

namespace {
constexpr double kFollowerEmergencyDecelMps2 = 9.0;
}  // namespace

SvoNetImpl::SvoNetImpl(double dropout) {
    lstm = register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(kLstmInputs, kLstmHidden).batch_first(true)));
    ff1 = register_module("ff1", torch::nn::Linear(kLstmHidden, kLstmFf));
    ff2 = register_module("ff2", torch::nn::Linear(kLstmFf, kLstmFf));
    out = register_module("out", torch::nn::Linear(kLstmFf, 1));
    drop = register_module("drop", torch::nn::Dropout(dropout));
    auto p = lstm->named_parameters(false);
    w_ih_ = p["weight_ih_l0"];
    w_hh_ = p["weight_hh_l0"];
    b_ih_ = p["bias_ih_l0"];
    b_hh_ = p["bias_hh_l0"];
}

torch::Tensor SvoNetImpl::forward(const torch::Tensor& x, torch::Tensor& h, torch::Tensor& c) {
    auto [seq, state] = lstm->forward(x, std::make_tuple(h, c));
    h = std::get<0>(state);
    c = std::get<1>(state);
    auto y = drop->forward(torch::relu(ff1->forward(seq)));
    y = drop->forward(torch::relu(ff2->forward(y)));
    return out->forward(y).squeeze(-1);
}

torch::Tensor SvoNetImpl::step(const torch::Tensor& x, torch::Tensor& h, torch::Tensor& c) {
    const auto gates = torch::addmm(b_ih_ + b_hh_, x, w_ih_.t()) + torch::mm(h, w_hh_.t());
    const auto ch = gates.chunk(4, 1);
    c = torch::sigmoid(ch[1]) * c + torch::sigmoid(ch[0]) * torch::tanh(ch[2]);
    h = torch::sigmoid(ch[3]) * torch::tanh(c);
    auto y = drop->forward(torch::relu(ff1->forward(h)));
    y = drop->forward(torch::relu(ff2->forward(y)));
    return out->forward(y).squeeze(-1);
}

torch::Tensor envelope_upper(const torch::Tensor& phi, const LstmEnvelope& env) {
    return env.a_max0_mps2 + env.a_max_gain_mps2 * torch::sin(phi);
}

torch::Tensor envelope_accel_upper(const torch::Tensor& z, const torch::Tensor& a_hi, const LstmEnvelope& env) {
    return lstm_envelope_acceleration_mps2(z, z.dim() == 2 ? a_hi.unsqueeze(1) : a_hi, env.a_min_mps2);
}

torch::Tensor envelope_accel(const torch::Tensor& z, const torch::Tensor& phi, const LstmEnvelope& env) {
    return envelope_accel_upper(z, envelope_upper(phi, env), env);
}

torch::Tensor phi_feature_columns(const torch::Tensor& phi) {
    return torch::stack({phi, torch::cos(phi), torch::sin(phi)}, 1);
}

torch::Tensor lstm_features_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl,
                              const torch::Tensor& phi_cols, const IdmParams& p) {
    const LstmSensingFeatures<torch::Tensor> f = lstm_sensing_features(s, v, vl, p);
    return torch::cat({torch::stack({f.gap_m, f.dv_mps, f.speed_mps}, 1), phi_cols,
                       torch::stack({f.headway_s, f.inv_gap_1pm, f.closing_rate_1ps, f.idm_gap_accel_mps2}, 1)},
                      1);
}

torch::Tensor safety_filter_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl,
                              const torch::Tensor& a_cmd, const SafetyFilterParams& q, double dt_s) {
    return safety_filter_law_mps2(q, s, v, vl, a_cmd, dt_s);
}

IdmTensors::IdmTensors(const std::vector<IdmParams>& p) {
    const auto column = [&](double IdmParams::*field) {
        std::vector<float> out;
        for (const auto& q : p) out.push_back(static_cast<float>(q.*field));
        return torch::tensor(out);
    };
    v0_mps = column(&IdmParams::v0_mps);
    a_max_mps2 = column(&IdmParams::a_max_mps2);
    b_mps2 = column(&IdmParams::b_mps2);
    s0_m = column(&IdmParams::s0_m);
    tau_s = column(&IdmParams::tau_s);
    delta = column(&IdmParams::delta);
}

torch::Tensor idm_accel_t(const IdmTensors& p, const torch::Tensor& gap, const torch::Tensor& v,
                          const torch::Tensor& vl) {
    return idm_acceleration_mps2(p, gap, v, vl);
}

torch::Tensor gap_band_penalty_t(const torch::Tensor& s, const torch::Tensor& v, const GapBand& band) {
    const auto lo = band.min_gap_m + band.min_time_gap_s * v;
    const auto hi = band.max_gap_m + band.max_time_gap_s * v;
    return torch::relu(lo - s) + torch::relu(s - hi);
}

torch::Tensor closing_decel_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl, double margin_m) {
    const auto closing = torch::relu(v - vl);
    return closing.pow(2) / (2.0 * (s - margin_m).clamp_min(0.5));
}

RolloutStart follower_start(const torch::Tensor& av_gap_m, const torch::Tensor& av_speed_mps,
                            const std::vector<IdmParams>& followers) {
    std::vector<torch::Tensor> gaps, speeds;
    for (const auto& p : followers) {
        gaps.push_back(idm_equilibrium_gap_law_m(p, av_speed_mps.clamp_max(0.95 * p.v0_mps)));
        speeds.push_back(av_speed_mps);
    }
    return {av_gap_m, av_speed_mps, torch::stack(gaps, 1), torch::stack(speeds, 1)};
}

namespace {

/// The rollout loop of platoon_rollout and ring_rollout: lead_speed [R, T + 1] drives the AV's
/// leader, or (undefined) the AV follows the last follower (a closed ring).
RolloutResult rollout(const RolloutPolicy& pol, const RolloutStart& start, const torch::Tensor& lead_speed,
                      std::int64_t T, const IdmTensors& followers, const IdmParams& label_idm,
                      const SafetyFilterParams& filter, double dt_s, torch::Tensor& h, torch::Tensor& c) {
    const bool ring = !lead_speed.defined();
    const auto F = start.f_speed_mps.size(1);
    const IdmTensors label({label_idm});
    const auto a_hi = envelope_upper(pol.phi, pol.env);
    const auto phi_cols = phi_feature_columns(pol.phi);
    auto s = start.av_gap_m, v = start.av_speed_mps;
    auto fs = start.f_gap_m, fv = start.f_speed_mps;
    std::vector<torch::Tensor> applied, command, labels, gaps, speeds, leads, f_speeds, f_accels, f_gaps;
    for (std::int64_t t = 0; t < T; ++t) {
        const auto vl = ring ? fv.select(1, F - 1) : lead_speed.select(1, t);
        const auto a_label = torch::minimum(idm_accel_t(label, s, v.clamp_min(0.0), vl).clamp_min(pol.env.a_min_mps2), a_hi)
                                 .detach();
        torch::Tensor a_cmd;
        if (pol.net) {
            const auto raw = lstm_features_t(s, v, vl, phi_cols, pol.feature_idm);
            auto x = (raw - pol.mean) * pol.inv_std;
            if (pol.input_noise_std > 0) x = x + pol.input_noise_std * torch::randn_like(x);
            a_cmd = envelope_accel_upper((*pol.net)->step(x, h, c), a_hi, pol.env);
        } else {
            a_cmd = a_label;
        }
        const auto a = safety_filter_t(s, v, vl, a_cmd, filter, dt_s);
        gaps.push_back(s);
        speeds.push_back(v);
        if (ring) leads.push_back(vl);  // a platoon's leader speeds are lead_speed itself
        labels.push_back(a_label);
        command.push_back(a_cmd);
        applied.push_back(a);
        // Followers see their leaders' speeds at the tick start (like the engines' IDM humans).
        const auto f_lead = torch::cat({v.unsqueeze(1), fv.narrow(1, 0, F - 1)}, 1);
        // Clipped at SUMO's emergency deceleration, as SUMO's IDM humans are (the paper's IDM can
        // ask for -4e4 m/s^2 at contact, which would swamp every loss).
        const auto fa = idm_accel_t(followers, fs, fv, f_lead).clamp_min(-kFollowerEmergencyDecelMps2);
        const auto v_new = semi_implicit_speed_mps(v, a, dt_s);
        const auto fv_new = semi_implicit_speed_mps(fv, fa, dt_s);
        const auto vl_new = ring ? fv_new.select(1, F - 1) : lead_speed.select(1, t + 1);
        s = s + (vl_new - v_new) * dt_s;
        fs = fs + (torch::cat({v_new.unsqueeze(1), fv_new.narrow(1, 0, F - 1)}, 1) - fv_new) * dt_s;
        v = v_new;
        fv = fv_new;
        f_speeds.push_back(fv);
        f_accels.push_back(fa);
        f_gaps.push_back(fs);
    }
    return {torch::stack(applied, 1),  torch::stack(command, 1),  torch::stack(labels, 1),
            torch::stack(gaps, 1),     torch::stack(speeds, 1),
            ring ? torch::stack(leads, 1) : lead_speed.narrow(1, 0, T),
            torch::stack(f_speeds, 1), torch::stack(f_accels, 1), torch::stack(f_gaps, 1),
            RolloutStart{s, v, fs, fv}};
}

}  // namespace

RolloutResult platoon_rollout(const RolloutPolicy& pol, const RolloutStart& start, const torch::Tensor& lead_speed,
                              const IdmTensors& followers, const IdmParams& label_idm,
                              const SafetyFilterParams& filter, double dt_s, torch::Tensor& h, torch::Tensor& c) {
    return rollout(pol, start, lead_speed, lead_speed.size(1) - 1, followers, label_idm, filter, dt_s, h, c);
}

RolloutResult ring_rollout(const RolloutPolicy& pol, const RolloutStart& start, std::int64_t ticks,
                           const IdmTensors& humans, const IdmParams& label_idm, const SafetyFilterParams& filter,
                           double dt_s, torch::Tensor& h, torch::Tensor& c) {
    return rollout(pol, start, torch::Tensor(), ticks, humans, label_idm, filter, dt_s, h, c);
}

RolloutPolicy human_policy(std::int64_t rows, const IdmParams& human) {
    RolloutPolicy pol;  // net == nullptr: the label model (the caller passes `human`) drives
    pol.phi = torch::zeros({rows});
    pol.env.a_min_mps2 = -kFollowerEmergencyDecelMps2;
    pol.env.a_max0_mps2 = human.a_max_mps2;
    pol.env.a_max_gain_mps2 = 0.0;
    return pol;
}

RolloutStart ring_start(const std::vector<double>& ring_m, int vehicles, double vehicle_length_m,
                        const IdmParams& human, double perturb_m, std::int64_t warm_ticks,
                        const SafetyFilterParams& filter, double dt_s) {
    const auto K = static_cast<std::int64_t>(ring_m.size());
    std::vector<float> gap0, speed0;
    for (double L : ring_m) {
        const double g = L / vehicles - vehicle_length_m;
        if (!(g > human.s0_m)) throw std::invalid_argument("ring_start: a ring of " + std::to_string(L) +
                                                           " m has no room for its vehicles");
        gap0.push_back(static_cast<float>(g));
        speed0.push_back(static_cast<float>(idm_equilibrium_speed_mps(human, g)));
    }
    // Positions shifted by u_i (uniform +-perturb_m): the gap ahead of vehicle i changes by
    // u_{i-1} - u_i (vehicle 0, the AV, is led by vehicle n-1), so every ring keeps its length.
    const auto u = (torch::rand({K, vehicles}) * 2.0 - 1.0) * perturb_m;
    const auto gaps = torch::tensor(gap0).unsqueeze(1) + torch::roll(u, 1, 1) - u;
    const auto speeds = torch::tensor(speed0).unsqueeze(1).expand({K, vehicles}).clone();
    RolloutStart st{gaps.select(1, 0).clone(), speeds.select(1, 0).clone(), gaps.narrow(1, 1, vehicles - 1).clone(),
                    speeds.narrow(1, 1, vehicles - 1).clone()};
    if (warm_ticks == 0) return st;
    torch::NoGradGuard no_grad;
    torch::Tensor h, c;
    const IdmTensors humans(std::vector<IdmParams>(static_cast<std::size_t>(vehicles - 1), human));
    return ring_rollout(human_policy(K, human), st, warm_ticks, humans, human, filter, dt_s, h, c).end;
}

}  // namespace l2d::train
