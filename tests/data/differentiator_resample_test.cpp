#include "tools/data/differentiator.h"
#include "tools/data/resample.h"
#include "tools/data/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace l2d::data {
namespace {

TEST(SmoothedDerivative, ExactForQuadraticsIncludingTheEnds) {
    const double dt = 0.1;
    std::vector<double> y;
    for (int i = 0; i < 50; ++i) {
        const double t = i * dt;
        y.push_back(3.0 + 2.0 * t - 0.7 * t * t);
    }
    const auto dy = smoothed_derivative(y, dt);
    for (int i = 0; i < 50; ++i) EXPECT_NEAR(dy[i], 2.0 - 1.4 * i * dt, 1e-9) << i;
}

TEST(SmoothedDerivative, MuchLessNoisyThanRawDifferences) {
    const double dt = 0.1;
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> y;
    for (int i = 0; i < 600; ++i) y.push_back(std::sin(0.2 * i * dt) * 10.0 + noise(rng));
    const auto dy = smoothed_derivative(y, dt);
    double err_sg = 0, err_raw = 0;
    for (int i = 1; i < 599; ++i) {
        const double truth = 2.0 * std::cos(0.2 * i * dt);
        err_sg += std::pow(dy[i] - truth, 2);
        err_raw += std::pow((y[i + 1] - y[i - 1]) / (2 * dt) - truth, 2);
    }
    EXPECT_LT(err_sg, 0.1 * err_raw);
}

TEST(SmoothedDerivative, ShortSeries) {
    EXPECT_EQ(smoothed_derivative({4.0}, 0.1), std::vector<double>{0.0});
    const auto d2 = smoothed_derivative({1.0, 2.0}, 0.5);
    EXPECT_DOUBLE_EQ(d2[0], 2.0);
    EXPECT_DOUBLE_EQ(d2[1], 2.0);
}

TrajectorySegment linear_segment() {
    TrajectorySegment s;
    s.leader_id = "1";
    s.dt_s = 0.1;
    for (int i = 0; i <= 100; ++i) {
        s.time_s.push_back(50.0 + 0.1 * i);
        s.speed_mps.push_back(5.0 + 0.2 * (0.1 * i));
        s.gap_m.push_back(20.0 - 0.1 * i);
    }
    s.accel_mps2 = smoothed_derivative(s.speed_mps, s.dt_s);
    return s;
}

TEST(Resample, EngineStepsKeepLinearSignalsExactly) {
    for (double dt : {0.033, 1.0 / 30.0}) {
        const auto r = resample(linear_segment(), dt);
        EXPECT_EQ(r.size(), static_cast<std::size_t>(std::floor(10.0 / dt + 1e-9)) + 1) << dt;
        EXPECT_DOUBLE_EQ(r.dt_s, dt);
        EXPECT_EQ(r.leader_id, "1");
        for (std::size_t j = 0; j < r.size(); ++j) {
            const double t = r.time_s[j] - 50.0;
            EXPECT_NEAR(r.time_s[j], 50.0 + j * dt, 1e-9);
            EXPECT_NEAR(r.speed_mps[j], 5.0 + 0.2 * t, 1e-9);
            EXPECT_NEAR(r.gap_m[j], 20.0 - t, 1e-9);
            EXPECT_NEAR(r.accel_mps2[j], 0.2, 1e-6);
        }
        EXPECT_LE(r.time_s.back(), 60.0 + 1e-9);
    }
}

TEST(Resample, RejectsBadStep) {
    EXPECT_ANY_THROW(resample(linear_segment(), 0.0));
    EXPECT_ANY_THROW(resample(linear_segment(), -0.1));
}

TEST(BuildTrajectory, HoleLimitIsThreeTenthsOfASecond) {
    GriddedSamples g;
    g.vehicle_id = "9";
    g.dt_s = 0.1;
    const double nan = std::nan("");
    for (int i = 0; i < 40; ++i) {
        const bool missing = (i >= 10 && i < 13) || (i >= 20 && i < 24);  // 0.3 s bridged, 0.4 s split
        g.speed_mps.push_back(missing ? nan : 1.0);
        g.gap_m.push_back(5.0);
        g.leader_id.push_back("8");
    }
    const auto v = build_trajectory(g);
    ASSERT_EQ(v.segments.size(), 2u);
    EXPECT_EQ(v.segments[0].size(), 20u);
    EXPECT_EQ(v.segments[0].interpolated_samples, 3u);
    EXPECT_NEAR(v.segments[1].t_begin_s(), 2.4, 1e-12);
}

}  // namespace
}  // namespace l2d::data
