#include "common/angle.h"

#include "common/error.h"
#include "common/format.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace l2d {
namespace {

double parse_decimal(const std::string& s) {
    const auto x = parse_finite(s);
    if (!x) throw std::invalid_argument(s);
    return *x;
}

}  // namespace

double parse_angle(const std::string& text) {
    std::string s;
    for (char c : text)
        if (c != ' ') s += c;
    try {
        const auto pos = s.find("pi");
        if (pos == std::string::npos) return parse_decimal(s);
        double k = 1.0, n = 1.0;
        const std::string before = s.substr(0, pos), after = s.substr(pos + 2);
        if (before == "-") {
            k = -1.0;
        } else if (!before.empty()) {
            if (before.back() != '*') throw std::invalid_argument(text);
            k = parse_decimal(before.substr(0, before.size() - 1));
        }
        if (!after.empty()) {
            if (after[0] != '/') throw std::invalid_argument(text);
            n = parse_decimal(after.substr(1));
            if (n == 0.0) throw std::invalid_argument(text);
        }
        return k * std::numbers::pi / n;
    } catch (const std::logic_error&) {
        throw InputError("cannot read '" + text + "' as a number or a multiple of pi");
    }
}

}  // namespace l2d
