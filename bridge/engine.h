// Engine interface: something that advances a scenario's vehicles in time and owns the road.
//
// The engine decides who is on the road and who leads whom. Per tick the co-simulation loop
//   1. takes the vehicles that entered (take_departures) and left (take_arrivals) the network
//      since the last call, each with a run-wide slot the engine assigns once per vehicle;
//   2. reads every vehicle present (read_road): its state, its leader's slot and the
//      bumper-to-bumper gap to it, and (on the ticks a sink records them) its position and lane;
//   3. commands the speeds of the vehicles it controls (command_speed, after take_control):
//      the lead, replayed vehicles and the AVs; a commanded speed holds over the next tick;
//   4. calls step(), which advances time by dt_s().
// Humans are driven by the engine's own models (SUMO: whatever the vTypes say; Euler: IDM).
// dt_s() is the engine's true step (SUMO: 0.033 s for a requested 1/30 s, because its clock has
// 1 ms resolution; Euler: exactly the requested step).
//
// Leaders: Euler reads them from its geometry (one lane, front to back). SUMO asks
// Vehicle::getLeader(id, kLeaderLookahead_m) and adds the follower's minGap back (SUMO's gap is
// measured from the follower's front + minGap); a leader further away than the look-ahead (or
// none, e.g. at the end of a route) is reported as no leader (leader_slot < 0, gap NaN).
#pragma once

#include "scenario.h"
#include "../controller/car_following.h"

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace l2d {

/// How far ahead [m] a SUMO vehicle's leader is searched (Vehicle::getLeader's dist): beyond
/// the gap of any following state the project's controllers hold (15 m + 2.5 s x 40 m/s = 115 m)
/// with a wide margin, so that a lagging AV still sees its leader.
constexpr double kLeaderLookahead_m = kFreeRoadGap_m;

struct VehicleState {
    double position_m = 0.0;       ///< front bumper, odometer form (departure position + distance driven) [m]
    double speed_mps = 0.0;        ///< [m/s]
    double accel_mps2 = 0.0;       ///< realised over the last tick [m/s^2]
    std::optional<double> fuel_rate_mgps;  ///< fuel rate [mg/s]; empty where the engine has no emission model
};

/// One vehicle present in the network at the current tick, as the engine sees it.
struct RoadVehicle {
    std::size_t slot = 0;          ///< run-wide index of the vehicle (see Departure)
    VehicleState state;
    long long leader_slot = -1;    ///< slot of the vehicle ahead in its lane; -1: none within the look-ahead
    double gap_m = std::numeric_limits<double>::quiet_NaN();  ///< bumper-to-bumper gap to it [m]
    int lane = 0;                  ///< lane index, 0 = rightmost
    /// Distance [m] from the front bumper to where the vehicle must stop although no vehicle is
    /// there: a red light, a yellow one it can still stop for (at its decel, at least SUMO's
    /// tls.yellow.min-decel, 3 m/s^2, at most its emergencyDecel, as SUMO's drivers), or the end of
    /// a lane it has to leave to follow its route. NaN: none within the look-ahead. Filled only for
    /// vehicles the bridge commands on a SUMO road (their speedMode leaves these stops to the
    /// controller; SUMO's own drivers see them in their car following).
    double stop_gap_m = std::numeric_limits<double>::quiet_NaN();
    /// Distance [m] from the front bumper to where the front must stand at the vehicle's next
    /// scheduled stop (a <stop> of its route, at a bus stop or a lane position: SUMO counts it
    /// reached with the front within [startPos, endPos]; the target is endPos - 0.1 m, or startPos
    /// for a shorter range), 0 while it stands there. NaN: none within the look-ahead. Filled as
    /// stop_gap_m. Unlike stop_gap_m this is a point to drive up to, not a line to stay behind.
    /// A waypoint (a <stop> with a speed > 0) is no stop: its speed is a limit ahead over its range
    /// (limit_gap_m, limit_speed_mps).
    double scheduled_stop_m = std::numeric_limits<double>::quiet_NaN();
    /// The speed limit ahead that binds first, on the lanes the vehicle will drive without a lane
    /// change (filled as stop_gap_m): the distance [m] from the front bumper to where it starts and
    /// the vehicle's allowed speed there [m/s] (the lane's limit x its speedFactor, at most its
    /// vType's maxSpeed), or of a waypoint (its speed), of the one with the lowest v_lim^2 + 2 decel d
    /// (the vType's decel). NaN:
    /// no lane ahead within the look-ahead.
    double limit_gap_m = std::numeric_limits<double>::quiet_NaN();
    double limit_speed_mps = std::numeric_limits<double>::quiet_NaN();
    /// A vehicle on a neighbouring lane, ahead, that has to come into this vehicle's lane for its
    /// route and that the engine's lane changer holds back for this one (filled as stop_gap_m): the
    /// gap [m] from the front bumper to its rear less this vehicle's minGap (the room SUMO's lane
    /// changer wants behind it), and its speed [m/s]. NaN: none to let in.
    double merge_gap_m = std::numeric_limits<double>::quiet_NaN();
    double merge_speed_mps = std::numeric_limits<double>::quiet_NaN();
    /// The gap [m] (as merge_gap_m) the engine's lane changer needs behind that vehicle before it
    /// changes in front of this one (SUMO: this vehicle's vType's getSecureGap at both speeds).
    double merge_secure_gap_m = std::numeric_limits<double>::quiet_NaN();
};

/// The fields of a RoadVehicle that a tick's readers may skip: its odometer position and its lane.
/// Speed, acceleration, fuel rate, leader and gap are read every tick (the AVs' control and the
/// summary use them). A field left out is NaN (position) or -1 (lane). On SUMO each is one libsumo
/// call per vehicle (getDistance, getLaneIndex), each with its id lookup; the loop reads them only
/// on ticks where a sink records them (MetricsSink::reads_at).
struct RoadReads {
    bool position = true;
    bool lane = true;
    static constexpr RoadReads all() { return {true, true}; }
    static constexpr RoadReads none() { return {false, false}; }
    RoadReads& operator|=(const RoadReads& o) {
        position = position || o.position;
        lane = lane || o.lane;
        return *this;
    }
};

/// A vehicle that entered the network. Slots are dense, assigned in order of departure from 0;
/// for a generated scenario the slot of vehicle i of the ScenarioSpec is i.
struct Departure {
    std::size_t slot = 0;
    std::string id;                ///< the engine's vehicle id
    std::string type;              ///< vType id (SUMO) or "" (Euler)
    std::string vclass;            ///< SUMO vClass ("passenger", "emergency", ...) or "" (Euler)
    double length_m = kVehicleLength_m;
    double time_s = 0.0;           ///< departure time [s] since the run's t = 0
    /// The hardest braking the vehicle can do [m/s^2, > 0]: on SUMO its vType's emergencyDecel,
    /// the bound SUMO keeps its own drivers within; +inf on the Euler engine (the seed paper's
    /// simulator has none). The bridge never commands an AV harder than this.
    double emergency_decel_mps2 = std::numeric_limits<double>::infinity();
};

/// The largest run seed: SUMO's --seed is an int. Every engine takes the same range, so that a seed
/// means the same run on both.
inline constexpr unsigned long long kMaxSeed = 2147483647ULL;

struct EngineOptions {
    double requested_dt_s = 1.0 / 30.0;
    unsigned long long seed = 0;  ///< in [0, kMaxSeed]
    std::string work_dir;                ///< scratch folder for generated files (SUMO networks)
    std::string fcd_output;              ///< SUMO FCD XML output path ("" = none)
    bool gui = false;                    ///< run in sumo-gui through libtraci
    std::string sumo_binary;             ///< override of "sumo"/"sumo-gui" (libtraci only)
    std::vector<std::string> extra_args; ///< passed through to SUMO
    /// SUMO's warnings and errors into this file (--error-log); "" = warnings off (--no-warnings).
    std::string error_log;
    /// speedMode of commanded vehicles (SUMO bit field; 32 = every check off, 24 = keep right of
    /// way and red lights, leave car following to the controller); -1 = the scenario's default.
    int speed_mode = -1;
    /// laneChangeMode of AVs (SUMO bit field; 1621 = SUMO's default lane changing).
    int lane_change_mode = 1621;
};

class Engine {
public:
    virtual ~Engine() = default;
    /// Builds the scenario; throws EngineError (engine failure) or InputError (the user's files).
    virtual void load(const ScenarioSpec& scenario) = 0;
    /// The true step length [s].
    virtual double dt_s() const = 0;
    /// Simulated time since the scenario's t = 0 [s].
    virtual double time_s() const = 0;
    /// Appends the vehicles that entered since the last call (those present at t = 0 on the first).
    virtual void take_departures(std::vector<Departure>& out) = 0;
    /// Appends the slots of the vehicles that left the network since the last call.
    virtual void take_arrivals(std::vector<std::size_t>& out) = 0;
    /// Replaces `present` by every vehicle in the network now, in slot order, with the fields
    /// `reads` asks for (the others: see RoadReads). Allocation-free once `present` has grown to
    /// the largest count.
    virtual void read_road(std::vector<RoadVehicle>& present, const RoadReads& reads) = 0;
    /// From now on the bridge sets this vehicle's speed (SUMO: speedMode, and for AVs
    /// laneChangeMode). `av` = an AV (its lane changes stay SUMO's unless the mode says otherwise).
    virtual void take_control(std::size_t slot, bool av) = 0;
    /// Speed [m/s] the vehicle will have after the next step (controlled vehicles only).
    virtual void command_speed(std::size_t slot, double speed_mps) = 0;
    /// Advances one tick; throws EngineError.
    virtual void step() = 0;
    /// Slots of followers that collided with their leader during the last step (appended).
    virtual void collisions(std::vector<std::size_t>& followers) = 0;
    /// True when no vehicle is in the network and none is due to depart (SUMO's
    /// getMinExpectedNumber() == 0); a generated single lane never empties.
    virtual bool network_empty() const { return false; }
    /// True when vehicles are still due to depart (SUMO: getMinExpectedNumber() counts more than
    /// the vehicles in the network); a generated scenario departs everything at t = 0.
    virtual bool departures_due() const { return false; }
    /// Number of lanes of the widest edge (1 for the single-lane scenarios).
    virtual int max_lanes() const { return 1; }
    virtual bool has_fuel_model() const = 0;
    virtual std::string name() const = 0;
    /// Engine version string for the manifest ("SUMO 1.15.0", "euler").
    virtual std::string version() const = 0;
    /// Files of the road the run used (SUMO: the .net.xml and route files), to keep beside the outputs.
    virtual std::vector<std::string> road_files() const { return {}; }
    virtual void close() {}
};

using EngineFactory = std::function<std::unique_ptr<Engine>(const EngineOptions&)>;

/// create(name, options) throws InputError("--engine: unknown engine 'x' (known: ...)").
class EngineRegistry : public Registry<EngineFactory> {
public:
    static EngineRegistry& instance();

private:
    EngineRegistry() : Registry("engine", "--engine: ") {}
};

struct EngineRegistrar {
    EngineRegistrar(const std::string& name, EngineFactory f) { EngineRegistry::instance().add(name, "", std::move(f)); }
};

}  // namespace l2d
