// A scenario is a source of road and traffic, in the form the engines load. Three kinds:
//  - a generated single-lane road with its vehicles (platoon, ring): `vehicles` lists them front
//    to back with their initial state; both engines load it (Euler from its own geometry, where
//    the leader of vehicle i is i-1 and on a ring the leader of vehicle 0 is the last vehicle);
//  - a generated SUMO road with inflows (freeway, ring2): `sumo` holds its plain-XML network
//    sources and routes (SUMO engines only); vehicles depart during the run;
//  - a user's SUMO configuration (`sumo.sumocfg`), run unchanged (SUMO engines only).
// In the last two the AVs are picked among the departing vehicles by `av_rule`.
// Positions are front-bumper positions [m] along the road (the ring's arc length in [0, L)).
#pragma once

#include "../common/registry.h"
#include "../controller/idm.h"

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

/// Length [m] of every vehicle of the generated scenarios (platoon, ring), and the default elsewhere.
inline constexpr double kVehicleLength_m = 5.0;

struct VehicleSpec {
    std::string id;             ///< "v1" (front) ... "vN"
    Role role = Role::Human;
    double position_m = 0.0;    ///< front bumper at t = 0 [m]
    double speed_mps = 0.0;     ///< speed at t = 0 [m/s]
    double length_m = kVehicleLength_m;  ///< vehicle length [m]
    /// Human driver model: of a Human; of an AV, its driving before CoSimConfig::av_activation_s
    /// and the parameters of the `idm` controller (the human-IDM AV, bridge/run.h).
    IdmParams idm;
    /// Speed profile a Lead or Replay vehicle replays (shared: one profile may drive several).
    std::shared_ptr<const LeadProfile> profile;
};

/// Whether a --penetration draw without --av-type may make a vehicle of SUMO vClass `vclass` an
/// AV: the motor vehicles that keep to a lane (passenger, taxi, bus, coach, delivery, truck,
/// trailer, evehicle, hov, private, custom1, custom2; "" on the Euler engine). Not drawn:
/// emergency, authority, army and vip vehicles (their drivers take rights others do not, such as
/// blue lights at red signals; a break-it review's penetration made an emergency car an AV),
/// two-wheelers (bicycle, moped, motorcycle: they share and filter between lanes under sublane,
/// which no controller here models), and rail, tram, ship, pedestrian and "ignoring".
/// --av-type and --av-ids still make any vehicle an AV.
bool drawable_vclass(const std::string& vclass);

/// Which departing vehicles of a SUMO road are AVs: those named in `ids`, and those of vType
/// `vtype` (every one, or with a penetration the share `penetration` of them: "5 % of the cars" in
/// a scenario with trucks, buses and bicycles), or without a vtype the share `penetration` of the
/// vehicles whose vClass is drawable (drawable_vclass).
struct AvRule {
    std::string vtype;                 ///< --av-type ("" = none)
    std::vector<std::string> ids;      ///< --av-ids
    double penetration = 0.0;          ///< --penetration, share in [0, 1] (of vtype's vehicles when set)
    unsigned long long seed = 0;       ///< the run's seed
    /// `type` = the vehicle's vType id, `vclass` = its SUMO vClass.
    bool selects(const std::string& id, const std::string& type, const std::string& vclass) const;
    /// Whether a vehicle of this vType and vClass is among those the penetration draws from.
    bool draws_among(const std::string& type, const std::string& vclass) const {
        return vtype.empty() ? drawable_vclass(vclass) : type == vtype;
    }
    bool any() const { return !vtype.empty() || !ids.empty() || penetration > 0.0; }
};
/// The seeded uniform draw u(seed, id) in [0, 1) of AvRule.
double av_draw(unsigned long long seed, const std::string& id);

/// A road given as SUMO files. Either `sumocfg` (a user's configuration, run unchanged) or
/// generated plain-XML sources `nodes_xml`, `edges_xml`, `routes_xml` (netconvert builds the network).
struct SumoRoad {
    std::string sumocfg;               ///< the user's .sumocfg (absolute path)
    std::vector<std::string> sumocfg_files;  ///< the files it names: network, routes, additional (absolute)
    std::size_t sumocfg_route_count = 0;     ///< how many of them, after the network, are route files
    /// The other files SUMO reads for it (absolute): what its route and additional files include
    /// (included_files) and its other input options (SumoConfig::other_input_files). Summed in the
    /// run's inputs.sum, so that a resumed sweep reruns a point when one of them changed.
    std::vector<std::string> sumocfg_other_inputs;
    double begin_s = 0.0;              ///< the user's .sumocfg's begin [s] (SUMO starts there; 0 if absent)
    std::vector<std::string> sumocfg_outputs;  ///< the output options it sets (SumoConfig::outputs)
    std::string nodes_xml, edges_xml, routes_xml;  ///< generated sources (text)
    std::string connections_xml;       ///< optional lane-to-lane connections (text)
    /// netconvert builds junction-internal lanes (a merge needs them; the ring's joints must not have
    /// them: SUMO 1.15's LC2013 asserts on a lane change next to an internal ring lane).
    bool internal_links = true;
    /// Odometer offset [m] per first edge of a route: position_m = offset + depart position +
    /// distance driven (e.g. an on-ramp's vehicles in the freeway's mainline coordinate); 0 if absent.
    std::map<std::string, double> edge_offset_m;
    /// A generated road's (freeway, ring2) --idm-params '*' row: the parameters its "human" vType
    /// was built from (bridge/flow_scenarios.cpp), with which the `idm` controller of its AVs drives
    /// too (the human-IDM AV, bridge/run.h). Empty without a '*' row and for a user's sumocfg.
    std::optional<IdmParams> human_idm;
    bool empty() const { return sumocfg.empty() && edges_xml.empty(); }
};

struct ScenarioSpec {
    std::string name;              ///< "platoon", "ring"
    bool closed = false;           ///< ring road: the first vehicle follows the last one
    double road_length_m = 0.0;    ///< lane length [m]; the ring's circumference when closed
    double duration_s = 0.0;       ///< simulated time [s]; 0 with a SumoRoad = until the network is empty
    int lanes = 1;                 ///< lanes of the widest edge
    std::vector<VehicleSpec> vehicles;  ///< generated single-lane scenarios (empty for a SumoRoad)
    SumoRoad sumo;                 ///< a road of SUMO files (SUMO engines only)
    AvRule av_rule;                ///< picks the AVs of a SumoRoad
    /// Default speedMode of commanded vehicles (SUMO): 32 (every check off) on the generated single
    /// lane, 24 (keep right of way and red lights) on SUMO roads.
    int speed_mode = 32;

    std::size_t size() const { return vehicles.size(); }
    bool on_sumo_road() const { return !sumo.empty(); }
    /// Index of i's leader in the generated single lane, or -1 when it has none (the lead of an
    /// open platoon). The Euler engine's geometry; SUMO asks SUMO.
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
    /// "FILE:LINE" of the --idm-params '*' row that set default_idm; "" when none was given. Only
    /// with one do the SUMO roads (freeway, ring2) give their "human" vType default_idm's values
    /// (and set SumoRoad::human_idm to them).
    std::string default_idm_source;
    std::map<std::string, IdmParams> idm_by_vehicle;  ///< per-vehicle IDM ("v3" -> params)
    /// A population of drivers (--idm-params rows d1..dN, e.g. one calibrated IDM per I-24 session):
    /// in the platoon and ring scenarios the k-th human from the front (k = 0, 1, ...; AVs, the
    /// lead and replayed vehicles not counted) drives with driver_idm[k mod N], unless it has a
    /// row of its own (idm_by_vehicle; such a human still counts in k). Empty: every human without a
    /// row drives with default_idm. The ring still starts everyone at default_idm's equilibrium
    /// speed for its spacing, so humans of other drivers begin slightly off their own equilibrium.
    std::vector<IdmParams> driver_idm;
    std::string driver_idm_source;  ///< "FILE:LINE" of the d1 row; "" when the file has no driver rows
    std::shared_ptr<const LeadProfile> lead_profile;   ///< open-road scenarios replay it
    std::vector<int> replay_positions;       ///< platoon: 1-based positions that replay a profile of their own
    std::vector<std::shared_ptr<const LeadProfile>> replay_profiles;  ///< the profile of each replay position
    AvRule av_rule;                          ///< SUMO roads: which departing vehicles are AVs
    double demand_vph = 0.0;                 ///< flow scenarios: mainline demand [veh/h] (0 = default)
    int lanes = 0;                           ///< flow scenarios: lanes (0 = default)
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

/// The limits of a run's options, for the library and every command that passes values on to runs
/// (run, reproduce, sweep, the benchmarks check them up front with the same numbers).
inline constexpr double kMaxDuration_s = 1e6;    ///< --duration, --av-start, ... [s]
inline constexpr double kMaxRingLength_m = 1e5;  ///< --ring-length, ring-benchmark --rings [m]
inline constexpr double kMaxVehicles = 100000;   ///< --vehicles, platoon-benchmark --sizes

/// The upper end of a numeric option's documented range: throws InputError("<option>: <value>
/// <unit> is above the limit of <limit> <unit>") when value > limit (exit 2 before anything runs).
void check_at_most(double value, double limit, const std::string& option, const std::string& unit);

/// What `run` refuses of the scenario options, for a library caller too (a break-it review of the
/// library: duration_s NaN or -5 ran the default 120 s, vehicles 1e8 took 6.6 GB in 20 s, an initial
/// gap of -10 m became the default gap, av_positions {2, 2} was taken): vehicles, ring_length_m,
/// duration_s, initial_gap_m, perturbation_m and demand_vph finite, >= 0 and within the limits
/// above, lanes >= 0, no AV position listed twice. Throws InputError naming the CLI's option.
void check_scenario_options(const ScenarioOptions& options);

/// Name-to-factory registry of scenarios; each scenario file registers itself. create(name,
/// options) throws InputError naming the option for an unknown scenario or invalid options
/// (check_scenario_options, then the scenario's own checks).
class ScenarioRegistry : public Registry<ScenarioKind> {
public:
    static ScenarioRegistry& instance();
    ScenarioSpec create(const std::string& name, const ScenarioOptions& options) const {
        check_scenario_options(options);
        return Registry::create(name, options);
    }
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
/// `vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta`; `vehicle` is a platoon id (v3), a driver
/// of a population (d1, d2, ... numbered from 1 without gaps; ScenarioOptions::driver_idm) or `*`
/// for every vehicle without its own row (an AV's row drives it when its controller is `idm`,
/// bridge/run.h; the '*' row also sets default_idm_source); '#' lines are comments. Throws InputError.
void load_idm_params_file(const std::string& path, ScenarioOptions& options);

/// Which row of an --idm-params file drives a vehicle, and its parameters.
struct VehicleIdmChoice {
    IdmParams params;
    std::string row;  ///< "v3" (its own row), "d2" (a driver of the population) or "*"
};

/// The IDM of a generated scenario's vehicle `id`: its own row, else (a human, `human_index`-th
/// from the front, 0-based) driver d<human_index mod N + 1> of the population, else default_idm.
/// AVs pass human_index = std::nullopt: an AV never takes a driver.
VehicleIdmChoice scenario_vehicle_idm_choice(const ScenarioOptions& options, const std::string& id,
                                             std::optional<std::size_t> human_index);
inline IdmParams scenario_vehicle_idm(const ScenarioOptions& options, const std::string& id,
                                      std::optional<std::size_t> human_index) {
    return scenario_vehicle_idm_choice(options, id, human_index).params;
}

}  // namespace l2d
