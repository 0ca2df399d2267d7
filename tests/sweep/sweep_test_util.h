// Helpers of the sweep tests: a learn2drive child that can be signalled mid-way, grid files,
// comparisons of sweep directories.
#pragma once

#include "tests/bridge/test_util.h"

#include <filesystem>
#include <string>
#include <vector>

namespace l2d::sweep_test {

using l2d::test::Child;
using l2d::test::start_cli;

/// Finished point directories (not work dirs) under DIR/points.
std::vector<std::string> finished_points(const std::filesystem::path& sweep_dir);
/// Work directories (.tmp-*) under DIR/points.
std::vector<std::string> temp_dirs(const std::filesystem::path& sweep_dir);
/// Processes whose command line mentions `text` (other than this test).
int processes_mentioning(const std::string& text);

/// A small grid of 2 x phis x seeds Euler points (5 and 6 vehicles) behind the shipped synthetic
/// profile, the AV the lstm, which reads phi: every point a run of its own (shared_runs.h).
std::string small_grid(int phis, int seeds, double duration_s);

}  // namespace l2d::sweep_test
