// Grid files of `learn2drive sweep`: the Cartesian product of `learn2drive run` options.
//
// Format (one option per line, '#' starts a comment):
//     name = item[, item ...]
// `name` is a long option of `learn2drive run` without the dashes (phi, vehicles, seed, engine,
// controller, sensor-noise, av, idm-params, ...). Each item is
//     a value           pi/4, 0.3, sumo, data/lead_profiles/default.csv
//     "a quoted value"  taken literally (needed for commas: av = "2", "2,6")
//     a:b:n             n evenly spaced numbers from a to b inclusive (a, b may be pi expressions:
//                       phi = 0:pi/2:7 is 0, pi/12, ..., pi/2)
//     a..b              the integers a, a+1, ..., b (seed = 1..8)
// A line with one value sets that option for every point. Points are numbered 0..N-1 in
// row-major order: the first line varies slowest, the last line fastest.
// The repeatable options of run (controller-param, replay, sumo-arg) may have several lines, each
// an axis of its own, so a point can set several controller parameters:
//     controller-param = r_mps=4, r_mps=5        # 2 values
//     controller-param = r_window_s=0, r_window_s=30
// Lines of controller-param must set different parameter names (a point never sets one twice).
#pragma once

#include <cstddef>
#include <set>
#include "common/error.h"

#include <string>
#include <utility>
#include <vector>

namespace l2d::sweep {

/// One `learn2drive run` option and its value as text, e.g. {"phi", "pi/4"}.
using Setting = std::pair<std::string, std::string>;

/// The options of one point, in grid-file order.
struct Point {
    std::vector<Setting> settings;
    /// The value of option `name` (its occurrence-th setting, counting from 0, for a repeated
    /// option), or nullptr.
    const std::string* find(const std::string& name, int occurrence = 0) const;
};

/// Every option name the points set, in first-seen order, each once: the option columns of a table
/// merged from points built by a command (platoon-benchmark, reproduce), not from a grid.
std::vector<std::string> setting_names(const std::vector<Point>& points);

struct Axis {
    std::string name;
    std::vector<std::string> values;
    int line = 0;
};

struct Grid {
    std::string source;  ///< the file name, for messages
    std::vector<Axis> axes;

    std::size_t size() const;
    /// Point `index` in [0, size()).
    Point point(std::size_t index) const;
    std::vector<Point> points() const;
    /// Option names in file order (the option columns of results.csv; a repeated option appears
    /// once per line).
    std::vector<std::string> names() const;
};

/// Parses grid text; `source` names it in error messages. Throws InputError.
Grid parse_grid(const std::string& text, const std::string& source);
/// Reads and parses a grid file. Throws InputError (also for a missing file).
Grid load_grid(const std::string& path);

/// Throws InputError when the grid sets an option `learn2drive run` does not have (`known`), or one
/// the sweep sets itself or that cannot differ per point (out, config, help, ...).
void check_option_names(const Grid& grid, const std::set<std::string>& known);

}  // namespace l2d::sweep
