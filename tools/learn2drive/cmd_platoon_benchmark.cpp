// `learn2drive platoon-benchmark`: AV controllers in platoons behind measured lead drives (issue 11
// point 6). For every drive and platoon size, one SUMO run per AV controller (the human IDM as
// the baseline, FollowerStopper with r from the leader's 30 s mean speed, PI with saturation,
// linear ACC, the LSTM at phi 0, pi/4, pi/2), plus, in the smallest platoon, every
// filter-wrapped controller again without the safety filter. AVs at positions 2, 27, 52, ...
// (every 25th vehicle from v2: 4 % of a 200-vehicle platoon). The runs go through the sweep
// machinery (tools/sweep: parallel `learn2drive run` processes, resumable DIR/points/, progress
// on stderr); each run writes platoon_metrics.csv (bridge/platoon_metrics.h) and, in the largest
// platoon, timespace.csv. Then in --out DIR:
//   platoon_benchmark.csv          one row per run: drive, size, controller, phi, filter, metrics
//   platoon_benchmark_medians.csv  medians over the drives per size x controller x filter, ratios
//   platoon_benchmark.md           the same as Markdown, the collisions with and without the
//                                  filter, and the per-drive checks over phi
//   timespace/<drive>_<n>veh_<controller>.png  time-space diagrams of the largest platoon (--plot-format)
// Exit codes: 0 ok, 2 bad options or input files (nothing written), 1 failed runs or plots,
// 128 + signal when interrupted (finished runs are kept: rerun to resume).
#include "common/angle.h"
#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/data_path.h"
#include "common/error.h"
#include "common/format.h"
#include "common/process.h"
#include "bridge/lead_profile.h"
#include "bridge/scenario.h"
#include "controller/registry.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/options_text.h"
#include "tools/learn2drive/run_check.h"
#include "tools/learn2drive/plot_tool.h"
#include "tools/sweep/grid.h"
#include "tools/sweep/merge.h"
#include "tools/sweep/point_id.h"
#include "tools/sweep/sweep_runner.h"

#include <boost/program_options.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace l2d::cli {
namespace {

using namespace l2d::sweep;

/// The test split's drives (data/circles-i24-train/split.csv): never used in training or calibration.
const std::string kDefaultDrives = data_path("lead_profiles/circles_test_20210312222057_0.csv") + "," +
                                   data_path("lead_profiles/circles_test_20210312222057_1.csv") + "," +
                                   data_path("lead_profiles/circles_test_20210329124715_0.csv") + "," +
                                   data_path("lead_profiles/circles_test_20210329124715_1.csv");
const std::string kDefaultIdm = data_path("idm_params/circles_i24.csv");
const std::string kDefaultControllers = "idm,follower_stopper,pi_saturation,linear_acc,lstm";
constexpr double kFollowerStopperWindow_s = 30.0;  ///< FollowerStopper r = leader's mean speed over this
constexpr double kTimespaceEvery_s = 1.0;          ///< time-space diagram sampling
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct ControllerSpec {
    std::string name;      ///< registry name
    std::string phi_text;  ///< "" unless the controller reads phi
    std::string label;     ///< table label
};

struct Run {
    std::string drive, drive_path;
    int vehicles = 0;
    ControllerSpec controller;
    bool filter = true;
    bool filter_off_rerun = false;  ///< the extra run of a filtered controller without its filter
};

std::vector<std::string> split(const std::string& text, char sep = ',') {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, sep);)
        if (!item.empty()) out.push_back(item);
    return out;
}

std::string controller_label(const std::string& name, const std::string& phi) {
    static const std::map<std::string, std::string> labels = {{"idm", "human IDM"},
                                                              {"follower_stopper", "FollowerStopper"},
                                                              {"pi_saturation", "PI with saturation"},
                                                              {"linear_acc", "linear ACC"},
                                                              {"lstm", "LSTM"}};
    const auto it = labels.find(name);
    const std::string base = it == labels.end() ? name : it->second;
    return phi.empty() ? base : base + " phi=" + phi;
}

/// --controllers: NAME or NAME@PHI items; plain `lstm` is lstm@0, lstm@pi/4, lstm@pi/2. A phi for a
/// controller that reads none, and a controller at a phi listed twice, are refused (a break-it
/// review: idm,idm@pi/4 ran the human AV twice, as two rows).
std::vector<ControllerSpec> parse_controllers(const std::string& text) {
    std::vector<ControllerSpec> out;
    std::vector<std::pair<std::string, double>> seen;  // name, phi [rad]
    for (const auto& item : parse_list<std::string>(text, "controllers")) {
        const auto at = item.find('@');
        const std::string name = item.substr(0, at);
        if (!ControllerRegistry::instance().contains(name)) {
            std::string known;
            for (const auto& n : ControllerRegistry::instance().names()) known += " " + n;
            throw InputError("--controllers: unknown controller '" + name + "' (known:" + known + ")");
        }
        std::vector<std::string> phis;
        const bool reads_phi = ControllerRegistry::instance().reads_phi(name);
        if (at != std::string::npos && !reads_phi)
            throw InputError("--controllers: '" + item + "': " + name + " reads no phi (give it without @PHI)");
        if (at != std::string::npos) phis.push_back(item.substr(at + 1));
        else if (reads_phi) phis = {"0", "pi/4", "pi/2"};
        for (const auto& phi : phis) {
            double x = 0;
            try {
                x = parse_angle(phi);
            } catch (const InputError&) {
                throw InputError("--controllers: '" + item + "': phi '" + phi + "' is not a number or multiple of pi");
            }
            if (!(x >= 0 && x <= std::numbers::pi / 2 + 1e-12))
                throw InputError("--controllers: '" + item + "': phi outside [0, pi/2]");
            if (std::find(seen.begin(), seen.end(), std::pair{name, x}) != seen.end())
                throw InputError("--controllers: '" + item + "': " + name + " at phi " + phi + " is listed twice");
            seen.emplace_back(name, x);
        }
        if (phis.empty() && std::find(seen.begin(), seen.end(), std::pair{name, 0.0}) != seen.end())
            throw InputError("--controllers: '" + item + "' is listed twice");
        if (phis.empty()) seen.emplace_back(name, 0.0);
        if (phis.empty()) phis.push_back("");
        for (const auto& phi : phis) out.push_back({name, phi, controller_label(name, phi)});
    }
    if (out.empty()) throw InputError("--controllers: empty list");
    return out;
}

/// A controller that drives as a human (the `idm` AV, ControllerRegistry::human_params) drives as
/// the --idm-params file's '*' row (make_point); a file without one drove it as the built-in
/// default IDM, so every "/ human" ratio was against another driver than the humans (a break-it
/// review). Throws InputError naming the file.
void check_human_av_row(const std::string& path, const ScenarioOptions& humans,
                        const std::vector<ControllerSpec>& controllers) {
    if (path.empty() || !humans.default_idm_source.empty()) return;
    for (const ControllerSpec& c : controllers)
        if (ControllerRegistry::instance().human_params(c.name, IdmParams{}))
            throw InputError("--idm-params " + path + ": no '*' row, which the human-IDM AV (" + c.name +
                             ") drives as: it would drive as the built-in default IDM, not as these humans");
}

/// --sizes: platoon sizes >= 2, each once, in increasing order.
std::vector<int> parse_sizes(const std::string& text) {
    std::vector<int> sizes;
    for (const auto& s : parse_list<std::string>(text, "sizes")) {
        const std::optional<int> n = parse_int(s);
        if (!n || *n < 2) throw InputError("--sizes: '" + s + "' is not a platoon size >= 2");
        check_at_most(*n, kMaxVehicles, "--sizes", "vehicles");
        if (std::find(sizes.begin(), sizes.end(), *n) != sizes.end()) throw InputError("--sizes: '" + s + "' is listed twice");
        sizes.push_back(*n);
    }
    std::sort(sizes.begin(), sizes.end());
    return sizes;
}

/// A comma-separated list of file names (which may hold blanks, unlike parse_list's items); an empty
/// item (a trailing comma) is refused naming `option`.
std::vector<std::string> split_paths(const std::string& text, const std::string& option) {
    if (!text.empty() && (text.find(",,") != std::string::npos || text.front() == ',' || text.back() == ','))
        throw InputError(option + ": an empty item in '" + text + "'");
    return split(text);
}

/// AV positions: 2, 2 + spacing, 2 + 2 spacing, ... <= vehicles.
std::string av_positions(int vehicles, int spacing) {
    std::string out;
    for (int p = 2; p <= vehicles; p += spacing) out += (out.empty() ? "" : ",") + std::to_string(p);
    return out;
}

std::string slug(std::string s) {
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

double cell_number(const std::string& s) {
    if (s.empty()) return kNan;
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    return end && *end == '\0' ? x : kNan;
}

double median(std::vector<double> xs) {
    xs.erase(std::remove_if(xs.begin(), xs.end(), [](double x) { return std::isnan(x); }), xs.end());
    if (xs.empty()) return kNan;
    std::sort(xs.begin(), xs.end());
    const std::size_t n = xs.size();
    return n % 2 ? xs[n / 2] : 0.5 * (xs[n / 2 - 1] + xs[n / 2]);
}

std::string fmt(double x, int decimals) { return std::isnan(x) ? std::string("-") : format_fixed(x, decimals); }
std::string pct(double share) { return std::isnan(share) ? std::string("-") : format_fixed(100.0 * share, 1) + " %"; }

/// The metrics of one finished run, by platoon_metrics.csv column.
struct RunResult {
    std::string outcome;
    std::map<std::string, double> m;
    double get(const std::string& k) const {
        const auto it = m.find(k);
        return it == m.end() ? kNan : it->second;
    }
};

// The columns of platoon_metrics.csv the tables show, with their headings and decimals.
struct Column {
    std::string key, title;
    int decimals;
    bool ratio;  ///< also as a ratio to the human-IDM AV of the same drive and size
};
const std::vector<Column>& columns() {
    static const std::vector<Column> c = {
        {"total_fuel_g", "total fuel (g)", 0, true},
        {"mean_speed_mps", "mean speed (m/s)", 3, true},
        {"followers_speed_std_mps", "followers' speed std (m/s)", 3, true},
        {"followers_oscillation_mps", "followers' oscillation (m/s)", 3, true},
        {"av_energy_m2ps4", "AV energy (m^2/s^4)", 4, false},
        {"av_lagging_share", "AV lagging share", -1, false},
        {"av_min_gap_m", "AV min gap (m)", 2, false},
        {"av_min_ttc_s", "AV min TTC (s)", 2, false},
        {"filter_intervention_share", "filter share of AV ticks", -1, false},
    };
    return c;
}

/// The benchmark: its options as given, what they resolve to (checked before any run), the runs
/// and their sweep points.
struct Plan {
    std::string out, drives_text, idm_params, model, sizes_text = "5,200", controllers_text = kDefaultControllers,
                                                 progress_mode, plot_format, plot_dpi;
    int workers = 0, av_spacing = 25;
    double duration_s = 0;
    std::vector<int> sizes;
    std::vector<ControllerSpec> controllers;
    std::vector<std::pair<std::string, std::string>> drives;  // label, absolute path
    std::map<std::string, double> drive_length_s;             // by absolute path: the lead profile's duration
    ScenarioOptions humans;
    double max_lead_speed = 0;
    std::vector<Run> runs;
    std::vector<Point> points;
};

/// The option table, bound to plan's fields.
po::options_description plan_options(Plan& plan) {
    std::string& out = plan.out;
    std::string& drives_text = plan.drives_text;
    std::string& idm_params = plan.idm_params;
    std::string& model = plan.model;
    std::string& sizes_text = plan.sizes_text;
    std::string& controllers_text = plan.controllers_text;
    int& av_spacing = plan.av_spacing;
    double& duration_s = plan.duration_s;
    int& workers = plan.workers;
    std::string& plot_format = plan.plot_format;
    std::string& plot_dpi = plan.plot_dpi;
    std::string& progress_mode = plan.progress_mode;
    // The shipped files named by their place in the data folder (a source checkout's data/, an
    // install's PREFIX/share/learn2drive/), whose path the --idm-params default shows.
    const char* const drives_help =
        "the drives: lead speed profiles (CSV t_s,speed_mps), comma separated. Default: the I-24 test split "
        "lead_profiles/circles_test_*.csv of the data folder (the folder above the --idm-params default's "
        "idm_params/; humans: that default); the OpenACC platoon drives are openacc_part22_lead.csv and "
        "openacc_part26_lead.csv in that lead_profiles/ (humans: openacc_part22.csv beside the default)";
    const char* const idm_help =
        "human IDM parameter CSV (as run --idm-params) for every drive; its '*' row also drives the human-IDM AV; "
        "circles_i24_drivers.csv beside the default: one IDM per I-24 driver (rows d1-d9), the humans taking them "
        "in turn from the front";
    po::options_description desc("learn2drive platoon-benchmark options");
    // clang-format off
    desc.add_options()
        ("help,h", "show this help")
        ("out", po::value(&out), "output directory (required): points/, platoon_benchmark.{csv,md}, platoon_benchmark_medians.csv, timespace/")
        ("lead-profiles", po::value(&drives_text)->default_value(kDefaultDrives, "the four I-24 test drives"),
         drives_help)
        ("idm-params", po::value(&idm_params)->default_value(kDefaultIdm), idm_help)
        ("model", po::value(&model)->default_value(""), "LSTM model file (default: the shipped one)")
        ("sizes", po::value(&sizes_text)->default_value(sizes_text), "platoon sizes [vehicles, lead and AVs included], comma separated")
        ("av-spacing", po::value(&av_spacing)->default_value(av_spacing), "AVs at positions 2, 2 + K, 2 + 2K, ... [vehicles]")
        ("controllers", po::value(&controllers_text)->default_value(controllers_text),
         "AV controllers, registry names, comma separated; NAME@PHI sets phi [rad] (e.g. lstm@pi/4); plain lstm = lstm@0,lstm@pi/4,lstm@pi/2")
        ("duration", value_with_default(&duration_s, 0.0), "cap on the simulated time per run [s] (0 = each whole drive)")
        ("workers", po::value(&workers)->default_value(0), "worker processes, one SUMO each (0 = core count)")
        ("no-plots", "skip the time-space diagrams")
        ("plot-format", po::value(&plot_format)->default_value("png"), "format of the diagrams: png | svg | pdf")
        ("plot-dpi", po::value(&plot_dpi)->default_value("150"), "resolution of the diagrams [dots per inch, 10-1200]")
        ("progress", po::value(&progress_mode)->default_value("auto"), "progress on stderr: auto (bar on a terminal) | bar | lines");
    // clang-format on
    return desc;
}

/// Checks the options and loads what they name: sizes, controllers (each built once: a bad model
/// file fails here), the drives and the platoon each run will build (bad sizes or parameter rows
/// fail now, not in a worker).
void check_plan(Plan& plan) {
    const std::string& out = plan.out;
    const std::string& idm_params = plan.idm_params;
    const std::string& model = plan.model;
    const int av_spacing = plan.av_spacing;
    const double duration_s = plan.duration_s;
    auto& sizes = plan.sizes;
    auto& controllers = plan.controllers;
    auto& drives = plan.drives;
    auto& humans = plan.humans;
    double& max_lead_speed = plan.max_lead_speed;
    const std::string& plot_format = plan.plot_format;
    const std::string& plot_dpi = plan.plot_dpi;
    const std::string& progress_mode = plan.progress_mode;
    const std::string& sizes_text = plan.sizes_text;
    const std::string& drives_text = plan.drives_text;
    if (out.empty()) throw InputError("--out: required (the output directory)");
    if (fs::exists(out) && !fs::is_directory(out)) throw InputError("--out: " + out + " exists and is not a directory");
    if (plan.workers < 0) throw InputError("--workers: must be >= 0");
    check_plot_options(plot_format, plot_dpi, "--plot-format", "--plot-dpi");
    if (!(duration_s >= 0) || !std::isfinite(duration_s)) throw InputError("--duration: must be >= 0");
    check_at_most(duration_s, kMaxDuration_s, "--duration", "s");
    check_at_most(plan.workers, kMaxWorkers, "--workers", "processes");
    if (av_spacing < 1) throw InputError("--av-spacing: must be >= 1");
    progress_bar(progress_mode, false);  // checked before anything runs
    sizes = parse_sizes(sizes_text);
    controllers = parse_controllers(plan.controllers_text);
    if (!idm_params.empty()) load_idm_params_file(fs::absolute(idm_params).string(), humans);
    check_human_av_row(idm_params, humans, controllers);
    if (!model.empty() && !fs::is_regular_file(model)) throw InputError("--model: cannot read " + model);
    if (!model.empty() && std::none_of(controllers.begin(), controllers.end(), [](const auto& c) {
            return ControllerRegistry::instance().contains(c.name) && ControllerRegistry::instance().reads_model_file(c.name);
        }))
        throw InputError("--model: none of --controllers reads a model file (" + plan.controllers_text + ")");
    for (const auto& c : controllers) {  // builds each controller once: a bad model file fails here
        ControllerConfig cfg;
        if (ControllerRegistry::instance().contains(c.name) && ControllerRegistry::instance().reads_model_file(c.name))
            cfg.model_path = model.empty() ? "" : fs::absolute(model).string();
        if (!c.phi_text.empty()) cfg.phi_rad = parse_angle(c.phi_text);
        try {
            ControllerRegistry::instance().create(c.name, cfg);
        } catch (const std::exception& e) {
            throw InputError(std::string(c.name == "lstm" ? "--model" : "--controllers") + ": " + c.name + ": " + e.what());
        }
    }
    std::map<std::string, int> label_count;
    for (const auto& path : split_paths(drives_text, "--lead-profiles")) {
        const std::string abs = fs::absolute(path).lexically_normal().string();
        if (plan.drive_length_s.count(abs))  // one drive counted twice in every median
            throw InputError("--lead-profiles: " + path + " is listed twice");
        const auto lead = std::make_shared<const LeadProfile>(LeadProfile::load(abs));  // InputError names the file
        max_lead_speed = std::max(max_lead_speed, lead->max_speed_mps());
        std::string label = fs::path(path).stem().string();
        if (label_count[label]++) label += "_" + std::to_string(label_count[label]);
        // The platoon as each run will build it: bad sizes or parameter rows fail now, not in a worker.
        for (int n : sizes) {
            ScenarioOptions sopt = humans;
            sopt.vehicles = n;
            sopt.av_positions_given = true;
            for (const auto& p : split(av_positions(n, av_spacing))) sopt.av_positions.push_back(std::stoi(p));
            sopt.lead_profile = lead;
            sopt.duration_s = duration_s > 0 ? std::min(duration_s, lead->duration_s()) : 0.0;
            const ScenarioSpec spec = ScenarioRegistry::instance().create("platoon", sopt);
            for (const auto& [id, p] : sopt.idm_by_vehicle) {
                const bool found =
                    std::any_of(spec.vehicles.begin(), spec.vehicles.end(), [&](const VehicleSpec& v) { return v.id == id; });
                if (!found)
                    throw InputError("--idm-params " + idm_params + ": vehicle '" + id + "' is not in the " +
                                     std::to_string(n) + "-vehicle platoon");
            }
        }
        drives.emplace_back(label, abs);
        plan.drive_length_s[abs] = lead->duration_s();
    }
    if (drives.empty()) throw InputError("--lead-profiles: empty list");
}

/// One run's sweep point: the `learn2drive run` options of its drive, size and controller.
Point make_point(const Plan& plan, const Run& r) {
    const std::string& idm_params = plan.idm_params;
    const std::string& model = plan.model;
    const double duration_s = plan.duration_s;
    const int av_spacing = plan.av_spacing;
    const int largest = plan.sizes.back();
    const ScenarioOptions& humans = plan.humans;
    Point p;
    p.settings = {{"scenario", "platoon"}, {"engine", "sumo"}, {"lead-profile", r.drive_path}};
    if (!idm_params.empty()) p.settings.push_back({"idm-params", fs::absolute(idm_params).lexically_normal().string()});
    // --duration caps each run: a drive shorter than it runs whole (`run` refuses a longer duration).
    if (duration_s > 0)
        p.settings.push_back({"duration", format_number(std::min(duration_s, plan.drive_length_s.at(r.drive_path)),
                                                        NumberStyle::unsigned_zero)});
    p.settings.push_back({"vehicles", std::to_string(r.vehicles)});
    p.settings.push_back({"av", av_positions(r.vehicles, av_spacing)});
    p.settings.push_back({"controller", r.controller.name});
    if (!r.controller.phi_text.empty()) p.settings.push_back({"phi", r.controller.phi_text});
    if (ControllerRegistry::instance().reads_model_file(r.controller.name) && !model.empty()) p.settings.push_back({"model", fs::absolute(model).string()});
    if (r.controller.name == "follower_stopper")
        p.settings.push_back({"controller-param", "r_window_s=" + format_number(kFollowerStopperWindow_s, NumberStyle::unsigned_zero)});
    // The human-IDM AV (a controller with a human form): the humans' own '*' parameters, given
    // explicitly (they win over the file's row for the AV's own id, which `run` would otherwise use).
    if (const auto human = ControllerRegistry::instance().human_params(r.controller.name, humans.default_idm))
        for (const auto& [k, v] : *human)
            p.settings.push_back({"controller-param", k + "=" + format_number(v, NumberStyle::unsigned_zero)});
    if (!r.filter) p.settings.push_back({"no-safety-filter", "true"});
    p.settings.push_back({"platoon-metrics", "true"});
    p.settings.push_back({"no-timeseries", "true"});
    if (r.vehicles == largest && !r.filter_off_rerun) p.settings.push_back({"timespace-every", format_number(kTimespaceEvery_s, NumberStyle::unsigned_zero)});
    p.settings.push_back({"seed", "0"});
    return p;
}

/// The runs: every drive x size x controller with the filter (the human IDM never has one), and
/// in the smallest platoon the filtered controllers once more without it; one point each.
void plan_runs(Plan& plan) {
    const auto& sizes = plan.sizes;
    const auto& controllers = plan.controllers;
    auto& runs = plan.runs;
    for (const auto& [label, path] : plan.drives)
        for (int n : sizes) {
            for (const auto& c : controllers) runs.push_back({label, path, n, c, c.name != "idm", false});
            if (n == sizes.front())
                for (const auto& c : controllers)
                    if (c.name != "idm") runs.push_back({label, path, n, c, false, true});
        }
    for (const auto& r : runs) plan.points.push_back(make_point(plan, r));
}

/// platoon_benchmark.csv from the merged platoon_metrics.csv rows; returns each run's metrics (by
/// run index; nullopt for a run that did not finish).
std::vector<std::optional<RunResult>> write_run_table(const Plan& plan, const CsvTable& merged, const fs::path& out_dir) {
    const auto& runs = plan.runs;
    const int av_spacing = plan.av_spacing;
    std::vector<std::optional<RunResult>> results(runs.size());
    const int col_point = merged.column("point"), col_outcome = merged.column("outcome");
    std::vector<std::string> metric_names;
    if (!merged.header.empty())
        metric_names.assign(merged.header.begin() + col_outcome + 1, merged.header.end());
    for (const auto& row : merged.rows) {
        RunResult r;
        r.outcome = row[static_cast<std::size_t>(col_outcome)];
        for (std::size_t k = 0; k < metric_names.size(); ++k)
            r.m[metric_names[k]] = cell_number(row[static_cast<std::size_t>(col_outcome) + 1 + k]);
        results[std::stoul(row[static_cast<std::size_t>(col_point)])] = r;
    }
    {
        std::vector<std::string> header = {"drive", "vehicles", "av_positions", "controller", "registry_name", "phi",
                                           "safety_filter", "point_id", "outcome"};
        header.insert(header.end(), metric_names.begin(), metric_names.end());
        std::string text = csv_line(header);
        for (const auto& row : merged.rows) {
            const Run& r = runs[std::stoul(row[static_cast<std::size_t>(col_point)])];
            std::vector<std::string> line = {r.drive, std::to_string(r.vehicles), av_positions(r.vehicles, av_spacing),
                                             r.controller.label, r.controller.name, r.controller.phi_text,
                                             r.filter ? "on" : "off", row[1], row[static_cast<std::size_t>(col_outcome)]};
            line.insert(line.end(), row.begin() + col_outcome + 1, row.end());
            text += csv_line(line);
        }
        write_file_atomically(out_dir / "platoon_benchmark.csv", text);
    }
    return results;
}

/// The Markdown and CSV tables of medians over the drives, per size x controller x filter, with
/// ratios to the human-IDM AV of the same drive and size (median of the per-drive ratios).
class MedianTables {
public:
    MedianTables(const Plan& p, const std::vector<std::optional<RunResult>>& r) : plan(p), results(r) {}

    /// The finished run of drive x size x controller label x filter, or nullptr.
    const RunResult* result_of(const std::string& drive, int n, const std::string& label, bool filter) const {
        const auto& runs = plan.runs;
        for (std::size_t i = 0; i < runs.size(); ++i)
            if (runs[i].drive == drive && runs[i].vehicles == n && runs[i].controller.label == label &&
                runs[i].filter == filter && results[i])
                return &*results[i];
        return nullptr;
    }

    /// Section n's table of medians (md) and its rows of platoon_benchmark_medians.csv (med_csv).
    void medians(std::ostream& md, std::ostream& med_csv, int n) const {
        const auto& sizes = plan.sizes;
        const auto& controllers = plan.controllers;
        const auto& drives = plan.drives;
        const int av_spacing = plan.av_spacing;
        md << "\n## " << n << " vehicles (AVs at " << (n > 2 + 3 * av_spacing ? av_positions(2 + 3 * av_spacing, av_spacing) + ", ..." : av_positions(n, av_spacing))
           << ")\n\n| AV controller | safety filter |";
        for (const auto& c : columns()) md << ' ' << c.title << " |" << (c.ratio && have_human ? " / human |" : "");
        md << " filter interventions | collisions |\n|---|---|";
        for (const auto& c : columns()) md << "---|" << (c.ratio && have_human ? "---|" : "");
        md << "---|---|\n";
        for (bool filter : {true, false})
            for (const auto& c : controllers) {
                if (!filter && (c.name == "idm" || n != sizes.front())) continue;
                const bool f = filter && c.name != "idm";
                std::vector<const RunResult*> rs;
                std::vector<const RunResult*> hs;
                for (const auto& [drive, path] : drives) {
                    rs.push_back(result_of(drive, n, c.label, f));
                    hs.push_back(result_of(drive, n, human, false));
                }
                int have = 0;
                for (auto* r : rs) have += r ? 1 : 0;
                if (have == 0) continue;
                md << "| " << c.label << " | " << (f ? "on" : "off") << " |";
                med_csv << n << ',' << csv_field(c.label) << ',' << c.phi_text << ',' << (f ? "on" : "off") << ',' << have;
                for (const auto& col : columns()) {
                    std::vector<double> v, ratio;
                    for (std::size_t d = 0; d < rs.size(); ++d) {
                        if (!rs[d]) continue;
                        v.push_back(rs[d]->get(col.key));
                        if (hs[d]) ratio.push_back(rs[d]->get(col.key) / hs[d]->get(col.key));
                    }
                    const double m = median(v), r = median(ratio);
                    md << ' ' << (col.decimals < 0 ? pct(m) : fmt(m, col.decimals)) << " |";
                    if (col.ratio && have_human) md << ' ' << fmt(r, 3) << " |";
                    med_csv << ',' << (std::isnan(m) ? "" : format_number(m, NumberStyle::unsigned_zero));
                    if (col.ratio) med_csv << ',' << (std::isnan(r) ? "" : format_number(r, NumberStyle::unsigned_zero));
                }
                double min_gap = INFINITY;
                long long interventions = 0, collisions = 0;
                for (auto* r : rs)
                    if (r) {
                        if (!std::isnan(r->get("av_min_gap_m"))) min_gap = std::min(min_gap, r->get("av_min_gap_m"));
                        interventions += static_cast<long long>(r->get("filter_interventions"));
                        collisions += static_cast<long long>(r->get("collisions"));
                    }
                std::vector<double> iv;
                for (auto* r : rs)
                    if (r) iv.push_back(r->get("filter_interventions"));
                md << ' ' << fmt(median(iv), 0) << " | " << collisions << " |\n";
                med_csv << ',' << (std::isinf(min_gap) ? "" : format_number(min_gap, NumberStyle::unsigned_zero)) << ',' << interventions << ','
                        << collisions << '\n';
            }
        md << "\n(filter interventions: median over drives; collisions: summed over drives.)\n";
    }

    /// Collisions with and without the safety filter (the smallest platoon), summed over drives.
    void collisions(std::ostream& md, int n) const {
        const auto& controllers = plan.controllers;
        const auto& drives = plan.drives;
        md << "\n### Collisions with and without the safety filter (" << n << " vehicles, summed over drives)\n\n"
           << "| AV controller | collisions with filter | runs with a collision | collisions without filter "
              "| runs with a collision | AV min gap without filter (m, min over drives) |\n|---|---|---|---|---|---|\n";
        for (const auto& c : controllers) {
            if (c.name == "idm") continue;
            long long with = 0, without = 0;
            int runs_with = 0, runs_without = 0;
            double gap = INFINITY;
            for (const auto& [drive, path] : drives) {
                if (const RunResult* r = result_of(drive, n, c.label, true)) {
                    with += static_cast<long long>(r->get("collisions"));
                    runs_with += r->get("collisions") > 0;
                }
                if (const RunResult* r = result_of(drive, n, c.label, false)) {
                    without += static_cast<long long>(r->get("collisions"));
                    runs_without += r->get("collisions") > 0;
                    if (!std::isnan(r->get("av_min_gap_m"))) gap = std::min(gap, r->get("av_min_gap_m"));
                }
            }
            md << "| " << c.label << " | " << with << " | " << runs_with << "/" << drives.size() << " | " << without
               << " | " << runs_without << "/" << drives.size() << " | " << (std::isinf(gap) ? "-" : format_fixed(gap, 2))
               << " |\n";
        }
    }

    /// Per-drive checks over phi of controllers with two or more phi values.
    void phi_checks(std::ostream& md, int n) const {
        const auto& controllers = plan.controllers;
        const auto& drives = plan.drives;
        std::map<std::string, std::vector<ControllerSpec>> by_name;
        for (const auto& c : controllers)
            if (!c.phi_text.empty()) by_name[c.name].push_back(c);
        for (auto& [name, cs] : by_name) {
            if (cs.size() < 2) continue;
            std::sort(cs.begin(), cs.end(), [](const auto& a, const auto& b) {
                return parse_angle(a.phi_text) < parse_angle(b.phi_text);
            });
            int drives_all = 0, energy_rises = 0, std_falls = 0, both = 0, below_human = 0, with_human = 0;
            std::ostringstream rows;
            for (const auto& [drive, path] : drives) {
                std::vector<const RunResult*> rs;
                for (const auto& c : cs) rs.push_back(result_of(drive, n, c.label, true));
                if (std::find(rs.begin(), rs.end(), nullptr) != rs.end()) continue;
                ++drives_all;
                bool rises = true, falls = true;
                for (std::size_t k = 1; k < rs.size(); ++k) {
                    rises = rises && rs[k]->get("av_energy_m2ps4") > rs[k - 1]->get("av_energy_m2ps4");
                    falls = falls && rs[k]->get("followers_speed_std_mps") < rs[k - 1]->get("followers_speed_std_mps");
                }
                energy_rises += rises;
                std_falls += falls;
                both += rises && falls;
                rows << "| " << drive << " |";
                for (auto* r : rs) rows << ' ' << fmt(r->get("av_energy_m2ps4"), 4) << " |";
                for (auto* r : rs) rows << ' ' << fmt(r->get("followers_speed_std_mps"), 4) << " |";
                const RunResult* h = result_of(drive, n, human, false);
                if (h) {
                    ++with_human;
                    const bool below = rs.back()->get("followers_speed_std_mps") < h->get("followers_speed_std_mps");
                    below_human += below;
                    rows << ' ' << fmt(h->get("followers_speed_std_mps"), 4) << " |";
                } else {
                    rows << " - |";
                }
                rows << (rises ? " yes" : " no") << " |" << (falls ? " yes" : " no") << " |\n";
            }
            if (drives_all == 0) continue;
            const std::string top = cs.back().phi_text;
            md << "\n### " << controller_label(name, "") << " over phi, per drive (" << n << " vehicles)\n\n| drive |";
            for (const auto& c : cs) md << " AV energy phi=" << c.phi_text << " |";
            for (const auto& c : cs) md << " followers' std phi=" << c.phi_text << " |";
            md << " followers' std, human-IDM AV | energy rises with phi | std falls with phi |\n|---|";
            for (std::size_t k = 0; k < 2 * cs.size() + 3; ++k) md << "---|";
            md << '\n' << rows.str() << "\nShare of drives: AV energy rises with phi " << energy_rises << "/" << drives_all
               << ", followers' speed std falls with phi " << std_falls << "/" << drives_all << ", both " << both << "/"
               << drives_all;
            if (with_human)
                md << "; followers' speed std at phi=" << top << " below that behind the human-IDM AV " << below_human << "/"
                   << with_human;
            md << ".\n";
        }
    }

private:
    const Plan& plan;
    const std::vector<std::optional<RunResult>>& results;
    const std::string human = controller_label("idm", "");
    const bool have_human = std::any_of(plan.controllers.begin(), plan.controllers.end(),
                                        [](const auto& c) { return c.name == "idm"; });
};

/// The time-space diagrams of the largest platoon, one colour scale for all, into out_dir/timespace
/// (`figures`: drawn into its staging folder, committed when all are there); kExitInternalError
/// when the plotter fails (its log: timespace/plot.log).
int draw_diagrams(const Plan& plan, const fs::path& out_dir, FigureFolder& figures) {
    const auto& runs = plan.runs;
    const auto& points = plan.points;
    const int largest = plan.sizes.back();
    const int av_spacing = plan.av_spacing;
    const std::string& plot_format = plan.plot_format;
    const std::string& plot_dpi = plan.plot_dpi;
    const double max_lead_speed = plan.max_lead_speed;
    int status = kExitOk;
    // One colour scale for every diagram: 0 to the fastest drive's top speed, rounded up.
    const double vmax = std::max(1.0, std::ceil(max_lead_speed));
    std::vector<std::string> cmd =
        plot_command({"time-space", "--vmin", "0", "--vmax", format_number(vmax, NumberStyle::unsigned_zero),
                      "--final-dir", figures.dir().string(), "--format", plot_format, "--dpi", plot_dpi, "--av-ids"});
    std::string ids;
    for (const auto& p : split(av_positions(largest, av_spacing))) ids += (ids.empty() ? "v" : ",v") + p;
    cmd.push_back(ids);
    int diagrams = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const Run& r = runs[i];
        const fs::path csv = out_dir / "points" / point_id(points[i]) / "timespace.csv";
        if (r.vehicles != largest || r.filter_off_rerun || !fs::exists(csv)) continue;
        cmd.insert(cmd.end(), {"--plot", csv.string(),
                               (figures.stage() / (slug(r.drive + "_" + std::to_string(r.vehicles) + "veh_" +
                                                         r.controller.label) + "." + plot_format)).string(),
                               r.drive + ", " + std::to_string(r.vehicles) + " vehicles: AVs = " + r.controller.label});
        ++diagrams;
    }
    if (diagrams) {
        const std::string log = (figures.stage() / "plot.log").string();
        if (run_process({cmd, log, /*append_log=*/true}) != 0) {
            fs::create_directories(out_dir / "timespace");
            const fs::path kept = out_dir / "timespace" / "plot.log";
            fs::copy_file(log, kept, fs::copy_options::overwrite_existing);
            std::cerr << "learn2drive platoon-benchmark: plotting failed: " << first_error_line(log) << " (log: "
                      << kept.string() << ")\n";
            status = kExitInternalError;
        } else {
            fs::remove(log);
            fs::remove(out_dir / "timespace" / "plot.log");  // an earlier drawing's failure
            figures.commit();
            std::cerr << "platoon-benchmark: " << diagrams << " time-space diagrams in "
                      << (out_dir / "timespace").string() << '\n';
        }
    }
    return status;
}

/// platoon_benchmark.md's introduction (drives, humans, AVs, definitions, runs) and the header of
/// platoon_benchmark_medians.csv.
void write_intro(std::ostream& md, std::ostream& med_csv, const Plan& plan, const SweepReport& rep,
                 const MergeReport& merge_report, double wall_s, int workers) {
    const auto& drives = plan.drives;
    const auto& runs = plan.runs;
    const int av_spacing = plan.av_spacing;
    const int largest = plan.sizes.back();
    md << "# Platoon benchmark\n\n"
       << "Drives (lead profiles): ";
    for (std::size_t d = 0; d < drives.size(); ++d) md << (d ? ", " : "") << "`" << drives[d].first << "`";
    md << ". Humans: " << (plan.idm_params.empty() ? "the default IDM set" : "`" + fs::path(plan.idm_params).filename().string() + "`")
       << " (its `*` row also drives the human-IDM AV, without safety filter). SUMO engine, seed 0"
       << (plan.duration_s > 0 ? ", at most " + format_number(plan.duration_s, NumberStyle::unsigned_zero) + " s per run" : ", whole drives")
       << ". AVs at positions " << av_positions(std::min(largest, 2 + 3 * av_spacing), av_spacing)
       << (largest > 2 + 3 * av_spacing ? ", ..." : "") << " (every " << av_spacing
       << "th vehicle from v2). FollowerStopper: r(t) = mean of its leader's measured speed over the last "
       << format_number(kFollowerStopperWindow_s, NumberStyle::unsigned_zero) << " s. Values: medians over the " << drives.size()
       << " drives; `/ human`: median over the drives of the ratio to the human-IDM AV of the same drive and size. "
          "Followers: the humans behind the first AV. Lagging: AV gap > 3 s * v + 20 m. Oscillation: RMS of a "
          "follower's speed minus its centred 30 s moving average. Runs: "
       << runs.size() << " (" << rep.finished << " run now, " << rep.skipped << " reused), " << format_fixed(wall_s, 0)
       << " s wall with " << workers << " workers.\n";
    if (!merge_report.missing.empty()) md << "\n**" << merge_report.missing.size() << " runs are missing (failed): see stderr.**\n";
    med_csv << "vehicles,controller,phi,safety_filter,drives";
    for (const auto& c : columns()) med_csv << ',' << c.key << (c.ratio ? "," + c.key + "_ratio_to_human" : "");
    med_csv << ",av_min_gap_min_over_drives_m,filter_interventions,collisions\n";
}

int platoon_benchmark_main(const std::vector<std::string>& args) {
    Plan plan;
    po::options_description desc = plan_options(plan);
    const std::string usage =
        "usage: learn2drive platoon-benchmark --out DIR [options]\n\n"
        "Runs, on every drive and platoon size, the AV controllers (human IDM without filter; FollowerStopper with\n"
        "r = mean of its leader's speed over the last 30 s; PI with saturation; linear ACC; LSTM at phi 0, pi/4,\n"
        "pi/2), and in the smallest platoon each filtered controller again without the safety filter. Resumable:\n"
        "rerun with the same --out and options to finish what is missing. Engine: SUMO.";
    po::variables_map vm;
    if (!parse_subcommand_options(args, desc, usage, vm)) return kExitOk;
    check_plan(plan);
    plan_runs(plan);
    // Every run's options as run checks them, before the first starts (a break-it review: --duration
    // 0.02, below one step, failed every run, exit 1, and wrote tables of nothing).
    check_points(plan.points, plan.out);
    const auto& runs = plan.runs;
    const auto& points = plan.points;
    const auto& sizes = plan.sizes;
    const auto& drives = plan.drives;
    const int av_spacing = plan.av_spacing;
    const std::vector<std::string> names = setting_names(points);  // option columns of the merged table

    const fs::path out_dir = plan.out;
    const auto started = std::chrono::steady_clock::now();
    {
        SweepSettings settings;
        settings.out_dir = out_dir;
        settings.learn2drive = self_executable();
        settings.workers = plan.workers ? plan.workers : default_workers();
        settings.progress = &std::cerr;
        settings.progress_bar = progress_bar(plan.progress_mode, isatty(STDERR_FILENO));
        {
            std::ostringstream listing;
            listing << "platoon-benchmark: " << runs.size() << " runs (" << drives.size() << " drives x sizes " << plan.sizes_text
                 << "; AVs every " << av_spacing << " vehicles from v2); points:\n";
            for (std::size_t i = 0; i < runs.size(); ++i)
                listing << "  point " << i << " (" << point_id(points[i]) << "): " << runs[i].drive << ", " << runs[i].vehicles
                     << " vehicles, " << runs[i].controller.label << (runs[i].filter ? "" : ", no filter") << '\n';
            std::cerr << listing.str();
        }
        const SweepReport rep = run_points(points, all_indices(points.size()), settings);
        for (const auto& f : rep.failures) std::cerr << "learn2drive platoon-benchmark: " << f << '\n';
        if (rep.interrupted_by) {
            std::cerr << "learn2drive platoon-benchmark: interrupted; finished runs are kept, rerun to resume\n";
            return 128 + rep.interrupted_by;
        }

        MergeReport merge_report;
        const CsvTable merged = merged_table(points, names, out_dir, &merge_report, "platoon_metrics.csv");
        FigureFolder figures(out_dir / "timespace");
        figures.remove_recorded();  // the diagrams of the earlier tables (other drives, controllers) go with them
        const std::vector<std::optional<RunResult>> results = write_run_table(plan, merged, out_dir);

        // Medians over the drives per size x controller x filter, with ratios to the human-IDM AV
        // of the same drive and size (median of the per-drive ratios).
        const MedianTables tables(plan, results);
        std::ostringstream md, med_csv;
        const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        write_intro(md, med_csv, plan, rep, merge_report, wall_s, settings.workers);
        for (int n : sizes) {
            tables.medians(md, med_csv, n);
            if (n == sizes.front()) tables.collisions(md, n);
            tables.phi_checks(md, n);
        }
        write_file_atomically(out_dir / "platoon_benchmark_medians.csv", med_csv.str());
        write_file_atomically(out_dir / "platoon_benchmark.md", md.str());
        std::cout << md.str();
        std::cout.flush();

        int status = rep.failed ? kExitInternalError : kExitOk;
        if (!vm.count("no-plots") && draw_diagrams(plan, out_dir, figures) != kExitOk) status = kExitInternalError;
        std::cerr << "platoon-benchmark: tables in " << (out_dir / "platoon_benchmark.md").string() << ", "
                  << (out_dir / "platoon_benchmark.csv").string() << '\n';
        return status;
    }
}

const CommandRegistrar registrar("platoon-benchmark",
                                 "AV controllers in 5- and 200-vehicle platoons behind measured drives: fuel, waves, gaps, safety",
                                 platoon_benchmark_main);

}  // namespace
}  // namespace l2d::cli
