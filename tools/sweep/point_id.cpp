#include "tools/sweep/point_id.h"

#include "common/checksum.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

namespace l2d::sweep {

std::string point_id(const Point& point) {
    std::vector<Setting> sorted = point.settings;
    std::sort(sorted.begin(), sorted.end());
    std::string text;  // FNV-1a is a byte stream: hashing the concatenation is hashing each piece in turn
    for (const auto& [name, value] : sorted) text += name + " = " + value + "\n";
    return fnv1a64_hex(text);
}

std::string point_config_text(const Point& point) {
    std::string out = kPointConfigHeader + point_id(point) + "\n";
    for (const auto& [name, value] : point.settings) out += name + " = " + value + "\n";
    return out;
}

}  // namespace l2d::sweep
