// Grid files: values, ranges, quoting, point order and ids, and one test per kind of malformed grid.
#include "tools/sweep/grid.h"
#include "tools/sweep/point_id.h"
#include "tools/sweep/shared_runs.h"

#include <gtest/gtest.h>

#include <chrono>
#include <numbers>
#include <optional>
#include <string>

namespace l2d::sweep {
namespace {

// A point shares the run of the first point with the same settings that reach the run: here
// controller "a" reads no phi; two points with the same options have one id and folder, and
// share nothing.
TEST(SharedRuns, APointSharesTheFirstRunWithTheSameSettingsThatReachIt) {
    const RunSettings without_phi_of_a = [](const Point& p) {
        std::vector<Setting> out;
        for (const Setting& s : p.settings)
            if (!(s.first == "phi" && *p.find("controller") == "a")) out.push_back(s);
        return out;
    };
    const Grid g = parse_grid("controller = a, b\nphi = 0, pi/2\nseed = 1, 2\n", "g");
    // a: phi 0 (points 0, 1: seeds 1, 2), phi pi/2 (2, 3); b: 4-7.
    const std::vector<std::optional<std::size_t>> expected{std::nullopt, std::nullopt, 0, 1, std::nullopt,
                                                           std::nullopt, std::nullopt, std::nullopt};
    EXPECT_EQ(shared_runs(g.points(), without_phi_of_a), expected);
    const Point same{{{"controller", "a"}, {"phi", "0"}}};
    EXPECT_EQ(shared_runs({same, same}, without_phi_of_a), (std::vector<std::optional<std::size_t>>(2)));
    const RunSettings all = [](const Point& p) { return p.settings; };
    EXPECT_EQ(shared_runs(g.points(), all), (std::vector<std::optional<std::size_t>>(8)));  // every point reads all
    // Two repeatable options of which the second reaches no run: points differing in it share.
    const RunSettings first_param_only = [](const Point& p) { return std::vector<Setting>{p.settings.front()}; };
    const Grid params = parse_grid("controller-param = x=1, x=2\ncontroller-param = b.y=1, b.y=2\n", "g");
    EXPECT_EQ(shared_runs(params.points(), first_param_only),
              (std::vector<std::optional<std::size_t>>{std::nullopt, 0, std::nullopt, 2}));
}

TEST(Grid, ListsRangesAndQuotesExpandInFileOrder) {
    const Grid g = parse_grid(
        "# comment\n"
        "scenario = platoon   # trailing comment\n"
        "phi = 0:pi/2:3\n"
        "seed = 1..3\n"
        "av = \"2\", \"2,6\"\n",
        "g");
    ASSERT_EQ(g.axes.size(), 4u);
    EXPECT_EQ(g.size(), 1u * 3 * 3 * 2);
    EXPECT_EQ(g.axes[1].values, (std::vector<std::string>{"0", "0.7853981633974483", "1.5707963267948966"}));
    EXPECT_EQ(std::stod(g.axes[1].values[2]), std::numbers::pi / 2);  // the stop is exact
    EXPECT_EQ(g.axes[2].values, (std::vector<std::string>{"1", "2", "3"}));
    EXPECT_EQ(g.axes[3].values, (std::vector<std::string>{"2", "2,6"}));
    // Row-major: the last line varies fastest.
    EXPECT_EQ(*g.point(0).find("av"), "2");
    EXPECT_EQ(*g.point(1).find("av"), "2,6");
    EXPECT_EQ(*g.point(2).find("seed"), "2");
    EXPECT_EQ(*g.point(17).find("phi"), "1.5707963267948966");
    EXPECT_EQ(g.names(), (std::vector<std::string>{"scenario", "phi", "seed", "av"}));
}

TEST(Grid, MixedItemsAndPathsWithDots) {
    const Grid g = parse_grid("phi = 0, pi/12:pi/6:2, pi/2\nlead-profile = ../data/x.csv, \"a:b\"\n", "g");
    EXPECT_EQ(g.axes[0].values.size(), 4u);
    EXPECT_EQ(g.axes[1].values, (std::vector<std::string>{"../data/x.csv", "a:b"}));
}

TEST(Grid, LinspaceOfPlainNumbers) {
    const Grid g = parse_grid("sensor-noise = 0:0.5:3\n", "g");
    EXPECT_EQ(g.axes[0].values, (std::vector<std::string>{"0", "0.25", "0.5"}));
}

TEST(PointId, DependsOnTheOptionsNotTheirOrder) {
    const Grid a = parse_grid("phi = pi/4\nseed = 3\n", "a");
    const Grid b = parse_grid("seed = 3\nphi = pi/4\n", "b");
    const Grid c = parse_grid("seed = 4\nphi = pi/4\n", "c");
    EXPECT_EQ(point_id(a.point(0)), point_id(b.point(0)));
    EXPECT_NE(point_id(a.point(0)), point_id(c.point(0)));
    EXPECT_EQ(point_id(a.point(0)).size(), 16u);
    EXPECT_EQ(point_config_text(a.point(0)), "# learn2drive sweep point " + point_id(a.point(0)) + "\nphi = pi/4\nseed = 3\n");
}

/// Each malformed grid gives one line naming the file, the line and the problem.
void expect_grid_error(const std::string& text, const std::string& message_part, const std::string& line = "g:") {
    try {
        Grid g = parse_grid(text, "g");
        check_option_names(g, {"phi", "seed", "vehicles", "engine"});
        FAIL() << "no error for:\n" << text;
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(message_part), std::string::npos) << what;
        EXPECT_EQ(what.rfind(line, 0), 0u) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

TEST(GridErrors, EachKindHasItsMessage) {
    expect_grid_error("", "no options set");
    expect_grid_error("# only a comment\n", "no options set");
    expect_grid_error("phi 0.5\n", "g:1: expected 'name = value");
    expect_grid_error("Phi = 1\n", "g:1: 'Phi' is not an option name");
    expect_grid_error("phi =\n", "g:1: empty value");
    expect_grid_error("phi = 0,,1\n", "g:1: empty value");
    expect_grid_error("phi = 0, 1,\n", "g:1: empty value");
    expect_grid_error("seed = 1\nseed = 2\n", "g:2: 'seed' is set twice (first on line 1)");
    expect_grid_error("seed = 1, 1\n", "g:1: value '1' of 'seed' is listed twice");
    expect_grid_error("phi = \"0.5\n", "g:1: unterminated quote");
    expect_grid_error("phi = a\"0.5\"\n", "g:1: a quote must enclose a whole value");
    expect_grid_error("phi = \"0.5\"x\n", "g:1: text after a closing quote");
    expect_grid_error("phi = 0:1\n", "g:1: range '0:1' must be start:stop:count");
    expect_grid_error("phi = 0:1:\n", "must be start:stop:count");
    expect_grid_error("phi = 0:x:3\n", "start and stop must be numbers or multiples of pi");
    expect_grid_error("phi = 0:1:1\n", "count must be an integer >= 2");
    expect_grid_error("phi = 0:1:2.5\n", "count must be an integer >= 2");
    expect_grid_error("seed = 5..1\n", "g:1: range '5..1' is empty");
    expect_grid_error("seed = 0..2000000\n", "makes more than 1000000 values");
    expect_grid_error("seed = 1..1000\nphi = 0:1:1001\n", "more than 1000000 points");
    expect_grid_error("phy = 0\n", "g:1: 'phy' is not an option of learn2drive run");
    expect_grid_error("seed = 1\nout = x\n", "g:2: 'out' cannot be set in a grid");
    expect_grid_error("config = x\n", "'config' cannot be set in a grid");
    expect_grid_error("record-dir = /tmp/elsewhere\n", "'record-dir' cannot be set in a grid");  // a README review: accepted, ignored
    // A break-it review: the same number written twice ran twice under two ids.
    expect_grid_error("phi = 0, 0.0\n", "g:1: value '0.0' of 'phi' is the same number as '0' (listed twice)");
    expect_grid_error("phi = pi/2, 1.5707963267948966\n", "is the same number as 'pi/2'");
    expect_grid_error("seed = 1, -0, 0\n", "value '0' of 'seed' is the same number as '-0'");
    // A break-it review: `controller-param = r_mps=4, r_mps=4.0` ran two identical points.
    expect_grid_error("controller-param = r_mps=4, r_mps=4.0\n",
                      "g:1: value 'r_mps=4.0' of 'controller-param' is the same setting as 'r_mps=4' (listed twice)");
    expect_grid_error("controller-param = follower_stopper.r_mps = 4, follower_stopper.r_mps=+4e0\n", "is the same setting as");
    expect_grid_error("controller-param = \"r_mps=4,r_window_s=3\", \"r_window_s=3.0, r_mps=4\"\n", "is the same setting as");
    EXPECT_NO_THROW(parse_grid("controller-param = r_mps=4, r_mps=40, r_window_s=4, idm.r_mps=4, r_mps=x, r_mps=y\n", "g"));
    // A break-it review: classic Mac line ends made one line, and a 2 MB line was quoted whole.
    expect_grid_error("engine = euler\rduration = 5\rseed = 1\r", "g: line 1 ends in a carriage return alone");
    expect_grid_error("seed = 1\r\nphi = 0\rseed = 2\r\n", "g: line 2 ends in a carriage return alone");
    expect_grid_error(std::string(5000, 'x') + "\n", "g:1: expected 'name = value[, value ...]', got '" + std::string(120, 'x') +
                                                          "...' (5000 characters)");
}

// Issue 13 F6: the range's length check overflowed (b - a in signed arithmetic) and the sweep
// grew to 4.3 GB; now one InputError before any value is made.
TEST(Grid, FullInt64RangeIsRefusedWithoutOverflow) {
    expect_grid_error("seed = -9223372036854775808..9223372036854775807\n",
                      "g:1: range '-9223372036854775808..9223372036854775807' makes more than 1000000 values");
    expect_grid_error("seed = 0..9223372036854775807\n", "makes more than 1000000 values");
    // Ranges near the ends of the type that are short are fine (no overflow in the loop either).
    const Grid g = parse_grid("seed = 9223372036854775805..9223372036854775807\n", "g");
    EXPECT_EQ(g.axes[0].values, (std::vector<std::string>{"9223372036854775805", "9223372036854775806", "9223372036854775807"}));
    const Grid h = parse_grid("seed = -9223372036854775808..-9223372036854775807\n", "g");
    EXPECT_EQ(h.axes[0].values, (std::vector<std::string>{"-9223372036854775808", "-9223372036854775807"}));
    // Many ranges on one line are capped together, not one by one.
    std::string many = "seed = ";
    for (int k = 0; k < 3; ++k) many += (k ? ", " : "") + std::to_string(k * 1000000) + ".." + std::to_string(k * 1000000 + 499999);
    expect_grid_error(many + "\n", "more than 1000000 values");
}

// Issue 13 F16: 200,000 values on one line took 26 s (a pairwise duplicate check). Linear now:
// measured 0.2 s here; the bound leaves room for a slow, loaded CI machine, and a quadratic
// check would still take far longer (26 s measured before the fix).
TEST(Grid, ParsingTwoHundredThousandValuesIsLinear) {
    std::string text = "seed = ";
    for (int i = 0; i < 200000; ++i) text += (i ? ", " : "") + std::to_string(i);
    text += "\n";
    const auto t0 = std::chrono::steady_clock::now();
    const Grid g = parse_grid(text, "g");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(g.size(), 200000u);
    EXPECT_LT(seconds, 5.0);
    // The duplicate check still works at that size.
    expect_grid_error(text.substr(0, text.size() - 1) + ", 199999\n", "value '199999' of 'seed' is listed twice");
}

}  // namespace
}  // namespace l2d::sweep
