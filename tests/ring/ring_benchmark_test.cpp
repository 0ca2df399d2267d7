// The ring benchmark's qualitative claims, in both engines: the human-only ring forms stop-and-go
// waves, and FollowerStopper with a desired speed below the uniform-flow speed dissolves them
// (the Tucson field test's result).
#include "tools/ring/ring_benchmark.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace l2d {
namespace {

constexpr double kWaveThreshold_mps = 1.0;  // speed std over vehicles and time that counts as waves

RingBenchmarkConfig short_config() {
    RingBenchmarkConfig c;
    c.duration_s = 600;
    c.av_start_s = 200;
    c.window_start_s = 400;
    c.work_dir = (std::filesystem::current_path() / "tmp-ring").string();
    std::filesystem::create_directories(c.work_dir);
    return c;
}

class RingBenchmark : public ::testing::TestWithParam<std::string> {};

TEST_P(RingBenchmark, HumanRingFormsWavesAndFollowerStopperDissolvesThem) {
    const RingBenchmarkConfig cfg = short_config();
    const double v_uniform = ring_uniform_flow_speed_mps(260.0, 22);
    EXPECT_NEAR(v_uniform, 4.82, 0.005);  // controllers.md
    const auto cases = ring_cases(cfg, v_uniform);
    ASSERT_GE(cases.size(), 3u);
    ASSERT_EQ(cases[0].controller, "idm");
    ASSERT_EQ(cases[1].controller, "follower_stopper");
    for (unsigned long long seed : {1ull, 2ull}) {
        const auto human = run_ring_case(cfg, 260.0, GetParam(), cases[0], seed, "");
        const auto fs = run_ring_case(cfg, 260.0, GetParam(), cases[1], seed, "");
        std::printf("%s seed %llu: speed std human %.3f m/s, FollowerStopper %.3f m/s; space-mean speed %.3f -> %.3f m/s\n",
                    GetParam().c_str(), seed, human.metrics.speed_std_mps, fs.metrics.speed_std_mps,
                    human.metrics.space_mean_speed_mps, fs.metrics.space_mean_speed_mps);
        EXPECT_GT(human.metrics.speed_std_mps, kWaveThreshold_mps);
        EXPECT_GT(human.metrics.braking_events_per_vehicle, 1.0);
        EXPECT_LT(fs.metrics.speed_std_mps, 0.5 * human.metrics.speed_std_mps);
        EXPECT_EQ(human.collisions, 0);
        EXPECT_EQ(fs.collisions, 0);
        EXPECT_LE(fs.metrics.space_mean_speed_mps, v_uniform + 1e-6);  // cannot beat the uniform-flow bound
    }
}

TEST(RingBenchmarkSeeds, TheSameSeedGivesTheSamePerturbationForEveryController) {
    const RingBenchmarkConfig cfg = short_config();
    const auto cases = ring_cases(cfg, ring_uniform_flow_speed_mps(230.0, 22));
    // Before the AV takes over (200 s) every controller's run is the same human ring, so a
    // window ending before then must give identical metrics.
    RingBenchmarkConfig early = cfg;
    early.duration_s = 150;
    early.av_start_s = 200;
    early.window_start_s = 50;
    const auto a = run_ring_case(early, 230.0, "euler", cases[1], 3, "");
    const auto b = run_ring_case(early, 230.0, "euler", cases[2], 3, "");
    EXPECT_EQ(a.metrics.speed_std_mps, b.metrics.speed_std_mps);
    const auto c = run_ring_case(early, 230.0, "euler", cases[1], 4, "");
    EXPECT_NE(a.metrics.speed_std_mps, c.metrics.speed_std_mps);
}

INSTANTIATE_TEST_SUITE_P(BothEngines, RingBenchmark, ::testing::Values("sumo", "euler"));

}  // namespace
}  // namespace l2d
