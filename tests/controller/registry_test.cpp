// The four reference controllers register themselves by name and read their params strictly.
#include "controller/registry.h"

#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "controller/follower_stopper.h"
#include "controller/idm.h"
#include "controller/linear_acc.h"
#include "controller/pi_saturation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

// A user's controller whose factory returns an empty pointer: InternalError naming it (a break-it
// review: l2d::run segfaulted on both engines). A registry of its own (the process's table is the
// shipped controllers', which other tests go through); ControllerRegistry::create calls this.
TEST(Registry, AFactoryThatReturnsNothingIsAnInternalErrorNamingIt) {
    Registry<std::function<std::unique_ptr<CarFollowingController>()>, ControllerError> registry("controller");
    registry.add("nothing", "makes nothing", [] { return std::unique_ptr<CarFollowingController>(); });
    registry.add("idm", "makes one", [] { return ControllerRegistry::instance().create("idm", ControllerConfig{}); });
    EXPECT_NE(registry.create("idm"), nullptr);
    try {
        registry.create("nothing");
        FAIL() << "no error";
    } catch (const InternalError& e) {
        EXPECT_NE(std::string(e.what()).find("controller 'nothing': its factory returned nothing"), std::string::npos) << e.what();
    }
}

TEST(Registry, AModelFileIsRefusedForEveryControllerThatReadsNone) {
    auto& registry = ControllerRegistry::instance();
    ControllerConfig config;
    config.model_path = "/nonexistent/m.l2dm";
    ASSERT_TRUE(registry.reads_model_file("lstm"));
    for (const std::string& name : registry.names()) {
        if (registry.reads_model_file(name)) continue;
        try {
            registry.create(name, config);
            ADD_FAILURE() << name << " accepted a model file it does not read";
        } catch (const ControllerError& e) {
            EXPECT_EQ(std::string(e.what()), "controller '" + name + "' reads no model file (only lstm reads one)");
        }
        EXPECT_NO_THROW(registry.create(name, ControllerConfig{})) << name;
    }
}

/// Commands of `name` at `phi_rad` over a stop-and-go approach (leader oscillating 5-25 m/s).
std::vector<double> commands_at(const std::string& name, double phi_rad) {
    ControllerConfig config;
    config.phi_rad = phi_rad;
    auto c = ControllerRegistry::instance().create(name, config);
    std::vector<double> out;
    double gap_m = 30, v_mps = 15, v_lead_mps = 15;
    const double dt_s = 0.1;
    for (int k = 0; k < 600; ++k) {
        v_lead_mps = 15 + 10 * std::sin(0.05 * k);
        const double a = c->acceleration_mps2(Observation{gap_m, v_mps, v_lead_mps}, dt_s);
        out.push_back(a);
        v_mps = std::max(0.0, v_mps + a * dt_s);
        gap_m += (v_lead_mps - v_mps) * dt_s;
    }
    return out;
}

// sweep runs the grid points of a controller that reads no phi once for every phi value
// (ControllerFactory::reads_phi): a controller whose commands depend on phi must say it does.
TEST(Registry, EveryControllerThatSaysItReadsNoPhiCommandsTheSameAtEveryPhi) {
    auto& registry = ControllerRegistry::instance();
    ASSERT_TRUE(registry.reads_phi("lstm"));
    EXPECT_NE(commands_at("lstm", 0.0), commands_at("lstm", 1.5707963267948966));  // the check can tell
    for (const std::string& name : registry.names()) {
        if (registry.reads_phi(name)) continue;
        EXPECT_EQ(commands_at(name, 0.0), commands_at(name, 1.5707963267948966)) << name;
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

/// The keys a controller accepts, from its unknown-parameter message "(known: a b c)", or
/// "(it takes no parameters)".
std::vector<std::string> accepted_keys(const std::string& name) {
    const std::string message = error_of(name, with_params({{"no_such_key_zz", 1.0}}));
    if (message.find("(it takes no parameters)") != std::string::npos) return {};
    const auto open = message.find("(known:");
    if (open == std::string::npos) return {"<no list in: " + message + ">"};
    std::istringstream in(message.substr(open + 7, message.rfind(')') - open - 7));
    std::vector<std::string> keys;
    for (std::string k; in >> k;) keys.push_back(k);
    return keys;
}

TEST(RegistryParams, ListedParamsAreTheAcceptedKeys) {
    const auto& registry = ControllerRegistry::instance();
    for (const char* name : {"idm", "follower_stopper", "pi_saturation", "linear_acc", "lstm"}) {
        std::vector<std::string> listed;
        for (const auto& p : registry.params(name)) {
            listed.push_back(p.name);
            EXPECT_FALSE(p.description.empty()) << name << " " << p.name;
        }
        EXPECT_EQ(listed, accepted_keys(name)) << name;
        if (std::string(name) != "lstm") {
            EXPECT_GE(listed.size(), 6u) << name;
        }
    }
}

TEST(RegistryParams, ListedDefaultsAreTheHeadersDefaults) {
    const auto& registry = ControllerRegistry::instance();
    auto listed = [&](const std::string& controller, const std::string& key) {
        for (const auto& p : registry.params(controller))
            if (p.name == key) return p.default_value;
        ADD_FAILURE() << controller << " lists no " << key;
        return -1e300;
    };
    EXPECT_EQ(listed("idm", "v0_mps"), IdmParams{}.v0_mps);
    EXPECT_EQ(listed("idm", "delta"), IdmParams{}.delta);
    EXPECT_EQ(listed("follower_stopper", "r_mps"), FollowerStopperParams{}.r_mps);
    EXPECT_EQ(listed("follower_stopper", "r_window_s"), FollowerStopperParams{}.r_window_s);
    EXPECT_EQ(listed("pi_saturation", "window_s"), PiSaturationParams{}.window_s);
    EXPECT_EQ(listed("linear_acc", "k_gap_ps2"), LinearAccParams{}.k_gap_ps2);
}

TEST(RegistryParams, ListedDefaultsGiveTheDefaultController) {
    // Setting every listed parameter to its listed default changes nothing, over a drive with
    // closing, opening, stopped and free-road states (the stateful ones see the same sequence).
    const auto& registry = ControllerRegistry::instance();
    const std::vector<Observation> drive = {{30, 10, 8}, {12, 10, 12}, {5, 3, 0}, {4, 0, 0}, {200, 20, 25}, {60, 25, 24}};
    for (const char* name : {"idm", "follower_stopper", "pi_saturation", "linear_acc"}) {
        std::map<std::string, double> defaults;
        for (const auto& p : registry.params(name)) defaults[p.name] = p.default_value;
        const auto plain = registry.create(name, {});
        const auto explicit_defaults = registry.create(name, with_params(defaults));
        for (int round = 0; round < 20; ++round)
            for (const auto& obs : drive)
                ASSERT_EQ(plain->acceleration_mps2(obs, 0.1), explicit_defaults->acceleration_mps2(obs, 0.1)) << name;
    }
}

TEST(RegistryParams, DescribeListsEveryControllerWithDefaultsAsWritten) {
    const std::string text = ControllerRegistry::instance().describe();
    for (const char* line : {"idm  Intelligent Driver Model", "    v0_mps = 30  [0, 70]  desired free-road speed v0 [m/s]",
                             "    r_mps = 4  [0, 70]  desired speed r [m/s]",
                             "    k_gap_ps2 = 0.23  [0, 10]  gain on the spacing error [1/s^2]",
                             "    dx0_2_m = 5.25  ", "    window_s = 38  "})
        EXPECT_NE(text.find(line), std::string::npos) << "missing '" << line << "' in\n" << text;
    EXPECT_EQ(text.find("0.2300000"), std::string::npos) << text;
}

// Issue 13 point 2: every --controller-param value has a plausible range, listed with it and checked
// before the controller exists (before: only signs were checked, v0_mps = 1e308 ran with exit 0).
TEST(RegistryParams, EveryParameterHasARangeHoldingItsDefaultAndValuesOutsideAreRefused) {
    const auto& registry = ControllerRegistry::instance();
    for (const char* name : {"idm", "follower_stopper", "pi_saturation", "linear_acc"}) {
        for (const auto& p : registry.params(name)) {
            EXPECT_LT(p.lo, p.hi) << name << " " << p.name;
            EXPECT_GE(p.default_value, p.lo) << name << " " << p.name;
            EXPECT_LE(p.default_value, p.hi) << name << " " << p.name;
            const std::string prefix = std::string("controller '") + name + "': " + p.name + " = ";
            for (double bad : {p.hi * 2.0 + 1.0, p.lo - 1.0 - std::abs(p.lo), 1e308, -1e308,
                               std::numeric_limits<double>::quiet_NaN()}) {
                const std::string message = error_of(name, with_params({{p.name, bad}}));
                EXPECT_EQ(message.rfind(prefix, 0), 0u) << name << " " << p.name << "=" << bad << ": " << message;
                EXPECT_NE(message.find("is outside the plausible range ["), std::string::npos) << message;
            }
        }
    }
    EXPECT_EQ(error_of("idm", with_params({{"v0_mps", 1e308}})),
              "controller 'idm': v0_mps = 1e+308 is outside the plausible range [0, 70]");
    // The range's edges themselves are accepted (the controller's own sign checks aside).
    EXPECT_NO_THROW(registry.create("idm", with_params({{"v0_mps", 70.0}, {"delta", 1.0}})));
}

// A break-it review of the installed package: the C++ controllers took what the Python module
// refuses. A NaN gap came back as a NaN acceleration, dt = -1 was taken, FollowerStopper's window
// at dt = 1e-9 s threw std::bad_alloc, and the IDM's own speed of -1 m/s gave NaN. Every
// registered controller now checks each step's input (CarFollowingController::acceleration_mps2).
TEST(Registry, EveryControllerRefusesABadObservationOrStepLengthWithAControllerError) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const std::string& name : ControllerRegistry::instance().names()) {
        ControllerConfig config;
        if (name == "follower_stopper") config.params = {{"r_window_s", 30.0}};
        const auto c = ControllerRegistry::instance().create(name, config);
        const Observation ok{20.0, 10.0, 10.0};
        EXPECT_TRUE(std::isfinite(c->acceleration_mps2(ok, 0.1))) << name;
        for (const Observation bad : {Observation{nan, 10.0, 10.0}, Observation{20.0, nan, 10.0}, Observation{20.0, 10.0, 2000.0}})
            EXPECT_THROW(c->acceleration_mps2(bad, 0.1), ControllerError) << name;
        for (const double dt_s : {-1.0, 0.0, nan, 1e-9, 20.0}) EXPECT_THROW(c->acceleration_mps2(ok, dt_s), ControllerError) << name << " " << dt_s;
        EXPECT_TRUE(std::isfinite(c->acceleration_mps2(Observation{20.0, -1.0, 9.0}, 0.1))) << name << ": a speed a little below 0 (sensor noise)";
    }
}

}  // namespace
}  // namespace l2d
