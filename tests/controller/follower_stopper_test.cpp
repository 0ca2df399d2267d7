// Expected values computed by hand from the FollowerStopper equations (controllers.md).
// Defaults: r = 4, dx0 = (4.5, 5.25, 6.0) m, d = (1.5, 1.0, 0.5) m/s^2, a in [-3, 1.5].
#include "controller/follower_stopper.h"

#include "controller/registry.h"

#include <gtest/gtest.h>

#include <string>

namespace l2d {
namespace {

constexpr double kTol = 1e-12;

double command(double gap_m, double speed_mps, double leader_speed_mps) {
    return follower_stopper_command_speed_mps({}, Observation{gap_m, speed_mps, leader_speed_mps});
}

// v = v_l = 3: dv = 0, no widening, windows at 4.5 / 5.25 / 6.0 m, vbar = min(3, 4) = 3.
TEST(FollowerStopper, RegionOneStops) {
    EXPECT_NEAR(command(4.0, 3.0, 3.0), 0.0, kTol);
    EXPECT_NEAR(command(4.5, 3.0, 3.0), 0.0, kTol);  // edge belongs to region 1
}

TEST(FollowerStopper, RegionTwoScalesLeaderSpeed) {
    // 3 * (5.0 - 4.5) / (5.25 - 4.5) = 3 * 0.5 / 0.75 = 2.0
    EXPECT_NEAR(command(5.0, 3.0, 3.0), 2.0, kTol);
    // edge: 3 * 0.75 / 0.75 = 3
    EXPECT_NEAR(command(5.25, 3.0, 3.0), 3.0, kTol);
}

TEST(FollowerStopper, RegionThreeBlendsTowardsDesiredSpeed) {
    // 3 + (4 - 3) * (5.625 - 5.25) / (6.0 - 5.25) = 3 + 0.375 / 0.75 = 3.5
    EXPECT_NEAR(command(5.625, 3.0, 3.0), 3.5, kTol);
    // edge: 3 + 1 * 0.75 / 0.75 = 4 = r
    EXPECT_NEAR(command(6.0, 3.0, 3.0), 4.0, kTol);
}

TEST(FollowerStopper, RegionFourDrivesAtDesiredSpeed) {
    EXPECT_NEAR(command(7.0, 3.0, 3.0), 4.0, kTol);
    EXPECT_NEAR(command(500.0, 0.0, 20.0), 4.0, kTol);
}

TEST(FollowerStopper, ClosingInWidensTheWindows) {
    // v = 5, v_l = 3: dv- = -2, dv-^2 = 4: dx1 = 4.5 + 4/3 = 5.833333, dx2 = 5.25 + 4/2 = 7.25,
    // dx3 = 6 + 4/1 = 10.
    EXPECT_NEAR(command(5.5, 5.0, 3.0), 0.0, kTol);  // region 1 (was region 3 without widening)
    // region 2: 3 * (6 - 5.833333) / (7.25 - 5.833333) = 3 * (1/6) / (17/12) = 6/17 = 0.352941176
    EXPECT_NEAR(command(6.0, 5.0, 3.0), 6.0 / 17.0, kTol);
    // region 3: 3 + (4 - 3) * (8.625 - 7.25) / (10 - 7.25) = 3 + 1.375 / 2.75 = 3.5.
    // The (r - v) variant would give 3 + (4 - 5) * 0.5 = 2.5: this pins the paper's (r - vbar).
    EXPECT_NEAR(command(8.625, 5.0, 3.0), 3.5, kTol);
    EXPECT_NEAR(command(10.5, 5.0, 3.0), 4.0, kTol);  // region 4
}

TEST(FollowerStopper, OpeningGapDoesNotWidenTheWindows) {
    // v = 1, v_l = 3: dv = +2, dv- = 0, windows stay at 4.5 / 5.25 / 6.0; same as v = v_l = 3.
    EXPECT_NEAR(command(5.0, 1.0, 3.0), 2.0, kTol);
}

TEST(FollowerStopper, VbarIsCappedAtDesiredSpeed) {
    // v = 4, v_l = 5: no widening, vbar = min(5, 4) = 4.
    // region 2: 4 * 0.5 / 0.75 = 8/3
    EXPECT_NEAR(command(5.0, 4.0, 5.0), 8.0 / 3.0, kTol);
    // region 3: 4 + (4 - 4) * ... = 4
    EXPECT_NEAR(command(5.625, 4.0, 5.0), 4.0, kTol);
}

TEST(FollowerStopper, VbarIsCappedAtZero) {
    // v = 0, v_l = -1 (noisy): dv- = -1, dv-^2 = 1: dx1 = 4.5 + 1/3, dx2 = 5.25 + 0.5 = 5.75,
    // dx3 = 6 + 1 = 7; vbar = max(-1, 0) = 0.
    // region 3: 0 + (4 - 0) * (6.375 - 5.75) / (7 - 5.75) = 4 * 0.5 = 2.0
    // (uncapped vbar = -1 would give -1 + 5 * 0.5 = 1.5)
    EXPECT_NEAR(command(6.375, 0.0, -1.0), 2.0, kTol);
    // region 2: 0 * ... = 0, never a reverse command
    EXPECT_NEAR(command(5.5, 0.0, -1.0), 0.0, kTol);
}

TEST(FollowerStopper, AccelerationTracksCommandWithinBounds) {
    FollowerStopper fs;
    const Observation faster{5.625, 3.0, 3.0};  // v_cmd = 3.5
    const Observation slower{5.0, 3.0, 3.0};    // v_cmd = 2.0
    EXPECT_NEAR(fs.acceleration_mps2(faster, 1.0), 0.5, kTol);   // (3.5 - 3) / 1
    EXPECT_NEAR(fs.acceleration_mps2(faster, 0.1), 1.5, kTol);   // 5 clipped to a_max
    EXPECT_NEAR(fs.acceleration_mps2(slower, 1.0), -1.0, kTol);  // (2 - 3) / 1
    EXPECT_NEAR(fs.acceleration_mps2(slower, 0.1), -3.0, kTol);  // -10 clipped to a_min
    EXPECT_THROW(fs.acceleration_mps2(slower, 0.0), ControllerError);
    EXPECT_EQ(fs.name(), "follower_stopper");
}

TEST(FollowerStopper, ValidateRejectsUnorderedWindows) {
    auto message = [](const FollowerStopperParams& p) {
        try {
            validate(p);
        } catch (const ControllerError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(message({.dx0_2_m = 4.0}).find("dx0_2_m"), std::string::npos);
    EXPECT_NE(message({.dx0_3_m = 5.25}).find("dx0_3_m"), std::string::npos);
    EXPECT_NE(message({.d2_mps2 = 2.0}).find("d1_mps2"), std::string::npos);
    EXPECT_NE(message({.d3_mps2 = 0.0}).find("d3_mps2"), std::string::npos);
    EXPECT_NE(message({.r_mps = -1.0}).find("r_mps"), std::string::npos);
    EXPECT_NE(message({.a_min_mps2 = 1.0}).find("a_min_mps2"), std::string::npos);
    EXPECT_NE(message({.a_max_mps2 = 0.0}).find("a_max_mps2"), std::string::npos);
    EXPECT_EQ(message({}), "accepted");
}

// r_window_s = 2 s at dt = 1 s: r is the mean of the last two measured leader speeds (fewer
// before the window is covered), negative (noisy) leader speeds counting as 0.
TEST(FollowerStopper, LeaderMeanDesiredSpeedIsCausal) {
    FollowerStopper fs(FollowerStopperParams{.a_max_mps2 = 100.0, .r_window_s = 2.0});
    EXPECT_EQ(fs.desired_speed_mps(), 4.0);  // r_mps until the first tick
    const double leader[] = {2.0, 4.0, 6.0, -1.0, 0.0};
    const double expected_r[] = {2.0, 3.0, 5.0, 3.0, 0.0};
    for (int k = 0; k < 5; ++k) {
        // Gap 500 m: region 4, v_cmd = r, and from v = 0 at dt = 1 s the acceleration is r.
        const double a = fs.acceleration_mps2(Observation{500.0, 0.0, leader[k]}, 1.0);
        EXPECT_NEAR(fs.desired_speed_mps(), expected_r[k], kTol) << "tick " << k;
        EXPECT_NEAR(a, expected_r[k], kTol) << "tick " << k;
    }
    // vbar = min(v_l, r): region 2 with r = 0 commands 0 whatever the leader does.
    fs.reset();
    EXPECT_EQ(fs.desired_speed_mps(), 4.0);
    fs.acceleration_mps2(Observation{500.0, 0.0, 8.0}, 1.0);
    EXPECT_NEAR(fs.desired_speed_mps(), 8.0, kTol) << "reset forgets the earlier leader speeds";
}

// A free road (the engines' gap kFreeRoadGap_m, "leader" at the AV's own speed): with r from the
// leader's speed, a standing AV's mean stayed 0 and it never started (a break-it review on SUMO's
// "square"). It now accelerates at a_max there and leaves the mean alone; the fixed-r form is
// unchanged (region 4: v_cmd = r).
TEST(FollowerStopper, AWindowedAvStandingOnAFreeRoadStarts) {
    FollowerStopper fs(FollowerStopperParams{.r_window_s = 30.0});
    for (int k = 0; k < 20; ++k) EXPECT_EQ(fs.acceleration_mps2(Observation{kFreeRoadGap_m, 0.0, 0.0}, 0.1), 1.5) << k;
    EXPECT_EQ(fs.desired_speed_mps(), 4.0) << "a free road added to the leader-speed mean";
    fs.acceleration_mps2(Observation{50.0, 10.0, 12.0}, 0.1);
    EXPECT_NEAR(fs.desired_speed_mps(), 12.0, kTol);  // a real leader: its speed alone
    FollowerStopper fixed;  // r = 4 m/s: from a standstill at dt = 1 s, a = min(4, a_max 1.5)
    EXPECT_EQ(fixed.acceleration_mps2(Observation{kFreeRoadGap_m, 0.0, 0.0}, 1.0), 1.5);
    EXPECT_EQ(fixed.acceleration_mps2(Observation{kFreeRoadGap_m, 4.0, 4.0}, 1.0), 0.0);
}

TEST(FollowerStopper, LeaderMeanWindowFromTheRegistry) {
    ControllerConfig cfg;
    cfg.params["r_window_s"] = 30.0;
    auto c = ControllerRegistry::instance().create("follower_stopper", cfg);
    auto* fs = dynamic_cast<FollowerStopper*>(c.get());
    ASSERT_NE(fs, nullptr);
    EXPECT_EQ(fs->params().r_window_s, 30.0);
    for (int k = 0; k < 10; ++k) fs->acceleration_mps2(Observation{500.0, 0.0, 10.0 + k}, 0.1);
    EXPECT_NEAR(fs->desired_speed_mps(), 14.5, kTol);  // mean of 10..19: the window is not covered yet
    EXPECT_THROW(FollowerStopper(FollowerStopperParams{.r_window_s = -1.0}), ControllerError);
}

}  // namespace
}  // namespace l2d
