#include "tools/ring/ring_metrics.h"

#include <cmath>
#include <limits>

namespace l2d {

RingMetricsSink::RingMetricsSink(const ScenarioSpec& scenario, double dt_s, double window_start_s)
    : scenario_(scenario), dt_s_(dt_s), window_start_s_(window_start_s),
      min_gap_m_(std::numeric_limits<double>::infinity()), braking_(scenario.size(), 0) {}

void RingMetricsSink::record(double t_s, std::span<const VehicleSample> samples) {
    if (t_s + 1e-9 < window_start_s_) return;
    ++ticks_;
    double sum = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const VehicleSample& s = samples[i];
        const double v = s.state.speed_mps;
        sum += v;
        sum_v_ += v;
        sum_v2_ += v * v;
        ++samples_;
        distance_m_ += v * dt_s_;
        if (s.state.fuel_rate_mgps) {
            fuel_mg_ += *s.state.fuel_rate_mgps * dt_s_;
            fuel_seen_ = true;
        }
        const bool braking = s.state.accel_mps2 < kBrakingThreshold_mps2;
        if (braking && !braking_[i]) ++braking_events_;
        braking_[i] = braking;
        if (scenario_.vehicles[i].role == Role::Av) {
            av_energy_ += 0.5 * s.state.accel_mps2 * s.state.accel_mps2;
            ++av_samples_;
        }
        if (s.gap_m) min_gap_m_ = std::min(min_gap_m_, *s.gap_m);
    }
    sum_space_mean_ += sum / static_cast<double>(samples.size());
}

RingMetrics RingMetricsSink::finish() const {
    RingMetrics m;
    if (ticks_ == 0) return m;
    m.space_mean_speed_mps = sum_space_mean_ / static_cast<double>(ticks_);
    const double mean = sum_v_ / static_cast<double>(samples_);
    m.speed_std_mps = std::sqrt(std::max(0.0, sum_v2_ / static_cast<double>(samples_) - mean * mean));
    if (fuel_seen_ && distance_m_ > 0) m.fuel_g_per_km = (fuel_mg_ / 1000.0) / (distance_m_ / 1000.0);
    m.braking_events_per_vehicle = static_cast<double>(braking_events_) / static_cast<double>(scenario_.size());
    if (av_samples_) m.av_energy_m2ps4 = av_energy_ / static_cast<double>(av_samples_);
    m.min_gap_m = min_gap_m_;
    return m;
}

}  // namespace l2d
