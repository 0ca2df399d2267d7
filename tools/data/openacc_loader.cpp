#include "tools/data/openacc_loader.h"

#include "tools/data/csv_fields.h"
#include "tools/data/data_error.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

namespace l2d::data {

namespace {
constexpr const char* kMetadataKeys[] = {"Date", "Vehicle_order", "Number_of_vehicles", "ACC",
                                         "Distance_setting"};

/// "<prefix><k>" -> k, or -1 when the name has another form.
int column_number(std::string_view name, std::string_view prefix) {
    if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix) return -1;
    int k = -1;
    const char* first = name.data() + prefix.size();
    const char* last = name.data() + name.size();
    const auto [end, ec] = std::from_chars(first, last, k);
    return (ec == std::errc() && end == last && k >= 0) ? k : -1;
}
}  // namespace

Dataset load_openacc(const std::string& path) {
    CsvReader csv(path);
    std::vector<std::string> fields, header;
    for (const char* key : kMetadataKeys) {
        if (!csv.next(fields))
            throw DataError::at(path, csv.line() + 1, std::string("file ends before metadata line '") + key + "'");
        if (fields.front() != key)
            throw DataError::at(path, csv.line(), std::string("expected metadata line '") + key +
                                                      ",...' (OpenACC layout), got '" + fields.front() + "'");
    }
    if (!csv.next(header)) throw DataError::at(path, csv.line() + 1, "file ends before the header");
    const long header_line = csv.line();
    if (header.empty() || header.front() != "Time")
        throw DataError::at(path, header_line, "header must start with 'Time', got '" + header.front() + "'");
    std::map<int, std::size_t> speed_col, ivs_col;  // vehicle number -> column index
    for (std::size_t c = 0; c < header.size(); ++c) {
        if (int k = column_number(header[c], "Speed"); k >= 0) speed_col[k] = c;
        if (int k = column_number(header[c], "IVS"); k >= 0) ivs_col[k] = c;
    }
    if (speed_col.empty()) throw DataError::at(path, header_line, "header has no Speed<k> column");
    for (const auto& [k, c] : ivs_col)
        if (!speed_col.count(k + 1))
            throw DataError::at(path, header_line, "column '" + header[c] + "' has no follower column 'Speed" +
                                                   std::to_string(k + 1) + "'");

    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> time_s;
    std::map<int, std::vector<double>> speed, ivs;
    while (csv.next_row(fields, header.size())) {
        const long line_no = csv.line();
        const auto t = parse_bounded_cell(fields[0], path, line_no, "Time", -kMaxPlausibleTimeS, kMaxPlausibleTimeS, "s");
        if (!t) throw DataError::at(path, line_no, "column 'Time': missing value");
        if (time_s.size() >= 2) {
            const double dt = time_s[1] - time_s[0];
            const double expected = time_s[0] + static_cast<double>(time_s.size()) * dt;
            if (std::abs(*t - expected) > 0.05 * dt)
                throw DataError::at(path, line_no, "Time " + std::string(fields[0]) +
                                                       " breaks the uniform step of " + std::to_string(dt) + " s");
        } else if (time_s.size() == 1 && !(*t > time_s[0])) {
            throw DataError::at(path, line_no, "Time must increase");
        } else if (time_s.size() == 1 && !(*t - time_s[0] >= kMinSampleStepS && *t - time_s[0] <= kMaxSampleStepS)) {
            throw DataError::at(path, line_no, "Time step " + std::to_string(*t - time_s[0]) + " s is outside [" +
                                                   std::to_string(kMinSampleStepS) + ", " + std::to_string(kMaxSampleStepS) + "] s");
        }
        time_s.push_back(*t);
        for (const auto& [k, c] : speed_col)
            speed[k].push_back(parse_bounded_cell(fields[c], path, line_no, header[c], 0.0, kMaxPlausibleSpeedMps, "m/s").value_or(nan));
        for (const auto& [k, c] : ivs_col)
            ivs[k].push_back(parse_bounded_cell(fields[c], path, line_no, header[c], kMinPlausibleGapM, kMaxPlausibleGapM, "m").value_or(nan));
    }
    if (time_s.size() < 2) throw DataError::at(path, csv.line(), "fewer than 2 data rows");

    Dataset out;
    out.source_path = path;
    out.format = "openacc";
    out.dt_s = time_s[1] - time_s[0];
    out.data_rows = time_s.size();
    for (const auto& [k, v] : speed) {
        GriddedSamples s;
        s.vehicle_id = std::to_string(k);
        s.t0_s = time_s[0];
        s.dt_s = out.dt_s;
        s.speed_mps = v;
        const auto gap = ivs.find(k - 1);
        s.gap_m = gap != ivs.end() ? gap->second : std::vector<double>(v.size(), nan);
        s.leader_id.assign(v.size(), gap != ivs.end() ? std::to_string(k - 1) : std::string());
        out.vehicles.push_back(build_trajectory(s));
    }
    return out;
}

}  // namespace l2d::data
