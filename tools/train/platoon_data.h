// Training data of the LSTM SVO controller: following runs (a human following a measured leader)
// loaded with the data library l2d_data and resampled to the engine dt.
//   OpenACC platoons (data/openacc-zalazone): the AV-role human is platoon position v2 (the second
//     vehicle of the chain, platoon_roles.h), its leader the lead v1; split chronologically per file,
//     [0, 70 %) train, [70 %, 85 %) validation, [85 %, 100 %] test of the file's time span (a
//     stretch across a split point is cut).
//   CIRCLES I-24 drives (data/circles-i24-train, circles_loader.h): the instrumented human car
//     ("ego") following each radar target in turn; split by drive as listed in the split file
//     (data/circles-i24-train/split.csv: file,session,split with split train|validation|test).
// A run is a stretch where the human and its leader both have data (gap finite, one leader
// throughout), linearly resampled from the data's 10 Hz to dt_s, the human's acceleration
// recomputed from the resampled speed with the smoothing differentiator; stretches shorter than
// 5 s are dropped.
#pragma once

#include "controller/idm.h"

#include <string>
#include <vector>

namespace l2d::train {

struct PlatoonRun {
    std::string source;  ///< file name and data vehicle ids
    double t0_s = 0.0;   ///< data clock of sample 0
    double dt_s = 0.0;
    std::vector<double> lead_speed_mps;
    std::vector<double> av_gap_m, av_speed_mps, av_accel_mps2;
    std::size_t size() const { return av_speed_mps.size(); }
};

struct PlatoonData {
    std::vector<PlatoonRun> train, validation, test;
    std::vector<IdmParams> follower_idm;  ///< the closed-loop rollout's followers, one per follower
    IdmParams label_idm;                  ///< calibrated human: closed-loop labels and the human-AV baseline
    IdmParams feature_idm;                ///< reference IDM of the LSTM's feature 9 (a_max, b, s0, tau used)
    std::string follower_source, label_source;
    std::string describe;                 ///< the data sets and their run counts, for the report
};

struct TrainingDataSpec {
    std::vector<std::string> openacc_files;
    std::string circles_split_csv;  ///< "" = no I-24 drives; files are named relative to its folder
    double dt_s = 0.1;  ///< the model's step: the data's native 10 Hz (controller/lstm_controller.h holds it at finer engine ticks)
    int followers = 5;
    /// `learn2drive calibrate` output; its '*' row (or the first row) is used for every follower,
    /// for the labels and for feature 9. "" = IdmParams defaults.
    std::string human_idm_path;
    /// The rollout's followers only (labels, the human-AV baseline's AV and feature 9 stay
    /// human_idm_path's): an IDM parameter file in which follower k (k = 0 right behind the AV)
    /// takes the row of vehicle v<k+3>, the id it has in a platoon with the AV at v2, else the
    /// '*' row. "" = every follower is human_idm_path's '*' row.
    std::string follower_idm_path;
};

/// Throws l2d::data::DataError for unusable files or an empty split.
PlatoonData load_training_data(const TrainingDataSpec& spec);

/// The following runs of one file ("auto" format) with the human `follower_id` ("" = the OpenACC
/// AV-role v2 of the platoon chain, or "ego" for the CIRCLES layout).
std::vector<PlatoonRun> following_runs(const std::string& path, double dt_s);

}  // namespace l2d::train
