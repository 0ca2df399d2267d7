// The point directories of a sweep: DIR/points/<id>/ holds one finished `learn2drive run`
// (summary.csv, timeseries.csv, manifest.json, point.cfg, run.log). A point is run in
// DIR/points/.tmp-<id>-<host>-<pid>-<n>/ and renamed into place only once complete, so a
// directory named <id> is always a whole result, whenever the sweep was killed.
#pragma once

#include <filesystem>
#include <string>

namespace l2d::sweep {

class PointStore {
public:
    /// `out_dir` is the sweep's DIR; creates DIR/points. Throws OutputError.
    explicit PointStore(std::filesystem::path out_dir);

    const std::filesystem::path& out_dir() const { return out_dir_; }
    std::filesystem::path final_dir(const std::string& id) const;
    bool is_done(const std::string& id) const;

    /// A fresh, empty work directory for point `id`.
    std::filesystem::path make_temp(const std::string& id);
    /// Renames `temp` to the point's final directory. Returns false (and removes `temp`) when the
    /// point was already finished by another process (e.g. a second job-array task).
    bool commit(const std::filesystem::path& temp, const std::string& id) const;
    /// Removes a work directory, keeping its run.log as DIR/failed/<id>.log when `keep_log`.
    void discard(const std::filesystem::path& temp, const std::string& id, bool keep_log) const;
    /// Removes work directories left by killed sweeps of this host (their pid no longer runs).
    void remove_stale_temps() const;

private:
    std::filesystem::path out_dir_, points_dir_;
    std::string host_;
    int counter_ = 0;
};

}  // namespace l2d::sweep
