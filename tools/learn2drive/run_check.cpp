#include "tools/learn2drive/run_check.h"

#include "common/error.h"
#include "tools/sweep/point_id.h"

#include <set>

namespace l2d::cli {

void check_points(const std::vector<sweep::Point>& points, const std::filesystem::path& out_dir) {
    std::set<std::string> checked;
    for (const auto& point : points) {
        const std::string text = sweep::point_config_text(point);
        if (!checked.insert(text).second) continue;
        const std::string id = sweep::point_id(point);
        check_run_config(text, "(point " + id + ")", (out_dir / "points" / id).string());
    }
}

void check_some_point_runs(const std::vector<sweep::Point>& points, const std::string& grid_label,
                           const std::filesystem::path& out_dir) {
    if (points.empty() || points.size() > kMaxPointsChecked) return;
    std::set<std::string> checked;
    std::string first;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string text = sweep::point_config_text(points[i]);
        if (!checked.insert(text).second) continue;
        const std::string id = sweep::point_id(points[i]);
        try {
            check_run_config(text, "(point " + id + ")", (out_dir / "points" / id).string());
            return;  // this one runs
        } catch (const InputError& e) {
            if (first.empty()) first = "point " + std::to_string(i) + " (" + id + "): " + e.what();
        }
    }
    throw InputError(grid_label + ": no point of the grid would run (e.g. " + first + ")");
}

}  // namespace l2d::cli
