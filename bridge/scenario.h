// A scenario is the geometry and the initial state of one single-lane road with its vehicles,
// in the engine-neutral form both engines load. Vehicles are ordered front to back: the leader
// of vehicle i is i-1; on a ring the leader of vehicle 0 is the last vehicle.
// Positions are front-bumper positions [m] along the road (the ring's arc length in [0, L)).
#pragma once

#include "common/registry.h"
#include "controller/idm.h"

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace l2d {

class LeadProfile;

/// Lead: the platoon's front vehicle, replays the lead profile. Replay: a follower that replays a
/// measured speed profile of its own (e.g. a recorded human in the AV's place). Av: driven by the
/// AV controller. Human: the engine's IDM.
enum class Role { Lead, Av, Human, Replay };
const char* role_name(Role role);

struct VehicleSpec {
    std::string id;             ///< "v1" (front) ... "vN"
    Role role = Role::Human;
    double position_m = 0.0;    ///< front bumper at t = 0 [m]
    double speed_mps = 0.0;     ///< speed at t = 0 [m/s]
    double length_m = 5.0;      ///< vehicle length [m]
    IdmParams idm;              ///< human driver model (used for role Human only)
};

struct ScenarioSpec {
    std::string name;              ///< "platoon", "ring"
    bool closed = false;           ///< ring road: the first vehicle follows the last one
    double road_length_m = 0.0;    ///< lane length [m]; the ring's circumference when closed
    double duration_s = 0.0;       ///< simulated time [s]
    std::vector<VehicleSpec> vehicles;

    std::size_t size() const { return vehicles.size(); }
    /// Index of i's leader, or -1 when it has none (the lead of an open platoon).
    int leader_index(std::size_t i) const;
    /// Bumper-to-bumper gap [m] of follower i from front positions (odometer form: positions
    /// may exceed the ring length; `wrap` adds one circumference for the ring's first vehicle).
    double gap_m(std::size_t i, double follower_position_m, double leader_position_m) const;
};

/// What a user can choose about a scenario (the `run` options that shape the road and traffic).
struct ScenarioOptions {
    int vehicles = 0;                        ///< 0 = the scenario's default
    double ring_length_m = 0.0;              ///< 0 = the scenario's default
    std::vector<int> av_positions;           ///< 1-based positions (v1 = front)
    bool av_positions_given = false;         ///< false = the scenario's default AV position
    double duration_s = 0.0;                 ///< 0 = the scenario's default
    double initial_gap_m = 0.0;              ///< 0 = each follower's IDM equilibrium gap
    IdmParams default_idm;                   ///< humans without their own entry
    std::map<std::string, IdmParams> idm_by_vehicle;  ///< per-vehicle IDM ("v3" -> params)
    const LeadProfile* lead_profile = nullptr;         ///< open-road scenarios replay it
    std::vector<int> replay_positions;       ///< platoon: 1-based positions that replay a profile of their own
    double perturbation_m = 0.0;             ///< ring: initial positions moved by uniform(-p, p) [m], seeded
    unsigned long long seed = 0;             ///< seeds the perturbation
};

using ScenarioFactory = std::function<ScenarioSpec(const ScenarioOptions&)>;

/// A registered scenario: its factory and whether it replays a lead profile (so the CLI loads one).
struct ScenarioKind {
    bool uses_lead_profile = false;
    ScenarioFactory make;
    ScenarioSpec operator()(const ScenarioOptions& options) const { return make(options); }
};

/// Name-to-factory registry of scenarios; each scenario file registers itself. create(name,
/// options) throws InputError naming the option for an unknown scenario or invalid options.
class ScenarioRegistry : public Registry<ScenarioKind> {
public:
    static ScenarioRegistry& instance();
    /// True when the scenario replays a lead profile (so the CLI loads one).
    bool uses_lead_profile(const std::string& name) const {
        return contains(name) && at(name).factory.uses_lead_profile;
    }

private:
    ScenarioRegistry() : Registry("scenario", "--scenario: ") {}
};

struct ScenarioRegistrar {
    ScenarioRegistrar(const std::string& name, const std::string& summary, bool uses_lead_profile,
                      ScenarioFactory f) {
        ScenarioRegistry::instance().add(name, summary, ScenarioKind{uses_lead_profile, std::move(f)});
    }
};

/// IDM parameters file read by `run --idm-params`: CSV with header
/// `vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta`; `vehicle` is a platoon id (v3) or `*`
/// for every human without its own row; '#' lines are comments. Throws InputError.
void load_idm_params_file(const std::string& path, ScenarioOptions& options);

}  // namespace l2d
