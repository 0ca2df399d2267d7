#include "tools/data/consistency.h"

#include "tools/data/differentiator.h"
#include "tools/data/following_record.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace l2d::data {

std::vector<PairConsistency> consistency_report(const Dataset& data) {
    std::vector<PairConsistency> out;
    const double inf = std::numeric_limits<double>::infinity();
    for (const auto& vehicle : data.vehicles) {
        const auto records = following_records(data, vehicle.vehicle_id, -inf, inf);
        if (records.empty()) continue;
        PairConsistency pc;
        pc.follower_id = vehicle.vehicle_id;
        // Every leader the records pool (a CIRCLES ego follows one radar target after another): the
        // last one alone named the pooled row (a break-it review: "radar6, 7464 samples", 852 its own).
        std::vector<std::string> leaders;
        for (const auto& seg : vehicle.segments)
            if (!seg.leader_id.empty() && std::find(leaders.begin(), leaders.end(), seg.leader_id) == leaders.end())
                leaders.push_back(seg.leader_id);
        pc.leader_id = leaders.size() == 1 ? leaders.front()
                       : leaders.empty()   ? std::string()
                                           : std::to_string(leaders.size()) + " leaders (" + leaders.front() + " ... " +
                                               leaders.back() + ")";
        pc.min_gap_m = inf;
        pc.max_gap_m = -inf;
        double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, se2 = 0;
        for (const auto& r : records) {
            const auto rate = smoothed_derivative(r.gap_m, r.dt_s);
            for (std::size_t i = 0; i < r.size(); ++i) {
                const double x = rate[i];
                const double y = r.leader_speed_mps[i] - r.speed_mps[i];
                sx += x;
                sy += y;
                sxx += x * x;
                syy += y * y;
                sxy += x * y;
                se2 += (x - y) * (x - y);
                pc.min_gap_m = std::min(pc.min_gap_m, r.gap_m[i]);
                pc.max_gap_m = std::max(pc.max_gap_m, r.gap_m[i]);
                if (r.gap_m[i] < 0.0) ++pc.negative_gap_samples;
            }
            pc.samples += r.size();
        }
        const double n = static_cast<double>(pc.samples);
        const double cov = sxy / n - (sx / n) * (sy / n);
        const double var_x = sxx / n - (sx / n) * (sx / n);
        const double var_y = syy / n - (sy / n) * (sy / n);
        pc.correlation = cov / std::sqrt(var_x * var_y);
        pc.rms_mps = std::sqrt(se2 / n);
        out.push_back(pc);
    }
    return out;
}

}  // namespace l2d::data
