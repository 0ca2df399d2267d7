#include "bridge/metrics.h"

#include <cmath>
#include <limits>

namespace l2d {

namespace {
constexpr double kMinHeadwaySpeed_mps = 0.1;  // headway is undefined at standstill
constexpr double kMinClosingSpeed_mps = 1e-6;
}  // namespace

void derive_samples(const ScenarioSpec& scenario, std::span<const VehicleState> states,
                    std::span<VehicleSample> samples) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < states.size(); ++i) {
        VehicleSample& s = samples[i];
        s.state = states[i];
        const int leader = scenario.leader_index(i);
        if (leader < 0) {
            s.gap_m = s.leader_speed_mps = s.time_headway_s = s.ttc_s = nan;
            continue;
        }
        const VehicleState& l = states[static_cast<std::size_t>(leader)];
        s.gap_m = scenario.gap_m(i, states[i].position_m, l.position_m);
        s.leader_speed_mps = l.speed_mps;
        const double v = states[i].speed_mps;
        s.time_headway_s = v >= kMinHeadwaySpeed_mps ? s.gap_m / v : nan;
        const double closing = v - l.speed_mps;
        s.ttc_s = (closing > kMinClosingSpeed_mps && s.gap_m > 0.0) ? s.gap_m / closing : nan;
    }
}

}  // namespace l2d
