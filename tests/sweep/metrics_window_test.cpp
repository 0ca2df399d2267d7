// Issue 14 point 6 in sweeps: a grid line `metrics-from = ...` reaches every point's run. Each
// point's summary.csv equals a direct `learn2drive run` with the same --metrics-from, its manifest
// records the window, and results.csv has the option as a column.
#include "tests/bridge/test_util.h"
#include "tests/sweep/sweep_test_util.h"

#include <gtest/gtest.h>

#include <map>

namespace l2d::sweep {
namespace {
namespace fs = std::filesystem;
using l2d::test::fresh_dir;
using l2d::test::read_file;
using l2d::test::run_cli;
using l2d::test::write_text;

TEST(SweepMetricsWindow, GridSetsMetricsFromForEachPoint) {
    const fs::path base = fs::absolute(fresh_dir("sweep-metrics-from"));
    const std::string run_options = "engine = euler\nscenario = ring\nperturbation = 1\nduration = 30\n";
    write_text(base / "grid.in", run_options + "metrics-from = 0, 15\n");
    const auto r = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", (base / "out").string(), "--workers", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string results = read_file(base / "out" / "results.csv");
    EXPECT_EQ(results.rfind("point,point_id,engine,scenario,perturbation,duration,metrics-from,outcome,", 0), 0u) << results;

    std::map<std::string, std::string> summary_by_window;  // metrics_from_s as written -> summary.csv
    for (const auto& id : sweep_test::finished_points(base / "out")) {
        const fs::path point = base / "out" / "points" / id;
        const std::string manifest = read_file(point / "manifest.json");
        for (const char* from : {"0", "15"})
            if (manifest.find("\"metrics_from_s\": " + std::string(from) + ",") != std::string::npos)
                summary_by_window[from] = read_file(point / "summary.csv");
    }
    ASSERT_EQ(summary_by_window.size(), 2u) << "one point per window, each recorded in its manifest";
    EXPECT_NE(summary_by_window["0"], summary_by_window["15"]);

    const fs::path direct = base / "direct";
    ASSERT_EQ(run_cli({"run", "--engine", "euler", "--scenario", "ring", "--perturbation", "1", "--duration", "30",
                       "--metrics-from", "15", "--out", direct.string()})
                  .exit_code,
              0);
    EXPECT_EQ(summary_by_window["15"], read_file(direct / "summary.csv"));
}

TEST(SweepMetricsWindow, BadMetricsFromFailsItsPointNamingTheOption) {
    const fs::path base = fs::absolute(fresh_dir("sweep-metrics-from-bad"));
    write_text(base / "grid.in", "engine = euler\nscenario = ring\nduration = 10\nmetrics-from = 10\n");
    const auto r = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", (base / "out").string(), "--workers", "1"});
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("--metrics-from"), std::string::npos) << r.err;
    EXPECT_TRUE(sweep_test::finished_points(base / "out").empty());
}

}  // namespace
}  // namespace l2d::sweep
