// Open-loop spacing error of an IDM follower behind its measured leader: the objective of the
// calibration. Per record (following_record.h): the leader's measured rear position
// leader_rear_m and measured speed are replayed; the follower starts from its first measured
// sample (position 0, measured speed) and is stepped at the record's dt by semi-implicit Euler,
//   a = IDM(gap, v, v_leader)   v <- max(0, v + a dt)   x <- x + v dt   gap = x_leader - x,
// the same update as the engines' Euler step (speeds are not allowed to go negative).
// Error = simulated gap - measured gap at every sample after the first.
// Collision penalty: once the simulated gap is <= 0, that record stops and each of its remaining
// samples (the colliding one included) counts an error of kCollisionPenalty_m, so a colliding
// parameter set always scores worse than any realistic non-colliding one.
#pragma once

#include "controller/idm.h"
#include "tools/data/following_record.h"

#include <cstddef>
#include <vector>

namespace l2d::data {

inline constexpr double kCollisionPenalty_m = 100.0;

struct SpacingError {
    double sum_sq_m2 = 0.0;
    std::size_t samples = 0;
    bool collided = false;
    double rmse_m() const;
};

SpacingError open_loop_spacing_error(const IdmParams& params, const std::vector<FollowingRecord>& records);

}  // namespace l2d::data
