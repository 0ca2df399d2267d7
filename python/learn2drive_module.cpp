// Python module `learn2drive` (pybind11): the C++ controllers, the safety filter and the LSTM
// model loader, for scripts that drive SUMO through TraCI or any other simulator themselves.
//
//   import learn2drive as l2d
//   av = l2d.Controller("lstm", phi_rad=l2d.parse_angle("pi/4"))          # shipped model
//   fs = l2d.Controller("follower_stopper", params={"r_mps": 4.5})
//   a  = av.step(gap_m, speed_mps, leader_speed_mps, dt_s)                 # [m/s^2]
//   sf = l2d.SafetyFilter();  a = sf.filter(gap_m, speed_mps, leader_speed_mps, a, dt_s)
//   net = l2d.LstmNetwork.load(path); st = l2d.LstmState(); a = net.step(st, gap, v, v_l, phi)
//
// Units as in the C++ headers: gaps [m], speeds [m/s], accelerations [m/s^2], dt [s], angles [rad].
// Controller(name, phi_rad, model_path, params) is ControllerRegistry::create(name, ControllerConfig)
// (controller/registry.h): model_path "" is the shipped model, params the named overrides (unknown
// keys raise). Bad input raises learn2drive.InputError (a learn2drive.Error and a ValueError) with
// the C++ message; other project errors raise learn2drive.Error (a RuntimeError). dt_s is checked
// like run --step-length: [0.001, 10] s. learn2drive.__version__ is the project's version.
#include "common/angle.h"
#include "common/build_info.h"
#include "common/data_path.h"
#include "common/error.h"
#include "common/format.h"
#include "common/version.h"
#include "controller/checks.h"
#include "controller/lstm_controller.h"
#include "controller/lstm_model.h"
#include "controller/registry.h"
#include "controller/safety_filter.h"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace py = pybind11;
using namespace l2d;

namespace {

/// A numeric argument: a float, an int, a NumPy scalar, anything with __float__, but not a bool (a
/// bool is an int to Python, and pybind11 took step(True, ...) as a gap of 1 m: a review of
/// building on the module). TypeError naming the argument otherwise.
double number(const py::object& x, const std::string& name) {
    if (py::isinstance<py::bool_>(x)) throw py::type_error(name + " must be a number, got a bool");
    try {
        return x.cast<double>();
    } catch (const py::cast_error&) {
        // An int beyond a double's range (10**400) is a number, just too large (a break-it review:
        // "must be a number, got int").
        if (py::isinstance<py::int_>(x)) throw InputError(name + " must be finite (got an int too large for a float)");
        throw py::type_error(name + " must be a number, got " + std::string(py::str(py::type::of(x).attr("__name__"))));
    }
}

/// An SVO angle argument [rad]: a number (number()) within the tolerance of [0, pi/2], clamped
/// onto it, as Controller(phi_rad=...) and run --phi take it (a break-it review: 1.5708 was pi/2
/// for Controller, an InputError for LstmNetwork.step, envelope_mps2 and controller).
double angle(const py::object& x, const char* name) { return svo_angle_within_tolerance(number(x, name), name); }

/// A controller's params dict, each value a number() (a bool was taken as 1: a break-it review).
std::map<std::string, double> param_values(const py::dict& params) {
    std::map<std::string, double> out;
    for (const auto& [key, value] : params) {
        if (!py::isinstance<py::str>(key)) throw py::type_error("params: a key must be a str, got " +
                                                                std::string(py::str(py::type::of(key).attr("__name__"))));
        const std::string name = key.cast<std::string>();
        out[name] = number(py::reinterpret_borrow<py::object>(value), "params['" + name + "']");
    }
    return out;
}

/// SafetyFilterParams from numbers (number()), checked as a SafetyFilter checks them (validate):
/// a NaN margin was taken and raised only at SafetyFilter(params) (a break-it review).
SafetyFilterParams filter_params(const py::object& av_decel, const py::object& leader_decel, const py::object& margin,
                                 const py::object& max_decel) {
    SafetyFilterParams p{number(av_decel, "av_decel_mps2"), number(leader_decel, "leader_decel_mps2"), number(margin, "margin_m"),
                         number(max_decel, "max_decel_mps2")};
    validate(p);
    return p;
}

/// The observation of a SafetyFilter.filter call, checked (controller/checks.h; a controller checks its
/// own, car_following.h): a NaN or infinite value raises
/// InputError here instead of coming back as a NaN acceleration or staying in a controller's state.
Observation observation(double gap_m, double speed_mps, double leader_speed_mps) {
    const Observation obs{gap_m, speed_mps, leader_speed_mps};
    require_valid_observation(obs);
    return obs;
}

std::unique_ptr<CarFollowingController> make_controller(const std::string& name, const py::object& phi_rad,
                                                        const std::string& model_path, const py::dict& params) {
    // In range for every controller, as run --phi is (idm accepted phi_rad=99 silently), and within
    // the same tolerance (1.5708 is pi/2).
    ControllerConfig config;
    config.phi_rad = angle(phi_rad, "phi_rad");
    config.model_path = model_path;
    config.params = param_values(params);
    std::unique_ptr<CarFollowingController> controller = ControllerRegistry::instance().create(name, config);
    // As run's note: Controller("idm", phi_rad=pi/2) was silently the controller at phi = 0.
    if (config.phi_rad != 0.0 && !ControllerRegistry::instance().reads_phi(name))
        py::module_::import("warnings").attr("warn")("controller '" + name + "' reads no phi: phi_rad = " +
                                                     format_significant(config.phi_rad, 6) + " has no effect");
    return controller;
}

/// A SafetyFilterParams field as a Python property named `name`: set from a number() (a TypeError
/// names the field: a review found "value must be a number"), the whole checked (validate) before it
/// is kept, so a NaN or negative value raises at once and leaves the settings as they were.
template <double SafetyFilterParams::*Field>
void def_checked_field(py::class_<SafetyFilterParams>& cls, const char* name, const char* doc) {
    const std::string what = std::string("SafetyFilterParams.") + name;
    cls.def_property(
        name, [](const SafetyFilterParams& p) { return p.*Field; },
        [what](SafetyFilterParams& p, const py::object& value) {
            SafetyFilterParams next = p;
            next.*Field = number(value, what);
            validate(next);
            p = next;
        },
        doc);
}

}  // namespace

PYBIND11_MODULE(learn2drive, m) {
    m.doc() = "Learn2Drive controllers, safety filter and LSTM model loader (C++ via pybind11). "
              "Units: m, m/s, m/s^2, s, rad.";

    // Derived first: pybind11 tries translators newest first, so InputError must be registered last.
    static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
    // InputError is both: `except learn2drive.Error` catches every project error, `except ValueError` bad input.
    static py::exception<InputError> input_error(m, "InputError", py::make_tuple(error, py::handle(PyExc_ValueError)));
    error.doc() = "A Learn2Drive error (the C++ l2d::Error); bad input raises its subclass InputError.";
    input_error.doc() = "Bad input (the C++ l2d::InputError): a value out of range, a bad file; also a ValueError.";
    m.attr("__version__") = L2D_VERSION_STRING;
    m.attr("build_git_commit") = build_git_commit();
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            input_error(e.what());
        } catch (const Error& e) {
            error(e.what());
        }
    });

    m.def("controller_names", [] { return ControllerRegistry::instance().names(); },
          "Registered controller names, sorted (those Controller(name) accepts).");
    m.def("controller_summary",
          [](const std::string& name) {
              // An unknown name returned "" (a break-it review), where every other look-up raises.
              ControllerRegistry::instance().params(name);  // throws ControllerError (InputError) for an unknown name
              return ControllerRegistry::instance().summary(name);
          },
          py::arg("name"), "One-line description of a registered controller (raises InputError if unknown).");
    // A review of building on the module: C++ lists a controller's parameters and whether it reads
    // phi; Python could not.
    m.def("controller_params",
          [](const std::string& name) {
              std::vector<py::dict> out;
              for (const ControllerParam& p : ControllerRegistry::instance().params(name)) {
                  py::dict d;
                  d["name"] = p.name;
                  d["default"] = p.default_value;
                  d["min"] = p.lo;
                  d["max"] = p.hi;
                  d["description"] = p.description;
                  out.push_back(std::move(d));
              }
              return out;
          },
          py::arg("name"),
          "The parameters Controller(name, params=...) takes: a dict per parameter with 'name' (its "
          "unit in the suffix, e.g. 'r_mps'), 'default', the plausible range 'min'..'max' it is checked "
          "against, and 'description'. Raises InputError for an unknown name.");
    m.def("controller_reads_phi", [](const std::string& name) { return ControllerRegistry::instance().reads_phi(name); },
          py::arg("name"),
          "Whether the controller's commands depend on phi_rad (only learned SVO controllers; the others "
          "drive the same at every phi). Raises InputError for an unknown name.");
    m.def("parse_angle", &parse_angle, py::arg("text"),
          "Radians from '0.785', 'pi/4', '3*pi/8', ... (the parser of run --phi).");
    m.def("data_path",
          [](const std::string& relative) {
              // A path below the data folder only (a break-it review: "/etc/passwd" and "../" were
              // glued on as given).
              const std::filesystem::path p(relative);
              bool climbs = false;
              for (const auto& part : p) climbs = climbs || part == "..";
              if (relative.empty() || p.is_absolute() || climbs)
                  throw InputError("data_path: '" + relative + "' is not a path below the data folder");
              return data_path(relative);
          },
          py::arg("relative"),
          "Path of a shipped data file, e.g. data_path('lead_profiles/openacc_part22_lead.csv') "
          "(resolution rule: common/data_path.h; $L2D_DATA_DIR overrides). Raises InputError for an "
          "absolute path or one with '..'.");
    m.def("default_lstm_model_path", &default_lstm_model_path, "The shipped LSTM model file.");

    py::class_<CarFollowingController>(m, "Controller",
                                       "A car-following controller from the C++ registry (controller/registry.h).")
        .def(py::init(&make_controller), py::arg("name"), py::arg("phi_rad") = 0.0, py::arg("model_path") = "",
             py::arg("params") = py::dict(),
             "Controller by registry name; phi_rad in [0, pi/2] for learned controllers, model_path '' = "
             "shipped model, params = named overrides such as {'r_mps': 4.5}. Raises InputError.")
        .def(
            "step",
            [](CarFollowingController& c, const py::object& gap_m, const py::object& speed_mps,
               const py::object& leader_speed_mps, const py::object& dt_s) {
                // acceleration_mps2 checks the observation and dt_s itself (car_following.h).
                return c.acceleration_mps2(Observation{number(gap_m, "gap_m"), number(speed_mps, "speed_mps"),
                                                       number(leader_speed_mps, "leader_speed_mps")},
                                           number(dt_s, "dt_s"));
            },
            py::arg("gap_m"), py::arg("speed_mps"), py::arg("leader_speed_mps"), py::arg("dt_s"),
            "Acceleration [m/s^2] for the next tick of dt_s [s] (advances the controller's state). Raises "
            "InputError for an observation that is not finite, a speed beyond +-1000 m/s, or dt_s outside "
            "[0.001, 10] s.")
        .def("reset", &CarFollowingController::reset, "Forget all internal state (as right after construction).")
        .def("leader_changed", &CarFollowingController::leader_changed,
             "Tell the controller the vehicle ahead is now another one (a cut-in, a lane change, the leader "
             "leaving), before the next step, as the bridge does; each controller has its policy (the LSTM "
             "zeroes its memory but keeps its held command). Not the same as reset().")
        .def(
            "check_step",
            [](const CarFollowingController& c, const py::object& dt_arg) {
                const double dt_s = number(dt_arg, "dt_s");
                require_step_length(dt_s, "dt_s");
                c.check_step(dt_s);
            },
            py::arg("dt_s"),
             "Raises InputError if the controller cannot run at ticks of dt_s (the LSTM's rate rule).")
        .def_property_readonly("name", &CarFollowingController::name, "The registry name it was made from.")
        // copy.copy said "cannot pickle" (a break-it review): a controller's state is not copied.
        .def("__copy__", [](const CarFollowingController&) -> void {
            throw py::type_error("a Controller cannot be copied: make a new one with the same arguments");
        })
        .def("__deepcopy__", [](const CarFollowingController&, const py::object&) -> void {
            throw py::type_error("a Controller cannot be copied: make a new one with the same arguments");
        });

    py::class_<SafetyFilterParams> filter_params_class(m, "SafetyFilterParams",
                                                       "The safety filter's settings (controller/safety_filter.h); "
                                                       "checked when set or given.");
    filter_params_class
        // Keywords as SafetyFilter's (a build-on-it review: SafetyFilterParams(av_decel_mps2=5) was a TypeError).
        .def(py::init(&filter_params),
             py::arg("av_decel_mps2") = SafetyFilterParams{}.av_decel_mps2,
             py::arg("leader_decel_mps2") = SafetyFilterParams{}.leader_decel_mps2,
             py::arg("margin_m") = SafetyFilterParams{}.margin_m,
             py::arg("max_decel_mps2") = SafetyFilterParams{}.max_decel_mps2,
             "The settings (defaults as in C++), checked at once. Raises InputError.");
    def_checked_field<&SafetyFilterParams::av_decel_mps2>(filter_params_class, "av_decel_mps2",
                                                          "the AV's assumed braking [m/s^2], > 0");
    def_checked_field<&SafetyFilterParams::leader_decel_mps2>(filter_params_class, "leader_decel_mps2",
                                                              "the leader's assumed braking [m/s^2], > 0");
    def_checked_field<&SafetyFilterParams::margin_m>(filter_params_class, "margin_m", "gap kept at a standstill [m], >= 0");
    def_checked_field<&SafetyFilterParams::max_decel_mps2>(filter_params_class, "max_decel_mps2",
                                                           "hardest braking the filter commands [m/s^2], > 0");

    py::class_<SafetyFilter>(m, "SafetyFilter",
                             "min(a_cmd, a_safe): the bridge's one-tick-ahead stopping-distance filter "
                             "(controller/safety_filter.h).")
        // The params overload first: pybind11 tries them in order, and the numbers' overload takes
        // any object (number() raises TypeError for a SafetyFilterParams).
        .def(py::init([](const SafetyFilterParams& p) {
                 validate(p);
                 return SafetyFilter(p);
             }),
             py::arg("params"), "The filter with these settings. Raises InputError.")
        .def(py::init([](const py::object& av_decel, const py::object& leader_decel, const py::object& margin,
                         const py::object& max_decel) { return SafetyFilter(filter_params(av_decel, leader_decel, margin, max_decel)); }),
             py::arg("av_decel_mps2") = SafetyFilterParams{}.av_decel_mps2,
             py::arg("leader_decel_mps2") = SafetyFilterParams{}.leader_decel_mps2,
             py::arg("margin_m") = SafetyFilterParams{}.margin_m,
             py::arg("max_decel_mps2") = SafetyFilterParams{}.max_decel_mps2,
             "The filter with these settings (see SafetyFilterParams; defaults as in C++). Raises InputError.")
        .def(
            "filter",
            [](SafetyFilter& f, const py::object& gap_m, const py::object& speed_mps, const py::object& leader_speed_mps,
               const py::object& a_cmd_mps2, const py::object& dt_s) {
                const double dt = number(dt_s, "dt_s");
                require_step_length(dt, "dt_s");  // as Controller.step (dt 1e-9 and 1e6 were taken)
                return f.filter_mps2(observation(number(gap_m, "gap_m"), number(speed_mps, "speed_mps"),
                                                 number(leader_speed_mps, "leader_speed_mps")),
                                     number(a_cmd_mps2, "a_cmd_mps2"), dt);
            },
            py::arg("gap_m"), py::arg("speed_mps"), py::arg("leader_speed_mps"), py::arg("a_cmd_mps2"),
            py::arg("dt_s"),
            "The filtered acceleration [m/s^2], never above a_cmd_mps2 (a NaN or infinite command is taken as 0 "
            "first and counts as an intervention). Raises InputError.")
        .def_property_readonly("interventions", &SafetyFilter::interventions,
                               "Ticks since construction or reset() where the command was lowered.")
        .def_property_readonly("last_intervened", &SafetyFilter::last_intervened,
                               "Whether the last filter() call lowered the command.")
        // A copy: a live reference let a script set NaN or a negative margin past validate(), and
        // the filter then passed any command through.
        .def_property_readonly(
            "params", [](const SafetyFilter& f) { return f.params(); },
            "A copy of the settings (changing it changes nothing; make a new SafetyFilter).")
        .def("reset", &SafetyFilter::reset, "Zero the intervention count and forget the last call.");

    py::class_<LstmState>(m, "LstmState", "The LSTM's hidden and cell vectors (zero at construction).")
        .def(py::init<>(), "Zero hidden and cell vectors.")
        .def("reset", &LstmState::reset, "Set both vectors to zero again.");

    py::class_<LstmNetwork, std::shared_ptr<LstmNetwork>>(m, "LstmNetwork",
                                                          "A loaded .l2dm model (controller/lstm_model.h).")
        .def_static(
            "load", [](const std::string& path) { return std::make_shared<LstmNetwork>(LstmNetwork::load(path)); },
            py::arg("path"), "Reads and checks a model file (InputError names the problem).")
        .def(
            "step",
            [](const LstmNetwork& n, LstmState& state, const py::object& gap_m, const py::object& speed_mps,
               const py::object& leader_speed_mps, const py::object& phi_rad) {
                const double phi = angle(phi_rad, "phi_rad");
                return n.step(observation(number(gap_m, "gap_m"), number(speed_mps, "speed_mps"),
                                          number(leader_speed_mps, "leader_speed_mps")),
                              phi, state);
            },
            py::arg("state"), py::arg("gap_m"), py::arg("speed_mps"), py::arg("leader_speed_mps"), py::arg("phi_rad"),
            "One network step at the model's own dt_s: advances state, returns the acceleration [m/s^2].")
        .def_property_readonly("dt_s", &LstmNetwork::dt_s, "The step the model was trained at [s].")
        .def_property_readonly("kernel_instruction_set", &LstmNetwork::kernel_instruction_set,
                               "The LSTM step kernel in use on this CPU: 'x86-64-v4' (AVX-512) or 'baseline'.")
        .def(
            "envelope_mps2",
            [](const LstmNetwork& n, const py::object& phi_arg) {
                const double phi_rad = angle(phi_arg, "phi_rad");
                return py::make_tuple(n.envelope().lower_mps2(phi_rad), n.envelope().upper_mps2(phi_rad));
            },
            py::arg("phi_rad"), "(lowest, highest) acceleration the network can command at phi [m/s^2].")
        .def(
            "controller",
            [](std::shared_ptr<LstmNetwork> n, const py::object& phi_rad) -> std::unique_ptr<CarFollowingController> {
                return std::make_unique<LstmController>(std::move(n), angle(phi_rad, "phi_rad"));
            },
            py::arg("phi_rad"),
            "An lstm Controller on this already-loaded network (the engine-rate rule of lstm_controller.h).");
}
