// run_points with a stand-in `learn2drive` (a shell script) whose run dies of a signal: the
// failure names the signal, and the log's last line when the run printed one (a break-it review:
// a point whose run died of SIGSEGV or SIGKILL was reported as "(empty log)" alone).
#include "tools/sweep/point_id.h"
#include "tools/sweep/sweep_runner.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace l2d::sweep {
namespace {

namespace fs = std::filesystem;

/// The failure line of a one-point sweep into a fresh folder whose run is the shell script `body`.
std::string failure_of_run(const std::string& name, const std::string& body) {
    const fs::path dir = fs::temp_directory_path() / ("l2d_runner_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path script = dir / "learn2drive";
    std::ofstream(script) << "#!/bin/sh\nulimit -c 0\n" << body << "\n";
    fs::permissions(script, fs::perms::owner_all);
    SweepSettings settings;
    settings.out_dir = dir / "out";
    settings.learn2drive = script.string();
    const std::vector<Point> points = {Point{{{"seed", "1"}}}};
    const SweepReport r = run_points(points, all_indices(1), settings);
    EXPECT_EQ(r.failed, 1u) << name;
    std::string failure = r.failures.empty() ? "" : r.failures.front();
    EXPECT_EQ(failure.rfind("point 0 (" + point_id(points[0]) + "): ", 0), 0u) << failure;
    EXPECT_NE(failure.find(" (log: " + (dir / "out" / "failed").string()), std::string::npos) << failure;
    fs::remove_all(dir);
    return failure;
}

TEST(SweepRunner, ARunThatDiesOfASignalIsReportedByItsSignal) {
    EXPECT_NE(failure_of_run("kill", "echo 'learn2drive run: platoon with 5 vehicles'\nkill -s KILL $$")
                  .find("): killed by SIGKILL; the log's last line: learn2drive run: platoon with 5 vehicles (log: "),
              std::string::npos);
    EXPECT_NE(failure_of_run("segv", "kill -s SEGV $$").find("): died of SIGSEGV (core dumped?) before printing anything (log: "),
              std::string::npos);
    EXPECT_NE(failure_of_run("abrt", "echo started\nkill -s ABRT $$").find("): died of SIGABRT (core dumped?); the log's last line: started"),
              std::string::npos);
    // A run that exits with an error is reported by its last line, as before.
    EXPECT_NE(failure_of_run("exit", "echo 'learn2drive run: error: no such file'\nexit 2").find("): learn2drive run: error: no such file (log: "),
              std::string::npos);
}

}  // namespace
}  // namespace l2d::sweep
