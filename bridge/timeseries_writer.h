// Streams timeseries.csv: one row per vehicle per tick, written through a large buffer and
// committed atomically (timeseries.csv.tmp renamed at the end). Columns:
//   t_s, vehicle, role, position_m, speed_mps, accel_mps2, gap_m, leader_speed_mps,
//   time_headway_s, ttc_s, fuel_rate_mgps
// Empty cells: no leader (gap, leader speed, headway, TTC), not closing in (TTC), standstill
// (headway), no emission model (fuel). Numbers are fixed point with at most 6 decimals.
#pragma once

#include "common/atomic_file.h"
#include "bridge/metrics.h"

#include <string>
#include <vector>

namespace l2d {

class TimeseriesWriter final : public MetricsSink {
public:
    TimeseriesWriter(const std::string& path, const ScenarioSpec& scenario);
    void record(double t_s, std::span<const VehicleSample> samples) override;
    void commit();

private:
    void flush();

    AtomicFile file_;
    std::vector<std::string> prefix_;  // ",v3,human," per vehicle, built once
    std::string row_;  // rows not yet handed to the file, flushed every ~1 MiB
};

}  // namespace l2d
