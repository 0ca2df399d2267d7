// Low-level CSV cell handling shared by the loaders: lines are split by the project's CSV
// dialect (common/csv.h; the data files have no quoted fields), cells parsed strictly here, with
// the data's missing-value literals.
#pragma once

#include "common/csv.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace l2d::data {

using l2d::split_csv_line;

/// Cell -> number. Returns std::nullopt for a missing value: an empty (or all-blank) cell or the
/// literal `nan` (any case). Throws DataError::at(file, line, ...) for anything else that is not
/// a finite number.
std::optional<double> parse_cell(std::string_view cell, const std::string& file, long line,
                                 std::string_view column);

/// parse_cell, then a present value outside [lo, hi] throws
/// DataError::at(file, line, "column '<column>': <value> <unit> is outside the plausible range [lo, hi] <unit>").
std::optional<double> parse_bounded_cell(std::string_view cell, const std::string& file, long line,
                                         std::string_view column, double lo, double hi, std::string_view unit);

}  // namespace l2d::data
