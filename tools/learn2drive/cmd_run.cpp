// `learn2drive run`: one co-simulation of a scenario with AVs in IDM human traffic.
// Outputs in --out DIR: timeseries.csv (unless --no-timeseries), summary.csv, manifest.json, and on
// request platoon_metrics.csv (--platoon-metrics) and timespace.csv (--timespace-every), each
// written atomically.
// Exit codes: 0 ok, 2 bad input (one line on stderr naming the file/option), 3 collisions
// (outputs written), 1 internal error.
#include "bridge/cosim.h"
#include "bridge/lead_profile.h"
#include "bridge/manifest.h"
#include "bridge/platoon_metrics.h"
#include "bridge/scenario.h"
#include "bridge/summary.h"
#include "bridge/sumo_engine.h"
#include "bridge/sumo_network.h"
#include "bridge/timeseries_writer.h"
#include "bridge/timespace_sink.h"
#include "controller/registry.h"
#include "git_version.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/options_text.h"
#include "common/angle.h"
#include "common/data_path.h"
#include "common/error.h"
#include "common/format.h"

#include <boost/program_options.hpp>

#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace l2d::cli {
namespace {

// The OpenACC ZalaZONE part 22 lead (data vehicle 2, whole file; data/lead_profiles/README.md).
const std::string kDefaultLeadProfile = data_path("lead_profiles/openacc_part22_lead.csv");

struct RunOptions {
    std::string scenario, controller, lead_profile, idm_params, engine, out, fcd_output, model, av;
    std::string phi_text, sumo_binary;
    std::vector<std::string> controller_params, sumo_args, replay;
    int vehicles = 0;
    double ring_length_m = 0, duration_s = 0, sensor_noise = 0, step_length_s = 1.0 / 30.0, initial_gap_m = 0;
    double perturbation_m = 0, av_start_s = 0, timespace_every_s = 0;
    unsigned long long seed = 0;
    bool no_safety_filter = false, gui = false, no_timeseries = false, platoon_metrics = false;
};

po::options_description run_options(RunOptions& o) {
    po::options_description desc("learn2drive run options");
    // clang-format off
    desc.add_options()
        ("help,h", "show this help")
        ("config", po::value<std::string>(), "read options from FILE (lines 'name = value'); the command line wins")
        ("scenario", po::value(&o.scenario)->default_value("platoon"), "scenario: platoon | ring")
        ("vehicles", po::value(&o.vehicles)->default_value(0), "number of vehicles, lead and AVs included (0 = scenario default: platoon 5, ring 22)")
        ("ring-length", po::value(&o.ring_length_m)->default_value(0.0), "ring circumference [m] (0 = 260 m)")
        ("av", po::value(&o.av), "AV positions, 1-based from the front, comma separated, or 'none' (default: platoon 2, ring 1)")
        ("controller", po::value(&o.controller)->default_value("idm"), "AV controller (see --list-controllers)")
        ("controller-param", po::value(&o.controller_params)->composing(), "controller parameter NAME=VALUE (repeatable; units in the name, e.g. r_mps=4.5)")
        ("list-controllers", "list registered controllers and exit")
        ("phi", po::value(&o.phi_text)->default_value("0"), "social value orientation angle [rad] in [0, pi/2]; accepts numbers and pi, pi/4, 3*pi/8")
        ("model", po::value(&o.model)->default_value(""), "model file of a learned controller (default: the shipped model)")
        ("lead-profile", po::value(&o.lead_profile)->default_value(kDefaultLeadProfile), "lead speed profile CSV (t_s,speed_mps) for the platoon")
        ("replay", po::value(&o.replay)->composing(), "platoon vehicle POS replays a speed profile: POS=FILE (t_s,speed_mps; repeatable)")
        ("idm-params", po::value(&o.idm_params)->default_value(""), "human IDM parameter CSV (vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta)")
        ("perturbation", po::value(&o.perturbation_m)->default_value(0.0), "ring: move each initial position by a seeded uniform draw in [-P, P] [m]")
        ("av-start", po::value(&o.av_start_s)->default_value(0.0), "time [s] from which the AV controller drives; before it the AV drives as an IDM human")
        ("initial-gap", po::value(&o.initial_gap_m)->default_value(0.0), "platoon initial gap [m] for every follower (0 = each one's IDM equilibrium gap)")
        ("engine", po::value(&o.engine)->default_value("sumo"), "engine: sumo (libsumo) | euler (the paper's forward Euler)")
        ("step-length", po::value(&o.step_length_s)->default_value(1.0 / 30.0, "1/30"), "requested step [s]; SUMO rounds to 1 ms (0.033 s), the true dt is stored")
        ("duration", po::value(&o.duration_s)->default_value(0.0), "simulated time [s] (0 = platoon: whole lead profile, ring: 300 s)")
        ("seed", po::value(&o.seed)->default_value(0), "seed of every random draw (sensor noise, SUMO)")
        ("out", po::value(&o.out), "output directory (created; required)")
        ("record-dir", po::value<std::string>(),
         "directory the outputs will be moved to once finished (the sweep's point folders): recorded in "
         "manifest.json in place of --out, also in paths inside it such as --config (default: --out)")
        ("no-safety-filter", po::bool_switch(&o.no_safety_filter), "apply the AV controller's raw command (no safety filter)")
        ("no-timeseries", po::bool_switch(&o.no_timeseries), "do not write timeseries.csv (long platoons: about 80 bytes per vehicle per tick)")
        ("platoon-metrics", po::bool_switch(&o.platoon_metrics), "also write platoon_metrics.csv: fuel, followers' speed std and oscillation, AV energy, lagging, gaps (bridge/platoon_metrics.h)")
        ("timespace-every", po::value(&o.timespace_every_s)->default_value(0.0), "also write timespace.csv, every vehicle's position and speed every S seconds [s] (0 = no)")
        ("sensor-noise", po::value(&o.sensor_noise)->default_value(0.0), "std of the AV's measured gap [m], relative speed and own speed [m/s]")
        ("fcd-output", po::value(&o.fcd_output)->default_value(""), "SUMO FCD XML output file (SUMO engines only)")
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
    if (value < -1e-12 || value > std::numbers::pi / 2 + 1e-12) throw InputError("--phi: " + text + " is outside [0, pi/2]");
    return std::clamp(value, 0.0, std::numbers::pi / 2);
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

std::map<std::string, double> parse_controller_params(const std::vector<std::string>& items) {
    std::map<std::string, double> out;
    for (const auto& item : items) {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0)
            throw InputError("--controller-param: expected NAME=VALUE, got '" + item + "'");
        const std::string value = item.substr(eq + 1);
        const std::optional<double> x = parse_finite(value);
        if (!x) throw InputError("--controller-param: '" + item + "' has no finite numeric value");
        out[item.substr(0, eq)] = *x;
    }
    return out;
}

/// Creates the output directory and checks it is writable, before any work is done.
/// Returns whether this call created it (so a failed run can remove it again).
bool prepare_out_dir(const std::string& dir) {
    std::error_code ec;
    const bool existed = fs::exists(dir, ec);
    if (existed && !fs::is_directory(dir, ec)) throw OutputError("--out: " + dir + " exists and is not a directory");
    if (!existed && !fs::create_directories(dir, ec) && ec)
        throw OutputError("--out: cannot create " + dir + ": " + ec.message());
    const std::string probe = dir + "/.l2d-write-probe";
    {
        std::ofstream f(probe);
        if (!f || !(f << "x") || !f.flush()) {
            if (!existed) fs::remove(dir, ec);
            throw OutputError("--out: " + dir + " is not writable");
        }
    }
    fs::remove(probe, ec);
    return !existed;
}

class TempDir {
public:
    TempDir() {
        std::string tmpl = (fs::temp_directory_path() / "l2d-run-XXXXXX").string();
        if (mkdtemp(tmpl.data()) == nullptr) throw OutputError("cannot create a temporary directory in " + tmpl);
        path_ = tmpl;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

/// Removes, when the run fails with an exception, what it would leave behind: SUMO's partial FCD
/// file and the output directory this run created (only if it is still empty).
class FailedRunCleanup {
public:
    explicit FailedRunCleanup(std::string fcd_output)
        : fcd_output_(std::move(fcd_output)), exceptions_(std::uncaught_exceptions()) {}
    ~FailedRunCleanup() {
        if (std::uncaught_exceptions() <= exceptions_) return;
        std::error_code ec;
        if (!fcd_output_.empty()) fs::remove(fcd_output_ + ".tmp", ec);
        if (!created_out_dir.empty()) fs::remove(created_out_dir, ec);  // only removes it if empty
    }
    FailedRunCleanup(const FailedRunCleanup&) = delete;
    FailedRunCleanup& operator=(const FailedRunCleanup&) = delete;

    std::string created_out_dir;  ///< set once this run has created --out

private:
    std::string fcd_output_;
    int exceptions_;
};

int run_main(const std::vector<std::string>& args) {
    RunOptions o;
    po::options_description desc = run_options(o);
    po::variables_map vm;
    {
        std::vector<std::string> rest(args.begin() + 1, args.end());
        po::store(po::command_line_parser(rest).options(desc).run(), vm);
        if (vm.count("help")) {
            std::cout << "usage: learn2drive run --out DIR [options]\n\n" << desc << '\n';
            return kExitOk;
        }
        if (vm.count("config")) {
            const std::string path = vm["config"].as<std::string>();
            std::ifstream cfg(path);
            if (!cfg) throw InputError("--config: cannot open " + path);
            try {
                po::store(po::parse_config_file(cfg, desc), vm);
            } catch (const po::error& e) {
                throw InputError("--config " + path + ": " + e.what());
            }
        }
        po::notify(vm);
    }
    if (vm.count("list-controllers")) {
        for (const auto& name : ControllerRegistry::instance().names())
            std::cout << name << "  " << ControllerRegistry::instance().summary(name) << '\n';
        return kExitOk;
    }

    FailedRunCleanup cleanup(o.fcd_output);
    std::string out_dir;
    {
        if (o.out.empty() && !vm.count("write-sumo-sources")) throw InputError("--out: required (the output directory)");
        out_dir = o.out;
        // Validate everything that can be validated before any file is touched.
        const double phi = parse_phi(o.phi_text);
        ScenarioOptions sopt;
        sopt.vehicles = o.vehicles;
        sopt.ring_length_m = o.ring_length_m;
        if (vm.count("av")) {
            sopt.av_positions = parse_av_list(o.av);
            sopt.av_positions_given = true;
        }
        if (o.vehicles < 0) throw InputError("--vehicles: must be positive");
        if (o.ring_length_m < 0 || !std::isfinite(o.ring_length_m)) throw InputError("--ring-length: must be positive");
        if (o.duration_s < 0 || !std::isfinite(o.duration_s)) throw InputError("--duration: must be positive");
        if (o.sensor_noise < 0 || !std::isfinite(o.sensor_noise)) throw InputError("--sensor-noise: must be >= 0");
        if (o.initial_gap_m < 0 || !std::isfinite(o.initial_gap_m)) throw InputError("--initial-gap: must be >= 0");
        if (o.perturbation_m < 0 || !std::isfinite(o.perturbation_m)) throw InputError("--perturbation: must be >= 0");
        if (o.av_start_s < 0 || !std::isfinite(o.av_start_s)) throw InputError("--av-start: must be >= 0");
        if (o.timespace_every_s < 0 || !std::isfinite(o.timespace_every_s)) throw InputError("--timespace-every: must be >= 0");
        sopt.perturbation_m = o.perturbation_m;
        sopt.seed = o.seed;
        sopt.duration_s = o.duration_s;
        sopt.initial_gap_m = o.initial_gap_m;
        if (!o.idm_params.empty()) load_idm_params_file(o.idm_params, sopt);
        std::vector<std::pair<int, LeadProfile>> replays;
        for (const auto& item : o.replay) {
            const auto eq = item.find('=');
            const std::optional<int> pos = eq == std::string::npos ? std::nullopt : parse_int(item.substr(0, eq));
            if (!pos) throw InputError("--replay: expected POS=FILE, got '" + item + "'");
            replays.emplace_back(*pos, LeadProfile::load(item.substr(eq + 1)));
            sopt.replay_positions.push_back(*pos);
        }
        std::optional<LeadProfile> lead;
        if (ScenarioRegistry::instance().uses_lead_profile(o.scenario)) {
            lead = LeadProfile::load(o.lead_profile);
            sopt.lead_profile = &*lead;
        }
        const ScenarioSpec scenario = ScenarioRegistry::instance().create(o.scenario, sopt);
        for (const auto& [id, p] : sopt.idm_by_vehicle) {
            bool found = false;
            for (const auto& v : scenario.vehicles) found = found || v.id == id;
            if (!found) throw InputError(o.idm_params + ": vehicle '" + id + "' is not in the scenario");
        }

        ControllerConfig ccfg;
        ccfg.phi_rad = phi;
        ccfg.model_path = o.model;
        ccfg.params = parse_controller_params(o.controller_params);
        std::vector<std::unique_ptr<CarFollowingController>> controllers;
        try {
            for (const auto& v : scenario.vehicles)
                if (v.role == Role::Av) controllers.push_back(ControllerRegistry::instance().create(o.controller, ccfg));
            if (!ControllerRegistry::instance().contains(o.controller))
                ControllerRegistry::instance().create(o.controller, ccfg);  // throws the listing error
        } catch (const ControllerError& e) {
            throw InputError(std::string("--controller ") + o.controller + ": " + e.what());
        }
        if (vm.count("write-sumo-sources")) {
            const std::string dir = vm["write-sumo-sources"].as<std::string>();
            prepare_out_dir(dir);
            SumoFiles files = write_network_sources(scenario, dir);
            write_routes(scenario, files);
            std::cout << files.nodes << '\n' << files.edges << '\n' << files.routes << '\n';
            return kExitOk;
        }
        if (o.engine != "sumo" && (!o.fcd_output.empty() || o.gui))
            throw InputError("--fcd-output/--gui: only with --engine sumo");

        cleanup.created_out_dir = prepare_out_dir(out_dir) ? out_dir : "";
        TempDir work;
        EngineOptions eopt;
        eopt.requested_dt_s = o.step_length_s;
        eopt.seed = o.seed;
        eopt.work_dir = work.path();
        eopt.gui = o.gui;
        eopt.sumo_binary = o.sumo_binary;
        eopt.extra_args = o.sumo_args;
        if (!o.fcd_output.empty()) eopt.fcd_output = o.fcd_output + ".tmp";
        std::unique_ptr<Engine> engine = EngineRegistry::instance().create(o.engine, eopt);

        CoSimConfig cfg;
        cfg.safety_filter = !o.no_safety_filter;
        cfg.sensor_noise_std = o.sensor_noise;
        cfg.seed = o.seed;
        cfg.av_activation_s = o.av_start_s;
        CoSimulation sim(scenario, *engine, lead ? &*lead : nullptr, std::move(controllers), cfg);
        for (const auto& [pos, profile] : replays) sim.replay(static_cast<std::size_t>(pos - 1), profile);

        Manifest manifest;
        manifest.options = options_as_text(vm);
        if (vm.count("record-dir")) {
            // Bookkeeping, not a run option: record where the outputs will live, not the work folder.
            const std::string final_dir = vm["record-dir"].as<std::string>();
            manifest.options.erase("record-dir");
            for (auto& [name, value] : manifest.options)
                if (value == out_dir || value.rfind(out_dir + "/", 0) == 0) value = final_dir + value.substr(out_dir.size());
        }
        const std::string started = utc_now_iso8601();
        sim.load();
        const double dt = engine->dt_s();
        std::cout << "learn2drive run: " << scenario.name << " with " << scenario.size() << " vehicles, engine "
                  << engine->name() << ", dt = " << dt << " s, " << std::llround(scenario.duration_s / dt)
                  << " ticks\n";

        SummaryAccumulator summary(scenario, dt, engine->has_fuel_model());
        std::vector<MetricsSink*> sinks{&summary};
        std::optional<TimeseriesWriter> timeseries;
        if (!o.no_timeseries) sinks.push_back(&timeseries.emplace(out_dir + "/timeseries.csv", scenario));
        std::optional<PlatoonMetricsSink> platoon;
        if (o.platoon_metrics) sinks.push_back(&platoon.emplace(scenario, dt, engine->has_fuel_model()));
        std::optional<TimeSpaceSink> timespace;
        if (o.timespace_every_s > 0)
            sinks.push_back(&timespace.emplace(out_dir + "/timespace.csv", scenario, o.timespace_every_s));
        const CoSimResult result = sim.run(sinks);
        const std::string engine_version = engine->version();
        engine->close();
        const auto rows = summary.finish(result.interventions, result.collisions);

        manifest.fields = {{"program", "learn2drive run"},
                           {"git_commit", L2D_GIT_COMMIT},
                           {"engine", engine->name()},
                           {"engine_version", engine_version},
                           {"scenario", scenario.name},
                           {"controller", o.controller},
                           {"lead_profile", lead ? lead->source() : ""},
                           {"start_time", started},
                           {"end_time", utc_now_iso8601()},
                           {"outcome", std::isnan(result.ended_early_s)
                                           ? (result.total_collisions() ? "collision" : "ok")
                                           : "collision; ended early: a vehicle left the road"}};
        manifest.numbers = {{"dt_s", dt},
                            {"seed", static_cast<double>(o.seed)},
                            {"phi_rad", phi},
                            {"duration_s", static_cast<double>(result.ticks) * dt},
                            {"ticks", static_cast<double>(result.ticks)},
                            {"vehicles", static_cast<double>(scenario.size())},
                            {"collisions", static_cast<double>(result.total_collisions())}};
        // Everything is complete: commit the outputs (each one a rename).
        if (!o.fcd_output.empty()) {
            std::error_code ec;
            fs::rename(eopt.fcd_output, o.fcd_output, ec);
            if (ec) throw OutputError("--fcd-output: cannot rename " + eopt.fcd_output + ": " + ec.message());
        }
        if (timeseries) timeseries->commit();
        if (timespace) timespace->commit();
        if (platoon)
            write_platoon_metrics_csv(out_dir + "/platoon_metrics.csv", platoon->finish(result.interventions, result.collisions));
        write_summary_csv(out_dir + "/summary.csv", rows);
        write_manifest(out_dir + "/manifest.json", manifest);
        std::cout << format_summary_table(rows);
        std::cout << "outputs: " << out_dir << "/{" << (timeseries ? "timeseries.csv," : "") << "summary.csv,manifest.json"
                  << (platoon ? ",platoon_metrics.csv" : "") << (timespace ? ",timespace.csv" : "") << "}\n";
        if (!std::isnan(result.ended_early_s)) {
            std::cerr << "learn2drive run: a vehicle left the road after t = " << result.ended_early_s
                      << " s (it drove on through its leader after a collision); outputs cover the run up to then\n";
            return kExitCollision;
        }
        if (result.total_collisions() > 0) {
            std::cerr << "learn2drive run: " << result.total_collisions() << " collision(s); see summary.csv\n";
            return kExitCollision;
        }
        return kExitOk;
    }
}

const CommandRegistrar registrar("run", "run one co-simulation (SUMO or Euler engine)", run_main);

}  // namespace
}  // namespace l2d::cli
