// Car-following records: contiguous stretches where a follower and its leader both have samples
// (same clock, same step), the input of the consistency report and of the IDM calibration.
// Built from the follower's segments that name a leader, matched sample by sample to the
// leader's segments (times equal within a quarter step); a stretch ends at any hole of either.
#pragma once

#include "tools/data/trajectory.h"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace l2d::data {

/// Stretches shorter than this [s] are not kept (too short to calibrate or correlate).
inline constexpr double kMinRecordDuration_s = 5.0;

struct FollowingRecord {
    double dt_s = 0.0;
    std::vector<double> time_s;
    std::vector<double> gap_m;             ///< measured, bumper to bumper
    std::vector<double> speed_mps;         ///< follower, measured
    std::vector<double> leader_speed_mps;  ///< leader, measured
    /// Leader's rear position [m] in the follower's frame: follower position (trapezoid integral
    /// of its measured speed, 0 at the first sample) plus the measured gap. Replaying it makes
    /// the simulated gap equal the measured one whenever the follower is where it was measured.
    std::vector<double> leader_rear_m;
    std::size_t size() const { return time_s.size(); }
};

/// Computes leader_rear_m from the other fields.
void fill_leader_position(FollowingRecord& record);

/// Records of follower_id behind its measured leader within [t_begin_s, t_end_s] (data clock).
std::vector<FollowingRecord> following_records(const Dataset& data, const std::string& follower_id,
                                               double t_begin_s, double t_end_s);

/// Chronological split at t_first + fraction * (t_last - t_first) over all records: records
/// before go to .first, after to .second; a record across the split is cut in two (each part
/// restarts from its own first measured sample). Parts shorter than kMinRecordDuration_s are
/// dropped.
std::pair<std::vector<FollowingRecord>, std::vector<FollowingRecord>> split_chronologically(
    const std::vector<FollowingRecord>& records, double fraction);

/// Total number of samples.
std::size_t sample_count(const std::vector<FollowingRecord>& records);

}  // namespace l2d::data
