// Open scenarios (issue 12): the engine owns the road. A user's SUMO configuration run unchanged
// with AVs picked by vType, id or seeded penetration; a cut-in ahead of an AV on a hand-written
// two-lane network; vehicles departing and arriving; the freeway preset forming waves with humans
// only; and the bad inputs of a SUMO road, each one line and exit 2 with nothing written.
#include "bridge/sumo_file.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <unistd.h>

namespace l2d {
namespace {
namespace fs = std::filesystem;
using test::fresh_dir;
using test::read_file;
using test::run_cli;
using test::write_text;

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

/// A CSV file as rows of named cells (the project's outputs have no quoted cells).
std::vector<std::map<std::string, std::string>> read_rows(const fs::path& path) {
    std::istringstream in(read_file(path));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
        std::stringstream h(line);
        for (std::string c; std::getline(h, c, ',');) header.push_back(c);
    }
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        std::map<std::string, std::string> row;
        std::size_t start = 0;
        for (std::size_t k = 0; k < header.size(); ++k) {
            const std::size_t comma = line.find(',', start);
            row[header[k]] = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            start = comma == std::string::npos ? line.size() : comma + 1;
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

/// Runs netconvert on <dir>/<stem>.{nod,edg,con}.xml into <dir>/<stem>.net.xml.
void build_net(const fs::path& dir, const std::string& stem) {
    const auto file = [&](const char* suffix) { return (dir / (stem + suffix)).string(); };
    const std::string cmd = "netconvert --node-files " + file(".nod.xml") + " --edge-files " + file(".edg.xml") +
                            " --connection-files " + file(".con.xml") + " --output-file " + file(".net.xml") +
                            " --no-warnings true > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

/// A hand-written network tests/bridge/sumo_<stem> (<stem>.nod/.edg/.con.xml, its routes, sumocfg
/// and any `extra` files), copied into a fresh folder and built there with netconvert.
fs::path hand_written_scenario(const std::string& stem, const std::string& name, std::vector<std::string> extra = {}) {
    const fs::path src = fs::path(L2D_SOURCE_DIR) / "tests" / "bridge" / ("sumo_" + stem);
    const fs::path dir = fresh_dir(name);
    fs::create_directories(dir);
    for (const char* suffix : {".nod.xml", ".edg.xml", ".con.xml", ".rou.xml", ".sumocfg"}) extra.push_back(stem + suffix);
    for (const auto& f : extra) fs::copy_file(src / f, dir / f);
    build_net(dir, stem);
    return dir;
}

/// The cut-in network (tests/bridge/sumo_cutin).
/// Writes `nodes` and `edges` (and `connections` when given) as n.nod.xml, e.edg.xml and c.con.xml
/// in `dir` and builds n.net.xml from them with netconvert (`extra`: more of its options);
/// whether netconvert succeeded. For the tests' hand-written roads.
bool build_network(const fs::path& dir, const std::string& nodes, const std::string& edges,
                   const std::string& connections = "", const std::string& extra = "") {
    write_text(dir / "n.nod.xml", nodes);
    write_text(dir / "e.edg.xml", edges);
    std::string cmd = "netconvert --node-files " + (dir / "n.nod.xml").string() + " --edge-files " + (dir / "e.edg.xml").string();
    if (!connections.empty()) {
        write_text(dir / "c.con.xml", connections);
        cmd += " --connection-files " + (dir / "c.con.xml").string();
    }
    cmd += " --output-file " + (dir / "n.net.xml").string() + " " + extra + " --no-warnings true > /dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
}

/// One vehicle's run in a timeseries.csv (every row when `vehicle` is empty): its hardest braking
/// tick to tick [m/s^2, <= 0], rows, and its last speed [m/s] and position [m].
struct Trace {
    double hardest_mps2 = 0.0, last_speed_mps = -1.0, last_position_m = 0.0;
    std::size_t rows = 0;
};
Trace trace_of(const fs::path& timeseries, const std::string& vehicle = "") {
    Trace trace;
    double previous_t_s = 0.0;
    for (const auto& row : read_rows(timeseries)) {
        if (!vehicle.empty() && row.at("vehicle") != vehicle) continue;
        const double t_s = std::stod(row.at("t_s")), v_mps = std::stod(row.at("speed_mps"));
        if (trace.rows++ > 0) trace.hardest_mps2 = std::min(trace.hardest_mps2, (v_mps - trace.last_speed_mps) / (t_s - previous_t_s));
        trace.last_speed_mps = v_mps;
        trace.last_position_m = std::stod(row.at("position_m"));
        previous_t_s = t_s;
    }
    return trace;
}

/// How many of SUMO's stop records (stop-output) `stops` holds.
long stop_records(const std::string& stops) {
    const std::regex stopinfo("<stopinfo ");
    return std::distance(std::sregex_iterator(stops.begin(), stops.end(), stopinfo), std::sregex_iterator());
}

fs::path cutin_scenario(const std::string& name) { return hand_written_scenario("cutin", name); }

/// The traffic-light and lane-end network (tests/bridge/sumo_stops; its light program in stops.tll.xml).
fs::path stops_scenario(const std::string& name) { return hand_written_scenario("stops", name, {"stops.tll.xml"}); }

// Under speedMode 24 SUMO leaves car following to the bridge, and its controllers see only
// vehicles: an AV drove at full speed up to a red light or the end of its lane and SUMO stopped it
// there in one tick (a QA run: 33 m/s to 0 in 0.1 s at an acceleration lane's end, 7 m/s to 0 at a
// light). Now the engine reports such stops (RoadVehicle::stop_gap_m) and the bridge approaches
// them like a standing leader: "red" (lane 0, red until t = 60 s) and "end" (lane 1 from t = 70 s, which ends at
// the light, its lane changing off) both stop before x = 400 m braking at most 9 m/s^2, "red" goes
// on at green; "fast" meets a lower limit ahead at its start. Every controller.
TEST(RoadStops, AvsStopSmoothlyAtARedLightAndAtTheEndOfTheirLane) {
    const fs::path dir = stops_scenario("road-stops");
    for (const std::string controller : {"pi_saturation", "follower_stopper", "lstm", "linear_acc"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "stops.sumocfg").string(), "--av-ids", "red,end,fast", "--controller",
                                controller, "--av-lane-change-mode", "0", "--step-length", "0.1", "--duration", "180",
                                "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        std::map<std::string, std::vector<std::array<double, 3>>> by_vehicle;  // t, x, v
        for (const auto& row : read_rows(out / "timeseries.csv"))
            by_vehicle[row.at("vehicle")].push_back(
                {std::stod(row.at("t_s")), std::stod(row.at("position_m")), std::stod(row.at("speed_mps"))});
        for (const std::string id : {"red", "end"}) {
            const auto& rows = by_vehicle[id];
            ASSERT_GT(rows.size(), 100u) << controller << " " << id;
            double hardest_mps2 = 0, stop_x = -1;
            for (std::size_t k = 1; k < rows.size(); ++k) {
                hardest_mps2 = std::min(hardest_mps2, (rows[k][2] - rows[k - 1][2]) / (rows[k][0] - rows[k - 1][0]));
                if (stop_x < 0 && rows[k][2] < 0.1) stop_x = rows[k][1];
            }
            EXPECT_GE(hardest_mps2, -9.0 - 1e-6) << controller << " " << id << ": braked in a tick";
            EXPECT_GT(stop_x, 350.0) << controller << " " << id << " stopped far from the line (or never)";
            EXPECT_LT(stop_x, 400.0) << controller << " " << id;
        }
        EXPECT_GT(by_vehicle["red"].back()[1], 450.0) << controller << ": red drives on at green";
        // "fast" meets the drop of the limit from 15 to 8 m/s where lane b_0 starts (x = 404.8 m:
        // a_0's 396 m and the junction's 8.8 m lane) at no more than 8 m/s, braking at most
        // 9 m/s^2 (before: 13.8 m/s at that point, slowing on b_0 at its vType's decel).
        const auto& fast = by_vehicle["fast"];
        ASSERT_GT(fast.size(), 100u) << controller;
        double at_drop_mps = -1, hardest_mps2 = 0;
        for (std::size_t k = 1; k < fast.size(); ++k) {
            hardest_mps2 = std::min(hardest_mps2, (fast[k][2] - fast[k - 1][2]) / (fast[k][0] - fast[k - 1][0]));
            if (at_drop_mps < 0 && fast[k][1] >= 404.8) at_drop_mps = fast[k][2];
        }
        EXPECT_GE(hardest_mps2, -9.0 - 1e-6) << controller << ": fast braked in a tick";
        EXPECT_GT(at_drop_mps, 0.0) << controller << ": fast never reached the drop";
        EXPECT_LE(at_drop_mps, 8.0 * 1.01) << controller << ": fast at the drop of the limit";
    }
}

// A light turns yellow when the AV (its vType's decel 4.5 m/s^2, so it can stop for it) is 30 m
// before it at 11.9 m/s (slowing already for the 8 m/s limit beyond): the bridge's stop bound,
// the IDM term toward a standing leader at the line, braked it at up to 6.6-6.7 m/s^2 (a QA
// arterial's AVs: 9 m/s^2 for four ticks at each yellow onset, 21 m before the line at 13.9
// m/s); the bound is now never below the constant deceleration that stops the front 1 m short of
// the line: at most 2.85-3.0 m/s^2 here. Every controller stops before the line.
TEST(RoadStops, AnAvStoppingForAYellowLightBrakesNoHarderThanTheLineNeeds) {
    const fs::path dir = stops_scenario("road-stops-yellow");
    write_text(dir / "stops.tll.xml",
               "<tlLogics>\n    <tlLogic id=\"j\" type=\"static\" programID=\"yellow\" offset=\"0\">\n"
               "        <phase duration=\"14.9\" state=\"G\"/>\n        <phase duration=\"4\" state=\"y\"/>\n"
               "        <phase duration=\"300\" state=\"r\"/>\n    </tlLogic>\n</tlLogics>\n");
    std::string routes = read_file(dir / "stops.rou.xml");
    routes.replace(routes.find("decel=\"2.0\""), 11, "decel=\"4.5\"");
    write_text(dir / "stops.rou.xml", routes);
    // (FollowerStopper's default desired speed, 4 m/s, keeps it far from the line at the onset.)
    for (const std::string controller : {"pi_saturation", "lstm", "idm_sumo"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "stops.sumocfg").string(), "--av-ids", "red", "--controller", controller,
                                "--step-length", "0.1", "--duration", "40", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        std::vector<std::array<double, 3>> rows;  // t, x, v
        for (const auto& row : read_rows(out / "timeseries.csv"))
            if (row.at("vehicle") == "red")
                rows.push_back({std::stod(row.at("t_s")), std::stod(row.at("position_m")), std::stod(row.at("speed_mps"))});
        ASSERT_GT(rows.size(), 100u) << controller;
        double hardest_mps2 = 0;
        for (std::size_t k = 1; k < rows.size(); ++k)
            hardest_mps2 = std::min(hardest_mps2, (rows[k][2] - rows[k - 1][2]) / (rows[k][0] - rows[k - 1][0]));
        EXPECT_GE(hardest_mps2, -5.0) << controller << ": braking for the yellow light";
        EXPECT_LT(rows.back()[2], 0.1) << controller << ": stands at the red light";
        EXPECT_LT(rows.back()[1], 400.0) << controller << ": stopped before the line";
    }
}

// An AV of a low decel (1 m/s^2) meets a yellow 44 m before the line at 14.9 m/s: it cannot stop
// at its decel (110 m) but can at SUMO's tls.yellow.min-decel (3 m/s^2: 37 m), which SUMO's own
// drivers stop with. The bridge let it go on (its decel alone decided), the red caught it 6 m
// before the line at 10.4 m/s and it braked at 9 m/s^2 for 5 ticks (SUMO: emergency braking);
// now it stops for the yellow as SUMO's drivers do, at 2.6 m/s^2 at most, before the line.
TEST(RoadStops, AnAvOfALowDecelStopsForAYellowAsSumosDriversDo) {
    const fs::path dir = stops_scenario("road-stops-low-decel");
    write_text(dir / "stops.tll.xml",
               "<tlLogics>\n    <tlLogic id=\"j\" type=\"static\" programID=\"yellow\" offset=\"0\">\n"
               "        <phase duration=\"13.5\" state=\"G\"/>\n        <phase duration=\"3\" state=\"y\"/>\n"
               "        <phase duration=\"300\" state=\"r\"/>\n    </tlLogic>\n</tlLogics>\n");
    std::string routes = read_file(dir / "stops.rou.xml");
    routes.replace(routes.find("decel=\"2.0\""), 11, "decel=\"1.0\"");
    write_text(dir / "stops.rou.xml", routes);
    for (const std::string controller : {"pi_saturation", "lstm"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "stops.sumocfg").string(), "--av-ids", "red", "--controller", controller,
                                "--step-length", "0.1", "--duration", "40", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        const Trace red = trace_of(out / "timeseries.csv", "red");
        ASSERT_GT(red.rows, 100u) << controller;
        EXPECT_GE(red.hardest_mps2, -3.0 - 1e-6) << controller << ": braking for the yellow light";
        EXPECT_LT(red.last_speed_mps, 0.1) << controller << ": stands at the red light";
        EXPECT_LT(red.last_position_m, 396.0) << controller << ": stopped before the line";
    }
}

// Every controller copes with the cut-in: the AV's leader and gap switch in the same tick, no
// collision, and the run goes on until the network is empty.
TEST(RoadCutIn, LeaderAndGapSwitchTheSameTickAndEveryControllerCopes) {
    const fs::path dir = cutin_scenario("cutin");
    for (const std::string controller : {"idm", "follower_stopper", "pi_saturation", "linear_acc", "lstm"}) {
        SCOPED_TRACE(controller);
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--av-type", "auto", "--controller",
                                controller, "--phi", "pi/4", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const auto ts = read_rows(out / "timeseries.csv");
        std::map<std::string, std::map<std::string, std::string>> at;  // vehicle -> row, per tick
        std::string t_now, previous_leader;
        bool switched = false;
        int av_rows = 0;
        std::map<std::string, double> position;
        for (std::size_t k = 0; k < ts.size(); ++k) {
            if (ts[k].at("t_s") != t_now) {
                t_now = ts[k].at("t_s");
                position.clear();
                // Positions of every vehicle of this tick (rows of one tick are contiguous).
                for (std::size_t j = k; j < ts.size() && ts[j].at("t_s") == t_now; ++j)
                    position[ts[j].at("vehicle")] = std::stod(ts[j].at("position_m"));
            }
            const auto& row = ts[k];
            if (row.at("vehicle") != "av") continue;
            ++av_rows;
            EXPECT_EQ(row.at("role"), "av");
            const std::string leader = row.at("leader");
            if (!leader.empty()) {
                // The gap reported this tick is the leader's position this tick, minus its length.
                ASSERT_TRUE(position.count(leader)) << t_now;
                EXPECT_NEAR(std::stod(row.at("gap_m")), position[leader] - 5.0 - std::stod(row.at("position_m")), 0.02)
                    << "t = " << t_now << " leader " << leader;
            }
            if (previous_leader == "lead0" && leader == "cutter") switched = true;
            if (!leader.empty()) previous_leader = leader;
        }
        EXPECT_TRUE(switched) << "the cutter never cut in ahead of the AV";
        EXPECT_GT(av_rows, 100);
        const std::string manifest = read_file(out / "manifest.json");
        EXPECT_EQ(manifest.find("\"av_leader_changes\": 0,"), std::string::npos) << manifest;
        EXPECT_NE(manifest.find("\"avs\": 1,"), std::string::npos) << manifest;
        // Departures and arrivals: the four vehicles, each with its own time in the network.
        const auto summary = read_rows(out / "summary.csv");
        ASSERT_EQ(summary.size(), 4u);
        std::map<std::string, std::map<std::string, std::string>> by_id;
        for (const auto& row : summary) by_id[row.at("vehicle")] = row;
        EXPECT_EQ(by_id.at("av").at("role"), "av");
        EXPECT_EQ(by_id.at("cutter").at("role"), "human");
        EXPECT_NEAR(std::stod(by_id.at("cutter").at("depart_s")), 2.0, 0.05);
        EXPECT_NEAR(std::stod(by_id.at("late").at("depart_s")), 20.0, 0.05);
        for (const auto& [id, row] : by_id) {
            EXPECT_EQ(row.at("collisions"), "0") << id;
            ASSERT_FALSE(row.at("arrive_s").empty()) << id << " did not arrive";
            const double in_network = std::stod(row.at("arrive_s")) - std::stod(row.at("depart_s"));
            EXPECT_NEAR(std::stod(row.at("time_in_network_s")), in_network, 0.05) << id;
        }
        // The run ended when the network was empty, not at the first arrival.
        double last_arrival = 0;
        for (const auto& [id, row] : by_id) last_arrival = std::max(last_arrival, std::stod(row.at("arrive_s")));
        EXPECT_NEAR(std::stod(ts.back().at("t_s")), last_arrival - 0.033, 0.07);
    }
}

// Scheduled stops of a user's AVs (tests/bridge/sumo_cutin/sched.*): "bus" at the bus stop "bs"
// (lane b_0, 250-270 m, 10 s), "car" at a lane position (b_0, endPos 400 m, 5 s). SUMO's stop-output
// says where and how long each stood. Before, the controllers did not see such stops: the bus drove
// past its stop at 20 m/s and SUMO stopped it at the end of its route in one tick. Now the engine
// reports the next stop (RoadVehicle::scheduled_stop_m) and the bridge drives the AV up to it.
TEST(RoadStops, AvsDriveUpToTheirScheduledStops) {
    const fs::path dir = hand_written_scenario("cutin", "road-scheduled-stops", {"sched.rou.xml", "sched.add.xml", "sched.sumocfg"});
    for (const std::string controller : {"idm_sumo", "pi_saturation", "lstm", "linear_acc"}) {
        SCOPED_TRACE(controller);
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "sched.sumocfg").string(), "--av-ids", "bus,car", "--controller",
                                controller, "--step-length", "0.1", "--sumo-output", "stop-output", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        std::map<std::string, std::pair<double, double>> last;  // vehicle -> t, v
        double hardest_mps2 = 0;
        for (const auto& row : read_rows(out / "timeseries.csv")) {
            if (row.at("role") != "av") continue;
            const double t = std::stod(row.at("t_s")), v = std::stod(row.at("speed_mps"));
            const auto it = last.find(row.at("vehicle"));
            if (it != last.end()) hardest_mps2 = std::min(hardest_mps2, (v - it->second.second) / (t - it->second.first));
            last[row.at("vehicle")] = {t, v};
        }
        EXPECT_GE(hardest_mps2, -9.0 - 1e-6) << "braked in a tick";
        const std::string stops = read_file(out / "sumo" / "stop.xml");
        const auto attribute = [&](const std::string& id, const std::string& name) {
            const auto at = stops.find("<stopinfo id=\"" + id + "\"");
            if (at == std::string::npos) return std::nan("");
            const auto from = stops.find(" " + name + "=\"", at) + name.size() + 3;
            return std::stod(stops.substr(from, stops.find('"', from) - from));
        };
        EXPECT_GE(attribute("bus", "pos"), 250.0) << stops;
        EXPECT_LE(attribute("bus", "pos"), 270.0) << stops;
        EXPECT_NEAR(attribute("bus", "ended") - attribute("bus", "started"), 10.0, 0.15) << stops;
        EXPECT_NEAR(attribute("car", "pos"), 400.0, 0.3) << stops;
        EXPECT_NEAR(attribute("car", "ended") - attribute("car", "started"), 5.0, 0.15) << stops;
        for (const auto& row : read_rows(out / "summary.csv")) {
            EXPECT_EQ(row.at("collisions"), "0") << row.at("vehicle");
            EXPECT_FALSE(row.at("arrive_s").empty()) << row.at("vehicle") << " did not arrive";
        }
    }
}

// A minor road crossing a main road (tests/bridge/sumo_junction: 1000 veh/h on the main road, the
// minor road's vType "minor" the AVs). Under speedMode 24 alone SUMO left the yielding to the
// controllers, which see only their leader: every AV crossed at full speed into the main road's
// traffic (6 collisions in this network, --av-speed-mode 24 below). Now the first AV in line before
// such a link gets SUMO's safe speed (sumo_engine_impl.inc update_yielding) and waits for a gap as
// SUMO's drivers do. Junction collisions are counted (SUMO's collision.check-junctions).
TEST(RoadJunction, AvsOnAMinorRoadYieldToTheMainRoad) {
    const fs::path dir = hand_written_scenario("junction", "road-junction");
    double hardest_mps2 = 0;  // the AVs' hardest braking in the last run
    const auto collisions = [&](const std::string& controller, const std::vector<std::string>& extra) {
        hardest_mps2 = 0;
        const fs::path out = dir / (controller + std::to_string(extra.size()));
        std::vector<std::string> args{"run", "--sumocfg", (dir / "junction.sumocfg").string(), "--av-type", "minor",
                                      "--controller", controller, "--sumo-arg=--collision.check-junctions=true",
                                      "--sumo-output", "collision-output", "--out", out.string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
        const std::string records = read_file(out / "sumo" / "collision.xml");
        int n = 0;
        for (auto at = records.find("<collision "); at != std::string::npos; at = records.find("<collision ", at + 1)) ++n;
        double longest_wait_s = 0;
        std::map<std::string, std::pair<double, double>> at_s;  // AV -> last t, time standing so far
        for (const auto& row : read_rows(out / "timeseries.csv")) {
            if (row.at("role") != "av") continue;
            hardest_mps2 = std::min(hardest_mps2, std::stod(row.at("accel_mps2")));
            const double t = std::stod(row.at("t_s"));
            const auto [it, first] = at_s.emplace(row.at("vehicle"), std::pair<double, double>{t, 0.0});
            if (!first && std::stod(row.at("speed_mps")) < 0.1) it->second.second += t - it->second.first;
            it->second.first = t;
            longest_wait_s = std::max(longest_wait_s, it->second.second);
        }
        return std::pair<int, double>{n, longest_wait_s};
    };
    // No AV brakes beyond its vType's emergencyDecel (9 m/s^2): SUMO's safe speed, which AVs behind
    // a queue at the link get, cut a pi_saturation AV coming up at 13.89 m/s from its controller's
    // speed by -17 m/s^2 in one tick when it came on (linear_acc -13; a break-it review); now it
    // comes on once it brakes no harder than decel (queued_bits_now), measured -5.9 at most.
    for (const std::string controller : {"idm_sumo", "pi_saturation", "lstm", "linear_acc"}) {
        const auto [n, wait_s] = collisions(controller, {});
        EXPECT_EQ(n, 0) << controller;
        EXPECT_GT(wait_s, 10.0) << controller << ": no AV waited for a gap";
        EXPECT_GE(hardest_mps2, -9.0) << controller << ": an AV braked beyond its emergencyDecel";
    }
    EXPECT_GT(collisions("idm_sumo", {"--av-speed-mode", "24"}).first, 0) << "speedMode 24 alone: the AVs do not yield";
}

// The same junction with its network gzipped (junction.net.xml.gz), which SUMO reads as it reads
// the plain file. The yield links were read from the file as plain text, so none was found: no AV
// stopped, and main-road humans braked at 9 m/s^2 (a break-it review: 0 of 20 AVs stopping, 27
// emergency-braking warnings; on a gzipped roundabout 2 collisions, none with the plain file).
TEST(RoadJunction, AvsYieldOnAGzippedNetworkAsOnThePlainOne) {
    const fs::path dir = hand_written_scenario("junction", "road-junction-gz");
    ASSERT_EQ(std::system(("gzip " + (dir / "junction.net.xml").string()).c_str()), 0);
    std::string cfg = read_file(dir / "junction.sumocfg");
    cfg.replace(cfg.find("junction.net.xml"), 16, "junction.net.xml.gz");
    write_text(dir / "gz.sumocfg", cfg);
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "gz.sumocfg").string(), "--av-type", "minor", "--controller", "idm_sumo",
                            "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::set<std::string> stopped;
    double hardest_mps2 = 0;
    for (const auto& row : read_rows(out / "timeseries.csv")) {
        if (row.at("role") == "av" && std::stod(row.at("speed_mps")) < 0.1) stopped.insert(row.at("vehicle"));
        if (row.at("role") == "human") hardest_mps2 = std::min(hardest_mps2, std::stod(row.at("accel_mps2")));
    }
    EXPECT_GE(stopped.size(), 5u) << "AVs that stopped at the yield line";
    EXPECT_GT(hardest_mps2, -4.5) << "a main-road human braked this hard for an AV";
    // The same file truncated: SUMO says "unexpected end of input" and names no file (a break-it
    // review); the message names it.
    const std::string bytes = read_file(dir / "junction.net.xml.gz");
    write_text(dir / "junction.net.xml.gz", bytes.substr(0, bytes.size() / 2));
    const auto cut = run_cli({"run", "--sumocfg", (dir / "gz.sumocfg").string(), "--out", (dir / "cut").string()});
    EXPECT_EQ(cut.exit_code, 2) << cut.err;
    EXPECT_NE(cut.err.find("(" + (dir / "junction.net.xml.gz").string() + ": cannot read"), std::string::npos) << cut.err;
}

// libsumo's getLeader reports a vehicle inside a junction that is not on the AV's own way through
// it (a crossing one, or one turning off ahead) as its leader at a gap of 0 (SUMO's own value
// measures to a conflict point and is clamped), and the controllers braked to a standstill for it
// in one tick: with the test junction as an all-way stop, 54 AV ticks braking harder than 4.5
// m/s^2 for pi_saturation, 40 for lstm, 2 for idm_sumo (53, 23 and 2 of them at 8.5 m/s^2 or
// more; SUMO's humans there brake at most 3.1 m/s^2, their vType's decel being 3). Now such a junction foe is no leader of the AV and
// SUMO's safe speed, which knows how to pass it, holds while it is there (sumo_engine_impl.inc
// junction_foe): no AV brakes harder than 1.5 x its vType's decel (measured: at most 3.0).
TEST(RoadJunction, AvsDoNotBrakeHardForAVehicleCrossingTheJunction) {
    const fs::path dir = hand_written_scenario("junction", "road-junction-foe");
    std::string nodes = read_file(dir / "junction.nod.xml");
    nodes.replace(nodes.find("type=\"priority\""), 15, "type=\"allway_stop\"");
    write_text(dir / "junction.nod.xml", nodes);
    build_net(dir, "junction");
    for (const std::string controller : {"pi_saturation", "lstm", "idm_sumo"}) {
        const fs::path out = dir / controller;
        const auto r = run_cli({"run", "--sumocfg", (dir / "junction.sumocfg").string(), "--av-type", "minor", "--controller",
                                controller, "--sumo-arg=--collision.check-junctions=true", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        std::map<std::string, std::pair<double, double>> last;  // vehicle -> t, v
        int hard_ticks = 0, av_rows = 0;
        for (const auto& row : read_rows(out / "timeseries.csv")) {
            if (row.at("role") != "av") continue;
            ++av_rows;
            const double t = std::stod(row.at("t_s")), v = std::stod(row.at("speed_mps"));
            const auto it = last.find(row.at("vehicle"));
            if (it != last.end() && (v - it->second.second) / (t - it->second.first) < -4.5) ++hard_ticks;
            last[row.at("vehicle")] = {t, v};
        }
        EXPECT_GT(av_rows, 1000) << controller;
        EXPECT_EQ(hard_ticks, 0) << controller << ": AV ticks braking harder than 4.5 m/s^2";
    }
}

// The first AV in line before a link where it must yield is driven by SUMO's own driver until it
// has left the junction (sumo_engine_impl.inc update_yielding): under SUMO's cap alone it started
// from the line at its controller's acceleration (1 m/s^2 for idm_sumo; SUMO's drivers 2.6), SUMO
// stopped it again when the gap closed, and the AVs' trips from the minor road of this priority
// cross took 1.80 x (idm_sumo) and 1.71 x (lstm) the humans', 48 and 46 of the 70 arriving in the
// humans-only run. Now 1.33 x and 1.26 x, 62 and 63 arriving (the AVs queued behind the first keep
// their controllers, which start more slowly than SUMO's drivers).
TEST(RoadJunction, AvsOnAMinorRoadCrossNearlyAsSoonAsSumosDriversWould) {
    const fs::path dir = hand_written_scenario("cross", "road-junction-cross");
    const auto minor_trips = [&](const std::string& name, std::vector<std::string> extra) {
        std::vector<std::string> args{"run", "--sumocfg", (dir / "cross.sumocfg").string(), "--out", (dir / name).string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
        double sum_s = 0;
        int arrived = 0;
        for (const auto& row : read_rows(dir / name / "summary.csv")) {
            const std::string flow = row.at("vehicle").substr(0, 2);
            if ((flow != "sn" && flow != "ns") || row.at("arrive_s").empty()) continue;
            sum_s += std::stod(row.at("time_in_network_s"));
            ++arrived;
        }
        return std::pair<int, double>{arrived, arrived ? sum_s / arrived : 0.0};
    };
    const auto [humans, human_trip_s] = minor_trips("humans", {"--penetration", "0"});
    ASSERT_GT(humans, 50);
    for (const std::string controller : {"idm_sumo", "lstm"}) {
        const auto [avs, av_trip_s] = minor_trips(controller, {"--av-type", "minor", "--controller", controller});
        EXPECT_GE(avs, 0.8 * humans) << controller << ": AVs arriving from the minor road";
        EXPECT_LE(av_trip_s, 1.5 * human_trip_s) << controller << ": the AVs' mean trip [s] against the humans' " << human_trip_s;
    }
}

// An AV that has to leave its lane for its route is driven by SUMO's own driver from 200 m + its
// stopping distance before the lane's end until it has changed lanes (sumo_engine_impl.inc
// hand_over): SUMO's lane-change model slows its drivers to find a gap, which the controller's
// speed overrode. On this road, whose lane 0 closes to cars, 20 % AVs let through 223 / 216 / 228
// / 200 vehicles in 500 s (seeds 1-4; 0.90 x the humans-only 961 in all) where humans alone let
// 242 / 236 / 242 / 241; now 238 / 224 / 233 / 240 (0.97 x).
TEST(RoadLaneChange, AvsLeaveALaneThatClosesAsSumosDriversDo) {
    const fs::path dir = hand_written_scenario("closed", "road-lane-closed");
    const auto arrived = [&](const std::string& name, const std::string& penetration, const std::string& seed) {
        const auto r = run_cli({"run", "--sumocfg", (dir / "closed.sumocfg").string(), "--penetration", penetration,
                                "--seed", seed, "--out", (dir / name).string()});
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
        int n = 0;
        for (const auto& row : read_rows(dir / name / "summary.csv")) n += row.at("arrive_s").empty() ? 0 : 1;
        return n;
    };
    int humans = 0, with_avs = 0;
    for (const std::string seed : {"1", "2", "3", "4"}) {
        humans += arrived("humans-" + seed, "0", seed);
        with_avs += arrived("avs-" + seed, "0.2", seed);
    }
    ASSERT_GT(humans, 900);
    EXPECT_GE(with_avs, 0.95 * humans) << "vehicles through with 20 % AVs, against " << humans << " with humans only";
}

// A vehicle that has to change into an AV's lane for its route, and that SUMO holds back for the
// AV, was never let in: SUMO's lane-change model asks its drivers to fall back for it, the AV's
// controller sees only its own lane. On this merge, with every main-road car an AV, the ramp cars
// stood at the end of their lane (idm_sumo, seed 1: 13 of 25 through, 3488 s standing; lstm: 638
// s); a QA weaving section broke down that way. Now the engine reports such a vehicle
// (RoadVehicle::merge_gap_m) and the loop lets the AV fall back for it at up to 3 m/s^2.
TEST(RoadMerge, AvsLetAVehicleThatMustChangeIntoTheirLaneIn) {
    const fs::path dir = hand_written_scenario("merge", "road-merge");
    struct Ramp {
        int cars = 0, arrived = 0;
        double standing_s = 0.0, av_min_accel_mps2 = 0.0;
    };
    const auto run = [&](const std::string& name, std::vector<std::string> extra) {
        std::vector<std::string> args{"run", "--sumocfg", (dir / "merge.sumocfg").string(), "--seed", "1",
                                      "--out", (dir / name).string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
        Ramp ramp;
        for (const auto& row : read_rows(dir / name / "summary.csv"))
            if (row.at("vehicle").rfind("r.", 0) == 0) {
                ++ramp.cars;
                ramp.arrived += row.at("arrive_s").empty() ? 0 : 1;
            }
        std::map<std::string, std::pair<double, double>> last;  // vehicle -> t, v
        for (const auto& row : read_rows(dir / name / "timeseries.csv")) {
            const double t = std::stod(row.at("t_s")), v = std::stod(row.at("speed_mps"));
            const auto [it, first] = last.emplace(row.at("vehicle"), std::pair<double, double>{t, v});
            if (!first) {
                if (row.at("vehicle").rfind("r.", 0) == 0 && v < 0.1) ramp.standing_s += t - it->second.first;
                if (row.at("role") == "av")
                    ramp.av_min_accel_mps2 = std::min(ramp.av_min_accel_mps2, (v - it->second.second) / (t - it->second.first));
                it->second = {t, v};
            }
        }
        return ramp;
    };
    const Ramp humans = run("humans", {"--penetration", "0"});
    ASSERT_EQ(humans.cars, 25);
    EXPECT_EQ(humans.arrived, 25);
    const Ramp idm = run("idm_sumo", {"--av-type", "main", "--penetration", "1", "--controller", "idm_sumo"});
    EXPECT_EQ(idm.arrived, humans.arrived);
    EXPECT_LT(idm.standing_s, 30.0) << "ramp cars' time standing behind AVs (humans only: " << humans.standing_s << " s)";
    EXPECT_GT(idm.av_min_accel_mps2, -4.5) << "the AVs let them in without hard braking";
    const Ramp lstm = run("lstm", {"--av-type", "main", "--penetration", "1", "--controller", "lstm"});
    EXPECT_EQ(lstm.arrived, humans.arrived);
    EXPECT_LT(lstm.standing_s, 100.0) << "ramp cars' time standing behind LSTM AVs";
}

// --fcd-output was checked against the run's own folder only: naming one of the run's inputs
// replaced it with the FCD file (a README review: --config, --lead-profile, --idm-params,
// --sumocfg, exit 0 each). Now each of them, and a file the sumocfg names, is refused, exit 2, and
// the file is left as it was.
TEST(RunCli, FcdOutputNeverReplacesAnInputOfTheRun) {
    const fs::path dir = cutin_scenario("fcd-inputs");
    const std::string source = std::string(L2D_SOURCE_DIR) + "/data/";
    fs::copy_file(source + "lead_profiles/synthetic_smooth.csv", dir / "lead.csv");
    fs::copy_file(source + "idm_params/openacc_part22.csv", dir / "idm.csv");
    write_text(dir / "run.cfg", "duration = 2\n");
    const std::string cfg = (dir / "cutin.sumocfg").string();
    const std::vector<std::pair<std::vector<std::string>, fs::path>> cases{
        {{"--config", (dir / "run.cfg").string()}, dir / "run.cfg"},
        {{"--lead-profile", (dir / "lead.csv").string(), "--duration", "2"}, dir / "lead.csv"},
        {{"--idm-params", (dir / "idm.csv").string(), "--duration", "2"}, dir / "idm.csv"},
        {{"--sumocfg", cfg, "--duration", "2"}, cfg},
        {{"--sumocfg", cfg, "--duration", "2"}, dir / "cutin.rou.xml"},
    };
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const std::string before = read_file(cases[k].second);
        std::vector<std::string> args{"run", "--out", (dir / ("out" + std::to_string(k))).string(), "--fcd-output",
                                      cases[k].second.string()};
        args.insert(args.end(), cases[k].first.begin(), cases[k].first.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << "case " << k << ": " << r.err;
        EXPECT_NE(r.err.find("is an input ("), std::string::npos) << "case " << k << ": " << r.err;
        EXPECT_EQ(read_file(cases[k].second), before) << "case " << k;
        EXPECT_FALSE(fs::exists(dir / ("out" + std::to_string(k)))) << "case " << k;
    }
}

// A user's sumocfg that names its own outputs had them written beside it, outside --out (parallel
// sweep points wrote one file and left it invalid XML), and SUMO's warnings were switched off: a
// route file out of departure order lost its vehicles without a word (a break-it review: 12 of 14
// dropped, exit 0). Now the outputs go into OUT/sumo/ and the warnings into OUT/sumo/warnings.log,
// with a line on stderr. A vehicle parked off the lanes had SUMO's invalid-value numbers as its
// position and lane (-1073741824); they are an empty cell and -1 now ("parker", an AV).
TEST(RunCli, AUserSumocfgsOutputsAndWarningsGoIntoTheRunFolder) {
    const fs::path dir = cutin_scenario("sumocfg-outputs");
    write_text(dir / "more.rou.xml", R"(<routes>
    <vehicle id="x5" type="human" route="ab" depart="5" departLane="0"/>
    <vehicle id="x1" type="human" route="ab" depart="1" departLane="0"/>
    <vehicle id="parker" type="human" route="ab" depart="6" departLane="1"><stop parkingArea="pa" duration="20"/></vehicle>
</routes>)");
    // Outputs an additional file declares went beside it, outside --out (a break-it review: a
    // sweep's points all wrote one edgedata.xml, invalid XML); now into OUT/sumo/ too.
    fs::create_directories(dir / "inc");
    write_text(dir / "park.add.xml", R"(<additional><parkingArea id="pa" lane="a_1" startPos="150" endPos="180" roadsideCapacity="2"/>
    <inductionLoop id="d1" lane="a_0" pos="100" period="10" file="e1.xml"/><edgeData id="ed" period="20" file="edges.xml"/>
    <include href="inc/more.add.xml"/>
</additional>)");
    write_text(dir / "inc" / "more.add.xml", R"(<additional><laneData id="ld" period="20" file="lanes.xml"/></additional>)");
    write_text(dir / "own.sumocfg", R"(<configuration>
  <input><net-file value="cutin.net.xml"/><route-files value="cutin.rou.xml,more.rou.xml"/><additional-files value="park.add.xml"/></input>
  <output><tripinfo-output value="my_trips.xml"/><output-prefix value="exp1_"/></output>
</configuration>)");
    const fs::path out = dir / "out";
    // "av, parker": blanks around an id are dropped (a break-it review: " parker" never came, and
    // parker drove as a human).
    const auto r = run_cli({"run", "--sumocfg", (dir / "own.sumocfg").string(), "--av-ids", "av, parker", "--timeseries-dt", "0.5",
                            "--timespace-every", "0.5", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / "my_trips.xml"));
    EXPECT_FALSE(fs::exists(dir / "e1.xml"));
    EXPECT_FALSE(fs::exists(dir / "edges.xml"));
    EXPECT_NE(read_file(out / "sumo" / "e1.xml").find("<interval "), std::string::npos);
    EXPECT_NE(read_file(out / "sumo" / "edges.xml").find("<edge id=\"a\""), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "inc" / "lanes.xml"));  // an included file's output too
    EXPECT_NE(read_file(out / "sumo" / "lanes.xml").find("<lane id=\"a_0\""), std::string::npos);
    EXPECT_NE(read_file(out / "sumo" / "tripinfo.xml").find("<tripinfo "), std::string::npos);
    const std::string warnings = read_file(out / "sumo" / "warnings.log");
    EXPECT_NE(warnings.find("'x1'"), std::string::npos) << warnings;
    EXPECT_NE(r.err.find("SUMO reported"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find((out / "sumo" / "warnings.log").string()), std::string::npos) << r.err;
    // The sumocfg's output-prefix renamed every output and SUMO's log (a break-it review: no
    // sumo/tripinfo.xml, and the warnings were not said): replaced by "", and said.
    EXPECT_NE(r.err.find("own.sumocfg's output-prefix 'exp1_' is replaced by ''"), std::string::npos) << r.err;
    for (const auto& entry : fs::recursive_directory_iterator(out))
        EXPECT_EQ(entry.path().filename().string().find("exp1_"), std::string::npos) << entry.path();
    // The parked AV's rows: no position, lane -1, never SUMO's -1073741824.
    const std::string ts = read_file(out / "timeseries.csv");
    EXPECT_EQ(ts.find("-1073741"), std::string::npos);
    EXPECT_NE(ts.find(",parker,av,,0,0,"), std::string::npos) << "a parked row with an empty position";
    // timespace.csv says it the same way (it wrote "nan").
    const std::string space = read_file(out / "timespace.csv");
    EXPECT_NE(space.find(",parker,,0.0000,-1\n"), std::string::npos) << "a parked row with an empty position";
    EXPECT_EQ(space.find("nan"), std::string::npos);
}

// Two more outputs an additional file declares: a timedEvent's dest (SaveTLSStates) and an actuated
// light's <param key="file"> (its detectors). Their copy in the run's scratch folder resolved them
// there, and they were deleted with it, without a word (a break-it review on SUMO's game
// networks, which all load such a file). Now they are in OUT/sumo/ with the others.
TEST(RunCli, ATrafficLightsOutputsGoIntoTheRunFolder) {
    const fs::path dir = stops_scenario("sumocfg-tls-outputs");
    write_text(dir / "act.add.xml", R"(<additional>
  <tlLogic id="j" type="actuated" programID="act" offset="0"><param key="file" value="tls_detectors.xml"/>
    <phase duration="20" minDur="5" maxDur="40" state="G"/><phase duration="4" state="y"/><phase duration="20" state="r"/></tlLogic>
  <timedEvent type="SaveTLSStates" source="j" dest="tls_states.xml"/>
</additional>)");
    write_text(dir / "act.sumocfg", R"(<configuration><input><net-file value="stops.net.xml"/><route-files value="stops.rou.xml"/>
  <additional-files value="stops.tll.xml,act.add.xml"/></input><time><end value="120"/></time></configuration>)");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "act.sumocfg").string(), "--no-timeseries", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(read_file(out / "sumo" / "tls_states.xml").find("<tlsState "), std::string::npos);
    EXPECT_NE(read_file(out / "sumo" / "tls_detectors.xml").find("<interval "), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "tls_states.xml"));
    EXPECT_FALSE(fs::exists(dir / "tls_detectors.xml"));
}

// SUMO's outputs whose option is not named *-output (a break-it review: device.ssm.file and
// save-state.files wrote beside the sumocfg or where --sumo-arg named them, every sweep point into
// one file): a sumocfg's go into OUT/sumo/ by their own names, SSM devices and save-state.times
// switched on alone write there too, and --sumo-arg naming such a file is refused.
TEST(RunCli, OutputsNotNamedOutputGoIntoTheRunFolder) {
    const fs::path dir = cutin_scenario("sumocfg-other-outputs");
    write_text(dir / "ssm.sumocfg", R"(<configuration>
  <input><net-file value="cutin.net.xml"/><route-files value="cutin.rou.xml"/></input><time><end value="20"/></time>
  <device.ssm.probability value="1"/><device.ssm.file value="my_ssm.xml"/>
  <device.rerouting.probability value="1"/><device.rerouting.output value="my_rerouting.xml"/>
</configuration>)");
    const fs::path out = dir / "out";
    auto r = run_cli({"run", "--sumocfg", (dir / "ssm.sumocfg").string(), "--no-timeseries", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / "my_ssm.xml"));
    EXPECT_FALSE(fs::exists(dir / "my_rerouting.xml"));
    EXPECT_NE(read_file(out / "sumo" / "ssm.xml").find("<SSMLog"), std::string::npos);
    EXPECT_TRUE(fs::is_regular_file(out / "sumo" / "rerouting.xml"));
    // Switched on alone, from the command line, in a working folder of its own.
    const fs::path cwd = dir / "cwd";
    fs::create_directories(cwd);
    const std::string cmd = "cd '" + cwd.string() + "' && '" + std::string(L2D_CLI) + "' run --sumocfg ../cutin.sumocfg --duration 20 --step-length 0.1 " +
                            "--no-timeseries --sumo-arg=--device.ssm.probability=1 --sumo-arg=--save-state.times=10 --out ../out2 " +
                            "> ../log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "log");
    EXPECT_TRUE(fs::is_empty(cwd)) << "SUMO wrote into the working folder";
    // SUMO's warnings while it steps (here: an SSM device without measures, per vehicle) are in
    // sumo/warnings.log and counted on stderr, not echoed there (a break-it review: a jam's 18
    // teleport warnings flooded the terminal).
    EXPECT_EQ(read_file(dir / "log").find("Warning:"), std::string::npos) << read_file(dir / "log");
    EXPECT_NE(read_file(dir / "log").find("SUMO reported"), std::string::npos) << read_file(dir / "log");
    EXPECT_NE(read_file(dir / "out2" / "sumo" / "warnings.log").find("No measures specified for ssm device"), std::string::npos);
    EXPECT_NE(read_file(dir / "out2" / "sumo" / "ssm.xml").find("<SSMLog"), std::string::npos);
    EXPECT_TRUE(fs::is_regular_file(dir / "out2" / "sumo" / "state_10.00.xml.gz"));
    // Named through --sumo-arg, or save-state.files in a sumocfg: exit 2, nothing written.
    r = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--sumo-arg=--device.ssm.file=/tmp/x.xml", "--out",
                 (dir / "out3").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("the run writes SSM output into OUT/sumo/ssm.xml"), std::string::npos) << r.err;
    write_text(dir / "state.sumocfg", R"(<configuration>
  <input><net-file value="cutin.net.xml"/><route-files value="cutin.rou.xml"/></input>
  <save-state.times value="10"/><save-state.files value="mine.xml"/></configuration>)");
    r = run_cli({"run", "--sumocfg", (dir / "state.sumocfg").string(), "--out", (dir / "out3").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("save-state.files names files outside the run's --out"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out3"));
}

// A break-it review: a vType with accel="nan" made SUMO assert in MSCFModel and abort (exit 134),
// leaving the run's lock and staging folder. It is exit 2 naming the file, the vType and the
// attribute, before the first step; a vType named "nan" is fine.
TEST(RunCli, AVTypeAttributeThatIsNotANumberIsRefused) {
    const fs::path dir = cutin_scenario("vtype-nan");
    // A vehicle of it at t = 0 (inserted in the engine's first step: SUMO hung there, 9.5 CPU
    // minutes, a review of the change); string attributes that read "nan" are fine.
    write_text(dir / "odd.rou.xml", R"(<routes>
    <vType id="nan" accel="1" decel="4.5" imgFile="nan.png"/>
    <vTypeDistribution id="mix" vTypes="nan"/>
    <vType id="odd" accel="1" sigma="0"
           decel="NaN"/>
    <vehicle id="x" type="odd" route="ab" depart="0" departLane="0"/>
</routes>)");
    write_text(dir / "odd.sumocfg", R"(<configuration><input><net-file value="cutin.net.xml"/>
  <route-files value="cutin.rou.xml,odd.rou.xml"/></input><time><end value="20"/></time></configuration>)");
    const auto r = run_cli({"run", "--sumocfg", (dir / "odd.sumocfg").string(), "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find((dir / "odd.rou.xml").string() + ": vType 'odd': decel is not a number"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    write_text(dir / "odd.rou.xml", read_file(dir / "odd.rou.xml").replace(read_file(dir / "odd.rou.xml").find("NaN"), 3, "4.5"));
    const auto fine = run_cli({"run", "--sumocfg", (dir / "odd.sumocfg").string(), "--no-timeseries", "--out", (dir / "out").string()});
    EXPECT_EQ(fine.exit_code, 0) << fine.err;
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().rfind(".out.", 0), std::string::npos) << e.path() << " left behind";
}

// A break-it review: an AV whose vType brakes at most 0.01 m/s^2 (emergencyDecel) kept the safety
// filter's gaps for 6 m/s^2, the bridge floored its commands at 0.01, and it drove into a leader
// stopped at a scheduled stop (exit 3, gap -104 m; SUMO's own driver of that vType did not). The
// filter assumes at most what the vehicle can brake: no collision, for a law that ignores it too.
TEST(RunCli, AnAvThatCanHardlyBrakeKeepsTheGapItNeeds) {
    const fs::path dir = fresh_dir("low-decel");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="A" x="0" y="0"/><node id="B" x="600" y="0"/><node id="C" x="1200" y="0"/></nodes>)",
                              R"(<edges><edge id="AB" from="A" to="B" numLanes="1" speed="25"/>
  <edge id="BC" from="B" to="C" numLanes="1" speed="25"/></edges>)"));
    write_text(dir / "r.rou.xml", R"(<routes><vType id="odd" decel="0.01" emergencyDecel="0.01" sigma="0"/>
  <vehicle id="lead" depart="0"><route edges="AB BC"/><stop lane="AB_0" endPos="500" duration="20"/></vehicle>
  <vehicle id="av1" type="odd" depart="2"><route edges="AB BC"/></vehicle></routes>)");
    write_text(dir / "a.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="150"/><step-length value="0.1"/></time></configuration>)");
    const auto r = run_cli({"run", "--sumocfg", (dir / "a.sumocfg").string(), "--av-ids", "av1", "--controller", "idm_sumo",
                            "--timeseries-dt", "off", "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("collision"), std::string::npos) << r.err;
}

// SUMO 1.15 aborts (an assertion in MSVehicle, exit 134, the staging folder left) in the step
// after an EIDM vehicle's speed is set under a speedMode without its safe speed, as the AVs' 24
// (a break-it review). Such an AV is refused, exit 2, naming the file and vType, whichever way the
// vType names its model (attribute, child element, or the sumocfg's carfollow.model); an EIDM
// human, and the AV under --av-speed-mode 25, drive.
// A break-it review: a vType of the SL2015 lane changer without SUMO's sublane model made SUMO 1.15
// abort on an assertion (MSLCM_LC2013::inform) once its vehicles met LC2013 ones, humans alone
// too (exit 134, the staging folder left). Exit 2 naming the file and vType, before the first
// step; with --sumo-arg=--lateral-resolution it runs.
TEST(RunCli, AnSl2015VTypeWithoutTheSublaneModelIsRefusedNamingItsFile) {
    const fs::path dir = cutin_scenario("sl2015");
    write_text(dir / "sl.rou.xml", R"(<routes><vType id="sub" sigma="0" laneChangeModel="SL2015"/>
  <vehicle id="s" type="sub" route="ab" depart="0" departLane="0"/></routes>)");
    write_text(dir / "sl.sumocfg", R"(<configuration><input><net-file value="cutin.net.xml"/>
  <route-files value="cutin.rou.xml,sl.rou.xml"/></input><time><end value="10"/></time></configuration>)");
    auto r = run_cli({"run", "--sumocfg", (dir / "sl.sumocfg").string(), "--no-timeseries", "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find((dir / "sl.rou.xml").string() + ": vType 'sub': laneChangeModel SL2015 needs SUMO's sublane model"),
              std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos) << e.path() << " left behind";
    r = run_cli({"run", "--sumocfg", (dir / "sl.sumocfg").string(), "--sumo-arg=--lateral-resolution=0.8", "--no-timeseries",
                 "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(RunCli, AnAvOfAnEidmVTypeIsRefusedNamingItsFile) {
    const fs::path dir = fresh_dir("eidm-av");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="A" x="0" y="0"/><node id="B" x="2000" y="0"/></nodes>)",
                              R"(<edges><edge id="AB" from="A" to="B" numLanes="1" speed="30"/></edges>)"));
    write_text(dir / "r.rou.xml", R"(<routes><vType id="attr" carFollowModel="EIDM"/>
  <vType id="child">
    <carFollowing-EIDM tau="1.2"/>
  </vType>
  <vType id="plain"/>
  <vehicle id="a" type="attr" depart="0"><route edges="AB"/></vehicle>
  <vehicle id="c" type="child" depart="3"><route edges="AB"/></vehicle>
  <vehicle id="p" type="plain" depart="6"><route edges="AB"/></vehicle></routes>)");
    const std::string time = R"(<time><end value="40"/><step-length value="0.1"/></time>)";
    write_text(dir / "a.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>)" +
                                      time + "</configuration>");
    write_text(dir / "g.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>)" +
                                      time + R"(<processing><carfollow.model value="EIDM"/></processing></configuration>)");
    const auto run = [&](const std::string& cfg, const std::string& ids, const std::string& out,
                         std::vector<std::string> extra = {}) {
        std::vector<std::string> args{"run", "--sumocfg", (dir / cfg).string(), "--av-ids", ids, "--no-timeseries",
                                      "--out", (dir / out).string()};
        args.insert(args.end(), extra.begin(), extra.end());
        return run_cli(args);
    };
    const std::string file = (dir / "r.rou.xml").string();
    for (const auto& [ids, type] : std::vector<std::pair<std::string, std::string>>{{"a", "attr"}, {"c", "child"}}) {
        const auto r = run("a.sumocfg", ids, "out-" + ids);
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find(file + ": vType '" + type + "' drives carFollowModel EIDM, and vehicle '" + ids + "' of it is an AV"),
                  std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / ("out-" + ids)));
        for (const auto& e : fs::directory_iterator(dir))
            EXPECT_EQ(e.path().filename().string().find(".out-" + ids), std::string::npos) << e.path();  // no staging left
    }
    const auto global = run("g.sumocfg", "p", "out-g");
    EXPECT_EQ(global.exit_code, 2) << global.err;
    EXPECT_NE(global.err.find("g.sumocfg: vType 'plain' names no car-following model, so it takes SUMO's carfollow.model "
                              "(from this sumocfg or --sumo-arg), EIDM: it drives carFollowModel EIDM"),
              std::string::npos) << global.err;
    // A vType declared in a comment is no declaration (a review of the change: an old commented-out
    // EIDM line refused an AV of the real, Krauss-typed vType).
    write_text(dir / "c.rou.xml", R"(<routes><vType id="plain"/>
  <!-- <vType id="plain" carFollowModel="EIDM"/> was
       <vType id="other"><carFollowing-EIDM/></vType> -->
  <vehicle id="p" type="plain" depart="0"><route edges="AB"/></vehicle></routes>)");
    write_text(dir / "c.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="c.rou.xml"/></input>)" +
                                      time + "</configuration>");
    const auto commented = run("c.sumocfg", "p", "out-c");
    EXPECT_EQ(commented.exit_code, 0) << commented.err;
    // SmartSK aborts SUMO under any speedMode once an AV's speed is set (a second break-it review):
    // refused whatever --av-speed-mode.
    write_text(dir / "s.rou.xml", R"(<routes><vType id="sk" carFollowModel="SmartSK"/>
  <vehicle id="k" type="sk" depart="0"><route edges="AB"/></vehicle></routes>)");
    write_text(dir / "s.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="s.rou.xml"/></input>)" +
                                      time + "</configuration>");
    for (const std::string mode : {"-1", "31"}) {
        const auto sk = run("s.sumocfg", "k", "out-s", {"--av-speed-mode", mode});
        EXPECT_EQ(sk.exit_code, 2) << sk.err;
        EXPECT_NE(sk.err.find("s.rou.xml: vType 'sk' drives carFollowModel SmartSK, and vehicle 'k' of it is an AV: SUMO 1.15 aborts"),
                  std::string::npos) << sk.err;
    }
    EXPECT_EQ(run("a.sumocfg", "p", "out-p").exit_code, 0);  // EIDM humans around a Krauss-typed AV
    const auto safe = run("a.sumocfg", "a,c", "out-safe", {"--av-speed-mode", "25"});
    EXPECT_EQ(safe.exit_code, 0) << safe.err;
}

// A sumocfg in the folder given as --out: its files are the run's inputs all the same (a break-it
// review: `--out vcp` wrote no inputs.sum, `--out .` from inside the folder did).
TEST(RunCli, InputsInTheOutFolderAreSummedHoweverItIsSpelt) {
    const fs::path dir = cutin_scenario("inputs-in-out");
    const std::string cfg = (dir / "cutin.sumocfg").string();
    for (const std::string& out : {dir.string(), (dir / ".").string(), dir.string() + "/"}) {
        const auto r = run_cli({"run", "--sumocfg", cfg, "--duration", "5", "--no-timeseries", "--out", out});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const std::string sums = read_file(dir / "inputs.sum");
        EXPECT_NE(sums.find(cfg), std::string::npos) << out << ": " << sums;
        EXPECT_NE(sums.find((dir / "cutin.net.xml").string()), std::string::npos) << out << ": " << sums;
        fs::remove(dir / "inputs.sum");
    }
}

// A second break-it review of users' sumocfgs: random = true seeded SUMO from the clock (two runs
// with the manifest's seed differed), log files went beside the sumocfg, load-state's vehicles were
// unknown to the bridge (an AV drove into one), and SUMO's write-and-quit options wrote files
// beside it, then the run failed blaming an option. Replaced (said) or refused, exit 2.
TEST(RunCli, SumocfgOptionsTheRunCannotHonourAreReplacedOrRefused) {
    const fs::path dir = cutin_scenario("sumocfg-options");
    const std::string input = R"(<input><net-file value="cutin.net.xml"/><route-files value="cutin.rou.xml"/></input>)";
    write_text(dir / "rnd.sumocfg", "<configuration>" + input + R"(<time><end value="20"/></time>
  <random_number><seed value="42"/><random value="true"/></random_number><report><log value="sumo.log"/><message-log value="msg.log"/></report>
</configuration>)");
    std::string first;
    for (const std::string out : {"r1", "r2"}) {
        const auto r = run_cli({"run", "--sumocfg", (dir / "rnd.sumocfg").string(), "--out", (dir / out).string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.err.find("rnd.sumocfg's random 'true' is replaced by 'false'"), std::string::npos) << r.err;
        EXPECT_TRUE(fs::exists(dir / out / "sumo" / "log.txt")) << out;  // the sumocfg's log, into the run folder
        EXPECT_TRUE(fs::exists(dir / out / "sumo" / "message-log.txt")) << out;
        if (first.empty()) first = read_file(dir / out / "timeseries.csv");
        else EXPECT_EQ(read_file(dir / out / "timeseries.csv"), first);  // the seed holds
    }
    EXPECT_FALSE(fs::exists(dir / "sumo.log"));
    EXPECT_FALSE(fs::exists(dir / "msg.log"));
    const std::vector<std::pair<std::string, std::string>> refused{
        {R"(<input><load-state value="state.xml"/></input>)", "load-state is set: the vehicles a saved state brings are not tracked"},
        {R"(<configuration><save-configuration value="saved.sumocfg"/></configuration>)", "save-configuration is set: SUMO would"},
        {R"(<configuration><save-template value="t.xml"/></configuration>)", "save-template is set: SUMO would"},
        {R"(<report><version value="true"/></report>)", "version is set: SUMO would"}};
    for (const auto& [extra, expect] : refused) {
        write_text(dir / "bad.sumocfg", "<configuration>" + input + extra + "</configuration>");
        const auto r = run_cli({"run", "--sumocfg", (dir / "bad.sumocfg").string(), "--out", (dir / "bad").string()});
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find("--sumocfg " + (dir / "bad.sumocfg").string() + ": " + expect), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "bad"));
        EXPECT_FALSE(fs::exists(dir / "saved.sumocfg"));
        EXPECT_FALSE(fs::exists(dir / "t.xml"));
    }
}

// --duration below one step is measured against the sumocfg's own step length (a break-it
// review: on a 0.1 s sumocfg, 1e-9 s named the default 1/30 s step, and 0.05 s ran one 0.1 s tick).
TEST(RunCli, ADurationBelowTheSumocfgsStepIsRefusedNamingIt) {
    const fs::path dir = cutin_scenario("duration-below-step");
    write_text(dir / "step.sumocfg", R"(<configuration>
  <input><net-file value="cutin.net.xml"/><route-files value="cutin.rou.xml"/></input><time><step-length value="0.1"/></time>
</configuration>)");
    for (const std::string duration : {"1e-9", "0.05"}) {
        const auto r = run_cli({"run", "--sumocfg", (dir / "step.sumocfg").string(), "--duration", duration, "--out",
                                (dir / "out").string()});
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_EQ(r.err.find("learn2drive run: --duration: "), 0u) << r.err;
        EXPECT_NE(r.err.find(" s is shorter than one step (" + (dir / "step.sumocfg").string() + "'s step-length 0.1 s)"),
                  std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out"));
    }
    EXPECT_EQ(run_cli({"run", "--sumocfg", (dir / "step.sumocfg").string(), "--duration", "0.1", "--no-timeseries", "--out",
                       (dir / "out").string()}).exit_code, 0);  // one step
    // Each figure named by where it came from (a review of the change): the default step of a
    // sumocfg without one, an explicit --step-length, the sumocfg's end - begin; also before
    // --write-sumo-sources, which skipped the check.
    write_text(dir / "nostep.sumocfg", R"(<configuration>
  <input><net-file value="cutin.net.xml"/><route-files value="cutin.rou.xml"/></input><time><end value="0.05"/></time>
</configuration>)");
    const std::string nostep = (dir / "nostep.sumocfg").string();
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
        {{"--sumocfg", nostep, "--duration", "0.01"}, "--duration: 0.01 s is shorter than one step (the default --step-length 0.0333333 s)"},
        {{"--sumocfg", nostep, "--duration", "0.2", "--step-length", "0.5"}, "--duration: 0.2 s is shorter than one step (--step-length 0.5 s)"},
        {{"--sumocfg", nostep, "--step-length", "0.1"}, nostep + "'s end - begin: 0.05 s is shorter than one step (--step-length 0.1 s)"},
        {{"--scenario", "freeway", "--duration", "0.01", "--write-sumo-sources", (dir / "src").string()},
         "--duration: 0.01 s is shorter than one step (the default --step-length 0.0333333 s)"}};
    for (const auto& [extra, expect] : cases) {
        std::vector<std::string> args{"run", "--out", (dir / "out2").string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "src"));
}

// A sumocfg without an end runs until its network is empty, so --metrics-from cannot be checked
// against a duration first: beyond the run's end every figure was empty without a word. Now the
// run says so (the outputs are kept, exit 0), and its start line says it has no end.
TEST(RunCli, AMetricsWindowAfterTheNetworkEmptiedIsSaid) {
    const fs::path dir = cutin_scenario("metrics-after-end");
    const auto r = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--metrics-from", "5000",
                            "--no-timeseries", "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("--metrics-from 5000 s: the run ended at "), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(dir / "out" / "summary.csv"));
    // The start line says how long it runs (a vehicle that never leaves keeps it going).
    EXPECT_NE(r.out.find(", until the network is empty (no end; --duration bounds it)"), std::string::npos) << r.out;
    // The manifest's duration to the nanosecond (a break-it review: 2889 ticks of 0.1 s read
    // 288.90000000000003).
    const auto euler = run_cli({"run", "--engine", "euler", "--step-length", "0.1", "--duration", "288.9", "--no-timeseries",
                                "--out", (dir / "euler").string()});
    ASSERT_EQ(euler.exit_code, 0) << euler.err;
    const std::string manifest = read_file(dir / "euler" / "manifest.json");
    EXPECT_NE(manifest.find("\"duration_s\": 288.9,"), std::string::npos) << manifest;
}

// A break-it review: an AV queued at a junction entry behind a car whose front was on the
// junction's internal lane read a gap of exactly its vType's minGap (2.5 m): getLeader's distance
// stops at 0 there. Its controllers' standstill gap is 2 m, so it crept on at 0.43 m/s into the car
// (idm_sumo, idm, linear_acc: a collision, exit 3; pi_saturation's min gap read 2.5 m at a real
// 1.7 m). The engine measures such a gap along the route now (gap_inside_min_gap_m).
TEST(RoadQueue, AnAvQueuedAtAJunctionEntryReadsItsRealGapAndStops) {
    const fs::path dir = hand_written_scenario("queue", "road-queue");
    for (const std::string controller : {"idm_sumo", "idm", "linear_acc", "pi_saturation"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "queue.sumocfg").string(), "--av-ids", "third", "--controller",
                                controller, "--timeseries-dt", "0.1", "--out", out.string()});
        EXPECT_EQ(r.exit_code, 0) << controller << " (3: collisions): " << r.err;
        double last_gap_m = std::numeric_limits<double>::quiet_NaN(), min_gap_m = 1e9;
        for (const auto& row : read_rows(out / "timeseries.csv"))
            if (row.at("vehicle") == "third" && !row.at("gap_m").empty()) {
                last_gap_m = std::stod(row.at("gap_m"));
                min_gap_m = std::min(min_gap_m, last_gap_m);
            }
        // Standing behind the car at the controller's own gap (2 m and so on), read as it is.
        EXPECT_GT(min_gap_m, 1.0) << controller;
        EXPECT_LT(std::abs(last_gap_m - 2.5), 2.4) << controller;
        if (controller != "idm_sumo") {
            EXPECT_LT(last_gap_m, 2.45) << controller << ": the gap read stops at the minGap";
        }
    }
}

// With SUMO's sublane model a vehicle can stand across a lane line, in an AV's way but on the
// neighbouring lane, where getLeader does not look: at this lane drop (a break-it review, 10 %
// AVs, the default seed) an AV truck drove into a truck standing half in its lane, 2 collisions (humans
// alone: none). The engine now takes such a vehicle as the AV's leader (straddling_leader).
TEST(RoadSublane, AnAvSeesAVehicleStandingAcrossTheLaneLine) {
    const fs::path dir = hand_written_scenario("sublane", "road-sublane");
    const auto r = run_cli({"run", "--sumocfg", (dir / "sublane.sumocfg").string(), "--penetration", "0.1",
                            "--duration", "215", "--no-timeseries", "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("collision"), std::string::npos) << r.err;
}

// With the sublane model vehicles of one lane drive side by side, and getLeader may give one
// beside the vehicle, at a gap below 0: summary.csv had humans' min gaps of -3.5 and -4.2 m
// without a collision on this motorway (humans only, seed 7; a break-it review), and an AV truck
// passed inside its lane braked from 25 to 0 m/s in one tick. Such a vehicle is no leader now.
TEST(RoadSublane, AVehicleBesideAnotherIsNotItsLeader) {
    const fs::path dir = hand_written_scenario("motorway", "road-sublane-beside");
    const auto r = run_cli({"run", "--sumocfg", (dir / "motorway.sumocfg").string(), "--seed", "7", "--penetration", "0",
                            "--no-timeseries", "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    int rows = 0;
    for (const auto& row : read_rows(dir / "out" / "summary.csv")) {
        ++rows;
        if (!row.at("min_gap_m").empty()) {
            EXPECT_GE(std::stod(row.at("min_gap_m")), 0.0) << row.at("vehicle");
        }
    }
    EXPECT_GT(rows, 700);
}

// At a zipper merge (link state 'Z') the AVs kept their controllers' speeds and drove into the
// merge beside a human, and a merging car inside the junction, a junction foe, put them under
// SUMO's safe speed without a decel bound, which stopped them in one tick (a QA review: 27.5 -> 0
// m/s; 4 of 12 AV runs of this network collided, humans alone never). Now the zipper links are
// links where the AV must yield (the first in line is SUMO's driver), a junction foe hands the AV
// to SUMO's driver, and a hand-over is not ended inside the junction (sumo_engine_impl.inc).
// Before: 1 / 3 / 1 collisions and 3 / 22 / 2 AV ticks braking harder than 9.05 m/s^2 in the
// three runs below; now none.
TEST(RoadZipper, AvsTakeTurnsAtAZipperMergeWithoutCollisionsOrHardBraking) {
    const fs::path dir = hand_written_scenario("zipper", "road-zipper");
    const std::vector<std::vector<std::string>> runs{{"--penetration", "0.3", "--seed", "1"},
                                                     {"--penetration", "0.3", "--seed", "3"},
                                                     {"--penetration", "0.3", "--seed", "1", "--controller", "lstm"}};
    for (std::size_t k = 0; k < runs.size(); ++k) {
        const fs::path out = dir / ("run" + std::to_string(k));
        std::vector<std::string> args{"run", "--sumocfg", (dir / "zipper.sumocfg").string(),
                                      "--sumo-arg=--collision.check-junctions=true", "--out", out.string()};
        args.insert(args.end(), runs[k].begin(), runs[k].end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << "run " << k << " (3: collisions): " << r.err;
        std::map<std::string, std::pair<double, double>> last;  // vehicle -> t, v
        int hard_ticks = 0, avs = 0;
        for (const auto& row : read_rows(out / "timeseries.csv")) {
            if (row.at("role") != "av") continue;
            const double t = std::stod(row.at("t_s")), v = std::stod(row.at("speed_mps"));
            const auto [it, first] = last.emplace(row.at("vehicle"), std::pair<double, double>{t, v});
            if (first) {
                ++avs;
                continue;
            }
            if ((v - it->second.second) / (t - it->second.first) < -9.05) ++hard_ticks;
            it->second = {t, v};
        }
        EXPECT_GT(avs, 20) << "run " << k;
        EXPECT_EQ(hard_ticks, 0) << "run " << k << ": AV ticks braking harder than 9.05 m/s^2";
    }
}

// A user's configuration keeps its own <seed> (it ran with the default --seed 0, so 106 of 108
// trips of a QA scenario with speedDev differed from `sumo -c`): without --seed the run's seed is
// the configuration's, for SUMO and the --penetration draws alike, and the manifest records it;
// --seed still wins; a seed that is no integer is refused, exit 2, nothing written.
TEST(RoadSumocfg, TheConfigurationsOwnSeedIsTheRunsUnlessSeedIsGiven) {
    const fs::path dir = hand_written_scenario("junction", "road-sumocfg-seed");
    const std::string cfg = read_file(dir / "junction.sumocfg");
    const auto seeded = [&](const std::string& seed) {
        std::string text = cfg;
        text.insert(text.rfind("</configuration>"), "    <random_number>\n        <seed value=\"" + seed + "\"/>\n    </random_number>\n");
        write_text(dir / ("seed-" + seed + ".sumocfg"), text);
        return (dir / ("seed-" + seed + ".sumocfg")).string();
    };
    const auto run_with = [&](const std::string& sumocfg, const std::string& name, std::vector<std::string> extra) {
        std::vector<std::string> args{"run", "--sumocfg", sumocfg, "--penetration", "0.5", "--duration", "60",
                                      "--out", (dir / name).string()};
        args.insert(args.end(), extra.begin(), extra.end());
        return run_cli(args);
    };
    const auto avs_and_seed = [&](const std::string& name) {
        std::set<std::string> avs;
        for (const auto& row : read_rows(dir / name / "summary.csv"))
            if (row.at("role") == "av") avs.insert(row.at("vehicle"));
        const std::string m = read_file(dir / name / "manifest.json");
        const auto at = m.find("\"seed\": ");
        return std::pair{avs, at == std::string::npos ? std::string() : m.substr(at + 8, m.find(',', at) - at - 8)};
    };
    const std::string with_42 = seeded("42");
    ASSERT_EQ(run_with(with_42, "own", {}).exit_code, 0);
    ASSERT_EQ(run_with(with_42, "given", {"--seed", "42"}).exit_code, 0);
    ASSERT_EQ(run_with(with_42, "other", {"--seed", "7"}).exit_code, 0);
    const auto own = avs_and_seed("own"), given = avs_and_seed("given"), other = avs_and_seed("other");
    EXPECT_EQ(own.second, "42");
    EXPECT_EQ(other.second, "7");
    EXPECT_EQ(own.first, given.first) << "the draws use the configuration's seed";
    EXPECT_NE(own.first, other.first);
    EXPECT_EQ(read_file(dir / "own" / "timeseries.csv"), read_file(dir / "given" / "timeseries.csv"));
    const auto bad = run_with(seeded("x4"), "bad", {});
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("seed 'x4' is not an integer"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

// A two-way road of one lane each way whose lanes are each other's opposite lanes
// (tests/bridge/sumo_opposite), with slow trucks both ways: SUMO's drivers overtake them through
// the oncoming lane. A break-it review: SUMO's lane changer took AVs into the oncoming lane too,
// where getLeader looks along that lane's direction; an AV got a car behind it driving away as its
// leader and accelerated head-on into an oncoming truck (seed 9: exit 3 with 52 collision records
// at 30 % AVs and 63 at 100 %, humans alone none). Now AVs do not overtake through the oncoming lane
// (lcOpposite 0), and an AV on such a lane or facing a vehicle overtaking towards it is driven by
// SUMO's own driver.
TEST(RoadOpposite, AvsDoNotDriveHeadOnIntoOncomingTraffic) {
    const fs::path dir = hand_written_scenario("opposite", "road-opposite");
    for (const char* penetration : {"0.3", "1.0"}) {
        const fs::path out = dir / (std::string("out-") + penetration);
        const auto r = run_cli({"run", "--sumocfg", (dir / "opposite.sumocfg").string(), "--penetration", penetration,
                                "--no-timeseries", "--out", out.string()});
        EXPECT_EQ(r.exit_code, 0) << penetration << " (3: collisions): " << r.err;
        int avs = 0, collisions = 0;
        for (const auto& row : read_rows(out / "summary.csv")) {
            avs += row.at("role") == "av";
            collisions += std::stoi(row.at("collisions"));
        }
        EXPECT_GT(avs, 10) << penetration;
        EXPECT_EQ(collisions, 0) << penetration;
    }
}

// Humans overtake through the oncoming lane in tests/bridge/sumo_opposite. There SUMO's getDistance
// counts along the opposite lane: their position_m jumped about 370 m ahead and ran backwards while
// they passed (34 of 70 vehicles, humans only, 300 s), and their leader was a vehicle behind them.
// Now the position goes on by v dt there and they have no leader on that lane.
TEST(RoadOpposite, VehiclesOvertakingOnTheOncomingLaneKeepTheirPositionAlongTheirRoute) {
    const fs::path dir = hand_written_scenario("opposite", "road-opposite-position");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "opposite.sumocfg").string(), "--duration", "300", "--fcd",
                            "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // SUMO's FCD output names each vehicle's lane: eastbound vehicles (route ab) on ba_0 overtake.
    std::set<std::string> overtook;
    const std::string fcd = read_file(out / "fcd.xml");
    const std::regex on_opposite(R"re(<vehicle id="(ce\.[0-9]+)"[^>]* lane="ba_0")re");
    for (auto it = std::sregex_iterator(fcd.begin(), fcd.end(), on_opposite); it != std::sregex_iterator(); ++it)
        overtook.insert((*it)[1].str());
    ASSERT_GE(overtook.size(), 10u) << "the fixture's humans no longer overtake: the test shows nothing";
    std::map<std::string, std::pair<double, std::string>> last;  // vehicle -> position [m], leader
    int opposite_ticks_without_leader = 0;
    for (const auto& row : read_rows(out / "timeseries.csv")) {
        const std::string& id = row.at("vehicle");
        const double x_m = std::stod(row.at("position_m")), v_mps = std::stod(row.at("speed_mps"));
        const auto it = last.find(id);
        if (it != last.end()) {
            EXPECT_GE(x_m, it->second.first - 1e-6) << id << " at t = " << row.at("t_s");
            EXPECT_LE(x_m, it->second.first + v_mps * 0.1 + 0.05) << id << " at t = " << row.at("t_s");
        }
        opposite_ticks_without_leader += overtook.count(id) > 0 && row.at("leader").empty();
        last[id] = {x_m, row.at("leader")};
    }
    EXPECT_GT(opposite_ticks_without_leader, 0);
}

// Persons walking on a road without a sidewalk (tests/bridge/sumo_shared: one lane open to every
// class). getLeader gives no persons: a break-it review's AVs drove at 13.9 m/s into them (100 %
// AVs: 3 collisions, humans alone none). Now SUMO's own driver drives an AV while a person is on
// its lane ahead within its stopping distance + 50 m (person_ahead).
TEST(RoadShared, AvsDoNotDriveIntoPersonsWalkingOnTheirLane) {
    const fs::path dir = hand_written_scenario("shared", "road-shared");
    for (const std::string controller : {"idm_sumo", "lstm"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "shared.sumocfg").string(), "--penetration", "1",
                                "--controller", controller, "--sumo-output", "collision-output", "--no-timeseries",
                                "--out", out.string()});
        EXPECT_EQ(r.exit_code, 0) << controller << " (3: collisions): " << r.err;
        const std::string collisions = read_file(out / "sumo" / "collision.xml");
        EXPECT_EQ(collisions.find("<collision "), std::string::npos) << controller << ": " << collisions;
        int avs = 0;
        for (const auto& row : read_rows(out / "summary.csv")) avs += row.at("role") == "av";
        EXPECT_EQ(avs, 25) << controller;
    }
}

// Persons walk on the lane beyond a junction (to a bus stop on a road without sidewalks): the bus
// AVs checked for them on normal lanes only, so one accelerated at 1 m/s^2 across the junction
// and then braked at its emergencyDecel (7 m/s^2) once on the lane beyond (a break-it review:
// one emergency-braking warning, humans none). Now they look past the junction too: no warning,
// every stop served.
TEST(RoadShared, AvsInAJunctionLookForPersonsOnTheLaneBeyond) {
    const fs::path dir = fresh_dir("road-persons-junction");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="n0" x="0" y="0"/><node id="n1" x="500" y="0"/><node id="n2" x="1000" y="0"/>
  <node id="n3" x="1500" y="0"/></nodes>)",
                              R"(<edges><edge id="e1" from="n0" to="n1" numLanes="2" speed="20"/>
  <edge id="e2" from="n1" to="n2" numLanes="2" speed="20"/><edge id="e3" from="n2" to="n3" numLanes="2" speed="20"/></edges>)"));
    write_text(dir / "add.xml", R"(<additional><busStop id="bs0" lane="e1_0" startPos="80" endPos="110"/>
  <busStop id="bs1" lane="e2_0" startPos="200" endPos="230"/><busStop id="bs2" lane="e3_0" startPos="300" endPos="330"/></additional>)");
    write_text(dir / "r.rou.xml", R"(<routes><vType id="bus" vClass="bus" accel="1.2" decel="4" sigma="0" length="12" maxSpeed="20"/>
  <vType id="car" accel="2.6" decel="4.5" sigma="0" length="5" maxSpeed="30"/><route id="r" edges="e1 e2 e3"/>
  <personFlow id="p" begin="0" end="300" period="40"><walk from="e2" busStop="bs1"/><ride busStop="bs2" lines="ANY"/></personFlow>
  <flow id="B" type="bus" route="r" begin="0" end="300" period="60" departPos="105" departLane="0">
    <stop busStop="bs0" duration="15"/><stop busStop="bs1" duration="10" triggered="person"/><stop busStop="bs2" duration="10"/></flow>
  <flow id="C" type="car" route="r" begin="1" end="300" period="5" departLane="random" departSpeed="max"/></routes>)");
    write_text(dir / "t.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/>
  <additional-files value="add.xml"/></input><time><end value="600"/><step-length value="0.1"/></time></configuration>)");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "t.sumocfg").string(), "--av-type", "bus", "--penetration", "1",
                            "--sumo-output", "stop-output", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(out / "sumo" / "warnings.log")) << read_file(out / "sumo" / "warnings.log");
    const std::string stops = read_file(out / "sumo" / "stop.xml");
    EXPECT_EQ(stop_records(stops), 15);
}

// The approach lane is closed to pedestrians (a road with a sidewalk), the road beyond the junction
// has none and a person walks on it: the AV looked for persons beyond the junction only from a
// shared lane, so only once inside the junction, and braked at 9 m/s^2 there (the diff review;
// humans began braking 15 m before, at 4.15 m/s^2 at most). Now it looks from any lane.
TEST(RoadShared, AvsOnALaneClosedToPedestriansLookForPersonsBeyondTheJunction) {
    const fs::path dir = fresh_dir("road-persons-sidewalk");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="n0" x="0" y="0"/><node id="n1" x="500" y="0" type="priority"/>
  <node id="n2" x="1000" y="0"/></nodes>)",
                              R"(<edges><edge id="e1" from="n0" to="n1" speed="13.9" numLanes="2">
  <lane index="0" allow="pedestrian" width="2"/><lane index="1" disallow="pedestrian"/></edge>
  <edge id="e2" from="n1" to="n2" speed="13.9" numLanes="1" width="2.2"/></edges>)",
                              "", "--no-turnarounds"));
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" sigma="0"/>
  <vehicle id="av" type="car" depart="0" departSpeed="max" departLane="1"><route edges="e1 e2"/></vehicle>
  <person id="p" depart="28" departPos="3"><walk edges="e2" arrivalPos="400"/></person></routes>)");
    write_text(dir / "s.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="200"/><step-length value="0.1"/></time></configuration>)");
    const auto r = run_cli({"run", "--sumocfg", (dir / "s.sumocfg").string(), "--penetration", "1", "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "sumo" / "warnings.log")) << read_file(dir / "out" / "sumo" / "warnings.log");
    EXPECT_GE(trace_of(dir / "out" / "timeseries.csv").hardest_mps2, -4.5 - 1e-6) << "the AV braked harder than its decel for the person";
}

// A break-it review: AVs took a 90-degree turn, whose junction-internal lane netconvert limits to
// 3.9 m/s, at 21-25 m/s (the humans at 3.4-4.4): getBestLanes leaves internal lanes out, so their
// limits were not read ahead, and on the turn the cap came down only at the vType's decel. Now
// the limit ahead includes the internal lanes (read_limit_ahead): every AV is at most 0.1 m/s
// above the turn's limit on it, for each controller.
TEST(RoadTurn, AvsSlowDownForAJunctionTurnsLimitBeforeTheTurn) {
    const fs::path dir = fresh_dir("road-turn");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="A" x="0" y="0"/><node id="B" x="400" y="0" type="priority"/>
  <node id="S" x="400" y="-400"/></nodes>)",
                              R"(<edges><edge id="AB" from="A" to="B" numLanes="1" speed="25"/>
  <edge id="BS" from="B" to="S" numLanes="1" speed="25"/></edges>)"));
    std::smatch m;
    const std::string network = read_file(dir / "n.net.xml");
    ASSERT_TRUE(std::regex_search(network, m, std::regex(R"re(<lane id="(:B_[0-9_]+)"[^>]* speed="([0-9.]+)")re")));
    const double turn_limit_mps = std::stod(m[2].str());
    ASSERT_LT(turn_limit_mps, 8.0) << "netconvert no longer limits the turn: the test shows nothing";
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" sigma="0" length="5"/>
  <route id="r" edges="AB BS"/><flow id="f" type="car" route="r" begin="0" end="60" period="10" departSpeed="max"/></routes>)");
    write_text(dir / "t.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="120"/><step-length value="0.1"/></time></configuration>)");
    for (const std::string controller : {"idm_sumo", "follower_stopper", "pi_saturation", "lstm"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "t.sumocfg").string(), "--av-ids", "f.1,f.3", "--controller",
                                controller, "--fcd", "--no-timeseries", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        const std::string fcd = read_file(out / "fcd.xml");
        const std::regex on_turn(R"re(<vehicle id="(f\.[0-9]+)"[^>]* speed="([0-9.]+)"[^>]* lane=":B_)re");
        std::map<std::string, double> fastest_mps;
        for (auto it = std::sregex_iterator(fcd.begin(), fcd.end(), on_turn); it != std::sregex_iterator(); ++it)
            fastest_mps[(*it)[1].str()] = std::max(fastest_mps[(*it)[1].str()], std::stod((*it)[2].str()));
        for (const std::string av : {"f.1", "f.3"}) {
            ASSERT_TRUE(fastest_mps.count(av)) << controller << ": " << av << " never on the turn";
            EXPECT_LE(fastest_mps[av], turn_limit_mps + 0.1) << controller << " " << av;
        }
    }
}

// The route needs another lane within 200 m after a right turn (BC's lane 1 for the left turn at
// C), so the AVs are handed to SUMO's driver before the turn (lane_end_hand_over). It drove them
// under the AVs' speedMode, without SUMO's safe speed, and took the 6.51 m/s turn at 13.89 m/s (a
// break-it review's spider network: up to 2.45 x a turn's limit, humans at most +2 m/s); with its
// own checks on while it drives (hand_over) the AVs take it at 6.5-6.9 m/s, as the humans (6.7-7.3).
TEST(RoadTurn, AvsHandedToSumosDriverBeforeATurnTakeItAtItsLimit) {
    const fs::path dir = fresh_dir("road-turn-hand-over");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="A" x="0" y="0"/><node id="B" x="300" y="0" type="priority"/>
  <node id="C" x="300" y="-120" type="priority"/><node id="D" x="500" y="-120"/><node id="E" x="100" y="-120"/></nodes>)",
                              R"(<edges><edge id="AB" from="A" to="B" numLanes="1" speed="13.89"/>
  <edge id="BC" from="B" to="C" numLanes="2" speed="13.89"/><edge id="CD" from="C" to="D" numLanes="1" speed="13.89"/>
  <edge id="CE" from="C" to="E" numLanes="1" speed="13.89"/></edges>)",
                              R"(<connections><connection from="AB" to="BC" fromLane="0" toLane="0"/>
  <connection from="BC" to="CD" fromLane="1" toLane="0"/><connection from="BC" to="CE" fromLane="0" toLane="0"/></connections>)",
                              "--no-turnarounds"));
    std::smatch m;
    const std::string network = read_file(dir / "n.net.xml");
    ASSERT_TRUE(std::regex_search(network, m, std::regex(R"re(<lane id=":B_0_0"[^>]* speed="([0-9.]+)")re")));
    const double turn_limit_mps = std::stod(m[1].str());
    ASSERT_LT(turn_limit_mps, 8.0) << "netconvert no longer limits the turn: the test shows nothing";
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" sigma="0" length="5"/>
  <flow id="f" type="car" begin="0" end="30" period="10" departSpeed="max"><route edges="AB BC CD"/></flow></routes>)");
    write_text(dir / "t.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="120"/><step-length value="0.1"/></time></configuration>)");
    for (const std::string controller : {"idm_sumo", "lstm"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "t.sumocfg").string(), "--penetration", "1", "--controller",
                                controller, "--fcd", "--no-timeseries", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        const std::string fcd = read_file(out / "fcd.xml");
        const std::regex on_turn(R"re(<vehicle id="(f\.[0-9]+)"[^>]* speed="([0-9.]+)"[^>]* lane=":B_0_0")re");
        std::map<std::string, double> fastest_mps;
        for (auto it = std::sregex_iterator(fcd.begin(), fcd.end(), on_turn); it != std::sregex_iterator(); ++it)
            fastest_mps[(*it)[1].str()] = std::max(fastest_mps[(*it)[1].str()], std::stod((*it)[2].str()));
        EXPECT_EQ(fastest_mps.size(), 3u) << controller << ": not every AV took the turn";
        for (const auto& [av, v_mps] : fastest_mps) EXPECT_LE(v_mps, 1.1 * turn_limit_mps + 0.1) << controller << " " << av;
    }
}

// A waypoint (a <stop> with a speed): SUMO's drivers pass [startPos, endPos] at that speed, and
// SUMO sets the stopped bit while they do. The bridge took the bit for a stop and stopped its AVs
// at the waypoint for good (a break-it review: 0 of 20 vehicles arrived, emergency braking and a
// teleport); now they pass at the waypoint's speed and every vehicle arrives.
TEST(RoadScheduledStops, AvsPassAWaypointAtItsSpeedWithoutStopping) {
    const fs::path dir = fresh_dir("road-waypoint");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="A" x="0" y="0"/><node id="B" x="500" y="0"/><node id="C" x="1000" y="0"/>
  <node id="D" x="1500" y="0"/></nodes>)",
                              R"(<edges><edge id="AB" from="A" to="B" numLanes="1" speed="20"/>
  <edge id="BC" from="B" to="C" numLanes="1" speed="20"/><edge id="CD" from="C" to="D" numLanes="1" speed="20"/></edges>)"));
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" sigma="0" length="5"/>
  <route id="r" edges="AB BC CD"/><flow id="f" type="car" route="r" begin="0" end="40" period="10" departSpeed="max">
  <stop lane="BC_0" startPos="200" endPos="250" speed="5"/></flow></routes>)");
    write_text(dir / "t.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="200"/><step-length value="0.1"/></time></configuration>)");
    for (const std::string controller : {"idm_sumo", "lstm"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "t.sumocfg").string(), "--penetration", "1", "--controller",
                                controller, "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        int arrived = 0, vehicles = 0;
        for (const auto& row : read_rows(out / "summary.csv")) {
            ++vehicles;
            arrived += !row.at("arrive_s").empty();
        }
        EXPECT_EQ(vehicles, 4) << controller;
        EXPECT_EQ(arrived, vehicles) << controller;
        double slowest_mps = 1e9, fastest_mps = 0;  // within the waypoint's range, 700-750 m from A's start
        for (const auto& row : read_rows(out / "timeseries.csv"))
            if (const double x = std::stod(row.at("position_m")); x >= 701.0 && x <= 749.0) {
                slowest_mps = std::min(slowest_mps, std::stod(row.at("speed_mps")));
                fastest_mps = std::max(fastest_mps, std::stod(row.at("speed_mps")));
            }
        EXPECT_GT(slowest_mps, 4.5) << controller << ": slowed below the waypoint's speed (or stopped)";
        EXPECT_LT(fastest_mps, 5.1) << controller << ": above the waypoint's speed";
        EXPECT_FALSE(fs::exists(out / "sumo" / "warnings.log")) << controller << ": " << read_file(out / "sumo" / "warnings.log");
    }
}

// getBestLanes ends an AV's lane sequence at the edge of its next stop: v1, with a stop on its
// edge, took v0 in the next junction (330 m ahead) for a junction foe, SUMO's driver took over and
// accelerated toward the stop 35 m ahead, then braked at 9 m/s^2 for 4 ticks (twice in the run:
// two emergency-braking warnings, humans none). The way past the stop's edge is now checked too.
TEST(RoadScheduledStops, ALeaderInTheJunctionPastAStopsEdgeIsNoJunctionFoe) {
    const fs::path dir = fresh_dir("road-stop-edge-leader");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="a" x="0" y="0"/><node id="b" x="500" y="0"/><node id="c" x="500" y="500"/>
  <node id="d" x="0" y="500"/></nodes>)",
                              R"(<edges><edge id="ab" from="a" to="b" numLanes="1" speed="15"/>
  <edge id="bc" from="b" to="c" numLanes="1" speed="15"/><edge id="cd" from="c" to="d" numLanes="1" speed="15"/>
  <edge id="da" from="d" to="a" numLanes="1" speed="15"/></edges>)"));
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" sigma="0" length="5" maxSpeed="30"/>
  <vehicle id="v0" type="car" depart="0" departPos="400" departSpeed="max"><route edges="ab bc cd da ab bc"/>
    <stop lane="ab_0" startPos="100" endPos="150" duration="20"/></vehicle>
  <vehicle id="v1" type="car" depart="5" departPos="0" departSpeed="max"><route edges="ab bc cd da ab bc"/>
    <stop lane="bc_0" endPos="200" duration="10"/><stop lane="ab_0" endPos="300" duration="10"/></vehicle></routes>)");
    write_text(dir / "t.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="400"/><step-length value="0.1"/></time></configuration>)");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "t.sumocfg").string(), "--av-ids", "v0,v1", "--sumo-output", "stop-output",
                            "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(out / "sumo" / "warnings.log")) << read_file(out / "sumo" / "warnings.log");
    const std::string stops = read_file(out / "sumo" / "stop.xml");
    EXPECT_EQ(stop_records(stops), 3) << stops;
    EXPECT_GE(trace_of(out / "timeseries.csv", "v1").hardest_mps2, -4.5 - 1e-6) << "v1 braked harder than its decel";
}

// A rerouter closes the only lane the AV's lane leads onto (closingLaneReroute, from t = 3 s,
// the AV already on AB): getBestLanes still lists the closed lane but counts only AB's 396 m, and
// SUMO's drivers stop at AB's end. The AV drove up to it at 20 m/s and SUMO stopped it in one tick
// (-200 m/s^2, then an "emergency stop at the end of lane" warning every tick); now it brakes at
// its decel and stands at the end. (A break-it review's grid with closures: 3,568 such warnings
// from 4 AVs, one stopped from 16 m/s in a tick; now 0, 287 of 287 vehicles arrive.)
TEST(RoadLaneDrop, AnAvStopsSmoothlyWhereARerouterClosedTheLaneAhead) {
    const fs::path dir = fresh_dir("road-closed-lane");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="A" x="0" y="0"/><node id="B" x="400" y="0"/><node id="C" x="800" y="0"/></nodes>)",
                              R"(<edges><edge id="AB" from="A" to="B" numLanes="1" speed="20"/>
  <edge id="BC" from="B" to="C" numLanes="2" speed="20"/></edges>)",
                              R"(<connections><connection from="AB" to="BC" fromLane="0" toLane="0"/></connections>)"));
    write_text(dir / "add.xml", R"(<additional><rerouter id="rr" edges="AB"><interval begin="3" end="1000">
  <closingLaneReroute id="BC_0"/></interval></rerouter></additional>)");
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" sigma="0" length="5"/>
  <vehicle id="v" type="car" depart="0" departSpeed="max"><route edges="AB BC"/></vehicle></routes>)");
    write_text(dir / "t.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/>
  <additional-files value="add.xml"/></input><time><end value="40"/><step-length value="0.1"/></time></configuration>)");
    for (const std::string controller : {"idm_sumo", "pi_saturation"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "t.sumocfg").string(), "--av-ids", "v", "--controller", controller,
                                "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        const Trace v = trace_of(out / "timeseries.csv", "v");
        EXPECT_GE(v.hardest_mps2, -4.5 - 1e-6) << controller << ": braked harder than its decel";
        EXPECT_LT(v.last_speed_mps, 0.1) << controller << ": does not stand at the end";
        EXPECT_GT(v.last_position_m, 390.0) << controller << ": stopped far from the end";
        EXPECT_FALSE(fs::exists(out / "sumo" / "warnings.log")) << controller << ": " << read_file(out / "sumo" / "warnings.log");
    }
}

// A break-it review: on a short on-ramp whose acceleration lane ends, queued AVs were handed to SUMO's
// driver about 200 m before the end while 2.3 m behind their leader (vType minGap 2.5 m: SUMO's
// gaps start there), and that driver braked at -9 m/s^2, twice per AV at the same spot (14
// emergency-braking warnings of ramp cars with pi_saturation at 100 % AVs, none for humans). The
// hand-over now waits until the gap is above minGap, the command coming down toward SUMO's follow
// speed meanwhile (lane_end_hand_over).
TEST(RoadLaneDrop, AnAvHandedOverBeforeALaneEndIsNotWithinItsMinGap) {
    const fs::path dir = fresh_dir("road-ramp-handover");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="A" x="0" y="0"/><node id="B" x="1000" y="0"/><node id="C" x="1060" y="0"/>
  <node id="D" x="2000" y="0"/><node id="R" x="700" y="-60"/></nodes>)",
                              R"(<edges><edge id="AB" from="A" to="B" numLanes="2" speed="27.78"/>
  <edge id="BC" from="B" to="C" numLanes="3" speed="27.78"/><edge id="CD" from="C" to="D" numLanes="2" speed="27.78"/>
  <edge id="RB" from="R" to="B" numLanes="1" speed="22.22"/></edges>)",
                              R"(<connections><connection from="AB" to="BC" fromLane="0" toLane="1"/>
  <connection from="AB" to="BC" fromLane="1" toLane="2"/><connection from="RB" to="BC" fromLane="0" toLane="0"/>
  <connection from="BC" to="CD" fromLane="1" toLane="0"/><connection from="BC" to="CD" fromLane="2" toLane="1"/></connections>)"));
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5" minGap="2.5" speedDev="0.1"/>
  <vType id="truck" vClass="truck" accel="1.0" decel="4" sigma="0.5" length="16" minGap="3" maxSpeed="25"/>
  <flow id="main" type="car" begin="0" end="900" vehsPerHour="2800" from="AB" to="CD" departSpeed="max" departLane="random"/>
  <flow id="ramp" type="car" begin="0" end="900" vehsPerHour="600" from="RB" to="CD" departSpeed="max"/>
  <flow id="rtrk" type="truck" begin="0" end="900" vehsPerHour="100" from="RB" to="CD" departSpeed="max"/></routes>)");
    write_text(dir / "s.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="400"/><step-length value="0.1"/></time></configuration>)");
    const auto r = run_cli({"run", "--sumocfg", (dir / "s.sumocfg").string(), "--penetration", "1", "--controller", "pi_saturation",
                            "--seed", "1", "--no-timeseries", "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string warnings = fs::exists(dir / "out" / "sumo" / "warnings.log") ? read_file(dir / "out" / "sumo" / "warnings.log") : "";
    EXPECT_EQ(warnings.find("Vehicle 'ramp."), std::string::npos) << warnings;
}

// A break-it review of the turn-limit change: at an all-way stop, an AV's take-over made Debian's
// SUMO abort a tick later (MSLink::blockedByFoe, "waitingTime > 0": exit 134, no outputs), with every
// controller and speedMode. The cause was libsumo's Lane::getLinks, whose isOpen check runs
// MSLink::opened with a waiting time of 0; the internal lanes ahead are read from the network file now.
TEST(RoadAllWayStop, AnAvApproachingAnAllWayStopWithAFoeRunsToTheEnd) {
    const fs::path dir = fresh_dir("road-allway");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="W" x="-400" y="0"/><node id="E" x="400" y="0"/>
  <node id="S" x="0" y="-400"/><node id="N" x="0" y="400"/><node id="C" x="0" y="0" type="allway_stop"/></nodes>)",
                              R"(<edges>
  <edge id="WC" from="W" to="C" numLanes="1" speed="13.89" priority="10"/><edge id="CE" from="C" to="E" numLanes="1" speed="13.89" priority="10"/>
  <edge id="SC" from="S" to="C" numLanes="1" speed="13.89" priority="1"/><edge id="CN" from="C" to="N" numLanes="1" speed="13.89" priority="1"/>
</edges>)",
                              "", "--no-turnarounds true"));
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5" minGap="2.5" speedDev="0.1"/>
  <vehicle id="we" type="car" depart="0" departSpeed="max"><route edges="WC CE"/></vehicle>
  <vehicle id="wn" type="car" depart="0" departSpeed="max"><route edges="WC CN"/></vehicle>
  <vehicle id="sn" type="car" depart="0" departSpeed="max"><route edges="SC CN"/></vehicle></routes>)");
    write_text(dir / "s.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="100"/><step-length value="0.1"/></time></configuration>)");
    for (const std::string controller : {"idm", "lstm"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "s.sumocfg").string(), "--av-ids", "wn", "--controller", controller,
                                "--seed", "1", "--no-timeseries", "--out", out.string()});
        EXPECT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        int arrived = 0;
        for (const auto& row : read_rows(out / "summary.csv")) arrived += !row.at("arrive_s").empty();
        EXPECT_EQ(arrived, 3) << controller;
    }
}

// A bus crossing an all-way stop (B1, north) has its front on its next edge while its body still
// blocks the junction: getLeader gives it to the AV coming from the east, 22 m before the line, as
// a leader 19 m ahead, and the AV was taken for one queued behind a vehicle yet to pass the link:
// its controller braked at 9 m/s^2 (a break-it review's 5 x 5 all-way grid: 9 of 1,542 AV
// approaches above 4.6 m/s^2, humans none; 8 emergency-braking warnings at 100 % idm_sumo AVs,
// now 0). A leader off the AV's edge has passed the link: the AV stays first in line.
TEST(RoadAllWayStop, ALeaderThatHasCrossedTheJunctionDoesNotQueueTheAv) {
    const fs::path dir = fresh_dir("road-allway-crossed");
    fs::create_directories(dir);
    ASSERT_EQ(std::system(("netgenerate --grid --grid.number 5 --grid.length 150 --default.lanenumber 1 "
                           "--default-junction-type allway_stop --no-turnarounds -o " + (dir / "n.net.xml").string() +
                           " > /dev/null 2>&1").c_str()), 0);
    write_text(dir / "r.rou.xml", R"(<routes><vType id="bus" vClass="bus"/><vType id="car" vClass="passenger"/>
  <vehicle id="av" type="car" depart="183"><route edges="E1D1 D1C1 C1B1 B1A1 A1A2"/></vehicle>
  <vehicle id="bus" type="bus" depart="187.5"><route edges="A0B0 B0B1 B1B2 B2A2 A2A3 A3B3"/></vehicle></routes>)");
    write_text(dir / "s.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="400"/><step-length value="0.1"/></time></configuration>)");
    const auto r = run_cli({"run", "--sumocfg", (dir / "s.sumocfg").string(), "--penetration", "1", "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "sumo" / "warnings.log")) << read_file(dir / "out" / "sumo" / "warnings.log");
    int arrived = 0;
    for (const auto& row : read_rows(dir / "out" / "summary.csv")) arrived += !row.at("arrive_s").empty();
    EXPECT_EQ(arrived, 2);
}

// A break-it review: AVs of a vType with actionStepLength 1 s on a 0.1 s step stood at the end of
// a dropped lane (36 of SUMO's "emergency stop at the end of lane" warnings with idm, 16 with
// FollowerStopper, one braking from 3.1 m/s to 0 in a tick): SUMO took its lane-change decisions
// for them once a second while the bridge commanded them every tick. The AVs' vType copy acts
// every step now (make_av_type): none.
TEST(RoadLaneDrop, AvsOfALongActionStepChangeLanesBeforeTheirLaneEnds) {
    const fs::path dir = fresh_dir("road-action-step");
    ASSERT_TRUE(build_network(dir, R"(<nodes><node id="A" x="0" y="0"/><node id="B" x="500" y="0" type="traffic_light"/>
  <node id="C" x="1000" y="0"/><node id="D" x="1500" y="0"/></nodes>)",
                              R"(<edges><edge id="AB" from="A" to="B" numLanes="2" speed="20"/>
  <edge id="BC" from="B" to="C" numLanes="2" speed="20"/><edge id="CD" from="C" to="D" numLanes="1" speed="20"/></edges>)"));
    write_text(dir / "r.rou.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5"/>
  <vType id="avt" accel="2.6" decel="4.5" sigma="0" length="5" actionStepLength="1"/><route id="r" edges="AB BC CD"/>
  <flow id="f" type="car" route="r" begin="0" end="200" period="3" departLane="best" departSpeed="max"/>
  <flow id="a" type="avt" route="r" begin="1" end="200" period="9" departLane="best" departSpeed="max"/></routes>)");
    write_text(dir / "s.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/></input>
  <time><end value="300"/><step-length value="0.1"/></time></configuration>)");
    for (const std::string controller : {"idm", "follower_stopper"}) {
        const fs::path out = dir / ("out-" + controller);
        const auto r = run_cli({"run", "--sumocfg", (dir / "s.sumocfg").string(), "--av-type", "avt", "--controller", controller,
                                "--no-timeseries", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << controller << ": " << r.err;
        int avs = 0;
        for (const auto& row : read_rows(out / "summary.csv")) avs += row.at("role") == "av";
        EXPECT_GE(avs, 20) << controller;
        const std::string warnings = fs::exists(out / "sumo" / "warnings.log") ? read_file(out / "sumo" / "warnings.log") : "";
        EXPECT_EQ(warnings.find("emergency stop at the end of lane"), std::string::npos) << controller << ":\n" << warnings;
    }
}

// A variable speed sign drops the limit of the middle edge from 25 to 8 m/s at t = 100 s
// (tests/bridge/sumo_vss). A break-it review: AVs before it, already inside the braking envelope
// of the new limit, got -9 m/s^2 (SUMO's emergency-braking warning) where the constant
// deceleration that meets the limit where it starts is about 2; SUMO's drivers there brake at 4.5
// at most. Now the envelope bound is floored at that constant deceleration.
TEST(RoadSpeedSign, AvsBrakeForALoweredLimitAheadNoHarderThanSumosDrivers) {
    const fs::path dir = hand_written_scenario("vss", "road-vss", {"vss.add.xml"});
    const auto hardest = [&](const char* penetration, const std::string& role) {
        const fs::path out = dir / (std::string("out-") + penetration);
        const auto r = run_cli({"run", "--sumocfg", (dir / "vss.sumocfg").string(), "--penetration", penetration,
                                "--timeseries-dt", "0.1", "--out", out.string()});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        double lowest_mps2 = 0.0;
        int rows = 0;
        for (const auto& row : read_rows(out / "timeseries.csv")) {
            const double t_s = std::stod(row.at("t_s"));
            if (row.at("role") != role || t_s < 99.5 || t_s > 110.0) continue;
            lowest_mps2 = std::min(lowest_mps2, std::stod(row.at("accel_mps2")));
            ++rows;
        }
        EXPECT_GT(rows, 100) << role;
        return lowest_mps2;
    };
    const double humans_mps2 = hardest("0", "human");
    const double avs_mps2 = hardest("0.3", "av");
    std::printf("hardest braking after the sign dropped: humans alone %.2f m/s^2, AVs %.2f m/s^2\n", humans_mps2, avs_mps2);
    EXPECT_LT(humans_mps2, -1.0) << "the sign did not slow SUMO's drivers";
    EXPECT_GE(avs_mps2, humans_mps2 - 0.1);
}

// A break-it review: a sumocfg without a step-length ran at the default 1/30 s, at which SUMO
// never applied its variable speed sign's steps (SUMO keeps time in ms, 100 s is no multiple of 33
// ms), and its collision options were replaced by the run's, neither said. Both are said now.
TEST(RoadSumocfg, ANoStepLengthWithAdditionalFilesAndReplacedCollisionOptionsAreSaid) {
    const fs::path dir = hand_written_scenario("vss", "road-vss-notes", {"vss.add.xml"});
    std::string cfg = read_file(dir / "vss.sumocfg");
    cfg = std::regex_replace(cfg, std::regex("<step-length value=\"0.1\"/>"), "");
    cfg = std::regex_replace(cfg, std::regex("</time>"), "</time><processing><collision.action value=\"remove\"/></processing>");
    write_text(dir / "notes.sumocfg", cfg);
    const auto r = run_cli({"run", "--sumocfg", (dir / "notes.sumocfg").string(), "--duration", "2", "--no-timeseries",
                            "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("notes.sumocfg sets no step-length: running at 0.0333 s"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("notes.sumocfg's collision.action 'remove' is replaced by 'warn'"), std::string::npos) << r.err;
    const auto given = run_cli({"run", "--sumocfg", (dir / "notes.sumocfg").string(), "--duration", "2", "--step-length",
                                "0.1", "--no-timeseries", "--out", (dir / "out2").string()});
    EXPECT_EQ(given.exit_code, 0) << given.err;
    EXPECT_EQ(given.err.find("sets no step-length"), std::string::npos) << given.err;
}

// An --av-ids vehicle that departs after the run's end (cutin.rou.xml's "late" departs at 20 s):
// a break-it review's run was simulated and then thrown away with exit 2. Now the run is kept, with
// a warning and the manifest's av_ids_not_seen; an id that never departs (the network emptied) is
// still refused (Road/RoadBadInput unknown_id), and so is a run in which no listed AV drove.
TEST(RoadSumocfg, AnAvIdDepartingAfterTheEndKeepsTheRunAndIsSaid) {
    const fs::path dir = cutin_scenario("road-late-av-id");
    const auto r = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--av-ids", "av,late", "--duration", "10",
                            "--no-timeseries", "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("--av-ids: late did not enter the network before the run's end (t = 10 s)"), std::string::npos) << r.err;
    EXPECT_NE(read_file(dir / "out" / "manifest.json").find("\"av_ids_not_seen\": \"late\""), std::string::npos);
    const auto only_late = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--av-ids", "late", "--duration",
                                    "10", "--no-timeseries", "--out", (dir / "out2").string()});
    EXPECT_EQ(only_late.exit_code, 2) << only_late.err;
    EXPECT_NE(only_late.err.find("more vehicles were due to depart"), std::string::npos) << only_late.err;
    EXPECT_FALSE(fs::exists(dir / "out2"));
    // A misspelt id once every vehicle has departed (at 25 s, vehicles still driving): refused.
    const auto typo = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--av-ids", "av,ghost", "--duration",
                               "25", "--no-timeseries", "--out", (dir / "out3").string()});
    EXPECT_EQ(typo.exit_code, 2) << typo.err;
    EXPECT_NE(typo.err.find("--av-ids: no vehicle with id ghost entered the network"), std::string::npos) << typo.err;
    EXPECT_FALSE(fs::exists(dir / "out3"));
}

// The AVs drive a copy of their vType named "av_<type>". A user's routes with both "car" and
// "av_car" (a break-it review) ended the run at the first AV: "could not add type av_car", exit 2.
// The copy now takes a free name ("av_car_2"), and the user's own av_car vehicles keep theirs.
TEST(RoadSumocfg, AUsersVTypeNamedLikeTheAvCopyIsLeftAlone) {
    const fs::path dir = cutin_scenario("cutin-avname");
    write_text(dir / "own.rou.xml", R"(<routes>
    <vType id="car" accel="2.6" decel="4.5" length="5" sigma="0"/>
    <vType id="av_car" accel="1.0" decel="3" length="4" sigma="0"/>
    <flow id="h" type="car" route="ab" begin="0" end="30" vehsPerHour="600" departLane="best"/>
    <flow id="a" type="av_car" route="ab" begin="0" end="30" vehsPerHour="300" departLane="best"/>
</routes>)");
    write_text(dir / "own.sumocfg", R"(<configuration><input><net-file value="cutin.net.xml"/>
        <route-files value="cutin.rou.xml,own.rou.xml"/></input><time><end value="60"/></time></configuration>)");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "own.sumocfg").string(), "--av-type", "car", "--no-timeseries", "--fcd",
                            "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string fcd = read_file(out / "fcd.xml");
    const std::regex h_as_copy(R"re(id="h\.\d+"[^>]*type="av_car_2")re"), a_as_own(R"re(id="a\.\d+"[^>]*type="av_car")re");
    EXPECT_TRUE(std::regex_search(fcd, h_as_copy)) << "the AVs (flow h) drive the copy av_car_2";
    EXPECT_TRUE(std::regex_search(fcd, a_as_own)) << "the user's av_car vehicles keep their type";
    int avs = 0;
    for (const auto& row : read_rows(out / "summary.csv")) avs += row.at("role") == "av";
    EXPECT_GT(avs, 3);
    // An av_car the file declares after the first AV's take-over (SUMO reads route files in steps
    // of 200 s), its id on the tag's second line: the copy's name was free when it was made, and
    // SUMO failed when it read the user's ("Another vehicle type ... with the id 'av_car' exists",
    // a review of the change).
    write_text(dir / "late.rou.xml", R"(<routes>
    <vType id="car" accel="2.6" decel="4.5" length="5" sigma="0"/>
    <route id="ab" edges="a b"/>
    <vehicle id="a" type="car" route="ab" depart="0"/>
    <vehicle id="c" type="car" route="ab" depart="300"/>
    <vType
        id="av_car" accel="1.0" decel="3" length="4" sigma="0"/>
    <vehicle id="b" type="av_car" route="ab" depart="310"/>
</routes>)");
    write_text(dir / "late.sumocfg", R"(<configuration><input><net-file value="cutin.net.xml"/>
        <route-files value="late.rou.xml"/></input><time><end value="330"/></time></configuration>)");
    const auto late = run_cli({"run", "--sumocfg", (dir / "late.sumocfg").string(), "--av-ids", "a", "--no-timeseries", "--fcd",
                               "--out", (dir / "late").string()});
    ASSERT_EQ(late.exit_code, 0) << late.err;
    EXPECT_NE(read_file(dir / "late" / "fcd.xml").find("type=\"av_car_2\""), std::string::npos);
}

// A --penetration that draws no AV (4 vehicles at 1 %) was a humans-only run labelled with it,
// exit 0 without a word (a break-it review). It is said now; the run stands.
TEST(RoadSumocfg, APenetrationThatDrawsNoAvIsSaid) {
    const fs::path dir = cutin_scenario("road-no-av-drawn");
    const auto r = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--penetration", "0.01", "--duration", "5",
                            "--no-timeseries", "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    int avs = 0;
    for (const auto& row : read_rows(dir / "out" / "summary.csv")) avs += row.at("role") == "av";
    ASSERT_EQ(avs, 0) << "this seed's draw has an AV: pick a lower share";
    EXPECT_NE(r.err.find("--penetration 0.01 drew no AV among"), std::string::npos) << r.err;
    const auto one = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--penetration", "1", "--duration", "5",
                              "--no-timeseries", "--out", (dir / "out1").string()});
    EXPECT_EQ(one.err.find("drew no AV"), std::string::npos) << one.err;
}

// --penetration drew emergency vehicles too (a break-it review on SUMO's game networks): with every
// vehicle drawn (1), the cars, bus and truck are AVs, the ambulance, police car, bicycle, moped and
// motorcycle stay SUMO's; --av-type still makes the ambulances AVs.
TEST(RoadSumocfg, APenetrationDrawsNoEmergencyOrTwoWheeledVehicle) {
    const fs::path dir = cutin_scenario("road-penetration-vclass");
    std::ofstream routes(dir / "cutin.rou.xml", std::ios::trunc);
    routes << "<routes>\n";
    const std::vector<std::pair<std::string, std::string>> types{
        {"car", "passenger"}, {"bus", "bus"}, {"lorry", "truck"}, {"ambulance", "emergency"}, {"police", "authority"},
        {"bike", "bicycle"}, {"moped", "moped"}, {"motorbike", "motorcycle"}};
    for (const auto& [type, vclass] : types)
        routes << "  <vType id=\"" << type << "\" vClass=\"" << vclass << "\" maxSpeed=\"12\"/>\n";
    routes << "  <route id=\"ab\" edges=\"a b\"/>\n";
    for (std::size_t k = 0; k < types.size(); ++k)
        routes << "  <vehicle id=\"" << types[k].first << ".0\" type=\"" << types[k].first << "\" route=\"ab\" depart=\""
               << 2 * k << "\" departSpeed=\"max\"/>\n";
    routes << "</routes>\n";
    routes.close();
    const auto roles = [&](const std::vector<std::string>& rule) {
        std::vector<std::string> args{"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--duration", "30", "--no-timeseries",
                                      "--out", (dir / ("out" + std::to_string(rule.size()))).string()};
        args.insert(args.end(), rule.begin(), rule.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        std::map<std::string, std::string> role;
        for (const auto& row : read_rows(dir / ("out" + std::to_string(rule.size())) / "summary.csv"))
            role[row.at("vehicle")] = row.at("role");
        return role;
    };
    const auto drawn = roles({"--penetration", "1"});
    ASSERT_EQ(drawn.size(), types.size());
    for (const char* id : {"car.0", "bus.0", "lorry.0"}) EXPECT_EQ(drawn.at(id), "av") << id;
    for (const char* id : {"ambulance.0", "police.0", "bike.0", "moped.0", "motorbike.0"}) EXPECT_EQ(drawn.at(id), "human") << id;
    const auto chosen = roles({"--av-type", "ambulance"});
    EXPECT_EQ(chosen.at("ambulance.0"), "av");
    EXPECT_EQ(chosen.at("car.0"), "human");
}

// SUMO's emergency stop at a lane's end sets the speed without its acceleration: a break-it review's
// vehicle went from 9.39 to 0 m/s in one tick with accel_mps2 0 in timeseries.csv. A human inserted
// at 15 m/s 3 m before the end of a lane with no link onto its route's next edge (insertionChecks
// off) overruns it: its accel_mps2 is now the speed change over each tick / dt, -132 m/s^2 there.
TEST(RoadStops, AnEmergencyStopAtALanesEndHasItsDecelerationInTheTimeseries) {
    const fs::path dir = stops_scenario("road-overrun");
    std::ofstream(dir / "overrun.rou.xml")
        << "<routes>\n  <vType id=\"human\" carFollowModel=\"IDM\" accel=\"1.5\" decel=\"2\" length=\"5\" maxSpeed=\"20\""
           " speedDev=\"0\"/>\n  <route id=\"ab\" edges=\"a b\"/>\n  <vehicle id=\"late\" type=\"human\" route=\"ab\" depart=\"1\""
           " departLane=\"1\" departPos=\"393\" departSpeed=\"15\" insertionChecks=\"none\"/>\n</routes>\n";
    std::ofstream(dir / "overrun.sumocfg") << "<configuration><input><net-file value=\"stops.net.xml\"/><additional-files "
                                             "value=\"stops.tll.xml\"/><route-files value=\"overrun.rou.xml\"/></input>"
                                             "<time><step-length value=\"0.1\"/></time></configuration>\n";
    const auto r = run_cli({"run", "--sumocfg", (dir / "overrun.sumocfg").string(), "--duration", "5", "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_NE(read_file(dir / "out" / "sumo" / "warnings.log").find("emergency stop at the end of lane"), std::string::npos);
    double min_accel_mps2 = 0.0, v_before_mps = std::numeric_limits<double>::quiet_NaN();
    int rows = 0;
    for (const auto& row : read_rows(dir / "out" / "timeseries.csv")) {
        const double v_mps = std::stod(row.at("speed_mps")), a_mps2 = std::stod(row.at("accel_mps2"));
        if (!std::isnan(v_before_mps)) {
            EXPECT_NEAR(a_mps2, (v_mps - v_before_mps) / 0.1, 1e-3) << "t = " << row.at("t_s");
        }
        min_accel_mps2 = std::min(min_accel_mps2, a_mps2);
        v_before_mps = v_mps;
        ++rows;
    }
    EXPECT_GT(rows, 30);
    EXPECT_LT(min_accel_mps2, -100.0) << "the stop from 13.2 m/s in one 0.1 s tick";
}

// A calibrator that removes vehicles (its flow below the one arriving) leaves each removed vehicle
// a tick with SUMO's INVALID_DOUBLE_VALUE as its speed before the arrival is reported: read as a
// speed, a break-it review's summary.csv had 60 vehicles with mean speeds of -2.7e6 m/s, and the
// same road with AVs ended with exit 2 ("speed_mps must be within +-1000 m/s") in a ControllerError.
// Such a vehicle is no longer present.
TEST(RoadSumocfg, VehiclesACalibratorRemovesLeaveWithoutAnInvalidSpeed) {
    const fs::path dir = cutin_scenario("cutin-calibrator");
    write_text(dir / "flow.rou.xml", R"(<routes>
    <flow id="f" type="car" route="ab" begin="0" end="100" vehsPerHour="2400" departLane="best" departSpeed="max"/>
</routes>)");
    // Additional files load before the routes: the calibrator's vType and route are here.
    write_text(dir / "cal.add.xml", R"(<additional>
    <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5" maxSpeed="30"/>
    <route id="cal_ab" edges="a b"/>
    <calibrator id="cal" edge="b" pos="50" jamThreshold="0.3">
        <flow begin="0" end="200" route="cal_ab" vehsPerHour="300" speed="15" type="car"/>
    </calibrator>
</additional>)");
    write_text(dir / "cal.sumocfg", R"(<configuration><input><net-file value="cutin.net.xml"/>
        <route-files value="cutin.rou.xml,flow.rou.xml"/><additional-files value="cal.add.xml"/></input>
        <time><end value="150"/><step-length value="0.1"/></time></configuration>)");
    for (const std::string penetration : {"0", "0.3"}) {
        const fs::path out = dir / ("p" + penetration);
        const auto r = run_cli({"run", "--sumocfg", (dir / "cal.sumocfg").string(), "--penetration", penetration, "--seed", "1",
                                "--controller", "idm_sumo", "--timeseries-dt", "0.1", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << penetration << ": " << r.err;
        int vehicles = 0;
        for (const auto& row : read_rows(out / "summary.csv")) {
            ++vehicles;
            const double mean_mps = std::stod(row.at("mean_speed_mps"));
            EXPECT_TRUE(mean_mps >= 0.0 && mean_mps < 40.0) << row.at("vehicle") << ": mean speed " << mean_mps;
        }
        EXPECT_GT(vehicles, 40) << penetration;
        double lowest_mps = 0;
        for (const auto& row : read_rows(out / "timeseries.csv")) lowest_mps = std::min(lowest_mps, std::stod(row.at("speed_mps")));
        EXPECT_GE(lowest_mps, 0.0) << penetration;
    }
}

// A teleport (the sumocfg's time-to-teleport) jumps a vehicle's speed and position: with the
// acceleration read as the speed change over the tick, a break-it review's teleports read 28-250
// m/s^2. Here followers queue behind the stopped cars and teleport
// after 5 s of waiting (tests/bridge/sumo_vss's road, two cars stopped across both lanes for 80 s),
// onto the next edge; no row's acceleration is beyond what the vehicles can do (2.6 up, 9 down).
TEST(RoadStops, ATeleportIsNoAccelerationInTheTimeseries) {
    const fs::path dir = hand_written_scenario("vss", "road-teleport", {"vss.add.xml"});
    write_text(dir / "tp.rou.xml", R"(<routes>
  <vType id="car" accel="2.6" decel="4.5" sigma="0" length="5" maxSpeed="15" speedDev="0" lcStrategic="-1"/>
  <route id="r" edges="e0 e1 e2"/>
  <vehicle id="block0" type="car" route="r" depart="0" departLane="0" departSpeed="max"><stop lane="e1_0" endPos="150" duration="80"/></vehicle>
  <vehicle id="block1" type="car" route="r" depart="0" departLane="1" departSpeed="max"><stop lane="e1_1" endPos="150" duration="80"/></vehicle>
  <flow id="f" type="car" route="r" begin="2" end="40" period="4" departLane="best" departSpeed="max"/>
</routes>)");
    write_text(dir / "tp.sumocfg", R"(<configuration><input><net-file value="vss.net.xml"/><route-files value="tp.rou.xml"/></input>
  <time><end value="120"/><step-length value="0.1"/></time><processing><time-to-teleport value="5"/></processing></configuration>)");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "tp.sumocfg").string(), "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string warnings = read_file(out / "sumo" / "warnings.log");
    ASSERT_NE(warnings.find("Teleporting vehicle"), std::string::npos) << "no teleport: the test shows nothing\n" << warnings;
    // The manifest records the step length and duration the run took from the sumocfg (it had the
    // defaults, 0.0333 and 0; a break-it review).
    const std::string manifest = read_file(out / "manifest.json");
    EXPECT_NE(manifest.find("\"step-length\": \"0.1\""), std::string::npos) << manifest;
    EXPECT_NE(manifest.find("\"duration\": \"120\""), std::string::npos) << manifest;
    int rows = 0;
    for (const auto& row : read_rows(out / "timeseries.csv")) {
        const double a_mps2 = std::stod(row.at("accel_mps2"));
        EXPECT_TRUE(a_mps2 <= 2.6 + 1e-6 && a_mps2 >= -9.0 - 1e-6) << row.at("vehicle") << " at t = " << row.at("t_s") << ": " << a_mps2;
        ++rows;
    }
    EXPECT_GT(rows, 100);
}

// A one-lane road widens to two lanes on an 8 m edge whose right lane only turns right
// (tests/bridge/sumo_shortlane, step 0.5 s): through traffic must change lanes within those 8 m.
// The lane end that binds lay beyond the next edge, where getBestLanes gives no distance and, inside
// the junction before it, no offset: AVs reached the edge at full speed and SUMO stopped them at its
// end in one tick ("emergency stop at the end of lane", 8 and 34 at 30 and 100 % AVs; humans alone
// none; found on SUMO's game network A10KW). Now the engine reads that end from the lanes the AV
// drives without a lane change (lanes_end_before_route) and SUMO's own driver takes the AV there.
TEST(RoadShortLane, AvsChangeLanesOnAShortEdgeWithoutAnEmergencyStop) {
    const fs::path dir = hand_written_scenario("shortlane", "road-shortlane");
    for (const char* penetration : {"0.3", "1"}) {
        const fs::path out = dir / (std::string("out-") + penetration);
        const auto r = run_cli({"run", "--sumocfg", (dir / "shortlane.sumocfg").string(), "--penetration", penetration,
                                "--no-timeseries", "--out", out.string()});
        EXPECT_EQ(r.exit_code, 0) << penetration << ": " << r.err;
        const fs::path warnings = out / "sumo" / "warnings.log";
        const std::string text = fs::exists(warnings) ? read_file(warnings) : "";
        EXPECT_EQ(text.find("emergency"), std::string::npos) << penetration << ": " << text;
        int arrived = 0, rows = 0;
        for (const auto& row : read_rows(out / "summary.csv")) {
            ++rows;
            arrived += !row.at("arrive_s").empty();
        }
        EXPECT_EQ(arrived, rows) << penetration;
        EXPECT_GT(rows, 30) << penetration;
    }
}

// SUMO's game network "highway" (tests/bridge/sumo_game_highway, SUMO's own files; PROVENANCE.md):
// an on-ramp whose cars change lanes right after the junction where the ramp widens. getLeader
// dropped such a leader at once, while its rear still stood in the junction on the AV's lane, and
// the AV accelerated into it (seed 1, 30 % AVs: 2 collisions, 8 records; humans alone none). The
// leader now stays the AV's leader until its rear is on its new lane (keep_leaving_leader).
TEST(RoadJunctionLaneChange, AvsDoNotDriveIntoTheRearOfALeaderThatChangedLanesAfterAJunction) {
    const fs::path src = fs::path(L2D_SOURCE_DIR) / "tests" / "bridge" / "sumo_game_highway";
    const fs::path dir = fresh_dir("road-game-highway");
    fs::create_directories(dir);
    for (const char* f : {"highway.net.xml", "highway.rou.xml", "highway.sumocfg"}) fs::copy_file(src / f, dir / f);
    const auto r = run_cli({"run", "--sumocfg", (dir / "highway.sumocfg").string(), "--seed", "1", "--penetration", "0.3",
                            "--no-timeseries", "--sumo-output", "collision-output", "--out", (dir / "out").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const std::string collisions = read_file(dir / "out" / "sumo" / "collision.xml");
    EXPECT_EQ(collisions.find("<collision "), std::string::npos) << collisions.substr(0, 2000);
    int avs = 0;
    for (const auto& row : read_rows(dir / "out" / "summary.csv")) avs += row.at("role") == "av";
    EXPECT_GT(avs, 50);
}

// A faster vehicle cutting in close ahead of a human-like AV (tests/bridge/sumo_cutin/fastcut.rou.xml:
// "cutter" changes into the AV's lane 2.1 m ahead of it, 8 m/s faster). The default AV controller on
// a SUMO road is SUMO's IDM form (idm_sumo, bridge/run.h default_av_controller), which hardly brakes
// for it; the paper's IDM (`idm`, the default before on every road) asks for about -400 m/s^2. It
// used to get it (standing still in a tick, and "behind" braking from 20 to 4 m/s); now it brakes
// at its vType's emergencyDecel (SUMO's default, 9 m/s^2), the bound of every AV command, and
// slows to about 6 m/s.
TEST(RoadCutIn, TheDefaultAvOfASumoRoadDoesNotStopForAFasterVehicleCuttingInClose) {
    const fs::path dir = hand_written_scenario("cutin", "road-fast-cutin", {"fastcut.rou.xml", "fastcut.sumocfg"});
    struct Lows {
        double av_accel_mps2 = 0, av_speed_mps = 1e9, behind_speed_mps = 1e9;
        bool cut_in = false;
        std::string manifest;
    };
    const auto run_with = [&](const std::vector<std::string>& controller) {
        const fs::path out = dir / (controller.empty() ? "default" : controller.back());
        std::vector<std::string> args{"run", "--sumocfg", (dir / "fastcut.sumocfg").string(), "--av-ids", "av", "--out",
                                      out.string()};
        args.insert(args.end(), controller.begin(), controller.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        Lows lows;
        for (const auto& row : read_rows(out / "timeseries.csv")) {
            const double v = std::stod(row.at("speed_mps"));
            if (row.at("vehicle") == "behind") lows.behind_speed_mps = std::min(lows.behind_speed_mps, v);
            if (row.at("vehicle") != "av") continue;
            lows.av_speed_mps = std::min(lows.av_speed_mps, v);
            lows.av_accel_mps2 = std::min(lows.av_accel_mps2, std::stod(row.at("accel_mps2")));
            if (row.at("leader") == "cutter" && std::stod(row.at("gap_m")) < 5.0 &&
                std::stod(row.at("leader_speed_mps")) > v + 5.0)
                lows.cut_in = true;
        }
        lows.manifest = read_file(out / "manifest.json");
        return lows;
    };
    const Lows by_default = run_with({});
    EXPECT_TRUE(by_default.cut_in) << "the cutter did not cut in close and fast";
    EXPECT_NE(by_default.manifest.find("\"controller\": \"idm_sumo\""), std::string::npos) << by_default.manifest;
    // The generated scenario's options did not apply: "" (they were the platoon's defaults).
    for (const char* option : {"scenario", "lead-profile", "vehicles", "demand"})
        EXPECT_NE(by_default.manifest.find("\"" + std::string(option) + "\": \"\""), std::string::npos) << option;
    EXPECT_GT(by_default.av_accel_mps2, -1.0);
    EXPECT_GT(by_default.av_speed_mps, 19.0);
    EXPECT_GT(by_default.behind_speed_mps, 18.0);
    const Lows paper = run_with({"--controller", "idm"});
    EXPECT_TRUE(paper.cut_in);
    EXPECT_LT(paper.av_accel_mps2, -8.99) << "the paper's IDM brakes hard for it";
    EXPECT_GE(paper.av_accel_mps2, -9.0 - 1e-6) << "no harder than its vType's emergencyDecel";
    EXPECT_LT(paper.av_speed_mps, 10.0);
}

// The AVs of a user's scenario: by id, and the AV vType of SUMO's own outputs.
TEST(RoadSumocfg, AvIdsAndTheirOwnVTypeInSumosOutputs) {
    const fs::path dir = cutin_scenario("cutin-ids");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--av-ids", "late,cutter",
                            "--controller", "follower_stopper", "--fcd", "--sumo-output", "tripinfo-output",
                            "--save-sumocfg", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::set<std::string> avs;
    for (const auto& row : read_rows(out / "summary.csv"))
        if (row.at("role") == "av") avs.insert(row.at("vehicle"));
    EXPECT_EQ(avs, (std::set<std::string>{"cutter", "late"}));
    const std::string fcd = read_file(out / "fcd.xml");
    EXPECT_NE(fcd.find("id=\"cutter\""), std::string::npos);
    EXPECT_NE(fcd.find("type=\"av_merger\""), std::string::npos) << "AVs carry their own vType in SUMO's outputs";
    EXPECT_NE(read_file(out / "sumo" / "tripinfo.xml").find("<tripinfo "), std::string::npos);
    // The kept road and the written configuration run in SUMO itself.
    EXPECT_TRUE(fs::exists(out / "network" / "cutin.net.xml"));
    const std::string sumo = "cd " + out.string() + " && sumo -c run.sumocfg --no-step-log true > sumo.log 2>&1";
    EXPECT_EQ(std::system(sumo.c_str()), 0) << read_file(out / "sumo.log");
}

// --save-sumocfg wrote begin 0 for a sumocfg that begins later (a re-run departed its vehicles at
// other times) and kept an additional file without the file it includes (SUMO: "Cannot read file
// 'network/types/vt.xml'"); a break-it review. Now both are kept and SUMO runs the result.
TEST(RoadSumocfg, SavedSumocfgKeepsTheBeginAndWhatTheFilesInclude) {
    const fs::path dir = cutin_scenario("cutin-include");
    fs::create_directories(dir / "types");
    write_text(dir / "types" / "vt.xml", R"(<additional><vType id="extra" length="5" maxSpeed="12"/></additional>)");
    write_text(dir / "main.add.xml", R"(<additional><include href="types/vt.xml"/></additional>)");
    write_text(dir / "more.rou.xml", R"(<routes><vehicle id="x" type="extra" route="ab" depart="12" departLane="0"/></routes>)");
    write_text(dir / "inc.sumocfg", R"(<configuration><input><net-file value="cutin.net.xml"/>
        <additional-files value="main.add.xml"/><route-files value="cutin.rou.xml,more.rou.xml"/></input>
        <time><begin value="5"/><end value="60"/></time></configuration>)");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "inc.sumocfg").string(), "--save-sumocfg", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out / "network" / "types" / "vt.xml"));
    const std::string saved = read_file(out / "run.sumocfg");
    EXPECT_NE(saved.find("<begin value=\"5\"/>"), std::string::npos) << saved;
    EXPECT_NE(saved.find("<end value=\"60\"/>"), std::string::npos) << saved;
    EXPECT_NE(saved.find("<additional-files value=\"network/main.add.xml\"/>"), std::string::npos) << saved;
    const std::string sumo = "cd " + out.string() + " && sumo -c run.sumocfg --no-step-log true > sumo.log 2>&1";
    EXPECT_EQ(std::system(sumo.c_str()), 0) << read_file(out / "sumo.log");
}

// --save-sumocfg kept an additional file as it was: its detector's output "../elsewhere/e1.xml" made
// `sumo -c run.sumocfg` fail (no such folder beside the kept road; a break-it review), and an
// absolute output would have been written into the user's folder. Now the kept copy writes every
// output beside itself in OUT/network/, and the run's own detector outputs in OUT/sumo/ stay as the run wrote them.
TEST(RoadSumocfg, SavedSumocfgWritesTheDetectorsOutputsBesideTheKeptRoad) {
    // Also with the additional file gzipped, which SUMO reads as the plain one: it was refused as
    // "not well-formed XML" (a break-it review); its rewritten copies are gzipped too.
    for (const bool gzipped : {false, true}) {
        const fs::path dir = cutin_scenario(gzipped ? "cutin-detectors-gz" : "cutin-detectors");
        fs::create_directories(dir / "abs");
        write_text(dir / "det.add.xml", "<additional>\n  <inductionLoop id=\"d1\" lane=\"a_0\" pos=\"100\" period=\"10\" "
                                        "file=\"../elsewhere/e1.xml\"/>\n  <inductionLoop id=\"d2\" lane=\"a_0\" pos=\"150\" "
                                        "period=\"10\" file=\"" + (dir / "abs" / "e2.xml").string() + "\"/>\n</additional>\n");
        if (gzipped) {
            ASSERT_EQ(std::system(("gzip " + (dir / "det.add.xml").string()).c_str()), 0);
        }
        const std::string additional = gzipped ? "det.add.xml.gz" : "det.add.xml";
        write_text(dir / "det.sumocfg", R"(<configuration><input><net-file value="cutin.net.xml"/>
            <additional-files value=")" + additional + R"("/><route-files value="cutin.rou.xml"/></input>
            <time><end value="60"/></time></configuration>)");
        const fs::path out = dir / "out";
        const auto r = run_cli({"run", "--sumocfg", (dir / "det.sumocfg").string(), "--av-ids", "av", "--save-sumocfg",
                                "--no-timeseries", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << additional << ": " << r.err;
        const std::string run_e1 = read_file(out / "sumo" / "e1.xml"), run_e2 = read_file(out / "sumo" / "e2.xml");
        EXPECT_NE(run_e1.find("<interval "), std::string::npos) << run_e1;
        const std::string sumo = "cd " + out.string() + " && sumo -c run.sumocfg --no-step-log true > sumo.log 2>&1";
        ASSERT_EQ(std::system(sumo.c_str()), 0) << read_file(out / "sumo.log");
        EXPECT_NE(read_file(out / "network" / "e1.xml").find("<interval "), std::string::npos) << additional;
        EXPECT_NE(read_file(out / "network" / "e2.xml").find("<interval "), std::string::npos) << additional;
        EXPECT_FALSE(fs::exists(dir / "abs" / "e2.xml")) << "the saved configuration wrote into the user's folder";
        EXPECT_EQ(read_file(out / "sumo" / "e1.xml"), run_e1) << "the run's own output was overwritten";
        EXPECT_EQ(read_file(out / "sumo" / "e2.xml"), run_e2);
        if (gzipped) {
            EXPECT_TRUE(is_gzip_file((out / "network" / additional).string())) << "the kept copy is no longer gzipped";
        }
    }
}

// The libtraci path (--gui, here with sumo headless) runs a user's scenario the same way as libsumo.
TEST(RoadSumocfg, LibtraciPathGivesTheSameRunAsLibsumo) {
    const fs::path dir = cutin_scenario("cutin-traci");
    const std::vector<std::string> common{"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--av-type", "auto",
                                          "--controller", "lstm"};
    auto a = common, b = common;
    a.insert(a.end(), {"--out", (dir / "libsumo").string()});
    b.insert(b.end(), {"--gui", "--sumo-binary", "sumo", "--out", (dir / "libtraci").string()});
    ASSERT_EQ(run_cli(a).exit_code, 0);
    const auto r = run_cli(b);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_file(dir / "libsumo" / "summary.csv"), read_file(dir / "libtraci" / "summary.csv"));
    EXPECT_EQ(read_file(dir / "libsumo" / "timeseries.csv"), read_file(dir / "libtraci" / "timeseries.csv"));
}

// --penetration: a seeded draw per vehicle id, the same for the same seed, and about the share asked.
TEST(RoadPenetration, ReproducibleBySeed) {
    const fs::path dir = fresh_dir("penetration");
    auto avs_of = [&](const std::string& seed, const std::string& name) {
        const fs::path out = dir / name;
        const auto r = run_cli({"run", "--scenario", "freeway", "--duration", "120", "--step-length", "0.1",
                                "--penetration", "0.1", "--seed", seed, "--timeseries-dt", "off", "--out", out.string()});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        std::set<std::string> avs;
        int vehicles = 0;
        for (const auto& row : read_rows(out / "summary.csv")) {
            ++vehicles;
            if (row.at("role") == "av") avs.insert(row.at("vehicle"));
        }
        EXPECT_GT(vehicles, 150);
        const double share = static_cast<double>(avs.size()) / vehicles;
        EXPECT_GT(share, 0.05) << avs.size() << " of " << vehicles;
        EXPECT_LT(share, 0.15) << avs.size() << " of " << vehicles;
        return avs;
    };
    const auto a = avs_of("1", "a"), b = avs_of("1", "b"), c = avs_of("2", "c");
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
}

// Position and lane are read only on the ticks a sink records them (RoadReads): a run writing
// timeseries rows every 1 s has, at each of its rows, exactly the row of the same run writing every
// tick, and the same summary.csv (the summary never reads position or lane).
TEST(RoadReads, RowsEverySecondEqualTheEveryTickRunsRowsAndTheSummaryIsUnchanged) {
    const fs::path dir = fresh_dir("road-reads");
    auto run_with = [&](const std::string& every, const std::string& name) {
        const auto r = run_cli({"run", "--scenario", "ring2", "--duration", "20", "--step-length", "0.1",
                                "--penetration", "0.1", "--controller", "lstm", "--seed", "3", "--timeseries-dt", every,
                                "--out", (dir / name).string()});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return dir / name;
    };
    const fs::path all = run_with("0", "every-tick"), sparse = run_with("1", "every-second");
    EXPECT_EQ(read_file(all / "summary.csv"), read_file(sparse / "summary.csv"));
    std::map<std::pair<std::string, std::string>, std::map<std::string, std::string>> by_tick;
    for (auto& row : read_rows(all / "timeseries.csv")) by_tick[{row.at("t_s"), row.at("vehicle")}] = row;
    const auto rows = read_rows(sparse / "timeseries.csv");
    ASSERT_GT(rows.size(), 20u * 10u);  // 21 rows of t, a few dozen vehicles each
    std::set<std::string> times;
    for (const auto& row : rows) {
        times.insert(row.at("t_s"));
        const auto it = by_tick.find({row.at("t_s"), row.at("vehicle")});
        ASSERT_NE(it, by_tick.end()) << row.at("t_s") << " " << row.at("vehicle");
        EXPECT_EQ(row, it->second);
        EXPECT_NE(row.at("position_m"), "nan");
        EXPECT_NE(row.at("lane"), "-1");
    }
    EXPECT_EQ(times.size(), 21u);
}

// The freeway preset forms stop-and-go waves from human demand alone: upstream of the merge the
// speed at a fixed place drops below 10 m/s, recovers above 15 m/s and drops again, while the
// road downstream of the bottleneck flows freely.
TEST(RoadFreeway, HumansAloneFormStopAndGoWavesUpstreamOfTheMerge) {
    const fs::path out = fresh_dir("freeway-humans");
    const auto r = run_cli({"run", "--scenario", "freeway", "--duration", "900", "--step-length", "0.1",
                            "--timeseries-dt", "1", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Mean speed per 10 s of the vehicles between x = 2300 and 2500 m, and downstream (x > 3500 m).
    std::map<int, std::pair<double, int>> upstream;
    double down_sum = 0;
    int down_n = 0;
    for (const auto& row : read_rows(out / "timeseries.csv")) {
        const double x = std::stod(row.at("position_m")), v = std::stod(row.at("speed_mps")), t = std::stod(row.at("t_s"));
        if (x >= 2300 && x < 2500) {
            auto& cell = upstream[static_cast<int>(t / 10)];
            cell.first += v;
            ++cell.second;
        }
        if (x > 3500 && t > 300) {
            down_sum += v;
            ++down_n;
        }
    }
    int phase = 0;  // 0: waiting for a drop below 10, 1: for a recovery above 15, 2: for a second drop
    for (const auto& [bin, cell] : upstream) {
        const double v = cell.first / cell.second;
        if (phase == 0 && v < 10) phase = 1;
        else if (phase == 1 && v > 15) phase = 2;
        else if (phase == 2 && v < 10) phase = 3;
    }
    EXPECT_EQ(phase, 3) << "no stop, go, stop sequence at x = 2300-2500 m";
    ASSERT_GT(down_n, 0);
    EXPECT_GT(down_sum / down_n, 24.0) << "downstream of the merge traffic flows";
}

// An --idm-params '*' row drives the freeway's humans (bridge/flow_scenarios.cpp): the sources carry
// it in vType "human" (also ring2's), and in a run v0 = 10 m/s, the vType's maxSpeed, caps every
// vehicle, all humans here (without the row they depart at the lane's 33 m/s x speedFactor).
TEST(RoadIdmParams, TheStarRowSetsTheHumanVTypeAndCapsTheFreewayAtV0) {
    const fs::path dir = fresh_dir("road-idm-params");
    fs::create_directories(dir);
    write_text(dir / "idm.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,10,0.8,2.5,3,1.5,3\n");
    const std::string vtype = "<vType id=\"human\" carFollowModel=\"IDM\" accel=\"0.8\" decel=\"2.5\" emergencyDecel=\"9\""
                              " tau=\"1.5\" minGap=\"3\" delta=\"3\" length=\"5\" maxSpeed=\"10\"";
    for (const std::string name : {"freeway", "ring2"}) {
        const auto r = run_cli({"run", "--scenario", name, "--idm-params", (dir / "idm.csv").string(),
                                "--write-sumo-sources", (dir / name).string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(read_file(dir / name / (name + ".rou.xml")).find(vtype), std::string::npos) << name;
    }
    const fs::path out = dir / "run";
    const auto r = run_cli({"run", "--scenario", "freeway", "--idm-params", (dir / "idm.csv").string(), "--duration",
                            "60", "--step-length", "0.1", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    double max_speed = 0;
    int rows = 0;
    for (const auto& row : read_rows(out / "timeseries.csv")) {
        max_speed = std::max(max_speed, std::stod(row.at("speed_mps")));
        ++rows;
    }
    EXPECT_GT(rows, 10000);
    EXPECT_LE(max_speed, 10.0 + 1e-6);
    EXPECT_GT(max_speed, 9.9) << "the humans drive at their v0";
}

// On freeway and ring2 the human-IDM AV (--controller idm), picked among the humans, drives with the
// '*' row as they do, an explicit --controller-param winning; the manifest records what the AVs
// used. (They kept the idm controller's defaults: "*: defaults".)
TEST(RoadIdmParams, TheStarRowDrivesTheHumanIdmAvsOfTheFreewayUnlessAControllerParamOverridesIt) {
    const fs::path dir = fresh_dir("road-idm-av");
    fs::create_directories(dir);
    write_text(dir / "idm.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,12,0.8,2.5,3,1.5,3\n");
    const auto manifest = [&](const std::string& name, std::vector<std::string> extra) {
        std::vector<std::string> args{"run", "--scenario", "freeway", "--controller", "idm", "--av-type", "human",
                                      "--idm-params", (dir / "idm.csv").string(), "--duration", "5", "--out",
                                      (dir / name).string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
        return read_file(dir / name / "manifest.json");
    };
    const std::string used = "\"av_controller_params\": \"*: a_max_mps2=0.8 b_mps2=2.5 delta=3 s0_m=3 tau_s=1.5 v0_mps=";
    const std::string star = manifest("star", {});
    EXPECT_NE(star.find(used + "12\""), std::string::npos) << star;
    const std::string overridden = manifest("overridden", {"--controller-param", "v0_mps=20"});
    EXPECT_NE(overridden.find(used + "20\""), std::string::npos) << overridden;
}

/// The highest speed_mps of each role ("av", "human") in a run's timeseries.csv.
std::map<std::string, double> max_speed_by_role(const fs::path& out) {
    std::map<std::string, double> max_mps;
    for (const auto& row : read_rows(out / "timeseries.csv")) {
        double& m = max_mps[row.at("role")];
        m = std::max(m, std::stod(row.at("speed_mps")));
    }
    return max_mps;
}

// The AVs of freeway and ring2 are picked among the humans, whose vType's maxSpeed is the '*' row's
// v0 (15 m/s); the AVs' own vType copy gets maxSpeed kCommandedMaxSpeed_mps (60 m/s,
// bridge/sumo_engine_impl.inc), so an AV controller asking for more than the humans' v0 gets it, up
// to the lane limit x speedFactor. Before, the bridge's cap at SUMO's allowed speed held the AVs at
// 15 m/s whatever --controller-param v0_mps said. At 1000 veh/h the AVs have room to speed up
// behind the 15 m/s humans; SUMO's outputs keep the type "av_human" (no singular "av_human@ID").
TEST(RoadIdmParams, TheStarRowsV0CapsTheFreewaysHumansButNotItsAvs) {
    const fs::path dir = fresh_dir("road-idm-av-speed");
    fs::create_directories(dir);
    write_text(dir / "idm.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,15,1.5,2,2,1,4\n");
    const fs::path out = dir / "run";
    const auto r = run_cli({"run", "--scenario", "freeway", "--idm-params", (dir / "idm.csv").string(), "--demand",
                            "1000", "--penetration", "0.5", "--controller", "idm", "--controller-param", "v0_mps=25",
                            "--duration", "60", "--step-length", "0.1", "--fcd", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::map<std::string, double> max_mps = max_speed_by_role(out);
    ASSERT_EQ(max_mps.count("av"), 1u) << "no AV in the run";
    EXPECT_LE(max_mps.at("human"), 15.0 + 1e-6) << "the humans keep their vType's maxSpeed";
    EXPECT_GT(max_mps.at("av"), 18.0) << "the AVs are no longer capped at the humans' v0";
    const std::string fcd = read_file(out / "fcd.xml");
    EXPECT_NE(fcd.find("type=\"av_human\""), std::string::npos);
    EXPECT_EQ(fcd.find("type=\"av_human@"), std::string::npos);
}

// SUMO draws every freeway vehicle's speedFactor from normc(1, 0.1, 0.8, 1.2) as it departs, AVs
// included (they are picked among the humans). An AV then drives with its vType's mean (1): its
// cap is the lane limit, 33.33 m/s, not up to 1.2 x it, and when it departed faster than that it
// slows to it at the vType's decel (1.5 m/s^2), not in one tick. Before, the AVs kept their draw
// (cruising at up to 39.7 m/s here), and capping alone braked them at -63 m/s^2 in their first tick.
TEST(RoadIdmParams, FreewayAvsDriveAtTheLaneLimitNotAtTheirDrawnSpeedFactor) {
    const fs::path out = fresh_dir("road-av-speed-factor");
    const auto r = run_cli({"run", "--scenario", "freeway", "--demand", "1200", "--penetration", "0.3", "--controller",
                            "idm", "--controller-param", "v0_mps=45", "--duration", "120", "--step-length", "0.1",
                            "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double limit_mps = 33.33, decel_mps2 = 1.5;
    std::map<std::string, double> first_s;
    double settled_max_mps = 0, above_limit_min_accel = 0;
    int av_rows = 0;
    for (const auto& row : read_rows(out / "timeseries.csv")) {
        if (row.at("role") != "av") continue;
        ++av_rows;
        const double t = std::stod(row.at("t_s")), v = std::stod(row.at("speed_mps"));
        const double t0 = first_s.emplace(row.at("vehicle"), t).first->second;
        if (t > t0 + 0.05 && v > limit_mps + 1e-6)
            above_limit_min_accel = std::min(above_limit_min_accel, std::stod(row.at("accel_mps2")));
        if (t >= t0 + 10.0) settled_max_mps = std::max(settled_max_mps, v);
    }
    ASSERT_GT(first_s.size(), 5u) << "AVs in the run";
    ASSERT_GT(av_rows, 1000);
    EXPECT_LE(settled_max_mps, limit_mps + 1e-6) << "after 10 s every AV is within the lane limit";
    EXPECT_GT(settled_max_mps, limit_mps - 0.1) << "and some AV drives at it";
    EXPECT_GE(above_limit_min_accel, -decel_mps2 - 1e-3) << "slowing to the limit at the vType's decel";
}

// With --sumocfg the vTypes are the user's: an AV's copy keeps its maxSpeed, which caps it. "late"
// (vType human, maxSpeed 16) drives alone behind the others, its IDM asking for 25 m/s.
TEST(RoadSumocfg, AnAvKeepsTheMaxSpeedOfTheUsersVType) {
    const fs::path dir = cutin_scenario("cutin-av-max-speed");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--av-ids", "late", "--controller",
                            "idm", "--controller-param", "v0_mps=25", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double av_max_mps = max_speed_by_role(out).at("av");
    EXPECT_LE(av_max_mps, 16.0 + 1e-6);
    EXPECT_GT(av_max_mps, 15.9) << "late drives at its vType's maxSpeed";
}

// Any b the --idm-params file accepts (up to 10 m/s^2) runs on every generated SUMO road: each
// human vType has emergencyDecel = max(9, b) (bridge/sumo_network.h). With emergencyDecel 9 and
// decel 9.5, SUMO 1.15 aborted this freeway run before 60 s (assertion vNext >= vMinEmergency in
// MSCFModel::finalizeSpeed, exit 134); b up to 9 keeps emergencyDecel 9 (the committed sources).
TEST(RoadIdmParams, ABAboveNineGetsAnEmergencyDecelOfBAndRuns) {
    const fs::path dir = fresh_dir("road-idm-hard-braking");
    fs::create_directories(dir);
    write_text(dir / "idm.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,40,1,9.5,2,1,4\n");
    for (const std::string name : {"platoon", "ring", "freeway", "ring2"}) {
        const auto r = run_cli({"run", "--scenario", name, "--idm-params", (dir / "idm.csv").string(),
                                "--write-sumo-sources", (dir / name).string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const std::string routes = read_file(dir / name / (name + ".rou.xml"));
        EXPECT_NE(routes.find("decel=\"9.5\" emergencyDecel=\"9.5\""), std::string::npos) << name;
        EXPECT_EQ(routes.find("emergencyDecel=\"9\""), std::string::npos) << name;
    }
    for (const std::string name : {"freeway", "ring"}) {
        const auto r = run_cli({"run", "--scenario", name, "--idm-params", (dir / "idm.csv").string(), "--duration",
                                "60", "--out", (dir / ("run-" + name)).string()});
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
        EXPECT_TRUE(fs::exists(dir / ("run-" + name) / "summary.csv")) << name;
    }
}

// --sumocfg runs the user's vTypes unchanged: --idm-params cannot apply, and says where to set them.
TEST(RoadIdmParams, SumocfgRefusesTheFileAndSaysToSetTheVTypesCarFollowModel) {
    const fs::path dir = cutin_scenario("road-idm-sumocfg");
    write_text(dir / "idm.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,10,1,1.5,2,1,4\n");
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--sumocfg", (dir / "cutin.sumocfg").string(), "--idm-params",
                            (dir / "idm.csv").string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--idm-params: does not apply to --sumocfg"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("set the carFollowModel parameters"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "outputs written";
}

struct RoadBadCase {
    std::string name;
    std::vector<std::string> args;  // DIR is the case's folder (with the cut-in files)
    std::string expect;
};
void PrintTo(const RoadBadCase& c, std::ostream* os) { *os << c.name; }
class RoadBadInput : public ::testing::TestWithParam<RoadBadCase> {};

TEST_P(RoadBadInput, OneLineExitTwoNothingWritten) {
    const RoadBadCase& c = GetParam();
    const fs::path dir = cutin_scenario("road-bad-" + c.name);
    write_text(dir / "nonet.sumocfg", "<configuration><input><route-files value=\"cutin.rou.xml\"/></input></configuration>\n");
    write_text(dir / "missingnet.sumocfg",
               "<configuration><input><net-file value=\"gone.net.xml\"/></input></configuration>\n");
    write_text(dir / "notxml.sumocfg", "this is not a SUMO configuration\n");
    write_text(dir / "broken.rou.xml", "<routes><vehicle id=\"x\" route=\"nowhere\" depart=\"0\"/></routes>\n");
    write_text(dir / "badroutes.sumocfg", "<configuration><input><net-file value=\"cutin.net.xml\"/>"
                                          "<route-files value=\"broken.rou.xml\"/></input></configuration>\n");
    write_text(dir / "steps.sumocfg", "<configuration><input><net-file value=\"cutin.net.xml\"/>"
                                      "<route-files value=\"cutin.rou.xml\"/></input><time><step-length value=\"0.5\"/>"
                                      "</time></configuration>\n");
    std::vector<std::string> args{"run"};
    for (std::string a : c.args) {
        const auto at = a.find("DIR");
        if (at != std::string::npos) a.replace(at, 3, dir.string());
        args.push_back(a);
    }
    const fs::path out = dir / "out";
    args.insert(args.end(), {"--out", out.string()});
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "outputs written";
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos) << e.path() << " left behind";
}

INSTANTIATE_TEST_SUITE_P(
    Road, RoadBadInput,
    ::testing::Values(
        RoadBadCase{"missing_sumocfg", {"--sumocfg", "DIR/none.sumocfg"}, "none.sumocfg: cannot open SUMO configuration: No such file"},
        RoadBadCase{"not_a_config", {"--sumocfg", "DIR/notxml.sumocfg"}, "not a SUMO configuration"},
        RoadBadCase{"no_net_file", {"--sumocfg", "DIR/nonet.sumocfg"}, "names no net-file"},
        RoadBadCase{"missing_net_file", {"--sumocfg", "DIR/missingnet.sumocfg"}, "net-file"},
        RoadBadCase{"broken_routes", {"--sumocfg", "DIR/badroutes.sumocfg"}, "SUMO failed to load"},
        RoadBadCase{"unknown_vtype", {"--sumocfg", "DIR/cutin.sumocfg", "--av-type", "robot"}, "--av-type robot: no vehicle"},
        RoadBadCase{"unknown_id", {"--sumocfg", "DIR/cutin.sumocfg", "--av-ids", "av,ghost"}, "--av-ids: no vehicle with id ghost"},
        RoadBadCase{"penetration_above_one", {"--scenario", "freeway", "--penetration", "1.5"}, "--penetration: 1.5 is outside [0, 1]"},
        RoadBadCase{"penetration_negative", {"--sumocfg", "DIR/cutin.sumocfg", "--penetration", "-0.1"}, "--penetration: -0.1"},
        RoadBadCase{"conflicting_scenario", {"--sumocfg", "DIR/cutin.sumocfg", "--scenario", "ring"}, "--scenario: conflicts with --sumocfg"},
        RoadBadCase{"conflicting_vehicles", {"--sumocfg", "DIR/cutin.sumocfg", "--vehicles", "9"}, "--vehicles: conflicts with --sumocfg"},
        RoadBadCase{"conflicting_step", {"--sumocfg", "DIR/steps.sumocfg", "--step-length", "0.1"}, "--step-length: 0.1 s conflicts"},
        RoadBadCase{"euler_sumocfg", {"--sumocfg", "DIR/cutin.sumocfg", "--engine", "euler"}, "--engine euler: scenario 'sumocfg' is a SUMO road"},
        RoadBadCase{"euler_freeway", {"--scenario", "freeway", "--engine", "euler"}, "--engine euler: scenario 'freeway'"},
        RoadBadCase{"rule_on_platoon", {"--penetration", "0.1"}, "only for SUMO roads"}),
    [](const ::testing::TestParamInfo<RoadBadCase>& p) { return p.param.name; });

}  // namespace
}  // namespace l2d

namespace l2d {
namespace {

// Issue 13 point 4 / F8: SIGINT, SIGTERM and SIGHUP end a run cleanly: exit 128 + signal, nothing
// in --out, no staging folder beside it and no scratch folder (SUMO's network) left in TMPDIR.
class RunSignal : public ::testing::TestWithParam<int> {};

TEST_P(RunSignal, EndsCleanlyWithNothingLeftBehind) {
    const int sig = GetParam();
    const fs::path dir = fresh_dir("run-signal-" + std::to_string(sig));
    const fs::path tmp = dir / "tmp", out = dir / "out";
    fs::create_directories(tmp);
    setenv("TMPDIR", tmp.c_str(), 1);
    test::Child child = test::start_cli({"run", "--scenario", "ring", "--duration", "100000", "--out", out.string()},
                                        dir / "logs");
    unsetenv("TMPDIR");
    // Wait until the loop runs (the first line is printed once SUMO has loaded).
    for (int k = 0; k < 200 && read_file(child.out).find("ticks") == std::string::npos; ++k) usleep(50'000);
    usleep(500'000);
    ASSERT_EQ(kill(child.pid, sig), 0);
    EXPECT_EQ(child.wait(), 128 + sig);
    EXPECT_NE(read_file(child.err).find("interrupted by SIG"), std::string::npos) << read_file(child.err);
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_TRUE(e.path() == tmp || e.path() == dir / "logs") << e.path() << " left behind";
    EXPECT_TRUE(fs::is_empty(tmp)) << "scratch folder left in TMPDIR";
}

INSTANTIATE_TEST_SUITE_P(Signals, RunSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP));

// Issue 13 F8, SIGKILL: nothing can clean up after a SIGKILL, so the staging folder stays beside
// --out (nothing of it is visible in --out); the next run on the same --out removes it.
TEST(RunKill, StagingAndScratchFoldersOfAKilledRunAreRemovedByTheNextRun) {
    const fs::path dir = fresh_dir("run-sigkill");
    const fs::path out = dir / "out";
    test::Child child = test::start_cli({"run", "--scenario", "ring", "--duration", "100000", "--out", out.string()},
                                        dir / "logs");
    for (int k = 0; k < 200 && read_file(child.out).find("ticks") == std::string::npos; ++k) usleep(50'000);
    usleep(300'000);
    ASSERT_EQ(kill(child.pid, SIGKILL), 0);
    EXPECT_EQ(child.wait(), 128 + SIGKILL);
    const auto staging = [&] {
        int n = 0;
        for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(".out.staging-", 0) == 0;
        return n;
    };
    EXPECT_EQ(staging(), 1) << "the killed run's staging folder";
    EXPECT_FALSE(fs::exists(out));
    // Its scratch folder in TMPDIR (issue 13 F8, SIGKILL), and one of a live process (this test's).
    const std::string killed_prefix = "l2d-run-" + std::to_string(child.pid) + "-";
    const auto scratch = [&] {
        int n = 0;
        for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
            n += e.path().filename().string().rfind(killed_prefix, 0) == 0;
        return n;
    };
    EXPECT_EQ(scratch(), 1) << "the killed run's scratch folder";
    const fs::path live = fs::temp_directory_path() / ("l2d-run-" + std::to_string(getpid()) + "-livetest");
    fs::create_directories(live);
    const auto r = run_cli({"run", "--engine", "euler", "--duration", "1", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(staging(), 0) << "left behind by the next run";
    EXPECT_EQ(scratch(), 0) << "the next run removes the scratch folder of a process that is gone";
    EXPECT_TRUE(fs::exists(live)) << "a live process's scratch folder stays";
    fs::remove_all(live);
    EXPECT_TRUE(fs::exists(out / "manifest.json"));
}

}  // namespace
}  // namespace l2d

namespace l2d {
namespace {

// Issue 13 F4, F7, F13: numeric inputs outside their physical range exit 2 at once, with one line
// naming the option or file, and nothing written (before: SUMO hung on a = b = 1e-300, a huge
// duration wrote until the disk was full).
TEST(RunBounds, ImplausibleNumbersAreRefusedBeforeTheRun) {
    const fs::path dir = fresh_dir("run-bounds");
    fs::create_directories(dir);
    write_text(dir / "tiny.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,30,1e-300,1e-300,2,1,4\n");
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
        {{"--duration", "1e12"}, "--duration: "},
        {{"--duration", "1e308"}, "--duration: "},
        {{"--duration", "inf"}, "--duration: inf is not a finite number of seconds >= 0"},  // said "must be positive"
        {{"--step-length", "1e-9"}, "--step-length: "},
        {{"--scenario", "ring", "--ring-length", "1e300"}, "--ring-length: "},
        {{"--idm-params", (dir / "tiny.csv").string()}, "a_max_mps2 = 1e-300 is outside the plausible range"},
        {{"--scenario", "ring", "--idm-params", (dir / "tiny.csv").string()}, "a_max_mps2 = 1e-300 is outside the plausible range"},
        {{"--sensor-noise", "1e308"}, "--sensor-noise: "},
        {{"--timeseries-dt", "1e300"}, "--timeseries-dt: 1e+300 s is above the limit of 1000000 s"},
        {{"--controller", "idm", "--controller-param", "v0_mps=1e308"},
         "controller 'idm': v0_mps = 1e+308 is outside the plausible range [0, 70]"},
        {{"--controller", "follower_stopper", "--controller-param", "d1_mps2=1e-300"},
         "controller 'follower_stopper': d1_mps2 = 1e-300 is outside the plausible range"},
        {{"--scenario", "ring", "--vehicles", "10000000"}, "--vehicles: "},
        {{"--scenario", "ring", "--vehicles", "2000", "--ring-length", "20000", "--duration", "1000000"},
         "timeseries.csv would be about"}};
    for (const auto& [args, expect] : cases) {
        std::vector<std::string> argv{"run"};
        argv.insert(argv.end(), args.begin(), args.end());
        argv.insert(argv.end(), {"--out", (dir / "out").string()});
        const auto r = run_cli(argv);
        EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out"));
    }
    // F4's third case: validate with the same file (it hung in SUMO's insertion as run did).
    const auto v = run_cli({"validate", "--engines", "sumo", "--idm-params", (dir / "tiny.csv").string(), "--out",
                            (dir / "validate").string()});
    EXPECT_EQ(v.exit_code, 2) << v.err;
    EXPECT_EQ(count_lines(v.err), 1) << v.err;
    EXPECT_NE(v.err.find("a_max_mps2 = 1e-300 is outside the plausible range"), std::string::npos) << v.err;
}

}  // namespace
}  // namespace l2d
