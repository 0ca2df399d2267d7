#include "tools/data/resample.h"

#include "tools/data/data_error.h"
#include "tools/data/differentiator.h"

#include <cmath>

namespace l2d::data {

double interpolate_uniform(const std::vector<double>& y, double t0_s, double dt_s, double t_s) {
    const double pos = (t_s - t0_s) / dt_s;
    const double last = static_cast<double>(y.size() - 1);
    if (pos <= 0.0) return y.front();
    if (pos >= last) return y.back();
    const auto i = static_cast<std::size_t>(pos);
    const double w = pos - static_cast<double>(i);
    return y[i] + w * (y[i + 1] - y[i]);
}

TrajectorySegment resample(const TrajectorySegment& in, double dt_s) {
    if (!std::isfinite(dt_s) || dt_s <= 0.0)
        throw DataError("resample: dt must be finite and > 0 s (got " + std::to_string(dt_s) + ")");
    TrajectorySegment out;
    out.leader_id = in.leader_id;
    out.dt_s = dt_s;
    const double t0 = in.t_begin_s();
    const auto steps = static_cast<std::size_t>(std::floor((in.t_end_s() - t0) / dt_s + 1e-9));
    for (std::size_t j = 0; j <= steps; ++j) {
        const double t = t0 + static_cast<double>(j) * dt_s;
        out.time_s.push_back(t);
        out.speed_mps.push_back(interpolate_uniform(in.speed_mps, t0, in.dt_s, t));
        out.gap_m.push_back(interpolate_uniform(in.gap_m, t0, in.dt_s, t));
    }
    out.accel_mps2 = smoothed_derivative(out.speed_mps, dt_s);
    out.interpolated_samples = in.interpolated_samples;
    return out;
}

VehicleTrajectory resample(const VehicleTrajectory& vehicle, double dt_s) {
    VehicleTrajectory out;
    out.vehicle_id = vehicle.vehicle_id;
    for (const auto& seg : vehicle.segments) out.segments.push_back(resample(seg, dt_s));
    return out;
}

Dataset resample(const Dataset& dataset, double dt_s) {
    Dataset out;
    out.source_path = dataset.source_path;
    out.format = dataset.format;
    out.dt_s = dt_s;
    for (const auto& v : dataset.vehicles) out.vehicles.push_back(resample(v, dt_s));
    return out;
}

}  // namespace l2d::data
