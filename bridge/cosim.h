// The co-simulation loop, the same for every engine. Per tick k (t = k dt, dt = engine.dt_s()):
//   1. read every vehicle's state from the engine, derive gaps etc., hand the samples to the sinks;
//   2. lead (role Lead) and replayed vehicles (role Replay): command their profile's speed at t + dt;
//   3. each AV (from av_activation_s on; before that it drives as an IDM human): measure gap,
//      relative speed and own speed, each + seeded Gaussian sensor noise, ask its
//      controller for a [m/s^2], lower it through the safety filter (when on), command
//      v = max(0, v_true + a dt);
//   4. engine.step(); collisions reported by the engine are counted once per onset per follower.
// The loop allocates nothing per tick once running.
#pragma once

#include "bridge/engine.h"
#include "bridge/lead_profile.h"
#include "bridge/metrics.h"
#include "bridge/scenario.h"
#include "controller/car_following.h"
#include "controller/idm.h"
#include "controller/safety_filter.h"

#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace l2d {

struct CoSimConfig {
    bool safety_filter = true;
    SafetyFilterParams filter_params;
    double sensor_noise_std = 0.0;  ///< std of measured gap [m], relative speed and own speed [m/s]
    unsigned long long seed = 0;
    /// Before this time [s] every AV drives as an IDM human with its vehicle's parameters (lets a
    /// ring form its waves first, as in the field tests); 0 = the AV controller from the start.
    double av_activation_s = 0.0;
};

struct CoSimResult {
    long long ticks = 0;
    /// The run ended early because a vehicle left the road (only after a collision): the time [s]
    /// of the last complete tick; NaN when the run went to its end.
    double ended_early_s = std::numeric_limits<double>::quiet_NaN();
    double dt_s = 0.0;
    std::vector<long long> interventions;  ///< per vehicle (AVs only non-zero)
    std::vector<long long> collisions;     ///< per vehicle, as the follower
    long long total_collisions() const;
};

class CoSimulation {
public:
    /// One controller per AV of the scenario, in order of position (front first).
    CoSimulation(const ScenarioSpec& scenario, Engine& engine, const LeadProfile* lead,
                 std::vector<std::unique_ptr<CarFollowingController>> av_controllers, CoSimConfig config);
    /// Vehicle `index` (role Replay) replays `profile`'s speed; call before run().
    void replay(std::size_t index, const LeadProfile& profile);
    /// Loads the scenario into the engine (throws EngineError / InputError).
    void load();
    /// Runs to the scenario's duration, feeding every sink each tick.
    CoSimResult run(const std::vector<MetricsSink*>& sinks);

private:
    void command_replayed(double t_next_s);
    void command_avs(double t_s);

    const ScenarioSpec& scenario_;
    Engine& engine_;
    std::vector<const LeadProfile*> profile_;  // per vehicle: what Lead/Replay vehicles replay
    CoSimConfig config_;
    std::vector<std::size_t> av_index_;
    std::vector<std::unique_ptr<CarFollowingController>> controllers_;
    std::vector<IdmController> human_stand_ins_;  // the AVs' driving before activation
    std::vector<SafetyFilter> filters_;
    std::vector<VehicleState> states_;
    std::vector<VehicleSample> samples_;
    std::vector<std::size_t> collided_;
    std::vector<char> in_collision_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace l2d
