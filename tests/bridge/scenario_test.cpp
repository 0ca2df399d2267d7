#include "common/error.h"
#include "bridge/lead_profile.h"
#include "bridge/scenario.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace l2d {
namespace {

TEST(PlatoonScenario, StartsEveryFollowerAtItsEquilibriumGap) {
    const LeadProfile lead = test::make_profile({{0, 10}, {60, 10}});
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.vehicles = 8;
    opt.av_positions = {2, 6};
    opt.av_positions_given = true;
    IdmParams slow;
    slow.tau_s = 2.0;
    opt.idm_by_vehicle["v4"] = slow;
    const ScenarioSpec s = ScenarioRegistry::instance().create("platoon", opt);
    ASSERT_EQ(s.size(), 8u);
    EXPECT_EQ(s.vehicles[0].role, Role::Lead);
    EXPECT_EQ(s.vehicles[1].role, Role::Av);
    EXPECT_EQ(s.vehicles[5].role, Role::Av);
    EXPECT_EQ(s.vehicles[3].role, Role::Human);
    // Default set at 10 m/s: (2 + 10*1) / sqrt(1 - (10/30)^4) = 12 / 0.993808 = 12.0748 m.
    const double gap_default = 12.0 / std::sqrt(1.0 - std::pow(10.0 / 30.0, 4));
    // v4 with tau 2 s: (2 + 20) / 0.993808 = 22.1371 m.
    const double gap_slow = 22.0 / std::sqrt(1.0 - std::pow(10.0 / 30.0, 4));
    for (std::size_t i = 1; i < s.size(); ++i) {
        const double gap = s.gap_m(i, s.vehicles[i].position_m, s.vehicles[i - 1].position_m);
        EXPECT_NEAR(gap, i == 3 ? gap_slow : gap_default, 1e-9) << s.vehicles[i].id;
        EXPECT_DOUBLE_EQ(s.vehicles[i].speed_mps, 10.0);
    }
    EXPECT_EQ(s.leader_index(0), -1);
    EXPECT_DOUBLE_EQ(s.duration_s, 60.0);
    // The lane holds the lead's whole trip (600 m) past its start position.
    EXPECT_GT(s.road_length_m, s.vehicles[0].position_m + 600.0);
}

TEST(PlatoonScenario, FollowerSlowerThanTheLeadStartsBelowItsOwnV0) {
    // Lead at 33 m/s (freeway); v3 has v0 20 m/s (city-calibrated), the others the default 30 m/s.
    const LeadProfile lead = test::make_profile({{0, 33}, {60, 33}});
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    IdmParams city;
    city.v0_mps = 20.0;
    opt.idm_by_vehicle["v3"] = city;
    const ScenarioSpec s = ScenarioRegistry::instance().create("platoon", opt);
    ASSERT_EQ(s.size(), 5u);
    // v2 (AV, default gap model): 0.9 * 30 = 27; v3: 0.9 * 20 = 18; v4, v5 (v0 30 > 18): 18.
    const std::vector<double> speed{33.0, 27.0, 18.0, 18.0, 18.0};
    const std::vector<IdmParams> model{IdmParams{}, IdmParams{}, city, IdmParams{}, IdmParams{}};
    for (std::size_t i = 0; i < s.size(); ++i) {
        EXPECT_DOUBLE_EQ(s.vehicles[i].speed_mps, speed[i]) << s.vehicles[i].id;
        if (i == 0) continue;
        const IdmParams& p = model[i];
        const double v = speed[i];
        const double s_e = (p.s0_m + v * p.tau_s) / std::sqrt(1.0 - std::pow(v / p.v0_mps, p.delta));
        EXPECT_NEAR(s.gap_m(i, s.vehicles[i].position_m, s.vehicles[i - 1].position_m), s_e, 1e-9) << s.vehicles[i].id;
    }
    // --initial-gap keeps everybody at the lead's speed, as before.
    opt.initial_gap_m = 40.0;
    const ScenarioSpec g = ScenarioRegistry::instance().create("platoon", opt);
    for (const auto& v : g.vehicles) EXPECT_DOUBLE_EQ(v.speed_mps, 33.0) << v.id;
}

TEST(PlatoonScenario, RejectsBadPositionsAndDurations) {
    const LeadProfile lead = test::make_profile({{0, 10}, {60, 10}});
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.av_positions = {1};
    opt.av_positions_given = true;
    EXPECT_THROW(ScenarioRegistry::instance().create("platoon", opt), InputError);  // v1 is the lead
    opt.av_positions = {6};
    EXPECT_THROW(ScenarioRegistry::instance().create("platoon", opt), InputError);  // 5 vehicles
    opt.av_positions = {2};
    opt.duration_s = 61;
    EXPECT_THROW(ScenarioRegistry::instance().create("platoon", opt), InputError);
    EXPECT_THROW(ScenarioRegistry::instance().create("highway", opt), InputError);
}

TEST(RingScenario, EqualSpacingAtUniformFlowSpeedAndWrapAroundGap) {
    ScenarioOptions opt;
    const ScenarioSpec s = ScenarioRegistry::instance().create("ring", opt);
    ASSERT_EQ(s.size(), 22u);
    EXPECT_TRUE(s.closed);
    EXPECT_DOUBLE_EQ(s.road_length_m, 260.0);
    EXPECT_EQ(s.vehicles[0].role, Role::Av);
    EXPECT_EQ(s.leader_index(0), 21);
    const double gap = 260.0 / 22 - 5.0;  // 6.8182 m
    for (std::size_t i = 0; i < s.size(); ++i) {
        const std::size_t l = static_cast<std::size_t>(s.leader_index(i));
        EXPECT_NEAR(s.gap_m(i, s.vehicles[i].position_m, s.vehicles[l].position_m), gap, 1e-9);
        // Clear of SUMO's edge boundaries at 0 and L/2: the back bumper stays on the same edge.
        const double local = std::fmod(s.vehicles[i].position_m, 130.0);
        EXPECT_GE(local, 5.0) << s.vehicles[i].id;
        EXPECT_LT(s.vehicles[i].position_m, 260.0);
    }
    // controllers.md: uniform-flow speed 4.82 m/s for 22 vehicles on 260 m.
    EXPECT_NEAR(s.vehicles[0].speed_mps, 4.82, 0.005);
    opt.ring_length_m = 100;
    EXPECT_THROW(ScenarioRegistry::instance().create("ring", opt), InputError);
}

TEST(IdmParamsFile, ReadsDefaultsAndPerVehicleRowsAndRejectsBadOnes) {
    const auto dir = test::fresh_dir("idm");
    test::write_text(dir / "ok.csv",
                     "# calibrated\nvehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n*,20,1.1,1.6,2.5,1.2,4\n"
                     "v3,5,1.19,0.5,3,1.5,2.81\n");
    ScenarioOptions opt;
    load_idm_params_file((dir / "ok.csv").string(), opt);
    EXPECT_DOUBLE_EQ(opt.default_idm.v0_mps, 20.0);
    ASSERT_EQ(opt.idm_by_vehicle.count("v3"), 1u);
    EXPECT_DOUBLE_EQ(opt.idm_by_vehicle["v3"].delta, 2.81);
    EXPECT_EQ(opt.default_idm_source, (dir / "ok.csv").string() + ":3");  // the '*' row's line
    test::write_text(dir / "own.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nv3,5,1.19,0.5,3,1.5,2.81\n");
    ScenarioOptions own;
    load_idm_params_file((dir / "own.csv").string(), own);
    EXPECT_EQ(own.default_idm_source, "") << "no '*' row";
    const std::pair<const char*, const char*> bad[] = {
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nv3,5,1,1,1,1,x\n", "not a number"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nv3,-5,1,1,1,1,4\n", "v0_mps"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\ncar,5,1,1,1,1,4\n", "vehicle must be an id"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nv3,5,1,1,1,1,4\nv3,5,1,1,1,1,4\n", "listed twice"},
        {"v0_mps,a_max_mps2\n5,1\n", "expected header"},
        // Driver rows (the population test below): numbered d1..dN, no gap, no leading zero.
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nd1,30,1,1.5,2,1.5,4\nd3,30,1,1.5,2,1.5,4\n", "d2 is missing"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nd0,30,1,1.5,2,1.5,4\n", "without leading zeros"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nd01,30,1,1.5,2,1.5,4\n", "without leading zeros"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nd2,30,1,1.5,2,1.5,4\n", "d1 is missing"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nd12345678,30,1,1.5,2,1.5,4\n", "too large"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nd1,30,1,1.5,2,1.5,4\nd1,30,1,1.5,2,1.5,4\n", "listed twice"},
        {"vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\ndx,30,1,1.5,2,1.5,4\n", "vehicle must be an id"},
    };
    for (const auto& [text, expect] : bad) {
        test::write_text(dir / "bad.csv", text);
        try {
            ScenarioOptions o;
            load_idm_params_file((dir / "bad.csv").string(), o);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
        }
    }
}

// The SUMO roads' humans (vType "human") take an --idm-params '*' row: accel = a_max, decel = b,
// minGap = s0, tau, delta, maxSpeed = v0 (bridge/flow_scenarios.cpp), kept in SumoRoad::human_idm for
// the AVs; without one the vType is the wave-forming set of the committed sources; emergencyDecel is
// max(9, b), so a b above 9 is taken (it was refused).
TEST(FlowScenarios, TheStarRowSetsTheHumanVTypeWithAnEmergencyDecelOfAtLeastB) {
    const std::string wave_forming =
        "<vType id=\"human\" carFollowModel=\"IDM\" accel=\"1.0\" decel=\"1.5\" emergencyDecel=\"9\" tau=\"1.0\""
        " minGap=\"2\" delta=\"4\" length=\"5\" maxSpeed=\"40\" speedFactor=\"normc(1,0.1,0.8,1.2)\"/>";
    const std::string from_row =
        "<vType id=\"human\" carFollowModel=\"IDM\" accel=\"0.8\" decel=\"2.25\" emergencyDecel=\"9\" tau=\"1.4\""
        " minGap=\"3.5\" delta=\"3\" length=\"5\" maxSpeed=\"12.5\" speedFactor=\"normc(1,0.1,0.8,1.2)\"/>";
    for (const char* name : {"freeway", "ring2"}) {
        SCOPED_TRACE(name);
        ScenarioOptions opt;
        const ScenarioSpec plain = ScenarioRegistry::instance().create(name, opt);
        EXPECT_NE(plain.sumo.routes_xml.find(wave_forming), std::string::npos);
        EXPECT_FALSE(plain.sumo.human_idm);
        opt.default_idm = IdmParams{12.5, 0.8, 2.25, 3.5, 1.4, 3.0};
        EXPECT_NE(ScenarioRegistry::instance().create(name, opt).sumo.routes_xml.find(wave_forming), std::string::npos)
            << "default_idm without a '*' row (default_idm_source empty) leaves the vType alone";
        opt.default_idm_source = "idm.csv:2";
        const ScenarioSpec row = ScenarioRegistry::instance().create(name, opt);
        EXPECT_NE(row.sumo.routes_xml.find(from_row), std::string::npos) << row.sumo.routes_xml.substr(0, 400);
        EXPECT_EQ(row.sumo.routes_xml.find("<vType"), row.sumo.routes_xml.rfind("<vType")) << "one vType";
        ASSERT_TRUE(row.sumo.human_idm);
        EXPECT_EQ(row.sumo.human_idm->v0_mps, 12.5);
        EXPECT_EQ(row.sumo.human_idm->tau_s, 1.4);
        opt.default_idm.b_mps2 = 9.0;
        EXPECT_NE(ScenarioRegistry::instance().create(name, opt).sumo.routes_xml.find("decel=\"9\" emergencyDecel=\"9\""),
                  std::string::npos);
        opt.default_idm.b_mps2 = 9.5;
        EXPECT_NE(ScenarioRegistry::instance().create(name, opt).sumo.routes_xml.find("decel=\"9.5\" emergencyDecel=\"9.5\""),
                  std::string::npos);
    }
}

// A population of drivers (--idm-params rows d1..dN, e.g. data/idm_params/circles_i24_drivers.csv):
// the k-th human from the front takes driver k mod N, a vehicle's own row wins (and still counts as
// a human), AVs keep the '*' row; the same rule on the ring; the SUMO roads take the '*' row alone.
TEST(IdmParamsFile, DriverRowsGiveTheHumansTheirDriversInPlatoonOrder) {
    const auto dir = test::fresh_dir("idm-drivers");
    const std::string header = "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n";
    test::write_text(dir / "drivers.csv", header + "*,30,1,1.5,2,1.5,4\nd2,32,2,2,3,0.8,4\nd1,31,0.5,1,4,2.5,4\n"
                                                   "v4,29,1.2,1.7,2.2,1.1,4\n");
    ScenarioOptions opt;
    load_idm_params_file((dir / "drivers.csv").string(), opt);
    ASSERT_EQ(opt.driver_idm.size(), 2u);
    EXPECT_EQ(opt.driver_idm[0].v0_mps, 31.0) << "sorted by number, not by line";
    EXPECT_EQ(opt.driver_idm_source, (dir / "drivers.csv").string() + ":4") << "the d1 row's line";
    opt.lead_profile = std::make_shared<const LeadProfile>(test::make_profile({{0, 10}, {60, 10}}));
    opt.vehicles = 8;
    opt.av_positions = {2, 6};
    opt.av_positions_given = true;
    const ScenarioSpec s = ScenarioRegistry::instance().create("platoon", opt);
    // Humans from the front: v3 (k=0, d1), v4 (own row, k=1), v5 (k=2, d1), v7 (k=3, d2), v8 (k=4, d1).
    const std::pair<int, double> expect_v0[] = {{1, 30}, {2, 30}, {3, 31}, {4, 29}, {5, 31}, {6, 30}, {7, 32}, {8, 31}};
    for (const auto& [pos, v0] : expect_v0) EXPECT_EQ(s.vehicles[static_cast<std::size_t>(pos - 1)].idm.v0_mps, v0) << "v" << pos;
    ScenarioOptions ring = opt;
    ring.lead_profile.reset();
    ring.vehicles = 0;
    ring.av_positions = {1};
    const ScenarioSpec r = ScenarioRegistry::instance().create("ring", ring);
    EXPECT_EQ(r.vehicles[0].idm.v0_mps, 30.0);  // the AV
    EXPECT_EQ(r.vehicles[1].idm.v0_mps, 31.0);  // v2: d1
    EXPECT_EQ(r.vehicles[2].idm.v0_mps, 32.0);  // v3: d2
    EXPECT_EQ(r.vehicles[3].idm.v0_mps, 29.0);  // v4: its own row
    EXPECT_EQ(r.vehicles[4].idm.v0_mps, 32.0);  // v5: k = 3, d2
    ScenarioOptions sumo_road;  // only the file's rows: the SUMO roads take no platoon options
    load_idm_params_file((dir / "drivers.csv").string(), sumo_road);
    for (const char* road : {"freeway", "ring2"}) {
        // No numbered vehicles: the '*' row drives every human (`run` names the rows left out).
        const ScenarioSpec spec = ScenarioRegistry::instance().create(road, sumo_road);
        ASSERT_TRUE(spec.sumo.human_idm.has_value()) << road;
        EXPECT_EQ(spec.sumo.human_idm->v0_mps, 30.0) << road;
    }
}

}  // namespace
}  // namespace l2d

namespace l2d {
namespace {

// --av-type with --penetration draws among that vType's vehicles only ("5 % of the cars" in a
// scenario with trucks and bicycles); before, the two were a union (every car plus 5 % of all
// the others). --av-ids adds its vehicles to either rule.
TEST(AvRule, PenetrationWithAVTypeDrawsAmongThatVTypeOnly) {
    AvRule cars;
    cars.vtype = "car";
    cars.penetration = 0.2;
    cars.seed = 7;
    cars.ids = {"truck.3"};
    AvRule all = cars;
    all.vtype.clear();
    int car_avs = 0, drawn_cars = 0, other_avs = 0, drawn_others = 0;
    for (int k = 0; k < 2000; ++k) {
        const std::string car = "car." + std::to_string(k), truck = "truck." + std::to_string(k);
        car_avs += cars.selects(car, "car", "passenger");
        drawn_cars += all.selects(car, "car", "passenger");
        other_avs += cars.selects(truck, "truck", "truck");
        drawn_others += all.selects(truck, "truck", "truck");
        EXPECT_EQ(cars.selects(car, "car", "passenger"), av_draw(7, car) < 0.2) << car;
    }
    EXPECT_EQ(car_avs, drawn_cars) << "the same draw per id";
    EXPECT_GT(car_avs, 330);
    EXPECT_LT(car_avs, 470);
    EXPECT_EQ(other_avs, 1) << "only the id given by --av-ids";
    EXPECT_GT(drawn_others, 330) << "without --av-type the draw is among all vehicles";
    AvRule every_car;
    every_car.vtype = "car";
    EXPECT_TRUE(every_car.selects("car.1", "car", "passenger"));
    EXPECT_FALSE(every_car.selects("truck.1", "truck", "truck"));
}

// A penetration without --av-type drew emergency vehicles too (a break-it review on SUMO's game
// networks): it draws among the motor vehicles that keep to a lane; --av-type and --av-ids still
// choose any vehicle.
TEST(AvRule, PenetrationDrawsNoEmergencyTwoWheeledOrRailVehicles) {
    AvRule all;
    all.penetration = 1.0;
    all.seed = 3;
    for (const char* vclass : {"passenger", "bus", "truck", "delivery", "taxi", "custom1", ""})
        EXPECT_TRUE(all.selects("v.1", "t", vclass)) << vclass;
    for (const char* vclass : {"emergency", "authority", "army", "vip", "bicycle", "moped", "motorcycle", "tram", "rail",
                               "pedestrian", "ship", "ignoring"})
        EXPECT_FALSE(all.selects("v.1", "t", vclass)) << vclass;
    AvRule ambulances = all;
    ambulances.vtype = "ambulance";
    EXPECT_TRUE(ambulances.selects("v.1", "ambulance", "emergency"));
    EXPECT_TRUE(ambulances.draws_among("ambulance", "emergency"));
    EXPECT_FALSE(all.draws_among("ambulance", "emergency"));
    AvRule named;
    named.ids = {"bike.2"};
    EXPECT_TRUE(named.selects("bike.2", "bike", "bicycle"));
}

}  // namespace
}  // namespace l2d
