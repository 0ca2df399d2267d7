#include "bridge/timespace_sink.h"

#include "common/error.h"

#include <cmath>
#include <cstdio>

namespace l2d {

TimeSpaceSink::TimeSpaceSink(const std::string& path, const ScenarioSpec& scenario, double every_s)
    : file_(path), wrap_(scenario.closed), length_m_(scenario.road_length_m), every_s_(every_s) {
    if (!(every_s > 0) || !std::isfinite(every_s)) throw InputError("time-space sampling interval must be > 0 s");
    for (const auto& v : scenario.vehicles) ids_.push_back(v.id);
    file_.stream() << (wrap_ ? "t_s,vehicle,ring_position_m,speed_mps\n" : "t_s,vehicle,position_m,speed_mps\n");
}

void TimeSpaceSink::record(double t_s, std::span<const VehicleSample> samples) {
    if (t_s + 1e-9 < next_s_) return;
    next_s_ += every_s_;
    char line[96];
    for (std::size_t i = 0; i < samples.size(); ++i) {
        double p = samples[i].state.position_m;
        if (wrap_) {
            p = std::fmod(p, length_m_);
            if (p < 0) p += length_m_;
        }
        std::snprintf(line, sizeof line, "%.3f,%s,%.3f,%.4f\n", t_s, ids_[i].c_str(), p, samples[i].state.speed_mps);
        file_.stream() << line;
    }
}

void TimeSpaceSink::commit() { file_.commit(); }

}  // namespace l2d
