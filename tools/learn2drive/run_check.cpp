#include "tools/learn2drive/run_check.h"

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

}  // namespace l2d::cli
