// Running helper programs (netconvert) without a shell: argv is passed as is.
#pragma once

#include <string>
#include <vector>

namespace l2d {

/// Runs argv[0] (searched in PATH) with stdout and stderr appended to log_path; returns its
/// exit code, or 127 when it cannot be started.
int run_process(const std::vector<std::string>& argv, const std::string& log_path);
/// The first line of `path` that contains "rror" (Error/error), or its first line, or "".
std::string first_error_line(const std::string& path);

}  // namespace l2d
