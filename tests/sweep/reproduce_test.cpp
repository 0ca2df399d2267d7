// learn2drive reproduce on the Euler engine with short runs: tables (Markdown, CSV) and the plots,
// each PNG checked valid and not blank by tools/plot/l2d_plot.py check.
#include "tests/bridge/test_util.h"
#include "tests/sweep/sweep_test_util.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>

#include <chrono>
#include <functional>
#include <cstdlib>
#include <thread>

namespace l2d {
namespace {
namespace fs = std::filesystem;
using test::fresh_dir;
using test::read_file;
using test::run_cli;

using test::have_matplotlib;

TEST(Reproduce, TablesAndPlotsFromAShortEulerRun) {
    if (!have_matplotlib()) GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (tools/install-deps.sh installs python3-matplotlib)";
    const fs::path dir = fresh_dir("reproduce-euler");
    const auto r = run_cli({"reproduce", "--engine", "euler", "--duration", "40", "--workers", "2", "--progress", "lines",
                            "--out", dir.string()});
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("#### Mean speed (m/s), 5 vehicles"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("#### Minimum gap (m), 5 vehicles"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("reproduce: 13 runs"), std::string::npos) << r.out;
    for (int n : {5, 8, 10}) {
        const std::string md = read_file(dir / "tables" / ("platoon_" + std::to_string(n) + ".md"));
        EXPECT_NE(md.find("| vehicle | role | phi = 0 | phi = pi/4 | change vs phi = 0 | phi = pi/2 | change vs phi = 0 |"),
                  std::string::npos) << md;
        EXPECT_NE(md.find("| v" + std::to_string(n) + " | human |"), std::string::npos) << md;
        const std::string csv = read_file(dir / "tables" / ("platoon_" + std::to_string(n) + ".csv"));
        EXPECT_EQ(csv.rfind("metric,vehicle,role,phi=0,phi=pi/4,change_pct_phi=pi/4,phi=pi/2,change_pct_phi=pi/2\n", 0), 0u);
        EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 * n);
    }
    const std::string ten = read_file(dir / "tables" / "platoon_10.md");
    EXPECT_NE(ten.find("| v2 | av |"), std::string::npos);
    EXPECT_NE(ten.find("| v6 | av |"), std::string::npos) << "10 vehicles: AVs at 2 and 6";
    EXPECT_NE(read_file(dir / "tables.md").find("10 vehicles: 2 and 6"), std::string::npos);

    std::string pngs;
    for (const char* name : {"profiles_5veh", "profiles_8veh", "profiles_10veh", "bars_5veh", "bars_8veh", "bars_10veh",
                             "headway_bars", "phi_transition"}) {
        const fs::path p = dir / "plots" / (std::string(name) + ".png");
        EXPECT_TRUE(fs::exists(p)) << p;
        pngs += " '" + p.string() + "'";
    }
    const std::string check = "/usr/bin/python3 '" L2D_SOURCE_DIR "/tools/plot/l2d_plot.py' check --min-kb 15" + pngs +
                              " > '" + (dir / "check.log").string() + "' 2>&1";
    EXPECT_EQ(std::system(check.c_str()), 0) << read_file(dir / "check.log");

    EXPECT_NE(read_file(dir / "tables.md").find("the first 40 s of the profile (--duration)"), std::string::npos);

    // A rerun reuses every point. Its tables are rewritten without plots (--no-plots): the plots of
    // the earlier tables go (a break-it review: a rerun with other options kept 8 plots of the first),
    // a file of the user's in plots/ stays.
    test::write_text(dir / "plots" / "notes.txt", "mine\n");
    const auto again = run_cli({"reproduce", "--engine", "euler", "--duration", "40", "--no-plots", "--out", dir.string()});
    EXPECT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.out.find("(0 run now, 13 reused)"), std::string::npos) << again.out;
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir / "plots")) left.push_back(e.path().filename().string());
    EXPECT_EQ(left, std::vector<std::string>{"notes.txt"});
}

TEST(Reproduce, BadOptionsExitTwo) {
    EXPECT_EQ(run_cli({"reproduce"}).exit_code, 2);
    const auto r = run_cli({"reproduce", "--out", "x", "--engine", "warp"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--engine: expected sumo or euler"), std::string::npos) << r.err;
    // Plot options are checked before any run.
    const auto f = run_cli({"reproduce", "--out", "x", "--plot-format", "gif"});
    EXPECT_EQ(f.exit_code, 2);
    EXPECT_NE(f.err.find("--plot-format: expected png, svg or pdf"), std::string::npos) << f.err;
    const auto d = run_cli({"reproduce", "--out", "x", "--plot-dpi", "5"});
    EXPECT_EQ(d.exit_code, 2);
    EXPECT_NE(d.err.find("--plot-dpi: '5' is not a number in [10, 1200]"), std::string::npos) << d.err;
    EXPECT_FALSE(std::filesystem::exists("x"));
    // Issue 13 F24: options passed on to the points' runs are checked before any point runs (an
    // unknown controller failed all 13 points, exit 1, and left points/ and results.csv). The last
    // two were found by a break-it review: both ran all 13 points.
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--controller", "nosuch"}, "learn2drive reproduce: --controller nosuch: unknown controller 'nosuch' (known:"},
        {{"--duration", "1e12"}, "--duration: 1000000000000 s is above the limit of 1000000 s"},
        {{"--workers", "100000"}, "--workers: 100000 processes is above the limit of 1024 processes"},
        {{"--progress", "bogus"}, "--progress: expected auto, bar or lines, got 'bogus'"},
        {{"--controller", ""}, "--controller: empty name"},
        // A break-it review: every point's options are checked as run checks them (this ran all 13
        // points to fail them, exit 1, and wrote results.csv and failed/).
        {{"--duration", "500"}, "--duration: 500 s is longer than the lead profile (319.9 s in "},
        {{"--duration", "0.01"}, "--duration: 0.01 s is shorter than one step"},
    };
    for (const auto& [extra, expected] : cases) {
        std::vector<std::string> args{"reproduce", "--out", "x"};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto c = run_cli(args);
        EXPECT_EQ(c.exit_code, 2) << c.err;
        EXPECT_EQ(std::count(c.err.begin(), c.err.end(), '\n'), 1) << c.err;
        EXPECT_NE(c.err.find(expected), std::string::npos) << c.err;
    }
    EXPECT_FALSE(std::filesystem::exists("x"));
}

bool wait_for(const std::function<bool()>& condition, double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!condition()) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
}

// Issue 13 point 4: SIGINT, SIGTERM and SIGHUP end reproduce cleanly while its points run
// (children stopped, work directories removed): exit 128 + signal.
class ReproduceSignal : public ::testing::TestWithParam<int> {};

TEST_P(ReproduceSignal, WhilePointsRunEndsCleanlyWithExitCode128PlusSignal) {
    const int sig = GetParam();
    const fs::path dir = fresh_dir("reproduce-signal-" + std::to_string(sig)) / "out";
    sweep_test::Child c = sweep_test::start_cli(
        {"reproduce", "--engine", "euler", "--workers", "2", "--no-plots", "--progress", "lines", "--out", dir.string()},
        dir.parent_path());
    ASSERT_GT(c.pid, 0);
    ASSERT_TRUE(wait_for([&] { return !sweep_test::temp_dirs(dir).empty(); }, 120)) << "no point started";
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    kill(c.pid, sig);
    const auto sent = std::chrono::steady_clock::now();
    EXPECT_EQ(c.wait(), 128 + sig) << read_file(c.err);
    // It stops at once (the children get SIGTERM), not after the remaining points have run.
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count(), 5.0);
    EXPECT_LT(sweep_test::finished_points(dir).size(), 13u) << "the sweep ran on to its end";
    EXPECT_NE(read_file(c.err).find("interrupted by " + std::string(sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP")),
              std::string::npos)
        << read_file(c.err);
    EXPECT_TRUE(sweep_test::temp_dirs(dir).empty()) << "work directories are removed";
    EXPECT_FALSE(fs::exists(dir / "tables.md"));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(sweep_test::processes_mentioning(dir.string()), 0) << "the running points are stopped";
}

// A break-it review: reproduce probed its controller with a 1 s child run in $TMPDIR (left there
// when killed), and TMPDIR naming no folder was an "internal error" (exit 1). The controller is
// checked in this process now, and a bad TMPDIR is bad input before any point runs.
TEST(Reproduce, AMissingTmpdirIsOneLineExitTwoBeforeAnyPoint) {
    const fs::path base = fresh_dir("reproduce-tmpdir");
    fs::create_directories(base);
    const std::string missing = (base / "no-such-tmp").string();
    // Through a shell: run_cli itself needs a temporary folder.
    const std::string cmd = "TMPDIR='" + missing + "' '" + std::string(L2D_CLI) + "' reproduce --engine euler --duration 2 "
                            "--no-plots --out '" + (base / "out").string() + "' 2> '" + (base / "err").string() + "'";
    const int status = std::system(cmd.c_str());
    const std::string err = read_file(base / "err");
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << err;
    EXPECT_NE(err.find("TMPDIR=" + missing + ": not a folder"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(base / "out"));
}

INSTANTIATE_TEST_SUITE_P(Signals, ReproduceSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP), [](const auto& p) {
    return p.param == SIGINT ? "SIGINT" : p.param == SIGTERM ? "SIGTERM" : "SIGHUP";
});

}  // namespace
}  // namespace l2d
