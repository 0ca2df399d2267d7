// libtorch training of the LSTM SVO controller (network and file format: controller/lstm_model.h;
// the differentiable laws and the platoon rollout: tools/train/svo_tensors.h).
//
// Data (platoon_data.h): following runs (the leader's measured speed, the human's gap, speed and
// acceleration) of the OpenACC platoons and the CIRCLES I-24 freeway drives, resampled to the
// model's dt (0.1 s, the data's own rate), cut into pieces of piece_ticks (default 600 = 60 s). A batch is 64 lanes,
// each one piece; phi is constant over a piece, as it is over a run.
//
// Two passes per piece share the network:
//   open loop    the human's measured states (s, dv, v) as inputs, (h, c) from zero over the whole
//                piece: L_pred's imitation term and the parity golden file (stepping the Eigen
//                network tick by tick over the piece reproduces this forward).
//   closed loop  platoon_rollout: the network drives the AV from the piece's start (the human's
//                gap and speed; in training, start_perturb_share of the lanes start off it: gap
//                x 0.5-2.7, speed x 0-1, so that lags and standstills are visited) through the
//                envelope and the safety filter, with `followers` calibrated IDM humans behind it
//                that start in equilibrium; everything stays in the graph for the whole piece, so
//                the followers' speeds over the full horizon (piece_ticks x dt = 60 s by default:
//                at about 1.2 s of reaction per follower a disturbance crosses 5 followers in
//                about 6-8 s) send their gradient into the network.
// Loss per piece = alpha w_pred L_pred + beta w_svo L_svo + gamma (w_smooth L_smooth + w_trend L_trend)
//                  + delta w_gap L_gap
//   L_pred   (1 - closed_loop_pred_share) x mean squared error to the human's acceleration (open
//            loop) + closed_loop_pred_share x squared error, on the AV's own closed-loop states, to
//            the calibrated human model's answer clipped to the envelope (the data holds no human
//            answer for states the human never visited).
//   L_svo    mean over lanes of cos(phi) U_self/U_self,ref + sin(phi) (U_coll/U_coll,ref +
//            social_energy E_f/E_f,ref + social_variance V_f/V_f,ref), with the paper's U_self = mean a_AV^2/2 (applied, after the
//            filter) and U_coll = mean over followers and ticks of (v_f - v0_f)^2/2; E_f = mean over
//            followers and ticks of a_f^2/2 is the followers' energy (an addition to the paper, as
//            in the CIRCLES reward: U_coll alone rewards pulling the followers fast, not smoothing
//            them). V_f = mean over followers of the variance of v_f over the piece [m^2/s^2]
//            (another addition, weight 3 by default: it targets the followers' speed std directly). The refs are the same terms with the calibrated human model driving the AV
//            (the human-AV baseline) on the training pieces.
//   L_smooth mean squared jerk (a_t - a_{t-1})/dt of the AV (closed loop).
//   L_trend  hinges on log U of the lane means at phi = 0, pi/4, pi/2 of the same batch:
//            relu(log U_self(p1) - log U_self(p2) + m_self) + relu(log S(p2) - log S(p1) + m_soc)
//            for (p1, p2) in {(0, pi/4), (pi/4, pi/2), (0, pi/2)}, S the social term above.
//   L_gap    gap discipline: mean over closed-loop ticks, after a 5 s recovery allowance, of the
//            distance outside the gap band (svo_tensors.h GapBand, in m) plus the squared amount the
//            safety filter had to cut
//            from the network's command (the AV should be safe on its own).
//   w_k = 1 / max(mean of term k over the previous epoch, floor_k) (epoch 1: an initial pass),
//   floor_k = max(0.01, 10 % of the term's initial mean), L_smooth's at least the human's jerk.
//   ring     (ring_weight > 0; an addition to the paper, which never trains on a ring) ring_lanes more
//            rows per round: the AV on a one-lane ring (ring_rollout) of ring_vehicles - 1 humans of the
//            wave-forming set (ring_human), from a state after ring_warm_s of human-only driving
//            (waves formed, as in the ring benchmark), over the same horizon. L_svo,ring = mean of
//            cos(phi) U_self/ref + sin(phi) (social_energy E_h/ref + social_variance V_h/ref) over the
//            ring's humans (no U_coll: its v0 = 30 m/s is unreachable on a ring, so it would only
//            reward speed); the refs are the human AV's on the training rings. L_gap,ring and
//            L_smooth,ring as for the platoon. Ring lengths: the training ones drawn uniformly in
//            [ring_min_m, ring_max_m], the validation ones evenly spaced over it, each with its own
//            seeded perturbation; the ring benchmark's runs (230 and 260 m, its own seeds, 600 s of
//            control) stay the test. On by default (weight 1, from epoch 12, with the band's upper edge
//            15 m + 3 s v): the shipped model's run r9; runs r1-r9 in data/models/README.md.
// Each batch holds 4 x 64 rows: the 64 lanes at their own phi (half grid values 0, pi/6, pi/4,
// pi/3, pi/2, half uniform in [0, pi/2]) and the same lanes at phi = 0, pi/4, pi/2 (for L_trend).
// Model selection: the lowest validation objective (epoch-1 weights held fixed, no noise, no
// dropout) among epochs whose validation U_self rises and S falls over the report grid, or among
// all epochs if none does; with select_max_lag, among epochs that also lag on at most that share
// of the validation ticks first. AdamW, gradient-norm clipping, reduce-on-plateau and early
// stopping (PlateauSchedule; restarted at the ring rows' first epoch with ring_phase_restart), a
// wall time limit (a run it stops depends on the machine's speed: the report and stderr say so);
// all randomness seeded from `seed`.
#pragma once

#include "controller/lstm_model.h"
#include "controller/safety_filter.h"
#include "tools/train/platoon_data.h"
#include "tools/train/svo_tensors.h"

#include <torch/torch.h>

#include <string>
#include <vector>

namespace l2d::train {

inline constexpr int kBatchLanes = 64;

struct TrainOptions {
    unsigned long seed = 20240605;
    int max_epochs = 31;  ///< the shipped model's run (data/models/README.md, r9) ends here
    int piece_ticks = 600;          ///< ticks per piece and closed-loop horizon (600 x 0.1 s = 60 s)
    /// Start-to-start distance of training pieces in ticks (0 = piece length, no overlap).
    int train_piece_stride = 0;
    /// Start-to-start distance of validation pieces in ticks (0 = piece length). Test pieces never overlap.
    int val_piece_stride = 0;
    double trend_margin_self = 0.1;  ///< L_trend margins on log U (U(p2) >= e^m U(p1))
    double trend_margin_social = 0.0;
    double alpha = 1.0, beta = 1.0, gamma = 1.0, delta = 8.0;
    double social_energy = 3.0;      ///< weight of the followers' energy E_f next to U_coll in L_svo
    double social_variance = 3.0;    ///< weight of the followers' speed variance V_f next to U_coll (0 = off)
    double lr = 3e-3, weight_decay = 1e-4, grad_clip = 1.0;
    double lr_factor = 0.5;
    int lr_patience = 2;
    double min_lr = 1e-5;
    int early_stop_patience = 12;
    /// Model selection: > 0 makes only epochs whose validation lagging share (gap > 3 s v + 20 m) is
    /// at most this at phi = 0 and pi/2 eligible (an eligible epoch beats any other); 0 = off.
    double select_max_lag = 0.05;
    double input_noise_std = 0.01;  ///< on normalised inputs
    double dropout = 0.1;
    int threads = 1;  ///< the rollout is op-overhead bound: a second thread does not help
    std::size_t max_train_pieces = 0;  ///< 0 = all (smoke tests use a few)
    double max_minutes = 30.0;         ///< stop (keeping the best model) after this wall time
    /// Seed selection (train_svo_seeds) only: seeds trained at once, each in a forked process of
    /// its own with `threads` libtorch threads (2 workers on this project's 2-core machines); 1 =
    /// one after another in this process. Each seed's results are the same either way unless the
    /// max_minutes limit stops a seed: side by side its epochs may take longer, so it may stop earlier.
    int seed_workers = 1;
    bool verbose = true;
    double start_perturb_share = 0.5;
    double closed_loop_pred_share = 0.5;
    LstmEnvelope envelope = comfort_envelope();
    GapBand gap_band;
    double gap_band_recovery_s = 5.0;  ///< L_gap counts from this time into a piece (at most a quarter of it)
    /// > 0: L_gap also holds the squared excess of closing_decel_t (margin 2 m) over this [m/s^2]
    /// (states that would need harder braking than this to avoid closing in); 0 = off.
    double closing_decel_mps2 = 2.0;
    SafetyFilterParams filter;
    /// Ring lanes (svo_trainer.h header, "ring"): > 0 adds ring_weight x (beta w_ring L_svo,ring +
    /// gamma w_smooth L_smooth,ring + delta w_gap L_gap,ring) to every round's loss and the same
    /// (at the report grid of phi) to the validation objective; 0 = off.
    double ring_weight = 1.0;
    int ring_lanes = 32;           ///< ring rows per training round (phi drawn like the lanes')
    /// Ring rows train from this epoch on (earlier epochs train on the platoons alone: the AV
    /// learns to follow first); the validation objective counts the ring term from epoch 1.
    int ring_from_epoch = 12;
    /// true: the ring rows' first epoch starts a new phase of the curriculum
    /// (PlateauSchedule::restart): the learning rate returns to `lr` and the plateau and
    /// early-stopping counts to 0. Off by default: on the one seed where it acted (run s1r,
    /// data/models/README.md) it did not bring the ring damping that seed lacked.
    bool ring_phase_restart = false;
    int ring_train_starts = 64;    ///< training ring starts, lengths uniform in [ring_min_m, ring_max_m]
    int ring_val_starts = 16;      ///< validation ring starts, lengths evenly spaced over the same range
    double ring_min_m = 220.0, ring_max_m = 300.0;
    int ring_vehicles = 22;        ///< vehicles per ring, the AV included (5 m long each)
    double ring_warm_s = 300.0;    ///< human-only warm-up before the AV takes over [s]
    IdmParams ring_human;          ///< the ring's humans: the wave-forming set (controller/idm.h)
};

/// How an epoch stands for model selection (validation, epoch-1 weights held fixed).
struct EpochStanding {
    bool lag_ok = true;        ///< lags on at most select_max_lag of the ticks (always true when off)
    bool trends_ok = false;    ///< U_self rises and S falls over the report grid
    double objective = 0.0;    ///< validation objective
};
/// Whether `e` replaces `best` as the selected epoch: lag_ok first, then trends_ok, then the lower
/// objective (by more than 1e-6).
bool better_epoch(const EpochStanding& e, const EpochStanding& best);

/// The epoch loop's reduce-on-plateau and early-stopping counts. After each epoch, `after_epoch`
/// learns whether it became the selected (best) epoch: if not, both counts grow; lr is multiplied
/// by `factor` (not below `min_lr`) once more than `lr_patience` epochs in a row have not improved.
/// `restart` begins a new curriculum phase: lr back to its initial value, both counts to 0 (the
/// selected epoch is kept). No effect when lr is initial and the counts are 0 already.
struct PlateauSchedule {
    double initial_lr, factor, min_lr;
    int lr_patience, stop_patience;
    double lr = initial_lr;
    int since_best = 0, since_lr = 0;
    /// Returns whether lr changed.
    bool after_epoch(bool improved);
    /// Returns whether lr changed.
    bool restart();
    bool stop() const { return since_best >= stop_patience; }
};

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
    /// The returned model's validation rings: the humans' speed std over the horizon / the human
    /// AV's, at phi = 0, pi/6, pi/4, pi/3, pi/2 (empty when ring lanes are off).
    std::vector<double> val_ring_ratio;
    /// The same rings: per phi, the share of the AV's ticks where the safety filter cut its command.
    std::vector<double> val_ring_filtered_share;
};

/// Trains on data, writes the model file (model_path), per-epoch CSV and Markdown report into
/// report_dir (<stem>_epochs.csv, <stem>_report.md) and, if golden_path is not empty, the parity
/// golden file. Returns the summary.
TrainSummary train_svo(const PlatoonData& data, const TrainOptions& options, const std::string& model_path,
                       const std::string& report_dir, const std::string& golden_path,
                       const std::string& command_line);

/// train_svo_seeds' preconditions, for a check before any data is read: throws
/// std::invalid_argument naming --seeds unless options.ring_weight > 0 and there are at least 2
/// seeds, all distinct.
void check_seed_selection(const TrainOptions& options, const std::vector<unsigned long>& seeds);

/// The limit on the safety filter (interventions on at most 1 % of ticks), applied by the
/// seed selection to the validation rings at every phi of the report grid.
inline constexpr double kSeedMaxFilteredShare = 0.01;

/// Largest share of validation-ring ticks (over the report phis) where the filter cut the command.
double max_filtered_share(const TrainSummary& run);

struct SeedChoice {
    std::size_t index = 0;             ///< into the runs
    bool within_filter_limit = false;  ///< whether the chosen run keeps the filter within the limit
};

/// The seed selection's rule: among the runs whose validation rings keep the filter within
/// kSeedMaxFilteredShare at every phi, the lowest validation-ring ratio at pi/2 (ties: the earlier
/// run); when no run does, the lowest ratio among all (within_filter_limit false). A run that
/// damps the ring only with the filter's help (seed s10 of data/models/README.md: thousands of
/// interventions per test ring) is not what a deployed AV should be. Throws std::invalid_argument
/// for no run or a run without validation rings.
SeedChoice choose_seed(const std::vector<TrainSummary>& runs);

/// Seed selection (l2d-train --seeds): trains one model per seed, each as train_svo with
/// options.seed = that seed, into <report_dir>/seeds/<seed>/ (model, report, epochs CSV and golden
/// file under the model's file name, all kept), then writes the files of the run choose_seed
/// picks (validation data only: no test figure takes part) to model_path, report_dir and
/// golden_path, and <report_dir>/<stem>_seeds.csv (seed, validation-ring ratio at pi/2, largest
/// validation-ring filter share, best epoch, epochs run, minutes, chosen). Over six seeds of the
/// shipped settings the validation-ring ratio ordered the 260 m test ring's exactly
/// (data/models/README.md). Needs ring lanes (ring_weight > 0) and at least 2 distinct seeds
/// (check_seed_selection); each seed has the whole max_minutes. With options.seed_workers > 1 the
/// seeds run options.seed_workers at a time in forked processes (common/process.h start_function),
/// each logging to seeds/<seed>/train.log and handing its summary back in seeds/<seed>/summary.csv;
/// a seed that fails throws std::runtime_error naming its log, a signal to this process throws
/// Interrupted. Returns the chosen run's summary (forked: without the per-epoch training losses).
TrainSummary train_svo_seeds(const PlatoonData& data, const TrainOptions& options, const std::vector<unsigned long>& seeds,
                             const std::string& model_path, const std::string& report_dir,
                             const std::string& golden_path, const std::string& command_line);

/// The network's weights and the training setup in the model-file structure.
LstmModelData export_model(SvoNet& net, const std::vector<float>& mean, const std::vector<float>& std_dev,
                           const LstmEnvelope& env, double dt_s,
                           std::vector<std::pair<std::string, std::string>> meta);

}  // namespace l2d::train
