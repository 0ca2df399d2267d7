// What the co-simulation loop hands to its metrics sinks once per tick, and the sinks.
// A VehicleSample is the engine state plus what the bridge derives from the geometry.
#pragma once

#include "bridge/engine.h"
#include "bridge/scenario.h"

#include <span>
#include <vector>

namespace l2d {

struct VehicleSample {
    VehicleState state;
    double gap_m;             ///< bumper-to-bumper gap to the leader [m]; NaN without a leader
    double leader_speed_mps;  ///< NaN without a leader
    double time_headway_s;    ///< gap / speed; NaN without a leader or below 0.1 m/s
    double ttc_s;             ///< gap / (v - v_leader) while closing in; NaN otherwise
};

/// Derives gap, leader speed, time headway and time-to-collision for every vehicle.
void derive_samples(const ScenarioSpec& scenario, std::span<const VehicleState> states,
                    std::span<VehicleSample> samples);

/// Receives every tick's samples (t = 0 included) in order. Implementations stream or aggregate.
class MetricsSink {
public:
    virtual ~MetricsSink() = default;
    virtual void record(double t_s, std::span<const VehicleSample> samples) = 0;
};

}  // namespace l2d
