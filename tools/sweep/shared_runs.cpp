#include "tools/sweep/shared_runs.h"

#include "tools/sweep/point_id.h"

#include <map>
#include <string>

namespace l2d::sweep {

std::vector<std::optional<std::size_t>> shared_runs(const std::vector<Point>& points, const RunSettings& run_settings) {
    std::vector<std::optional<std::size_t>> source(points.size());
    std::map<std::vector<Setting>, std::size_t> first;  // settings that reach the run -> first point with them
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto [at, inserted] = first.emplace(run_settings(points[i]), i);
        if (!inserted && point_id(points[at->second]) != point_id(points[i])) source[i] = at->second;
    }
    return source;
}

}  // namespace l2d::sweep
