#include "bridge/cosim.h"

#include "bridge/lead_profile.h"
#include "common/error.h"
#include "common/format.h"
#include "common/signals.h"
#include "controller/kinematics.h"

#include <algorithm>
#include <cmath>

namespace l2d {

long long CoSimResult::total_collisions() const {
    long long total = 0;
    for (long long c : collisions) total += c;
    return total;
}

namespace {

/// An AV's filter: its braking assumed, and its hardest command, at most what the vehicle can do
/// (its vType's emergencyDecel, RoadVehicle::emergency_decel_mps2), which the bridge floors every
/// command at (a break-it review: an AV whose vType had emergencyDecel 0.01 m/s^2 kept the filter's
/// 6 m/s^2 gaps and drove into a stopped leader, gap -104 m). Unchanged for SUMO's default 9 m/s^2
/// and on the Euler engine (+inf).
SafetyFilterParams av_filter_params(SafetyFilterParams params, double emergency_decel_mps2) {
    params.av_decel_mps2 = std::min(params.av_decel_mps2, emergency_decel_mps2);
    params.max_decel_mps2 = std::min(params.max_decel_mps2, emergency_decel_mps2);
    return params;
}

}  // namespace

CoSimulation::CoSimulation(const ScenarioSpec& scenario, Engine& engine, AvControllerMaker make_controller,
                           CoSimConfig config)
    : scenario_(scenario), engine_(engine), make_controller_(std::move(make_controller)), config_(config),
      rng_(config.seed) {
    for (std::size_t i = 0; i < scenario.size(); ++i) {
        const VehicleSpec& v = scenario.vehicles[i];
        if ((v.role == Role::Lead || v.role == Role::Replay) && !v.profile)
            throw InputError(std::string(v.role == Role::Lead ? "--lead-profile" : "--replay") + ": scenario '" +
                             scenario.name + "' has no speed profile for " + v.id);
        if (v.role == Role::Av && scenario.leader_index(i) < 0)
            throw InputError("--av: AV " + v.id + " has no leader");
        if (v.role == Role::Av && !make_controller_) throw InputError("--av: AV " + v.id + " but no controller");
    }
    if (scenario.on_sumo_road() && scenario.av_rule.any() && !make_controller_)
        throw InputError("--controller: the AV rule picks AVs but no controller is given");
    table_.reserve(scenario.size());
}

void CoSimulation::load() {
    engine_.load(scenario_);
    // Before the run: a controller that cannot run at this engine step says so now (exit 2).
    if (make_controller_ && (scenario_.on_sumo_road() ? scenario_.av_rule.any() : true)) {
        const auto first_av = std::find_if(scenario_.vehicles.begin(), scenario_.vehicles.end(),
                                           [](const VehicleSpec& v) { return v.role == Role::Av; });
        if (scenario_.on_sumo_road() || first_av != scenario_.vehicles.end()) {
            const auto probe = make_controller_(scenario_.on_sumo_road() ? nullptr : &*first_av);
            try {
                probe->check_step(engine_.dt_s());
            } catch (const std::exception& e) {
                throw InputError(std::string("--step-length: ") + e.what());
            }
        }
    }
}

void CoSimulation::admit_departures(double t_s) {
    departures_.clear();
    engine_.take_departures(departures_);
    for (const Departure& d : departures_) {
        if (d.slot != table_.size()) throw InternalError("engine slot " + std::to_string(d.slot) + " out of order");
        VehicleInfo info{d.id, d.type, Role::Human, d.length_m, d.time_s, std::nullopt, d.vclass};
        const LeadProfile* profile = nullptr;
        if (scenario_.on_sumo_road()) {
            if (scenario_.av_rule.selects(d.id, d.type, d.vclass)) info.role = Role::Av;
        } else {
            if (d.slot >= scenario_.size()) throw InternalError("engine reported a vehicle the scenario does not have");
            const VehicleSpec& v = scenario_.vehicles[d.slot];
            info.role = v.role;
            profile = v.profile.get();
        }
        table_.push_back(std::move(info));
        profile_.push_back(profile);
        if (profile != nullptr) {
            replayed_.push_back(d.slot);
            engine_.take_control(d.slot, false);
        }
        av_of_slot_.push_back(-1);
        interventions_.push_back(0);
        collisions_.push_back(0);
        in_collision_.push_back(0);
        position_of_slot_.push_back(-1);
        if (table_.back().role == Role::Av) {
            const VehicleSpec* spec = scenario_.on_sumo_road() ? nullptr : &scenario_.vehicles[d.slot];
            const IdmParams human = spec ? spec->idm : IdmParams{};
            av_of_slot_.back() = static_cast<long long>(avs_.size());
            avs_.push_back(Av{d.slot, make_controller_(spec), IdmController(human), SafetyFilter(av_filter_params(config_.filter_params, d.emergency_decel_mps2))});
            avs_.back().emergency_decel_mps2 = d.emergency_decel_mps2;
            // A generated scenario's AV is commanded from t = 0 (as a human stand-in until activation);
            // a SUMO road's AV stays SUMO's until activation.
            if (!scenario_.on_sumo_road() || t_s >= config_.av_activation_s) {
                engine_.take_control(d.slot, true);
                avs_.back().controlled = true;
            }
        }
    }
    arrivals_.clear();
    engine_.take_arrivals(arrivals_);
    for (std::size_t slot : arrivals_) table_.at(slot).arrive_s = t_s;
}

void CoSimulation::command_replayed(double t_next_s) {
    for (std::size_t slot : replayed_)
        if (position_of_slot_[slot] >= 0) engine_.command_speed(slot, profile_[slot]->speed_mps(t_next_s));
}

namespace {

/// The bound on an AV's command [m/s^2] while it lets in a vehicle that must come into its lane
/// ahead of it (RoadVehicle::merge_gap_m, speed v [m/s]): the AV falls back behind it as behind a
/// leader, by the IDM's interaction term with its human row, a_max (1 - (s*/s)^2), s* at least the
/// engine's secure gap + kLetInSecureMargin_m (the IDM's own s* settled the AV just inside it, and
/// the merger stayed blocked), but never harder than kLetInMaxBraking_mps2 (SUMO's drivers slow
/// down for it within their decel; the IDM term toward a vehicle not yet in the lane asked for up
/// to 9 m/s^2).
double let_in_bound_mps2(const IdmParams& human, const RoadVehicle& road, double v) {
    double ratio2 = idm_interaction_ratio2(human, road.merge_gap_m, v, road.merge_speed_mps);
    if (std::isfinite(road.merge_secure_gap_m)) {
        const double need = (road.merge_secure_gap_m + kLetInSecureMargin_m) / std::max(road.merge_gap_m, kIdmMinGapM);
        ratio2 = std::max(ratio2, need * need);
    }
    return std::max(-kLetInMaxBraking_mps2, human.a_max_mps2 * (1.0 - ratio2));
}

/// The bound [m/s^2] on an AV's command (speed v [m/s], tick dt [s]) toward the speed limit ahead
/// (RoadVehicle::limit_gap_m, limit_speed_mps), or the next scheduled stop (scheduled_stop_m) as a
/// limit of 0 m/s at the point the front must reach (the IDM stays s0 short of its leader and may
/// overshoot by up to s0: a stop's range can be 0.2 m): the speed after this tick stays within the
/// envelope sqrt(v_lim^2 + 2 b d') from which braking at b (the AV's human row) meets the limit
/// where it starts (d' the distance left after the tick). An AV already above the envelope (a
/// variable speed sign lowered the limit ahead) brakes no harder than the constant deceleration
/// that meets the limit where it starts: a break-it review's AV, 125 m before a sign that had just
/// dropped from 25 to 8 m/s, got -9 m/s^2 for two ticks where 1.9 m/s^2 does. Floored at
/// -kStopMaxDecel_mps2.
double envelope_bound_mps2(const IdmParams& human, double v, double dt, double limit_mps, double gap_m) {
    const double d_next_m = std::max(0.0, gap_m - v * dt);
    const double envelope_mps = std::sqrt(limit_mps * limit_mps + 2.0 * human.b_mps2 * d_next_m);
    double bound_mps2 = (envelope_mps - v) / dt;
    if (bound_mps2 < 0.0 && limit_mps > 0.0 && v > limit_mps && gap_m > 0.0)  // not a stop (limit 0)
        bound_mps2 = std::max(bound_mps2, -(v * v - limit_mps * limit_mps) / (2.0 * gap_m));
    return std::max(-kStopMaxDecel_mps2, bound_mps2);
}

}  // namespace

void CoSimulation::command_avs(double t_s) {
    const bool active = t_s >= config_.av_activation_s;
    const double dt = engine_.dt_s();
    const double sigma = config_.sensor_noise_std;
    for (Av& av : avs_) {
        const long long at = position_of_slot_[av.slot];
        if (at < 0) continue;  // not (or no longer) in the network
        if (!av.controlled) {
            if (!active) continue;
            engine_.take_control(av.slot, true);
            av.controlled = true;
        }
        const VehicleSample& s = samples_[static_cast<std::size_t>(at)];
        if (av.leader_slot != -2 && s.leader_slot != av.leader_slot) {
            ++leader_changes_;
            av.controller->leader_changed();
        }
        av.leader_slot = s.leader_slot;
        // No leader within the look-ahead: a free road (gap kLeaderLookahead_m, leader at own speed).
        // The gap is the engine's own (the sample's may be put at 0 for the outputs, derive_samples).
        const RoadVehicle& road = road_[static_cast<std::size_t>(at)];
        Observation obs{s.gap_m ? road.gap_m : kLeaderLookahead_m, s.state.speed_mps,
                        s.leader_speed_mps.value_or(s.state.speed_mps)};
        if (sigma > 0.0) {
            // Always three draws per AV per tick, in this order, so runs are reproducible.
            // Noise on the three sensed quantities: gap, relative speed dv = v_l - v, own speed.
            const double dv_mps = obs.leader_speed_mps - obs.speed_mps;
            obs.gap_m += sigma * noise_(rng_);
            const double measured_dv_mps = dv_mps + sigma * noise_(rng_);
            obs.speed_mps += sigma * noise_(rng_);
            obs.leader_speed_mps = obs.speed_mps + measured_dv_mps;
        }
        CarFollowingController& controller = active ? *av.controller : av.human_stand_in;
        double a = controller.acceleration_mps2(obs, dt);
        if (!std::isfinite(a))  // never a silent stop: max(0, v + NaN dt) would park the AV
            throw InternalError("controller '" + controller.name() + "' of AV " + table_[av.slot].id +
                                " returned a non-finite acceleration at t = " + format_number(t_s) +
                                " s (observation: gap " + format_number(obs.gap_m) + " m, speed " +
                                format_number(obs.speed_mps) + " m/s, leader " + format_number(obs.leader_speed_mps) +
                                " m/s)");
        if (config_.safety_filter) a = av.filter.filter_mps2(obs, a, dt);
        // A red light or the end of a lane it must leave (RoadVehicle::stop_gap_m): the AV also
        // approaches it as a standing leader, by the IDM's interaction term with its human row
        // (stateless: the controller keeps seeing the vehicle ahead), floored at kStopMaxDecel_mps2.
        const IdmParams& human = av.human_stand_in.params();
        const double v = s.state.speed_mps;
        // Never harder than the constant deceleration that stops the front kStopLineMargin_m short
        // of the line: near the line the IDM's term asks for far more (a QA arterial's AVs braked at
        // 9 m/s^2 for four ticks at a yellow light 21 m ahead at 13.9 m/s, where 4.8 stops them).
        if (std::isfinite(road.stop_gap_m)) {
            const double to_line_m = std::max(road.stop_gap_m - kStopLineMargin_m, kStopLineMargin_m / 10.0);
            const double stops_at_line_mps2 = -v * v / (2.0 * to_line_m);
            a = std::min(a, std::max(-kStopMaxDecel_mps2, std::max(stops_at_line_mps2,
                                                                   idm_interaction_acceleration_mps2(human, road.stop_gap_m, v, 0.0))));
        }
        // The speed limit ahead and the next scheduled stop (envelope_bound_mps2).
        if (std::isfinite(road.limit_gap_m)) a = std::min(a, envelope_bound_mps2(human, v, dt, road.limit_speed_mps, road.limit_gap_m));
        if (std::isfinite(road.merge_gap_m)) a = std::min(a, let_in_bound_mps2(human, road, v));
        if (std::isfinite(road.scheduled_stop_m)) a = std::min(a, envelope_bound_mps2(human, v, dt, 0.0, road.scheduled_stop_m));
        // No vehicle brakes harder than it can: an IDM AV 0.18 m behind a car that had drifted into
        // its lane (sublane) asked for -24,000 m/s^2 and was stopped from 22.7 m/s in one tick,
        // into the path of the human behind it.
        a = std::max(a, -av.emergency_decel_mps2);
        engine_.command_speed(av.slot, semi_implicit_speed_mps(s.state.speed_mps, a, dt));
    }
}

void CoSimulation::count_collision_onsets() {
    // in_collision_: 0 clear, 1 colliding at the last tick, 2 colliding now (being updated).
    for (std::size_t i : collided_) {
        if (in_collision_[i] == 0) ++collisions_[i];
        in_collision_[i] = 2;
    }
    for (std::size_t i : colliding_)
        if (in_collision_[i] == 1) in_collision_[i] = 0;
    colliding_.clear();
    for (std::size_t i : collided_)
        if (in_collision_[i] == 2) {
            in_collision_[i] = 1;
            colliding_.push_back(i);
        }
}

void CoSimulation::open_metrics_window(double t_s) {
    // An AV departing later starts at 0; one that left before keeps its count and has no figures.
    if (window_open_ || !in_metrics_window(t_s, config_.metrics_from_s)) return;
    for (Av& av : avs_) av.interventions_before_window = av.filter.interventions();
    window_open_ = true;
}

CoSimResult CoSimulation::run(const std::vector<MetricsSink*>& sinks) {
    CoSimResult result;
    result.dt_s = engine_.dt_s();
    const bool until_empty = scenario_.on_sumo_road() && !(scenario_.duration_s > 0.0);
    const long long ticks = until_empty ? -1 : std::llround(scenario_.duration_s / result.dt_s);
    long long k = 0;
    for (;; ++k) {
        throw_if_interrupted();  // SIGINT/SIGTERM/SIGHUP inside an InterruptScope (run()): unwind cleanly
        const double t = engine_.time_s();
        admit_departures(t);
        for (const RoadVehicle& r : road_) position_of_slot_[r.slot] = -1;
        RoadReads reads = RoadReads::none();
        for (const MetricsSink* sink : sinks) reads |= sink->reads_at(t);
        engine_.read_road(road_, reads);
        for (std::size_t i = 0; i < road_.size(); ++i) position_of_slot_[road_[i].slot] = static_cast<long long>(i);
        derive_samples(road_, position_of_slot_, samples_);
        for (MetricsSink* sink : sinks) sink->record(t, samples_);
        open_metrics_window(t);  // before command_avs: this tick's interventions are in the window
        if (k == ticks) break;
        if (until_empty && k > 0 && engine_.network_empty()) {
            result.emptied_s = t;
            break;
        }
        command_replayed(t + result.dt_s);
        command_avs(t);
        engine_.step();
        collided_.clear();
        engine_.collisions(collided_);
        count_collision_onsets();
    }
    result.ticks = k;
    result.window_interventions.assign(interventions_.size(), 0);
    for (const Av& av : avs_) {
        interventions_[av.slot] = av.filter.interventions();
        if (window_open_) result.window_interventions[av.slot] = interventions_[av.slot] - av.interventions_before_window;
    }
    result.interventions = interventions_;
    result.collisions = collisions_;
    result.leader_changes = leader_changes_;
    return result;
}

}  // namespace l2d
