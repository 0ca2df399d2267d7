// Expected values computed by hand from a = clip(k_gap (s - s0 - T v) + k_speed (v_l - v)).
// Defaults: k_gap = 0.23 1/s^2, k_speed = 0.07 1/s, T = 1.5 s, s0 = 2 m, a in [-3, 1.5].
#include "controller/linear_acc.h"

#include "controller/registry.h"

#include <gtest/gtest.h>

namespace l2d {
namespace {

constexpr double kTol = 1e-12;

TEST(LinearAcc, LinearRegion) {
    // s = 20, v = 10, v_l = 11: 0.23 * (20 - 2 - 15) + 0.07 * 1 = 0.69 + 0.07 = 0.76.
    EXPECT_NEAR(linear_acc_acceleration_mps2({}, Observation{20.0, 10.0, 11.0}), 0.76, kTol);
    // s = 15, v = 10, v_l = 9: 0.23 * (-2) + 0.07 * (-1) = -0.46 - 0.07 = -0.53.
    EXPECT_NEAR(linear_acc_acceleration_mps2({}, Observation{15.0, 10.0, 9.0}), -0.53, kTol);
}

TEST(LinearAcc, SaturatesAtUpperBound) {
    // s = 100, v = v_l = 10: 0.23 * 83 = 19.09 -> 1.5.
    EXPECT_NEAR(linear_acc_acceleration_mps2({}, Observation{100.0, 10.0, 10.0}), 1.5, kTol);
}

TEST(LinearAcc, SaturatesAtLowerBound) {
    // s = 3, v = 20, v_l = 10: 0.23 * (3 - 2 - 30) + 0.07 * (-10) = -6.67 - 0.7 = -7.37 -> -3.
    EXPECT_NEAR(linear_acc_acceleration_mps2({}, Observation{3.0, 20.0, 10.0}), -3.0, kTol);
}

TEST(LinearAcc, ControllerUsesItsParams) {
    // k_gap = 0.5, T = 1: s = 20, v = 10, v_l = 10: 0.5 * (20 - 2 - 10) = 4 -> a_max 1.5;
    // with a_max = 5: 4.
    LinearAcc acc(LinearAccParams{.k_gap_ps2 = 0.5, .time_gap_s = 1.0, .a_max_mps2 = 5.0});
    EXPECT_NEAR(acc.acceleration_mps2(Observation{20.0, 10.0, 10.0}, 0.1), 4.0, kTol);
    EXPECT_EQ(acc.name(), "linear_acc");
    EXPECT_THROW(LinearAcc(LinearAccParams{.k_gap_ps2 = 0.0}), ControllerError);
    EXPECT_THROW(LinearAcc(LinearAccParams{.a_min_mps2 = 0.5}), ControllerError);
}

}  // namespace
}  // namespace l2d
