// What the co-simulation loop hands to its metrics sinks once per tick, and the sinks.
// The loop keeps a table of every vehicle that has been in the network (VehicleInfo, indexed by
// the engine's slot, growing as vehicles depart); each tick it hands the sinks one VehicleSample
// per vehicle present: the engine's road state plus what the bridge derives from it.
#pragma once

#include "engine.h"
#include "scenario.h"

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace l2d {

/// One vehicle of the run, from its departure on (slot = index in the table).
struct VehicleInfo {
    std::string id;
    std::string type;               ///< vType id (SUMO) or ""
    Role role = Role::Human;
    double length_m = kVehicleLength_m;
    double depart_s = 0.0;          ///< time it entered the network [s]
    std::optional<double> arrive_s = std::nullopt;  ///< time it left [s]; empty while present
    std::string vclass;             ///< SUMO vClass or "" (Departure::vclass)
};
using VehicleTable = std::vector<VehicleInfo>;

struct VehicleSample {
    std::size_t slot = 0;     ///< index into the VehicleTable
    VehicleState state;
    long long leader_slot = -1;  ///< -1 without a leader (within the engine's look-ahead)
    int lane = 0;                ///< lane index, 0 = rightmost
    // Figures that can have no value are optional (written as empty cells); a value that is there
    // but not finite stays NaN/inf (written as nan/inf).
    std::optional<double> gap_m;             ///< bumper-to-bumper gap to the leader [m]; empty without a leader;
                                             ///< 0 for SUMO's -DBL_MAX of a vehicle in the way in a junction
    std::optional<double> leader_speed_mps;  ///< empty without a leader
    std::optional<double> time_headway_s;    ///< gap / speed; empty without a leader or below 0.1 m/s
    std::optional<double> ttc_s;             ///< gap / (v - v_leader) while closing in; empty otherwise
};

/// Whether a tick at t_s lies in a metrics window opening at from_s [s] (summary.csv's
/// --metrics-from). Engine clocks are sums of dt (the Euler engine's k dt may land 1e-15 s below
/// from_s), so a tick within 1 us below from_s counts as in the window; every dt is >= 1 ms.
constexpr double kMetricsWindowTolerance_s = 1e-6;
inline bool in_metrics_window(double t_s, double from_s) { return t_s >= from_s - kMetricsWindowTolerance_s; }

/// The ticks a decimating sink (timeseries, time-space) writes: every tick when every_s <= 0, else
/// the first tick at or after each multiple of every_s [s] (1 ns tolerance: engine clocks are sums of dt).
class SampleClock {
public:
    explicit SampleClock(double every_s) : every_s_(every_s) {}
    bool due(double t_s) const { return !(every_s_ > 0.0) || t_s + 1e-9 >= next_s_; }
    /// After writing a due tick.
    void advance() {
        if (every_s_ > 0.0) next_s_ += every_s_;
    }

private:
    double every_s_, next_s_ = 0.0;
};

/// Derives leader speed, time headway and time-to-collision for every vehicle present.
/// `position_of_slot[slot]` is the index in `road` of a present slot (-1 for absent slots).
void derive_samples(std::span<const RoadVehicle> road, std::span<const long long> position_of_slot,
                    std::vector<VehicleSample>& samples);

/// Receives every tick's samples (t = 0 included) in order: one per vehicle present, in slot
/// order. A sink that needs ids or roles reads the loop's VehicleTable (given at construction);
/// the table has a row for every slot a sample names. Implementations stream or aggregate.
class MetricsSink {
public:
    virtual ~MetricsSink() = default;
    virtual void record(double t_s, std::span<const VehicleSample> samples) = 0;
    /// Which of the skippable fields (RoadReads: position, lane) record(t_s, ...) will read; asked
    /// once per tick just before record with the same t_s. The default, everything, is always
    /// right; a sink that says less must not read the fields it leaves out (they are NaN / -1).
    virtual RoadReads reads_at(double t_s) const {
        (void)t_s;
        return RoadReads::all();
    }
};

}  // namespace l2d
