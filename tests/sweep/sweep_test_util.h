// Helpers of the sweep tests: a learn2drive child that can be signalled mid-way, grid files,
// comparisons of sweep directories.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace l2d::sweep_test {

/// A learn2drive child process (no shell), stdout/stderr into files in `log_dir`.
struct Child {
    pid_t pid = -1;
    std::filesystem::path out, err;
    /// Waits; returns the exit code, or 128 + signal.
    int wait();
};
Child start_cli(const std::vector<std::string>& args, const std::filesystem::path& log_dir);

/// Finished point directories (not work dirs) under DIR/points.
std::vector<std::string> finished_points(const std::filesystem::path& sweep_dir);
/// Work directories (.tmp-*) under DIR/points.
std::vector<std::string> temp_dirs(const std::filesystem::path& sweep_dir);
/// Processes whose command line mentions `text` (other than this test).
int processes_mentioning(const std::string& text);

/// A small grid of `points` Euler points (2 x points/2) behind the shipped synthetic profile.
std::string small_grid(int phis, int seeds, double duration_s);

}  // namespace l2d::sweep_test
