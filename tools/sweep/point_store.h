// The point directories of a sweep: DIR/points/<id>/ holds one finished `learn2drive run`
// (summary.csv, timeseries.csv, manifest.json, inputs.sum, network/ on SUMO engines, any other
// output its options ask for, point.cfg, run.log). A point is run in
// DIR/points/.tmp-<id>-<host>-<pid>-<n>/ and renamed into place only once complete, so a
// directory named <id> is always a whole result, whenever the sweep was killed.
//
// Commit record: before the rename, commit() writes <dir>/commit.sum, one line per regular file
// of the point, its subfolders' (network/, sumo/) included (sorted by path, the record itself
// excluded):
//     fnv1a64 <16 hex digits> <size in bytes> <path relative to the point's folder>
// after a first line "l2d-point-commit 1". verify_point_dir() re-hashes the files against it: a point
// whose record is missing or malformed (a point of an older learn2drive, or an edited record), or
// one of whose files was edited, truncated, deleted or replaced by a non-regular file, fails.
// The sweep re-runs such a point (saying so on stderr) and the merge leaves it out and reports it.
// Cost: one read of every file of every finished point per resume and per merge.
// Inputs: a point's run records its input files' checksums (inputs.sum); a resume re-runs a
// finished point one of whose inputs has changed since (inputs_changed), saying which.
#pragma once

#include "tools/sweep/grid.h"

#include <filesystem>
#include <map>
#include <string>

inline constexpr const char* kPointCommitRecord = "commit.sum";

namespace l2d::sweep {

class PointStore {
public:
    /// `out_dir` is the sweep's DIR; creates DIR/points. Throws OutputError.
    explicit PointStore(std::filesystem::path out_dir);

    const std::filesystem::path& out_dir() const { return out_dir_; }
    std::filesystem::path final_dir(const std::string& id) const;
    /// Whether the point's final directory exists (finished, by its name; not verified).
    bool is_done(const std::string& id) const;
    /// Whether the point's directory is a symbolic link (a point sharing another's run, shared_runs.h),
    /// dangling or not.
    bool is_link(const std::string& id) const;
    /// Makes the point's directory a relative symbolic link to point `source_id`'s (shared_runs.h),
    /// atomically (a link made beside it, then renamed over it); it resolves once that point has
    /// committed. Leaves a real directory of the point in place. Throws OutputError.
    void link(const std::string& id, const std::string& source_id);
    /// Moves a finished point that failed its check (finished_point_problem) out of the way (then removes it), so that it
    /// can be re-run. Throws OutputError.
    void remove_finished(const std::string& id) const;

    /// A fresh, empty work directory for point `id`.
    std::filesystem::path make_temp(const std::string& id);
    /// Writes the commit record into `temp`, then renames `temp` to the point's final directory.
    /// Returns false (and removes `temp`) when the point was already finished by another process
    /// (e.g. a second job-array task). A committed point's failure record of an earlier attempt
    /// (DIR/failed/<id>.log and failed_config(id)) is removed.
    bool commit(const std::filesystem::path& temp, const std::string& id) const;
    /// Removes a work directory, keeping its run.log as DIR/failed/<id>.log and its point.cfg as
    /// failed_config(id) when `keep_log`.
    void discard(const std::filesystem::path& temp, const std::string& id, bool keep_log) const;
    /// DIR/failed/<id>.cfg: where discard() keeps a failed point's run settings.
    std::filesystem::path failed_config(const std::string& id) const { return out_dir_ / "failed" / (id + ".cfg"); }
    /// Removes work directories left by killed sweeps of this host (their pid no longer runs).
    void remove_stale_temps() const;

private:
    /// DIR/points/.tmp-<id>-<host>-<pid>-<n>, a new n each call (remove_stale_temps reads the name).
    std::filesystem::path temp_name(const std::string& id);

    std::filesystem::path out_dir_, points_dir_;
    std::string host_;
    int counter_ = 0;
};

/// "" when the finished point in `dir` matches its commit record, else what is wrong with it
/// ("summary.csv: checksum differs from the commit record", "no commit record", ...).
std::string verify_point_dir(const std::filesystem::path& dir);

/// Input files' checksums, computed once per sweep invocation (a grid's points share their inputs).
using InputHashCache = std::map<std::string, std::string>;
/// Why the finished point in `dir` cannot be kept as it is, "" when it can, checked in this order:
/// - verify_point_dir (its files against its commit record);
/// - an input file its run recorded in inputs.sum (bridge/run.h) changed since ("input
///   /data/road.rou.xml changed since the point ran"): its result was of other inputs; a point
///   without inputs.sum (an older learn2drive) counts as unchanged;
/// - a relative file name among `point`'s values resolves, from this invocation's working
///   directory, to another file than the one the run read ("input lead.csv is /b/lead.csv here,
///   the point ran with /a/lead.csv"; a break-it review resumed a sweep from another folder, whose
///   lead.csv had half the speeds, and got "0 run, 2 skipped" with the first folder's results).
/// What a resume re-runs and a merge leaves out. inputs.sum is read once.
struct PointProblem {
    std::string text;  ///< "" when the point can be kept
    /// The problem is an input the point's values name that cannot be read here now: gone since,
    /// or a relative name with no such file from this working folder (a file the binary found
    /// itself, such as the shipped model, is a plain problem: a reinstall elsewhere has its copy). The result itself is whole, and a
    /// re-run could not read the input either: a resume, a job-array task and a merge refuse
    /// (refusal_for_unreadable_input) and touch nothing. (A break-it review: a resume from another
    /// folder removed every finished point, then failed to re-run each, and the merge emptied
    /// results.csv.)
    bool input_unreadable = false;
};
PointProblem finished_point_problem(const std::filesystem::path& dir, const Point& point, InputHashCache& cache);

/// The InputError message for finished points whose input is unreadable (`first`: the first such
/// point's name and problem; `count` of them): the result is kept, and how to go on.
std::string refusal_for_unreadable_input(const std::string& first, std::size_t count, const std::filesystem::path& out_dir);

}  // namespace l2d::sweep
