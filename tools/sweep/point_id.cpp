#include "tools/sweep/point_id.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

namespace l2d::sweep {

std::string point_id(const Point& point) {
    std::vector<Setting> sorted = point.settings;
    std::sort(sorted.begin(), sorted.end());
    std::uint64_t h = 14695981039346656037ull;
    auto mix = [&h](const std::string& s) {
        for (unsigned char c : s) {
            h ^= c;
            h *= 1099511628211ull;
        }
    };
    for (const auto& [name, value] : sorted) mix(name + " = " + value + "\n");
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::string point_config_text(const Point& point) {
    std::string out = "# learn2drive sweep point " + point_id(point) + "\n";
    for (const auto& [name, value] : point.settings) out += name + " = " + value + "\n";
    return out;
}

}  // namespace l2d::sweep
