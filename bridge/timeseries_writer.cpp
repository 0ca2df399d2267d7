#include "bridge/timeseries_writer.h"

#include <charconv>
#include <cmath>

namespace l2d {
namespace {

void append_number(std::string& out, double x) {
    if (std::isnan(x)) return;  // empty cell
    char buf[32];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, ptr);
}

}  // namespace

TimeseriesWriter::TimeseriesWriter(const std::string& path, const ScenarioSpec& scenario) : file_(path, 1 << 20) {
    file_.stream() << "t_s,vehicle,role,position_m,speed_mps,accel_mps2,gap_m,leader_speed_mps,"
                      "time_headway_s,ttc_s,fuel_rate_mgps\n";
    for (const auto& v : scenario.vehicles) prefix_.push_back("," + v.id + "," + role_name(v.role) + ",");
    row_.reserve(256);
}

void TimeseriesWriter::record(double t_s, std::span<const VehicleSample> samples) {
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const VehicleSample& s = samples[i];
        row_.clear();
        append_number(row_, t_s);
        row_ += prefix_[i];
        append_number(row_, s.state.position_m);
        row_ += ',';
        append_number(row_, s.state.speed_mps);
        row_ += ',';
        append_number(row_, s.state.accel_mps2);
        row_ += ',';
        append_number(row_, s.gap_m);
        row_ += ',';
        append_number(row_, s.leader_speed_mps);
        row_ += ',';
        append_number(row_, s.time_headway_s);
        row_ += ',';
        append_number(row_, s.ttc_s);
        row_ += ',';
        append_number(row_, s.state.fuel_rate_mgps);
        row_ += '\n';
        file_.stream().write(row_.data(), static_cast<std::streamsize>(row_.size()));
    }
}

}  // namespace l2d
