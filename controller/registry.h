// Name-to-factory registry of car-following controllers (the project's Registry template,
// common/registry.h).
//
// Each implementation registers itself from its own .cpp file with L2D_REGISTER_CONTROLLER, so
// adding a controller is a one-file change. The controller library is built as a shared library
// so that those static registrations are always linked in. Each entry carries its parameters
// (ControllerParam: key with the unit in its name, default, meaning), written once as a
// ParamTable that both reads a config and lists them (`learn2drive run --list-controllers`).
#pragma once

#include "../common/error.h"
#include "../common/registry.h"
#include "car_following.h"
#include "idm.h"

#include <functional>
#include <map>
#include <memory>
#include <optional>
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

/// One tunable parameter of a registered controller: its key in ControllerConfig::params (the unit
/// in the name: r_mps, s0_m, k_gap_ps2), its default, its plausible range [lo, hi] (in the key's
/// unit; a value outside it is refused before anything runs) and what it sets.
struct ControllerParam {
    std::string name;
    double default_value = 0.0;
    std::string description;
    double lo = 0.0;
    double hi = 0.0;
};

/// Throws ControllerError("<context><name> = <value> is outside the plausible range [lo, hi]")
/// unless lo <= value <= hi (NaN fails too). `context` is "" or ends in ": ".
void check_plausible_range(double value, double lo, double hi, const std::string& name,
                           const std::string& context);

/// The parameters of a controller whose settings are the double fields of a struct P (IdmParams,
/// ...): each key, the field it sets, its plausible range [lo, hi] and its meaning. read() fills a
/// P from a config (defaults: P{}) through a ParamReader (unknown keys throw) and checks every
/// field against its range (check_ranges); describe() lists them with P{}'s defaults and the
/// ranges, so the list, the checks and what the controller reads cannot drift apart. The ranges
/// bound magnitudes only (a value far outside what any vehicle does: v0 = 1e308 m/s, b = 1e-300
/// m/s^2); the controllers' own validate() still checks signs and orderings.
template <class P>
struct ParamTable {
    struct Field {
        const char* name;
        double P::*member;
        double lo;
        double hi;
        const char* description;
    };
    std::vector<Field> fields;

    P read(const ControllerConfig& config, const std::string& controller_name) const {
        ParamReader in(config, controller_name);
        P p;
        for (const Field& f : fields) p.*f.member = in.get(f.name, p.*f.member);
        in.reject_unknown();
        check_ranges(p, "controller '" + controller_name + "': ");
        return p;
    }
    /// Throws ControllerError for the first field outside its range (message as
    /// check_plausible_range, prefixed by `context`).
    void check_ranges(const P& p, const std::string& context) const {
        for (const Field& f : fields) check_plausible_range(p.*f.member, f.lo, f.hi, f.name, context);
    }
    std::vector<ControllerParam> describe() const {
        const P defaults{};
        std::vector<ControllerParam> out;
        for (const Field& f : fields) out.push_back({f.name, defaults.*f.member, f.description, f.lo, f.hi});
        return out;
    }
};

/// The IdmParams fields as controller parameters, with validate_plausible's ranges: the table of
/// both IDM controllers, `idm` (controller/idm.h) and `idm_sumo` (controller/idm_sumo.h).
const ParamTable<IdmParams>& idm_param_table();

/// The params (ControllerConfig::params) that make a controller drive as the human `IdmParams`.
using HumanParams = std::function<std::map<std::string, double>(const IdmParams&)>;

/// A registry entry's factory: makes the controller from a config, and lists its parameters.
struct ControllerFactory {
    std::function<std::unique_ptr<CarFollowingController>(const ControllerConfig&)> make;
    std::vector<ControllerParam> params;
    /// Set for a controller that can drive as a given human (the `idm` controller: the human-IDM
    /// AV, bridge/run.h); empty for the others.
    HumanParams human_params;
    /// True for a learned controller that reads ControllerConfig::model_path (`lstm`); a config
    /// with a model_path for any other controller is refused (ControllerRegistry::create), since
    /// the file would be silently ignored.
    bool reads_model_file = false;
    /// True for a controller whose commands depend on ControllerConfig::phi_rad (`lstm`). Runs of a
    /// controller that reads no phi are the same run at every phi: `run` says so for a phi other
    /// than 0, and `sweep` runs such grid points once (tools/sweep/README.md). A controller that
    /// reads phi must set it, or sweeps will share its runs across phi values
    /// (tests/controller/registry_test.cpp checks every controller that does not).
    bool reads_phi = false;
    std::unique_ptr<CarFollowingController> operator()(const ControllerConfig& config) const { return make(config); }
};

/// create(name, config) throws ControllerError("unknown controller 'x' (known: a b c)"), and
/// ControllerError("controller 'idm' reads no model file (...)") for a config.model_path given to a
/// controller that does not read one.
class ControllerRegistry : public Registry<ControllerFactory, ControllerError> {
public:
    static ControllerRegistry& instance();
    std::unique_ptr<CarFollowingController> create(const std::string& name, const ControllerConfig& config) const;
    /// Whether `name` reads a model file (ControllerFactory::reads_model_file; throws
    /// ControllerError for an unknown name).
    bool reads_model_file(const std::string& name) const { return at(name).factory.reads_model_file; }
    /// Whether `name`'s commands depend on phi (ControllerFactory::reads_phi; throws ControllerError
    /// for an unknown name).
    bool reads_phi(const std::string& name) const { return at(name).factory.reads_phi; }
    /// "controller 'idm' reads no model file (only lstm reads one)": the message create() throws.
    std::string no_model_file_message(const std::string& name) const;
    /// The controllers for which `flag` (&ControllerFactory::reads_model_file, ::reads_phi) is set,
    /// as "a, b" in name order ("" for none): the "only ... reads it" of messages.
    std::string names_with(bool ControllerFactory::*flag) const;
    /// The parameters of `name` (throws ControllerError for an unknown name).
    const std::vector<ControllerParam>& params(const std::string& name) const { return at(name).factory.params; }
    /// The params that make `name` drive as `human`, or nullopt when `name` has no human form
    /// (throws ControllerError for an unknown name).
    std::optional<std::map<std::string, double>> human_params(const std::string& name, const IdmParams& human) const {
        const HumanParams& f = at(name).factory.human_params;
        if (!f) return std::nullopt;
        return f(human);
    }
    /// Every controller, its summary and its parameters with their defaults and plausible ranges,
    /// one per line ("    r_mps = 4  [0, 70]  desired speed r ..."): the text of
    /// `learn2drive run --list-controllers`.
    std::string describe() const;

private:
    ControllerRegistry() : Registry("controller") {}
};

namespace detail {
struct ControllerRegistrar {
    ControllerRegistrar(const std::string& name, const std::string& summary,
                        std::function<std::unique_ptr<CarFollowingController>(const ControllerConfig&)> make,
                        std::vector<ControllerParam> params, HumanParams human_params = {},
                        bool reads_model_file = false, bool reads_phi = false) {
        ControllerRegistry::instance().add(
            name, summary,
            ControllerFactory{std::move(make), std::move(params), std::move(human_params), reads_model_file,
                              reads_phi});
    }
};
}  // namespace detail

}  // namespace l2d

#define L2D_CONCAT_INNER(a, b) a##b
#define L2D_CONCAT(a, b) L2D_CONCAT_INNER(a, b)
/// Register a controller factory under `name` (a string literal) from a .cpp file, with its
/// parameters (a std::vector<ControllerParam>, e.g. a ParamTable's describe()) and, optionally,
/// its HumanParams (ControllerFactory::human_params), whether it reads a model file
/// (ControllerFactory::reads_model_file) and whether it reads phi (ControllerFactory::reads_phi).
/// The parameters are required: a controller without any passes `{}` (three arguments alone fail
/// to compile with "expected primary-expression before ')'").
#define L2D_REGISTER_CONTROLLER(name, summary, factory, ...)                                \
    static const ::l2d::detail::ControllerRegistrar L2D_CONCAT(l2d_controller_registrar_, \
                                                               __LINE__)(name, summary, factory, __VA_ARGS__)
