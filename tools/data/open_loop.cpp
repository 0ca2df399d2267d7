#include "tools/data/open_loop.h"

#include <algorithm>
#include <cmath>

namespace l2d::data {

double SpacingError::rmse_m() const {
    return samples == 0 ? 0.0 : std::sqrt(sum_sq_m2 / static_cast<double>(samples));
}

SpacingError open_loop_spacing_error(const IdmParams& p, const std::vector<FollowingRecord>& records) {
    SpacingError e;
    for (const auto& r : records) {
        double x_m = 0.0, v_mps = r.speed_mps.front();
        for (std::size_t i = 0; i + 1 < r.size(); ++i) {
            const double a = idm_acceleration_mps2(p, r.leader_rear_m[i] - x_m, v_mps, r.leader_speed_mps[i]);
            v_mps = std::max(0.0, v_mps + a * r.dt_s);
            x_m += v_mps * r.dt_s;
            const double gap_m = r.leader_rear_m[i + 1] - x_m;
            if (gap_m <= 0.0) {
                const auto remaining = static_cast<double>(r.size() - 1 - i);
                e.sum_sq_m2 += remaining * kCollisionPenalty_m * kCollisionPenalty_m;
                e.collided = true;
                break;
            }
            const double err = gap_m - r.gap_m[i + 1];
            e.sum_sq_m2 += err * err;
        }
        e.samples += r.size() - 1;
    }
    return e;
}

}  // namespace l2d::data
