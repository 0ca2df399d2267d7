// Progress of a sweep on stderr: on a terminal a bar redrawn in place with the ETA, otherwise
// one plain line per finished point (logs, CI, Slurm output files).
#pragma once

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

namespace l2d::sweep {

class Progress {
public:
    /// `to_run` points will be run now; `skipped` were already done; `shared` are linked to another
    /// point's run (shared_runs.h) instead.
    Progress(std::ostream& out, bool bar, std::size_t to_run, std::size_t skipped, int workers, std::size_t shared = 0);
    /// One point finished (ok or failed); `what` names it.
    void point_finished(const std::string& what, double seconds, bool ok);
    /// Ends the bar's line.
    void finish();

    /// "1:05" or "1:02:03" from seconds.
    static std::string clock_text(double seconds);

private:
    std::ostream& out_;
    bool bar_;
    std::size_t to_run_, done_ = 0, failed_ = 0;
    std::chrono::steady_clock::time_point start_;
    double eta_s() const;
    void draw();
};

}  // namespace l2d::sweep
