// Grid points that are one run. phi reaches a run only through its AV controller
// (ControllerConfig::phi_rad), so a point whose controller reads no phi
// (ControllerFactory::reads_phi: every controller but lstm) is, at every phi, the same run: a
// review's 48-point grid over controllers x phi x ... ran 18 such repeats, with identical results.
// The sweep runs the first of them (in point order) and makes each other one a symbolic link
// DIR/points/<id> -> <first's id> (PointStore::link): results.csv has every point's row, with
// the point's own phi column, from that run; the linked folder's manifest.json and point.cfg are
// that run's.
#pragma once

#include "tools/sweep/grid.h"

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace l2d::sweep {

/// Whether a point's run depends on its phi option.
using ReadsPhi = std::function<bool(const Point&)>;

/// For each of `points`, the index of the first earlier point whose run it is, or nullopt (its own
/// run): a point that does not read phi shares the run of the first point whose options are the
/// same except for phi. A point with the same options as an earlier one (a repeated grid value)
/// has that point's id and folder already and is not linked.
std::vector<std::optional<std::size_t>> shared_runs(const std::vector<Point>& points, const ReadsPhi& reads_phi);

}  // namespace l2d::sweep
