#include "tools/data/trajectory.h"

#include "tools/data/data_error.h"
#include "tools/data/differentiator.h"

#include <cmath>
#include <limits>

namespace l2d::data {

std::size_t VehicleTrajectory::sample_count() const {
    std::size_t n = 0;
    for (const auto& s : segments) n += s.size();
    return n;
}

const VehicleTrajectory* Dataset::find(const std::string& vehicle_id) const {
    for (const auto& v : vehicles)
        if (v.vehicle_id == vehicle_id) return &v;
    return nullptr;
}

const VehicleTrajectory& Dataset::at(const std::string& vehicle_id) const {
    if (const auto* v = find(vehicle_id)) return *v;
    std::string known;
    for (const auto& v : vehicles) known += (known.empty() ? "" : ", ") + v.vehicle_id;
    throw DataError::at(source_path, 0, "no vehicle '" + vehicle_id + "' (vehicles: " + known + ")");
}

std::size_t checked_grid_points(double span_s, double dt_s, std::size_t rows, const std::string& file) {
    if (!(dt_s >= kMinSampleStepS && dt_s <= kMaxSampleStepS))
        throw DataError::at(file, 0, "sample step " + std::to_string(dt_s) + " s is outside [" +
                                         std::to_string(kMinSampleStepS) + ", " + std::to_string(kMaxSampleStepS) + "] s");
    const double limit = 10.0 * static_cast<double>(rows) + static_cast<double>(kMaxExtraGridPoints);
    const double points = std::floor(span_s / dt_s + 0.5) + 1.0;
    if (!(points >= 1.0 && points <= limit))
        throw DataError::at(file, 0, "times span " + std::to_string(span_s) + " s, which at a step of " + std::to_string(dt_s) +
                                         " s is more than " + std::to_string(static_cast<long long>(limit)) + " grid points for " +
                                         std::to_string(rows) + " data rows (times implausibly spread)");
    return static_cast<std::size_t>(points);
}

namespace {
bool present(const GriddedSamples& s, std::size_t i) {
    return std::isfinite(s.speed_mps[i]) && (s.leader_id[i].empty() || std::isfinite(s.gap_m[i]));
}

void finish_segment(TrajectorySegment&& seg, VehicleTrajectory& out) {
    if (seg.size() < kMinSegmentSamples) return;
    seg.accel_mps2 = smoothed_derivative(seg.speed_mps, seg.dt_s);
    out.segments.push_back(std::move(seg));
}
}  // namespace

GriddedSamples empty_samples(std::string id, double t0_s, double dt_s, std::size_t points) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    GriddedSamples s;
    s.vehicle_id = std::move(id);
    s.t0_s = t0_s;
    s.dt_s = dt_s;
    s.speed_mps.assign(points, nan);
    s.gap_m.assign(points, nan);
    s.leader_id.assign(points, std::string());
    return s;
}

VehicleTrajectory build_trajectory(const GriddedSamples& s) {
    VehicleTrajectory out;
    out.vehicle_id = s.vehicle_id;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // A hole of m missing samples spans m * dt; bridged when that is within the limit.
    const auto max_missing =
        static_cast<std::size_t>(std::floor(kMaxInterpolatedHole_s / s.dt_s + 1e-9));

    TrajectorySegment seg;
    std::size_t last = 0;  // grid index of the last sample appended to seg
    for (std::size_t i = 0; i < s.speed_mps.size(); ++i) {
        if (!present(s, i)) continue;
        const double gap = s.leader_id[i].empty() ? nan : s.gap_m[i];
        const bool continues = seg.size() > 0 && seg.leader_id == s.leader_id[i] &&
                               i - last - 1 <= max_missing;
        if (!continues) {
            if (seg.size() > 0) finish_segment(std::move(seg), out);
            seg = TrajectorySegment{};
            seg.leader_id = s.leader_id[i];
            seg.dt_s = s.dt_s;
        } else {
            // Linear interpolation across the (short) hole last+1 .. i-1.
            const double v_a = seg.speed_mps.back(), g_a = seg.gap_m.back();
            for (std::size_t j = last + 1; j < i; ++j) {
                const double w = static_cast<double>(j - last) / static_cast<double>(i - last);
                seg.time_s.push_back(s.t0_s + static_cast<double>(j) * s.dt_s);
                seg.speed_mps.push_back(v_a + w * (s.speed_mps[i] - v_a));
                seg.gap_m.push_back(g_a + w * (gap - g_a));
                ++seg.interpolated_samples;
            }
        }
        seg.time_s.push_back(s.t0_s + static_cast<double>(i) * s.dt_s);
        seg.speed_mps.push_back(s.speed_mps[i]);
        seg.gap_m.push_back(gap);
        last = i;
    }
    if (seg.size() > 0) finish_segment(std::move(seg), out);
    return out;
}

}  // namespace l2d::data
