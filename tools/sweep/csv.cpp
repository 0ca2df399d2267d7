#include "tools/sweep/csv.h"

#include "tools/sweep/atomic_file.h"

#include <sstream>

namespace l2d::sweep {

int CsvTable::column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return static_cast<int>(i);
    return -1;
}

std::vector<std::string> split_csv_line(const std::string& line) {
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

CsvTable read_csv(const std::filesystem::path& path) {
    std::istringstream in(read_whole_file(path));
    CsvTable table;
    std::string line;
    if (!std::getline(in, line)) throw SweepIoError(path.string() + ": empty file (no header)");
    table.header = split_csv_line(line);
    int number = 1;
    while (std::getline(in, line)) {
        ++number;
        if (line.empty()) continue;
        table.rows.push_back(split_csv_line(line));
        if (table.rows.back().size() != table.header.size())
            throw SweepIoError(path.string() + ":" + std::to_string(number) + ": " +
                               std::to_string(table.rows.back().size()) + " fields, header has " +
                               std::to_string(table.header.size()));
    }
    return table;
}

}  // namespace l2d::sweep
