// The four reference controllers register themselves by name and read their params strictly.
#include "controller/registry.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>

namespace l2d {
namespace {

ControllerConfig with_params(std::map<std::string, double> params) {
    ControllerConfig config;
    config.params = std::move(params);
    return config;
}

std::string error_of(const std::string& name, const ControllerConfig& config) {
    try {
        ControllerRegistry::instance().create(name, config);
    } catch (const ControllerError& e) {
        return e.what();
    }
    return "no error";
}

TEST(Registry, AllReferenceControllersAreRegistered) {
    const auto& registry = ControllerRegistry::instance();
    for (const char* name : {"idm", "follower_stopper", "pi_saturation", "linear_acc"}) {
        EXPECT_TRUE(registry.contains(name)) << name;
        EXPECT_FALSE(registry.summary(name).empty()) << name;
        const auto controller = registry.create(name, {});
        ASSERT_NE(controller, nullptr) << name;
        EXPECT_EQ(controller->name(), name);
    }
}

TEST(Registry, ParamsOverrideDefaults) {
    // idm with v0 = 10, free road at v = 5: a = 1 - (5/10)^4 = 1 - 0.0625 = 0.9375
    // (defaults would give 1 - (5/30)^4 = 0.999228).
    const auto idm = ControllerRegistry::instance().create("idm", with_params({{"v0_mps", 10.0}}));
    EXPECT_NEAR(idm->acceleration_mps2(Observation{1e6, 5.0, 5.0}, 0.1), 0.9375, 1e-9);
}

TEST(Registry, UnknownNameListsKnownNames) {
    const std::string message = error_of("idn", {});
    EXPECT_NE(message.find("'idn'"), std::string::npos) << message;
    for (const char* name : {"idm", "follower_stopper", "pi_saturation", "linear_acc"}) {
        EXPECT_NE(message.find(name), std::string::npos) << message;
    }
}

TEST(Registry, UnknownParamKeyIsRejected) {
    const std::string message = error_of("idm", with_params({{"v0", 10.0}}));
    EXPECT_NE(message.find("unknown parameter 'v0'"), std::string::npos) << message;
    EXPECT_NE(message.find("v0_mps"), std::string::npos) << message;  // lists the known keys
    for (const char* name : {"follower_stopper", "pi_saturation", "linear_acc"}) {
        EXPECT_NE(error_of(name, with_params({{"typo_key", 1.0}})).find("'typo_key'"),
                  std::string::npos)
            << name;
    }
}

TEST(Registry, InvalidParamValueIsRejected) {
    EXPECT_NE(error_of("idm", with_params({{"b_mps2", -1.0}})).find("b_mps2"), std::string::npos);
    EXPECT_NE(error_of("linear_acc", with_params({{"k_gap_ps2", 0.0}})).find("k_gap_ps2"),
              std::string::npos);
}

}  // namespace
}  // namespace l2d
