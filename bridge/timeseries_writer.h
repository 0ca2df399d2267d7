// Streams timeseries.csv: one row per vehicle present per recorded tick, written through a large
// buffer and committed atomically (a temporary renamed at the end). A row every `every_s` seconds
// (0 = every tick). Columns:
//   t_s, vehicle, role, position_m, speed_mps, accel_mps2, gap_m, leader_speed_mps,
//   time_headway_s, ttc_s, fuel_rate_mgps[, lane, leader]
// with the last two on roads of more than one lane (lane index, 0 = rightmost; the leader's id).
// Empty cells: no leader (gap, leader speed, headway, TTC), not closing in (TTC), standstill
// (headway), no emission model (fuel), no position on the road (SUMO: parked in a parkingArea;
// its lane is -1 then). Numbers are fixed point with at most 6 decimals; a figure
// that is there but not finite is written nan, inf or -inf (never an empty cell).
#pragma once

#include "../common/atomic_file.h"
#include "metrics.h"

#include <string>
#include <vector>

namespace l2d {

class TimeseriesWriter final : public MetricsSink {
public:
    TimeseriesWriter(const std::string& path, const VehicleTable& vehicles, bool lanes, double every_s = 0.0);
    void record(double t_s, std::span<const VehicleSample> samples) override;
    /// Everything on the ticks it writes, nothing in between.
    RoadReads reads_at(double t_s) const override { return clock_.due(t_s) ? RoadReads::all() : RoadReads::none(); }
    void commit();

private:
    void flush();

    AtomicFile file_;
    const VehicleTable& vehicles_;
    bool lanes_;
    SampleClock clock_;
    std::vector<std::string> prefix_;  // ",v3,human," per slot, built at its first row
    std::string row_;  // rows not yet handed to the file, flushed every ~1 MiB
};

}  // namespace l2d
