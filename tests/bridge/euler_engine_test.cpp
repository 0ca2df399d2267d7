#include "bridge/euler_engine.h"
#include "bridge/run.h"
#include "common/build_info.h"
#include "common/checksum.h"
#include "bridge/scenario.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <span>
#include <string>

namespace l2d {
namespace {

ScenarioSpec platoon(const LeadProfile& lead, int n, double initial_gap_m = 0.0) {
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.vehicles = n;
    opt.av_positions_given = true;  // no AV: humans only behind the lead
    opt.initial_gap_m = initial_gap_m;
    return ScenarioRegistry::instance().create("platoon", opt);
}

TEST(EulerEngine, StepIsThePapersUpdate) {
    // Two vehicles, human v2 at gap 20 m, 10 m/s, lead commanded to 12 m/s.
    const LeadProfile lead = test::make_profile({{0, 10}, {10, 10}});
    ScenarioSpec s = platoon(lead, 2, 20.0);
    EngineOptions o;
    EulerEngine e(o);
    e.load(s);
    EXPECT_DOUBLE_EQ(e.dt_s(), 1.0 / 30.0);
    std::vector<Departure> departed;
    e.take_departures(departed);
    ASSERT_EQ(departed.size(), 2u);
    e.take_control(0, false);
    e.command_speed(0, 12.0);
    e.step();
    std::vector<RoadVehicle> road;
    e.read_road(road, l2d::RoadReads::all());
    ASSERT_EQ(road.size(), 2u);
    std::vector<VehicleState> st{road[0].state, road[1].state};
    EXPECT_EQ(road[1].leader_slot, 0);
    EXPECT_EQ(road[0].leader_slot, -1);
    EXPECT_DOUBLE_EQ(road[1].gap_m, s.gap_m(1, st[1].position_m, st[0].position_m));
    // IDM default: s* = 2 + 10 + 0 = 12; a = 1 - (1/3)^4 - (12/20)^2 = 1 - 0.0123457 - 0.36 = 0.6276543.
    const double a = 1.0 - std::pow(1.0 / 3.0, 4) - 0.36;
    const double dt = 1.0 / 30.0;
    EXPECT_NEAR(st[1].accel_mps2, a, 1e-12);
    EXPECT_NEAR(st[1].speed_mps, 10.0 + a * dt, 1e-12);
    // s += (v_lead_new - v_new) dt
    const double gap = s.gap_m(1, st[1].position_m, st[0].position_m);
    EXPECT_NEAR(gap, 20.0 + (12.0 - (10.0 + a * dt)) * dt, 1e-9);
    EXPECT_NEAR(e.time_s(), dt, 1e-15);
}

TEST(EulerEngine, PlatoonAtIdmEquilibriumStaysThere) {
    const LeadProfile lead = test::make_profile({{0, 12}, {120, 12}});
    const ScenarioSpec s = platoon(lead, 8);
    const auto run = test::run_in_process(s, "euler", "idm", true);
    const double gap_e = idm_equilibrium_gap_m(IdmParams{}, 12.0);
    double worst_gap = 0, worst_speed = 0;
    for (const auto& tick : run.record.ticks)
        for (std::size_t i = 1; i < tick.size(); ++i) {
            worst_gap = std::max(worst_gap, std::abs(tick[i].gap_m.value() - gap_e));
            worst_speed = std::max(worst_speed, std::abs(tick[i].state.speed_mps - 12.0));
        }
    EXPECT_LT(worst_gap, 1e-9);
    EXPECT_LT(worst_speed, 1e-9);
    EXPECT_EQ(run.result.total_collisions(), 0);
}

TEST(EulerEngine, FollowersConvergeToTheEquilibriumGapBehindAConstantLead) {
    const LeadProfile lead = test::make_profile({{0, 10}, {300, 10}});
    const ScenarioSpec s = platoon(lead, 5, 30.0);  // start 30 m apart, far from 12.07 m
    const auto run = test::run_in_process(s, "euler", "idm", true);
    const double gap_e = idm_equilibrium_gap_m(IdmParams{}, 10.0);
    const auto& first = run.record.ticks.front();
    const auto& last = run.record.ticks.back();
    for (std::size_t i = 1; i < last.size(); ++i) {
        EXPECT_NEAR(first[i].gap_m.value(), 30.0, 1e-9);
        EXPECT_NEAR(last[i].gap_m.value(), gap_e, 0.01) << "vehicle " << i;
        EXPECT_NEAR(last[i].state.speed_mps, 10.0, 0.01);
    }
}

TEST(EulerEngine, RingClosesByWrapAround) {
    ScenarioOptions opt;
    opt.av_positions_given = true;  // all human
    ScenarioSpec s = ScenarioRegistry::instance().create("ring", opt);
    s.duration_s = 30;
    const auto run = test::run_in_process(s, "euler", "idm", true);
    // Uniform flow is an equilibrium: the first vehicle's wrap-around gap stays L/N - 5 m.
    for (const auto& tick : run.record.ticks) ASSERT_NEAR(tick[0].gap_m.value(), 260.0 / 22 - 5, 1e-6);
    EXPECT_GT(run.record.ticks.back()[0].state.position_m, s.vehicles[0].position_m + 100.0);
}

}  // namespace
}  // namespace l2d

namespace l2d {
namespace {

/// Returns NaN from `from_s` on (a diverged network would), 0 before.
class NanAfter final : public CarFollowingController {
public:
    explicit NanAfter(double from_s) : from_s_(from_s) {}
    double step_mps2(const Observation&, double dt_s) override {
        t_s_ += dt_s;
        return t_s_ >= from_s_ ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    }
    std::string name() const override { return "nan_after"; }

private:
    double from_s_, t_s_ = 0.0;
};

// Issue 13 F11/F12 (point 6): a controller output that is not finite made max(0, v + NaN dt) stop
// the AV silently (exit 0). Now the loop stops with an internal error naming the AV and the time.
TEST(CoSimulation, NonFiniteControllerOutputStopsTheRunNamingTheAvAndTime) {
    const LeadProfile lead = test::make_profile({{0, 10}, {10, 10}});
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.vehicles = 3;
    opt.av_positions = {2};
    opt.av_positions_given = true;
    const ScenarioSpec s = ScenarioRegistry::instance().create("platoon", opt);
    EulerEngine engine{EngineOptions{}};
    CoSimConfig config;
    config.safety_filter = false;
    CoSimulation sim(s, engine, [](const VehicleSpec*) { return std::make_unique<NanAfter>(1.0); }, config);
    sim.load();
    try {
        sim.run({});
        FAIL() << "the run went on";
    } catch (const InternalError& e) {
        const std::string m = e.what();
        const std::string head = "controller 'nan_after' of AV v2 returned a non-finite acceleration at t = ";
        const auto at = m.find(head);
        ASSERT_NE(at, std::string::npos) << m;
        EXPECT_NEAR(std::stod(m.substr(at + head.size())), 1.0, 0.05) << m;
        EXPECT_EQ(e.exit_code(), kExitInternalError);
    }
}

}  // namespace
}  // namespace l2d

namespace l2d {
namespace {

// A library caller's ScenarioSpec with a NaN, infinite or negative duration: run() refuses it
// (InputError) instead of spinning for ever (the loop's tick count came from llround(NaN / dt)).
TEST(EulerEngine, RunRefusesADurationThatNeverEnds) {
    const LeadProfile lead = test::make_profile({{0, 12}, {120, 12}});
    for (const double duration_s : {std::nan(""), -5.0, std::numeric_limits<double>::infinity()}) {
        ScenarioSpec s = platoon(lead, 3);
        s.duration_s = duration_s;
        EXPECT_THROW(test::run_in_process(s, "euler", "idm", true), InputError) << duration_s;
    }
}

// An in-process run (a library caller's, not `learn2drive run`) records the build's git commit in
// its manifest too; it had none.
TEST(EulerEngine, AnInProcessRunsManifestRecordsTheBuildsCommit) {
    const LeadProfile lead = test::make_profile({{0, 12}, {20, 12}});
    RunSpec spec;
    spec.scenario = platoon(lead, 3);
    spec.scenario.duration_s = 2.0;
    spec.engine = "euler";
    spec.controller = "idm";
    spec.print = false;
    const std::filesystem::path out = test::fresh_dir("in-process-manifest");
    spec.out_dir = out.string();
    run(std::move(spec));
    const std::string manifest = test::read_file(out / "manifest.json");
    EXPECT_NE(manifest.find(std::string("\"git_commit\": \"") + build_git_commit() + "\""), std::string::npos) << manifest;
    EXPECT_NE(std::string(build_git_commit()), "");
}

// An input file edited while the run runs (a break-it review edited a sweep point's route file
// mid-run): inputs.sum was taken at the run's end and recorded the new file, so a resume took the
// point, whose results were the old file's, as up to date. It records the file as the run read
// it now, and the manifest names the file.
TEST(EulerEngine, AnInputEditedDuringTheRunIsRecordedAsItWasRead) {
    struct Editor : MetricsSink {
        std::string path;
        bool edited = false;
        void record(double t_s, std::span<const VehicleSample>) override {
            if (edited || t_s < 1.0) return;
            std::ofstream(path, std::ios::app) << "# edited during the run\n";
            edited = true;
        }
    };
    const std::filesystem::path out = test::fresh_dir("input-edited");
    const std::filesystem::path input = out.parent_path() / "input-edited-input.csv";
    test::write_text(input, "t_s,speed_mps\n0,12\n20,12\n");
    std::string read_line;
    ASSERT_TRUE(checksum_line_of(input.string(), input.string(), read_line));
    for (const bool edit : {false, true}) {
        Editor editor;
        editor.path = input.string();
        editor.edited = !edit;
        RunSpec spec;
        spec.scenario = platoon(test::make_profile({{0, 12}, {20, 12}}), 3);
        spec.scenario.duration_s = 3.0;
        spec.engine = "euler";
        spec.controller = "idm";
        spec.print = false;
        spec.out_dir = out.string();
        spec.input_files = {input.string()};
        spec.extra_sinks = [&editor](const VehicleTable&, double) { return std::vector<MetricsSink*>{&editor}; };
        run(std::move(spec));
        const std::string sums = test::read_file(out / "inputs.sum");
        EXPECT_NE(sums.find(read_line), std::string::npos) << (edit ? "edited: " : "") << sums;
        const std::string manifest = test::read_file(out / "manifest.json");
        EXPECT_EQ(manifest.find("inputs_changed_during_run") != std::string::npos, edit) << manifest;
        ASSERT_TRUE(checksum_line_of(input.string(), input.string(), read_line));  // the next run reads the edited file
    }
    std::filesystem::remove(input);
}

// A library caller's ScenarioSpec is checked as the CLI's options are: the Euler engine ran with
// two vehicles of one id, a NaN speed and NaN IDM parameters. Each is one InputError naming the vehicle.
TEST(EulerEngine, RunRefusesVehiclesItCannotSimulate) {
    const LeadProfile lead = test::make_profile({{0, 12}, {120, 12}});
    const std::vector<std::pair<std::string, std::function<void(ScenarioSpec&)>>> edits{
        {"listed twice", [](ScenarioSpec& s) { s.vehicles[2].id = s.vehicles[1].id; }},
        {"speed nan", [](ScenarioSpec& s) { s.vehicles[1].speed_mps = std::nan(""); }},
        {"speed -1", [](ScenarioSpec& s) { s.vehicles[1].speed_mps = -1.0; }},
        {"position inf", [](ScenarioSpec& s) { s.vehicles[2].position_m = INFINITY; }},
        {"length 0", [](ScenarioSpec& s) { s.vehicles[2].length_m = 0.0; }},
        {"IDM parameters", [](ScenarioSpec& s) { s.vehicles[2].idm.tau_s = std::nan(""); }},
        {"no speed profile", [](ScenarioSpec& s) { s.vehicles[0].profile.reset(); }},
        {"without an id", [](ScenarioSpec& s) { s.vehicles[1].id.clear(); }},
        {"road length", [](ScenarioSpec& s) { s.road_length_m = -1.0; }},
    };
    for (const auto& [says, edit] : edits) {
        ScenarioSpec s = platoon(lead, 3);
        edit(s);
        try {
            test::run_in_process(s, "euler", "idm", true);
            ADD_FAILURE() << says << ": ran";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    }
    EXPECT_NO_THROW(test::run_in_process(platoon(lead, 3), "euler", "idm", true));
}

// A break-it review of the library: ScenarioRegistry::create took what run refuses (duration_s NaN
// or -5 ran the default 120 s, vehicles 1e8 took 6.6 GB in 20 s, initial_gap_m -10 became the
// default gap, av_positions {2, 2} was accepted). Each is an InputError naming the option now.
TEST(EulerEngine, ScenarioRegistryRefusesOptionsTheCliRefuses) {
    const auto lead = std::make_shared<const LeadProfile>(test::make_profile({{0, 12}, {120, 12}}));
    const std::vector<std::pair<std::string, std::function<void(ScenarioOptions&)>>> edits{
        {"--duration: nan is not a finite number", [](ScenarioOptions& o) { o.duration_s = std::nan(""); }},
        {"--duration: -5 is not a finite number", [](ScenarioOptions& o) { o.duration_s = -5.0; }},
        {"--vehicles: 100000000 vehicles is above the limit of 100000", [](ScenarioOptions& o) { o.vehicles = 100000000; }},
        {"--initial-gap: must be >= 0", [](ScenarioOptions& o) { o.initial_gap_m = -10.0; }},
        {"--av: position 2 listed twice", [](ScenarioOptions& o) { o.av_positions = {2, 2}; o.av_positions_given = true; }},
        {"--ring-length: must be positive", [](ScenarioOptions& o) { o.ring_length_m = std::nan(""); }},
        {"--demand: must be >= 0", [](ScenarioOptions& o) { o.demand_vph = -1.0; }},
    };
    for (const auto& [says, edit] : edits) {
        ScenarioOptions options;
        options.lead_profile = lead;
        edit(options);
        try {
            (void)ScenarioRegistry::instance().create("platoon", options);
            ADD_FAILURE() << says << ": made";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    }
    ScenarioOptions fine;
    fine.lead_profile = lead;
    EXPECT_EQ(ScenarioRegistry::instance().create("platoon", fine).vehicles.size(), 5u);
}

// A review of building on the library: run() took what the CLI refuses (NaN sensor noise ran as
// none, a seed above SUMO's int failed inside SUMO, 1e300 s ran until killed, an empty scenario
// gave exit 0 with no tick). Now each is an InputError naming the option, as from the CLI.
TEST(EulerEngine, RunRefusesSpecValuesTheCliRefuses) {
    const LeadProfile lead = test::make_profile({{0, 12}, {120, 12}});
    const std::vector<std::pair<std::string, std::function<void(RunSpec&)>>> edits{
        {"--sensor-noise: nan", [](RunSpec& r) { r.loop.sensor_noise_std = std::nan(""); }},
        {"--sensor-noise: -1", [](RunSpec& r) { r.loop.sensor_noise_std = -1.0; }},
        {"--seed: 18446744073709551615 is above", [](RunSpec& r) { r.engine_options.seed = ~0ULL; }},
        {"--seed: 2147483648 is above", [](RunSpec& r) { r.loop.seed = 2147483648ULL; }},
        {"more than 200,000,000 ticks", [](RunSpec& r) { r.scenario.duration_s = 1e300; }},
        {"--step-length: 0 s", [](RunSpec& r) { r.engine_options.requested_dt_s = 0.0; }},
        {"no vehicles, and no SUMO road", [](RunSpec& r) { r.scenario = ScenarioSpec{}; }},
        {"--av-start: nan s", [](RunSpec& r) { r.loop.av_activation_s = std::nan(""); }},
    };
    for (const auto& [says, edit] : edits) {
        RunSpec spec;
        spec.scenario = platoon(lead, 3);
        spec.engine = "euler";
        spec.controller = "idm";
        spec.print = false;
        edit(spec);
        try {
            (void)l2d::run(spec);
            ADD_FAILURE() << says << ": ran";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace l2d
