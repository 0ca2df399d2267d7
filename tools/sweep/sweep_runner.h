// Runs grid points as `learn2drive run --config DIR/points/.tmp-../point.cfg --out <that dir>`
// child processes, N at a time, each committed to DIR/points/<id>/ by one rename when it has
// finished (exit 0, or 3 = collisions with outputs written), with its commit record
// (point_store.h). Finished points that match their commit record are skipped; one that does
// not is re-run, and a line "point I (ID) fails its check (...); re-running it" goes to the
// progress stream. A whole-grid sweep first takes DIR's lock: a sweep refused by the lock has
// changed nothing in DIR (the grid copy, DIR/grid.txt, is written only once the lock is held).
// With SweepSettings::run_settings, a point whose run is an earlier point's (shared_runs.h) is not run
// but linked to it, and one line on the progress stream says how many are.
// SIGINT, SIGTERM and SIGHUP (common/signals.h) stop the launching, stop the running children
// (SIGTERM, then SIGKILL after kChildGraceSeconds) and remove their work directories.
#pragma once

#include "common/file_lock.h"
#include "tools/sweep/grid.h"
#include "tools/sweep/shared_runs.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace l2d::sweep {

struct SweepSettings {
    std::filesystem::path out_dir;
    int workers = 1;
    std::string learn2drive;   ///< path of the learn2drive executable the points run with
    bool progress_bar = false;  ///< redraw a bar (terminal) instead of one line per point
    std::ostream* progress = nullptr;  ///< where progress goes (nullptr: nowhere)
    bool local_sweep = true;  ///< whole-grid sweep: take DIR's lock (every invocation cleans this host's stale work dirs)
    /// With local_sweep: the caller holds DIR's lock already (lock_sweep_dir), over the run and the
    /// merge after it (a review: a sweep released it before merging, and another could start between).
    bool lock_held = false;
    /// When set (with local_sweep), written to DIR/grid.txt once the lock is held.
    std::optional<std::string> grid_text;
    /// When set, points that are one run (shared_runs.h) run once: each other is linked to it
    /// when it has committed, or at once when this invocation does not run it (a job-array task).
    RunSettings run_settings;
};

struct SweepReport {
    std::size_t total = 0, skipped = 0, finished = 0, failed = 0;
    std::size_t linked = 0;  ///< points linked to another point's run (shared_runs.h) in this invocation
    std::size_t failed_bad_input = 0;   ///< of `failed`, the points whose run exited 2 (a bad grid value)
    std::vector<std::string> failures;  ///< "point I (ID): last line of its log"
    std::vector<std::string> rerun;     ///< "point I (ID) fails its check (...)": re-run this time
    int interrupted_by = 0;             ///< SIGINT/SIGTERM/SIGHUP that stopped the sweep, or 0
    double seconds = 0;
};

/// Runs the points of `indices` (indices into `points`) that are not finished yet.
/// Throws OutputError when DIR cannot be used (or is locked by another sweep).
SweepReport run_points(const std::vector<Point>& points, const std::vector<std::size_t>& indices,
                       const SweepSettings& settings);

/// The lock on DIR/.sweep.lock (common/file_lock.h: removed when released), held by a whole-grid
/// sweep, by --emit while it writes the scripts and by --merge. Throws OutputError when another holds it.
FileLock lock_sweep_dir(const std::filesystem::path& dir);

/// All indices 0..n-1.
std::vector<std::size_t> all_indices(std::size_t n);

/// The machine's core count (at least 1).
int default_workers();

/// Path of the running executable (/proc/self/exe).
std::string self_executable();

}  // namespace l2d::sweep
