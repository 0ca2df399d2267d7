// Engine interface: something that advances a ScenarioSpec's vehicles in time.
//
// Per tick the co-simulation loop reads every vehicle's state (read_state), commands the speeds
// of the vehicles it controls (command_speed: the lead and the AVs; the speed holds over the
// next tick), then calls step(), which advances time by dt_s(). Humans are driven by the
// engine's own IDM. dt_s() is the engine's true step (SUMO: 0.033 s for a requested 1/30 s,
// because its clock has 1 ms resolution; Euler: exactly the requested step).
#pragma once

#include "bridge/scenario.h"

#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace l2d {

struct VehicleState {
    double position_m = 0.0;       ///< front bumper, odometer form (initial position + distance driven) [m]
    double speed_mps = 0.0;        ///< [m/s]
    double accel_mps2 = 0.0;       ///< realised over the last tick [m/s^2]
    double fuel_rate_mgps = 0.0;   ///< fuel rate [mg/s]; NaN where the engine has no emission model
};

struct EngineOptions {
    double requested_dt_s = 1.0 / 30.0;
    unsigned long long seed = 0;
    std::string work_dir;                ///< scratch folder for generated files (SUMO networks)
    std::string fcd_output;              ///< SUMO FCD XML output path ("" = none)
    bool gui = false;                    ///< run in sumo-gui through libtraci
    std::string sumo_binary;             ///< override of "sumo"/"sumo-gui" (libtraci only)
    std::vector<std::string> extra_args; ///< passed through to SUMO
};

class Engine {
public:
    virtual ~Engine() = default;
    /// Builds the scenario; throws EngineError (engine failure) or InputError.
    virtual void load(const ScenarioSpec& scenario) = 0;
    /// The true step length [s].
    virtual double dt_s() const = 0;
    /// Simulated time since the scenario's t = 0 [s].
    virtual double time_s() const = 0;
    /// Fills states[i] for vehicle i of the scenario (states.size() == scenario size).
    virtual void read_state(std::span<VehicleState> states) = 0;
    /// Speed [m/s] vehicle i will have after the next step (lead and AVs only).
    virtual void command_speed(std::size_t i, double speed_mps) = 0;
    /// Advances one tick; throws EngineError.
    virtual void step() = 0;
    /// Indices of followers that collided with their leader during the last step (appended).
    virtual void collisions(std::vector<std::size_t>& followers) = 0;
    /// True once a vehicle has left the road (SUMO removes a vehicle at the end of its route, e.g.
    /// an AV that drove on through its leader after a collision); the loop then ends the run.
    virtual bool vehicle_left_road() const { return false; }
    virtual bool has_fuel_model() const = 0;
    virtual std::string name() const = 0;
    /// Engine version string for the manifest ("SUMO 1.15.0", "euler").
    virtual std::string version() const = 0;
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
