// The platoon benchmark's per-run metrics (bridge/platoon_metrics.h) on hand-made series and
// samples, with the expected values worked out by hand.
#include "bridge/platoon_metrics.h"

#include "bridge/lead_profile.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace l2d {
namespace {

TEST(PlatoonMetrics, LaggingIsAGapAboveThreeSecondsOfSpeedPlusTwentyMetres) {
    EXPECT_FALSE(is_lagging(50.0, 10.0));  // threshold 3 * 10 + 20 = 50: not above it
    EXPECT_TRUE(is_lagging(50.01, 10.0));
    EXPECT_TRUE(is_lagging(20.5, 0.0));
    EXPECT_FALSE(is_lagging(20.0, 0.0));
    EXPECT_FALSE(is_lagging(NAN, 0.0));
    // 2 of 5 samples lag (51 m at 10 m/s, 81 m at 20 m/s; the NaN gap does not).
    const std::vector<double> gaps{49, 51, 79, 81, NAN}, speeds{10, 10, 20, 20, 1};
    EXPECT_DOUBLE_EQ(lagging_share(gaps, speeds), 0.4);
    EXPECT_TRUE(std::isnan(lagging_share(std::vector<double>{}, std::vector<double>{})));
}

// v(t) = 10 + 0.1 t + A sin(2 pi t / 6 s) at dt = 0.1 s for 300 s. The centred 30 s average
// (301 samples) follows the ramp exactly and passes the 6 s sine only by the discrete factor
// sin(301 w dt / 2) / (301 sin(w dt / 2)) = -0.0033 (w = 2 pi / 6 s), so the residual is the
// sine scaled by 1.0033: RMS = 1.0033 A / sqrt(2).
TEST(PlatoonMetrics, OscillationKeepsShortPeriodsAndDropsTheSlowTrend) {
    const double dt = 0.1, a = 0.8, w = 2 * std::numbers::pi / 6.0;
    std::vector<double> v, ramp;
    for (int k = 0; k <= 3000; ++k) {
        const double t = k * dt;
        v.push_back(10.0 + 0.1 * t + a * std::sin(w * t));
        ramp.push_back(10.0 + 0.1 * t);
    }
    const double factor = 1.0 - std::sin(301 * w * dt / 2) / (301 * std::sin(w * dt / 2));
    EXPECT_NEAR(short_period_oscillation_mps(v, dt), factor * a / std::sqrt(2.0), 2e-3);
    EXPECT_NEAR(factor, 1.0033, 1e-4);
    EXPECT_NEAR(short_period_oscillation_mps(ramp, dt), 0.0, 1e-9) << "a linear trend is not an oscillation";
    // A 120 s period is mostly averaged in, not out: the 30 s window keeps only a small part of it.
    std::vector<double> slow;
    for (int k = 0; k <= 3000; ++k) slow.push_back(10.0 + a * std::sin(2 * std::numbers::pi * k * dt / 120.0));
    EXPECT_LT(short_period_oscillation_mps(slow, dt), 0.11 * a / std::sqrt(2.0));
    // Shorter than the window: undefined.
    EXPECT_TRUE(std::isnan(short_period_oscillation_mps(std::vector<double>(300, 1.0), dt)));
}

// Streaming by hand: window 4 s at dt 1 s is 5 samples (h = 2). Samples 0, 0, 5, 0, 0, 0: the
// windows centred at ticks 2 and 3 have mean 1: residuals 5 - 1 = 4 and 0 - 1 = -1; RMS = sqrt(17/2).
TEST(PlatoonMetrics, CentredDetrendRmsByHand) {
    CentredDetrendRms r(4.0, 1.0);
    for (double x : {0.0, 0.0, 5.0, 0.0, 0.0, 0.0}) r.push(x);
    EXPECT_NEAR(r.rms(), std::sqrt(17.0 / 2.0), 1e-12);
}

VehicleSample make_sample(double v, double a, std::optional<double> gap, std::optional<double> ttc, double fuel) {
    VehicleSample s{};
    s.state.speed_mps = v;
    s.state.accel_mps2 = a;
    s.state.fuel_rate_mgps = fuel;
    s.gap_m = gap;
    s.ttc_s = ttc;
    return s;
}

// Lead v1, human v2 (ahead of the AV: not a follower), AV v3, humans v4, v5 (the followers).
TEST(PlatoonMetrics, SinkAggregatesFollowersAvsFuelAndFilter) {
    const LeadProfile lead = test::make_profile({{0, 10}, {10, 10}});
    ScenarioOptions opt;
    opt.lead_profile = std::make_shared<const LeadProfile>(lead);
    opt.vehicles = 5;
    opt.av_positions = {3};
    opt.av_positions_given = true;
    const ScenarioSpec s = ScenarioRegistry::instance().create("platoon", opt);
    PlatoonMetricsSink sink(s, 0.5, true);
    const auto none = std::nullopt;
    // Tick 1: AV at 10 m/s with gap 60 (lagging: > 50), a = 1; tick 2: 10 m/s, gap 40, a = -1, TTC 8.
    // v4 at 8 then 12 m/s (std 2), v5 at 10 and 10 (std 0). Fuel 1000 mg/s per vehicle.
    std::vector<VehicleSample> t1{make_sample(10, 0, none, none, 1000), make_sample(10, 0, 20, none, 1000),
                                  make_sample(10, 1, 60, none, 1000), make_sample(8, 0, 20, none, 1000),
                                  make_sample(10, 0, 20, none, 1000)};
    std::vector<VehicleSample> t2{make_sample(10, 0, none, none, 1000), make_sample(10, 0, 20, none, 1000),
                                  make_sample(10, -1, 40, 8, 1000), make_sample(12, 0, 20, none, 1000),
                                  make_sample(10, 0, 20, none, 1000)};
    for (std::size_t i = 0; i < t1.size(); ++i) t1[i].slot = t2[i].slot = i;
    sink.record(0.0, t1);
    sink.record(0.5, t2);
    const PlatoonMetrics m = sink.finish({0, 0, 1, 0, 0}, {0, 0, 0, 0, 2});
    EXPECT_EQ(m.ticks, 2);
    EXPECT_EQ(m.avs, 1);
    EXPECT_EQ(m.followers, 2);
    EXPECT_NEAR(m.total_fuel_g.value(), 5 * 2 * 1000 * 0.5 / 1000.0, 1e-12);  // 5 vehicles x 2 ticks x 0.5 s
    EXPECT_NEAR(m.mean_speed_mps.value(), 100.0 / 10.0, 1e-12);
    EXPECT_NEAR(m.followers_speed_std_mps.value(), (2.0 + 0.0) / 2.0, 1e-12);
    EXPECT_FALSE(m.followers_oscillation_mps) << "1 s of data is shorter than the 30 s window";
    EXPECT_NEAR(m.av_energy_m2ps4.value(), 0.5, 1e-12);
    EXPECT_DOUBLE_EQ(m.av_lagging_share.value(), 0.5);
    EXPECT_DOUBLE_EQ(m.av_min_gap_m.value(), 40.0);
    EXPECT_DOUBLE_EQ(m.av_min_ttc_s.value(), 8.0);
    EXPECT_EQ(m.filter_interventions, 1);
    EXPECT_DOUBLE_EQ(m.filter_intervention_share.value(), 0.5);
    EXPECT_EQ(m.collisions, 2);
}

}  // namespace
}  // namespace l2d
