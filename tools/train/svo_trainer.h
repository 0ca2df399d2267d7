// libtorch training of the LSTM SVO controller (network and file format: controller/lstm_model.h).
//
// Semantics shared with deployment (stateful truncated BPTT): each run of the data is cut into
// pieces of kPieceWindows consecutive windows of kSeqLen = 15 ticks. A batch is 64 lanes, each
// lane one piece; the lane's (h, c) starts at zero at the start of its piece and is carried,
// detached, from one window to the next, exactly as the controller carries it from tick to tick
// from the start of a run. phi is constant over a piece, as it is over a run. Stepping the Eigen
// network tick by tick over a long sequence therefore reproduces the training forward; the parity
// golden file (written from this very forward) and its ctest check it.
//
// Two passes per window share the network (each with its own carried state):
//   open loop   the human's measured states (s, dv, v) as inputs: L_pred's imitation term and the
//               parity golden file;
//   closed loop (default; --open-loop turns it off) the AV drives itself, as in deployment
//               (closed_loop_window below): from the human's measured gap and speed at the start of
//               the piece, each tick its inputs come from its own gap and speed and the measured
//               leader speed, its command goes through the envelope and the safety filter
//               (controller/safety_filter.h, default parameters, on in deployment too), and its
//               gap and speed are integrated like the engines; its state is carried (detached)
//               from window to window over the 10 s piece, so a window starts where the AV's own
//               earlier actions left it (a selfish AV that lags behind meets the large gap it made).
//               Exploration: half the training lanes (start_perturb_share) start off the human's
//               state (gap x 0.5-2.7, speed x 0-1) so that lags and standstills are visited;
//               validation and test lanes start from the measured state.
// Loss per window = alpha w_pred L_pred + beta w_svo L_svo + gamma (w_smooth L_smooth + w_trend L_trend)
//   L_pred   mean squared error to the AV-role human's acceleration (open loop); with the closed
//            loop, the mean (closed_loop_pred_share) of that and the squared error, on the AV's own states, to the calibrated
//            human model's answer (feature 9: IDM of v2) clipped to the envelope at that phi: the
//            data holds no human answer for states the human never visited.
//   L_svo    mean over lanes of cos(phi) U_self/|U_self|_ref + sin(phi) U_coll/|U_coll|_ref, the refs being
//            the mean absolute values on the training set with the human's own accelerations.
//            U_self = mean over the window of a^2/2 (a: closed-loop accelerations after the filter,
//            or the open-loop ones). U_coll = mean over followers and rollout ticks of
//            (v_f - v0_f)^2/2 from a differentiable closed-loop rollout: the AV starts from its
//            (closed-loop) speed and integrates the same accelerations tick by tick for the 15 window
//            ticks, then keeps its speed for the tail (H = 15 + 75 = 90 ticks = 3 s: about two IDM
//            headways, long enough for the AV's window actions to reach the followers' speeds); the IDM
//            followers (calibrated parameters) start from their measured speeds and gaps (follower 0's
//            gap shifted by the closed-loop AV's drift from the human's position) and follow it,
//            semi-implicit Euler like the engines but with 0.1 s steps (kRolloutSubTicks, for training
//            speed): v <- max(0, v + a dt), gap <- gap + (leader displacement) - v dt with new speeds.
//   L_smooth mean squared jerk (a_t - a_{t-1})/dt of the AV within the window.
//   L_trend  hinge penalties relu(log U_self(p1) - log U_self(p2) + m_self) + relu(log U_coll(p2) -
//            log U_coll(p1) + m_coll) for (p1, p2) in {(0, pi/4), (pi/4, pi/2), (0, pi/2)}, U the lane
//            means of the same batch evaluated at those three phi. On log U the penalty is scale-free
//            (U_self is ~1e-2 of its reference, U_coll ~1), and the margin m asks for a factor e^m.
// Model selection: the restored epoch is the one with the lowest validation objective among the
// epochs whose validation U_self rises and U_coll falls over the report grid (0, pi/6 .. pi/2),
// or among all epochs if none does.
//   w_k = 1 / max(mean of term k over the previous epoch, floor_k) (epoch 1: an initial pass over the
//   training set), floor_k = max(0.01, 10 % of the term's initial mean), and for L_smooth also at
//   least the human's own mean squared jerk.
// Each batch holds 4 x 64 rows: the 64 lanes at their own phi (half grid values 0, pi/6, pi/4,
// pi/3, pi/2, half uniform in [0, pi/2]) and the same lanes at phi = 0, pi/4, pi/2 (for L_trend).
// Optimiser AdamW, gradient-norm clipping, reduce-on-plateau on the validation objective (the loss
// with the epoch-1 weights held fixed, no noise, no dropout), early stopping on it; Gaussian noise
// on the normalised inputs and on the accelerations fed to the rollout; all randomness seeded.
#pragma once

#include "controller/lstm_model.h"
#include "controller/safety_filter.h"
#include "tools/train/platoon_data.h"

#include <torch/torch.h>

#include <string>
#include <vector>

namespace l2d::train {

inline constexpr int kSeqLen = 15;
inline constexpr int kBatchLanes = 64;
/// The followers of the rollout are stepped every 3 ticks (0.1 s, the data's native rate).
inline constexpr int kRolloutSubTicks = 3;

struct TrainOptions {
    unsigned long seed = 20240605;
    int max_epochs = 40;
    int piece_windows = 20;         ///< windows of kSeqLen per piece (20 = 300 ticks = 10 s)
    /// Start-to-start distance of training pieces in ticks (0 = piece length, no overlap). Overlapping
    /// pieces (e.g. 75 ticks = a quarter piece) give more optimiser steps per epoch; validation and
    /// test pieces never overlap.
    int train_piece_stride = 0;
    /// Start-to-start distance of validation pieces in ticks (0 = piece length): overlapping
    /// validation pieces give model selection more starting states. Test pieces never overlap.
    int val_piece_stride = 0;
    /// L_trend margins on log U (U_self(p2) >= e^m U_self(p1), likewise U_coll): 0 = plain hinge.
    double trend_margin_self = 0.1;
    double trend_margin_coll = 0.0;
    int tail_ticks = 75;            ///< rollout ticks after the window: H = 15 + tail = 90 (3 s)
    double alpha = 1.0, beta = 1.0, gamma = 0.5;
    double lr = 1e-2, weight_decay = 1e-4, grad_clip = 1.0;
    double lr_factor = 0.5;
    int lr_patience = 3;
    double min_lr = 1e-5;
    int early_stop_patience = 8;
    double input_noise_std = 0.01;  ///< on normalised inputs
    double accel_noise_std = 0.01;  ///< m/s^2, on accelerations fed to the rollout
    double dropout = 0.1;
    int threads = 2;
    std::size_t max_train_pieces = 0;  ///< 0 = all (smoke tests use a few)
    double max_minutes = 13.0;         ///< stop (keeping the best model) after this wall time
    bool verbose = true;
    /// true: L_svo, L_smooth and L_trend come from the closed-loop pass (below); false: from the
    /// open-loop pass on the human's states (the trainer before closed-loop training).
    bool closed_loop = true;
    /// Share of training lanes whose closed-loop AV starts off the human's state (svo_trainer.cpp:
    /// gap x 0.5-2.7, speed x 0-1); validation and test always start from the measured state.
    double start_perturb_share = 0.5;
    /// With the closed loop: L_pred = (1 - share) x (open-loop error to the human's acceleration) +
    /// share x (error on the AV's own states to the calibrated human model's answer).
    double closed_loop_pred_share = 0.5;
};

struct SvoNetImpl : torch::nn::Module {
    explicit SvoNetImpl(double dropout);
    /// x [B, T, 10] normalised; h, c [1, B, 64] updated in place; returns z_out [B, T].
    torch::Tensor forward(const torch::Tensor& x, torch::Tensor& h, torch::Tensor& c);
    torch::nn::LSTM lstm{nullptr};
    torch::nn::Linear ff1{nullptr}, ff2{nullptr}, out{nullptr};
    torch::nn::Dropout drop{nullptr};
};
TORCH_MODULE(SvoNet);

/// The envelope of controller/lstm_model.h: t = tanh(z), a = a_hi(phi) t (t >= 0) or -a_lo t; z [B, T], phi [B].
torch::Tensor envelope_accel(const torch::Tensor& z, const torch::Tensor& phi, const LstmEnvelope& env);
/// The same from a_hi(phi) [B] already at hand (envelope_upper).
torch::Tensor envelope_accel_upper(const torch::Tensor& z, const torch::Tensor& a_hi, const LstmEnvelope& env);
/// a_hi(phi) = a_max0 + a_max_gain sin(phi) [m/s^2], phi [B].
torch::Tensor envelope_upper(const torch::Tensor& phi, const LstmEnvelope& env);

/// Features 3-5 (phi, cos phi, sin phi) of phi [R]: [R, 3]. They depend on phi alone, which is
/// constant over a piece, so they are computed once per window, not per tick.
torch::Tensor phi_feature_columns(const torch::Tensor& phi);

struct FollowerIdmTensors {
    torch::Tensor v0, a_max, b, s0, tau, delta;  ///< each [F]
    explicit FollowerIdmTensors(const std::vector<IdmParams>& params);
};

struct RolloutResult {
    torch::Tensor u_self;  ///< [B] mean a^2/2 over the window
    torch::Tensor u_coll;  ///< [B] mean (v_f - v0)^2/2 over followers and H ticks
};

/// a [B, T]; v_av0 [B]; v_f0, gap_f0 [B, F] (measured at the window start).
RolloutResult svo_rollout(const torch::Tensor& a, const torch::Tensor& v_av0, const torch::Tensor& v_f0,
                          const torch::Tensor& gap_f0, const FollowerIdmTensors& idm, double dt_s,
                          int tail_ticks);

/// Raw features of controller/lstm_model.h (lstm_features) in torch, differentiable: gap s [m],
/// speed v and leader speed v_l [m/s], each [R], and phi_cols = phi_feature_columns(phi) [R, 3];
/// returns [R, 10].
torch::Tensor lstm_features_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl,
                              const torch::Tensor& phi_cols, const IdmParams& feature_idm);

/// controller/safety_filter.h in torch: min(a_cmd, a_safe(s, v, v_l)) [m/s^2] for a tick of dt_s.
torch::Tensor safety_filter_t(const torch::Tensor& s, const torch::Tensor& v, const torch::Tensor& vl,
                              const torch::Tensor& a_cmd, const SafetyFilterParams& params, double dt_s);

/// The AV's own state in the closed-loop pass, carried (detached) from window to window.
struct ClosedLoopState {
    torch::Tensor gap_m, speed_mps;  ///< [R]
    torch::Tensor h, c;              ///< [1, R, 64]
};

struct ClosedLoopWindow {
    torch::Tensor accel;      ///< [R, T] applied (after the safety filter) [m/s^2]
    torch::Tensor net_accel;  ///< [R, T] the network's command (envelope output) [m/s^2]
    torch::Tensor idm_accel;  ///< [R, T] feature 9 at the AV's own state (the calibrated human's answer), clipped to the envelope [m/s^2]
    torch::Tensor gap_m;      ///< [R, T] gap at each tick's start [m]
};

/// The closed-loop pass over one window, exactly as deployment: each tick the features are built
/// from the AV's own gap and speed and the measured leader speed, normalised (x = (raw - mean) *
/// inv_std, plus noise_std Gaussian noise if > 0), stepped through the network (state in st), put
/// through the envelope and the safety filter, and integrated like the engines (semi-implicit
/// Euler): v' = max(0, v + a dt), s' = s + (v_l' - v') dt. lead_speed [R, T + 1] holds the leader
/// speed at each tick's start and after the last tick. st is advanced (not detached).
ClosedLoopWindow closed_loop_window(SvoNet& net, ClosedLoopState& st, const torch::Tensor& lead_speed,
                                    const torch::Tensor& phi, const torch::Tensor& mean, const torch::Tensor& inv_std,
                                    const IdmParams& feature_idm, const LstmEnvelope& env,
                                    const SafetyFilterParams& filter, double dt_s, double noise_std);

struct TrainSummary {
    int epochs_run = 0;
    int best_epoch = 0;
    double seconds = 0.0;
    std::vector<double> train_total_per_epoch;  ///< weighted loss, mean over the epoch
    std::vector<double> train_pred_per_epoch;   ///< L_pred, mean over the epoch
    /// Training-set objective with the epoch-1 weights held fixed (no noise, no dropout), before
    /// training and for the returned (best) model: comparable numbers, unlike the adaptive ones.
    double initial_objective = 0.0;
    double final_objective = 0.0;
};

/// Trains on data, writes the model file (model_path), per-epoch CSV and Markdown summary into
/// report_dir (files <stem>_epochs.csv, <stem>_report.md) and, if golden_path is not empty, the
/// parity golden file. Returns the summary.
TrainSummary train_svo(const PlatoonData& data, const TrainOptions& options, const std::string& model_path,
                       const std::string& report_dir, const std::string& golden_path,
                       const std::string& command_line);

/// The network's weights and the training setup in the model-file structure.
LstmModelData export_model(SvoNet& net, const std::vector<float>& mean, const std::vector<float>& std_dev,
                           const LstmEnvelope& env, double dt_s,
                           std::vector<std::pair<std::string, std::string>> meta);

}  // namespace l2d::train
