// EulerEngine: the seed paper's own simulator, for the generated single lane (platoon, ring).
// Every tick of exactly dt = requested_dt_s (1/30 s by default), in this order:
//   humans:    a_i = IDM(s_i, v_i, v_{i-1}) from the state at t
//   speeds:    v_i += a_i dt (clipped at 0; commanded vehicles take their commanded speed)
//   positions: x_i += v_i dt with the new speeds, i.e. s_i += (v_{i-1} - v_i) dt
// which is the paper's "v += a dt; s += (v_{i-1} - v_i) dt". The ring closes by wrap-around.
// The road: every vehicle departs at t = 0 (slot i = vehicle i of the scenario) and none
// arrives; vehicle i's leader is i - 1 (the ring's first follows the last), the gap is the
// front-position difference minus the leader's length. A collision is a gap below 0 after the
// step. No fuel model (fuel is reported as NaN). load() refuses, with one line, what it cannot
// simulate: a SUMO road (a sumocfg or a generated SUMO network) and more than one lane.
#pragma once

#include "engine.h"

#include <vector>

namespace l2d {

class EulerEngine final : public Engine {
public:
    explicit EulerEngine(const EngineOptions& options);
    void load(const ScenarioSpec& scenario) override;
    double dt_s() const override { return dt_s_; }
    double time_s() const override { return static_cast<double>(ticks_) * dt_s_; }
    void take_departures(std::vector<Departure>& out) override;
    void take_arrivals(std::vector<std::size_t>&) override {}
    void read_road(std::vector<RoadVehicle>& present, const RoadReads& reads) override;
    void take_control(std::size_t slot, bool av) override;
    void command_speed(std::size_t slot, double speed_mps) override;
    void step() override;
    void collisions(std::vector<std::size_t>& followers) override;
    bool has_fuel_model() const override { return false; }
    std::string name() const override { return "euler"; }
    std::string version() const override { return "euler (built-in forward Euler)"; }

private:
    ScenarioSpec scenario_;
    double dt_s_;
    long long ticks_ = 0;
    bool departed_ = false;
    std::vector<double> position_m_, speed_mps_, accel_mps2_, command_mps_;
    std::vector<char> commanded_;
    std::vector<std::size_t> collided_;
};

}  // namespace l2d
