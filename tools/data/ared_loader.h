// Loader for the ARED layout (Arizona Ring Experiments Dataset, Wu et al. 2019; see
// shared/reference/ared-format.md): long format, one row per (vehicle, timestamp), header with
// at least the columns veh_id, timestamp, cam_velocity, leader_id, cam_leader_gap (any order;
// other columns are ignored), units m, m/s, s; the literal `nan` (or an empty cell) is a missing
// value. Speed is cam_velocity, the gap cam_leader_gap to leader_id; a row whose leader_id is
// missing has no leader. Ids like "12.0" are normalised to "12".
// The sample step is the median timestamp step over all vehicles; each vehicle's rows are put
// on its grid (timestamp within a quarter step of a grid point), missing grid points are holes
// (trajectory.h rules). Rows need not be sorted.
// Throws DataError("<file>:<line>: <problem>") for a missing file or column, a row with the
// wrong number of cells, a non-numeric cell, a missing veh_id or timestamp, a duplicate
// (vehicle, timestamp), or a timestamp off the sampling grid.
#pragma once

#include "tools/data/trajectory.h"

#include <string>

namespace l2d::data {

Dataset load_ared(const std::string& path);

}  // namespace l2d::data
