// Naming of grid points. A point's id is a hash of its options (not of its index), so a point
// keeps its directory when the grid is reordered or extended, and a rerun finds it again.
#pragma once

#include "tools/sweep/grid.h"

#include <string>

namespace l2d::sweep {

/// 16 hex digits: FNV-1a 64 of the point's "name = value" lines sorted by name.
std::string point_id(const Point& point);

/// The first line of a point's config file, before its id.
inline constexpr const char* kPointConfigHeader = "# learn2drive sweep point ";

/// The point as a `learn2drive run --config` file: kPointConfigHeader and its id, then
/// "name = value" lines, grid order.
std::string point_config_text(const Point& point);

}  // namespace l2d::sweep
