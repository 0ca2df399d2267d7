// Ring-road metrics of one run, accumulated tick by tick over the measurement window
// t >= window_start_s (constant memory):
//   space-mean speed [m/s]   time mean of the mean speed over all vehicles
//   speed std [m/s]          standard deviation over all vehicles and ticks in the window
//   fuel [g/km]              SUMO fuel (mg/s x dt) over distance driven, all vehicles (none in Euler)
//   braking events           onsets of a < braking_threshold (-1 m/s^2), per vehicle, in the window
//   AV energy [m^2/s^4]      time mean of a^2/2 of the AVs
//   minimum gap [m]          over all vehicles in the window
// (Time-space samples: bridge/timespace_sink.h.)
#pragma once

#include "bridge/metrics.h"
#include "bridge/scenario.h"
#include "bridge/timespace_sink.h"  // the time-space diagrams of the benchmark

#include <optional>
#include <string>
#include <vector>

namespace l2d {

struct RingMetrics {
    double space_mean_speed_mps = 0, speed_std_mps = 0, braking_events_per_vehicle = 0, min_gap_m = 0;
    std::optional<double> fuel_g_per_km;    ///< empty without a fuel model (Euler)
    std::optional<double> av_energy_m2ps4;  ///< empty without an AV
};

class RingMetricsSink final : public MetricsSink {
public:
    static constexpr double kBrakingThreshold_mps2 = -1.0;
    RingMetricsSink(const ScenarioSpec& scenario, double dt_s, double window_start_s);
    void record(double t_s, std::span<const VehicleSample> samples) override;
    RoadReads reads_at(double) const override { return RoadReads::none(); }  // speed, acceleration, fuel, gaps only
    RingMetrics finish() const;

private:
    const ScenarioSpec& scenario_;
    double dt_s_, window_start_s_;
    long long ticks_ = 0, samples_ = 0, av_samples_ = 0, braking_events_ = 0;
    double sum_space_mean_ = 0, sum_v_ = 0, sum_v2_ = 0, fuel_mg_ = 0, distance_m_ = 0, av_energy_ = 0;
    double min_gap_m_;
    bool fuel_seen_ = false;
    std::vector<char> braking_;
};

}  // namespace l2d
