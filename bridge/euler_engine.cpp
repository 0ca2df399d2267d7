#include "bridge/euler_engine.h"

#include "common/error.h"
#include "controller/kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace l2d {

EulerEngine::EulerEngine(const EngineOptions& options) : dt_s_(options.requested_dt_s) {
    if (!(dt_s_ > 0.0) || !std::isfinite(dt_s_)) throw InputError("--step-length: must be a positive number of seconds");
}

void EulerEngine::load(const ScenarioSpec& scenario) {
    if (scenario.on_sumo_road())
        throw InputError("--engine euler: scenario '" + scenario.name +
                         "' is a SUMO road (network and routes); the Euler engine simulates only the generated single "
                         "lane (platoon, ring): use --engine sumo");
    if (scenario.lanes != 1)
        throw InputError("--engine euler: scenario '" + scenario.name + "' has " + std::to_string(scenario.lanes) +
                         " lanes; the Euler engine simulates one lane: use --engine sumo");
    scenario_ = scenario;
    departed_ = false;
    const std::size_t n = scenario.size();
    position_m_.resize(n);
    speed_mps_.resize(n);
    accel_mps2_.assign(n, 0.0);
    command_mps_.assign(n, 0.0);
    commanded_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        position_m_[i] = scenario.vehicles[i].position_m;
        speed_mps_[i] = scenario.vehicles[i].speed_mps;
    }
    ticks_ = 0;
    collided_.clear();
}

void EulerEngine::take_departures(std::vector<Departure>& out) {
    if (departed_) return;
    departed_ = true;
    for (std::size_t i = 0; i < scenario_.size(); ++i)
        out.push_back(Departure{i, scenario_.vehicles[i].id, "", "", scenario_.vehicles[i].length_m, 0.0});
}

void EulerEngine::read_road(std::vector<RoadVehicle>& present, const RoadReads&) {  // its state is at hand: all of it
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::size_t n = scenario_.size();
    present.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        RoadVehicle& r = present[i];
        r.slot = i;
        r.state = VehicleState{position_m_[i], speed_mps_[i], accel_mps2_[i], std::nullopt};
        r.lane = 0;
        const int leader = scenario_.leader_index(i);
        r.leader_slot = leader;
        r.gap_m = leader < 0 ? nan : scenario_.gap_m(i, position_m_[i], position_m_[static_cast<std::size_t>(leader)]);
    }
}

void EulerEngine::take_control(std::size_t slot, bool) {
    // A commanded vehicle holds its speed until its first command.
    commanded_.at(slot) = 1;
    command_mps_[slot] = speed_mps_[slot];
}

void EulerEngine::command_speed(std::size_t i, double speed_mps) { command_mps_.at(i) = speed_mps; }

void EulerEngine::step() {
    const std::size_t n = scenario_.size();
    // All accelerations from the state at t, then all speeds, then all positions.
    for (std::size_t i = 0; i < n; ++i) {
        if (commanded_[i]) {
            accel_mps2_[i] = (command_mps_[i] - speed_mps_[i]) / dt_s_;
            continue;
        }
        const int leader = scenario_.leader_index(i);
        if (leader < 0) {
            accel_mps2_[i] = idm_acceleration_mps2(scenario_.vehicles[i].idm, 1e9, speed_mps_[i], speed_mps_[i]);
            continue;
        }
        const std::size_t l = static_cast<std::size_t>(leader);
        const double gap = scenario_.gap_m(i, position_m_[i], position_m_[l]);
        accel_mps2_[i] = idm_acceleration_mps2(scenario_.vehicles[i].idm, gap, speed_mps_[i], speed_mps_[l]);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const double v_new = commanded_[i] ? command_mps_[i] : semi_implicit_speed_mps(speed_mps_[i], accel_mps2_[i], dt_s_);
        accel_mps2_[i] = (v_new - speed_mps_[i]) / dt_s_;  // realised, after the clip at 0
        speed_mps_[i] = v_new;
    }
    for (std::size_t i = 0; i < n; ++i) position_m_[i] += speed_mps_[i] * dt_s_;
    collided_.clear();
    for (std::size_t i = 0; i < n; ++i) {
        const int leader = scenario_.leader_index(i);
        if (leader >= 0 && scenario_.gap_m(i, position_m_[i], position_m_[static_cast<std::size_t>(leader)]) < 0.0)
            collided_.push_back(i);
    }
    ++ticks_;
}

void EulerEngine::collisions(std::vector<std::size_t>& followers) {
    followers.insert(followers.end(), collided_.begin(), collided_.end());
}

namespace {
const EngineRegistrar registrar("euler", [](const EngineOptions& o) { return std::make_unique<EulerEngine>(o); });
}

}  // namespace l2d
