#include "bridge/sumo_network.h"

#include "bridge/sumo_file.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"
#include "common/process.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>
#include <vector>

namespace l2d {
namespace {

constexpr double kLaneSpeed_mps = 50.0;  // above every desired speed: v0 comes from the vType
constexpr int kArcPoints = 48;           // shape points per half circle (display only: lengths are explicit)

std::string fmt(double x) { return format_significant(x, 12); }

/// The platoon's straight lane as edges (see the header): where each starts [m], ascending, the
/// first at 0. From the back, every kVehiclesPerEdge vehicles a new edge starts in the middle of
/// the gap in front of the last of them; the last edge runs to the end of the road.
class StraightLane {
public:
    explicit StraightLane(const ScenarioSpec& scenario) : length_m_(scenario.road_length_m), starts_m_{0.0} {
        std::vector<std::pair<double, double>> front_and_length;  // ascending front bumper positions
        front_and_length.reserve(scenario.size());
        for (const VehicleSpec& v : scenario.vehicles) front_and_length.emplace_back(v.position_m, v.length_m);
        std::sort(front_and_length.begin(), front_and_length.end());
        for (std::size_t i = kVehiclesPerEdge; i < front_and_length.size(); i += kVehiclesPerEdge) {
            const double behind_front_m = front_and_length[i - 1].first;
            const double ahead_rear_m = front_and_length[i].first - front_and_length[i].second;
            starts_m_.push_back(0.5 * (behind_front_m + std::max(behind_front_m, ahead_rear_m)));
        }
    }
    std::size_t count() const { return starts_m_.size(); }
    std::string id(std::size_t k) const { return count() == 1 ? std::string("road") : "road_" + std::to_string(k); }
    double start_m(std::size_t k) const { return starts_m_[k]; }
    double end_m(std::size_t k) const { return k + 1 < count() ? starts_m_[k + 1] : length_m_; }
    LanePlace place(double position_m) const {
        // The last edge starting at or behind the front bumper (O(log edges)).
        const auto it = std::upper_bound(starts_m_.begin() + 1, starts_m_.end(), position_m);
        const auto k = static_cast<std::size_t>(it - starts_m_.begin()) - 1;
        return {id(k), position_m - starts_m_[k], k};
    }

private:
    double length_m_;
    std::vector<double> starts_m_;
};


/// The ring's lane as K equal arcs, K = max(2, ceil(vehicles / kVehiclesPerEdge)), so that no arc
/// holds many more than kVehiclesPerEdge vehicles at t = 0 (SUMO's insertion looks through a lane's
/// vehicles one by one: 8,000 vehicles on two arcs took 3.5 s to set up, quadratic in the count).
/// Two arcs keep the names "ring_a" and "ring_b" and the routes "r_a" and "r_b" of the rings that
/// were always two arcs (every ring up to 200 vehicles: their SUMO files are unchanged); more arcs
/// are "ring_0" ... "ring_{K-1}" on the one route "r_ring", each vehicle departing on its own arc.
class RingArcs {
public:
    explicit RingArcs(const ScenarioSpec& scenario)
        : length_m_(scenario.road_length_m),
          count_(std::max<std::size_t>(2, (scenario.size() + kVehiclesPerEdge - 1) / kVehiclesPerEdge)) {}
    std::size_t count() const { return count_; }
    bool two() const { return count_ == 2; }
    std::string id(std::size_t k) const { return two() ? std::string(k == 0 ? "ring_a" : "ring_b") : "ring_" + std::to_string(k); }
    double start_m(std::size_t k) const { return length_m_ * static_cast<double>(k) / static_cast<double>(count_); }
    double end_m(std::size_t k) const { return k + 1 == count_ ? length_m_ : start_m(k + 1); }
    /// p in [0, L): the arc holding p, the position along it, the arc's index in "r_ring".
    LanePlace place(double p) const {
        std::size_t k = std::min(count_ - 1, static_cast<std::size_t>(p / length_m_ * static_cast<double>(count_)));
        while (k > 0 && p < start_m(k)) --k;  // rounding of the division
        while (k + 1 < count_ && p >= start_m(k + 1)) ++k;
        return {id(k), p - start_m(k), two() ? 0 : k};
    }

private:
    double length_m_;
    std::size_t count_;
};

/// The arc place of a front-bumper odometer position [m] (any lap).
LanePlace ring_place(const RingArcs& arcs, double length_m, double position_m) {
    double p = std::fmod(position_m, length_m);
    if (p < 0) p += length_m;
    return arcs.place(p);
}


/// The paths <dir>/<name>.{nod,edg,rou,net}.xml of a scenario's SUMO files.
SumoFiles sumo_files(const std::string& name, const std::string& dir) {
    SumoFiles files;
    files.nodes = dir + "/" + name + ".nod.xml";
    files.edges = dir + "/" + name + ".edg.xml";
    files.routes = dir + "/" + name + ".rou.xml";
    files.network = dir + "/" + name + ".net.xml";
    return files;
}

}  // namespace

std::string arc_shape(double radius_m, double from_rad, double to_rad) {
    std::string s;
    for (int k = 0; k <= kArcPoints; ++k) {
        const double a = from_rad + (to_rad - from_rad) * k / kArcPoints;
        s += (k ? " " : "") + format_fixed(radius_m * std::cos(a), 3) + ',' + format_fixed(radius_m * std::sin(a), 3);
    }
    return s;
}

LanePlace lane_place(const ScenarioSpec& scenario, double position_m) {
    if (!scenario.closed) return StraightLane(scenario).place(position_m);
    return ring_place(RingArcs(scenario), scenario.road_length_m, position_m);
}

namespace {
/// The ring's nodes (n0 at angle 0, then one per arc end, counter-clockwise) and arcs.
void write_ring_sources(const RingArcs& arcs, double length_m, std::ostream& nodes, std::ostream& edges) {
    const double r = length_m / (2.0 * std::numbers::pi);
    const std::size_t n = arcs.count();
    const auto angle = [&](std::size_t k) { return 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n); };
    for (std::size_t k = 0; k < n; ++k) {
        // Two arcs: n0 = (r, 0) and n1 = (-r, 0) exactly, as always written.
        const std::string x = arcs.two() ? fmt(k == 0 ? r : -r) : fmt(r * std::cos(angle(k)));
        const std::string y = arcs.two() ? std::string("0") : fmt(r * std::sin(angle(k)));
        nodes << "    <node id=\"n" << k << "\" x=\"" << x << "\" y=\"" << y << "\" type=\"priority\"/>\n";
    }
    for (std::size_t k = 0; k < n; ++k)
        edges << "    <edge id=\"" << arcs.id(k) << "\" from=\"n" << k << "\" to=\"n" << (k + 1) % n
              << "\" numLanes=\"1\" speed=\"" << fmt(kLaneSpeed_mps) << "\" length=\"" << fmt(arcs.end_m(k) - arcs.start_m(k))
              << "\" shape=\"" << arc_shape(r, angle(k), k + 1 == n ? 2.0 * std::numbers::pi : angle(k + 1)) << "\"/>\n";
}

}  // namespace

SumoFiles write_network_sources(const ScenarioSpec& scenario, const std::string& dir) {
    SumoFiles files = sumo_files(scenario.name, dir);
    std::ostringstream nodes, edges;
    nodes << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: " << scenario.name
          << ", lane length " << fmt(scenario.road_length_m) << " m -->\n<nodes>\n";
    edges << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive: " << scenario.name
          << ", lane length " << fmt(scenario.road_length_m) << " m -->\n<edges>\n";
    if (scenario.closed) {
        write_ring_sources(RingArcs(scenario), scenario.road_length_m, nodes, edges);
    } else {
        const StraightLane lane(scenario);
        const std::size_t count = lane.count();
        const auto node = [&](std::size_t k) { return k == 0 ? std::string("start") : k == count ? std::string("end") : "j" + std::to_string(k); };
        for (std::size_t k = 0; k <= count; ++k)
            nodes << "    <node id=\"" << node(k) << "\" x=\"" << fmt(k < count ? lane.start_m(k) : scenario.road_length_m)
                  << "\" y=\"0\" type=\"" << (k == 0 || k == count ? "dead_end" : "priority") << "\"/>\n";
        for (std::size_t k = 0; k < count; ++k)
            edges << "    <edge id=\"" << lane.id(k) << "\" from=\"" << node(k) << "\" to=\"" << node(k + 1)
                  << "\" numLanes=\"1\" speed=\"" << fmt(kLaneSpeed_mps) << "\" length=\"" << fmt(lane.end_m(k) - lane.start_m(k))
                  << "\"/>\n";
    }
    nodes << "</nodes>\n";
    edges << "</edges>\n";
    write_file_atomically(files.nodes, nodes.str());
    write_file_atomically(files.edges, edges.str());
    return files;
}

void write_routes(const ScenarioSpec& scenario, SumoFiles& files) {
    std::ostringstream out;
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- generated by learn2drive -->\n<routes>\n";
    bool has_role[4] = {false, false, false, false};
    for (const VehicleSpec& v : scenario.vehicles) has_role[static_cast<int>(v.role)] = true;
    for (Role role : {Role::Lead, Role::Av, Role::Replay})
        if (has_role[static_cast<int>(role)])
            out << "    <vType id=\"" << role_name(role)
                << "\" carFollowModel=\"IDM\" length=\"5\" minGap=\"0\" accel=\"20\" decel=\"20\""
                   " emergencyDecel=\"20\" maxSpeed=\"" << fmt(kCommandedMaxSpeed_mps)
                << "\" speedFactor=\"1\" speedDev=\"0\"/>\n";
    // One vType per distinct parameter set, numbered in order of first appearance.
    std::map<std::tuple<double, double, double, double, double, double>, std::string> types;
    std::vector<std::string> type_of(scenario.size());
    for (std::size_t i = 0; i < scenario.size(); ++i) {
        const VehicleSpec& v = scenario.vehicles[i];
        type_of[i] = role_name(v.role);
        if (v.role != Role::Human) continue;
        auto key = std::make_tuple(v.idm.v0_mps, v.idm.a_max_mps2, v.idm.b_mps2, v.idm.s0_m, v.idm.tau_s, v.idm.delta);
        auto it = types.find(key);
        if (it == types.end()) {
            const std::string id = "idm_" + std::to_string(types.size());
            it = types.emplace(key, id).first;
            out << "    <vType id=\"" << id << "\" carFollowModel=\"IDM\" length=\"" << fmt(v.length_m)
                << "\" accel=\"" << fmt(v.idm.a_max_mps2) << "\" decel=\"" << fmt(v.idm.b_mps2)
                << "\" emergencyDecel=\"" << fmt(sumo_emergency_decel_mps2(v.idm.b_mps2)) << "\" tau=\"" << fmt(v.idm.tau_s)
                << "\" minGap=\"" << fmt(v.idm.s0_m)
                << "\" delta=\"" << fmt(v.idm.delta) << "\" maxSpeed=\"" << fmt(v.idm.v0_mps)
                << "\" speedFactor=\"1\" speedDev=\"0\"/>\n";
        }
        type_of[i] = it->second;
    }
    const RingArcs arcs(scenario);
    if (scenario.closed) {
        // Enough laps for the whole run at 60 m/s.
        const long laps = static_cast<long>(std::ceil(scenario.duration_s * 60.0 / scenario.road_length_m)) + 2;
        if (arcs.two()) {
            out << "    <route id=\"r_a\" edges=\"ring_a ring_b\" repeat=\"" << laps << "\"/>\n"
                << "    <route id=\"r_b\" edges=\"ring_b ring_a\" repeat=\"" << laps << "\"/>\n";
        } else {
            out << "    <route id=\"r_ring\" edges=\"";
            for (std::size_t k = 0; k < arcs.count(); ++k) out << (k ? " " : "") << arcs.id(k);
            out << "\" repeat=\"" << laps << "\"/>\n";
        }
    } else {
        const StraightLane lane(scenario);
        out << "    <route id=\"r_road\" edges=\"";
        for (std::size_t k = 0; k < lane.count(); ++k) out << (k ? " " : "") << lane.id(k);
        out << "\"/>\n";
    }
    const StraightLane straight(scenario);  // once: lane_place would rebuild it for every vehicle
    for (std::size_t i = 0; i < scenario.size(); ++i) {
        const VehicleSpec& v = scenario.vehicles[i];
        const LanePlace place = scenario.closed ? ring_place(arcs, scenario.road_length_m, v.position_m) : straight.place(v.position_m);
        const std::string route = !scenario.closed ? "r_road" : !arcs.two() ? "r_ring" : place.edge == "ring_a" ? "r_a" : "r_b";
        out << "    <vehicle id=\"" << v.id << "\" type=\"" << type_of[i] << "\" route=\"" << route << "\" depart=\"0\"";
        if (place.route_index > 0) out << " departEdge=\"" << place.route_index << "\"";
        out << " departLane=\"0\" departPos=\"" << fmt(place.lane_position_m) << "\" departSpeed=\""
            << fmt(v.speed_mps) << "\" insertionChecks=\"none\"/>\n";
    }
    out << "</routes>\n";
    write_file_atomically(files.routes, out.str());
}

SumoFiles write_sumo_road_sources(const ScenarioSpec& scenario, const std::string& dir) {
    SumoFiles files = sumo_files(scenario.name, dir);
    write_file_atomically(files.nodes, scenario.sumo.nodes_xml);
    write_file_atomically(files.edges, scenario.sumo.edges_xml);
    write_file_atomically(files.routes, scenario.sumo.routes_xml);
    if (!scenario.sumo.connections_xml.empty()) {
        files.connections = dir + "/" + scenario.name + ".con.xml";
        write_file_atomically(files.connections, scenario.sumo.connections_xml);
    }
    files.internal_links = scenario.sumo.internal_links;
    return files;
}

double sumo_emergency_decel_mps2(double b_mps2) { return std::max(9.0, b_mps2); }

namespace {
/// The value of attribute `name` in the element text `element` ("" when absent).
std::string xml_attribute(const std::string& element, const std::string& name) {
    const std::string key = " " + name + "=\"";
    const auto at = element.find(key);
    if (at == std::string::npos) return "";
    const auto from = at + key.size();
    const auto to = element.find('"', from);
    return to == std::string::npos ? "" : element.substr(from, to - from);
}

/// read_junction_links' scan; InputError for a file it cannot read.
JunctionLinks scan_junction_links(const std::string& net_file) {
    SumoFileLines in(net_file, "SUMO network");  // plain or gzipped, as SUMO read it
    JunctionLinks links;
    std::string line;
    while (in.next(line)) {
        if (!links.opposite_lanes && line.find("<neigh ") != std::string::npos) links.opposite_lanes = true;
        const auto at = line.find("<connection ");
        if (at == std::string::npos) continue;
        const std::string element = line.substr(at);
        const std::string from = xml_attribute(element, "from"), to = xml_attribute(element, "to");
        if (from.empty() || to.empty()) continue;
        const std::string from_lane = from + "_" + xml_attribute(element, "fromLane");
        const std::string via = xml_attribute(element, "via");
        if (from[0] == ':') {
            if (!via.empty()) links.next_internal[from_lane] = via;
            continue;
        }
        if (to[0] == ':') continue;
        const std::string to_lane = to + "_" + xml_attribute(element, "toLane");
        if (!via.empty()) links.via[from_lane + " " + to_lane] = via;
        const std::string state = xml_attribute(element, "state");
        if (state.size() == 1 && std::string("m=swoZ").find(state[0]) != std::string::npos)
            links.yield[from_lane].push_back(to_lane);
    }
    return links;
}
}  // namespace

JunctionLinks read_junction_links(const std::string& net_file) {
    try {
        return scan_junction_links(net_file);
    } catch (const InputError& e) {  // SUMO loaded this file: not reading it now is the engine's failure
        throw EngineError("SUMO network " + net_file + ": cannot read it (" + e.what() + ")");
    }
}

bool JunctionLinks::on_internal_path(const std::string& from, const std::string& to, const std::string& lane) const {
    std::string at = from;
    if (from.empty() || from[0] != ':') {
        const auto first = via.find(from + " " + to);
        if (first == via.end()) return false;
        at = first->second;
    }
    // A path through a junction has one or two internal lanes; the bound only guards a malformed file.
    for (int k = 0; k < 8 && !at.empty(); ++k) {
        if (at == lane) return true;
        const auto next = next_internal.find(at);
        at = next == next_internal.end() ? std::string() : next->second;
    }
    return false;
}

std::vector<std::string> JunctionLinks::internal_path(const std::string& from, const std::string& to) const {
    std::vector<std::string> lanes;
    std::string at;
    if (from.empty() || from[0] != ':') {
        const auto first = via.find(from + " " + to);
        if (first == via.end()) return lanes;
        at = first->second;
    } else {
        const auto next = next_internal.find(from);
        if (next == next_internal.end()) return lanes;
        at = next->second;
    }
    // One or two internal lanes; the bound only guards a malformed file.
    for (int k = 0; k < 8 && !at.empty(); ++k) {
        lanes.push_back(at);
        const auto next = next_internal.find(at);
        at = next == next_internal.end() ? std::string() : next->second;
    }
    return lanes;
}

void build_network(SumoFiles& files) {
    const std::string log = files.network + ".log";
    std::vector<std::string> argv{"netconvert", "--node-files", files.nodes, "--edge-files", files.edges,
                                  "--output-file", files.network, "--no-internal-links",
                                  files.internal_links ? "false" : "true", "--no-turnarounds", "true",
                                  "--offset.disable-normalization", "true", "--no-warnings", "true"};
    if (!files.connections.empty()) argv.insert(argv.end(), {"--connection-files", files.connections});
    if (find_program(argv[0]).empty())
        throw EngineError("netconvert is not installed (not found in PATH; Debian: apt install sumo): it builds the "
                          "network of " + files.edges);
    const int rc = run_process({argv, log, /*append_log=*/true});
    if (rc != 0)
        throw EngineError("netconvert failed on " + files.edges + " (exit " + std::to_string(rc) + "): " +
                          first_error_line(log));
    std::remove(log.c_str());
}

}  // namespace l2d
