// Option values as text: for run manifests, and for the defaults printed by --help.
#pragma once

#include "bridge/engine.h"  // kMaxSeed
#include "bridge/scenario.h"  // kMaxDuration_s, kMaxVehicles, check_at_most
#include "common/error.h"
#include "common/format.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace l2d::cli {

/// Every option in `vm` (given or defaulted) rendered as text; lists are comma-joined.
std::map<std::string, std::string> options_as_text(const boost::program_options::variables_map& vm);

/// po::value(store)->default_value(def) whose --help shows the default as written: a floating-point
/// default by format_number, the shortest text that reads back as it ("0.9"; Boost's own
/// lexical_cast prints 17 digits, "0.90000000000000002"); other types as Boost prints them. Every
/// command's defaulted options use it (a test reads each command's --help).
template <class T>
boost::program_options::typed_value<T>* value_with_default(T* store, const T& def) {
    if constexpr (std::is_floating_point_v<T>)
        return boost::program_options::value(store)->default_value(def, format_number(static_cast<double>(def)));
    else
        return boost::program_options::value(store)->default_value(def);
}

/// A comma-separated option value ("1,2,3") as a list of T; throws InputError("--<option>: '<item>'
/// is not valid") for an item that does not read as a whole T (an empty item, e.g. of a trailing
/// comma, included; for an unsigned T also a negative number, which a stream would wrap around to
/// 2^64 - 1), "--<option>: '<item>' is listed twice" for a value given twice (a break-it review:
/// --seeds 1,1 ran the same run twice and called its spread over "2 seeds" 0), or "--<option>:
/// empty list".
template <class T>
std::vector<T> parse_list(const std::string& text, const std::string& option) {
    std::vector<T> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        std::istringstream is(item);
        T value{};
        bool ok = (is >> value) && is.eof();
        if constexpr (std::is_unsigned_v<T>) ok = ok && item.find('-') == std::string::npos;
        if (!ok) throw InputError("--" + option + ": '" + item + "' is not valid");
        if (std::find(out.begin(), out.end(), value) != out.end())
            throw InputError("--" + option + ": '" + item + "' is listed twice");
        out.push_back(value);
    }
    if (!text.empty() && text.back() == ',') throw InputError("--" + option + ": '' is not valid (a trailing comma)");
    if (out.empty()) throw InputError("--" + option + ": empty list");
    return out;
}

/// Throws InputError("--<option>: must be an integer in [0, 2147483647]") above kMaxSeed (a negative
/// seed given to an unsigned option arrives wrapped around, far above it).
inline void check_seed(unsigned long long seed, const std::string& option = "--seed") {
    if (seed > kMaxSeed) throw InputError(option + ": must be an integer in [0, " + std::to_string(kMaxSeed) + "]");
}

/// --progress of the commands that run many points (sweep, reproduce, platoon-benchmark): whether
/// to draw a bar (auto: when stderr is a terminal); throws InputError for any other word.
inline bool progress_bar(const std::string& mode, bool stderr_is_terminal) {
    if (mode != "auto" && mode != "bar" && mode != "lines")
        throw InputError("--progress: expected auto, bar or lines, got '" + mode + "'");
    return mode == "bar" || (mode == "auto" && stderr_is_terminal);
}

/// The data-window options --t0 and --t1 [s, data clock] of data lead-profile and calibrate, when
/// given: finite, and --t1 after --t0. Throws InputError naming the option (a NaN was taken as "not
/// given", and a window with t1 <= t0 was reported as a vehicle without data).
inline void check_time_window(const boost::program_options::variables_map& vm) {
    for (const char* option : {"t0", "t1"})
        if (vm.count(option) && !std::isfinite(vm[option].as<double>()))
            throw InputError(std::string("--") + option + ": " + format_number(vm[option].as<double>()) +
                             " is not a finite time [s]");
    if (vm.count("t0") && vm.count("t1") && !(vm["t1"].as<double>() > vm["t0"].as<double>()))
        throw InputError("--t1: " + format_number(vm["t1"].as<double>()) + " s is not after --t0 " +
                         format_number(vm["t0"].as<double>()) + " s");
}

// run's limits (kMaxDuration_s, kMaxRingLength_m, kMaxVehicles) and check_at_most are the
// library's (bridge/scenario.h): the commands that pass values on to runs (reproduce, sweep, the
// benchmarks) check them up front with the same numbers.
inline constexpr double kMaxWorkers = 1024;  ///< worker processes of sweep, reproduce, platoon-benchmark

}  // namespace l2d::cli
