// Strict reader for small numeric CSV inputs (lead profiles, parameter files): the first
// non-comment line must be the expected header; every cell must be a finite number.
// Lines starting with '#' are comments. Errors name the file and line.
#pragma once

#include <string>
#include <vector>

namespace l2d {

struct NumericTable {
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;
    std::vector<int> line_numbers;  ///< 1-based source line of each row
};

/// Reads `path`, requiring exactly `expected_header` as the header; throws InputError.
NumericTable read_numeric_csv(const std::string& path, const std::vector<std::string>& expected_header);

/// Rows of text cells after an exact header (first column may be a key, the rest numeric is
/// checked by the caller with parse_number).
struct TextTable {
    std::vector<std::vector<std::string>> rows;
    std::vector<int> line_numbers;
};
TextTable read_text_csv(const std::string& path, const std::vector<std::string>& expected_header);

/// Parses a finite number or throws InputError("<where>: column '<name>': ...").
double parse_number(const std::string& cell, const std::string& where, const std::string& column);

std::string format_number(double x);
/// x with exactly `decimals` digits after the point (printf "%.*f"; NaN prints as "nan").
std::string format_fixed(double x, int decimals);

}  // namespace l2d
