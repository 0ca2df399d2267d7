// Calibration recovers known IDM parameters from a synthetic platoon made by the Euler engine
// (bridge/euler_engine.h) at 0.1 s with added measurement noise (Gaussian, seed 42: gap 0.2 m,
// speeds 0.05 m/s). The open-loop spacing error is the follower's simulated position against
// its measured one (following_record.h: leader = measured follower position + measured gap), so
// gap noise enters only through the model's input and speed noise through the position; the
// stated bound is fit and held-out RMSE below the gap noise (0.2 m). Even the true parameters
// score about 0.3 m, because the record integrates the measured speed by the trapezoid rule
// while the engine moves by v_new dt (an offset of up to dt v / 2).
// Stated parameter tolerances: v0 and a_max within 10 %, b within 25 %, s0 within 0.25 m,
// tau within 0.1 s, delta within 1.
#include "bridge/euler_engine.h"
#include "bridge/scenario.h"
#include "tools/data/following_record.h"
#include "tools/data/idm_calibration.h"
#include "tools/data/open_loop.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

namespace l2d::data {
namespace {

constexpr double kGapNoise_m = 0.2;
constexpr double kSpeedNoise_mps = 0.05;
constexpr double kDt_s = 0.1;

/// Stop-and-go lead: 60 s cycles of stand 5 s, accelerate at 1.2 m/s^2 to a cycle's peak,
/// cruise until 32 s, brake at 2 m/s^2 to a stop.
double lead_speed_mps(double t_s) {
    constexpr std::array<double, 5> peaks{14.4, 9.0, 16.0, 6.0, 12.0};
    const auto cycle = static_cast<std::size_t>(t_s / 60.0);
    const double tau = t_s - 60.0 * static_cast<double>(cycle);
    const double peak = peaks[cycle % peaks.size()];
    if (tau < 5.0) return 0.0;
    if (tau < 32.0) return std::min(peak, 1.2 * (tau - 5.0));
    return std::max(0.0, peak - 2.0 * (tau - 32.0));
}

FollowingRecord synthetic_record(const IdmParams& truth, double duration_s) {
    ScenarioSpec spec;
    spec.name = "platoon";
    spec.road_length_m = 1e6;
    spec.duration_s = duration_s;
    spec.vehicles = {VehicleSpec{"v1", Role::Lead, 100.0, 0.0, 5.0, IdmParams{}, {}},
                     VehicleSpec{"v2", Role::Human, 100.0 - 5.0 - 3.0, 0.0, 5.0, truth, {}}};
    EngineOptions options;
    options.requested_dt_s = kDt_s;
    EulerEngine engine(options);
    engine.load(spec);
    std::vector<Departure> departed;
    engine.take_departures(departed);
    engine.take_control(0, false);
    std::vector<RoadVehicle> road;

    std::mt19937 rng(42);
    std::normal_distribution<double> gap_noise(0.0, kGapNoise_m), speed_noise(0.0, kSpeedNoise_mps);
    FollowingRecord r;
    r.dt_s = kDt_s;
    std::vector<VehicleState> state(2);
    const auto ticks = static_cast<std::size_t>(duration_s / kDt_s);
    for (std::size_t i = 0; i <= ticks; ++i) {
        const double t = static_cast<double>(i) * kDt_s;
        engine.read_road(road, l2d::RoadReads::all());
        state = {road[0].state, road[1].state};
        r.time_s.push_back(t);
        r.gap_m.push_back(state[0].position_m - state[1].position_m - 5.0 + gap_noise(rng));
        r.speed_mps.push_back(std::max(0.0, state[1].speed_mps + speed_noise(rng)));
        r.leader_speed_mps.push_back(std::max(0.0, state[0].speed_mps + speed_noise(rng)));
        engine.command_speed(0, lead_speed_mps(t + kDt_s));
        engine.step();
    }
    fill_leader_position(r);
    return r;
}

TEST(IdmCalibration, RecoversKnownParametersFromNoisyEulerEngineData) {
    const IdmParams truth{16.0, 1.3, 1.8, 2.5, 1.2, 4.0};
    const auto [fit, held_out] = split_chronologically({synthetic_record(truth, 300.0)}, 0.7);
    ASSERT_EQ(fit.size(), 1u);
    ASSERT_EQ(held_out.size(), 1u);

    CalibrationOptions opt;
    opt.grid_points = 5;  // truth is off the grid nodes; the refinement has to find it
    opt.threads = 2;
    const CalibrationResult r = calibrate_idm(fit, opt);
    const IdmParams& p = r.params;
    const double held_out_rmse = open_loop_spacing_error(p, held_out).rmse_m();
    std::cout << "calibrated: v0 " << p.v0_mps << " a_max " << p.a_max_mps2 << " b " << p.b_mps2 << " s0 " << p.s0_m
              << " tau " << p.tau_s << " delta " << p.delta << "; fit RMSE " << r.rmse_m << " m (grid "
              << r.grid_best_rmse_m << "), held-out " << held_out_rmse << " m, truth "
              << open_loop_spacing_error(truth, fit).rmse_m() << " m\n";

    EXPECT_EQ(r.grid_evaluations, 15625u);
    EXPECT_LT(r.rmse_m, kGapNoise_m);
    EXPECT_LT(held_out_rmse, kGapNoise_m);
    EXPECT_LT(open_loop_spacing_error(truth, held_out).rmse_m(), 2.0 * kGapNoise_m);
    EXPECT_LE(r.rmse_m, r.grid_best_rmse_m);
    EXPECT_NEAR(p.v0_mps, truth.v0_mps, 0.10 * truth.v0_mps);
    EXPECT_NEAR(p.a_max_mps2, truth.a_max_mps2, 0.10 * truth.a_max_mps2);
    EXPECT_NEAR(p.b_mps2, truth.b_mps2, 0.25 * truth.b_mps2);
    EXPECT_NEAR(p.s0_m, truth.s0_m, 0.25);
    EXPECT_NEAR(p.tau_s, truth.tau_s, 0.1);
    EXPECT_NEAR(p.delta, truth.delta, 1.0);
    // The default IDM is far off on the same data (so the RMSE test can fail).
    EXPECT_GT(open_loop_spacing_error(IdmParams{}, fit).rmse_m(), 4.0 * r.rmse_m);
}

TEST(IdmCalibration, ResultDoesNotDependOnTheThreadCount) {
    const auto [fit, held_out] = split_chronologically({synthetic_record(IdmParams{12.0, 1.0, 1.5, 2.0, 1.5, 4.0}, 120.0)}, 0.7);
    CalibrationOptions opt;
    opt.grid_points = 4;
    opt.refine_max_evaluations = 200;
    opt.threads = 1;
    const auto one = calibrate_idm(fit, opt);
    opt.threads = 2;
    const auto two = calibrate_idm(fit, opt);
    EXPECT_EQ(one.rmse_m, two.rmse_m);
    EXPECT_EQ(one.params.v0_mps, two.params.v0_mps);
    EXPECT_EQ(one.params.tau_s, two.params.tau_s);
}

TEST(OpenLoop, CollisionIsPenalised) {
    // The measured gap drops to 0.2 m right after the first sample while the model, which
    // barely brakes (leader slightly faster), keeps going: contact in the first step, so every
    // sample counts the penalty.
    FollowingRecord r;
    r.dt_s = kDt_s;
    for (int i = 0; i < 100; ++i) {
        r.time_s.push_back(i * kDt_s);
        r.gap_m.push_back(i == 0 ? 5.0 : 0.2);
        r.speed_mps.push_back(i == 0 ? 10.0 : 0.0);
        r.leader_speed_mps.push_back(i == 0 ? 10.271 : 0.0);
    }
    fill_leader_position(r);
    const auto e = open_loop_spacing_error(IdmParams{30.0, 0.3, 0.5, 0.5, 0.3, 1.0}, {r});
    EXPECT_TRUE(e.collided);
    EXPECT_EQ(e.samples, 99u);
    EXPECT_NEAR(e.rmse_m(), kCollisionPenalty_m, 1e-9);
}

}  // namespace
}  // namespace l2d::data
