// Grid files: values, ranges, quoting, point order and ids, and one test per kind of malformed grid.
#include "tools/sweep/grid.h"
#include "tools/sweep/point_id.h"

#include <gtest/gtest.h>

#include <numbers>

namespace l2d::sweep {
namespace {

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
    expect_grid_error("seed = 0..2000000\n", "too long");
    expect_grid_error("seed = 1..1000\nphi = 0:1:1001\n", "more than 1000000 points");
    expect_grid_error("phy = 0\n", "g:1: 'phy' is not an option of learn2drive run");
    expect_grid_error("seed = 1\nout = x\n", "g:2: 'out' cannot be set in a grid");
    expect_grid_error("config = x\n", "'config' cannot be set in a grid");
}

}  // namespace
}  // namespace l2d::sweep
