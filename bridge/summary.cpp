#include "bridge/summary.h"

#include "common/atomic_file.h"

#include "common/format.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace l2d {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
double min_nan(double a, double b) { return std::isnan(a) || std::isnan(b) ? std::nan("") : std::min(a, b); }
}  // namespace

SummaryAccumulator::SummaryAccumulator(const VehicleTable& vehicles, double dt_s, bool has_fuel,
                                       double metrics_from_s)
    : vehicles_(vehicles), dt_s_(dt_s), has_fuel_(has_fuel), metrics_from_s_(metrics_from_s) {}

void SummaryAccumulator::record(double t_s, std::span<const VehicleSample> samples) {
    if (!in_metrics_window(t_s, metrics_from_s_)) return;  // the warm-up
    for (const VehicleSample& s : samples) {
        if (s.slot >= acc_.size()) {
            Acc fresh;
            fresh.min_gap = fresh.min_headway = fresh.min_ttc = kInf;
            acc_.resize(s.slot + 1, fresh);  // a departure: the only allocation
        }
        Acc& a = acc_[s.slot];
        const double v = s.state.speed_mps;
        ++a.n;
        a.sum_v += v;
        a.sum_v2 += v * v;
        a.sum_energy += 0.5 * s.state.accel_mps2 * s.state.accel_mps2;
        // A NaN figure makes its minimum NaN (min_nan), so that it is seen in the row, not dropped.
        if (s.gap_m) {
            ++a.n_gap;
            a.min_gap = min_nan(a.min_gap, *s.gap_m);
        }
        if (s.time_headway_s) {
            ++a.n_headway;
            a.sum_headway += *s.time_headway_s;
            a.min_headway = min_nan(a.min_headway, *s.time_headway_s);
        }
        if (s.ttc_s) {
            ++a.n_ttc;
            a.min_ttc = min_nan(a.min_ttc, *s.ttc_s);
        }
        if (has_fuel_ && s.state.fuel_rate_mgps) a.fuel_mg += *s.state.fuel_rate_mgps * dt_s_;
    }
}

std::vector<VehicleSummary> SummaryAccumulator::finish(const std::vector<long long>& interventions,
                                                       const std::vector<long long>& collisions) const {
    std::vector<VehicleSummary> out;
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
        Acc a;
        a.min_gap = a.min_headway = a.min_ttc = kInf;
        if (i < acc_.size()) a = acc_[i];
        VehicleSummary s;
        s.id = vehicles_[i].id;
        s.role = vehicles_[i].role;
        s.depart_s = vehicles_[i].depart_s;
        s.arrive_s = vehicles_[i].arrive_s;
        // Each tick recorded stands for the dt after it, but the run's last: a vehicle still there
        // at the end had one tick more than its time (a 180 s run read 180.2 s; a break-it review).
        const long long spans = a.n - (a.n > 0 && !s.arrive_s ? 1 : 0);
        s.time_in_network_s = static_cast<double>(spans) * dt_s_;
        s.measured = a.n > 0;  // false: it left before the metrics window opened
        const double n = static_cast<double>(std::max<long long>(a.n, 1));
        s.mean_speed_mps = s.measured ? a.sum_v / n : kNan;
        s.speed_std_mps = s.measured ? std::sqrt(std::max(0.0, a.sum_v2 / n - s.mean_speed_mps * s.mean_speed_mps)) : kNan;
        s.energy_indicator = s.measured ? a.sum_energy / n : kNan;
        if (a.n_gap) s.min_gap_m = a.min_gap;
        if (a.n_headway) {
            s.mean_time_headway_s = a.sum_headway / static_cast<double>(a.n_headway);
            s.min_time_headway_s = a.min_headway;
        }
        if (a.n_ttc) s.min_ttc_s = a.min_ttc;
        if (has_fuel_ && s.measured) s.total_fuel_g = a.fuel_mg / 1000.0;
        s.interventions = i < interventions.size() ? interventions[i] : 0;
        s.collisions = i < collisions.size() ? collisions[i] : 0;
        out.push_back(s);
    }
    return out;
}

namespace {
/// A figure every measured vehicle has: empty only when the vehicle had no tick in the window.
std::string measured_cell(const VehicleSummary& r, double x) { return r.measured ? format_number(x) : std::string(); }
}  // namespace

void write_summary_csv(const std::string& path, const std::vector<VehicleSummary>& rows) {
    AtomicFile file(path);
    auto& out = file.stream();
    out << "vehicle,role,mean_speed_mps,speed_std_mps,energy_indicator_m2ps4,min_gap_m,mean_time_headway_s,"
           "min_time_headway_s,min_ttc_s,total_fuel_g,safety_filter_interventions,collisions,depart_s,arrive_s,"
           "time_in_network_s\n";
    for (const auto& r : rows)
        out << r.id << ',' << role_name(r.role) << ',' << measured_cell(r, r.mean_speed_mps) << ','
            << measured_cell(r, r.speed_std_mps) << ',' << measured_cell(r, r.energy_indicator) << ',' << format_cell(r.min_gap_m) << ',' << format_cell(r.mean_time_headway_s) << ','
            << format_cell(r.min_time_headway_s) << ',' << format_cell(r.min_ttc_s) << ',' << format_cell(r.total_fuel_g) << ','
            << (r.measured ? std::to_string(r.interventions) : "") << ',' << r.collisions << ','
            << format_cell(r.depart_s) << ','
            << format_cell(r.arrive_s) << ',' << measured_cell(r, r.time_in_network_s) << '\n';
    file.commit();
}

std::string format_summary_table(const std::vector<VehicleSummary>& rows) {
    std::string out;
    char line[256];
    std::snprintf(line, sizeof line, "%-8s %-6s %10s %9s %10s %9s %9s %9s %8s %8s %5s\n", "vehicle", "role",
                  "v_mean m/s", "v_std", "energy", "gap_min m", "THW_mean", "TTC_min", "fuel g", "filter", "coll");
    out += line;
    auto num = [](std::optional<double> x) {
        if (!x) return std::string("-");
        // Rounded to 7 significant digits (a cut of to_string's text lost the last digit's rounding,
        // and 123456789 read 12345678; a break-it review).
        return std::isfinite(*x) ? format_significant(*x, 7) : format_number(*x);
    };
    auto fixed = [](double x, int decimals) { return std::isnan(x) ? std::string("-") : format_fixed(x, decimals); };
    for (const auto& r : rows) {
        // The id on its own: any length (an id of 400 bytes overran the line buffer and lost its row).
        out += r.id.size() < 8 ? r.id + std::string(8 - r.id.size(), ' ') : r.id;
        std::snprintf(line, sizeof line, " %-6s %10s %9s %10s %9s %9s %9s %8s %8s %5lld\n",
                      role_name(r.role), fixed(r.mean_speed_mps, 3).c_str(), fixed(r.speed_std_mps, 3).c_str(),
                      fixed(r.energy_indicator, 4).c_str(), num(r.min_gap_m).c_str(), num(r.mean_time_headway_s).c_str(),
                      num(r.min_ttc_s).c_str(), num(r.total_fuel_g).c_str(),
                      r.measured ? std::to_string(r.interventions).c_str() : "-", r.collisions);
        out += line;
    }
    return out;
}

}  // namespace l2d
