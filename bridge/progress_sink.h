// A sink that tells a person at a terminal that a long run is alive (a user's SUMO scenario without
// an end runs as long as its flows depart: 24 h of simulated time for a flow without `end`).
// Reads: each tick's time t [s] and the number of vehicles present; no road field
// (RoadReads::none()). Writes: every `every_wall_s` seconds of wall time one line to `out`,
//   "learn2drive run: 3600 s simulated (of 86400 s), 1234 vehicles present, 12.5 s wall"
// ("(of ...)" only when the run has a duration). Per tick: nothing but a counter; the wall clock is
// read every 256 ticks. run() adds it when it prints and stderr is a terminal, so logs, pipes and the
// tests see no progress lines.
#pragma once

#include "metrics.h"

#include <chrono>
#include <ostream>

namespace l2d {

class ProgressSink final : public MetricsSink {
public:
    /// duration_s: the run's simulated duration [s], 0 = until SUMO's network is empty.
    ProgressSink(std::ostream& out, double duration_s, double every_wall_s = 10.0);
    void record(double t_s, std::span<const VehicleSample> samples) override;
    RoadReads reads_at(double) const override { return RoadReads::none(); }

private:
    std::ostream& out_;
    double duration_s_, every_wall_s_;
    std::chrono::steady_clock::time_point started_, next_;
    unsigned ticks_ = 0;
};

}  // namespace l2d
