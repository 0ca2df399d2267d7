#include "common/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace l2d {
namespace {
// The one spelling of non-finite numbers in every output: to_chars and printf would write a NaN
// with its sign bit set as "-nan", which no reader of ours should have to know.
const char* non_finite_word(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return nullptr;
}
}  // namespace

std::string format_number(double x, NumberStyle style) {
    if (style == NumberStyle::unsigned_zero && x == 0.0) return "0";  // also for -0
    if (const char* word = non_finite_word(x)) return word;
    char buf[32];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
    return ec == std::errc() ? std::string(buf, ptr) : std::string("?");
}

std::string format_fixed(double x, int decimals) {
    if (const char* word = non_finite_word(x)) return word;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    return buf;
}

std::string format_significant(double x, int digits) {
    if (const char* word = non_finite_word(x)) return word;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    return buf;
}

void append_micro(std::string& out, double x) {
    if (!(std::abs(x) < 9e12)) {  // NaN, infinities and the very large
        out += format_number(x);
        return;
    }
    long long micro = std::llround(x * 1e6);
    if (micro < 0) {
        out += '-';
        micro = -micro;
    }
    char buf[32];
    char* end = buf + sizeof buf;
    char* p = end;
    long long whole = micro / 1000000, frac = micro % 1000000;
    int digits = 6;
    while (digits > 0 && frac % 10 == 0) {
        frac /= 10;
        --digits;
    }
    for (int k = 0; k < digits; ++k) {
        *--p = static_cast<char>('0' + frac % 10);
        frac /= 10;
    }
    if (digits > 0) *--p = '.';
    do {
        *--p = static_cast<char>('0' + whole % 10);
        whole /= 10;
    } while (whole > 0);
    out.append(p, end);
}

std::optional<long long> parse_integer(const std::string& text) {
    try {
        std::size_t used = 0;
        const long long x = std::stoll(text, &used);
        if (used != text.size()) return std::nullopt;
        return x;
    } catch (const std::logic_error&) {  // invalid_argument, out_of_range
        return std::nullopt;
    }
}

std::optional<int> parse_int(const std::string& text) {
    const auto x = parse_integer(text);
    if (!x || *x < std::numeric_limits<int>::min() || *x > std::numeric_limits<int>::max()) return std::nullopt;
    return static_cast<int>(*x);
}

std::string trimmed(std::string_view text, std::string_view blanks) {
    const auto first = text.find_first_not_of(blanks);
    if (first == std::string_view::npos) return "";
    return std::string(text.substr(first, text.find_last_not_of(blanks) - first + 1));
}

std::optional<double> parse_finite(const std::string& text) {
    // Decimal only: std::stod also reads C's hexadecimal floats, which --phi alone took ("0x1p-1"
    // was 0.5; a break-it review) while --duration refused them.
    if (text.find_first_of("xX") != std::string::npos) return std::nullopt;
    try {
        std::size_t used = 0;
        const double x = std::stod(text, &used);
        if (used != text.size() || !std::isfinite(x)) return std::nullopt;
        return x;
    } catch (const std::logic_error&) {
        return std::nullopt;
    }
}

}  // namespace l2d
