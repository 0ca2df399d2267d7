#include "bridge/timeseries_writer.h"

#include "common/format.h"

#include <cmath>

namespace l2d {
namespace {

constexpr std::size_t kFlushBytes = 1 << 20;

}  // namespace

TimeseriesWriter::TimeseriesWriter(const std::string& path, const ScenarioSpec& scenario) : file_(path, 1 << 20) {
    file_.stream() << "t_s,vehicle,role,position_m,speed_mps,accel_mps2,gap_m,leader_speed_mps,"
                      "time_headway_s,ttc_s,fuel_rate_mgps\n";
    for (const auto& v : scenario.vehicles) prefix_.push_back("," + v.id + "," + role_name(v.role) + ",");
    row_.reserve(kFlushBytes + 4096);
}

void TimeseriesWriter::record(double t_s, std::span<const VehicleSample> samples) {
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const VehicleSample& s = samples[i];
        append_micro(row_, t_s);
        row_ += prefix_[i];
        append_micro(row_, s.state.position_m);
        row_ += ',';
        append_micro(row_, s.state.speed_mps);
        row_ += ',';
        append_micro(row_, s.state.accel_mps2);
        row_ += ',';
        append_micro(row_, s.gap_m);
        row_ += ',';
        append_micro(row_, s.leader_speed_mps);
        row_ += ',';
        append_micro(row_, s.time_headway_s);
        row_ += ',';
        append_micro(row_, s.ttc_s);
        row_ += ',';
        append_micro(row_, s.state.fuel_rate_mgps);
        row_ += '\n';
        if (row_.size() >= kFlushBytes) flush();
    }
}

void TimeseriesWriter::flush() {
    file_.stream().write(row_.data(), static_cast<std::streamsize>(row_.size()));
    row_.clear();
}

void TimeseriesWriter::commit() {
    flush();
    file_.commit();
}

}  // namespace l2d
