#include "tools/sweep/grid.h"

#include "common/angle.h"
#include "common/atomic_file.h"
#include "common/format.h"
#include "common/input_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <string_view>
#include <unordered_set>

namespace l2d::sweep {
namespace {

constexpr std::size_t kMaxPoints = 1'000'000;
/// Options `learn2drive run` accepts several times (composing): a grid may give each several lines.
const std::set<std::string> kRepeatableOptions = {"controller-param", "replay", "sumo-arg"};

std::string trim(const std::string& s) { return trimmed(s, " \t\r"); }

struct Item {
    std::string text;
    bool quoted = false;
};

/// Splits the right-hand side at commas outside double quotes; removes a trailing comment.
std::vector<Item> split_items(const std::string& rhs, const std::string& where) {
    std::vector<Item> items(1);
    bool in_quotes = false, closed = false;
    for (char c : rhs) {
        if (in_quotes) {
            if (c == '"') {
                in_quotes = false;
                closed = true;
            } else {
                items.back().text += c;
            }
        } else if (c == '#') {
            break;
        } else if (c == '"') {
            if (closed || !trim(items.back().text).empty())
                throw InputError(where + ": a quote must enclose a whole value");
            in_quotes = true;
            items.back().quoted = true;
            items.back().text.clear();  // blanks before the quote
        } else if (c == ',') {
            items.emplace_back();
            closed = false;
        } else if (closed) {
            if (c != ' ' && c != '\t' && c != '\r') throw InputError(where + ": text after a closing quote");
        } else {
            items.back().text += c;
        }
    }
    if (in_quotes) throw InputError(where + ": unterminated quote");
    for (auto& item : items) {
        if (!item.quoted) item.text = trim(item.text);
        if (item.text.empty()) throw InputError(where + ": empty value (two commas, or a comma at an end)");
        if (item.text.find('#') != std::string::npos)
            throw InputError(where + ": a value cannot contain '#' (it starts a comment in run's config files)");
    }
    return items;
}

void expand_item(const Item& item, const std::string& where, std::vector<std::string>& out) {
    if (out.size() >= kMaxPoints) throw InputError(where + ": more than " + std::to_string(kMaxPoints) + " values");
    if (item.quoted) {
        out.push_back(item.text);
        return;
    }
    static const std::regex integer_range(R"((-?\d+)\.\.(-?\d+))");
    std::smatch m;
    if (std::regex_match(item.text, m, integer_range)) {
        const std::optional<long long> first = parse_integer(m[1].str()), last = parse_integer(m[2].str());
        if (!first || !last) throw InputError(where + ": range '" + item.text + "' is out of bounds");
        const long long a = *first, b = *last;
        if (b < a) throw InputError(where + ": range '" + item.text + "' is empty (end below start)");
        // b - a in unsigned arithmetic: exact for every b >= a (the signed difference overflows
        // for -9223372036854775808..9223372036854775807).
        const unsigned long long span = static_cast<unsigned long long>(b) - static_cast<unsigned long long>(a);
        if (span >= kMaxPoints || out.size() + span + 1 > kMaxPoints)
            throw InputError(where + ": range '" + item.text + "' makes more than " + std::to_string(kMaxPoints) + " values");
        for (unsigned long long k = 0; k <= span; ++k)
            out.push_back(std::to_string(static_cast<long long>(static_cast<unsigned long long>(a) + k)));
        return;
    }
    if (item.text.find(':') == std::string::npos) {
        out.push_back(item.text);
        return;
    }
    std::vector<std::string> parts;
    std::stringstream in(item.text);
    std::string part;
    while (std::getline(in, part, ':')) parts.push_back(trim(part));
    if (parts.size() != 3 || item.text.back() == ':')
        throw InputError(where + ": range '" + item.text + "' must be start:stop:count (quote a value containing ':')");
    double a = 0, b = 0;
    long long n = 0;
    try {
        a = parse_angle(parts[0]);
        b = parse_angle(parts[1]);
    } catch (const InputError&) {
        throw InputError(where + ": range '" + item.text + "': start and stop must be numbers or multiples of pi");
    }
    n = parse_integer(parts[2]).value_or(0);
    if (n < 2) throw InputError(where + ": range '" + item.text + "': count must be an integer >= 2");
    if (static_cast<unsigned long long>(n) + out.size() > kMaxPoints)
        throw InputError(where + ": range '" + item.text + "' makes more than " + std::to_string(kMaxPoints) + " values");
    for (long long i = 0; i < n; ++i) {
        // The last value is the stop itself, so 0:pi/2:7 never leaves [0, pi/2] by rounding.
        const double x = (i == n - 1) ? b : a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
        out.push_back(format_number(x, NumberStyle::unsigned_zero));
    }
}

/// A controller-param line's values are NAME=VALUE, and no earlier controller-param line sets one
/// of its names: run would silently keep only one of the two.
void check_parameter_names(const Grid& grid, const Axis& axis, const std::string& where) {
    auto param_name = [&](const std::string& value) {
        const auto eq = value.find('=');
        if (eq == std::string::npos || eq == 0)
            throw InputError(where + ": controller-param value '" + value + "' is not NAME=VALUE");
        return value.substr(0, eq);
    };
    for (const auto& earlier : grid.axes) {
        if (earlier.name != axis.name) continue;
        for (const auto& a : earlier.values)
            for (const auto& b : axis.values)
                if (param_name(a) == param_name(b))
                    throw InputError(where + ": controller parameter '" + param_name(b) + "' is also set on line " +
                                     std::to_string(earlier.line) + " (list its values on one line)");
    }
    for (const auto& v : axis.values) param_name(v);
}

}  // namespace

const std::string* Point::find(const std::string& name, int occurrence) const {
    for (const auto& [k, v] : settings)
        if (k == name && occurrence-- == 0) return &v;
    return nullptr;
}

std::vector<std::string> setting_names(const std::vector<Point>& points) {
    std::vector<std::string> names;
    for (const auto& p : points)
        for (const auto& [k, v] : p.settings)
            if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
    return names;
}

std::size_t Grid::size() const {
    if (axes.empty()) return 0;
    std::size_t n = 1;
    for (const auto& a : axes) n *= a.values.size();
    return n;
}

Point Grid::point(std::size_t index) const {
    Point p;
    p.settings.resize(axes.size());
    for (std::size_t k = axes.size(); k-- > 0;) {
        const auto& values = axes[k].values;
        p.settings[k] = {axes[k].name, values[index % values.size()]};
        index /= values.size();
    }
    return p;
}

std::vector<Point> Grid::points() const {
    std::vector<Point> out;
    for (std::size_t i = 0; i < size(); ++i) out.push_back(point(i));
    return out;
}

std::vector<std::string> Grid::names() const {
    std::vector<std::string> out;
    for (const auto& a : axes) out.push_back(a.name);
    return out;
}

/// The key of `value` as a number run reads (common/angle.h: decimals and multiples of pi), equal
/// for equal numbers however written (-0 is 0); nullopt for a value that is no number.
std::optional<std::string> number_key(const std::string& value) {
    static const std::regex integer(R"(\s*([+-]?)0*([0-9]+)\s*)");
    std::smatch m;
    if (std::regex_match(value, m, integer))  // exact, beyond a double's 2^53 too
        return (m[2].str() == "0" || m[1].str() != "-" ? "" : "-") + m[2].str();
    try {
        const double x = parse_angle(value);
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", x == 0.0 ? 0.0 : x);
        return std::string(buf);
    } catch (const InputError&) {
        return std::nullopt;
    }
}

/// The key of a controller-param value: its NAME=VALUE items (one, or several in a quoted value),
/// blanks dropped, each VALUE by number_key when it is a number, sorted.
std::string parameter_key(const std::string& value) {
    std::vector<std::string> items;
    std::stringstream in(value);
    for (std::string item; std::getline(in, item, ',');) {
        const auto eq = item.find('=');
        if (eq == std::string::npos) {
            items.push_back(trim(item));
            continue;
        }
        const std::string v = trim(item.substr(eq + 1));
        items.push_back(trim(item.substr(0, eq)) + "=" + number_key(v).value_or(v));
    }
    std::sort(items.begin(), items.end());
    std::string key;
    for (const auto& item : items) key += item + "\n";
    return key;
}

/// Values of one axis that are the same number written differently (phi = 0, 0.0, -0 ran three
/// identical runs under three ids; a break-it review): InputError; and so are controller-param
/// values that set the same parameters to the same numbers (a break-it review: `controller-param =
/// r_mps=4, r_mps=4.0` ran two identical points). Other values are left to the textual check.
/// Axes of more than 10,000 values (integer ranges, which cannot repeat) are not parsed.
void refuse_equal_numbers(const Axis& axis, const std::string& where) {
    if (axis.values.size() > 10000) return;
    std::map<std::string, std::string> numbers;  // the number's key -> its first spelling
    for (const auto& value : axis.values) {
        const std::optional<std::string> key =
            axis.name == "controller-param" ? std::optional<std::string>(parameter_key(value)) : number_key(value);
        if (!key) continue;
        const auto [it, fresh] = numbers.emplace(*key, value);
        if (!fresh)
            throw InputError(where + ": value '" + value + "' of '" + axis.name + "' is the same " +
                             (axis.name == "controller-param" ? "setting" : "number") + " as '" + it->second +
                             "' (listed twice)");
    }
}

Grid parse_grid(const std::string& text, const std::string& source) {
    static const std::regex name_re(R"([a-z0-9][a-z0-9-]*)");
    Grid grid;
    grid.source = source;
    // A file with carriage returns alone as line ends (classic Mac) was one line, its options one
    // value "euler\rduration = 5" that failed every point (a break-it review).
    for (std::size_t at = text.find('\r'); at != std::string::npos; at = text.find('\r', at + 1))
        if (at + 1 < text.size() && text[at + 1] != '\n' && text[at + 1] != '\r')  // CR CR LF: a double conversion, read fine
            throw InputError(source + ": line " + std::to_string(1 + std::count(text.begin(), text.begin() + at, '\n')) +
                             " ends in a carriage return alone (classic Mac line ends); save the file with LF or CRLF line ends");
    std::istringstream in(text);
    std::string line;
    int number = 0;
    std::size_t points = 1;
    while (std::getline(in, line)) {
        ++number;
        const std::string where = source + ":" + std::to_string(number);
        const std::string stripped = trim(line);
        if (stripped.empty() || stripped[0] == '#') continue;
        const auto eq = stripped.find('=');
        if (eq == std::string::npos)
            throw InputError(where + ": expected 'name = value[, value ...]', got '" +
                             (stripped.size() <= 120 ? stripped : stripped.substr(0, 120) + "...' (" +
                                                                      std::to_string(stripped.size()) + " characters)") +
                             (stripped.size() <= 120 ? "'" : ""));
        std::string name = trim(stripped.substr(0, eq));
        if (name.rfind("--", 0) == 0) name = name.substr(2);
        if (!std::regex_match(name, name_re))
            throw InputError(where + ": '" + name + "' is not an option name (lowercase letters, digits, '-')");
        const bool repeatable = kRepeatableOptions.count(name) != 0;
        for (const auto& a : grid.axes)
            if (a.name == name && !repeatable)
                throw InputError(where + ": '" + name + "' is set twice (first on line " + std::to_string(a.line) + ")");
        Axis axis{name, {}, number};
        for (const auto& item : split_items(stripped.substr(eq + 1), where)) expand_item(item, where, axis.values);
        if (name == "controller-param") check_parameter_names(grid, axis, where);
        // Duplicates by hashing: linear in the number of values (the pairwise check was quadratic).
        std::unordered_set<std::string_view> seen;
        seen.reserve(axis.values.size());
        for (const auto& value : axis.values)
            if (!seen.insert(value).second)
                throw InputError(where + ": value '" + value + "' of '" + name + "' is listed twice");
        refuse_equal_numbers(axis, where);
        points *= axis.values.size();
        if (points > kMaxPoints)
            throw InputError(where + ": the grid has more than " + std::to_string(kMaxPoints) + " points");
        grid.axes.push_back(std::move(axis));
    }
    if (grid.axes.empty()) throw InputError(source + ": no options set (expected lines 'name = value[, value ...]')");
    return grid;
}

Grid load_grid(const std::string& path) {
    return parse_grid(read_regular_file(path, kMaxGridFileBytes, "grid file"), path);
}

void check_option_names(const Grid& grid, const std::set<std::string>& known) {
    static const std::set<std::string> reserved = {
        "out", "config", "help", "list-controllers", "write-sumo-sources", "gui", "fcd-output", "record-dir"};
    for (const auto& a : grid.axes) {
        const std::string where = grid.source + ":" + std::to_string(a.line);
        if (reserved.count(a.name))
            throw InputError(where + ": '" + a.name + "' cannot be set in a grid (the sweep gives each point its own --out DIR)");
        if (!known.empty() && !known.count(a.name))
            throw InputError(where + ": '" + a.name + "' is not an option of learn2drive run (see learn2drive run --help)");
    }
}

}  // namespace l2d::sweep
