// Consistency report per (leader, follower) pair: does the measured gap change as the measured
// speeds say it should? For each following record, d gap/dt is taken with the smoothing
// differentiator (differentiator.h) and compared with leader speed - follower speed over all
// samples: Pearson correlation and RMS of the difference [m/s]. Also the gap range and the
// number of negative (noise) gap samples.
#pragma once

#include "tools/data/trajectory.h"

#include <cstddef>
#include <string>
#include <vector>

namespace l2d::data {

struct PairConsistency {
    /// The leader's id; "N leaders (FIRST ... LAST)" when the follower's records follow several in
    /// turn (pooled into one row: a CIRCLES ego's radar targets).
    std::string leader_id;
    std::string follower_id;
    std::size_t samples = 0;
    double correlation = 0.0;    ///< corr(d gap/dt, v_leader - v_follower)
    double rms_mps = 0.0;        ///< RMS of d gap/dt - (v_leader - v_follower)
    double min_gap_m = 0.0;
    double max_gap_m = 0.0;
    std::size_t negative_gap_samples = 0;
};

/// One entry per vehicle that has a measured leader with data, in dataset order.
std::vector<PairConsistency> consistency_report(const Dataset& data);

}  // namespace l2d::data
