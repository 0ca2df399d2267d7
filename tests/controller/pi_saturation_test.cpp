// Expected values computed by hand from the PI-with-saturation equations (controllers.md).
// Defaults: gamma = 2 m, g_l = 7 m, g_u = 30 m (g_u - g_l = 23 m), v_catch = 1 m/s.
#include "controller/pi_saturation.h"

#include "controller/follower_stopper.h"
#include "controller/registry.h"
#include "controller/running_mean.h"

#include <gtest/gtest.h>

#include <cmath>

namespace l2d {
namespace {

constexpr double kTol = 1e-12;

// U = 6 m/s and previous command 2 m/s throughout, so each term's weight is visible.
double command(double gap_m, double speed_mps, double leader_speed_mps,
               double previous_mps = 2.0) {
    return pi_saturation_command_speed_mps({}, Observation{gap_m, speed_mps, leader_speed_mps},
                                           6.0, previous_mps);
}

TEST(PiSaturationCommand, AlphaZeroFollowsLeaderSpeed) {
    // v = 5, v_l = 4: dv = -1, dx_s = max(-2, 4) = 4; s = 3: alpha = clip(-0.5) = 0, beta = 1;
    // v_cmd = 1 * (0 + 1 * 4) + 0 * 2 = 4.
    EXPECT_NEAR(command(3.0, 5.0, 4.0), 4.0, kTol);
}

TEST(PiSaturationCommand, AlphaBetweenAndTargetClippedLow) {
    // s = 5: alpha = (5 - 4) / 2 = 0.5, beta = 0.75; catch-up clip((5 - 7)/23) = 0 so v_target = 6;
    // v_cmd = 0.75 * (0.5 * 6 + 0.5 * 4) + 0.25 * 2 = 0.75 * 5 + 0.5 = 4.25.
    EXPECT_NEAR(command(5.0, 5.0, 4.0), 4.25, kTol);
}

TEST(PiSaturationCommand, AlphaOneAndTargetClippedHigh) {
    // s = 40: alpha = clip(36/2) = 1, beta = 0.5; catch-up clip(33/23) = 1 so v_target = 7;
    // v_cmd = 0.5 * 7 + 0.5 * 2 = 4.5.
    EXPECT_NEAR(command(40.0, 5.0, 4.0), 4.5, kTol);
}

TEST(PiSaturationCommand, TargetBetweenClipBounds) {
    // s = 18.5: alpha = 1, beta = 0.5; catch-up (18.5 - 7)/23 = 0.5 so v_target = 6.5;
    // previous 3: v_cmd = 0.5 * 6.5 + 0.5 * 3 = 4.75.
    EXPECT_NEAR(command(18.5, 5.0, 4.0, 3.0), 4.75, kTol);
}

TEST(PiSaturationCommand, SafeDistanceGrowsWithOpeningSpeed) {
    // v = 2, v_l = 6: dv = 4, dx_s = max(8, 4) = 8; s = 9: alpha = 0.5, beta = 0.75;
    // v_target = 6 + (9 - 7)/23 = 6.086956522;
    // v_cmd = 0.75 * (0.5 * 6.086956522 + 0.5 * 6) + 0.25 * 2 = 0.75 * 6.043478261 + 0.5
    //       = 5.032608696.
    EXPECT_NEAR(command(9.0, 2.0, 6.0), 5.032608696, 1e-9);
}

TEST(PiSaturation, FirstCallStartsFromZeroCommand) {
    PiSaturation pi;
    // s = 40, v = v_l = 1: U = 1 (only sample), alpha = 1, beta = 0.5, v_target = 1 + 1 = 2;
    // v_cmd = 0.5 * 2 + 0.5 * 0 = 1; a = (1 - 1) / dt = 0.
    EXPECT_NEAR(pi.acceleration_mps2(Observation{40.0, 1.0, 1.0}, 0.1), 0.0, kTol);
    EXPECT_NEAR(pi.commanded_speed_mps(), 1.0, kTol);
    EXPECT_NEAR(pi.average_speed_mps(), 1.0, kTol);
    // Second call, same state: v_cmd = 0.5 * 2 + 0.5 * 1 = 1.5; a = (1.5 - 1)/0.1 = 5 -> 1.5.
    EXPECT_NEAR(pi.acceleration_mps2(Observation{40.0, 1.0, 1.0}, 0.1), 1.5, kTol);
    EXPECT_NEAR(pi.commanded_speed_mps(), 1.5, kTol);
    // a_min bound, on a fresh controller: v = 10, v_l = 0, s = 3: alpha = 0, v_cmd = v_l = 0; a = (0 - 10) / 0.1 = -100 -> -3.
    PiSaturation braking;
    EXPECT_NEAR(braking.acceleration_mps2(Observation{3.0, 10.0, 0.0}, 0.1), -3.0, kTol);
}

TEST(PiSaturation, AverageCoversOnlyTheWindow) {
    // window 1 s at dt 0.25 s = 4 samples. Speeds 1, 2, 3, 4, 5:
    // means 1, 1.5, 2, 2.5, then (2 + 3 + 4 + 5)/4 = 3.5 once the first sample drops out,
    // then (3 + 4 + 5 + 6)/4 = 4.5.
    PiSaturation pi(PiSaturationParams{.window_s = 1.0});
    const double expected[] = {1.0, 1.5, 2.0, 2.5, 3.5, 4.5};
    for (int i = 0; i < 6; ++i) {
        pi.acceleration_mps2(Observation{20.0, 1.0 + i, 1.0 + i}, 0.25);
        EXPECT_NEAR(pi.average_speed_mps(), expected[i], kTol) << "sample " << i;
    }
}

// A break-it review of the library: after a move, the moved-from mean (and a PiSaturation or a
// FollowerStopper with r_window_s > 0 holding one) segfaulted on its next push, even after reset():
// the moved-out buffer was read with the old dt and slot. Now it is as newly constructed.
TEST(RunningMean, AMovedFromMeanIsUsableAgainAndTheMovedToKeepsTheSamples) {
    RunningMean m(1.0);
    m.push(1.0, 0.25);
    m.push(3.0, 0.25);
    RunningMean n = std::move(m);
    EXPECT_DOUBLE_EQ(n.mean(), 2.0);
    EXPECT_DOUBLE_EQ(n.push(5.0, 0.25), 3.0);
    EXPECT_DOUBLE_EQ(m.mean(), 0.0);  // NOLINT(bugprone-use-after-move): the point of the test
    EXPECT_DOUBLE_EQ(m.push(7.0, 0.25), 7.0);
    EXPECT_DOUBLE_EQ(m.push(9.0, 0.25), 8.0);
    RunningMean k(1.0);
    k = std::move(n);
    EXPECT_DOUBLE_EQ(k.mean(), 3.0);
    n.reset();  // NOLINT(bugprone-use-after-move)
    EXPECT_DOUBLE_EQ(n.push(4.0, 0.1), 4.0);
    RunningMean c = k;  // a copy holds the same samples and goes on alone
    EXPECT_DOUBLE_EQ(c.push(4.0, 0.25), k.push(4.0, 0.25));
    PiSaturation a;
    a.acceleration_mps2(Observation{20.0, 10.0, 9.0}, 0.1);
    PiSaturation b = std::move(a);
    EXPECT_TRUE(std::isfinite(a.acceleration_mps2(Observation{20.0, 10.0, 9.0}, 0.1)));  // NOLINT(bugprone-use-after-move)
    EXPECT_NEAR(b.average_speed_mps(), 10.0, kTol);
    FollowerStopper f(FollowerStopperParams{.r_window_s = 30.0});
    f.acceleration_mps2(Observation{20.0, 10.0, 9.0}, 0.1);
    FollowerStopper g = std::move(f);
    f.reset();  // NOLINT(bugprone-use-after-move)
    EXPECT_TRUE(std::isfinite(f.acceleration_mps2(Observation{20.0, 10.0, 9.0}, 0.1)));
    EXPECT_TRUE(std::isfinite(g.acceleration_mps2(Observation{20.0, 10.0, 9.0}, 0.1)));
}

TEST(PiSaturation, DefaultWindowIs38Seconds) {
    // dt = 1 s: 38 samples. 38 samples of 0 then one of 38: mean = 38/38 = 1 (the first 0
    // dropped out). With a 39-sample window it would be 38/39.
    PiSaturation pi;
    for (int i = 0; i < 38; ++i) pi.acceleration_mps2(Observation{20.0, 0.0, 0.0}, 1.0);
    pi.acceleration_mps2(Observation{20.0, 38.0, 0.0}, 1.0);
    EXPECT_NEAR(pi.average_speed_mps(), 1.0, 1e-12);
}

TEST(PiSaturation, DtChangeKeepsMeanAndCoveredDuration) {
    // window 1 s. Four samples of 2 at dt 0.25 (U = 2, 1 s covered); then dt 0.5: 2 slots, both
    // holding U = 2 (1 s / 0.5 s); one sample of 4 replaces the oldest: (2 + 4)/2 = 3.
    // (Keeping the 4 old slots would give (2 + 2 + 2 + 4)/4 = 2.5.)
    PiSaturation pi(PiSaturationParams{.window_s = 1.0});
    for (int i = 0; i < 4; ++i) pi.acceleration_mps2(Observation{20.0, 2.0, 2.0}, 0.25);
    pi.acceleration_mps2(Observation{20.0, 4.0, 4.0}, 0.5);
    EXPECT_NEAR(pi.average_speed_mps(), 3.0, kTol);

    // Half-covered window: one sample of 2 at dt 0.25 (0.25 s), then dt 0.125 (8 slots):
    // 0.25 / 0.125 = 2 carried samples of 2; a sample of 5: (2 + 2 + 5)/3 = 3.
    PiSaturation partial(PiSaturationParams{.window_s = 1.0});
    partial.acceleration_mps2(Observation{20.0, 2.0, 2.0}, 0.25);
    partial.acceleration_mps2(Observation{20.0, 5.0, 5.0}, 0.125);
    EXPECT_NEAR(partial.average_speed_mps(), 3.0, kTol);
}

// A free road (no leader within kFreeRoadGap_m: the bridge's observation of 1000 m and the own
// speed as the leader's): U only follows the AV's own speed, so from a standstill it crept up at
// about 0.05 m/s^2 (a break-it review: 252 s trips where humans took 98 s). It takes a_max there,
// with U and the command at its current speed, so that a leader coming within reach at the AV's
// speed changes nothing abruptly.
TEST(PiSaturation, AnAvStandingOnAFreeRoadStarts) {
    PiSaturation pi;
    double v = 0.0;
    for (int k = 0; k < 100; ++k) {  // 10 s at dt 0.1 s
        const double a = pi.acceleration_mps2(Observation{kFreeRoadGap_m, v, v}, 0.1);
        EXPECT_EQ(a, 1.5) << k;
        v += a * 0.1;
    }
    EXPECT_NEAR(v, 15.0, 1e-9);
    EXPECT_NEAR(pi.commanded_speed_mps(), 14.85, 1e-9);  // the speed at the last tick
    EXPECT_NEAR(pi.average_speed_mps(), 14.85, 1e-9);
    // A leader 50 m ahead at the AV's speed: alpha = 1, beta = 0.5; U = (14.85 + 15) / 2 = 14.925,
    // v_target = U + 1 = 15.925; v_cmd = 0.5 * 15.925 + 0.5 * 14.85 = 15.3875: a = 3.875 -> 1.5.
    EXPECT_EQ(pi.acceleration_mps2(Observation{50.0, v, v}, 0.1), 1.5);
    EXPECT_NEAR(pi.commanded_speed_mps(), 15.3875, 1e-9);
}

TEST(PiSaturation, ResetForgetsAverageAndCommand) {
    PiSaturation pi(PiSaturationParams{.window_s = 1.0});
    const Observation obs{40.0, 1.0, 1.0};
    const double first = pi.acceleration_mps2(obs, 0.25);
    for (int i = 0; i < 5; ++i) pi.acceleration_mps2(Observation{40.0, 9.0, 9.0}, 0.25);
    pi.reset();
    EXPECT_EQ(pi.average_speed_mps(), 0.0);
    EXPECT_EQ(pi.commanded_speed_mps(), 0.0);
    // Fresh start: same as the first call (v_cmd = 1, a = 0), not influenced by the 9 m/s.
    EXPECT_NEAR(pi.acceleration_mps2(obs, 0.25), first, kTol);
    EXPECT_NEAR(pi.average_speed_mps(), 1.0, kTol);
    EXPECT_NEAR(pi.commanded_speed_mps(), 1.0, kTol);
}

TEST(PiSaturation, RejectsBadParamsAndDt) {
    EXPECT_THROW(PiSaturation(PiSaturationParams{.g_u_m = 7.0}), ControllerError);
    EXPECT_THROW(PiSaturation(PiSaturationParams{.window_s = 0.0}), ControllerError);
    EXPECT_THROW(PiSaturation(PiSaturationParams{.gamma_m = -2.0}), ControllerError);
    PiSaturation pi;
    EXPECT_THROW(pi.acceleration_mps2(Observation{20.0, 1.0, 1.0}, -0.1), ControllerError);
    EXPECT_EQ(pi.name(), "pi_saturation");
}

}  // namespace
}  // namespace l2d
