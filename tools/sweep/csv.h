// The small CSV dialect of the project's outputs: comma separated, fields with a comma, a quote or
// a newline are double-quoted (quotes doubled), the first line is the header.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace l2d::sweep {

struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;

    /// Column index of `name`, or -1.
    int column(const std::string& name) const;
};

/// Splits one CSV line into fields (RFC 4180 quoting, no embedded newlines).
std::vector<std::string> split_csv_line(const std::string& line);
/// `field` quoted when it needs to be.
std::string csv_field(const std::string& field);
std::string csv_line(const std::vector<std::string>& fields);

/// Reads a CSV file with a header line; throws SweepIoError when unreadable or ragged.
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace l2d::sweep
