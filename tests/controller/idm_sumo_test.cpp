// SUMO's IDM form (controller/idm_sumo.h). Expected values by hand from its equation, defaults
// v0 = 30, a_max = 1, b = 1.5, s0 = 2, tau = 1, delta = 4: 2 sqrt(a_max b) = 2.449489743.
#include "controller/idm_sumo.h"

#include "controller/registry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace l2d {
namespace {

TEST(IdmSumo, AgreesWithThePapersFormWhileTheDynamicGapIsPositive) {
    // v = 10, v_l = 8, s = 20: s* = 20.164965809 in both forms (idm_test InteractionWithSlowerLeader).
    EXPECT_NEAR(idm_sumo_acceleration_mps2({}, 20.0, 10.0, 8.0), -0.028910294, 1e-8);
    // Over a grid of states where v tau + v (v - v_l) / (2 sqrt(a b)) >= 0 the two are equal.
    for (double v : {0.0, 5.0, 15.0, 28.0})
        for (double dv : {-2.0, 0.0, 3.0, 10.0})
            for (double s : {1.0, 8.0, 40.0}) {
                const double v_l = std::max(0.0, v - dv);
                if (v * 1.0 + v * (v - v_l) / 2.449489743 < 0.0) continue;
                EXPECT_DOUBLE_EQ(idm_sumo_acceleration_mps2({}, s, v, v_l), idm_acceleration_mps2({}, s, v, v_l))
                    << "v " << v << " v_l " << v_l << " s " << s;
            }
}

TEST(IdmSumo, AFasterVehicleCuttingInCloseIsNotBrakedFor) {
    // v = 26.8, v_l = 38.4, s = 3: the paper's s* = 2 + 26.8 - 26.8 * 11.6 / 2.449489743 =
    // -98.116 m, a = 1 - 0.63684 - 1069.64 = -1069.28 m/s^2; SUMO's s* = s0 = 2:
    // a = 1 - (26.8/30)^4 - (2/3)^2 = 1 - 0.636875 - 0.444444 = -0.081319 m/s^2.
    EXPECT_NEAR(idm_acceleration_mps2({}, 3.0, 26.8, 38.4), -1069.2807, 1e-3);
    EXPECT_NEAR(idm_sumo_acceleration_mps2({}, 3.0, 26.8, 38.4), -0.0813194, 1e-6);
    // idm_test's example v = 10, v_l = 20, s = 10: paper -7.32, SUMO 1 - 1/81 - 0.04 = 0.947654.
    EXPECT_NEAR(idm_sumo_acceleration_mps2({}, 10.0, 10.0, 20.0), 0.9476543210, 1e-9);
}

TEST(IdmSumo, AtContactItStillBrakesHard) {
    // s = 0 is evaluated at 0.01 m: v = v_l = 0, s* = 2: a = 1 - 40000 = -39999.
    EXPECT_NEAR(idm_sumo_acceleration_mps2({}, 0.0, 0.0, 0.0), -39999.0, 1e-6);
    // A standing obstacle 5 m ahead at 10 m/s: s* = 2 + 10 + 100/2.449489743 = 52.8248 m,
    // a = 1 - 1/81 - (52.8248/5)^2 = -110.63 m/s^2, the same as the paper's form.
    EXPECT_NEAR(idm_sumo_acceleration_mps2({}, 5.0, 10.0, 0.0), idm_acceleration_mps2({}, 5.0, 10.0, 0.0), 1e-9);
    EXPECT_LT(idm_sumo_acceleration_mps2({}, 5.0, 10.0, 0.0), -100.0);
}

TEST(IdmSumo, RegisteredWithTheIdmParametersAndHumanForm) {
    const auto& registry = ControllerRegistry::instance();
    ControllerConfig config;
    config.params = {{"v0_mps", 10.0}};
    const auto controller = registry.create("idm_sumo", config);
    EXPECT_EQ(controller->name(), "idm_sumo");
    // Free road at v = 5 with v0 = 10: a = 1 - (5/10)^4 = 0.9375.
    EXPECT_NEAR(controller->acceleration_mps2(Observation{1e6, 5.0, 5.0}, 0.1), 0.9375, 1e-9);
    // The same keys, ranges and human form as `idm`.
    ASSERT_EQ(registry.params("idm_sumo").size(), registry.params("idm").size());
    for (size_t i = 0; i < registry.params("idm").size(); ++i)
        EXPECT_EQ(registry.params("idm_sumo")[i].name, registry.params("idm")[i].name);
    IdmParams human;
    human.v0_mps = 22.0;
    EXPECT_EQ(registry.human_params("idm_sumo", human), registry.human_params("idm", human));
    config.params = {{"v0_mps", 1e9}};
    EXPECT_THROW(registry.create("idm_sumo", config), ControllerError);
    config.params = {{"tau", 1.0}};
    EXPECT_THROW(registry.create("idm_sumo", config), ControllerError);
}

}  // namespace
}  // namespace l2d
