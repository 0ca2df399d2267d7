// The project's one number formatter, and the parsers of whole-text numbers that go with it.
// Each output keeps the form it has always had, chosen here by function:
// - format_number: shortest text that reads back as exactly x (std::to_chars): 0.1 -> "0.1",
//   30 -> "30", 1e21 -> "1e+21"; NaN and infinities as to_chars writes them ("nan", "inf").
//   NumberStyle::unsigned_zero prints -0 as "0" (sweep grid values and point names, where "-0"
//   and "0" must be the same point); NumberStyle::empty_if_not_finite gives "" for NaN and
//   infinities (CSV cells whose missing value is an empty cell).
// - format_fixed: exactly `decimals` digits after the point (printf "%.*f"; NaN prints "nan").
// - format_significant: at most `digits` significant digits (printf "%.*g", as an ostream with
//   setprecision(digits)).
// - append_micro: fixed point with 6 decimals, trailing zeros dropped, NaN appended as nothing;
//   integer arithmetic, several times cheaper than shortest round trip (the per-tick time series).
// Parsing (options and cells): parse_integer / parse_int / parse_finite take the whole text by the
// rules of std::stoll / std::stod (leading white space, a sign, decimal or scientific forms) and
// give nullopt for anything else, for trailing characters, out of range or not finite.
#pragma once

#include <optional>
#include <string>

namespace l2d {

enum class NumberStyle { plain, unsigned_zero, empty_if_not_finite };

std::string format_number(double x, NumberStyle style = NumberStyle::plain);
/// A CSV cell: format_number with NumberStyle::empty_if_not_finite.
inline std::string format_cell(double x) { return format_number(x, NumberStyle::empty_if_not_finite); }
std::string format_fixed(double x, int decimals);
std::string format_significant(double x, int digits);
void append_micro(std::string& out, double x);

std::optional<long long> parse_integer(const std::string& text);
std::optional<int> parse_int(const std::string& text);
std::optional<double> parse_finite(const std::string& text);

}  // namespace l2d
