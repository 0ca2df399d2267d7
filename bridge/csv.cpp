#include "bridge/csv.h"

#include "bridge/errors.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace l2d {
namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) {
        while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
        while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
        cells.push_back(cell);
    }
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

std::string join(const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
    return out;
}

}  // namespace

double parse_number(const std::string& cell, const std::string& where, const std::string& column) {
    if (cell.empty()) throw InputError(where + "column '" + column + "' is empty");
    double value = 0.0;
    const char* first = cell.data();
    const char* last = cell.data() + cell.size();
    if (*first == '+') ++first;
    auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec != std::errc() || ptr != last)
        throw InputError(where + "column '" + column + "' is not a number: '" + cell + "'");
    if (!std::isfinite(value))
        throw InputError(where + "column '" + column + "' is not finite: '" + cell + "'");
    return value;
}

TextTable read_text_csv(const std::string& path, const std::vector<std::string>& expected_header) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a CSV file");
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
    TextTable table;
    std::string line;
    int line_no = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        auto cells = split(line);
        if (!have_header) {
            if (cells != expected_header)
                throw InputError(path + ":" + std::to_string(line_no) + ": expected header '" +
                                 join(expected_header) + "', found '" + line + "'");
            have_header = true;
            continue;
        }
        if (cells.size() != expected_header.size())
            throw InputError(path + ":" + std::to_string(line_no) + ": expected " +
                             std::to_string(expected_header.size()) + " cells, found " +
                             std::to_string(cells.size()));
        table.rows.push_back(std::move(cells));
        table.line_numbers.push_back(line_no);
    }
    if (in.bad()) throw InputError(path + ": read error");
    if (!have_header) throw InputError(path + ": empty file (expected header '" + join(expected_header) + "')");
    return table;
}

NumericTable read_numeric_csv(const std::string& path, const std::vector<std::string>& expected_header) {
    TextTable text = read_text_csv(path, expected_header);
    NumericTable table;
    table.header = expected_header;
    table.line_numbers = text.line_numbers;
    table.rows.reserve(text.rows.size());
    for (std::size_t i = 0; i < text.rows.size(); ++i) {
        const std::string where = path + ":" + std::to_string(text.line_numbers[i]) + ": ";
        std::vector<double> row;
        for (std::size_t c = 0; c < expected_header.size(); ++c)
            row.push_back(parse_number(text.rows[i][c], where, expected_header[c]));
        table.rows.push_back(std::move(row));
    }
    return table;
}

std::string format_number(double x) {
    char buf[32];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
    return ec == std::errc() ? std::string(buf, ptr) : std::string("?");
}

std::string format_fixed(double x, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    return buf;
}

}  // namespace l2d
