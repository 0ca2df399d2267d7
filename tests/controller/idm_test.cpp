// Expected values computed by hand from the IDM equations (controllers.md), not by the code.
// Defaults: v0 = 30, a_max = 1, b = 1.5, s0 = 2, tau = 1, delta = 4, so
// 2 sqrt(a_max b) = 2 sqrt(1.5) = 2.449489743.
#include "controller/idm.h"

#include "controller/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace l2d {
namespace {

constexpr double kTol = 1e-9;

TEST(Idm, FreeRoadFollowsOnlyTheSpeedTerm) {
    // v = 15, gap 1e6 m: s* = 2 + 15 = 17, (17/1e6)^2 = 2.9e-10 (negligible);
    // a = 1 - (15/30)^4 = 1 - 0.0625 = 0.9375.
    EXPECT_NEAR(idm_acceleration_mps2({}, 1e6, 15.0, 15.0), 0.9375, kTol);
}

TEST(Idm, InteractionWithSlowerLeader) {
    // v = 10, v_l = 8, s = 20: s* = 2 + 10 + 10*2/2.449489743 = 12 + 8.164965809 = 20.164965809;
    // (s*/s)^2 = 1.008248290^2 = 1.016564615; (10/30)^4 = 1/81 = 0.012345679;
    // a = 1 - 0.012345679 - 1.016564615 = -0.028910294.
    EXPECT_NEAR(idm_acceleration_mps2({}, 20.0, 10.0, 8.0), -0.028910294, 1e-8);
}

TEST(Idm, AboveDesiredSpeedBrakes) {
    // v = 33 > v0, free road: a = 1 - 1.1^4 = 1 - 1.4641 = -0.4641.
    EXPECT_NEAR(idm_acceleration_mps2({}, 1e6, 33.0, 33.0), -0.4641, 1e-8);
}

TEST(Idm, PaperFormDoesNotClampDynamicTerm) {
    // v = 10, v_l = 30, s = 20: s* = 12 - 200/2.449489743 = 12 - 81.649658093 = -69.649658093;
    // (s*/s)^2 = 3.482482905^2 = 12.127687181; a = 1 - 0.012345679 - 12.127687181 = -11.14003286.
    // (Clamping the dynamic term alone, max(0, .), would give s* = 12, a = 1 - 0.012345679 - 0.36 =
    // 0.627654; SUMO's s0 + max(0, v tau + .) gives s* = 2, a = 1 - 0.012345679 - 0.01 = 0.977654.)
    EXPECT_NEAR(idm_acceleration_mps2({}, 20.0, 10.0, 30.0), -11.14003286, 1e-7);
}

TEST(Idm, FasterLeaderBeyondSumosClampThreshold) {
    // The examples of controller/idm.h (defaults; 2 tau sqrt(a b) = 2.449 m/s): v = 10, s = 20.
    // v_l = 12: below the threshold, s* = 12 - 20/2.449489743 = 3.835 >= s0, the same as SUMO's.
    EXPECT_NEAR(idm_acceleration_mps2({}, 20.0, 10.0, 12.0), 1 - 0.012345679 - std::pow(3.8350341907 / 20, 2), 1e-8);
    // v_l = 13: s* = -0.247449 in (-s0, s0): a = 0.98750 here, SUMO's formula (s* = s0) 0.97765.
    EXPECT_NEAR(idm_acceleration_mps2({}, 20.0, 10.0, 13.0), 0.9875012438, 1e-9);
    // v_l = 15: s* = -8.412 < -s0: a = 0.81073 here against 0.97765.
    EXPECT_NEAR(idm_acceleration_mps2({}, 20.0, 10.0, 15.0), 0.8107325257, 1e-9);
}

TEST(Idm, ZeroOrNegativeGapIsEvaluatedAtOneCentimetre) {
    // v = v_l = 0: s* = s0 = 2, s = 0.01: (2/0.01)^2 = 40000, a = 1 - 0 - 40000 = -39999.
    EXPECT_NEAR(idm_acceleration_mps2({}, 0.0, 0.0, 0.0), -39999.0, 1e-6);
    EXPECT_NEAR(idm_acceleration_mps2({}, -3.0, 0.0, 0.0), -39999.0, 1e-6);
    EXPECT_NEAR(idm_acceleration_mps2({}, 0.005, 0.0, 0.0), -39999.0, 1e-6);
}

TEST(Idm, EquilibriumGap) {
    // v = 10: (2 + 10) / sqrt(1 - 1/81) = 12 / sqrt(80/81) = 108 / sqrt(80) = 108 / 8.944271910
    //       = 12.074767078.
    EXPECT_NEAR(idm_equilibrium_gap_m({}, 10.0), 12.074767078, 1e-8);
    // v = 0: s0 = 2.
    EXPECT_NEAR(idm_equilibrium_gap_m({}, 0.0), 2.0, kTol);
    EXPECT_THROW(idm_equilibrium_gap_m({}, 30.0), ControllerError);
    EXPECT_THROW(idm_equilibrium_gap_m({}, -1.0), ControllerError);
}

TEST(Idm, EquilibriumSpeedInvertsEquilibriumGap) {
    EXPECT_NEAR(idm_equilibrium_speed_mps({}, 12.074767078), 10.0, 1e-8);
    for (double v : {0.5, 3.0, 12.0, 25.0, 29.0}) {
        const double gap = idm_equilibrium_gap_m({}, v);
        EXPECT_NEAR(idm_equilibrium_speed_mps({}, gap), v, 1e-8) << "v = " << v;
    }
    // At or below the jam distance the flow stands still.
    EXPECT_EQ(idm_equilibrium_speed_mps({}, 2.0), 0.0);
    EXPECT_EQ(idm_equilibrium_speed_mps({}, 1.0), 0.0);
    EXPECT_THROW(idm_equilibrium_speed_mps({}, std::nan("")), ControllerError);
}

TEST(Idm, RingUniformFlowSpeedsOfControllersMd) {
    // 22 vehicles of 5 m. 230 m: gap = 230/22 - 5 = 5.454545 m. Equilibrium solves
    // 2 + v = gap sqrt(1 - (v/30)^4); the root term is ~1 - 0.5 (v/30)^4 = 1 - 0.0000873 at
    // v ~ 3.45, so v = 5.454545 * 0.9999127 - 2 = 3.45407 m/s.
    EXPECT_NEAR(idm_equilibrium_speed_mps({}, 230.0 / 22.0 - 5.0), 3.45, 0.005);
    // 260 m: gap = 6.818182 m; at v ~ 4.82, 0.5 (v/30)^4 = 0.000333, so
    // v = 6.818182 * 0.999667 - 2 = 4.81591 m/s.
    EXPECT_NEAR(idm_equilibrium_speed_mps({}, 260.0 / 22.0 - 5.0), 4.82, 0.005);
}

TEST(Idm, ValidateNamesTheBadField) {
    const std::pair<const char*, double IdmParams::*> fields[] = {
        {"v0_mps", &IdmParams::v0_mps}, {"a_max_mps2", &IdmParams::a_max_mps2},
        {"b_mps2", &IdmParams::b_mps2}, {"s0_m", &IdmParams::s0_m},
        {"tau_s", &IdmParams::tau_s},   {"delta", &IdmParams::delta}};
    for (const auto& [field, member] : fields) {
        for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
            IdmParams p;
            p.*member = bad;
            try {
                validate(p);
                ADD_FAILURE() << field << " = " << bad << " accepted";
            } catch (const ControllerError& e) {
                EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
            }
        }
    }
    EXPECT_NO_THROW(validate(IdmParams{}));
}

TEST(Idm, ControllerMatchesPureFunctionAndIgnoresDt) {
    IdmController idm;
    const Observation obs{20.0, 10.0, 8.0};
    // Same state as InteractionWithSlowerLeader: -0.028910294 at any dt.
    EXPECT_NEAR(idm.acceleration_mps2(obs, 0.1), -0.028910294, 1e-8);
    EXPECT_NEAR(idm.acceleration_mps2(obs, 1.0 / 30.0), -0.028910294, 1e-8);
    EXPECT_EQ(idm.name(), "idm");
    EXPECT_THROW(IdmController(IdmParams{.b_mps2 = -1.0}), ControllerError);
}

}  // namespace
}  // namespace l2d
