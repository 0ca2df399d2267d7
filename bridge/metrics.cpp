#include "bridge/metrics.h"

#include <cmath>
#include <limits>

namespace l2d {

namespace {
constexpr double kMinHeadwaySpeed_mps = 0.1;  // headway is undefined at standstill
constexpr double kMinClosingSpeed_mps = 1e-6;
constexpr double kInTheWayGapBelow_m = -1e300;  // SUMO's -DBL_MAX "in the way" gap
}  // namespace

void derive_samples(std::span<const RoadVehicle> road, std::span<const long long> position_of_slot,
                    std::vector<VehicleSample>& samples) {
    samples.resize(road.size());
    for (std::size_t i = 0; i < road.size(); ++i) {
        const RoadVehicle& r = road[i];
        VehicleSample& s = samples[i];
        s.slot = r.slot;
        s.state = r.state;
        s.lane = r.lane;
        const long long at = r.leader_slot >= 0 && static_cast<std::size_t>(r.leader_slot) < position_of_slot.size()
                                 ? position_of_slot[static_cast<std::size_t>(r.leader_slot)]
                                 : -1;
        if (at < 0 || std::isnan(r.gap_m)) {
            s.leader_slot = -1;
            s.gap_m = s.leader_speed_mps = s.time_headway_s = s.ttc_s = std::nullopt;
            continue;
        }
        s.leader_slot = r.leader_slot;
        // SUMO 1.15's getLeader gives -DBL_MAX for a vehicle standing in the way inside a junction:
        // 0 m for the figures (summary.csv had min_gap_m -1.8e308 and a time headway of -inf); the
        // AV's controller still gets the engine's value (CoSimulation::step).
        const double gap_m = r.gap_m < kInTheWayGapBelow_m ? 0.0 : r.gap_m;
        const double leader_speed_mps = road[static_cast<std::size_t>(at)].state.speed_mps;
        s.gap_m = gap_m;
        s.leader_speed_mps = leader_speed_mps;
        const double v = r.state.speed_mps;
        // Written as "not below" so that a NaN state gives a NaN figure, not "no value".
        s.time_headway_s = !(v < kMinHeadwaySpeed_mps) ? std::optional(gap_m / v) : std::nullopt;
        const double closing = v - leader_speed_mps;
        s.ttc_s = !(closing <= kMinClosingSpeed_mps || gap_m <= 0.0) ? std::optional(gap_m / closing) : std::nullopt;
    }
}

}  // namespace l2d
