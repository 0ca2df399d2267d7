// The co-simulation loop, the same for every engine and every scenario. Per tick k (t = k dt,
// dt = engine.dt_s()):
//   1. take the vehicles that departed and arrived from the engine; a departing vehicle gets its
//      role (from the generated scenario, or on a SUMO road from the scenario's AvRule), and an
//      AV gets its own controller from the factory;
//   2. read the road from the engine (every vehicle present with its leader and gap), derive
//      leader speed, headway and TTC, hand the samples to the sinks;
//   3. lead and replayed vehicles: command their profile's speed at t + dt;
//   4. each AV present (from av_activation_s on; before that a generated scenario's AV drives as
//      an IDM human, a SUMO road's AV is left to SUMO): measure gap, relative speed and own speed,
//      each + seeded Gaussian sensor noise, ask its controller for a [m/s^2], lower it through the
//      safety filter (when on), command v = max(0, v_true + a dt). An AV with no leader within
//      the engine's look-ahead sees a free road: gap = kLeaderLookahead_m at its own speed. When
//      an AV's leader changes (cut-in, lane change, the leader leaving), its controller's
//      leader_changed() is called before the step (each controller documents its policy). On a
//      SUMO road a red light or the end of a lane the AV must leave (the engine's
//      RoadVehicle::stop_gap_m), or its next scheduled stop (scheduled_stop_m, with the leader
//      put the row's s0 beyond the stop so that the front comes to stand at it), also bounds the
//      command: a = min(a, max(-kStopMaxDecel_mps2, IDM interaction term toward a standing leader
//      there, with the AV's human IDM row)), as SUMO's own drivers treat such stops, but never
//      below -v^2 / (2 (d - kStopLineMargin_m)), the constant deceleration that stops it just short
//      of the line (near the line the IDM term asks for far more), and the speed limit ahead that binds first
//      (limit_gap_m, limit_speed_mps) by a <= (sqrt(v_lim^2 + 2 b d') - v) / dt, d' the distance
//      left after the tick, b the same row's (the speed from which braking at b meets the limit
//      where it starts); both floored at -kStopMaxDecel_mps2. A vehicle on a neighbouring lane
//      that must come into the AV's lane ahead of it and waits for it (merge_gap_m, merge_speed_mps)
//      bounds it too, by the same row's IDM interaction term toward that vehicle, its desired gap
//      at least the gap the engine's lane changer needs behind that vehicle (merge_secure_gap_m)
//      + kLetInSecureMargin_m, floored at -kLetInMaxBraking_mps2: the AV falls back to let it in,
//      as SUMO's drivers do. The
//      controller's observation stays the vehicle ahead. Last, a is floored at the AV's own
//      -Departure::emergency_decel_mps2 (on SUMO its vType's emergencyDecel): no command brakes
//      harder than the vehicle can;
//   5. engine.step(); collisions reported by the engine are counted once per onset per follower.
// The run ends at the scenario's duration, or, on a SUMO road without a duration, when the
// network is empty and nothing more is due to depart. Per tick the loop allocates nothing once
// running, except when a vehicle departs (its table row and, for an AV, its controller).
#pragma once

#include "engine.h"
#include "metrics.h"
#include "scenario.h"
#include "../controller/car_following.h"
#include "../controller/idm.h"
#include "../controller/safety_filter.h"

#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace l2d {

/// Hardest braking [m/s^2] the bridge commands for a red light or a lane end (cosim step 4): the
/// safety filter's default max_decel; SUMO's speedMode 24 would stop the AV at the line in one tick.
inline constexpr double kStopMaxDecel_mps2 = 9.0;
/// The hardest braking [m/s^2] with which an AV falls back to let a merging vehicle in (step 4).
inline constexpr double kLetInMaxBraking_mps2 = 3.0;
/// Room [m] beyond the engine's secure gap (RoadVehicle::merge_secure_gap_m) the AV opens for it:
/// with the IDM's own desired gap, shorter than SUMO's secure gap for the AV's vType, the AV held
/// 24.7 m behind a truck that needed 26 m, both at 21 m/s for 20 s and more, the truck blocked to
/// its lane's end (a QA lane drop with 25 % trucks, 10 % idm_sumo AVs, seeds 1-20: mean trips 95.8 s
/// without the let-in rule, 102.4 s with it, 95.5 s with this margin; humans only 87.2 s).
inline constexpr double kLetInSecureMargin_m = 1.0;
/// How far short of a red light's line or a lane's end [m] the constant-deceleration bound of cosim
/// step 4 stops the front.
inline constexpr double kStopLineMargin_m = 1.0;

struct CoSimConfig {
    bool safety_filter = true;
    SafetyFilterParams filter_params;
    /// Std of the Gaussian noise added to the measured gap [m], and to the relative and the own
    /// speed [m/s], the same number in each unit; finite and >= 0 (run() checks it), 0 = none.
    double sensor_noise_std = 0.0;
    unsigned long long seed = 0;
    /// Before this time [s] every AV drives as a human (lets a ring form its waves first, as in
    /// the field tests); 0 = the AV controller from the start.
    double av_activation_s = 0.0;
    /// Start [s] of the metrics window (in_metrics_window, bridge/metrics.h): interventions are also
    /// counted from here on (CoSimResult::window_interventions); 0 = the whole run.
    double metrics_from_s = 0.0;
};

/// Makes the controller of one AV (called once per AV, when it departs): `av` is the AV's entry in
/// a generated scenario (ScenarioSpec::vehicles), nullptr on a SUMO road. Throws InputError.
using AvControllerMaker = std::function<std::unique_ptr<CarFollowingController>(const VehicleSpec* av)>;

struct CoSimResult {
    long long ticks = 0;
    double dt_s = 0.0;
    /// The network emptied before the duration (SUMO roads): the time [s] of the last tick; NaN otherwise.
    double emptied_s = std::numeric_limits<double>::quiet_NaN();
    std::vector<long long> interventions;  ///< per slot (AVs only non-zero), the whole run
    std::vector<long long> window_interventions;  ///< per slot, at ticks from CoSimConfig::metrics_from_s on
    std::vector<long long> collisions;     ///< per slot, as the follower
    long long leader_changes = 0;          ///< over all AVs
    long long total_collisions() const;
};

class CoSimulation {
public:
    /// `make_controller` may be empty when the scenario can have no AV (then an AV is an InputError).
    CoSimulation(const ScenarioSpec& scenario, Engine& engine, AvControllerMaker make_controller, CoSimConfig config);
    /// Loads the scenario into the engine and checks the controller can run at its dt (throws
    /// EngineError / InputError; a dt the controller refuses is "--step-length: ...").
    void load();
    /// Runs to the end, feeding every sink each tick.
    CoSimResult run(const std::vector<MetricsSink*>& sinks);
    /// Every vehicle that has been in the network so far, by slot (sinks keep a reference).
    const VehicleTable& vehicles() const { return table_; }

private:
    struct Av {
        std::size_t slot;
        std::unique_ptr<CarFollowingController> controller;
        IdmController human_stand_in;  // the AV's driving before activation (generated scenarios)
        SafetyFilter filter;
        long long leader_slot = -2;    // -2: not seen yet
        bool controlled = false;       // SUMO road: control taken at activation
        long long interventions_before_window = 0;  // the filter's count when the metrics window opened
        double emergency_decel_mps2 = std::numeric_limits<double>::infinity();  // Departure's: no command brakes harder
    };

    void admit_departures(double t_s);
    void command_replayed(double t_next_s);
    void command_avs(double t_s);
    void count_collision_onsets();
    void open_metrics_window(double t_s);

    const ScenarioSpec& scenario_;
    Engine& engine_;
    AvControllerMaker make_controller_;
    CoSimConfig config_;
    VehicleTable table_;
    std::vector<const LeadProfile*> profile_;  // per slot: what Lead/Replay vehicles replay
    std::vector<std::size_t> replayed_;        // slots with a profile
    std::vector<Av> avs_;                      // in slot order
    std::vector<long long> av_of_slot_;        // index in avs_, or -1
    std::vector<Departure> departures_;
    std::vector<std::size_t> arrivals_;
    std::vector<RoadVehicle> road_;
    std::vector<long long> position_of_slot_;  // index in road_ of a present slot, else -1
    std::vector<VehicleSample> samples_;
    std::vector<std::size_t> collided_;
    std::vector<char> in_collision_;
    std::vector<std::size_t> colliding_;       // slots colliding at the last tick
    std::vector<long long> interventions_, collisions_;
    long long leader_changes_ = 0;
    bool window_open_ = false;
    std::mt19937_64 rng_;
    std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace l2d
