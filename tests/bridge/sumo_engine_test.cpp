// SUMO engine tests (libsumo in-process; ctest runs each TEST in its own process, and libsumo
// allows one simulation per process at a time).
#include "bridge/engine.h"
#include "bridge/lead_profile.h"
#include "bridge/scenario.h"
#include "bridge/sumo_network.h"
#include "tests/bridge/test_util.h"

#include <libsumo/libsumo.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace l2d {
namespace {

ScenarioSpec make(const std::string& name, ScenarioOptions opt) { return ScenarioRegistry::instance().create(name, opt); }

TEST(SumoEngine, RingSmokeRunUsesTheTrueDtAndMatchesSumosOwnLeaderGaps) {
    ScenarioOptions opt;
    opt.duration_s = 20;
    const ScenarioSpec s = make("ring", opt);
    EngineOptions eopt;
    eopt.work_dir = test::fresh_dir("sumo-ring").string();
    std::filesystem::create_directories(eopt.work_dir);
    auto engine = EngineRegistry::instance().create("sumo", eopt);
    engine->load(s);
    EXPECT_DOUBLE_EQ(engine->dt_s(), 0.033);  // 1/30 s requested; SUMO's clock has 1 ms resolution
    EXPECT_NE(engine->version().find("1."), std::string::npos) << engine->version();
    std::vector<Departure> departed;
    engine->take_departures(departed);
    ASSERT_EQ(departed.size(), s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        EXPECT_EQ(departed[i].slot, i);
        EXPECT_EQ(departed[i].id, s.vehicles[i].id);
        if (s.vehicles[i].role != Role::Human) engine->take_control(i, true);
    }
    std::vector<VehicleState> st(s.size());
    for (int k = 0; k < 150; ++k) {
        for (std::size_t i = 0; i < s.size(); ++i)
            if (s.vehicles[i].role == Role::Av) engine->command_speed(i, 4.0);
        engine->step();
    }
    EXPECT_NEAR(engine->time_s(), 150 * 0.033, 1e-9);
    std::vector<RoadVehicle> road;
    engine->read_road(road, l2d::RoadReads::all());
    ASSERT_EQ(road.size(), s.size());
    for (std::size_t i = 0; i < s.size(); ++i) st[i] = road[i].state;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const std::size_t l = static_cast<std::size_t>(s.leader_index(i));
        const auto [leader, gap_excl_mingap] = libsumo::Vehicle::getLeader(s.vehicles[i].id, 200.0);
        ASSERT_EQ(leader, s.vehicles[l].id);
        const double sumo_gap = gap_excl_mingap + libsumo::Vehicle::getMinGap(s.vehicles[i].id);
        EXPECT_NEAR(s.gap_m(i, st[i].position_m, st[l].position_m), sumo_gap, 1e-6) << s.vehicles[i].id;
        // The engine reports the same leader and gap (getLeader + minGap).
        EXPECT_EQ(road[i].leader_slot, static_cast<long long>(l));
        EXPECT_NEAR(road[i].gap_m, sumo_gap, 1e-9);
        EXPECT_GE(st[i].fuel_rate_mgps.value(), 0.0);  // 0 while braking (fuel cut-off); totals are checked below
    }
    EXPECT_NEAR(st[0].speed_mps, 4.0, 1e-9);  // the AV's commanded speed is applied exactly
    // A read without position and lane (RoadReads::none) leaves exactly those out (NaN, -1).
    std::vector<RoadVehicle> lean;
    engine->read_road(lean, l2d::RoadReads::none());
    ASSERT_EQ(lean.size(), road.size());
    for (std::size_t i = 0; i < road.size(); ++i) {
        EXPECT_TRUE(std::isnan(lean[i].state.position_m));
        EXPECT_EQ(lean[i].lane, -1);
        EXPECT_EQ(lean[i].state.speed_mps, road[i].state.speed_mps);
        EXPECT_EQ(lean[i].state.accel_mps2, road[i].state.accel_mps2);
        EXPECT_EQ(lean[i].state.fuel_rate_mgps, road[i].state.fuel_rate_mgps);
        EXPECT_EQ(lean[i].leader_slot, road[i].leader_slot);
        EXPECT_EQ(lean[i].gap_m, road[i].gap_m);
    }
    engine->close();
}

TEST(SumoEngine, PlatoonSmokeRunReplaysTheLead) {
    const LeadProfile lead = LeadProfile::load(std::string(L2D_SOURCE_DIR) + "/data/lead_profiles/synthetic_smooth.csv");
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.vehicles = 10;
    opt.av_positions = {2, 6};
    opt.av_positions_given = true;
    opt.duration_s = 30;
    const ScenarioSpec s = make("platoon", opt);
    const auto run = test::run_in_process(s, "sumo", "idm", true);
    ASSERT_EQ(run.record.ticks.size(), 910u);  // llround(30 / 0.033) = 909 steps + t = 0
    double worst = 0;
    for (std::size_t k = 0; k < run.record.t.size(); ++k)
        worst = std::max(worst, std::abs(run.record.ticks[k][0].state.speed_mps - lead.speed_mps(run.record.t[k])));
    EXPECT_LT(worst, 1e-9);
    EXPECT_EQ(run.result.total_collisions(), 0);
    for (const auto& v : run.summary) EXPECT_GT(v.total_fuel_g.value(), 0.0) << v.id;
}

/// Vehicle i's speed RMS difference [m/s] between a SUMO run and an Euler run of the same scenario,
/// at SUMO's sample times with the Euler run interpolated linearly.
double speed_rms_difference(const test::InProcessRun& sumo, const test::InProcessRun& euler, std::size_t i) {
    double sum2 = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < sumo.record.t.size(); ++k) {
        const double pos = sumo.record.t[k] / euler.dt_s;
        const std::size_t j = static_cast<std::size_t>(pos);
        if (j + 1 >= euler.record.t.size()) break;
        const double w = pos - static_cast<double>(j);
        const double v_e = (1 - w) * euler.record.ticks[j][i].state.speed_mps + w * euler.record.ticks[j + 1][i].state.speed_mps;
        const double d = sumo.record.ticks[k][i].state.speed_mps - v_e;
        sum2 += d * d;
        ++n;
    }
    return std::sqrt(sum2 / static_cast<double>(n));
}

// The same benign platoon (smooth lead, IDM humans and an IDM AV) in both engines. They differ
// in dt (0.033 s vs 1/30 s) and SUMO's IDM integrates with its own internal stepping, so the
// followers' speeds agree closely but not exactly. Measured: 1e-5 to 5e-5 m/s RMS; tolerance 0.005 m/s RMS over the run.
TEST(SumoVsEuler, BenignPlatoonFollowerSpeedsAgree) {
    const LeadProfile lead = LeadProfile::load(std::string(L2D_SOURCE_DIR) + "/data/lead_profiles/synthetic_smooth.csv");
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.vehicles = 5;
    const ScenarioSpec s = make("platoon", opt);
    const auto sumo = test::run_in_process(s, "sumo", "idm", true);
    const auto euler = test::run_in_process(s, "euler", "idm", true);
    for (std::size_t i = 1; i < s.size(); ++i) {
        const double rms = speed_rms_difference(sumo, euler, i);
        std::printf("SUMO vs Euler, %s: follower speed RMS difference %.5f m/s\n", s.vehicles[i].id.c_str(), rms);
        EXPECT_LT(rms, 0.005) << s.vehicles[i].id;
    }
}

// Issue 13 F17: SUMO's set-up was quadratic in the platoon's length, as SUMO looks through a
// lane's vehicles one by one when it inserts one (46 s for 20,000 vehicles on one edge). A long
// platoon's lane is now split into edges of at most kVehiclesPerEdge vehicles at t = 0. The split must not
// change what the vehicles do: 250 vehicles (3 edges) drive as in the Euler engine, within the
// tolerance of the 5-vehicle test above, while many of them cross from one edge to the next.
TEST(SumoVsEuler, LongPlatoonOnSplitEdgesAgrees) {
    const LeadProfile lead = LeadProfile::load(std::string(L2D_SOURCE_DIR) + "/data/lead_profiles/synthetic_smooth.csv");
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.vehicles = 250;
    opt.duration_s = 60;
    const ScenarioSpec s = make("platoon", opt);
    const std::string dir = test::fresh_dir("sumo-split").string();
    std::filesystem::create_directories(dir);
    SumoFiles files = write_network_sources(s, dir);
    write_routes(s, files);
    const std::string edges = test::read_file(files.edges), routes = test::read_file(files.routes),
                      nodes = test::read_file(files.nodes);
    std::vector<double> starts_m;  // the junctions between the edges
    for (const char* id : {"<node id=\"j1\" x=\"", "<node id=\"j2\" x=\""}) {
        const auto at = nodes.find(id);
        ASSERT_NE(at, std::string::npos) << nodes;
        starts_m.push_back(std::stod(nodes.substr(at + std::string(id).size())));
    }
    std::size_t n_edges = 0;
    for (std::size_t at = edges.find("<edge "); at != std::string::npos; at = edges.find("<edge ", at + 1)) ++n_edges;
    EXPECT_EQ(n_edges, 3u) << edges;
    EXPECT_NE(routes.find("edges=\"road_0 road_1 road_2\""), std::string::npos);
    EXPECT_NE(routes.find("departEdge=\"2\""), std::string::npos) << "the front vehicles depart on the last edge";
    const auto sumo = test::run_in_process(s, "sumo", "idm", true);
    const auto euler = test::run_in_process(s, "euler", "idm", true);
    ASSERT_EQ(sumo.result.total_collisions(), 0);
    double worst = 0;
    std::size_t crossed = 0;
    for (std::size_t i = 1; i < s.size(); ++i) {
        worst = std::max(worst, speed_rms_difference(sumo, euler, i));
        const double x0 = sumo.record.ticks.front()[i].state.position_m, x1 = sumo.record.ticks.back()[i].state.position_m;
        for (double b : starts_m) crossed += x0 < b && x1 >= b;
    }
    std::printf("SUMO vs Euler, 250 vehicles on 3 edges: worst follower speed RMS difference %.5f m/s; %zu crossed an edge end\n",
                worst, crossed);
    EXPECT_LT(worst, 0.005);
    EXPECT_GT(crossed, 5u);
}

// Issue 13 point 9: the ring's set-up was quadratic too (two arcs: 8,000 vehicles took 3.5 s, 1.3 s
// on 80 arcs). A ring above 2 x kVehiclesPerEdge vehicles now has ceil(n / kVehiclesPerEdge) equal
// arcs; a perturbed 250-vehicle ring (3 arcs) must drive as in the Euler engine, every vehicle with
// its leader, and a ring of up to 200 vehicles keeps the two arcs it always had.
TEST(SumoVsEuler, LongRingOnSeveralArcsAgrees) {
    ScenarioOptions small;
    small.vehicles = 22;
    const std::string dir = test::fresh_dir("sumo-ring-arcs").string();
    std::filesystem::create_directories(dir + "/two");
    SumoFiles two = write_network_sources(make("ring", small), dir + "/two");
    write_routes(make("ring", small), two);
    EXPECT_NE(test::read_file(two.routes).find("<route id=\"r_a\" edges=\"ring_a ring_b\""), std::string::npos);
    ScenarioOptions opt;
    opt.vehicles = 250;
    opt.ring_length_m = 250 * 10.5;
    opt.duration_s = 60;
    opt.perturbation_m = 1.0;
    const ScenarioSpec s = make("ring", opt);
    SumoFiles files = write_network_sources(s, dir);
    write_routes(s, files);
    const std::string routes = test::read_file(files.routes);
    EXPECT_NE(routes.find("<route id=\"r_ring\" edges=\"ring_0 ring_1 ring_2\""), std::string::npos) << routes.substr(0, 2000);
    EXPECT_NE(routes.find("departEdge=\"2\""), std::string::npos);
    const auto sumo = test::run_in_process(s, "sumo", "idm", true);
    const auto euler = test::run_in_process(s, "euler", "idm", true);
    ASSERT_EQ(sumo.result.total_collisions(), 0);
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        worst = std::max(worst, speed_rms_difference(sumo, euler, i));
    }
    std::size_t with_leader = 0;
    for (const auto& v : sumo.record.ticks.back()) with_leader += v.gap_m.has_value() && v.leader_slot >= 0;
    std::printf("SUMO vs Euler, 250-vehicle ring on 3 arcs: worst speed RMS difference %.5f m/s, %zu of %zu with a leader\n",
                worst, with_leader, s.size());
    EXPECT_EQ(with_leader, s.size());
    EXPECT_LT(worst, 0.005);
}

// Lead at 20 m/s brakes at 8 m/s^2 to a stop at t = 10 s. The AV runs the linear ACC, whose
// comfort bound (-3 m/s^2) cannot stop it in time.
LeadProfile emergency_stop() { return test::make_profile({{0, 20}, {10, 20}, {12.5, 0}, {30, 0}}); }

ScenarioSpec emergency_platoon(const LeadProfile& lead) {
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.vehicles = 3;
    return ScenarioRegistry::instance().create("platoon", opt);
}

class EmergencyStop : public ::testing::TestWithParam<std::string> {};

TEST_P(EmergencyStop, SafetyFilterPreventsTheCollisionThatTheRawControllerCauses) {
    const LeadProfile lead = emergency_stop();
    const ScenarioSpec s = emergency_platoon(lead);
    const auto with_filter = test::run_in_process(s, GetParam(), "linear_acc", true);
    EXPECT_EQ(with_filter.result.total_collisions(), 0);
    EXPECT_GT(with_filter.summary[1].min_gap_m.value(), 0.0);
    EXPECT_GT(with_filter.result.interventions[1], 0);
    const auto raw = test::run_in_process(s, GetParam(), "linear_acc", false);
    EXPECT_GE(raw.result.collisions[1], 1) << "the AV (v2) rear-ends the lead";
    EXPECT_LT(raw.summary[1].min_gap_m.value(), 0.0);
    EXPECT_EQ(raw.result.interventions[1], 0);
    // Not hidden by a teleport: every vehicle is still there until the end.
    EXPECT_EQ(raw.record.ticks.back().size(), s.size());
    std::printf("%s emergency stop: min gap with filter %.3f m (%lld interventions), without %.3f m (%lld collisions)\n",
                GetParam().c_str(), with_filter.summary[1].min_gap_m.value(), with_filter.result.interventions[1],
                raw.summary[1].min_gap_m.value(), raw.result.collisions[1]);
}

INSTANTIATE_TEST_SUITE_P(BothEngines, EmergencyStop, ::testing::Values("sumo", "euler"));

TEST(SumoEngine, LoadFailureIsAnEngineErrorNamingTheNetwork) {
    const LeadProfile lead = emergency_stop();
    const ScenarioSpec s = emergency_platoon(lead);
    EngineOptions eopt;
    eopt.work_dir = test::fresh_dir("sumo-bad").string();
    std::filesystem::create_directories(eopt.work_dir);
    eopt.extra_args = {"--no-such-option", "1"};
    auto engine = EngineRegistry::instance().create("sumo", eopt);
    try {
        engine->load(s);
        FAIL() << "SUMO accepted an unknown option";
    } catch (const EngineError& e) {
        EXPECT_NE(std::string(e.what()).find("SUMO failed to load"), std::string::npos) << e.what();
        // It names the scenario, never the temporary network file, and carries SUMO's own reason.
        EXPECT_NE(std::string(e.what()).find("scenario 'platoon'"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find(".net.xml"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("no-such-option"), std::string::npos) << e.what();
    }
    // The process can load a good simulation afterwards.
    EngineOptions good = eopt;
    good.extra_args.clear();
    auto engine2 = EngineRegistry::instance().create("sumo", good);
    EXPECT_NO_THROW(engine2->load(s));
    engine2->close();
}

// libsumo runs one simulation per process: a second engine loading while the first is loaded gets
// one clear EngineError (two runs in two threads got SUMO's "Could not parse commandline options"
// and "No option with the name 'r' exists"); after the first closes, the second loads.
TEST(SumoEngine, ASecondSimulationInTheProcessIsRefusedUntilTheFirstCloses) {
    const LeadProfile lead = emergency_stop();
    const ScenarioSpec s = emergency_platoon(lead);
    EngineOptions eopt;
    eopt.work_dir = test::fresh_dir("sumo-two").string();
    std::filesystem::create_directories(eopt.work_dir);
    auto first = EngineRegistry::instance().create("sumo", eopt);
    auto second = EngineRegistry::instance().create("sumo", eopt);
    first->load(s);
    try {
        second->load(s);
        FAIL() << "two simulations loaded in one process";
    } catch (const EngineError& e) {
        EXPECT_NE(std::string(e.what()).find("another SUMO simulation is loaded in this process"), std::string::npos)
            << e.what();
    }
    first->step();  // the first one still runs
    first->close();
    EXPECT_NO_THROW(second->load(s));
    second->close();
}

// The junction links the engine reads from a network file: yield links between normal lanes,
// each connection's first internal lane (via) and the internal lane after an internal stop line;
// on_internal_path follows a vehicle's own way through the junction (lines as netconvert writes
// them, a left turn waiting inside the junction).
TEST(SumoNetwork, JunctionLinksFollowAVehiclesOwnWayThroughTheJunction) {
    const std::string dir = test::fresh_dir("sumo-links").string();
    std::filesystem::create_directories(dir);
    const std::string net = dir + "/links.net.xml";
    test::write_text(net,
                     "<net>\n"
                     "    <connection from=\"a\" to=\"b\" fromLane=\"0\" toLane=\"0\" via=\":j_0_0\" dir=\"s\" state=\"M\"/>\n"
                     "    <connection from=\"a\" to=\"c\" fromLane=\"0\" toLane=\"1\" via=\":j_1_0\" dir=\"l\" state=\"m\"/>\n"
                     "    <connection from=\"d\" to=\"b\" fromLane=\"1\" toLane=\"0\" dir=\"r\" state=\"s\"/>\n"
                     "    <connection from=\"e\" to=\"b\" fromLane=\"0\" toLane=\"0\" dir=\"s\" state=\"Z\"/>\n"
                     "    <connection from=\":j_1\" to=\"c\" fromLane=\"0\" toLane=\"1\" via=\":j_5_0\" dir=\"l\" state=\"m\"/>\n"
                     "    <connection from=\":j_5\" to=\"c\" fromLane=\"0\" toLane=\"1\" dir=\"l\" state=\"M\"/>\n"
                     "</net>\n");
    const JunctionLinks links = read_junction_links(net);
    ASSERT_EQ(links.yield.size(), 3u);
    EXPECT_EQ(links.yield.at("e_0"), std::vector<std::string>{"b_0"}) << "a zipper merge";
    EXPECT_EQ(links.yield.at("a_0"), std::vector<std::string>{"c_1"});
    EXPECT_EQ(links.yield.at("d_1"), std::vector<std::string>{"b_0"});
    EXPECT_EQ(links.via.at("a_0 b_0"), ":j_0_0");
    EXPECT_EQ(links.next_internal.at(":j_1_0"), ":j_5_0");
    EXPECT_TRUE(links.on_internal_path("a_0", "b_0", ":j_0_0"));
    EXPECT_FALSE(links.on_internal_path("a_0", "b_0", ":j_1_0")) << "turning off from the same lane";
    EXPECT_TRUE(links.on_internal_path("a_0", "c_1", ":j_1_0"));
    EXPECT_TRUE(links.on_internal_path("a_0", "c_1", ":j_5_0")) << "past the internal stop line";
    EXPECT_FALSE(links.on_internal_path("a_0", "c_1", ":j_0_0"));
    EXPECT_TRUE(links.on_internal_path(":j_1_0", "", ":j_5_0")) << "from inside the junction";
    EXPECT_FALSE(links.on_internal_path(":j_5_0", "", ":j_1_0")) << "behind it";
    EXPECT_FALSE(links.on_internal_path("d_1", "b_0", ":j_0_0")) << "no internal lane on that way";
    EXPECT_THROW(read_junction_links(dir + "/missing.net.xml"), EngineError);
}

}  // namespace
}  // namespace l2d

namespace l2d {
namespace {

/// The largest one-tick fall of vehicle `slot`'s speed over a run, as a deceleration [m/s^2].
double hardest_braking_mps2(const test::InProcessRun& run, std::size_t slot) {
    double hardest = 0.0;
    for (std::size_t k = 1; k < run.record.ticks.size(); ++k) {
        const auto& before = run.record.ticks[k - 1];
        const auto& now = run.record.ticks[k];
        if (slot >= before.size() || slot >= now.size()) continue;
        hardest = std::max(hardest, (before[slot].state.speed_mps - now[slot].state.speed_mps) / run.dt_s);
    }
    return hardest;
}

// A break-it review (sublane motorway, 30 % AVs, seed 4): an IDM AV 0.18 m behind a car that had
// drifted into its lane asked for -24,000 m/s^2 and was stopped from 22.7 m/s in one tick, and the
// human behind drove into it. The bridge now floors every AV command at its vType's
// emergencyDecel (the generated AV vType's: 20 m/s^2), as SUMO bounds its own drivers. The Euler
// engine, the paper's simulator, keeps no such bound: there the same raw IDM AV brakes harder, so
// this scenario does ask for more than the bound.
TEST(SumoEngine, AnAvNeverBrakesHarderThanItsVTypesEmergencyDecel) {
    // The lead stops from 20 m/s within 0.1 s (a replayed vehicle is not bounded).
    const LeadProfile lead = test::make_profile({{0, 20}, {10, 20}, {10.1, 0}, {30, 0}});
    const ScenarioSpec s = emergency_platoon(lead);
    const auto sumo = test::run_in_process(s, "sumo", "idm", false);
    const auto euler = test::run_in_process(s, "euler", "idm", false);
    const double sumo_mps2 = hardest_braking_mps2(sumo, 1), euler_mps2 = hardest_braking_mps2(euler, 1);
    std::printf("raw IDM AV behind a lead stopping at once: hardest braking %.2f m/s^2 on SUMO, %.2f on Euler\n", sumo_mps2,
                euler_mps2);
    EXPECT_GT(euler_mps2, 20.0 * 1.5);
    EXPECT_LE(sumo_mps2, 20.0 + 1e-6);
}

}  // namespace
}  // namespace l2d
