// Low-level CSV cell handling shared by the loaders: splitting one line on commas (the data files
// have no quoted fields) and strict number parsing with missing-value literals.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace l2d::data {

/// Splits on ',' keeping empty fields; strips one trailing '\r' (files written on Windows).
std::vector<std::string_view> split_csv_line(std::string_view line);

/// Cell -> number. Returns std::nullopt for a missing value: an empty (or all-blank) cell or the
/// literal `nan` (any case). Throws DataError::at(file, line, ...) for anything else that is not
/// a finite number.
std::optional<double> parse_cell(std::string_view cell, const std::string& file, long line,
                                 std::string_view column);

}  // namespace l2d::data
