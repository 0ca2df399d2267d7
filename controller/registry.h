// Name-to-factory registry of car-following controllers (the project's Registry template,
// common/registry.h).
//
// Each implementation registers itself from its own .cpp file with L2D_REGISTER_CONTROLLER, so
// adding a controller is a one-file change. The controller library is built as a shared library
// so that those static registrations are always linked in.
#pragma once

#include "common/error.h"
#include "common/registry.h"
#include "controller/car_following.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace l2d {

/// Everything a factory may need. Unset numeric parameters keep each controller's defaults.
struct ControllerConfig {
    double phi_rad = 0.0;                     ///< social value orientation angle [rad], in [0, pi/2]
    std::string model_path;                   ///< model file for learned controllers ("" = default)
    std::map<std::string, double> params;     ///< named overrides, e.g. {"v0_mps", 30.0}
};

/// Thrown for an unknown controller name or an invalid parameter (message names the problem):
/// bad input, exit code 2.
class ControllerError : public InputError {
public:
    using InputError::InputError;
};

/// Reads one controller's ControllerConfig::params. get() returns the override or the default and
/// records the key as known; reject_unknown() then throws for any key no get() asked for, so a
/// misspelt key fails loudly instead of silently leaving the default in place.
class ParamReader {
public:
    ParamReader(const ControllerConfig& config, std::string controller_name);
    double get(const std::string& key, double default_value);
    /// Throws ControllerError("controller 'x': unknown parameter 'k' (known: a b c)").
    void reject_unknown() const;

private:
    const std::map<std::string, double>& params_;
    std::string controller_name_;
    std::vector<std::string> known_;
};

using ControllerFactory =
    std::function<std::unique_ptr<CarFollowingController>(const ControllerConfig&)>;

/// create(name, config) throws ControllerError("unknown controller 'x' (known: a b c)").
class ControllerRegistry : public Registry<ControllerFactory, ControllerError> {
public:
    static ControllerRegistry& instance();
    std::unique_ptr<CarFollowingController> create(const std::string& name, const ControllerConfig& config) const {
        return Registry::create(name, config);
    }

private:
    ControllerRegistry() : Registry("controller") {}
};

namespace detail {
struct ControllerRegistrar {
    ControllerRegistrar(const std::string& name, const std::string& summary, ControllerFactory f) {
        ControllerRegistry::instance().add(name, summary, std::move(f));
    }
};
}  // namespace detail

}  // namespace l2d

#define L2D_CONCAT_INNER(a, b) a##b
#define L2D_CONCAT(a, b) L2D_CONCAT_INNER(a, b)
/// Register a controller factory under `name` (a string literal) from a .cpp file.
#define L2D_REGISTER_CONTROLLER(name, summary, factory)                                     \
    static const ::l2d::detail::ControllerRegistrar L2D_CONCAT(l2d_controller_registrar_, \
                                                               __LINE__)(name, summary, factory)
