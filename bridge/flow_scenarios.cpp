// Generated SUMO roads with inflows and lane changing (SUMO engines only; sources written by
// `run --write-sumo-sources`, committed in sumo_scenarios/). Humans are SUMO vehicles of vType
// "human": SUMO's IDM with the project's wave-forming parameters (a 1.0 m/s^2, b 1.5 m/s^2,
// s0 2 m, T 1.0 s, delta 4), desired speed = speed limit x speedFactor ~ N(1, 0.1) in [0.8, 1.2],
// SUMO's default lane-change model (LC2013). AVs are picked among them by the run's AvRule.
// An --idm-params '*' row (ScenarioOptions::default_idm_source set) replaces that set in the vType:
// accel = a_max_mps2, decel = b_mps2, minGap = s0_m, tau = tau_s, delta = delta, maxSpeed = v0_mps
// (40 without it), so SUMO's IDM drives towards min(v0, speed limit x speedFactor): v0 is a hard cap for
// the humans. The AVs picked among them get their own copy of the vType with maxSpeed
// kCommandedMaxSpeed_mps (bridge/sumo_engine_impl.inc), so it does not cap them: the lane limit x
// speedFactor does. The row is kept in SumoRoad::human_idm:
// the `idm` controller of the AVs drives with it too (bridge/run.h). emergencyDecel = max(9, b)
// m/s^2 (sumo_emergency_decel_mps2: 9 for every b up to 9, so every b the file accepts runs).
// Without a '*' row the sources are unchanged.
// Per-vehicle and driver rows do not apply (no numbered vehicles; `run` leaves them out and says so).
//
// "freeway": a three-lane freeway with an on-ramp (x = mainline position [m]):
//   main_up   x in [0, 3000)      3 lanes, 33.33 m/s
//   merge     x in [3000, 3250)   4 lanes: lane 0 is the ramp's acceleration lane, which ends
//   main_down x in [3250, 5250)   3 lanes
//   ramp      joins at x = 3000 from the right, 250 m, 1 lane, 22.22 m/s (odometer offset 2750 m)
//   Demand (flows, uniform headways): mainline --demand veh/h (default 5000, lanes chosen by SUMO),
//   ramp 700 veh/h. The merge is the bottleneck: ramp vehicles must change lanes within 250 m,
//   the vehicles they cut in front of brake, and the braking grows into stop-and-go waves that
//   travel upstream on main_up (humans only).
//   Default duration 1200 s.
// "ring2": a two-lane ring (--lanes 2 to 4) of --ring-length (default 520 m) with --vehicles
//   (default 88: the 260 m ring's 11.8 m per vehicle on each lane) humans, placed evenly on the lanes at t = 0 at rest, looping for the whole run; lane changes and
//   IDM's string instability form waves. Default duration 600 s.
#include "bridge/scenario.h"
#include "bridge/sumo_network.h"
#include "common/error.h"
#include "common/format.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

namespace l2d {
namespace {

std::string num(double x) { return format_significant(x, 10); }

/// The "human" vType line of the routes; values as text, so that the default keeps its spelling.
std::string vtype_line(const std::string& accel, const std::string& decel, const std::string& emergency_decel,
                       const std::string& tau, const std::string& min_gap, const std::string& delta,
                       const std::string& max_speed) {
    return "    <vType id=\"human\" carFollowModel=\"IDM\" accel=\"" + accel + "\" decel=\"" + decel +
           "\" emergencyDecel=\"" + emergency_decel + "\" tau=\"" + tau + "\" minGap=\"" + min_gap +
           "\" delta=\"" + delta + "\" length=\"5\" maxSpeed=\"" + max_speed +
           "\" speedFactor=\"normc(1,0.1,0.8,1.2)\"/>\n";
}

/// The --idm-params '*' row the humans drive with (SumoRoad::human_idm), none without one. Every
/// human here shares one vType, so a file's per-vehicle and driver rows do not apply (`run` says
/// which it left out, and refuses a file of such rows alone, with no '*' row).
std::optional<IdmParams> star_row(const ScenarioOptions& opt) {
    if (opt.default_idm_source.empty()) return std::nullopt;
    return opt.default_idm;
}

/// The humans' vType: the wave-forming set, or the '*' row's values (v0 as maxSpeed).
std::string human_vtype(const std::optional<IdmParams>& row) {
    // The wave-forming set keeps the spelling of the committed sources (emergencyDecel "9").
    if (!row) return vtype_line("1.0", "1.5", num(sumo_emergency_decel_mps2(1.5)), "1.0", "2", "4", "40");
    const IdmParams& p = *row;
    return vtype_line(num(p.a_max_mps2), num(p.b_mps2), num(sumo_emergency_decel_mps2(p.b_mps2)), num(p.tau_s),
                      num(p.s0_m), num(p.delta), num(p.v0_mps));
}

constexpr double kUp_m = 3000.0, kMerge_m = 250.0, kDown_m = 2000.0, kRamp_m = 250.0;
constexpr double kFreewaySpeed_mps = 33.33, kRampSpeed_mps = 22.22;
constexpr double kDefaultDemand_vph = 5000.0, kRampDemand_vph = 700.0;

ScenarioSpec make_freeway(const ScenarioOptions& opt) {
    if (opt.vehicles != 0 || opt.ring_length_m != 0 || opt.av_positions_given || opt.initial_gap_m != 0 ||
        opt.perturbation_m != 0 || !opt.replay_positions.empty())
        throw InputError("--scenario freeway: --vehicles, --ring-length, --av, --initial-gap, --perturbation and --replay "
                         "do not apply (vehicles come from the inflows; choose AVs with --penetration, --av-type or --av-ids)");
    const int lanes = opt.lanes == 0 ? 3 : opt.lanes;
    if (lanes < 1 || lanes > 6) throw InputError("--lanes: the freeway has 1 to 6 lanes, got " + std::to_string(lanes));
    const double demand = opt.demand_vph > 0 ? opt.demand_vph : kDefaultDemand_vph;
    if (demand > 2500.0 * lanes)
        throw InputError("--demand: " + num(demand) + " veh/h is above 2500 veh/h per lane");
    ScenarioSpec spec;
    spec.name = "freeway";
    spec.lanes = lanes + 1;
    spec.duration_s = opt.duration_s > 0 ? opt.duration_s : 1200.0;
    spec.road_length_m = kUp_m + kMerge_m + kDown_m;
    spec.speed_mode = 24;
    spec.av_rule = opt.av_rule;
    spec.sumo.human_idm = star_row(opt);
    std::ostringstream nodes, edges, connections, routes;
    nodes << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: freeway with an on-ramp -->\n<nodes>\n"
          << "    <node id=\"west\" x=\"0\" y=\"0\"/>\n"
          << "    <node id=\"merge_start\" x=\"" << num(kUp_m) << "\" y=\"0\" type=\"priority\"/>\n"
          << "    <node id=\"merge_end\" x=\"" << num(kUp_m + kMerge_m) << "\" y=\"0\" type=\"priority\"/>\n"
          << "    <node id=\"east\" x=\"" << num(spec.road_length_m) << "\" y=\"0\"/>\n"
          << "    <node id=\"ramp_start\" x=\"" << num(kUp_m - kRamp_m) << "\" y=\"-60\"/>\n</nodes>\n";
    edges << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: freeway with an on-ramp -->\n<edges>\n"
          << "    <edge id=\"main_up\" from=\"west\" to=\"merge_start\" numLanes=\"" << lanes << "\" speed=\""
          << num(kFreewaySpeed_mps) << "\" priority=\"3\"/>\n"
          << "    <edge id=\"merge\" from=\"merge_start\" to=\"merge_end\" numLanes=\"" << lanes + 1 << "\" speed=\""
          << num(kFreewaySpeed_mps) << "\" priority=\"3\"/>\n"
          << "    <edge id=\"main_down\" from=\"merge_end\" to=\"east\" numLanes=\"" << lanes << "\" speed=\""
          << num(kFreewaySpeed_mps) << "\" priority=\"3\"/>\n"
          << "    <edge id=\"ramp\" from=\"ramp_start\" to=\"merge_start\" numLanes=\"1\" speed=\"" << num(kRampSpeed_mps)
          << "\" priority=\"1\" length=\"" << num(kRamp_m) << "\"/>\n</edges>\n";
    connections << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: lane 0 of merge is the "
                   "acceleration lane; it ends at merge_end -->\n<connections>\n"
                << "    <connection from=\"ramp\" to=\"merge\" fromLane=\"0\" toLane=\"0\"/>\n";
    for (int k = 0; k < lanes; ++k)
        connections << "    <connection from=\"main_up\" to=\"merge\" fromLane=\"" << k << "\" toLane=\"" << k + 1 << "\"/>\n";
    for (int k = 0; k < lanes; ++k)
        connections << "    <connection from=\"merge\" to=\"main_down\" fromLane=\"" << k + 1 << "\" toLane=\"" << k << "\"/>\n";
    connections << "</connections>\n";
    const double end_s = spec.duration_s;
    routes << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: freeway demand -->\n<routes>\n"
           << human_vtype(spec.sumo.human_idm) << "    <route id=\"mainline\" edges=\"main_up merge main_down\"/>\n"
           << "    <route id=\"onramp\" edges=\"ramp merge main_down\"/>\n"
           << "    <flow id=\"main\" type=\"human\" route=\"mainline\" begin=\"0\" end=\"" << num(end_s)
           << "\" vehsPerHour=\"" << num(demand) << "\" departLane=\"best\" departSpeed=\"max\"/>\n"
           << "    <flow id=\"ramp\" type=\"human\" route=\"onramp\" begin=\"0\" end=\"" << num(end_s)
           << "\" vehsPerHour=\"" << num(kRampDemand_vph) << "\" departLane=\"0\" departSpeed=\"max\"/>\n</routes>\n";
    spec.sumo.nodes_xml = nodes.str();
    spec.sumo.edges_xml = edges.str();
    spec.sumo.connections_xml = connections.str();
    spec.sumo.routes_xml = routes.str();
    spec.sumo.edge_offset_m = {{"main_up", 0.0}, {"ramp", kUp_m - kRamp_m}};
    return spec;
}

ScenarioSpec make_ring2(const ScenarioOptions& opt) {
    if (opt.av_positions_given || opt.initial_gap_m != 0 || !opt.replay_positions.empty() || opt.perturbation_m != 0 ||
        opt.demand_vph != 0)
        throw InputError("--scenario ring2: --av, --initial-gap, --replay, --perturbation and --demand do not apply "
                         "(choose AVs with --penetration, --av-type or --av-ids: the vehicles are h0, h1, ...)");
    const int lanes = opt.lanes == 0 ? 2 : opt.lanes;
    if (lanes < 2 || lanes > 4) throw InputError("--lanes: ring2 has 2 to 4 lanes, got " + std::to_string(lanes));
    const int n = opt.vehicles == 0 ? 88 : opt.vehicles;
    const double length_m = opt.ring_length_m > 0 ? opt.ring_length_m : 520.0;
    if (n < 2) throw InputError("--vehicles: ring2 needs at least 2 vehicles");
    const double per_lane_gap = length_m / std::ceil(static_cast<double>(n) / lanes) - 5.0;
    if (per_lane_gap < 2.0)
        throw InputError("--ring-length: " + num(length_m) + " m is too short for " + std::to_string(n) + " vehicles on " +
                         std::to_string(lanes) + " lanes");
    ScenarioSpec spec;
    spec.name = "ring2";
    spec.closed = true;
    spec.lanes = lanes;
    spec.road_length_m = length_m;
    spec.duration_s = opt.duration_s > 0 ? opt.duration_s : 600.0;
    spec.speed_mode = 24;
    spec.av_rule = opt.av_rule;
    spec.sumo.human_idm = star_row(opt);
    const double r = length_m / (2.0 * std::numbers::pi), half = length_m / 2.0;
    std::ostringstream nodes, edges, routes;
    nodes << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: two-lane ring, " << num(length_m)
          << " m -->\n<nodes>\n    <node id=\"n0\" x=\"" << num(r) << "\" y=\"0\" type=\"priority\"/>\n"
          << "    <node id=\"n1\" x=\"" << num(-r) << "\" y=\"0\" type=\"priority\"/>\n</nodes>\n";
    edges << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: two-lane ring -->\n<edges>\n"
          << "    <edge id=\"ring_a\" from=\"n0\" to=\"n1\" numLanes=\"" << lanes << "\" speed=\"30\" length=\"" << num(half)
          << "\" shape=\"" << arc_shape(r, 0, std::numbers::pi) << "\"/>\n"
          << "    <edge id=\"ring_b\" from=\"n1\" to=\"n0\" numLanes=\"" << lanes << "\" speed=\"30\" length=\"" << num(half)
          << "\" shape=\"" << arc_shape(r, std::numbers::pi, 2 * std::numbers::pi) << "\"/>\n</edges>\n";
    const long laps = static_cast<long>(std::ceil(spec.duration_s * 40.0 / length_m)) + 2;
    routes << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: two-lane ring traffic -->\n<routes>\n"
           << human_vtype(spec.sumo.human_idm) << "    <route id=\"r_a\" edges=\"ring_a ring_b\" repeat=\"" << laps << "\"/>\n"
           << "    <route id=\"r_b\" edges=\"ring_b ring_a\" repeat=\"" << laps << "\"/>\n";
    const int per_lane = static_cast<int>(std::ceil(static_cast<double>(n) / lanes));
    const double spacing = length_m / per_lane;
    for (int i = 0; i < n; ++i) {
        const int lane = i % lanes;
        // Lanes offset by a share of the spacing; positions avoid the edge boundaries at 0 and L/2.
        double p = (i / lanes) * spacing + lane * spacing / lanes + 3.0 + 5.0;
        const bool on_a = p < half - 1.0;
        if (!on_a && p < half + 6.0) p = half + 6.0;
        routes << "    <vehicle id=\"h" << i << "\" type=\"human\" route=\"" << (p < half ? "r_a" : "r_b")
               << "\" depart=\"0\" departLane=\"" << lane << "\" departPos=\"" << num(p < half ? p : p - half)
               << "\" departSpeed=\"0\"/>\n";
    }
    routes << "</routes>\n";
    spec.sumo.nodes_xml = nodes.str();
    spec.sumo.edges_xml = edges.str();
    spec.sumo.routes_xml = routes.str();
    spec.sumo.edge_offset_m = {{"ring_a", 0.0}, {"ring_b", half}};
    spec.sumo.internal_links = false;  // as the single-lane ring: the lanes add up to exactly L
    return spec;
}

const ScenarioRegistrar freeway("freeway", "3-lane freeway with an on-ramp merge; inflows, lane changes (SUMO)", false,
                                make_freeway);
const ScenarioRegistrar ring2("ring2", "two-lane ring with lane changes (SUMO)", false, make_ring2);

}  // namespace
}  // namespace l2d
