#include "bridge/timespace_sink.h"

#include "common/error.h"
#include "common/format.h"

#include <cmath>
#include <cstdio>

namespace l2d {

TimeSpaceSink::TimeSpaceSink(const std::string& path, const VehicleTable& vehicles, const ScenarioSpec& scenario,
                             bool lanes, double every_s)
    : file_(path), vehicles_(vehicles), wrap_(scenario.closed && scenario.road_length_m > 0), lanes_(lanes),
      length_m_(scenario.road_length_m), clock_(every_s) {
    if (!(every_s > 0) || !std::isfinite(every_s)) throw InputError("time-space sampling interval must be > 0 s");
    file_.stream() << (wrap_ ? "t_s,vehicle,ring_position_m,speed_mps" : "t_s,vehicle,position_m,speed_mps")
                   << (lanes_ ? ",lane\n" : "\n");
}

void TimeSpaceSink::record(double t_s, std::span<const VehicleSample> samples) {
    if (!clock_.due(t_s)) return;
    clock_.advance();
    for (const VehicleSample& s : samples) {
        double p = s.state.position_m;
        if (wrap_) {
            p = std::fmod(p, length_m_);
            if (p < 0) p += length_m_;
        }
        // No position (a vehicle parked off the lanes: NaN) is an empty cell, as in timeseries.csv
        // (it was "nan" here).
        file_.stream() << format_fixed(t_s, 3) << ',' << vehicles_.at(s.slot).id << ','
                       << (std::isnan(p) ? std::string() : format_fixed(p, 3)) << ',' << format_fixed(s.state.speed_mps, 4);
        if (lanes_) file_.stream() << ',' << s.lane;
        file_.stream() << '\n';
    }
}

void TimeSpaceSink::commit() { file_.commit(); }

}  // namespace l2d
