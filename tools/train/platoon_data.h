// Training data of the LSTM SVO controller: OpenACC platoon stretches (loaded, role-assigned and
// differentiated with the data library l2d_data) resampled to the engine dt.
// Roles (platoon_roles.h): chain[0] = lead, chain[1] = the AV-role human whose acceleration is the
// supervised target, chain[2..] = human followers (IDM in the closed-loop rollout of L_svo).
// A stretch is a run of 10 Hz samples where all chain vehicles have data and each follows its
// chain predecessor; it is linearly resampled to dt_s and the AV-role acceleration recomputed
// with the smoothing differentiator. Split: chronological per file, [0, 70 %) train,
// [70 %, 85 %) validation, [85 %, 100 %] test of the file's time span; a stretch across a split
// point is cut; pieces shorter than 5 s are dropped.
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
    std::vector<std::vector<double>> follower_gap_m, follower_speed_mps;  ///< [follower][sample]
    std::size_t size() const { return av_speed_mps.size(); }
};

struct PlatoonData {
    std::vector<PlatoonRun> train, validation, test;
    std::vector<IdmParams> follower_idm;  ///< one per follower (v3, v4, ...)
    IdmParams av_idm;                     ///< the AV-role human (v2): reference IDM of the LSTM's feature 9
    std::string idm_source;               ///< file the follower parameters came from, or "defaults"
};

/// files: OpenACC platoon files. followers: number of human followers behind the AV (>= 1).
/// idm_params_path: `learn2drive calibrate` output, or "" for IdmParams defaults.
/// Throws l2d::data::DataError / InputError for unusable files.
PlatoonData load_platoon_data(const std::vector<std::string>& files, double dt_s, int followers,
                              const std::string& idm_params_path);

}  // namespace l2d::train
