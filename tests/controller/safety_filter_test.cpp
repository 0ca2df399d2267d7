// Expected values computed by hand from the rule in controller/safety_filter.h.
// Defaults: av_decel = 6, leader_decel = 9, margin = 2, max_decel = 9.
// Condition after one tick: s' - 2 >= v'^2/12 - v_l^2/18, v' = max(0, v + a dt),
// s' = s + (v_l - v') dt.
#include "controller/safety_filter.h"
#include "controller/running_mean.h"

#include "controller/linear_acc.h"
#include "controller/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace l2d {
namespace {

// Left side minus right side of the admissibility condition after one tick with command a.
double slack_m(const SafetyFilterParams& p, const Observation& obs, double a_mps2, double dt_s) {
    const double v_next = std::max(0.0, obs.speed_mps + a_mps2 * dt_s);
    const double vl_next = std::max(0.0, obs.leader_speed_mps - p.leader_decel_mps2 * dt_s);  // braking within the tick
    const double s_next = obs.gap_m + (vl_next - v_next) * dt_s;
    return s_next - p.margin_m - v_next * v_next / (2.0 * p.av_decel_mps2) + vl_next * vl_next / (2.0 * p.leader_decel_mps2);
}

TEST(SafetyFilter, NoInterventionWhenFar) {
    SafetyFilter filter;
    // s = 100, v = v_l = 20, a = 1.5, dt = 0.1: v' = 20.15, v_l' = 19.1, s' = 99.895;
    // 97.895 >= 20.15^2/12 - 19.1^2/18 = 33.835 - 20.267 = 13.568: admissible, unchanged.
    EXPECT_EQ(filter.filter_mps2(Observation{100.0, 20.0, 20.0}, 1.5, 0.1), 1.5);
    EXPECT_FALSE(filter.last_intervened());
    EXPECT_EQ(filter.interventions(), 0);
}

// A NaN command (a faulty controller) passed min() untouched; it is held at 0 and lowered as far
// as the rule needs, counted as an intervention; an infinite one too. A non-finite observation,
// or one with a speed beyond +-1000 m/s, is refused.
TEST(SafetyFilter, ANanCommandIsHeldAtZeroAndANonFiniteObservationRefused) {
    SafetyFilter filter;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(filter.filter_mps2(Observation{100.0, 20.0, 20.0}, nan, 0.1), 0.0);
    EXPECT_TRUE(filter.last_intervened());
    EXPECT_EQ(filter.filter_mps2(Observation{1.0, 30.0, 0.0}, nan, 0.1), filter.filter_mps2(Observation{1.0, 30.0, 0.0}, 2.0, 0.1));
    EXPECT_EQ(filter.interventions(), 3);
    // An infinite command likewise (-inf stopped the vehicle in one tick; +inf passed when admissible).
    EXPECT_EQ(filter.filter_mps2(Observation{100.0, 20.0, 20.0}, -INFINITY, 0.1), 0.0);
    EXPECT_EQ(filter.filter_mps2(Observation{100.0, 20.0, 20.0}, INFINITY, 0.1), 0.0);
    EXPECT_EQ(filter.interventions(), 5);
    for (const Observation& bad : {Observation{nan, 20.0, 20.0}, Observation{100.0, INFINITY, 20.0}, Observation{100.0, 20.0, nan},
                                   Observation{100.0, 1e308, 20.0}, Observation{100.0, 20.0, -2000.0}})
        EXPECT_THROW(filter.filter_mps2(bad, 1.0, 0.1), ControllerError);
}

// A review of building on the library: SafetyFilter took dt = 1e-9 and 100 s where Python refused
// them, and RunningMean::push(1.0, 1e-9) threw std::bad_alloc. Both take the controllers' range.
TEST(SafetyFilter, AStepOutsideTheControllersRangeIsRefusedAsByRunningMean) {
    SafetyFilter filter;
    RunningMean mean(30.0);
    for (const double dt : {1e-9, 0.0, -0.1, 100.0, std::numeric_limits<double>::quiet_NaN()}) {
        EXPECT_THROW(filter.filter_mps2(Observation{100.0, 20.0, 20.0}, 1.0, dt), ControllerError) << dt;
        EXPECT_THROW(mean.push(1.0, dt), ControllerError) << dt;
    }
    EXPECT_EQ(filter.filter_mps2(Observation{100.0, 20.0, 20.0}, 1.0, 0.001), 1.0);
    EXPECT_EQ(mean.push(2.0, 10.0), 2.0);
}

TEST(SafetyFilter, LowersOnlyAsFarAsNeeded) {
    SafetyFilter filter;
    // v = 20, v_l = 0, dt = 0.1, s = 35.6375: C = 35.6375 - 2 = 33.6375;
    // v'_max solves v'^2/12 + 0.1 v' = 33.6375: v' = 19.5 (19.5^2/12 = 31.6875, + 1.95 = 33.6375);
    // a_safe = (19.5 - 20)/0.1 = -5.
    const Observation obs{35.6375, 20.0, 0.0};
    const double a = filter.filter_mps2(obs, 0.0, 0.1);
    EXPECT_NEAR(a, -5.0, 1e-9);
    EXPECT_TRUE(filter.last_intervened());
    EXPECT_NEAR(slack_m(filter.params(), obs, a, 0.1), 0.0, 1e-9);
    // A command already below a_safe passes through untouched.
    EXPECT_EQ(filter.filter_mps2(obs, -6.0, 0.1), -6.0);
    EXPECT_FALSE(filter.last_intervened());
}

TEST(SafetyFilter, InterventionMeetsTheConditionWithEquality) {
    const double dt = 1.0 / 30.0;
    const Observation states[] = {{15.0, 15.0, 10.0}, {9.0, 10.0, 5.0}, {32.0, 25.0, 20.0},
                                  {2.75, 3.0, 0.0}};
    for (const auto& obs : states) {
        SafetyFilter filter;
        const double a = filter.filter_mps2(obs, 1.5, dt);
        ASSERT_TRUE(filter.last_intervened()) << "gap " << obs.gap_m;
        ASSERT_GT(a, -filter.params().max_decel_mps2) << "gap " << obs.gap_m;  // not floored
        EXPECT_NEAR(slack_m(filter.params(), obs, a, dt), 0.0, 1e-9) << "gap " << obs.gap_m;
        // Any larger command would violate it.
        EXPECT_LT(slack_m(filter.params(), obs, a + 1e-6, dt), 0.0) << "gap " << obs.gap_m;
    }
}

// A leader braking within the tick, at any rate up to leader_decel, from a state the rule admits,
// with the AV's controller pressing on (+1.5 m/s^2) under the filter, integrated as the engines do
// (speeds first, then positions with the new speeds): the AV never reaches its leader, at SUMO's
// 1/30 s step as at a 1 s step. A break-it review's AVs collided at 1 s while the rule held the
// leader's speed over the tick (7.1 m behind a leader at 7.5 m/s braking at about 3.4 m/s^2).
TEST(SafetyFilter, ALeaderBrakingWithinTheTickIsNeverReachedAtAnyStep) {
    const SafetyFilterParams p;
    int runs = 0;
    for (double dt : {1.0 / 30.0, 0.1, 0.5, 1.0})
        for (double leader_decel : {3.4, 6.0, 9.0})
            for (double v : {5.0, 9.0, 20.0, 33.0})
                for (double vl : {0.0, 7.5, 20.0})
                    for (double s0 : {3.0, 7.1, 20.0, 60.0}) {
                        const Observation start{s0, v, vl};
                        if (slack_m(p, start, -std::min(v / dt, p.av_decel_mps2), dt) < 0.0) continue;  // not admissible
                        ++runs;
                        SafetyFilter filter;
                        double gap = s0, speed = v, leader = vl, min_gap = s0;
                        for (int k = 0; k < 200 && (speed > 0.0 || leader > 0.0); ++k) {
                            const double a = filter.filter_mps2(Observation{gap, speed, leader}, 1.5, dt);
                            speed = std::max(0.0, speed + a * dt);
                            leader = std::max(0.0, leader - leader_decel * dt);
                            gap += (leader - speed) * dt;
                            min_gap = std::min(min_gap, gap);
                        }
                        EXPECT_GT(min_gap, 0.0) << "dt " << dt << " leader braking " << leader_decel << " v " << v
                                                << " v_l " << vl << " s " << s0;
                    }
    EXPECT_GT(runs, 100);
}

TEST(SafetyFilter, FloorsAtMaxDecel) {
    SafetyFilter filter;
    // v = 20, v_l = 0, dt = 0.1, s = 30.8: C = 28.8; v' = 18 (324/12 = 27, + 1.8 = 28.8);
    // a_safe = (18 - 20)/0.1 = -20, floored at -max_decel = -9.
    EXPECT_NEAR(filter.filter_mps2(Observation{30.8, 20.0, 0.0}, 1.0, 0.1), -9.0, 1e-12);
    // Already inside the margin (s = 1 < 2, C = -1 < 0): no admissible speed, brake at -9.
    EXPECT_NEAR(filter.filter_mps2(Observation{1.0, 20.0, 0.0}, 1.0, 0.1), -9.0, 1e-12);
}

// A break-it review: a car cutting in 6.83 m ahead at 33.7 m/s made an AV at 30 m/s brake at
// -9 m/s^2 (a_safe is about -13 there). While the leader pulls away the filter brakes at av_decel.
TEST(SafetyFilter, ALeaderPullingAwayIsAnsweredAtAvDecelNotMaxDecel) {
    SafetyFilter filter;
    EXPECT_NEAR(filter.filter_mps2(Observation{6.83, 30.0, 33.7}, 0.5, 0.1), -6.0, 1e-12);
    EXPECT_TRUE(filter.last_intervened());
    // Closing at the same gap (leader 25 m/s): the emergency floor.
    EXPECT_NEAR(filter.filter_mps2(Observation{6.83, 30.0, 25.0}, 0.5, 0.1), -9.0, 1e-12);
    // Equal speeds count as closing.
    EXPECT_NEAR(filter.filter_mps2(Observation{1.0, 20.0, 20.0}, 0.5, 0.1), -9.0, 1e-12);
}

TEST(SafetyFilter, StandingStillCannotReverse) {
    SafetyFilter filter;
    // v = 0, v_l = 0, s = 1: C = -1 < 0, floor = max(-9, -0/0.1) = 0: command 1 becomes 0.
    EXPECT_EQ(filter.filter_mps2(Observation{1.0, 0.0, 0.0}, 1.0, 0.1), 0.0);
    EXPECT_TRUE(filter.last_intervened());
    // v = 0.1: floor = max(-9, -0.1/0.1) = -1, exactly a stop within the tick.
    EXPECT_NEAR(filter.filter_mps2(Observation{1.0, 0.1, 0.0}, 1.0, 0.1), -1.0, 1e-12);
}

// The law is written once without a branch (safety_filter_law_mps2, for double and torch tensors);
// the header's rule has one: no admissible speed when C < 0. Both give the same bits on a grid of
// states that reaches C < 0 (inside the margin, closing fast) as well as C >= 0.
TEST(SafetyFilter, BranchFreeLawEqualsTheRuleWithItsBranch) {
    const SafetyFilterParams p;
    const auto rule = [&](double s, double v, double vl, double a_cmd, double dt) {
        const double vl_next = std::max(0.0, vl - p.leader_decel_mps2 * dt);
        const double c = s - p.margin_m + vl_next * dt + vl_next * vl_next / (2.0 * p.leader_decel_mps2);
        const double d = v >= vl ? p.max_decel_mps2 : std::min(p.max_decel_mps2, p.av_decel_mps2);
        double a_safe = std::max(-d, -v / dt);
        if (c >= 0.0) a_safe = std::max(a_safe, (2.0 * c / (dt + std::sqrt(dt * dt + 2.0 * c / p.av_decel_mps2)) - v) / dt);
        return std::min(a_cmd, a_safe);
    };
    int negative_budget = 0, cases = 0;
    for (double s : {-1.0, 0.0, 0.5, 1.9, 2.0, 2.3, 8.0, 40.0})
        for (double v : {0.0, 0.1, 3.0, 15.0, 33.0})
            for (double vl : {0.0, 2.0, 14.0, 35.0})
                for (double a_cmd : {-4.0, 0.0, 1.5})
                    for (double dt : {0.033, 0.1, 1.0}) {
                        ++cases;
                        const double vl_next = std::max(0.0, vl - p.leader_decel_mps2 * dt);
                        if (s - p.margin_m + vl_next * dt + vl_next * vl_next / (2.0 * p.leader_decel_mps2) < 0.0)
                            ++negative_budget;
                        EXPECT_EQ(safety_filter_law_mps2(p, s, v, vl, a_cmd, dt), rule(s, v, vl, a_cmd, dt))
                            << "s " << s << " v " << v << " v_l " << vl << " a_cmd " << a_cmd << " dt " << dt;
                    }
    EXPECT_GT(negative_budget, 0);
    EXPECT_LT(negative_budget, cases);
}

TEST(SafetyFilter, CountsInterventionsAndResets) {
    SafetyFilter filter;
    filter.filter_mps2(Observation{100.0, 20.0, 20.0}, 1.5, 0.1);  // far: no
    filter.filter_mps2(Observation{30.8, 20.0, 0.0}, 1.0, 0.1);    // floored: yes
    filter.filter_mps2(Observation{35.6375, 20.0, 0.0}, 0.0, 0.1); // lowered to -5: yes
    EXPECT_EQ(filter.interventions(), 2);
    EXPECT_TRUE(filter.last_intervened());
    filter.reset();
    EXPECT_EQ(filter.interventions(), 0);
    EXPECT_FALSE(filter.last_intervened());
}

TEST(SafetyFilter, RejectsBadParamsAndDt) {
    EXPECT_THROW(SafetyFilter(SafetyFilterParams{.av_decel_mps2 = 0.0}), ControllerError);
    EXPECT_THROW(SafetyFilter(SafetyFilterParams{.leader_decel_mps2 = -9.0}), ControllerError);
    EXPECT_THROW(SafetyFilter(SafetyFilterParams{.margin_m = -1.0}), ControllerError);
    EXPECT_THROW(SafetyFilter(SafetyFilterParams{.max_decel_mps2 = 0.0}), ControllerError);
    SafetyFilter filter;
    EXPECT_THROW(filter.filter_mps2(Observation{10.0, 1.0, 1.0}, 0.0, 0.0), ControllerError);
}

// Leader brakes at 8 m/s^2 from 20 m/s; follower at 20 m/s, 30 m behind, driven by linear_acc.
// Returns the smallest gap over 10 s of semi-implicit Euler at dt = 1/30 (speeds first, then the
// gap with the new speeds, as the engines do).
double min_gap_in_emergency_stop(SafetyFilter* filter) {
    const double dt = 1.0 / 30.0;
    LinearAcc acc;
    double gap = 30.0, v = 20.0, v_l = 20.0, min_gap = gap;
    for (int tick = 0; tick < 300; ++tick) {
        const Observation obs{gap, v, v_l};
        double a = acc.acceleration_mps2(obs, dt);
        if (filter != nullptr) a = filter->filter_mps2(obs, a, dt);
        v_l = std::max(0.0, v_l - 8.0 * dt);
        v = std::max(0.0, v + a * dt);
        gap += (v_l - v) * dt;
        min_gap = std::min(min_gap, gap);
    }
    return min_gap;
}

TEST(SafetyFilter, ClosedLoopEmergencyStop) {
    // Without the filter: the leader stops in 20^2/16 = 25 m; braking at most at a_min = 3 the
    // follower needs 20^2/6 = 66.7 m > 30 + 25 = 55 m, so the gap goes negative (a collision).
    EXPECT_LT(min_gap_in_emergency_stop(nullptr), 0.0);
    // With the filter the gap stays positive; since the leader brakes less hard (8) than the
    // filter's worst case (9), it even keeps the 2 m margin, up to rounding.
    SafetyFilter filter;
    const double min_gap = min_gap_in_emergency_stop(&filter);
    EXPECT_GT(min_gap, 0.0);
    EXPECT_GT(min_gap, filter.params().margin_m - 1e-6);
    EXPECT_GT(filter.interventions(), 0);
}

}  // namespace
}  // namespace l2d
