#include "tools/sweep/shared_runs.h"

#include "tools/sweep/point_id.h"

#include <map>
#include <string>

namespace l2d::sweep {

std::vector<std::optional<std::size_t>> shared_runs(const std::vector<Point>& points, const ReadsPhi& reads_phi) {
    std::vector<std::optional<std::size_t>> source(points.size());
    std::map<std::vector<Setting>, std::size_t> first;  // options without phi -> first point with them
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (points[i].find("phi") == nullptr || reads_phi(points[i])) continue;
        std::vector<Setting> key;
        for (const Setting& s : points[i].settings)
            if (s.first != "phi") key.push_back(s);
        const auto [at, inserted] = first.emplace(std::move(key), i);
        if (!inserted && point_id(points[at->second]) != point_id(points[i])) source[i] = at->second;
    }
    return source;
}

}  // namespace l2d::sweep
