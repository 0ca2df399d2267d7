#include "bridge/cosim.h"

#include "common/error.h"

#include <algorithm>
#include <cmath>

namespace l2d {

long long CoSimResult::total_collisions() const {
    long long total = 0;
    for (long long c : collisions) total += c;
    return total;
}

CoSimulation::CoSimulation(const ScenarioSpec& scenario, Engine& engine, const LeadProfile* lead,
                           std::vector<std::unique_ptr<CarFollowingController>> av_controllers, CoSimConfig config)
    : scenario_(scenario), engine_(engine), profile_(scenario.size(), nullptr), config_(config),
      controllers_(std::move(av_controllers)), rng_(config.seed) {
    for (std::size_t i = 0; i < scenario.size(); ++i) {
        if (scenario.vehicles[i].role == Role::Av) av_index_.push_back(i);
        if (scenario.vehicles[i].role == Role::Lead) {
            if (lead == nullptr)
                throw InputError("--lead-profile: scenario '" + scenario.name + "' has a lead vehicle but no lead profile");
            profile_[i] = lead;
        }
        if (scenario.vehicles[i].role == Role::Av && scenario.leader_index(i) < 0)
            throw InputError("--av: AV " + scenario.vehicles[i].id + " has no leader");
    }
    if (controllers_.size() != av_index_.size())
        throw InputError("internal: " + std::to_string(controllers_.size()) + " controllers for " +
                         std::to_string(av_index_.size()) + " AVs");
    for (std::size_t k = 0; k < av_index_.size(); ++k) {
        filters_.emplace_back(config_.filter_params);
        human_stand_ins_.emplace_back(scenario.vehicles[av_index_[k]].idm);
    }
    states_.resize(scenario.size());
    samples_.resize(scenario.size());
    collided_.reserve(scenario.size());
    in_collision_.assign(scenario.size(), 0);
}

void CoSimulation::replay(std::size_t index, const LeadProfile& profile) {
    if (index >= scenario_.size() || scenario_.vehicles[index].role != Role::Replay)
        throw InputError("--replay: vehicle " + std::to_string(index + 1) + " is not a replayed vehicle");
    profile_[index] = &profile;
}

void CoSimulation::load() {
    for (std::size_t i = 0; i < scenario_.size(); ++i)
        if (scenario_.vehicles[i].role == Role::Replay && profile_[i] == nullptr)
            throw InputError("--replay: no profile for " + scenario_.vehicles[i].id);
    engine_.load(scenario_);
    // Before the run: a controller that cannot run at this engine step says so now (exit 2).
    for (std::size_t k = 0; k < controllers_.size(); ++k) {
        try {
            controllers_[k]->check_step(engine_.dt_s());
        } catch (const std::exception& e) {
            throw InputError(std::string("--step-length: ") + e.what());
        }
    }
}

void CoSimulation::command_replayed(double t_next_s) {
    for (std::size_t i = 0; i < scenario_.size(); ++i)
        if (profile_[i] != nullptr) engine_.command_speed(i, profile_[i]->speed_mps(t_next_s));
}

void CoSimulation::command_avs(double t_s) {
    const bool active = t_s >= config_.av_activation_s;
    const double dt = engine_.dt_s();
    const double sigma = config_.sensor_noise_std;
    for (std::size_t k = 0; k < av_index_.size(); ++k) {
        const std::size_t i = av_index_[k];
        const VehicleSample& s = samples_[i];
        Observation obs{s.gap_m, s.state.speed_mps, s.leader_speed_mps};
        if (sigma > 0.0) {
            // Always three draws per AV per tick, in this order, so runs are reproducible.
            // Noise on the three sensed quantities: gap, relative speed dv = v_l - v, own speed.
            const double dv_mps = s.leader_speed_mps - s.state.speed_mps;
            obs.gap_m += sigma * noise_(rng_);
            const double measured_dv_mps = dv_mps + sigma * noise_(rng_);
            obs.speed_mps += sigma * noise_(rng_);
            obs.leader_speed_mps = obs.speed_mps + measured_dv_mps;
        }
        CarFollowingController& controller = active ? *controllers_[k] : human_stand_ins_[k];
        double a = controller.acceleration_mps2(obs, dt);
        if (config_.safety_filter) a = filters_[k].filter_mps2(obs, a, dt);
        engine_.command_speed(i, std::max(0.0, s.state.speed_mps + a * dt));
    }
}

CoSimResult CoSimulation::run(const std::vector<MetricsSink*>& sinks) {
    CoSimResult result;
    result.dt_s = engine_.dt_s();
    result.interventions.assign(scenario_.size(), 0);
    result.collisions.assign(scenario_.size(), 0);
    for (auto& c : controllers_) c->reset();
    for (auto& f : filters_) f.reset();
    const long long ticks = std::llround(scenario_.duration_s / result.dt_s);
    for (long long k = 0;; ++k) {
        const double t = engine_.time_s();
        engine_.read_state(states_);
        derive_samples(scenario_, states_, samples_);
        for (MetricsSink* sink : sinks) sink->record(t, samples_);
        if (k == ticks) break;
        command_replayed(t + result.dt_s);
        command_avs(t);
        engine_.step();
        if (engine_.vehicle_left_road()) {
            result.ended_early_s = t;
            result.ticks = k;
            break;
        }
        collided_.clear();
        engine_.collisions(collided_);
        for (std::size_t i : collided_) in_collision_[i] |= 2;  // bit 1: colliding now, bit 0: last tick
        for (std::size_t i = 0; i < in_collision_.size(); ++i) {
            const bool now = in_collision_[i] & 2, before = in_collision_[i] & 1;
            if (now && !before) ++result.collisions[i];
            in_collision_[i] = now ? 1 : 0;
        }
    }
    if (std::isnan(result.ended_early_s)) result.ticks = ticks;
    for (std::size_t k = 0; k < av_index_.size(); ++k) result.interventions[av_index_[k]] = filters_[k].interventions();
    return result;
}

}  // namespace l2d
