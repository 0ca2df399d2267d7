// Merging finished points into DIR/results.csv: one row per point and vehicle, the columns
//     point, point_id, <the grid's options in grid order>, outcome, <summary.csv's columns>
// (outcome is the run manifest's "ok" or "collision"). Rows follow the point index, then the
// vehicle order of summary.csv. Written atomically; missing points are left out and reported, and
// so are finished points that fail their commit record's check (point_store.h: edited, truncated
// or deleted files) or whose folder is a link to another point's run while they share none
// (shared_runs.h), which a rerun of the sweep re-runs.
#pragma once

#include "common/csv.h"
#include "tools/sweep/grid.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace l2d::sweep {

struct MergeReport {
    std::size_t merged = 0;
    std::vector<std::size_t> missing;  ///< indices of points without a finished directory
    /// Finished points left out because they fail their check: index and the problem.
    std::vector<std::pair<std::size_t, std::string>> failed_check;
    bool written = false;  ///< merge_results wrote DIR/results.csv
    /// DIR/results.old.csv when merge_results kept the earlier results.csv there (it had rows of
    /// points the new one lacks), else empty.
    std::filesystem::path kept_old;
};

/// For each point, the index of the point whose run it shares (shared_runs.h), or nullopt (its
/// own run); empty: no point shares a run. A point of its own run whose folder is a link fails
/// its check: a break-it review replaced a finished point's folder by a link to another point's,
/// and --merge took that run's rows as the point's ("merged 6 of 6", exit 0).
using SharedRunSources = std::vector<std::optional<std::size_t>>;

/// The merged table of the finished points among `points` (option columns from `names`), from each
/// point's `file` (summary.csv by default; e.g. platoon_metrics.csv, written with run --platoon-metrics).
CsvTable merged_table(const std::vector<Point>& points, const std::vector<std::string>& names,
                      const std::filesystem::path& out_dir, MergeReport* report = nullptr,
                      const std::string& file = "summary.csv", const SharedRunSources& source = {});

/// Writes merged_table to DIR/results.csv atomically; when none of `points` is finished and a
/// results.csv without rows of theirs is there, it is left as it is (a merge with another grid
/// replaced a sweep's table with an empty one). When the earlier results.csv has rows of points
/// the new one lacks (their folders gone, or failing their check), it is kept first as
/// DIR/results.old.csv, or results.old.2.csv, .3, ... when that exists, so that no merge loses the
/// only copy of a result.
MergeReport merge_results(const std::vector<Point>& points, const std::vector<std::string>& names,
                          const std::filesystem::path& out_dir, const SharedRunSources& source = {});

}  // namespace l2d::sweep
