// `learn2drive run`: one co-simulation of a scenario with AVs, a generated one (platoon, ring,
// freeway, ring2) or the user's own SUMO configuration (--sumocfg). This file only turns options
// into a RunSpec; bridge/run.h assembles and runs it and lists the outputs in --out DIR, which
// appear together when the run is complete.
// Exit codes: 0 ok, 2 bad input (one line on stderr naming the file/option), 3 collisions
// (outputs written), 1 internal error.
#include "bridge/lead_profile.h"
#include "bridge/run.h"
#include "bridge/scenario.h"
#include "bridge/sumocfg.h"
#include "controller/lstm_controller.h"
#include "controller/checks.h"
#include "controller/registry.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/controller_params.h"
#include "tools/learn2drive/options_text.h"
#include "tools/learn2drive/run_check.h"
#include "common/angle.h"
#include "common/atomic_file.h"
#include "common/data_path.h"
#include "common/error.h"
#include "common/format.h"
#include "common/process.h"
#include "common/input_file.h"
#include "common/output_path.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace l2d::cli {
namespace {

// The OpenACC ZalaZONE part 22 lead (data vehicle 2, whole file; data/lead_profiles/README.md).
const std::string kDefaultLeadProfile = data_path("lead_profiles/openacc_part22_lead.csv");

struct RunOptions {
    std::string scenario, controller, lead_profile, idm_params, engine, out, fcd_output, model, av;
    std::string phi_text, sumo_binary, sumocfg, av_type, av_ids;
    std::vector<std::string> controller_params, sumo_args, replay, sumo_outputs;
    int vehicles = 0, lanes = 0, av_speed_mode = -1, av_lane_change_mode = 1621;
    double ring_length_m = 0, duration_s = 0, sensor_noise = 0, step_length_s = 1.0 / 30.0, initial_gap_m = 0;
    double perturbation_m = 0, av_start_s = 0, timespace_every_s = 0, penetration = 0, demand_vph = 0;
    double metrics_from_s = 0;
    std::string timeseries_dt = "0";
    unsigned long long seed = 0;
    bool no_safety_filter = false, gui = false, no_timeseries = false, platoon_metrics = false, fcd = false;
    bool save_sumocfg = false;
};

po::options_description run_options(RunOptions& o) {
    po::options_description desc("learn2drive run options");
    // clang-format off
    desc.add_options()
        ("help,h", "show this help")
        ("config", po::value<std::string>(), "read options from FILE (lines 'name = value'); the command line wins (for a repeatable option item by item: the same parameter name, replay position, output or SUMO option)")
        ("scenario", po::value(&o.scenario)->default_value("platoon"), "scenario: platoon | ring (single lane, both engines) | freeway | ring2 (SUMO roads with lane changes)")
        ("sumocfg", po::value(&o.sumocfg), "run this SUMO configuration unchanged (its network, routes, flows, vTypes, additional files; an AV's commanded speed is capped at its vType's maxSpeed and the lane limit x speedFactor); pick AVs with --av-type, --av-ids or --penetration")
        ("av-type", po::value(&o.av_type), "SUMO roads: every vehicle of this vType is an AV (with --penetration: that share of them)")
        ("av-ids", po::value(&o.av_ids), "SUMO roads: these vehicle ids (comma separated) are AVs")
        ("penetration", po::value(&o.penetration)->default_value(0.0, "0"), "SUMO roads: share in [0, 1] of the departing vehicles that are AVs (a seeded draw per vehicle id among the lane-keeping motor vehicles, vClass passenger, private, taxi, bus, coach, delivery, truck, trailer, evehicle, hov, custom1 or custom2; never emergency, authority, army or vip vehicles, two-wheelers (bicycle, moped, motorcycle), rail, tram, ship or pedestrian; of --av-type's vehicles, any vClass, when given)")
        ("lanes", po::value(&o.lanes)->default_value(0), "freeway: mainline lanes (0 = 3); ring2: lanes, 2 to 4 (0 = 2)")
        ("demand", po::value(&o.demand_vph)->default_value(0.0, "0"), "freeway: mainline demand [veh/h] (0 = 5000)")
        ("av-speed-mode", po::value(&o.av_speed_mode)->default_value(-1), "SUMO speedMode of commanded vehicles (-1 = 32 on the single lane, 24 on SUMO roads: right of way and red lights kept, car following the controller's)")
        ("av-lane-change-mode", po::value(&o.av_lane_change_mode)->default_value(1621), "SUMO laneChangeMode of AVs on SUMO roads (1621 = SUMO's own lane changing; 0 = none)")
        ("vehicles", po::value(&o.vehicles)->default_value(0), "number of vehicles, lead and AVs included (0 = scenario default: platoon 5, ring 22)")
        ("ring-length", po::value(&o.ring_length_m)->default_value(0.0), "ring circumference [m] (0 = 260 m)")
        ("av", po::value(&o.av), "AV positions, 1-based from the front, comma separated, or 'none' (default: platoon 2, ring 1)")
        ("controller", po::value(&o.controller)->default_value(""), "AV controller (see --list-controllers; default: idm, the seed paper's IDM, on platoon and ring; idm_sumo, SUMO's IDM form, on SUMO roads: --sumocfg, freeway, ring2)")
        ("controller-param", po::value(&o.controller_params)->composing(), "controller parameter NAME=VALUE (repeatable; units in the name, e.g. r_mps=4.5); CONTROLLER.NAME=VALUE applies only when --controller is CONTROLLER (e.g. follower_stopper.r_window_s=30 in a sweep over controllers)")
        ("list-controllers", "list registered controllers with their parameters and defaults, and exit")
        ("phi", po::value(&o.phi_text)->default_value("0"), "social value orientation angle [rad] in [0, pi/2]; accepts numbers and pi, pi/4, 3*pi/8; within 1e-4 rad of 0 or pi/2 counts as it (1.5708 = pi/2)")
        ("model", po::value(&o.model)->default_value(""), "model file of a learned controller (default: the shipped model)")
        ("lead-profile", po::value(&o.lead_profile)->default_value(kDefaultLeadProfile), "lead speed profile CSV (t_s,speed_mps) for the platoon (default: the shipped OpenACC part 22 lead in the data folder)")
        ("replay", po::value(&o.replay)->composing(), "platoon vehicle POS replays a speed profile: POS=FILE (t_s,speed_mps; repeatable)")
        ("idm-params", po::value(&o.idm_params)->default_value(""), "human IDM parameter CSV (vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta; vehicle = v<K>, '*' or a driver d1..dN of a population: on platoon and ring the k-th human from the front, k = 0, 1, ..., humans with a row of their own counted, takes driver k mod N unless it has its own row); with --controller idm or idm_sumo it also drives each AV (its own row, else '*'; on freeway and ring2 the '*' row), --controller-param winning; on freeway and ring2 (no numbered vehicles) the '*' row alone applies, the file's other rows left out with a note (a file without one: exit 2), and sets the humans' SUMO vType: accel = a_max_mps2, decel = b_mps2 (emergencyDecel max(9, b_mps2)), minGap = s0_m, tau = tau_s, delta, maxSpeed = v0_mps (a hard cap for the humans; the AVs' own vType copy gets maxSpeed 60 m/s, so the lane limit x speedFactor caps them); not with --sumocfg")
        ("perturbation", po::value(&o.perturbation_m)->default_value(0.0), "ring: move each initial position by a seeded uniform draw in [-P, P] [m]")
        ("av-start", po::value(&o.av_start_s)->default_value(0.0), "time [s] from which the AV controller drives; before it the AV drives as an IDM human")
        ("initial-gap", po::value(&o.initial_gap_m)->default_value(0.0), "platoon initial gap [m] for every follower (0 = each one's IDM equilibrium gap)")
        ("engine", po::value(&o.engine)->default_value("sumo"), "engine: sumo (libsumo) | euler (the paper's forward Euler)")
        ("step-length", po::value(&o.step_length_s)->default_value(1.0 / 30.0, "0.0333"), "requested step [s] (default 1/30 s exactly); SUMO rounds to 1 ms (0.033 s), the true dt is stored")
        ("duration", po::value(&o.duration_s)->default_value(0.0), "simulated time [s] (0 = platoon: whole lead profile, ring: 300 s, freeway: 1200 s, ring2: 600 s; --sumocfg: its end, or until its network is empty)")
        ("seed", po::value(&o.seed)->default_value(0), "seed of every random draw (sensor noise, SUMO, --penetration), 0 to 2147483647 (with --sumocfg: default the configuration's own seed, if it has one)")
        ("metrics-from", value_with_default(&o.metrics_from_s, 0.0), "start [s] of summary.csv's metrics window [S, end], in [0, duration): the warm-up before S is left out of every figure (a vehicle departing later counts from its departure, one gone before S has empty cells); collisions count over the whole run")
        ("out", po::value(&o.out), "output directory (created; required)")
        ("record-dir", po::value<std::string>(),
         "directory the outputs will be moved to once finished (the sweep's point folders): recorded in "
         "manifest.json in place of --out, also in paths inside it such as --config (default: --out)")
        ("no-safety-filter", po::bool_switch(&o.no_safety_filter), "apply the AV controller's raw command (no safety filter)")
        ("no-timeseries", po::bool_switch(&o.no_timeseries), "do not write timeseries.csv (same as --timeseries-dt off)")
        ("timeseries-dt", po::value(&o.timeseries_dt)->default_value("0"), "timeseries.csv row interval [s]: 0 = every tick (about 100 bytes per vehicle per row), or 'off'")
        ("platoon-metrics", po::bool_switch(&o.platoon_metrics), "also write platoon_metrics.csv: fuel, followers' speed std and oscillation, AV energy, lagging, gaps (bridge/platoon_metrics.h)")
        ("timespace-every", po::value(&o.timespace_every_s)->default_value(0.0), "also write timespace.csv, every vehicle's position and speed every S seconds [s] (0 = no)")
        ("sensor-noise", po::value(&o.sensor_noise)->default_value(0.0), "std of the AV's measured gap [m], relative speed and own speed [m/s]")
        ("fcd", po::bool_switch(&o.fcd), "SUMO FCD XML output into OUT/fcd.xml (SUMO engines only)")
        ("fcd-output", po::value(&o.fcd_output)->default_value(""), "also copy the FCD output to this file, outside --out (implies --fcd)")
        ("sumo-output", po::value(&o.sumo_outputs)->composing(), "SUMO output NAME-output into OUT/sumo/NAME.xml (emission-output: sumo/emission.xml): emission-output, tripinfo-output (with unfinished trips), summary-output, stop-output, ... (repeatable)")
        ("save-sumocfg", po::bool_switch(&o.save_sumocfg), "write OUT/run.sumocfg, a runnable SUMO configuration of this run's road (network kept in OUT/network/)")
        ("gui", po::bool_switch(&o.gui), "run the same simulation in sumo-gui through libtraci (needs a display)")
        ("sumo-binary", po::value(&o.sumo_binary)->default_value(""), "SUMO program started by --gui (default sumo-gui; 'sumo' runs libtraci headless)")
        ("sumo-arg", po::value(&o.sumo_args)->composing(), "extra SUMO option, passed through (repeatable, e.g. --sumo-arg=--lateral-resolution=0)")
        ("write-sumo-sources", po::value<std::string>(), "write this run's SUMO sources (nodes, edges, routes) to DIR and exit without simulating");
    // clang-format on
    return desc;
}

double parse_phi(const std::string& text) {
    double value = 0.0;
    try {
        value = parse_angle(text);
    } catch (const InputError&) {
        throw InputError("--phi: cannot read '" + text + "' as an angle in radians (e.g. 0.785, pi/4)");
    }
    try {
        return svo_angle_within_tolerance(value, "--phi");
    } catch (const ControllerError&) {
        throw InputError("--phi: " + text + " is outside [0, pi/2] (tolerance 1e-4 rad)");
    }
}

std::vector<int> parse_av_list(const std::string& text) {
    std::vector<int> out;
    if (text == "none") return out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        const std::optional<int> p = parse_int(item);
        if (!p) throw InputError("--av: '" + item + "' is not a vehicle position");
        if (std::find(out.begin(), out.end(), *p) != out.end())
            throw InputError("--av: position " + item + " listed twice");
        out.push_back(*p);
    }
    if (out.empty()) throw InputError("--av: empty list (use 'none' for no AV)");
    return out;
}

/// The note a run at `phi_rad` other than 0 gives when `controller` reads no phi
/// (ControllerFactory::reads_phi): `idm --phi pi/2` was silently the run at phi = 0. "" otherwise.
std::string unread_phi_note(const std::string& phi_text, double phi_rad, const std::string& controller) {
    const ControllerRegistry& registry = ControllerRegistry::instance();
    if (phi_rad == 0.0 || !registry.contains(controller) || registry.reads_phi(controller)) return "";
    const std::string readers = registry.names_with(&ControllerFactory::reads_phi);
    return "--phi " + phi_text + ": controller '" + controller + "' reads no phi (" +
           (readers.empty() ? "none does" : "only " + readers + " reads it") + "), so this run is the same at every phi";
}

void copy_file_atomically(const std::string& option, const fs::path& from, const std::string& to) {
    std::ifstream in(from, std::ios::binary);
    if (!in) throw OutputError(option + ": cannot read " + from.string());
    AtomicFile out(to);
    out.stream() << in.rdbuf();
    out.commit();
}

/// Comma-separated ids; blanks around an id are dropped (a break-it review: "f.0, f.1" looked for
/// " f.1", which never came, while f.1 drove as a human).
std::vector<std::string> parse_id_list(const std::string& option, const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) {
        item = trimmed(item);
        if (item.empty()) throw InputError(option + ": empty id in '" + text + "'");
        if (std::find(out.begin(), out.end(), item) != out.end())
            throw InputError(option + ": '" + item + "' is listed twice in '" + text + "'");
        out.push_back(item);
    }
    if (out.empty() || text.back() == ',') throw InputError(option + ": empty id in '" + text + "'");
    return out;
}

/// The options that shape a generated scenario: they conflict with --sumocfg (--idm-params too,
/// with a message of its own), and a --sumocfg run's manifest records them as "" (not used).
const char* const kGeneratedScenarioOptions[] = {"scenario",   "vehicles", "ring-length",  "av",
                                                 "lead-profile", "replay", "initial-gap", "perturbation",
                                                 "lanes",      "demand"};

/// The SUMO road of --sumocfg; checks the options that shape a generated scenario are not given.
ScenarioSpec user_scenario(const RunOptions& o, const SumoConfig& cfg, const po::variables_map& vm, RunSpec& spec,
                           std::vector<std::string>& notes) {
    if (vm.count("idm-params") && !vm["idm-params"].defaulted())
        throw InputError("--idm-params: does not apply to --sumocfg (its humans drive with the vTypes of " + o.sumocfg +
                         "); set the carFollowModel parameters (accel, decel, tau, minGap, ...) in those vTypes");
    for (const char* option : kGeneratedScenarioOptions)
        if (vm.count(option) && !vm[option].defaulted())
            throw InputError(std::string("--") + option + ": conflicts with --sumocfg (the road and its vehicles come from " +
                             o.sumocfg + ")");
    ScenarioSpec s;
    s.name = "sumocfg";
    s.sumo.sumocfg = fs::absolute(o.sumocfg).lexically_normal().string();
    s.sumo.begin_s = cfg.begin_s.value_or(0.0);
    s.sumo.sumocfg_outputs = cfg.outputs;
    s.sumo.sumocfg_files = {cfg.net_file};
    s.sumo.sumocfg_files.insert(s.sumo.sumocfg_files.end(), cfg.route_files.begin(), cfg.route_files.end());
    s.sumo.sumocfg_route_count = cfg.route_files.size();
    s.sumo.sumocfg_files.insert(s.sumo.sumocfg_files.end(), cfg.additional_files.begin(), cfg.additional_files.end());
    for (std::size_t k = 1; k < s.sumo.sumocfg_files.size(); ++k)
        for (const auto& f : included_files(s.sumo.sumocfg_files[k])) s.sumo.sumocfg_other_inputs.push_back(f);
    s.sumo.sumocfg_other_inputs.insert(s.sumo.sumocfg_other_inputs.end(), cfg.other_input_files.begin(), cfg.other_input_files.end());
    s.speed_mode = 24;
    s.lanes = 0;
    s.duration_s = o.duration_s;
    if (!(o.duration_s > 0) && cfg.end_s) s.duration_s = *cfg.end_s - cfg.begin_s.value_or(0.0);  // end > begin (read_sumocfg)
    if (cfg.step_length_s) {
        if (!vm["step-length"].defaulted() && std::abs(*cfg.step_length_s - o.step_length_s) > 1e-9)
            throw InputError("--step-length: " + format_number(o.step_length_s) + " s conflicts with step-length " +
                             format_number(*cfg.step_length_s) + " s in " + o.sumocfg);
        spec.engine_options.requested_dt_s = *cfg.step_length_s;
    } else if (vm["step-length"].defaulted() && !cfg.additional_files.empty()) {
        // A break-it review: a variable speed sign's steps and a rerouter's intervals at whole
        // seconds never took effect at the default step (SUMO keeps time in ms: 100 s is no
        // multiple of 33 ms), for humans as for AVs, and nothing said so.
        notes.push_back(o.sumocfg + " sets no step-length: running at " + format_significant(o.step_length_s, 3) +
                        " s (SUMO's own default is 1 s); SUMO applies the timed steps of its additional files "
                        "(variable speed signs, rerouters, calibrators) only at times on that tick grid; give "
                        "--step-length 0.1 or set step-length in the file");
    }
    for (const auto& [name, value] : cfg.replaced)
        notes.push_back(o.sumocfg + "'s " + name + " '" + value + "' is replaced by " +
                        (name == "collision.action"   ? "'warn' (the run counts collisions)"
                         : name == "output-prefix"    ? "'' (the outputs are in OUT/sumo/ by their own names)"
                         : name == "random"           ? "'false' (the run's seed, in its manifest, seeds SUMO)"
                         : name == "error-log"        ? "OUT/sumo/warnings.log (SUMO's warnings and errors)"
                                                      : "'0' (a collision is an overlap)"));
    return s;
}

/// A run's options given as text, not as a --config file: a check of a sweep's point before it runs
/// (run_check.h). `label` names it in messages in place of the file.
struct ConfigText {
    std::string text, label;
};

/// The key of a repeatable option's item by which the command line overrides --config's items
/// (drop_overridden_items): NAME of a controller-param NAME=VALUE, POS of a replay POS=FILE, the
/// output of a sumo-output, the SUMO option's name of a sumo-arg item ("" for a value item).
std::string item_key(const std::string& option, const std::string& item);

/// --config's items of the repeatable options that the command line gives again by key ("the
/// command line wins", as for every other option; a review: --controller-param r_window_s=20 on
/// the command line over a config's r_window_s=10 was "'r_window_s' is given twice"): removed
/// from `parsed` before it is stored. A dropped sumo-arg option without '=' takes its value item
/// with it. The config's other items stay (a config's kp and the command line's r_window_s).
void drop_overridden_items(po::parsed_options& parsed, const po::variables_map& cli) {
    for (const char* option : {"controller-param", "replay", "sumo-output", "sumo-arg"}) {
        if (!cli.count(option)) continue;
        std::set<std::string> keys;
        for (const auto& item : cli[option].as<std::vector<std::string>>()) keys.insert(item_key(option, item));
        keys.erase("");
        auto& items = parsed.options;
        for (std::size_t k = 0; k < items.size();) {
            const bool drop = items[k].string_key == option && !items[k].value.empty() &&
                              keys.count(item_key(option, items[k].value.front()));
            if (!drop) {
                ++k;
                continue;
            }
            const bool takes_next = std::string(option) == "sumo-arg" &&
                                    items[k].value.front().find('=') == std::string::npos && k + 1 < items.size() &&
                                    items[k + 1].string_key == option && !items[k + 1].value.empty() &&
                                    (item_key(option, items[k + 1].value.front()).empty() ||
                                     parse_finite(items[k + 1].value.front()).has_value());  // "-1" is a value
            items.erase(items.begin() + static_cast<std::ptrdiff_t>(k), items.begin() + static_cast<std::ptrdiff_t>(k + (takes_next ? 2 : 1)));
        }
    }
}

/// Parses the command line and --config (or `config_text`) into vm; false when --help was printed
/// (nothing to run).
bool parse_options(const std::vector<std::string>& args, const po::options_description& desc, po::variables_map& vm,
                   const ConfigText* config_text = nullptr) {
    std::vector<std::string> rest(args.begin() + 1, args.end());
    po::store(parse_strictly(rest, desc), vm);
    if (vm.count("help")) {
        std::cout << "usage: learn2drive run --out DIR [options]\n\n" << desc << '\n';
        return false;
    }
    if (vm.count("config") || config_text) {
        const std::string path = config_text ? config_text->label : vm["config"].as<std::string>();
        // A regular file of bounded size (a FIFO or /dev/zero is refused at once).
        std::istringstream cfg(config_text ? config_text->text : read_regular_file(path, kMaxSmallCsvBytes, "--config file"));
        try {
            po::parsed_options parsed = po::parse_config_file(cfg, desc);
            // Issue 13 F20: these were ignored silently in a file (an include did nothing, help
            // did not print, the run went on).
            for (const auto& option : parsed.options)
                if (option.string_key == "config" || option.string_key == "help" || option.string_key == "list-controllers")
                    throw InputError("--config " + path + ": '" + option.string_key + "' is a command-line option only" +
                                     (option.string_key == "config" ? " (a configuration file cannot include another)" : ""));
            drop_overridden_items(parsed, vm);
            po::store(parsed, vm);
        } catch (const po::error& e) {
            throw InputError("--config " + path + ": " + e.what());
        }
    }
    po::notify(vm);
    return true;
}

/// A --sumo-arg item as an option: its name without the dashes ("" for a value, not an option) and
/// the value after '=' (nullopt when none: SUMO then takes the next argument).
struct SumoArgOption {
    std::string name;
    std::optional<std::string> value;
};
SumoArgOption sumo_arg_option(const std::string& arg) {
    const std::size_t dashes = arg.rfind("--", 0) == 0 ? 2 : arg.rfind('-', 0) == 0 ? 1 : 0;
    if (dashes == 0) return {};
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos) return {arg.substr(dashes), std::nullopt};
    return {arg.substr(dashes, eq - dashes), arg.substr(eq + 1)};
}

std::string item_key(const std::string& option, const std::string& item) {
    if (option == "sumo-arg") return sumo_arg_option(item).name;
    if (option == "sumo-output") return trimmed(item);
    return trimmed(item.substr(0, item.find('=')));
}

/// --sumo-arg items that set what the run itself sets on SUMO's command line (its time, seed,
/// inputs, messages): passed through, SUMO either ignored them (--end: the loop runs --duration)
/// or they changed a run its manifest would not describe. Each is refused, naming the option that
/// sets it.
void check_sumo_args(const std::vector<std::string>& args) {
    static const std::pair<const char*, const char*> kOwned[] = {
        {"--begin", "the .sumocfg's begin"}, {"-b", "the .sumocfg's begin"},   {"--end", "--duration"},
        {"-e", "--duration"},                {"--step-length", "--step-length"}, {"--seed", "--seed"},
        {"--random", "--seed"},              {"-c", "--sumocfg"},              {"--configuration-file", "--sumocfg"},
        {"-n", "--sumocfg"},                 {"--net-file", "--sumocfg"},      {"--no-warnings", "(the run sets it)"},
        {"-W", "(the run sets it)"},
        // The run counts collisions (warn) as real overlaps (mingap-factor 0), bridge/sumo_engine.h.
        {"--collision.action", "(the run sets it: warn, so that collisions are counted)"},
        {"--collision.mingap-factor", "(the run sets it: 0, a collision is an overlap)"},
        // The run's inputs are the sumocfg's files: copied into OUT/network/, summed in inputs.sum,
        // their outputs redirected into OUT/sumo/ (a break-it review: a detector of such a file
        // wrote outside --out, and run.sumocfg replayed a road without it).
        {"-a", "the .sumocfg's additional-files"}, {"--additional-files", "the .sumocfg's additional-files"},
        {"-r", "the .sumocfg's route-files"},      {"--route-files", "the .sumocfg's route-files"},
        // Files SUMO would write outside --out; its messages go to OUT/sumo/warnings.log.
        {"-l", "(the run writes SUMO's messages to OUT/sumo/warnings.log)"},
        {"--log", "(the run writes SUMO's messages to OUT/sumo/warnings.log)"},
        {"--message-log", "(the run writes SUMO's messages to OUT/sumo/warnings.log)"},
        {"--error-log", "(the run writes SUMO's messages to OUT/sumo/warnings.log)"},
        // It renamed the outputs (sumo/foo_tripinfo.xml; a review of the change).
        {"--output-prefix", "(the run's outputs keep their names)"},
        // Outputs not named *-output (a break-it review: written where the option named them, by
        // every point of a sweep into one file): the run writes them into OUT/sumo/.
        {"--device.ssm.file", "(the run writes SSM output into OUT/sumo/ssm.xml: switch the devices on alone)"},
        {"--save-state.prefix", "(the run writes states into OUT/sumo/state_TIME.xml.gz: give --save-state.times alone)"},
        {"--save-state.files", "(the run writes states into OUT/sumo/state_TIME.xml.gz: give --save-state.times alone)"}};
    // The options a .sumocfg cannot set either (bridge/sumocfg.h: SUMO would write or print
    // something and run nothing, load a state, run mesoscopic).
    // A value may be the option's next item (--sumo-arg=--remote-port --sumo-arg=0: port 0 is off,
    // and was refused as set).
    for (std::size_t k = 0; k < args.size(); ++k) {
        const SumoArgOption option = sumo_arg_option(args[k]);
        const std::optional<std::string> value = option.value ? option.value
                                                 : k + 1 < args.size() ? std::optional<std::string>(args[k + 1])
                                                                       : std::nullopt;
        if (const RefusedSumoOption* refused = refused_sumo_option(option.name);
            refused && !(refused->set == RefusedSumoOption::Set::when_not_zero && value && trimmed(*value) == "0"))
            throw InputError("--sumo-arg: '" + args[k] + "': " + refused->reason);
    }
    for (const auto& arg : args)
        for (const auto& [name, instead] : kOwned) {
            const std::string n = name;
            if (arg == n || arg.rfind(n + "=", 0) == 0)
                // "use OPTION", or the reason in parentheses when no option of ours sets it.
                throw InputError("--sumo-arg: '" + arg + "' sets what the run sets itself" +
                                 (instead[0] == '(' ? std::string(" ") : std::string("; use ")) + instead);
        }
    // An input option given last without its value took the run's own next SUMO argument as its
    // value (a review of the change: "--weight-files" then "--output-prefix").
    if (!args.empty()) {
        const SumoArgOption last = sumo_arg_option(args.back());
        if (!last.value && is_other_input_option(last.name))
            throw InputError("--sumo-arg: '" + args.back() + "' has no value: give --sumo-arg=" + args.back() + "=FILE");
    }
    // An output file would be written outside --out, by every point of a sweep into the same file
    // (a break-it review: --tripinfo-output=/tmp/x.xml and a relative summary file in the working
    // directory, the last point's). --sumo-output puts it into OUT/sumo/.
    static const std::regex kOutput(R"(--([a-z0-9-]+-(output|dump))(=.*)?)");
    std::smatch m;
    for (const auto& arg : args)
        if (std::regex_match(arg, m, kOutput))
            throw InputError("--sumo-arg: '" + arg + "' would write outside --out; " +
                             (m[1].str() == "fcd-output" ? std::string("use --fcd (OUT/fcd.xml; --fcd-output FILE also copies it)")
                              : is_sumo_output(m[1].str()) ? "use --sumo-output " + m[1].str() + " (into OUT/sumo/)"
                                                            : m[1].str() + " is not among the outputs --sumo-output writes"));
    // SUMO's outputs named otherwise (device.rerouting.output, device.toc.file, the taxi outputs):
    // a .sumocfg's are redirected into OUT/sumo/ (bridge/sumocfg.h sumo_output_file).
    for (const auto& arg : args)
        if (const std::string name = sumo_arg_option(arg).name; !sumo_output_file(name).empty())
            throw InputError("--sumo-arg: '" + arg + "' would write outside --out; set " + name +
                             " in a .sumocfg instead: the run writes it into OUT/sumo/" + sumo_output_file(name));
}

/// Signs and physical ranges of the numeric options, checked before anything runs (issue 13 F7,
/// F13), with overflow-safe arithmetic. --metrics-from needs the scenario's duration: run() checks it;
/// the scenario's own options (vehicles, ring length, gaps, demand) ScenarioRegistry::create does
/// (check_scenario_options, the library's check for every caller). The duration is checked here
/// too, first: it names its limit before the tick count is computed from it.
void check_ranges(const RunOptions& o) {
    if (o.duration_s < 0 || !std::isfinite(o.duration_s))
        throw InputError("--duration: " + format_number(o.duration_s) + " is not a finite number of seconds >= 0");
    if (o.sensor_noise < 0 || !std::isfinite(o.sensor_noise)) throw InputError("--sensor-noise: must be >= 0");
    if (o.av_start_s < 0 || !std::isfinite(o.av_start_s)) throw InputError("--av-start: must be >= 0");
    if (o.timespace_every_s < 0 || !std::isfinite(o.timespace_every_s)) throw InputError("--timespace-every: must be >= 0");
    check_at_most(o.duration_s, kMaxDuration_s, "--duration", "s");
    check_at_most(o.sensor_noise, 10.0, "--sensor-noise", "m");
    check_at_most(o.av_start_s, kMaxDuration_s, "--av-start", "s");
    check_at_most(o.timespace_every_s, kMaxDuration_s, "--timespace-every", "s");
    check_seed(o.seed);
    if (!(o.step_length_s >= kMinStepLength_s && o.step_length_s <= kMaxStepLength_s))
        throw InputError("--step-length: " + format_number(o.step_length_s) + " s is outside [" +
                         format_number(kMinStepLength_s) + ", " + format_number(kMaxStepLength_s) + "] s");
    check_sumo_args(o.sumo_args);
    if (o.duration_s / o.step_length_s > 2e8)
        throw InputError("--duration: " + format_number(o.duration_s) + " s at --step-length " +
                         format_number(o.step_length_s) + " s is more than 200,000,000 ticks");
    if (!(o.penetration >= 0.0 && o.penetration <= 1.0))
        throw InputError("--penetration: " + format_number(o.penetration) + " is outside [0, 1]");
    if (o.av_speed_mode < -1 || o.av_speed_mode > 127) throw InputError("--av-speed-mode: a SUMO speedMode is 0..127 (or -1)");
    if (o.av_lane_change_mode < 0 || o.av_lane_change_mode > 4095)
        throw InputError("--av-lane-change-mode: a SUMO laneChangeMode is 0..4095");
}

/// On a SUMO road (freeway, ring2: vehicles h0, h1, ... or from inflows, none numbered v<K>) only an
/// --idm-params file's '*' row applies. A file with one is taken, and the note returned names the
/// per-vehicle and driver rows left out ("" when there are none); a file without one is refused.
std::string rows_left_out_note(const std::string& file, const std::string& scenario, const ScenarioOptions& sopt) {
    std::vector<std::string> rows;
    for (const auto& entry : sopt.idm_by_vehicle) rows.push_back(entry.first);
    std::sort(rows.begin(), rows.end(), [](const std::string& a, const std::string& b) {
        return a.size() != b.size() ? a.size() < b.size() : a < b;  // v2, v4, v10
    });
    for (std::size_t k = 1; k <= sopt.driver_idm.size(); ++k) rows.push_back("d" + std::to_string(k));
    if (rows.empty()) return "";
    std::string list;
    for (const std::string& row : rows) list += (list.empty() ? "" : ", ") + row;
    if (sopt.default_idm_source.empty())
        throw InputError("--idm-params " + file + ": " + scenario + " has no numbered vehicles, so only a '*' row " +
                         "applies (it drives every human), and the file has none (rows " + list + ")");
    return "--idm-params " + file + ": " + scenario + " has no numbered vehicles: its * row drives every human; rows " +
           list + " left out";
}

/// A generated scenario (platoon, ring, freeway, ring2) from the options; sets lead to the lead
/// profile when the scenario uses one. Notes for stderr are added to `notes`.
ScenarioSpec generated_scenario(const RunOptions& o, const po::variables_map& vm, const AvRule& rule,
                                std::shared_ptr<const LeadProfile>& lead, std::vector<std::string>& notes) {
    ScenarioOptions sopt;
    sopt.vehicles = o.vehicles;
    sopt.ring_length_m = o.ring_length_m;
    if (vm.count("av")) {
        sopt.av_positions = parse_av_list(o.av);
        sopt.av_positions_given = true;
    }
    sopt.perturbation_m = o.perturbation_m;
    sopt.seed = o.seed;
    sopt.duration_s = o.duration_s;
    sopt.initial_gap_m = o.initial_gap_m;
    sopt.av_rule = rule;
    sopt.lanes = o.lanes;
    sopt.demand_vph = o.demand_vph;
    if (!o.idm_params.empty()) load_idm_params_file(o.idm_params, sopt);
    for (const auto& item : o.replay) {
        const auto eq = item.find('=');
        const std::optional<int> pos = eq == std::string::npos ? std::nullopt : parse_int(item.substr(0, eq));
        if (!pos) throw InputError("--replay: expected POS=FILE, got '" + item + "'");
        if (std::find(sopt.replay_positions.begin(), sopt.replay_positions.end(), *pos) != sopt.replay_positions.end())
            throw InputError("--replay: position " + std::to_string(*pos) + " is given twice");
        sopt.replay_profiles.push_back(std::make_shared<const LeadProfile>(LeadProfile::load(item.substr(eq + 1))));
        sopt.replay_positions.push_back(*pos);
    }
    if (ScenarioRegistry::instance().uses_lead_profile(o.scenario)) {
        lead = std::make_shared<const LeadProfile>(LeadProfile::load(o.lead_profile));
        sopt.lead_profile = lead;
    } else if (!vm["lead-profile"].defaulted()) {
        throw InputError("--lead-profile: scenario '" + o.scenario + "' has no lead that replays a profile");
    }
    ScenarioSpec scenario = ScenarioRegistry::instance().create(o.scenario, sopt);
    if (scenario.on_sumo_road()) {
        if (const std::string note = rows_left_out_note(o.idm_params, scenario.name, sopt); !note.empty())
            notes.push_back(note);
        return scenario;  // its AVs come from the AV rule (--penetration, ...); the checks below are the platoon's and ring's
    }
    for (const auto& [id, p] : sopt.idm_by_vehicle) {
        const auto v = std::find_if(scenario.vehicles.begin(), scenario.vehicles.end(),
                                    [&](const VehicleSpec& s) { return s.id == id; });
        if (v == scenario.vehicles.end()) throw InputError(o.idm_params + ": vehicle '" + id + "' is not in the scenario");
        // The lead replays the lead profile: its row would be dropped without a word. (A follower's
        // row with --replay is not refused: a calibrated file has rows for every follower, any of
        // which a run may replay instead.)
        if (v->role == Role::Lead)
            throw InputError(o.idm_params + ": vehicle '" + id + "' replays a speed profile (the lead); no IDM drives it");
    }
    if (rule.any())
        throw InputError("--penetration/--av-type/--av-ids: only for SUMO roads (--sumocfg, freeway, ring2); the " +
                         scenario.name + " scenario places its AVs with --av");
    return scenario;
}

/// Engine, loop and output settings of the spec (the scenario and controller are set already).
void set_engine_loop_and_outputs(const RunOptions& o, RunSpec& spec, std::vector<std::string>& notes) {
    spec.engine = o.engine;
    // Options that would have no effect (a break-it review: both ran, the manifest recording a
    // sumo-binary that was never started). --sumo-arg is said, not refused: a grid over
    // `engine = euler, sumo` gives its SUMO arguments to both (a review of the change).
    if (o.engine == "euler" && !o.sumo_args.empty()) notes.push_back("--sumo-arg: the Euler engine runs no SUMO; ignored");
    if (!o.sumo_binary.empty() && !o.gui) throw InputError("--sumo-binary: only with --gui (the program --gui starts)");
    spec.engine_options.seed = o.seed;
    spec.engine_options.gui = o.gui;
    spec.engine_options.sumo_binary = o.sumo_binary;
    if (o.gui) {
        // Checked here, not after a 30 s wait for a program that is not there (issue 13 F21).
        const std::string program = o.sumo_binary.empty() ? "sumo-gui" : o.sumo_binary;
        if (find_program(program).empty())
            throw InputError(o.sumo_binary.empty() ? "--gui: sumo-gui is not installed (not found in PATH); --sumo-binary names another SUMO program"
                                                   : "--sumo-binary: '" + program + "' is not an executable program" +
                                                         (program.find('/') == std::string::npos ? " in PATH" : ""));
    }
    spec.engine_options.extra_args = o.sumo_args;
    spec.engine_options.speed_mode = o.av_speed_mode;
    spec.engine_options.lane_change_mode = o.av_lane_change_mode;
    spec.loop.safety_filter = !o.no_safety_filter;
    spec.loop.sensor_noise_std = o.sensor_noise;
    spec.loop.seed = o.seed;
    spec.loop.av_activation_s = o.av_start_s;
    spec.loop.metrics_from_s = o.metrics_from_s;
    spec.out_dir = o.out;
    if (o.timeseries_dt == "off") {
        spec.timeseries = false;
    } else {
        const std::optional<double> every = parse_finite(o.timeseries_dt);
        if (!every || *every < 0) throw InputError("--timeseries-dt: '" + o.timeseries_dt + "' is not a number of seconds >= 0 or 'off'");
        check_at_most(*every, kMaxDuration_s, "--timeseries-dt", "s");
        spec.timeseries_every_s = *every;
    }
    if (o.no_timeseries) spec.timeseries = false;
    if (spec.timeseries && !spec.scenario.on_sumo_road()) {
        // Estimated timeseries.csv (about 100 bytes a row): refuse what would fill a disk.
        const double rows_per_vehicle = spec.scenario.duration_s /
                                        std::max(spec.timeseries_every_s, spec.engine_options.requested_dt_s);
        const double bytes = 100.0 * rows_per_vehicle * static_cast<double>(spec.scenario.size());
        if (bytes > 50e9)
            throw InputError("--duration: timeseries.csv would be about " + format_fixed(bytes / 1e9, 0) +
                             " GB; use --timeseries-dt S (or off) or a shorter run");
    }
    spec.platoon_metrics = o.platoon_metrics;
    spec.timespace_every_s = o.timespace_every_s;
    spec.fcd = o.fcd || !o.fcd_output.empty();
    spec.sumo_outputs = o.sumo_outputs;
    spec.save_sumocfg = o.save_sumocfg;
}

/// The files a run reads, for the check of --fcd-output: it must not overwrite one of them.
std::vector<NamedPath> run_inputs(const RunOptions& o, const po::variables_map& vm, const ScenarioSpec& scenario) {
    std::vector<NamedPath> inputs{{"--lead-profile", o.lead_profile}, {"--idm-params", o.idm_params},
                                  {"--model", o.model}, {"--sumocfg", o.sumocfg}};
    if (vm.count("config")) inputs.push_back({"--config", vm["config"].as<std::string>()});
    for (const auto& item : o.replay)
        if (const std::size_t eq = item.find('='); eq != std::string::npos) inputs.push_back({"--replay", item.substr(eq + 1)});
    for (const auto& file : scenario.sumo.sumocfg_files) inputs.push_back({"a file of --sumocfg", file});
    for (const auto& file : scenario.sumo.sumocfg_other_inputs) inputs.push_back({"a file of --sumocfg", file});
    // Input files given through --sumo-arg ("--weight-files=w.xml", or "--weight-files" then "w.xml").
    for (std::size_t k = 0; k < o.sumo_args.size(); ++k) {
        const SumoArgOption option = sumo_arg_option(o.sumo_args[k]);
        if (!is_other_input_option(option.name)) continue;
        const std::string value = option.value ? *option.value : k + 1 < o.sumo_args.size() ? o.sumo_args[k + 1] : "";
        for (const auto& file : split_sumo_list(value)) inputs.push_back({"--sumo-arg", file});
    }
    return inputs;
}

/// The input files this run reads (absolute, each once), for its inputs.sum (bridge/run.h):
/// run_inputs, except a lead profile the scenario does not replay (`lead` null), plus the shipped
/// model of an lstm controller when --model is not given; not a --config file inside --out (a sweep
/// point's own point.cfg, which its commit record covers).
std::vector<std::string> used_inputs(const RunOptions& o, const po::variables_map& vm, const RunSpec& spec,
                                     const LeadProfile* lead) {
    const ScenarioSpec& scenario = spec.scenario;
    std::vector<NamedPath> inputs = run_inputs(o, vm, scenario);
    if (o.model.empty() && o.controller == "lstm") inputs.push_back({"--model", default_lstm_model_path()});
    check_inputs_not_replaced(spec, inputs);
    std::vector<std::string> files;
    std::string out = fs::absolute(o.out).lexically_normal().string();  // "DIR/." normalises to "DIR/"
    if (out.empty() || out.back() != '/') out += '/';
    for (const auto& [option, path] : inputs) {
        std::error_code ec;
        if ((option == "--lead-profile" && !lead) || path.empty() || !fs::is_regular_file(path, ec)) continue;
        const std::string abs = fs::absolute(path).lexically_normal().string();
        // A --config inside --out is a sweep point's own point.cfg, which its commit record covers;
        // every other input is summed wherever it is (a break-it review: a sumocfg in the folder
        // given as --out had no inputs.sum with `--out vcp`, and one with `--out .` from inside it).
        if (option == "--config" && abs.rfind(out, 0) == 0) continue;
        if (std::find(files.begin(), files.end(), abs) == files.end()) files.push_back(abs);
    }
    return files;
}

/// An input path as an absolute, normalised path ("" stays "").
std::string absolute_path(const std::string& path) {
    return path.empty() ? path : fs::absolute(path).lexically_normal().string();
}

/// The manifest's options: every option of `desc` with its effective value (given, from --config,
/// or the default; "" for an option without a default that was not given, "false" for an absent
/// flag; --av of a generated scenario as the positions it used, e.g. the platoon's "2"; --controller
/// left out as the scenario's default_av_controller; with --sumocfg the generated scenario's
/// options, which did not apply, as "", and step-length and duration as the run takes them, its
/// sumocfg's when not given; duration 0 = until the network is empty). Input files (--config, --lead-profile, --model, --idm-params, --sumocfg, --replay's files)
/// as absolute paths, the shipped model's path for an empty --model; where the user wrote a path
/// otherwise, their spelling goes to paths_as_given. With --record-dir, paths below --out name the
/// folder the outputs will be moved to.
void record_options(const po::options_description& desc, const po::variables_map& vm, const RunOptions& o,
                    const ScenarioSpec& scenario, double requested_dt_s, Manifest& manifest) {
    std::map<std::string, std::string>& options = manifest.options;
    options = options_as_text(vm);
    for (const auto& option : desc.options())
        if (!options.count(option->long_name()))
            options[option->long_name()] = option->semantic()->max_tokens() == 0 ? "false" : "";
    if (options["controller"].empty()) options["controller"] = default_av_controller(scenario);
    options["seed"] = std::to_string(o.seed);  // a --sumocfg run's own seed when --seed was not given
    if (!scenario.sumo.sumocfg.empty()) {
        for (const char* name : kGeneratedScenarioOptions) options[name] = "";
        options["idm-params"] = "";
        // The sumocfg's own step-length and end when the options were not given (a break-it review:
        // "step-length" 0.0333 and "duration" 0 beside a run at 0.2 s for 180 s).
        options["step-length"] = format_number(requested_dt_s);
        options["duration"] = format_number(scenario.duration_s);
    }
    if (!vm.count("av") && !scenario.on_sumo_road()) {
        std::string positions;
        for (std::size_t i = 0; i < scenario.size(); ++i)
            if (scenario.vehicles[i].role == Role::Av) positions += (positions.empty() ? "" : ",") + std::to_string(i + 1);
        options["av"] = positions.empty() ? "none" : positions;
    }
    const auto record_path = [&](const std::string& name, const std::string& absolute) {
        if (vm.count(name) && !vm[name].defaulted() && options[name] != absolute) manifest.paths_as_given[name] = options[name];
        options[name] = absolute;
    };
    for (const char* name : {"config", "lead-profile", "idm-params", "sumocfg"}) record_path(name, absolute_path(options[name]));
    record_path("model", absolute_path(o.model.empty() ? default_lstm_model_path() : o.model));
    std::string replays;
    for (const auto& item : o.replay) {
        const auto eq = item.find('=');  // checked by generated_scenario
        replays += (replays.empty() ? "" : ",") + item.substr(0, eq + 1) + absolute_path(item.substr(eq + 1));
    }
    record_path("replay", replays);
    if (vm.count("record-dir")) {
        // Bookkeeping, not a run option: record where the outputs will live, not the work folder.
        const std::string final_dir = vm["record-dir"].as<std::string>();
        options.erase("record-dir");
        // The paths as given too (a break-it review: paths_as_given.config named the work folder);
        // an absolute path stays absolute (a sweep with a relative --out recorded its points'
        // --config relative, where a plain run records it absolute).
        for (const auto& [out, final] : {std::pair{o.out, final_dir}, std::pair{absolute_path(o.out), absolute_path(final_dir)}})
            for (auto* values : {&options, &manifest.paths_as_given})
                for (auto& [name, value] : *values)
                    if (value == out || value.rfind(out + "/", 0) == 0) value = final + value.substr(out.size());
    }
}

/// The run's duration against one step and --av-start, once the scenario is known, naming where
/// each figure came from (a review: a sumocfg's run blamed its step-length when it set none, and
/// --duration when the duration was its end - begin). Before --write-sumo-sources too.
void check_duration(const RunOptions& o, const po::variables_map& vm, const std::optional<SumoConfig>& cfg,
                    const RunSpec& spec) {
    const double duration_s = spec.scenario.duration_s, dt_s = spec.engine_options.requested_dt_s;
    const std::string duration = o.duration_s > 0 || !cfg ? "--duration" : o.sumocfg + "'s end - begin";
    if (duration_s > 0 && duration_s < one_step_s(dt_s)) {
        const std::string step = !vm["step-length"].defaulted() ? "--step-length "
                                 : cfg && cfg->step_length_s ? o.sumocfg + "'s step-length "
                                                              : "the default --step-length ";
        throw InputError(duration + ": " + format_number(duration_s) + " s is shorter than one step (" + step +
                         format_significant(dt_s, 6) + " s)");
    }
    // An AV start at or after the end: no AV took over, and the outputs still called them AVs with
    // their controller (a break-it review). The library takes it (a run of the humans alone).
    if (duration_s > 0.0 && o.av_start_s >= duration_s)
        throw InputError("--av-start: " + format_number(o.av_start_s) + " s is not below the duration (" +
                         format_number(duration_s) + " s, " + duration + "): no AV would take over");
}

/// `learn2drive run ARGS`; with `check` (run_check.h), everything up to the run itself: the
/// options as `check` gives them are checked, nothing is written or run.
int run_command(const std::vector<std::string>& args, const ConfigText* check = nullptr) {
    RunOptions o;
    po::options_description desc = run_options(o);
    po::variables_map vm;
    if (!parse_options(args, desc, vm, check)) return kExitOk;
    if (vm.count("list-controllers")) {
        std::cout << ControllerRegistry::instance().describe();
        return kExitOk;
    }

    if (o.out.empty() && !vm.count("write-sumo-sources")) throw InputError("--out: required (the output directory)");
    // A user's configuration runs unchanged: its own seed, unless --seed is given.
    std::optional<SumoConfig> cfg;
    if (vm.count("sumocfg")) cfg = read_sumocfg(o.sumocfg);
    if (cfg && cfg->seed && vm["seed"].defaulted()) o.seed = *cfg->seed;
    // Validate everything that can be validated before any file is touched.
    RunSpec spec;
    const double phi = parse_phi(o.phi_text);
    check_ranges(o);
    if (o.controller.empty() && !vm["controller"].defaulted())
        throw InputError("--controller: empty (give a name from --list-controllers, or leave it out for the default)");
    if (vm.count("av-type") && !vm["av-type"].defaulted() && o.av_type.empty())
        throw InputError("--av-type: empty (give a vType id of the sumocfg's vehicles)");
    AvRule rule;
    rule.vtype = o.av_type;
    if (vm.count("av-ids")) rule.ids = parse_id_list("--av-ids", o.av_ids);
    rule.penetration = o.penetration;
    rule.seed = o.seed;

    spec.engine_options.requested_dt_s = o.step_length_s;
    std::shared_ptr<const LeadProfile> lead;
    std::vector<std::string> notes;  // said on stderr when the run starts (not in a check)
    if (vm.count("sumocfg")) {
        spec.scenario = user_scenario(o, *cfg, vm, spec, notes);
        spec.scenario.av_rule = rule;
    } else {
        spec.scenario = generated_scenario(o, vm, rule, lead, notes);
    }
    spec.controller = o.controller;
    spec.controller_config.phi_rad = phi;
    spec.controller_config.model_path = o.model;
    const std::string runs = o.controller.empty() ? default_av_controller(spec.scenario) : o.controller;  // the scope
    spec.controller_config.params = parse_controller_params(o.controller_params, runs);
    if (const std::string note = unread_phi_note(o.phi_text, phi, runs); !note.empty()) notes.push_back(note);
    check_duration(o, vm, cfg, spec);
    if (vm.count("write-sumo-sources") && !check) {
        const std::string dir = vm["write-sumo-sources"].as<std::string>();
        for (const auto& f : write_scenario_sources(spec.scenario, dir)) std::cout << f << '\n';
        return kExitOk;
    }
    set_engine_loop_and_outputs(o, spec, notes);
    if (!o.fcd_output.empty())
        check_output_files({{"--fcd-output", o.fcd_output}}, run_inputs(o, vm, spec.scenario), {"--out", o.out});

    spec.input_files = used_inputs(o, vm, spec, lead.get());
    record_options(desc, vm, o, spec.scenario, spec.engine_options.requested_dt_s, spec.manifest);
    spec.manifest.fields = {{"program", "learn2drive run"},
                            {"lead_profile", lead ? absolute_path(lead->source()) : ""}};
    if (vm.count("record-dir")) spec.final_out_dir = vm["record-dir"].as<std::string>();
    if (check) {
        check_run(std::move(spec));
        return kExitOk;
    }
    for (const std::string& note : notes) std::cerr << "learn2drive run: " << note << '\n';
    const RunResult result = run(std::move(spec));
    if (!o.fcd_output.empty()) copy_file_atomically("--fcd-output", fs::path(o.out) / "fcd.xml", o.fcd_output);
    // A SUMO road without a duration ends when its network is empty, which may be before the window
    // (checked against a known duration before the run): said, the outputs kept.
    if (o.metrics_from_s > 0 && result.loop.ticks * result.dt_s <= o.metrics_from_s)
        std::cerr << "learn2drive run: --metrics-from " << format_number(o.metrics_from_s) << " s: the run ended at "
                  << format_number(result.loop.ticks * result.dt_s) << " s, so summary.csv's figures are empty\n";
    if (result.sumo_warnings > 0)
        std::cerr << "learn2drive run: SUMO reported " << result.sumo_warnings << " warning(s); see "
                  << (fs::path(o.out) / "sumo" / "warnings.log").string() << "\n";
    if (result.loop.total_collisions() > 0)
        std::cerr << "learn2drive run: " << result.loop.total_collisions() << " collision(s); see summary.csv\n";
    return result.exit_code;
}

int run_main(const std::vector<std::string>& args) { return run_command(args); }

}  // namespace

void check_run_config(const std::string& config_text, const std::string& label, const std::string& out_dir) {
    const ConfigText text{config_text, label};
    run_command({"run", "--out", out_dir}, &text);
}

namespace {

const CommandRegistrar registrar("run", "run one co-simulation (SUMO or Euler engine)", run_main);

}  // namespace
}  // namespace l2d::cli
