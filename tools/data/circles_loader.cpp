#include "tools/data/circles_loader.h"

#include "tools/data/csv_fields.h"
#include "tools/data/data_error.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

namespace l2d::data {

namespace {
struct CirclesRow {
    double t_s;
    double speed_mps;
    double gap_m;
    double relative_speed_mps;
    long line;
};

constexpr double kKmhPerMps = 3.6;

/// The rows of a CIRCLES file, speeds in m/s, each cell within its plausible bounds, times increasing.
std::vector<CirclesRow> read_rows(const std::string& path) {
    CsvReader csv(path);
    std::vector<std::string> header, f;
    if (!csv.next(header)) throw DataError::at(path, 1, "empty file (expected a CIRCLES header)");
    auto column = [&](const std::string& name) { return csv.column(header, name, "CIRCLES header"); };
    const std::size_t c_t = column("Time"), c_v = column("Velocity"), c_gap = column("SpaceGap"),
                      c_rv = column("RelativeVelocity");

    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<CirclesRow> rows;
    while (csv.next_row(f, header.size())) {
        const long line_no = csv.line();
        const auto t = parse_bounded_cell(f[c_t], path, line_no, "Time", -kMaxPlausibleTimeS, kMaxPlausibleTimeS, "s");
        if (!t) throw DataError::at(path, line_no, "column 'Time': missing value");
        if (!rows.empty() && !(*t > rows.back().t_s))
            throw DataError::at(path, line_no, "Time " + std::string(f[c_t]) + " does not increase (previous row: " +
                                                   std::to_string(rows.back().t_s) + ")");
        const double v_kmh = parse_cell(f[c_v], path, line_no, "Velocity").value_or(nan);
        if (v_kmh < 0.0) throw DataError::at(path, line_no, "column 'Velocity': negative speed " + std::string(f[c_v]));
        if (v_kmh > kMaxPlausibleSpeedMps * kKmhPerMps)
            throw DataError::at(path, line_no, "column 'Velocity': " + std::string(f[c_v]) + " km/h is above the plausible maximum of " +
                                                   std::to_string(static_cast<int>(kMaxPlausibleSpeedMps * kKmhPerMps)) + " km/h");
        const double gap = parse_cell(f[c_gap], path, line_no, "SpaceGap").value_or(nan);
        if (gap < 0.0) throw DataError::at(path, line_no, "column 'SpaceGap': negative gap " + std::string(f[c_gap]));
        if (gap > kMaxPlausibleGapM)
            throw DataError::at(path, line_no, "column 'SpaceGap': " + std::string(f[c_gap]) + " m is above the plausible maximum of " +
                                                   std::to_string(static_cast<int>(kMaxPlausibleGapM)) + " m");
        rows.push_back({*t, v_kmh / kKmhPerMps, gap,
                        parse_bounded_cell(f[c_rv], path, line_no, "RelativeVelocity", -kMaxPlausibleSpeedMps, kMaxPlausibleSpeedMps, "m/s")
                            .value_or(nan),
                        line_no});
    }
    if (rows.size() < 2) throw DataError::at(path, csv.line(), "fewer than 2 data rows");
    return rows;
}

/// Radar target stints (rules in the header) over the ego's grid: stint_of[i] is the 1-based stint
/// of grid point i (0 = no target), the ego's leader_id names it, a gap outside every stint is
/// made NaN. previous_gap is the gap of grid point i-1, NaN when that point had no row or no usable
/// gap: a hole always ends the stint. Returns the number of stints.
int mark_stints(GriddedSamples& ego, const std::vector<bool>& row_at, std::vector<int>& stint_of) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    int stint = 0;
    bool in_stint = false;
    double previous_gap = nan;
    for (std::size_t i = 0; i < ego.gap_m.size(); ++i) {
        const double g = ego.gap_m[i];
        const bool usable = row_at[i] && std::isfinite(g) && g <= kMaxRadarGap_m;
        const bool jump = usable && std::isfinite(previous_gap) && std::abs(g - previous_gap) > kTargetSwitchJump_m;
        previous_gap = usable ? g : nan;
        if (!usable || jump) {
            in_stint = false;
            ego.gap_m[i] = nan;
            continue;
        }
        if (!in_stint) {
            ++stint;
            in_stint = true;
        }
        stint_of[i] = stint;
        ego.leader_id[i] = "radar" + std::to_string(stint);
    }
    return stint;
}

}  // namespace

Dataset load_circles(const std::string& path) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<CirclesRow> rows = read_rows(path);
    std::vector<double> steps;
    for (std::size_t i = 1; i < rows.size(); ++i) steps.push_back(rows[i].t_s - rows[i - 1].t_s);
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
    const double dt = steps[steps.size() / 2];

    // Ego samples on the grid; leader_id[i] names the radar target stint ("" = no target).
    const std::size_t n = checked_grid_points(rows.back().t_s - rows.front().t_s, dt, rows.size(), path);
    GriddedSamples ego = empty_samples(kCirclesEgoId, rows.front().t_s, dt, n);
    std::vector<double> relative_speed(n, nan);
    std::vector<bool> row_at(n, false);
    std::vector<int> stint_of(n, 0);  // 1-based stint of grid point i, 0 = no target
    for (const auto& r : rows) {
        const double pos = (r.t_s - ego.t0_s) / dt;
        const auto i = static_cast<std::size_t>(std::llround(pos));
        if (std::abs(pos - static_cast<double>(i)) > 0.25 || i >= n)
            throw DataError::at(path, r.line, "Time " + std::to_string(r.t_s) + " is off the " + std::to_string(dt) +
                                                  " s sampling grid");
        ego.speed_mps[i] = r.speed_mps;
        ego.gap_m[i] = r.gap_m;
        relative_speed[i] = r.relative_speed_mps;
        row_at[i] = true;
    }

    const int stint = mark_stints(ego, row_at, stint_of);

    Dataset out;
    out.source_path = path;
    out.format = "circles";
    out.dt_s = dt;
    out.data_rows = rows.size();
    out.vehicles.push_back(build_trajectory(ego));
    // One leader vehicle per stint: speed = ego speed + RelativeVelocity on the stint's samples.
    std::vector<GriddedSamples> leaders;
    for (int k = 0; k < stint; ++k) leaders.push_back(empty_samples("radar" + std::to_string(k + 1), ego.t0_s, dt, n));
    for (std::size_t i = 0; i < n; ++i) {
        if (stint_of[i] > 0)
            leaders[static_cast<std::size_t>(stint_of[i] - 1)].speed_mps[i] = ego.speed_mps[i] + relative_speed[i];
    }
    for (const auto& s : leaders) out.vehicles.push_back(build_trajectory(s));
    return out;
}

}  // namespace l2d::data
