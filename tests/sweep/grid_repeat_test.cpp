// Grids with a repeated option: several controller-param lines (several parameters per run), the
// checks that keep a point from setting one parameter twice, and a sweep whose results.csv has
// one column per line and whose runs really received every parameter.
#include "tests/bridge/test_util.h"
#include "tests/sweep/sweep_test_util.h"
#include "tools/sweep/grid.h"
#include "tools/sweep/point_id.h"

#include <gtest/gtest.h>

namespace l2d::sweep {
namespace {
namespace fs = std::filesystem;
using l2d::test::fresh_dir;
using l2d::test::read_file;
using l2d::test::run_cli;
using l2d::test::write_text;

TEST(GridRepeat, ControllerParamLinesAreAxesOfTheirOwn) {
    const Grid g = parse_grid(
        "controller = follower_stopper\n"
        "controller-param = r_mps=4, r_mps=5\n"
        "controller-param = r_window_s=0, r_window_s=30, r_window_s=60\n",
        "g");
    EXPECT_EQ(g.size(), 6u);
    EXPECT_EQ(g.names(), (std::vector<std::string>{"controller", "controller-param", "controller-param"}));
    const Point p = g.point(5);
    EXPECT_EQ(*p.find("controller-param"), "r_mps=5");
    EXPECT_EQ(*p.find("controller-param", 1), "r_window_s=60");
    EXPECT_EQ(p.find("controller-param", 2), nullptr);
    EXPECT_EQ(point_config_text(p), "# learn2drive sweep point " + point_id(p) +
                                        "\ncontroller = follower_stopper\ncontroller-param = r_mps=5\n"
                                        "controller-param = r_window_s=60\n");
    EXPECT_NE(point_id(g.point(0)), point_id(g.point(1)));
}

void expect_error(const std::string& text, const std::string& part) {
    try {
        parse_grid(text, "g");
        FAIL() << "no error for:\n" << text;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
}

TEST(GridRepeat, OneParameterOnTwoLinesOrAMalformedOneIsRejected) {
    expect_error("controller-param = r_mps=4\ncontroller-param = r_mps=5, r_window_s=3\n",
                 "g:2: controller parameter 'r_mps' is also set on line 1");
    expect_error("controller-param = r_mps\n", "g:1: controller-param value 'r_mps' is not NAME=VALUE");
    expect_error("phi = 0\nphi = 1\n", "g:2: 'phi' is set twice (first on line 1)");  // not repeatable
}

TEST(GridRepeat, SweepPassesEveryParameterAndMergesOneColumnPerLine) {
    const fs::path base = fs::absolute(fresh_dir("grid-repeat"));
    write_text(base / "grid.in", "engine = euler\nduration = 10\nlead-profile = " L2D_SOURCE_DIR
                                 "/data/lead_profiles/synthetic_smooth.csv\ncontroller = follower_stopper\n"
                                 "controller-param = r_mps=4, r_mps=5\ncontroller-param = a_min_mps2=-0.5, a_min_mps2=-1\n");
    const auto r = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", (base / "out").string(), "--workers", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string results = read_file(base / "out" / "results.csv");
    EXPECT_EQ(results.rfind("point,point_id,engine,duration,lead-profile,controller,controller-param,controller-param.2,outcome,", 0), 0u)
        << results;
    EXPECT_NE(results.find(",r_mps=5,a_min_mps2=-0.5,"), std::string::npos) << results;
    // Each run's manifest lists both parameters it was given, and the 4 runs differ.
    std::set<std::string> summaries;
    for (const auto& id : sweep_test::finished_points(base / "out")) {
        const std::string manifest = read_file(base / "out" / "points" / id / "manifest.json");
        EXPECT_NE(manifest.find("r_mps="), std::string::npos) << manifest;
        EXPECT_NE(manifest.find("a_min_mps2="), std::string::npos) << manifest;
        summaries.insert(read_file(base / "out" / "points" / id / "summary.csv"));
    }
    EXPECT_EQ(summaries.size(), 4u);
}

}  // namespace
}  // namespace l2d::sweep
