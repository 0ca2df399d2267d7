#include "bridge/platoon_metrics.h"

#include "common/atomic_file.h"
#include "common/error.h"

#include "common/format.h"

#include <cmath>
#include <limits>

namespace l2d {
namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

bool is_lagging(double gap_m, double speed_mps) {
    return gap_m > kLaggingTimeGap_s * speed_mps + kLaggingMargin_m;
}

double lagging_share(std::span<const double> gaps_m, std::span<const double> speeds_mps) {
    if (gaps_m.size() != speeds_mps.size()) throw InputError("lagging_share: gaps and speeds differ in length");
    if (gaps_m.empty()) return kNan;
    std::size_t lagging = 0;
    for (std::size_t k = 0; k < gaps_m.size(); ++k) lagging += is_lagging(gaps_m[k], speeds_mps[k]) ? 1 : 0;
    return static_cast<double>(lagging) / static_cast<double>(gaps_m.size());
}

CentredDetrendRms::CentredDetrendRms(double window_s, double dt_s) {
    if (!(window_s > 0) || !(dt_s > 0) || !std::isfinite(window_s) || !std::isfinite(dt_s))
        throw InputError("CentredDetrendRms: window and dt must be finite and > 0");
    half_ = static_cast<std::size_t>(std::llround(window_s / (2.0 * dt_s)));
    buffer_.assign(2 * half_ + 1, 0.0);
}

void CentredDetrendRms::push(double value) {
    const std::size_t w = buffer_.size();
    const std::size_t slot = count_ % w;
    sum_ += value - (count_ >= w ? buffer_[slot] : 0.0);
    buffer_[slot] = value;
    ++count_;
    if (count_ % w == 0) {  // bound the incremental sum's rounding error once per lap
        sum_ = 0;
        for (double x : buffer_) sum_ += x;
    }
    if (count_ < w) return;
    // Whole window: the oldest sample is at count_ % w, the centre half_ after it.
    const double centre = buffer_[(count_ % w + half_) % w];
    const double residual = centre - sum_ / static_cast<double>(w);
    sum_sq_residual_ += residual * residual;
    ++residuals_;
}

double CentredDetrendRms::rms() const {
    return residuals_ ? std::sqrt(sum_sq_residual_ / static_cast<double>(residuals_)) : kNan;
}

double short_period_oscillation_mps(std::span<const double> speeds_mps, double dt_s, double window_s) {
    CentredDetrendRms r(window_s, dt_s);
    for (double v : speeds_mps) r.push(v);
    return r.rms();
}

PlatoonMetricsSink::PlatoonMetricsSink(const ScenarioSpec& scenario, double dt_s, bool has_fuel)
    : dt_s_(dt_s), has_fuel_(has_fuel), min_gap_m_(kInf), min_ttc_s_(kInf) {
    bool behind_av = false, any_av = false;
    for (const auto& v : scenario.vehicles) any_av = any_av || v.role == Role::Av;
    vehicles_.reserve(scenario.size());
    for (const auto& v : scenario.vehicles) {
        behind_av = behind_av || v.role == Role::Av;
        Vehicle veh{.av = v.role == Role::Av,
                    .follower = v.role == Role::Human && (behind_av || !any_av),
                    .oscillation = CentredDetrendRms(kOscillationWindow_s, dt_s)};
        vehicles_.push_back(std::move(veh));
    }
}

void PlatoonMetricsSink::record(double, std::span<const VehicleSample> samples) {
    ++ticks_;
    for (const VehicleSample& s : samples) {
        const double v = s.state.speed_mps;
        sum_v_all_ += v;
        ++samples_all_;
        if (has_fuel_ && s.state.fuel_rate_mgps) fuel_mg_ += *s.state.fuel_rate_mgps * dt_s_;
        if (s.slot >= vehicles_.size()) continue;  // not a vehicle of the generated platoon
        Vehicle& veh = vehicles_[s.slot];
        if (!veh.av && !veh.follower) continue;
        ++veh.n;
        veh.sum_v += v;
        veh.sum_v2 += v * v;
        if (veh.follower) veh.oscillation.push(v);
        if (veh.av) {
            veh.sum_energy += 0.5 * s.state.accel_mps2 * s.state.accel_mps2;
            if (s.gap_m) {
                veh.lagging += is_lagging(*s.gap_m, v) ? 1 : 0;
                min_gap_m_ = std::min(min_gap_m_, *s.gap_m);
            }
            if (s.ttc_s) min_ttc_s_ = std::min(min_ttc_s_, *s.ttc_s);
        }
    }
}

PlatoonMetrics PlatoonMetricsSink::finish(const std::vector<long long>& interventions,
                                          const std::vector<long long>& collisions) const {
    PlatoonMetrics m;
    m.ticks = ticks_;
    if (has_fuel_) m.total_fuel_g = fuel_mg_ / 1000.0;
    if (samples_all_) m.mean_speed_mps = sum_v_all_ / static_cast<double>(samples_all_);
    double std_sum = 0, osc_sum = 0, energy_sum = 0;
    int osc_n = 0;
    long long av_ticks = 0, lagging = 0;
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
        const Vehicle& v = vehicles_[i];
        if (i < collisions.size()) m.collisions += collisions[i];
        if (v.n == 0) continue;
        const double n = static_cast<double>(v.n);
        if (v.follower) {
            ++m.followers;
            const double mean = v.sum_v / n;
            std_sum += std::sqrt(std::max(0.0, v.sum_v2 / n - mean * mean));
            const double osc = v.oscillation.rms();
            if (!std::isnan(osc)) {
                osc_sum += osc;
                ++osc_n;
            }
        }
        if (v.av) {
            ++m.avs;
            energy_sum += v.sum_energy / n;
            av_ticks += v.n;
            lagging += v.lagging;
            if (i < interventions.size()) m.filter_interventions += interventions[i];
        }
    }
    if (m.followers) m.followers_speed_std_mps = std_sum / m.followers;
    if (osc_n) m.followers_oscillation_mps = osc_sum / osc_n;
    if (m.avs) m.av_energy_m2ps4 = energy_sum / m.avs;
    if (av_ticks) {
        m.av_lagging_share = static_cast<double>(lagging) / static_cast<double>(av_ticks);
        m.filter_intervention_share = static_cast<double>(m.filter_interventions) / static_cast<double>(av_ticks);
    }
    if (!std::isinf(min_gap_m_)) m.av_min_gap_m = min_gap_m_;
    if (!std::isinf(min_ttc_s_)) m.av_min_ttc_s = min_ttc_s_;
    return m;
}

void write_platoon_metrics_csv(const std::string& path, const PlatoonMetrics& m) {
    AtomicFile file(path);
    file.stream() << "total_fuel_g,mean_speed_mps,followers,followers_speed_std_mps,followers_oscillation_mps,avs,"
                     "av_energy_m2ps4,av_lagging_share,av_min_gap_m,av_min_ttc_s,filter_interventions,"
                     "filter_intervention_share,collisions,ticks\n"
                  << format_cell(m.total_fuel_g) << ',' << format_cell(m.mean_speed_mps) << ',' << m.followers << ','
                  << format_cell(m.followers_speed_std_mps) << ',' << format_cell(m.followers_oscillation_mps) << ',' << m.avs << ','
                  << format_cell(m.av_energy_m2ps4) << ',' << format_cell(m.av_lagging_share) << ',' << format_cell(m.av_min_gap_m) << ','
                  << format_cell(m.av_min_ttc_s) << ',' << m.filter_interventions << ',' << format_cell(m.filter_intervention_share)
                  << ',' << m.collisions << ',' << m.ticks << '\n';
    file.commit();
}

}  // namespace l2d
