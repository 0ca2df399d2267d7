// The project's one CSV dialect, for reading and writing: comma separated; a field holding a comma,
// a double quote or a newline is double-quoted with quotes doubled (RFC 4180, no embedded newlines
// on reading); a '\r' outside quotes is dropped (files written on Windows). Three readers on top:
// - read_csv: any header, text fields (sweep results and merges);
// - read_text_csv / read_numeric_csv: small input files with an exact expected header, '#' comment
//   lines, cells trimmed of spaces (lead profiles, parameter files); errors name file and line;
// - CsvReader: streams a large file line by line with line numbers (the trajectory loaders).
#pragma once

#include "input_file.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace l2d {

/// Splits one CSV line into fields; an empty line is one empty field.
std::vector<std::string> split_csv_line(std::string_view line);
/// `field`, quoted when it needs to be.
std::string csv_field(const std::string& field);
/// The fields joined by commas (each quoted when needed), ending in '\n'.
std::string csv_line(const std::vector<std::string>& fields);

struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;

    /// Column index of `name`, or -1.
    int column(const std::string& name) const;
};

/// Reads a CSV file with a header line (empty lines skipped); throws InputError when it is
/// unreadable, not a regular file, above max_bytes (common/input_file.h), empty or ragged.
CsvTable read_csv(const std::filesystem::path& path, std::uint64_t max_bytes = kMaxTrajectoryFileBytes);

/// Rows of text cells after an exact header.
struct TextTable {
    std::vector<std::vector<std::string>> rows;
    std::vector<int> line_numbers;  ///< 1-based source line of each row
};
/// Reads `path`, requiring exactly `expected_header` as its first non-comment line and as many
/// cells in every row; throws InputError. The file must be a regular file of at most
/// kMaxSmallCsvBytes (common/input_file.h); `what` names it in that message ("lead profile").
TextTable read_text_csv(const std::string& path, const std::vector<std::string>& expected_header,
                        const std::string& what = "CSV file");

struct NumericTable {
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;
    std::vector<int> line_numbers;  ///< 1-based source line of each row
};
/// read_text_csv on text already in memory; `source` names it in messages.
TextTable parse_text_csv(const std::string& text, const std::string& source,
                         const std::vector<std::string>& expected_header);

/// As read_text_csv, with every cell a finite number; throws InputError.
NumericTable read_numeric_csv(const std::string& path, const std::vector<std::string>& expected_header,
                              const std::string& what = "CSV file");
/// read_numeric_csv on text already in memory; `source` names it in messages.
NumericTable parse_numeric_csv(const std::string& text, const std::string& source,
                               const std::vector<std::string>& expected_header);

/// Reads a CSV file line by line, counting lines for messages.
class CsvReader {
public:
    /// Opens `path`; throws InputError("<path>: cannot open file"), or the InputError of
    /// check_regular_file (common/input_file.h) unless it is a regular file of at most max_bytes.
    explicit CsvReader(const std::string& path, std::uint64_t max_bytes = kMaxTrajectoryFileBytes,
                       const std::string& what = "data file");
    /// Reads the next line into `fields`; false at the end of the file. With `skip_blank`, empty
    /// lines (a lone '\r' included) are passed over.
    bool next(std::vector<std::string>& fields, bool skip_blank = false);
    /// next(fields, true) that throws InputError("<path>:<line>: expected N cells, got M") for a
    /// row of another width than `cells`.
    bool next_row(std::vector<std::string>& fields, std::size_t cells);
    /// The index of `name` in `header`; throws InputError("<path>:<line>: <what> has no column '<name>'").
    std::size_t column(const std::vector<std::string>& header, const std::string& name, const std::string& what) const;
    /// 1-based number of the line last read (0 before the first).
    long line() const { return line_; }
    const std::string& path() const { return path_; }

private:
    std::string path_;
    std::ifstream in_;
    std::string text_;
    long line_ = 0;
};

/// Parses a finite number (a leading '+' allowed) or throws
/// InputError("<where>column '<name>' is empty / is not a number / is not finite").
double parse_number(const std::string& cell, const std::string& where, const std::string& column);

}  // namespace l2d
