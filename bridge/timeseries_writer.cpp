#include "bridge/timeseries_writer.h"

#include "common/format.h"

#include <cmath>

namespace l2d {
namespace {

constexpr std::size_t kFlushBytes = 1 << 20;

}  // namespace

TimeseriesWriter::TimeseriesWriter(const std::string& path, const VehicleTable& vehicles, bool lanes, double every_s)
    : file_(path, 1 << 20), vehicles_(vehicles), lanes_(lanes), clock_(every_s) {
    file_.stream() << "t_s,vehicle,role,position_m,speed_mps,accel_mps2,gap_m,leader_speed_mps,"
                      "time_headway_s,ttc_s,fuel_rate_mgps"
                   << (lanes_ ? ",lane,leader\n" : "\n");
    row_.reserve(kFlushBytes + 4096);
}

void TimeseriesWriter::record(double t_s, std::span<const VehicleSample> samples) {
    if (!clock_.due(t_s)) return;
    clock_.advance();
    for (const VehicleSample& s : samples) {
        while (prefix_.size() <= s.slot) {  // a departure: built once per vehicle
            const VehicleInfo& v = vehicles_.at(prefix_.size());
            prefix_.push_back("," + v.id + "," + role_name(v.role) + ",");
        }
        append_micro(row_, t_s);
        row_ += prefix_[s.slot];
        // NaN: the engine has no position for it (SUMO: parked off the lanes), an empty cell.
        if (!std::isnan(s.state.position_m)) append_micro(row_, s.state.position_m);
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
        if (lanes_) {
            row_ += ',';
            row_ += std::to_string(s.lane);
            row_ += ',';
            if (s.leader_slot >= 0) row_ += vehicles_[static_cast<std::size_t>(s.leader_slot)].id;
        }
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
