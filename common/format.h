// The project's one number formatter, and the parsers of whole-text numbers that go with it.
// Each output keeps the form it has always had, chosen here by function:
// - format_number: shortest text that reads back as exactly x (std::to_chars): 0.1 -> "0.1",
//   30 -> "30", 1e21 -> "1e+21". NaN is always "nan" (whatever its sign bit), infinities "inf"
//   and "-inf": a non-finite figure is never written as an empty cell, which in every CSV of the
//   project means "no value" (no leader, not closing in, not arrived, no fuel model).
//   NumberStyle::unsigned_zero prints -0 as "0" (sweep grid values and point names, where "-0"
//   and "0" must be the same point).
// - format_cell: a CSV cell of a figure that may have no value: "" for std::nullopt, else
//   format_number. Callers say "no value" with nullopt, never with NaN.
// - format_fixed: exactly `decimals` digits after the point (printf "%.*f"), "nan"/"inf"/"-inf".
// - format_significant: at most `digits` significant digits (printf "%.*g", as an ostream with
//   setprecision(digits)), "nan"/"inf"/"-inf".
// - append_micro: fixed point with 6 decimals, trailing zeros dropped, "nan"/"inf"/"-inf";
//   integer arithmetic, several times cheaper than shortest round trip (the per-tick time series).
//   Its std::optional overload appends nothing for "no value".
// Parsing (options and cells): trimmed drops blanks at both ends; parse_integer / parse_int / parse_finite take the whole text by the
// rules of std::stoll / std::stod (leading white space, a sign, decimal or scientific forms) and
// give nullopt for anything else, for trailing characters, out of range or not finite (and
// parse_finite for hexadecimal floats, which std::stod reads).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace l2d {

enum class NumberStyle { plain, unsigned_zero };

std::string format_number(double x, NumberStyle style = NumberStyle::plain);
/// A CSV cell: "" when there is no value, else format_number (so NaN is "nan", never "").
inline std::string format_cell(std::optional<double> x) { return x ? format_number(*x) : std::string(); }
std::string format_fixed(double x, int decimals);
std::string format_significant(double x, int digits);
void append_micro(std::string& out, double x);
/// Appends nothing (an empty cell) for "no value", else append_micro(out, *x).
inline void append_micro(std::string& out, std::optional<double> x) {
    if (x) append_micro(out, *x);
}

/// `text` without the characters of `blanks` at its ends (cells, list items, grid lines).
std::string trimmed(std::string_view text, std::string_view blanks = " \t");

std::optional<long long> parse_integer(const std::string& text);
std::optional<int> parse_int(const std::string& text);
std::optional<double> parse_finite(const std::string& text);

}  // namespace l2d
