// Per-run metrics of a platoon with AVs (learn2drive run --platoon-metrics, read by
// learn2drive platoon-benchmark), accumulated tick by tick over every recorded tick (t = 0
// included); memory per vehicle is one 30 s ring buffer of its speed:
//   total_fuel_g                 sum over all vehicles of SUMO's HBEFA fuel rate [mg/s] x dt, in g
//                                (NaN without a fuel model, i.e. in the Euler engine)
//   mean_speed_mps               mean speed over all vehicles and ticks
//   followers                    the humans behind the first AV (all humans without an AV)
//   followers_speed_std_mps      per follower the standard deviation of its speed over the run
//                                (as summary.csv), then the mean over the followers
//   followers_oscillation_mps    short-period oscillation: per follower the RMS of v(t) - vbar(t),
//                                vbar the centred moving average of v over kOscillationWindow_s
//                                (30 s), over the ticks whose window lies inside the run; then the
//                                mean over the followers. Waves of periods well under 30 s stay
//                                in it, the drive's slower speed changes do not.
//   av_energy_m2ps4              per AV the time mean of a^2/2 (summary's energy indicator),
//                                then the mean over the AVs
//   av_lagging_share             share of the AVs' ticks with gap > 3 s * v + 20 m (lagging)
//   av_min_gap_m, av_min_ttc_s   minima over the AVs (TTC only while closing in)
//   filter_interventions         safety-filter interventions summed over the AVs, and
//   filter_intervention_share    that count over the AVs' ticks
//   collisions                   all vehicles (as follower)
#pragma once

#include "metrics.h"
#include "scenario.h"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace l2d {

constexpr double kLaggingTimeGap_s = 3.0;       ///< lagging: gap > kLaggingTimeGap_s * v + kLaggingMargin_m
constexpr double kLaggingMargin_m = 20.0;
constexpr double kOscillationWindow_s = 30.0;   ///< length of the centred moving average

/// True when a vehicle at speed v [m/s] with gap [m] lags: gap > 3 s * v + 20 m.
bool is_lagging(double gap_m, double speed_mps);
/// Share of the samples that lag (NaN gaps count as not lagging); NaN for no samples.
double lagging_share(std::span<const double> gaps_m, std::span<const double> speeds_mps);

/// RMS [m/s] of a signal minus its centred moving average over window_s, streamed: push() one
/// sample per tick of dt. The average at tick k covers ticks k - h .. k + h, h = round(window_s /
/// (2 dt)); only ticks with a whole window count. Constant memory (2h + 1 samples).
class CentredDetrendRms {
public:
    CentredDetrendRms(double window_s, double dt_s);
    void push(double value);
    /// NaN while no tick had a whole window (the run is shorter than window_s).
    double rms() const;

private:
    std::vector<double> buffer_;
    std::size_t half_, count_ = 0;
    double sum_ = 0, sum_sq_residual_ = 0;
    long long residuals_ = 0;
};

/// The short-period oscillation of one speed series [m/s] sampled every dt_s (the sink's arithmetic).
double short_period_oscillation_mps(std::span<const double> speeds_mps, double dt_s,
                                    double window_s = kOscillationWindow_s);

/// Figures are empty when there is no value (no fuel model, no follower, no AV, an AV never
/// behind a leader or never closing in); platoon_metrics.csv writes those as empty cells.
struct PlatoonMetrics {
    std::optional<double> total_fuel_g, mean_speed_mps;
    int followers = 0, avs = 0;
    std::optional<double> followers_speed_std_mps, followers_oscillation_mps;
    std::optional<double> av_energy_m2ps4, av_lagging_share, av_min_gap_m, av_min_ttc_s;
    long long filter_interventions = 0, collisions = 0, ticks = 0;
    std::optional<double> filter_intervention_share;
};

class PlatoonMetricsSink final : public MetricsSink {
public:
    /// A generated single-lane scenario (platoon, ring): "behind" is the scenario's vehicle order.
    PlatoonMetricsSink(const ScenarioSpec& scenario, double dt_s, bool has_fuel);
    void record(double t_s, std::span<const VehicleSample> samples) override;
    RoadReads reads_at(double) const override { return RoadReads::none(); }  // speed, acceleration, fuel, gaps only
    /// Interventions and collisions per vehicle come from the loop (CoSimResult).
    PlatoonMetrics finish(const std::vector<long long>& interventions,
                          const std::vector<long long>& collisions) const;

private:
    struct Vehicle {
        bool av = false, follower = false;
        long long n = 0, lagging = 0;
        double sum_v = 0, sum_v2 = 0, sum_energy = 0;
        CentredDetrendRms oscillation;
    };
    double dt_s_;
    bool has_fuel_;
    std::vector<Vehicle> vehicles_;
    long long ticks_ = 0;
    double fuel_mg_ = 0, sum_v_all_ = 0, min_gap_m_, min_ttc_s_;
    long long samples_all_ = 0;
};

/// platoon_metrics.csv: a header line and one row, columns named as the PlatoonMetrics fields
/// (with units); NaN is an empty cell. Written atomically.
void write_platoon_metrics_csv(const std::string& path, const PlatoonMetrics& m);

}  // namespace l2d
