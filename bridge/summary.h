// Per-vehicle summary of a run, accumulated tick by tick (constant memory):
//   mean speed and its standard deviation [m/s], energy indicator = time mean of a^2/2 [m^2/s^4],
//   minimum gap [m], mean and minimum time headway [s] (ticks above 0.1 m/s), minimum TTC [s],
//   total fuel [g] (sum of rate x dt), safety-filter interventions, collisions (as follower).
// Every tick recorded, t = 0 included, counts once; each vehicle's figures cover the ticks it was
// in the network (from its departure to its arrival, both recorded in its row) within the metrics
// window [metrics_from_s, end] (in_metrics_window, bridge/metrics.h; run --metrics-from): the
// warm-up before it is left out, a vehicle departing later counts from its departure, and one that
// left before it has no figures (measured = false: empty cells). Collisions are the exception:
// counted over the whole run, warm-up included, as the run's exit code 3 is (a collision is a
// failed run whenever it happens).
#pragma once

#include "metrics.h"

#include <optional>
#include <string>
#include <vector>

namespace l2d {

struct VehicleSummary {
    std::string id;
    Role role = Role::Human;
    double mean_speed_mps = 0, speed_std_mps = 0, energy_indicator = 0;
    // Empty when there is no value: never a leader, never 0.1 m/s, never closing in, no fuel model,
    // no tick within the metrics window.
    std::optional<double> min_gap_m, mean_time_headway_s, min_time_headway_s, min_ttc_s;
    std::optional<double> total_fuel_g;
    long long interventions = 0;        ///< safety-filter interventions within the metrics window
    long long collisions = 0;           ///< collision onsets as the follower, over the whole run
    double depart_s = 0;                ///< [s]
    std::optional<double> arrive_s;     ///< [s]; empty when still in the network at the end
    /// ticks recorded within the metrics window x dt [s], less the run's last tick for a vehicle
    /// still there at the end (its time runs to the end, not one tick beyond)
    double time_in_network_s = 0;
    /// false: no tick within the metrics window (mean, std and energy are NaN and written as empty
    /// cells, like every other figure of the row but collisions)
    bool measured = true;
};

class SummaryAccumulator final : public MetricsSink {
public:
    /// `vehicles` is the loop's table (CoSimulation::vehicles()); it may grow during the run.
    /// Ticks before metrics_from_s [s] are left out (0 = every tick).
    SummaryAccumulator(const VehicleTable& vehicles, double dt_s, bool has_fuel, double metrics_from_s = 0.0);
    void record(double t_s, std::span<const VehicleSample> samples) override;
    RoadReads reads_at(double) const override { return RoadReads::none(); }  // speed, acceleration, fuel, gaps only
    /// Final per-vehicle figures; interventions (within the window: CoSimResult::window_interventions)
    /// and collisions (the whole run) come from the loop.
    std::vector<VehicleSummary> finish(const std::vector<long long>& interventions,
                                       const std::vector<long long>& collisions) const;

private:
    struct Acc {
        long long n = 0, n_gap = 0, n_headway = 0, n_ttc = 0;
        double sum_v = 0, sum_v2 = 0, sum_energy = 0, min_gap = 0, sum_headway = 0, min_headway = 0, min_ttc = 0,
               fuel_mg = 0;
    };
    const VehicleTable& vehicles_;
    double dt_s_;
    bool has_fuel_;
    double metrics_from_s_;
    std::vector<Acc> acc_;
};

/// Writes summary.csv atomically. Figures without a value (no leader, never closing in, no fuel
/// model, not arrived, no tick within the metrics window) are empty cells; a figure that is not
/// finite is nan / inf.
void write_summary_csv(const std::string& path, const std::vector<VehicleSummary>& rows);
/// A fixed-width table for the terminal.
std::string format_summary_table(const std::vector<VehicleSummary>& rows);

}  // namespace l2d
