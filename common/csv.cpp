#include "common/csv.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace l2d {
namespace {

std::string join(const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
    return out;
}

}  // namespace

std::vector<std::string> split_csv_line(std::string_view line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                fields.back() += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                fields.back() += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else if (c != '\r') {
            fields.back() += c;
        }
    }
    return fields;
}

std::string csv_field(const std::string& field) {
    if (field.find_first_of(",\"\n") == std::string::npos) return field;
    std::string out = "\"";
    for (char c : field) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + '"';
}

std::string csv_line(const std::vector<std::string>& fields) {
    std::string out;
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i) out += ',';
        out += csv_field(fields[i]);
    }
    return out + '\n';
}

int CsvTable::column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return static_cast<int>(i);
    return -1;
}

CsvTable read_csv(const std::filesystem::path& path, std::uint64_t max_bytes) {
    std::istringstream in(read_regular_file(path.string(), max_bytes, "CSV file"));
    CsvTable table;
    std::string line;
    if (!std::getline(in, line)) throw InputError(path.string() + ": empty file (no header)");
    table.header = split_csv_line(line);
    int number = 1;
    while (std::getline(in, line)) {
        ++number;
        if (line.empty()) continue;
        table.rows.push_back(split_csv_line(line));
        if (table.rows.back().size() != table.header.size())
            throw InputError(path.string() + ":" + std::to_string(number) + ": " +
                             std::to_string(table.rows.back().size()) + " fields, header has " +
                             std::to_string(table.header.size()));
    }
    return table;
}

CsvReader::CsvReader(const std::string& path, std::uint64_t max_bytes, const std::string& what) : path_(path) {
    check_regular_file(path, max_bytes, what);  // before opening: an ifstream on a FIFO would block
    in_.open(path);
    if (!in_) throw InputError::at(path, 0, "cannot open file");
}

bool CsvReader::next(std::vector<std::string>& fields, bool skip_blank) {
    while (std::getline(in_, text_)) {
        ++line_;
        // A UTF-8 byte order mark (spreadsheet exports) is not part of the first cell (as in read_regular_file).
        if (line_ == 1 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) text_.erase(0, 3);
        if (skip_blank && (text_.empty() || text_ == "\r")) continue;
        fields = split_csv_line(text_);
        return true;
    }
    return false;
}

bool CsvReader::next_row(std::vector<std::string>& fields, std::size_t cells) {
    if (!next(fields, true)) return false;
    if (fields.size() != cells)
        throw InputError::at(path_, line_, "expected " + std::to_string(cells) + " cells, got " + std::to_string(fields.size()));
    return true;
}

std::size_t CsvReader::column(const std::vector<std::string>& header, const std::string& name, const std::string& what) const {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
    throw InputError::at(path_, line_, what + " has no column '" + name + "'");
}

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

TextTable parse_text_csv(const std::string& text, const std::string& path,
                         const std::vector<std::string>& expected_header) {
    std::istringstream in(text);
    TextTable table;
    std::string line;
    int line_no = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        auto cells = split_csv_line(line);
        for (auto& cell : cells) cell = trimmed(cell, " ");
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
    if (!have_header) throw InputError(path + ": empty file (expected header '" + join(expected_header) + "')");
    return table;
}

TextTable read_text_csv(const std::string& path, const std::vector<std::string>& expected_header,
                        const std::string& what) {
    return parse_text_csv(read_regular_file(path, kMaxSmallCsvBytes, what), path, expected_header);
}

namespace {
NumericTable numeric_table(const TextTable& text, const std::string& path, const std::vector<std::string>& expected_header) {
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
}  // namespace

NumericTable read_numeric_csv(const std::string& path, const std::vector<std::string>& expected_header,
                              const std::string& what) {
    return numeric_table(read_text_csv(path, expected_header, what), path, expected_header);
}

NumericTable parse_numeric_csv(const std::string& text, const std::string& source,
                               const std::vector<std::string>& expected_header) {
    return numeric_table(parse_text_csv(text, source, expected_header), source, expected_header);
}

}  // namespace l2d
