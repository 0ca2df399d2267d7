#include "tools/data/csv_fields.h"

#include "tools/data/data_error.h"

#include "common/format.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace l2d::data {

namespace {
std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

bool is_nan_literal(std::string_view s) {
    return s.size() == 3 && std::tolower(static_cast<unsigned char>(s[0])) == 'n' &&
           std::tolower(static_cast<unsigned char>(s[1])) == 'a' &&
           std::tolower(static_cast<unsigned char>(s[2])) == 'n';
}
}  // namespace

std::optional<double> parse_cell(std::string_view cell, const std::string& file, long line,
                                 std::string_view column) {
    const std::string_view text = trim(cell);
    if (text.empty() || is_nan_literal(text)) return std::nullopt;
    double value = 0.0;
    // from_chars does not accept a leading '+'; the data never has one, so it is an error too.
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
        throw DataError::at(file, line,
                            "column '" + std::string(column) + "': not a number '" +
                                std::string(text) + "'");
    }
    return value;
}

std::optional<double> parse_bounded_cell(std::string_view cell, const std::string& file, long line,
                                         std::string_view column, double lo, double hi, std::string_view unit) {
    const std::optional<double> value = parse_cell(cell, file, line, column);
    if (value && !(*value >= lo && *value <= hi)) {
        const std::string u = unit.empty() ? "" : " " + std::string(unit);
        throw DataError::at(file, line, "column '" + std::string(column) + "': " + std::string(trim(cell)) + u +
                                            " is outside the plausible range [" + format_number(lo) + ", " +
                                            format_number(hi) + "]" + u);
    }
    return value;
}

}  // namespace l2d::data
