#include "bridge/timeseries_writer.h"

#include <charconv>
#include <cmath>

namespace l2d {
namespace {

constexpr std::size_t kFlushBytes = 1 << 20;

// Fixed point with 6 decimals (1 um, 1 um/s, 1e-6 s resolution), trailing zeros dropped. Integer
// formatting is several times cheaper than shortest-round-trip conversion, and logging is the
// largest cost of the per-tick path.
void append_number(std::string& out, double x) {
    if (std::isnan(x)) return;  // empty cell
    if (!(std::abs(x) < 9e12)) {
        char buf[32];
        auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
        out.append(buf, ptr);
        return;
    }
    long long micro = std::llround(x * 1e6);
    if (micro < 0) {
        out += '-';
        micro = -micro;
    }
    char buf[32];
    char* end = buf + sizeof buf;
    char* p = end;
    long long whole = micro / 1000000, frac = micro % 1000000;
    int digits = 6;
    while (digits > 0 && frac % 10 == 0) {
        frac /= 10;
        --digits;
    }
    for (int k = 0; k < digits; ++k) {
        *--p = static_cast<char>('0' + frac % 10);
        frac /= 10;
    }
    if (digits > 0) *--p = '.';
    do {
        *--p = static_cast<char>('0' + whole % 10);
        whole /= 10;
    } while (whole > 0);
    out.append(p, end);
}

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
