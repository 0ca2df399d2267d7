// learn2drive ring-benchmark's option checks (issue 13 point 2): every numeric option has a range,
// checked before any ring runs; outside it: exit 2, one line naming the option, nothing written.
// Before, `--duration 1e12` and `--rings 1e9` started runs that would not end.
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace l2d {
namespace {

namespace fs = std::filesystem;

TEST(RingBenchmarkCli, NumbersOutsideTheirRangeAreOneLineExitTwoAndWriteNothing) {
    const fs::path out = test::fresh_dir("ring-benchmark-bad") / "out";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--duration", "1e12"}, "--duration: 1000000000000 s is above the limit of 1000000 s"},
        {{"--duration", "-5"}, "--duration: must be >= 0"},
        {{"--rings", "230,1e9"}, "--rings: 1000000000 m is above the limit of 100000 m"},
        {{"--rings", "0"}, "--rings: 0 m is not a length > 0"},
        {{"--vehicles", "1"}, "--vehicles: must be >= 2"},
        {{"--vehicles", "1000000"}, "--vehicles: 1000000 vehicles is above the limit of 100000 vehicles"},
        {{"--perturbation", "1e300"}, "--perturbation: 1e+300 m is above the limit of 1000 m"},
        {{"--fs-ratio", "100"}, "--fs-ratio: 100 (fraction) is above the limit of 2 (fraction)"},
        {{"--av-start", "nan"}, "--av-start: must be >= 0"},
        {{"--controllers", "idm,telepathy"}, "--controllers: unknown controller 'telepathy'"},
        // Found by a break-it review: these ran nothing (exit 0, empty tables), failed in the first
        // run after .work/ and timespace/ were made, or handed SUMO a wrapped-around seed.
        {{"--controllers", ""}, "--controllers: empty list"},
        {{"--controllers", "idm,"}, "--controllers: '' is not valid"},
        {{"--engines", ""}, "--engines: empty list"},
        {{"--engines", "euler,carla"}, "--engines: 'carla' is not sumo or euler"},
        {{"--controllers", "lstm", "--model", "/nonexistent.l2dm"}, "--model: "},
        {{"--seeds", "-1"}, "--seeds: '-1' is not valid"},
        {{"--seeds", "2147483648"}, "--seeds: must be an integer in [0, 2147483647]"},
        {{"--rings", "230,"}, "--rings: '' is not valid"},
        // A break-it review: a ring the layout refuses failed after DIR/.work/ and timespace/ were
        // made, naming run's --ring-length.
        {{"--rings", "0.5"}, "--rings: 0.5 m is too short for 22 vehicles of 5 m"},
        {{"--rings", "230", "--perturbation", "999"}, "--perturbation: 999 m is more than a quarter of the gap"},
        // A break-it review: a seed, ring or controller given twice ran the same runs again and
        // reported their spread over "4 seeds" as 0; a --model no row reads was ignored.
        {{"--seeds", "1,1"}, "--seeds: '1' is listed twice"},
        {{"--rings", "260,260"}, "--rings: '260' is listed twice"},
        {{"--controllers", "idm,idm"}, "--controllers: 'idm' is listed twice"},
        {{"--controllers", "idm", "--model", "/nonexistent.l2dm"}, "--model: none of --controllers reads a model file (idm)"},
    };
    for (const auto& [extra, expected] : cases) {
        std::vector<std::string> args{"ring-benchmark", "--out", out.string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = test::run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << expected << ": " << r.err;
        EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(out)) << expected;
    }
    // --out naming a file is bad input (it was "internal error: filesystem error", exit 1).
    const fs::path file = out.parent_path() / "a-file";
    test::write_text(file, "x");
    const auto r = test::run_cli({"ring-benchmark", "--out", file.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--out: " + file.string() + " exists and is not a directory"), std::string::npos) << r.err;
}

// A break-it review: SIGINT left DIR/.work/ and the finished runs' time-space CSVs. The benchmark
// writes into a staging folder that becomes DIR at the end: an interrupted one leaves nothing.
TEST(RingBenchmarkCli, AnInterruptedBenchmarkLeavesNothing) {
    const fs::path base = test::fresh_dir("ring-benchmark-int");
    fs::create_directories(base);
    const fs::path out = base / "out", logs = base.parent_path() / "ring-benchmark-int-logs";
    fs::remove_all(logs);  // an earlier run's stdout would be read as this one's
    fs::create_directories(logs);
    test::Child c = test::start_cli({"ring-benchmark", "--out", out.string(), "--rings", "230", "--seeds", "1,2,3,4,5,6",
                                     "--engines", "euler", "--controllers", "idm,follower_stopper,pi_saturation",
                                     "--duration", "30000", "--av-start", "10", "--window-start", "30", "--no-plots"},
                                    logs);
    // Interrupted once its first run has finished (its line on stdout), with 17 more to go (~1.5 s each).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (test::read_file(c.out).find("ring 230 m, euler") == std::string::npos && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::kill(c.pid, SIGINT);
    EXPECT_EQ(c.wait(), 130) << test::read_file(c.err);
    EXPECT_NE(test::read_file(c.err).find("interrupted by SIGINT"), std::string::npos) << test::read_file(c.err);
    EXPECT_NE(test::read_file(c.out).find("ring 230 m, euler"), std::string::npos) << "no run had finished: no test";
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(fs::is_empty(base)) << test::files_in(base).size() << " entries left, e.g. a staging folder";
}

// README says a newly registered controller works with the benchmarks' --controllers; the ring
// benchmark took only its own four (linear_acc was refused, exit 2). Any registered controller
// now runs with its defaults and the safety filter, as a row of its own.
TEST(RingBenchmarkCli, AnyRegisteredControllerRunsAsARowOfItsOwn) {
    const fs::path out = test::fresh_dir("ring-benchmark-any") / "out";
    const auto r = test::run_cli({"ring-benchmark", "--out", out.string(), "--controllers", "idm,linear_acc",
                                  "--rings", "230", "--engines", "euler", "--seeds", "1", "--duration", "60",
                                  "--av-start", "20", "--window-start", "30", "--no-plots"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string table = test::read_file(out / "ring_benchmark.md");
    EXPECT_NE(table.find("linear_acc"), std::string::npos) << table;
    EXPECT_NE(table.find("human (IDM)"), std::string::npos) << table;
}

}  // namespace
}  // namespace l2d
