// The laws of deployment for training in libtorch (differentiable, batched over rows), and the
// closed-loop rollouts built from them:
//   SvoNet               the network of controller/lstm_model.h (plus dropout, training only)
//   envelope_*           lstm_envelope_acceleration_mps2  } the templated laws of controller/,
//   lstm_features_t      lstm_sensing_features            } instantiated with torch::Tensor
//   safety_filter_t      safety_filter_law_mps2           } (tools/train/torch_number_ops.h): one
//   idm_accel_t          idm_acceleration_mps2            } law for the bridge and training
//   follower_start       idm_equilibrium_gap_law_m        } (tests/controller/lstm_train_test.cpp
//                                                           checks the two number types agree)
// and the differentiable closed-loop platoon rollout the social term is computed from
// (platoon_rollout below) and its closed twin on a ring road (ring_rollout). Units: m, m/s, m/s^2, s; every tensor is float32.
#pragma once

#include "controller/idm.h"
#include "controller/lstm_model.h"
#include "controller/safety_filter.h"

#include <torch/torch.h>

#include <vector>

namespace l2d::train {

struct SvoNetImpl : torch::nn::Module {
    explicit SvoNetImpl(double dropout);
    /// x [B, T, 10] normalised; h, c [1, B, 64] updated in place; returns z_out [B, T].
    torch::Tensor forward(const torch::Tensor& x, torch::Tensor& h, torch::Tensor& c);
    /// One tick of the same network from x [B, 10] with h, c [B, 64] (updated in place); returns
    /// z_out [B]. The LSTM cell written out (PyTorch gate order i, f, g, o) on the module's own
    /// weights: the same arithmetic as forward(), without the per-call cost of the sequence module.
    torch::Tensor step(const torch::Tensor& x, torch::Tensor& h, torch::Tensor& c);
    torch::nn::LSTM lstm{nullptr};
    torch::nn::Linear ff1{nullptr}, ff2{nullptr}, out{nullptr};
    torch::nn::Dropout drop{nullptr};

private:
    /// The LSTM's parameters for step(), looked up once (they are updated in place by the
    /// optimiser and by restore, so these handles stay current).
    torch::Tensor w_ih_, w_hh_, b_ih_, b_hh_;
};
TORCH_MODULE(SvoNet);

/// The envelope of controller/lstm_model.h: t = tanh(z), a = a_hi(phi) t (t >= 0) or -a_lo t; z [B, T], phi [B].
torch::Tensor envelope_accel(const torch::Tensor& z, const torch::Tensor& phi, const LstmEnvelope& env);
/// The same from a_hi(phi) [B] already at hand (envelope_upper); z [B, T] or [B].
torch::Tensor envelope_accel_upper(const torch::Tensor& z, const torch::Tensor& a_hi, const LstmEnvelope& env);
/// a_hi(phi) = a_max0 + a_max_gain sin(phi) [m/s^2], phi [B].
torch::Tensor envelope_upper(const torch::Tensor& phi, const LstmEnvelope& env);

/// Features 3-5 (phi, cos phi, sin phi) of phi [R]: [R, 3], once per piece (phi is constant over it).
torch::Tensor phi_feature_columns(const torch::Tensor& phi);

/// Raw features of lstm_features: gap s [m], speed v and leader speed v_l [m/s], each [R], and
/// phi_cols = phi_feature_columns(phi) [R, 3]; returns [R, 10].
torch::Tensor lstm_features_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl,
                              const torch::Tensor& phi_cols, const IdmParams& feature_idm);

/// SafetyFilter: min(a_cmd, a_safe(s, v, v_l)) [m/s^2] for a tick of dt_s; all [R].
torch::Tensor safety_filter_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl,
                              const torch::Tensor& a_cmd, const SafetyFilterParams& params, double dt_s);

/// IDM parameters of F vehicles as tensors [F] (or one set broadcast over rows).
/// Fields named as IdmParams' (units in the names), so that the templated IDM of controller/idm.h
/// reads either.
struct IdmTensors {
    torch::Tensor v0_mps, a_max_mps2, b_mps2, s0_m, tau_s, delta;
    explicit IdmTensors(const std::vector<IdmParams>& params);
};

/// idm_acceleration_mps2 (with its 0.01 m gap floor) for gap, v, v_l of shape [R, F] (or [R] with
/// F = 1 parameters); speeds must be >= 0.
torch::Tensor idm_accel_t(const IdmTensors& p, const torch::Tensor& gap, const torch::Tensor& v,
                          const torch::Tensor& vl);

/// The dynamic gap band the AV is trained to stay in (gap discipline, as deployed smoothing
/// controllers have): s_min(v) = min_gap_m + min_time_gap_s v (no tailgating) and
/// s_max(v) = max_gap_m + max_time_gap_s v (no gap that invites cut-ins and costs throughput).
struct GapBand {
    double min_gap_m = 3.0;
    double min_time_gap_s = 1.0;
    double max_gap_m = 15.0;
    double max_time_gap_s = 3.0;
};

/// Distance outside the band, relu(s_min - s) + relu(s - s_max) [m], elementwise: linear, so that a
/// lane that starts far outside (exploration) does not outweigh the many ticks just outside it.
torch::Tensor gap_band_penalty_t(const torch::Tensor& s, const torch::Tensor& v, const GapBand& band);

/// Deceleration [m/s^2] the AV would need to match its leader's speed before the gap closes to
/// margin_m: (v - v_l)^2 / (2 (s - margin)) when closing in (v > v_l), else 0; s - margin floored at
/// 0.5 m. Elementwise. A state the AV should not get into when it exceeds a comfortable braking.
torch::Tensor closing_decel_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl, double margin_m);

/// What drives the AV in a rollout: the network (deployment) or, net == nullptr, the human model
/// `label_idm` (the human-AV baseline that normalises the utilities).
struct RolloutPolicy {
    SvoNet* net = nullptr;
    torch::Tensor phi;             ///< [R]
    torch::Tensor mean, inv_std;   ///< [10] feature normalisation
    IdmParams feature_idm;         ///< reference IDM of feature 9
    LstmEnvelope env;
    double input_noise_std = 0.0;  ///< on normalised inputs (training only)
};

/// A human driving the AV of `rows` rows (net == nullptr; pass `human` as the rollout's
/// label_idm): an envelope that never binds an IDM human (-9 m/s^2, SUMO's emergency braking, up to
/// its a_max), as the ring benchmark's human AV drives.
RolloutPolicy human_policy(std::int64_t rows, const IdmParams& human);

/// Start of a rollout, all [R] (followers [R, F]).
struct RolloutStart {
    torch::Tensor av_gap_m, av_speed_mps;
    torch::Tensor f_gap_m, f_speed_mps;  ///< followers behind the AV, [R, F], follower 0 right behind it
};

struct RolloutResult {
    torch::Tensor av_accel;    ///< [R, T] applied (after the safety filter) [m/s^2]
    torch::Tensor net_accel;   ///< [R, T] the policy's command [m/s^2]
    torch::Tensor label_accel; ///< [R, T] label_idm at the AV's own state, clipped to the envelope (detached)
    torch::Tensor av_gap_m;    ///< [R, T] gap at each tick's start [m]
    torch::Tensor av_speed_mps;///< [R, T] speed at each tick's start [m/s]
    torch::Tensor lead_speed_mps;///< [R, T] the leader's speed at each tick's start [m/s]
    torch::Tensor f_speed_mps; ///< [R, T, F] followers' speeds after each tick
    torch::Tensor f_accel;     ///< [R, T, F] followers' accelerations [m/s^2]
    torch::Tensor f_gap_m;     ///< [R, T, F] followers' gaps after each tick [m]
    RolloutStart end;          ///< the state after the last tick (a start for a continuation)
};

/// The closed-loop platoon over T = lead_speed.size(1) - 1 ticks of dt_s, exactly as the engines
/// step it (semi-implicit Euler, controller/ and bridge/euler_engine.h): each tick the AV's features
/// come from its own gap and speed and the measured leader speed, its command goes through the
/// envelope and the safety filter; followers (IDM `followers`, one per column, follower k follows
/// k-1, follower 0 the AV, accelerations clipped at -9 m/s^2 like SUMO's) react to it. Per tick, with new speeds first:
///   v' = max(0, v + a dt),  s' = s + (v_leader' - v') dt.
/// Every tensor stays in the graph (no detach), so the gradient of anything computed from the
/// followers' speeds reaches the network through the whole horizon. lead_speed [R, T + 1] holds
/// the leader speed at each tick's start and after the last tick. h, c [R, 64] in/out (policy net).
RolloutResult platoon_rollout(const RolloutPolicy& policy, const RolloutStart& start,
                              const torch::Tensor& lead_speed, const IdmTensors& followers,
                              const IdmParams& label_idm, const SafetyFilterParams& filter, double dt_s,
                              torch::Tensor& h, torch::Tensor& c);

/// The same closed loop on a ring road of one lane: the AV's leader is the last follower (column
/// F - 1), whose speed replaces lead_speed, and its gap evolves like every other,
/// s' = s + (v_{F-1}' - v') dt; `ticks` ticks. humans: the F vehicles behind the AV (follower 0
/// right behind it). The gaps of start must close the ring (AV gap + sum of follower gaps = ring
/// length - vehicles x vehicle length). Everything stays in the graph, as in platoon_rollout.
RolloutResult ring_rollout(const RolloutPolicy& policy, const RolloutStart& start, std::int64_t ticks,
                           const IdmTensors& humans, const IdmParams& label_idm, const SafetyFilterParams& filter,
                           double dt_s, torch::Tensor& h, torch::Tensor& c);

/// Starts on K rings (ring_m [K] lengths [m]) of `vehicles` vehicles of vehicle_length_m, all
/// humans `human` (the AV, vehicle 0, too): evenly spaced at the equilibrium speed of the mean gap,
/// positions perturbed by a uniform +-perturb_m (torch's seeded generator; ring lengths kept), then
/// warm_ticks of dt_s with the human model driving the AV (IDM, the safety filter on it as in every
/// rollout, no envelope) so that stop-and-go waves form, as the ring benchmark does before its AV
/// takes over. Returns the state after the warm-up ([K] AV, [K, vehicles - 1] humans). Throws
/// std::invalid_argument for a ring whose mean gap is not above the human's s0.
RolloutStart ring_start(const std::vector<double>& ring_m, int vehicles, double vehicle_length_m,
                        const IdmParams& human, double perturb_m, std::int64_t warm_ticks,
                        const SafetyFilterParams& filter, double dt_s);

/// Followers' start behind an AV at speed v [R]: each at v, at its IDM equilibrium gap for v
/// (for v >= 0.95 v0, the gap at 0.95 v0), so that the platoon starts in steady following.
RolloutStart follower_start(const torch::Tensor& av_gap_m, const torch::Tensor& av_speed_mps,
                            const std::vector<IdmParams>& followers);

}  // namespace l2d::train
