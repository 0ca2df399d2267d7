// Time-space samples for diagrams, decimated: every `every_s` seconds of the run one row per
// vehicle present: t_s, vehicle, position [m], speed_mps[, lane]. The position column is
// `ring_position_m` (wrapped into [0, L)) on a ring and `position_m` (front bumper along the road)
// on an open road; `lane` (0 = rightmost) on roads of more than one lane.
// Written to a temporary beside <path> and renamed by commit() (common/atomic_file.h).
#pragma once

#include "../common/atomic_file.h"
#include "metrics.h"
#include "scenario.h"

#include <string>
#include <vector>

namespace l2d {

class TimeSpaceSink final : public MetricsSink {
public:
    /// Throws OutputError when the file cannot be opened, InputError unless every_s > 0.
    TimeSpaceSink(const std::string& path, const VehicleTable& vehicles, const ScenarioSpec& scenario, bool lanes,
                  double every_s);
    void record(double t_s, std::span<const VehicleSample> samples) override;
    /// Position and lane on the ticks it writes, nothing in between.
    RoadReads reads_at(double t_s) const override { return clock_.due(t_s) ? RoadReads::all() : RoadReads::none(); }
    void commit();

private:
    AtomicFile file_;
    const VehicleTable& vehicles_;
    bool wrap_, lanes_;
    double length_m_;
    SampleClock clock_;
};

}  // namespace l2d
