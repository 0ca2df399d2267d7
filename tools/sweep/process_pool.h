// A pool of at most N child processes, started by the project's process spawner
// (common/process.h: fork + exec, no shell; or fork + a function, ChildJob::body). Each child's stdout and stderr go to its log file
// (truncated); children are killed with the pool's process (PR_SET_PDEATHSIG), so a SIGKILLed
// sweep leaves no orphan simulation behind. SIGINT, SIGTERM and SIGHUP to the pool's process
// (common/signals.h) stop the launching of new jobs, send the running children SIGTERM (SIGKILL
// after kChildGraceSeconds) and wait for them.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace l2d::sweep {

/// Seconds an interrupted pool waits for its children after SIGTERM before it SIGKILLs them.
inline constexpr int kChildGraceSeconds = 10;

struct ChildJob {
    std::vector<std::string> argv;  ///< argv[0] is the program path
    std::string log_path;           ///< stdout and stderr of the child
    std::size_t tag = 0;            ///< the caller's handle, returned in ChildResult
    /// When set (argv then empty), the child is a fork of this process that runs it instead of a
    /// program (common/process.h start_function: only from a single-threaded process).
    std::function<int()> body;
};

struct ChildResult {
    std::size_t tag = 0;
    int exit_code = -1;  ///< the child's exit status; -1 when killed by a signal
    int signal = 0;      ///< the terminating signal, or 0
    double seconds = 0;  ///< wall time of the child
};

class ProcessPool {
public:
    explicit ProcessPool(int workers);

    /// Starts jobs from `next` (nullopt = none left) while fewer than `workers` run and calls
    /// `on_done` for each finished child, in completion order. Returns false when interrupted by
    /// SIGINT, SIGTERM or SIGHUP (on_done has then been called for every child started, as killed).
    /// When `next`, a spawn, `on_done` or waitpid throws, the running children are stopped (SIGTERM,
    /// SIGKILL after kChildGraceSeconds) and reaped before the exception leaves run().
    bool run(const std::function<std::optional<ChildJob>()>& next,
             const std::function<void(const ChildResult&)>& on_done);

    /// The signal that interrupted the last run(), or 0.
    int interrupt_signal() const { return interrupt_signal_; }

private:
    int workers_;
    int interrupt_signal_ = 0;
};

/// Runs one child to completion (same conventions); on SIGINT/SIGTERM/SIGHUP it is terminated.
ChildResult run_child(const ChildJob& job);

}  // namespace l2d::sweep
