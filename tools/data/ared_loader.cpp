#include "tools/data/ared_loader.h"

#include "tools/data/csv_fields.h"
#include "tools/data/data_error.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace l2d::data {

namespace {
struct AredRow {
    double t_s;
    double speed_mps;
    double gap_m;
    std::string leader_id;
    long line;
};

std::string normalise_id(double id) {
    std::ostringstream s;
    if (id == std::floor(id) && std::abs(id) < 1e15) {
        s << static_cast<long long>(id);
    } else {
        s.precision(17);
        s << id;
    }
    return s.str();
}
}  // namespace

Dataset load_ared(const std::string& path) {
    CsvReader csv(path);
    std::vector<std::string> header, f;
    if (!csv.next(header)) throw DataError::at(path, 1, "empty file (expected an ARED header)");
    for (auto& name : header) name.erase(0, name.find_first_not_of(' '));
    auto column = [&](const std::string& name) { return csv.column(header, name, "ARED header"); };
    const std::size_t c_id = column("veh_id"), c_t = column("timestamp"), c_v = column("cam_velocity"),
                      c_leader = column("leader_id"), c_gap = column("cam_leader_gap");

    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::map<std::string, std::vector<AredRow>> rows;  // by vehicle id
    std::vector<std::string> order;                    // vehicles in first-appearance order
    while (csv.next_row(f, header.size())) {
        const long line_no = csv.line();
        const auto id = parse_cell(f[c_id], path, line_no, "veh_id");
        if (!id) throw DataError::at(path, line_no, "column 'veh_id': missing value");
        const auto t = parse_bounded_cell(f[c_t], path, line_no, "timestamp", -kMaxPlausibleTimeS, kMaxPlausibleTimeS, "s");
        if (!t) throw DataError::at(path, line_no, "column 'timestamp': missing value");
        const auto leader = parse_cell(f[c_leader], path, line_no, "leader_id");
        AredRow r{*t, parse_bounded_cell(f[c_v], path, line_no, "cam_velocity", 0.0, kMaxPlausibleSpeedMps, "m/s").value_or(nan),
                  parse_bounded_cell(f[c_gap], path, line_no, "cam_leader_gap", kMinPlausibleGapM, kMaxPlausibleGapM, "m").value_or(nan),
                  leader ? normalise_id(*leader) : std::string(), line_no};
        const std::string key = normalise_id(*id);
        if (!rows.count(key)) order.push_back(key);
        rows[key].push_back(std::move(r));
    }
    if (rows.empty()) throw DataError::at(path, csv.line(), "no data rows");

    std::vector<double> steps;
    for (auto& [id, r] : rows) {
        std::stable_sort(r.begin(), r.end(), [](const AredRow& a, const AredRow& b) { return a.t_s < b.t_s; });
        for (std::size_t i = 1; i < r.size(); ++i) {
            if (r[i].t_s == r[i - 1].t_s)
                throw DataError::at(path, r[i].line, "vehicle " + id + " has a second row at timestamp " +
                                                         std::to_string(r[i].t_s) + " (first on line " +
                                                         std::to_string(r[i - 1].line) + ")");
            steps.push_back(r[i].t_s - r[i - 1].t_s);
        }
    }
    if (steps.empty()) throw DataError::at(path, 0, "every vehicle has a single row: no sample step");
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
    const double dt = steps[steps.size() / 2];

    Dataset out;
    out.source_path = path;
    out.format = "ared";
    out.dt_s = dt;
    for (const auto& [id, r] : rows) out.data_rows += r.size();
    for (const auto& id : order) {
        const auto& r = rows[id];
        const double t0_s = r.front().t_s;
        const std::size_t n = checked_grid_points(r.back().t_s - t0_s, dt, r.size(), path);
        GriddedSamples s = empty_samples(id, t0_s, dt, n);
        for (const auto& row : r) {
            const double pos = (row.t_s - s.t0_s) / dt;
            const auto i = static_cast<std::size_t>(std::llround(pos));
            if (std::abs(pos - static_cast<double>(i)) > 0.25 || i >= n)
                throw DataError::at(path, row.line, "timestamp " + std::to_string(row.t_s) +
                                                        " is off the " + std::to_string(dt) + " s sampling grid");
            s.speed_mps[i] = row.speed_mps;
            s.gap_m[i] = row.gap_m;
            s.leader_id[i] = row.leader_id;
        }
        out.vehicles.push_back(build_trajectory(s));
    }
    return out;
}

}  // namespace l2d::data
