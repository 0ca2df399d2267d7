// The one way the project starts other programs (netconvert, sweep workers, the plotting
// scripts, `learn2drive run --help`): fork + exec, no shell, argv passed as is (argv[0] is
// searched in PATH when it has no '/'). The child reads /dev/null, is killed with its parent
// (PR_SET_PDEATHSIG, so a SIGKILLed sweep leaves no orphan simulation behind) and gets SIGINT,
// SIGTERM and SIGPIPE back at their defaults (the parent may ignore SIGPIPE: see the --gui engine).
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace l2d {

struct ProcessSpec {
    ProcessSpec(std::vector<std::string> argv_, std::string log_path_ = "", bool append_log_ = false)
        : argv(std::move(argv_)), log_path(std::move(log_path_)), append_log(append_log_) {}

    std::vector<std::string> argv;
    std::string log_path;     ///< stdout and stderr of the child; "" = the parent's own
    bool append_log = false;  ///< append to log_path instead of truncating it
    std::string stderr_path;  ///< when set, stderr goes here instead (truncated), stdout to log_path
};

struct ProcessStatus {
    int exit_code = -1;  ///< the child's exit status; -1 when killed by a signal
    int signal = 0;      ///< the terminating signal, or 0
    /// exit_code, or 128 + signal (the shell's convention).
    int code() const { return signal ? 128 + signal : exit_code; }
};

/// Starts the child; it exits 127 when argv[0] cannot be run and 126 when a log cannot be
/// opened. Throws InternalError when fork fails.
pid_t start_process(const ProcessSpec& spec);
/// Forks without exec: the child, the same program image with a copy of the parent's memory,
/// runs `body` and exits with its return value (when it throws: an l2d::Error's exit code, else 2;
/// what() on its stderr), with
/// stdout and stderr to `log_path` (truncated) and the conventions above (stdin /dev/null, killed
/// with its parent, default SIGINT/SIGTERM/SIGPIPE). For work that needs what the parent has
/// already loaded (l2d-train's seeds, tools/train/svo_trainer.h). Only a single-threaded parent
/// may call it (the child would inherit the calling thread alone, and with it locks held by
/// others): throws InternalError when the process has more than one thread or fork fails.
pid_t start_function(const std::function<int()>& body, const std::string& log_path);
/// Decodes a waitpid status.
ProcessStatus process_status(int wait_status);
/// Waits for `pid` (retrying on EINTR); throws InternalError when waitpid fails.
ProcessStatus wait_process(pid_t pid);
/// Starts the child and waits for it: its status code (127: it could not be started).
int run_process(const ProcessSpec& spec);
/// The first line of the log at `path` that contains "rror" (Error/error), or its first line, or "".
std::string first_error_line(const std::string& path);
/// The file execvp would run for `program` (searched in PATH when it has no '/'): a regular file
/// this process may execute; "" when there is none.
std::string find_program(const std::string& program);
/// The child's standard output (its stderr discarded); "" when it cannot be run.
std::string capture_output(const std::vector<std::string>& argv);

}  // namespace l2d
