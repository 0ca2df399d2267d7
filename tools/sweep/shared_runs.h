// Grid points that are one run. Some options reach a run only through its AV controller: phi
// (ControllerConfig::phi_rad) is read by the controllers that say so (ControllerFactory::reads_phi:
// lstm alone), and a scoped `controller-param = CONTROLLER.NAME=VALUE` only by CONTROLLER. A point
// whose controller reads neither is, for every value of them, the same run: a review's 48-point
// grid over controllers x phi x ... ran 18 such repeats, with identical results, and a grid over
// controllers with `follower_stopper.r_window_s = 0, 30` ran every other controller twice.
// The sweep runs the first of them (in point order) and makes each other one a symbolic link
// DIR/points/<id> -> <first's id> (PointStore::link): results.csv has every point's row, with
// the point's own option columns, from that run; the linked folder's manifest.json and point.cfg
// are that run's.
#pragma once

#include "tools/sweep/grid.h"

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace l2d::sweep {

/// The settings of a point that reach its run, in the point's order: its settings without those
/// its controller does not read.
using RunSettings = std::function<std::vector<Setting>(const Point&)>;

/// For each of `points`, the index of the first earlier point whose run it is, or nullopt (its own
/// run): a point shares the run of the first point with the same `run_settings`. A point with the
/// same options as an earlier one (a repeated grid value) has that point's id and folder already
/// and is not linked.
std::vector<std::optional<std::size_t>> shared_runs(const std::vector<Point>& points, const RunSettings& run_settings);

}  // namespace l2d::sweep
