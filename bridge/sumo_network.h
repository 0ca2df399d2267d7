// SUMO input files for a ScenarioSpec: plain-XML network sources (nodes, edges) that netconvert
// turns into a .net.xml, and a route file with one vType per distinct IDM parameter set
// (speedDev 0, speedFactor 1, so each human's desired speed is exactly its v0; emergencyDecel
// sumo_emergency_decel_mps2(b), i.e. max(9, b) m/s^2) plus the types
// "lead", "av" and "replay" for the vehicles whose speeds the bridge sets (one type each, so that
// SUMO's outputs tell them apart; same parameters: decel = emergencyDecel = 20 m/s^2).
//
// Geometry: platoon = one straight edge "road", or above kVehiclesPerEdge vehicles edges
// "road_0" ... "road_{K-1}" in a line, each holding at most kVehiclesPerEdge vehicles at t = 0
// (an edge starts in the middle of a gap; the last runs to the end of the road; each vehicle
// departs on its own with departEdge): SUMO looks through a lane's vehicles one by one when it
// inserts a vehicle, so n vehicles on one edge made the set-up quadratic (46 s for 20,000, issue
// 13 F17). Ring = two half-circle edges "ring_a" [0, L/2) and "ring_b" [L/2, L), or above
// 2 kVehiclesPerEdge vehicles ceil(n / kVehiclesPerEdge) equal arcs "ring_0" ... on one route
// (the same quadratic insertion, issue 13 point 9). Explicit lengths,
// no internal junction lanes, so that the lane lengths add up to exactly L and the odometer
// positions match the Euler engine's.
#pragma once

#include "scenario.h"

#include <string>
#include <unordered_map>
#include <vector>

namespace l2d {

struct SumoFiles {
    std::string nodes, edges, routes, network, connections;  ///< paths (connections optional)
    bool internal_links = false;  ///< netconvert builds junction-internal lanes (merges: yes; the single lane: no)
};

/// Writes <dir>/<name>.nod.xml and .edg.xml (deterministic text for the same scenario geometry).
SumoFiles write_network_sources(const ScenarioSpec& scenario, const std::string& dir);
/// Writes <dir>/<name>.rou.xml.
void write_routes(const ScenarioSpec& scenario, SumoFiles& files);
/// Writes a generated SUMO road's sources (scenario.sumo's nodes, edges and routes text) to
/// <dir>/<name>.{nod,edg,rou}.xml.
SumoFiles write_sumo_road_sources(const ScenarioSpec& scenario, const std::string& dir);
/// emergencyDecel [m/s^2] of a generated vType of humans with comfortable deceleration b_mps2 (its
/// decel): max(9, b_mps2). 9 m/s^2 for b up to 9 (the sources of such roads as they always were);
/// above, b itself, since SUMO 1.15 warns that decel above emergencyDecel may cause collisions and
/// then can fail an assertion in its emergency braking (MSCFModel::finalizeSpeed, vNext >=
/// vMinEmergency). Every human vType of the generated roads (platoon, ring, freeway, ring2) uses it.
double sumo_emergency_decel_mps2(double b_mps2);
/// maxSpeed [m/s] of the vehicles whose speeds the bridge sets on the generated roads: the vTypes
/// "lead", "av" and "replay" of the single lane, and the AVs' vType copy on freeway and ring2 (raised
/// to it from the humans' maxSpeed, their v0 under an --idm-params '*' row, never lowered). Above every
/// lane limit x speedFactor of these roads (freeway 33.33 m/s x at most 1.2 = 40 m/s), so it caps no
/// command: on freeway and ring2 the bridge's cap at SUMO's allowed speed is the lane's.
constexpr double kCommandedMaxSpeed_mps = 60.0;
/// Runs netconvert on the sources; throws EngineError with netconvert's first error line.
void build_network(SumoFiles& files);

/// What the SUMO engine reads of a network's junctions (.net.xml), from a streaming scan of the
/// file's text (no XML tree: a city network can be hundreds of MB).
struct JunctionLinks {
    /// The links on which a vehicle must yield whatever the time: every <connection> between two
    /// normal lanes whose state is 'm' (minor), '=' (equal), 's' (stop sign), 'w' (all-way stop),
    /// 'Z' (a zipper merge: a QA review's AVs drove into the merge beside a human, 4 collisions in 12
    /// runs where humans alone had none) or 'o' (a traffic light switched off), as from-lane id ->
    /// the to-lane ids ("<edge>_<index>").
    /// Links under a traffic light have their state from the light's program at run time and are
    /// not listed.
    std::unordered_map<std::string, std::vector<std::string>> yield;
    /// The first junction-internal lane of each connection between two normal lanes that has one
    /// (its `via`), keyed "<from-lane> <to-lane>".
    std::unordered_map<std::string, std::string> via;
    /// The internal lane that follows an internal lane on its way to the next normal lane (a
    /// connection from an internal lane with a `via`: a junction-internal stop line, as for a left
    /// turn that waits inside the junction).
    std::unordered_map<std::string, std::string> next_internal;
    /// Whether the network has opposite-direction lanes (a lane's <neigh>, netconvert
    /// --opposites.guess), on which SUMO's drivers overtake through the oncoming traffic. Not a
    /// junction fact; read in the same pass over the file.
    bool opposite_lanes = false;
    /// Whether `lane` is a junction-internal lane of the path from normal lane `from` to the next
    /// normal lane `to` (from itself internal: of the path from it on, itself included).
    bool on_internal_path(const std::string& from, const std::string& to, const std::string& lane) const;
    /// The junction-internal lanes of the path from `from` (a normal lane, or an internal lane,
    /// itself then not listed) to the next normal lane `to`, in order; none when the file has no
    /// such path. From the file, not from libsumo's Lane::getLinks, whose isOpen check
    /// (MSLink::opened with a waiting time of 0) made Debian's SUMO abort on an assertion at an
    /// all-way stop with a foe approaching (a break-it review: exit 134 a tick after an AV took over).
    std::vector<std::string> internal_path(const std::string& from, const std::string& to) const;
};
/// Throws EngineError when the file cannot be read.
JunctionLinks read_junction_links(const std::string& net_file);

/// Shape points "x,y x,y ..." [m] of an arc of radius_m from from_rad to to_rad (48 segments; display only).
std::string arc_shape(double radius_m, double from_rad, double to_rad);

/// Edge id and lane position [m] of a front-bumper position on the scenario's road (the platoon's
/// edges are worked out from all its vehicles: O(vehicles) a call).
struct LanePlace {
    std::string edge;
    double lane_position_m;
    std::size_t route_index = 0;  ///< index of `edge` in the vehicle's route (SUMO's departEdge)
};

/// Most vehicles a generated straight edge holds at t = 0.
constexpr std::size_t kVehiclesPerEdge = 100;
LanePlace lane_place(const ScenarioSpec& scenario, double position_m);

}  // namespace l2d
