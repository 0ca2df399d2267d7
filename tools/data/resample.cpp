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

namespace {
void check_step(double dt_s) {
    if (!std::isfinite(dt_s) || dt_s <= 0.0)
        throw DataError("resample: dt must be finite and > 0 s (got " + std::to_string(dt_s) + ")");
    if (dt_s < kMinSampleStepS || dt_s > kMaxSampleStepS)
        throw DataError("resample: dt " + std::to_string(dt_s) + " s is outside [" + std::to_string(kMinSampleStepS) + ", " +
                        std::to_string(kMaxSampleStepS) + "] s");
}

/// Samples resample(segment, dt_s) produces (as a double, so that no count overflows).
double resampled_samples(const TrajectorySegment& in, double dt_s) {
    return std::floor((in.t_end_s() - in.t_begin_s()) / dt_s + 1e-9) + 1.0;
}

void check_samples(double samples, const std::string& source, double dt_s) {
    if (samples > static_cast<double>(kMaxResampledSamples))
        throw DataError((source.empty() ? std::string("resample") : source) + ": resampling to " + std::to_string(dt_s) +
                        " s gives " + std::to_string(static_cast<long long>(samples)) + " samples, more than the limit of " +
                        std::to_string(kMaxResampledSamples));
}
}  // namespace

TrajectorySegment resample(const TrajectorySegment& in, double dt_s) {
    check_step(dt_s);
    check_samples(resampled_samples(in, dt_s), "", dt_s);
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
    check_step(dt_s);
    double samples = 0.0;
    for (const auto& seg : vehicle.segments) samples += resampled_samples(seg, dt_s);
    check_samples(samples, "vehicle " + vehicle.vehicle_id, dt_s);
    VehicleTrajectory out;
    out.vehicle_id = vehicle.vehicle_id;
    for (const auto& seg : vehicle.segments) out.segments.push_back(resample(seg, dt_s));
    return out;
}

Dataset resample(const Dataset& dataset, double dt_s) {
    check_step(dt_s);
    double samples = 0.0;
    for (const auto& v : dataset.vehicles)
        for (const auto& seg : v.segments) samples += resampled_samples(seg, dt_s);
    check_samples(samples, dataset.source_path, dt_s);
    Dataset out;
    out.source_path = dataset.source_path;
    out.format = dataset.format;
    out.dt_s = dt_s;
    for (const auto& v : dataset.vehicles) out.vehicles.push_back(resample(v, dt_s));
    return out;
}

}  // namespace l2d::data
