// learn2drive ring-benchmark's option checks (issue 13 point 2): every numeric option has a range,
// checked before any ring runs; outside it: exit 2, one line naming the option, nothing written.
// Before, `--duration 1e12` and `--rings 1e9` started runs that would not end.
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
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
