#include "bridge/run.h"

#include "bridge/progress_sink.h"
#include "bridge/sumo_file.h"
#include "bridge/sumo_network.h"
#include "bridge/sumocfg.h"
#include "bridge/timeseries_writer.h"
#include "bridge/timespace_sink.h"
#include "common/atomic_file.h"
#include "common/build_info.h"
#include "common/checksum.h"
#include "common/error.h"
#include "common/format.h"
#include "common/signals.h"
#include "common/staged_dir.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <regex>
#include <set>

namespace l2d {
namespace fs = std::filesystem;
namespace {

/// SUMO's warnings on a user's sumocfg, in the run folder (bridge/run.h).
constexpr const char* kSumoWarningsFile = "sumo/warnings.log";

/// The "Warning:" lines of SUMO's log at `path`; the log is removed when it holds nothing.
long long count_sumo_warnings(const std::string& path) {
    std::ifstream in(path);
    long long warnings = 0, lines = 0;
    for (std::string line; std::getline(in, line); ++lines) warnings += line.rfind("Warning:", 0) == 0;
    in.close();
    std::error_code ec;
    if (lines == 0) fs::remove(path, ec);
    return warnings;
}

/// SUMO outputs a run may switch on (their files go into out_dir/sumo/<name>.xml).
const std::set<std::string> kSumoOutputs{"emission-output", "tripinfo-output", "summary-output",
                                         "netstate-dump",   "lanechange-output", "collision-output",
                                         "queue-output",    "vehroute-output", "statistic-output", "stop-output"};

std::string known_sumo_outputs() {
    std::string known;
    for (const auto& k : kSumoOutputs) known += (known.empty() ? "" : " ") + k;
    return known;
}
constexpr std::uintmax_t kMaxCopiedRoad_bytes = 64u << 20;  // a user's network larger than this is referenced, not copied
constexpr std::uint64_t kMaxIncludingFileBytes = 1ull << 30;  // a kept road file's text read for its includes

}  // namespace

bool is_sumo_output(const std::string& name) { return kSumoOutputs.count(name) > 0; }

double one_step_s(double dt_s) { return std::min(dt_s, std::round(dt_s * 1000.0) / 1000.0); }

namespace {

/// Whether keep_road's copy of the additional file `file` is its bytes: localise_kept_outputs
/// rewrites a file that declares outputs (bare file names, its layout as Boost writes it), so a
/// user's own such file in OUT/network/ would be replaced by that (a break-it review: an e1
/// detector file of the user's, network/add.xml, rewritten by the commit with file="e1.xml" for
/// "../det/e1.xml"); an earlier run's copy, rerun in place, comes back as it is.
bool kept_copy_unchanged(const fs::path& file, const fs::path& work, OutputNames& outputs) {
    try {
        // All copies in one folder, as keep_road's in network/: an output two files share keeps one
        // name (a review of the change: in a folder each, the second file's became out-2.xml).
        const fs::path copy = work / file.filename();
        fs::copy_file(file, copy, fs::copy_options::overwrite_existing);
        localise_kept_outputs(copy.string(), outputs);
        std::ifstream a(file, std::ios::binary), b(copy, std::ios::binary);
        return std::equal(std::istreambuf_iterator<char>(a), std::istreambuf_iterator<char>(),
                          std::istreambuf_iterator<char>(b), std::istreambuf_iterator<char>());
    } catch (const std::exception&) {
        return false;  // not shown to come back as it is: the check refuses it
    }
}

/// The road files keep_road copies back into OUT/network/ unchanged: a user's sumocfg files that
/// already lie there under the name keep_road gives them (the file name, unique among them), and
/// what those include below them (copied alongside), when the road is small enough to be copied,
/// network/ holds nothing else (an earlier run's copy, rerun in place) and every additional file
/// there would come back byte for byte (kept_copy_unchanged); else none.
std::set<fs::path> copied_back(const RunSpec& spec, const fs::path& network) {
    std::set<fs::path> out;
    const auto& files = spec.scenario.sumo.sumocfg_files;
    std::uintmax_t total = 0;
    std::set<std::string> names;
    std::error_code ec;
    for (const auto& f : files) {
        total += fs::file_size(f, ec);
        if (!names.insert(fs::path(f).filename().string()).second) return {};  // renamed k_NAME: not in place
    }
    if (files.empty() || total > kMaxCopiedRoad_bytes) return {};
    OutputNames outputs;  // as keep_road names the additional files' outputs, over the files in order
    std::optional<TempPath> work;
    try {
        work.emplace(make_temp_dir(temp_folder(), "l2d-kept-"));
    } catch (const std::exception&) {
        return {};  // cannot check: none counts as copied back (the check refuses them)
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
        const bool additional = i > spec.scenario.sumo.sumocfg_route_count;
        const fs::path file = fs::weakly_canonical(files[i], ec);
        if (ec || file.parent_path() != network) continue;
        if (additional && !kept_copy_unchanged(file, work->path(), outputs)) return {};
        out.insert(file);
        if (i == 0) continue;  // the network: its includes are not followed
        for (const auto& inc : included_files(files[i])) {
            const fs::path included = fs::weakly_canonical(inc, ec);
            if (ec) continue;
            if (additional && !kept_copy_unchanged(included, work->path(), outputs)) return {};
            out.insert(included);
        }
    }
    // Only a network/ that is all the run's own copy: any other file there would go with it.
    for (fs::recursive_directory_iterator it(network, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec) && !out.count(fs::weakly_canonical(it->path(), ec))) return {};
    return out;
}

}  // namespace

void check_inputs_not_replaced(const RunSpec& spec, const std::vector<NamedPath>& inputs) {
    if (spec.out_dir.empty()) return;
    std::error_code ec;
    const fs::path out = fs::weakly_canonical(fs::absolute(spec.out_dir), ec);
    if (ec) return;  // the run's own check of --out says what is wrong with it
    // What this run writes (bridge/run.h's list): the subfolders, replaced whole, then the files.
    const bool sumo = spec.engine != "euler";
    std::vector<std::string> written{"manifest.json", "summary.csv", "inputs.sum"};
    if (sumo) written.insert(written.end(), {"network", "sumo"});
    if (spec.timeseries) written.push_back("timeseries.csv");
    if (spec.timespace_every_s > 0.0) written.push_back("timespace.csv");
    if (spec.platoon_metrics) written.push_back("platoon_metrics.csv");
    if (spec.fcd) written.push_back("fcd.xml");
    if (spec.save_sumocfg) written.push_back("run.sumocfg");
    const std::set<fs::path> in_place = sumo ? copied_back(spec, out / "network") : std::set<fs::path>{};
    for (const auto& [option, path] : inputs) {
        if (path.empty()) continue;
        const fs::path input = fs::weakly_canonical(fs::absolute(path), ec);
        if (ec || in_place.count(input)) continue;  // a rerun in place copies it back as it is
        for (const std::string& entry : written) {
            const fs::path replaced = out / entry;
            const auto [end, at] = std::mismatch(replaced.begin(), replaced.end(), input.begin(), input.end());
            if (end != replaced.end()) continue;  // not at or below out/entry
            const bool folder = entry == "network" || entry == "sumo";
            throw InputError(option + ": " + path + " is inside --out's " + entry + (folder ? "/" : "") + ", which the run " +
                             (folder ? "replaces whole" : "overwrites") + " (give another --out, or move the file)");
        }
    }
}

namespace {

/// A generated scenario's vehicles as a library caller may have built or edited them (the CLI's
/// scenario options are checked on their own): unique non-empty ids, finite positions, speeds >= 0,
/// lengths > 0, valid IDM parameters, a profile for every replayed vehicle. The Euler engine took
/// duplicate ids, NaN speeds and NaN IDM parameters and ran on them.
void check_vehicles(const ScenarioSpec& scenario) {
    if (scenario.vehicles.empty()) return;
    if (!(std::isfinite(scenario.road_length_m) && scenario.road_length_m > 0.0))
        throw InputError("scenario " + scenario.name + ": road length " + format_number(scenario.road_length_m) +
                         " m must be finite and > 0");
    std::set<std::string> ids;
    for (const VehicleSpec& v : scenario.vehicles) {
        const std::string where = "scenario " + scenario.name + ": vehicle '" + v.id + "': ";
        if (v.id.empty()) throw InputError("scenario " + scenario.name + ": a vehicle without an id");
        if (!ids.insert(v.id).second) throw InputError(where + "id listed twice");
        if (!std::isfinite(v.position_m)) throw InputError(where + "position " + format_number(v.position_m) + " m is not finite");
        if (!(std::isfinite(v.speed_mps) && v.speed_mps >= 0.0))
            throw InputError(where + "speed " + format_number(v.speed_mps) + " m/s must be finite and >= 0");
        if (!(std::isfinite(v.length_m) && v.length_m > 0.0))
            throw InputError(where + "length " + format_number(v.length_m) + " m must be finite and > 0");
        if ((v.role == Role::Lead || v.role == Role::Replay) && !v.profile) throw InputError(where + "no speed profile to replay");
        try {
            validate(v.idm);
        } catch (const ControllerError& e) {
            throw InputError(where + "IDM parameters: " + e.what());
        }
    }
}

void check_spec(const RunSpec& spec) {
    (void)EngineRegistry::instance().at(spec.engine);  // "--engine: unknown engine ..." before the run, for a check too
    check_vehicles(spec.scenario);
    {
        const SumoRoad& road = spec.scenario.sumo;
        std::vector<NamedPath> files{{"--sumocfg", road.sumocfg}};
        for (const auto& f : road.sumocfg_files) files.push_back({"a file of --sumocfg", f});
        for (const auto& f : road.sumocfg_other_inputs) files.push_back({"a file of --sumocfg", f});
        check_inputs_not_replaced(spec, files);
    }
    const bool sumo = spec.engine != "euler";
    if (!sumo && (spec.fcd || !spec.sumo_outputs.empty() || spec.save_sumocfg || spec.engine_options.gui))
        throw InputError("--fcd-output/--sumo-output/--save-sumocfg/--gui: only with --engine sumo");
    if (spec.platoon_metrics && spec.scenario.on_sumo_road())
        throw InputError("--platoon-metrics: only for the generated single-lane scenarios (platoon, ring)");
    for (auto it = spec.sumo_outputs.begin(); it != spec.sumo_outputs.end(); ++it) {
        if (!kSumoOutputs.count(*it))
            throw InputError("--sumo-output: unknown SUMO output '" + *it + "' (known: " + known_sumo_outputs() + ")");
        // SUMO's own message blamed the sumocfg ("already set"; a break-it review).
        if (std::find(spec.sumo_outputs.begin(), it, *it) != it) throw InputError("--sumo-output: " + *it + " is given twice");
    }
    if (spec.out_dir.empty() && (spec.fcd || !spec.sumo_outputs.empty() || spec.save_sumocfg))
        throw InputError("--out: required for SUMO output files");
    if (!(spec.timeseries_every_s >= 0.0) || !std::isfinite(spec.timeseries_every_s))
        throw InputError("--timeseries-dt: must be >= 0 s");
    // A SUMO road may have no duration (0: until its network is empty); NaN, inf or < 0 would
    // never reach the loop's last tick.
    if (!std::isfinite(spec.scenario.duration_s) || spec.scenario.duration_s < 0.0)
        throw InputError("--duration: " + format_number(spec.scenario.duration_s) + " s must be finite and >= 0");
    // What the CLI refuses, for a library caller too (a review of building on it: NaN noise ran as
    // none, a seed above SUMO's int failed inside SUMO, 1e300 s ran until killed, an empty
    // scenario gave exit 0 with no tick).
    const double requested_dt_s = spec.engine_options.requested_dt_s;
    if (!(requested_dt_s > 0.0) || !std::isfinite(requested_dt_s))
        throw InputError("--step-length: " + format_number(requested_dt_s) + " s must be finite and > 0");
    // (learn2drive run checks it first, naming where the duration and the step came from.)
    const double duration_s = spec.scenario.duration_s;
    if (duration_s > 0 && duration_s < one_step_s(requested_dt_s))
        throw InputError("--duration: " + format_number(duration_s) + " s is shorter than one step (" +
                         format_significant(requested_dt_s, 6) + " s)");
    if (spec.scenario.duration_s / requested_dt_s > 2e8)
        throw InputError("--duration: " + format_number(spec.scenario.duration_s) + " s at --step-length " +
                         format_number(requested_dt_s) + " s is more than 200,000,000 ticks");
    if (!(spec.loop.av_activation_s >= 0.0) || !std::isfinite(spec.loop.av_activation_s))
        throw InputError("--av-start: " + format_number(spec.loop.av_activation_s) + " s must be finite and >= 0");
    if (!(spec.loop.sensor_noise_std >= 0.0) || !std::isfinite(spec.loop.sensor_noise_std))
        throw InputError("--sensor-noise: " + format_number(spec.loop.sensor_noise_std) + " must be finite and >= 0");
    for (const unsigned long long seed : {spec.loop.seed, spec.engine_options.seed})
        if (seed > kMaxSeed)
            throw InputError("--seed: " + std::to_string(seed) + " is above " + std::to_string(kMaxSeed) + " (SUMO's seed is an int)");
    if (spec.scenario.vehicles.empty() && !spec.scenario.on_sumo_road())
        throw InputError("scenario " + spec.scenario.name + ": no vehicles, and no SUMO road to bring them");
    const double from_s = spec.loop.metrics_from_s;
    if (!std::isfinite(from_s) || from_s < 0.0 || (duration_s > 0.0 && from_s >= duration_s))
        throw InputError("--metrics-from: " + format_number(from_s) + " s must be finite, >= 0 and below the duration" +
                         (duration_s > 0.0 ? " (" + format_number(duration_s) + " s)" : std::string()));
}

/// One AV's controller, the error naming --controller.
std::unique_ptr<CarFollowingController> make_controller(const std::string& name, const ControllerConfig& config) {
    try {
        return ControllerRegistry::instance().create(name, config);
    } catch (const ControllerError& e) {
        throw InputError("--controller " + name + ": " + e.what());
    }
}

/// The human parameters of an AV for av_controller_config: a generated scenario's AV (av set) its
/// own, a SUMO road's AV (av nullptr) the road's '*' row (road_human), if it has one.
const IdmParams* human_of(const VehicleSpec* av, const std::optional<IdmParams>& road_human) {
    if (av != nullptr) return &av->idm;
    return road_human ? &*road_human : nullptr;
}

AvControllerMaker controller_maker(const RunSpec& spec) {
    // Check the name and every AV's parameters once now, so a typo fails before the engine starts.
    const ControllerRegistry& registry = ControllerRegistry::instance();
    if (!spec.controller_config.model_path.empty() && registry.contains(spec.controller) &&
        !registry.reads_model_file(spec.controller))
        throw InputError("--model: " + registry.no_model_file_message(spec.controller));
    make_controller(spec.controller, spec.controller_config);
    const std::optional<IdmParams>& road_human = spec.scenario.sumo.human_idm;
    const auto check = [&](const VehicleSpec* av) {
        const ControllerConfig config = av_controller_config(spec.controller, spec.controller_config, human_of(av, road_human));
        if (config.params != spec.controller_config.params) make_controller(spec.controller, config);
    };
    if (spec.scenario.on_sumo_road()) check(nullptr);
    for (const VehicleSpec& v : spec.scenario.vehicles)
        if (v.role == Role::Av) check(&v);
    return [name = spec.controller, config = spec.controller_config, road_human](const VehicleSpec* av) {
        return make_controller(name, av_controller_config(name, config, human_of(av, road_human)));
    };
}

/// The manifest's record of the parameters each AV's controller was built with (after
/// av_controller_config): "v2: a_max_mps2=1 b_mps2=1.5 ...; v5: ..." on a generated scenario,
/// "*: ..." (every AV alike) on a SUMO road; "defaults" for an AV without any; "" without AVs.
std::string av_controller_params_text(const RunSpec& spec) {
    const auto entry = [&](const std::string& who, const VehicleSpec* av) {
        const ControllerConfig config =
            av_controller_config(spec.controller, spec.controller_config, human_of(av, spec.scenario.sumo.human_idm));
        std::string text = who + ":";
        for (const auto& [key, value] : config.params) text += " " + key + "=" + format_number(value);
        return config.params.empty() ? text + " defaults" : text;
    };
    if (spec.scenario.on_sumo_road()) return spec.scenario.av_rule.any() ? entry("*", nullptr) : "";
    std::string text;
    for (const VehicleSpec& v : spec.scenario.vehicles)
        if (v.role == Role::Av) text += (text.empty() ? "" : "; ") + entry(v.id, &v);
    return text;
}

/// The road files a run kept in its folder, by role (names relative to the run folder).
struct KeptRoad {
    std::string net;
    std::vector<std::string> routes, additional;
    bool empty() const { return net.empty(); }
};

/// `files` (the network, then `routes` route files, then additional files) by role.
KeptRoad road_by_role(const std::vector<std::string>& files, std::size_t routes) {
    KeptRoad road;
    if (files.empty()) return road;
    road.net = files.front();
    const auto first_additional = files.begin() + 1 + static_cast<std::ptrdiff_t>(std::min(routes, files.size() - 1));
    road.routes.assign(files.begin() + 1, first_additional);
    road.additional.assign(first_additional, files.end());
    return road;
}

/// The relative hrefs of SUMO's <include href="..."/> elements in `text` (absolute ones resolve from
/// anywhere and need no copy).
std::vector<std::string> relative_includes(const std::string& text) {
    std::vector<std::string> out;
    for (const auto& href : include_hrefs(text))
        if (!fs::path(href).is_absolute()) out.push_back(href);
    return out;
}

/// Copies `from` to `to` and, for a route or additional file, the files it includes below its own
/// folder to the same place beside the copy (a user's vTypes in types/vt.xml: without them the
/// kept road did not load). An include outside that folder is left out, with a note on stderr.
/// An additional file's copy (`outputs` not null) has its outputs written beside it
/// (localise_kept_outputs), and so have the files it includes.
void copy_road_file(const fs::path& from, const fs::path& to, bool follow_includes, OutputNames* outputs, int depth = 0) {
    std::error_code ec;
    fs::create_directories(to.parent_path(), ec);
    fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
    if (ec) throw OutputError("--out: cannot keep the road file " + from.filename().string() + ": " + ec.message());
    if (outputs != nullptr) {
        try {
            localise_kept_outputs(to.string(), *outputs);
        } catch (const std::exception& e) {  // the run is done: its result is kept either way
            std::cerr << "learn2drive run: " << to.string() << ": its outputs are not moved beside it (" << e.what() << ")\n";
        }
    }
    if (!follow_includes || depth > 8) return;
    std::string text;
    try {
        text = read_sumo_file(from.string(), kMaxIncludingFileBytes, "road file");  // plain or gzipped
    } catch (const std::exception& e) {  // the run is done: a file SUMO read is kept without its includes
        std::cerr << "learn2drive run: " << e.what() << ": the files it includes are not kept\n";
        return;
    }
    for (const auto& href : relative_includes(text)) {
        const fs::path rel = fs::path(href).lexically_normal();
        if (rel.empty() || *rel.begin() == "..") {
            std::cerr << "learn2drive run: " << from.string() << " includes " << href
                      << ", outside its folder: not kept in network/ (run.sumocfg needs it there)\n";
            continue;
        }
        // Never fatal: the run is done, and an href in an XML comment names no file SUMO read.
        if (std::error_code missing; !fs::is_regular_file(from.parent_path() / rel, missing)) {
            std::cerr << "learn2drive run: " << from.string() << " includes " << href << ", which is not a file: not kept\n";
            continue;
        }
        copy_road_file(from.parent_path() / rel, to.parent_path() / rel, true, outputs, depth + 1);
    }
}

/// Copies the road files the engine used into dir/network/ (with what they include); returns
/// their names there. A user's road files larger than kMaxCopiedRoad_bytes in all are not copied
/// (nothing kept). Two files of one name from different folders get a numbered name.
KeptRoad keep_road(const ScenarioSpec& scenario, const Engine& engine, const std::string& dir) {
    std::vector<std::string> files = engine.road_files();  // a generated road: the network, then its routes
    std::size_t routes = files.empty() ? 0 : files.size() - 1;
    if (!scenario.sumo.sumocfg.empty()) {
        files = scenario.sumo.sumocfg_files;
        routes = scenario.sumo.sumocfg_route_count;
        std::uintmax_t total = 0;
        std::error_code ec;
        for (const auto& f : files) total += fs::file_size(f, ec);
        if (total > kMaxCopiedRoad_bytes) return {};
    }
    if (files.empty()) return {};
    const fs::path net = fs::path(dir) / "network";
    std::error_code ec;
    fs::create_directories(net, ec);
    if (ec) throw OutputError("--out: cannot create " + net.string() + ": " + ec.message());
    std::set<std::string> names;
    std::vector<std::string> kept;
    OutputNames outputs;
    for (std::size_t i = 0; i < files.size(); ++i) {
        std::string name = fs::path(files[i]).filename().string();
        for (int k = 2; !names.insert(name).second; ++k) name = std::to_string(k) + "_" + fs::path(files[i]).filename().string();
        copy_road_file(files[i], net / name, i > 0, i > routes ? &outputs : nullptr);
        kept.push_back("network/" + name);
    }
    return road_by_role(kept, routes);
}

/// A vType or id the AV rule names that no vehicle had is the user's mistake (a typo would
/// otherwise give a run without AVs): InputError, before anything is committed. Except for ids
/// while vehicles were still due to depart at the run's end (`all_departed` false:
/// Engine::departures_due; vehicles still driving do not count) and other AVs
/// drove: a listed vehicle may depart after the end (a break-it review's `--av-ids car.0,car.50
/// --duration 20` simulated the run and then threw it away), so the run is kept and the ids that
/// did not enter are returned ("" when every one did), for a warning and the manifest.
std::string check_av_rule_matched(const ScenarioSpec& scenario, const VehicleTable& vehicles, double end_s,
                                  bool all_departed) {
    const AvRule& rule = scenario.av_rule;
    if (!scenario.on_sumo_road()) return "";
    if (!rule.vtype.empty()) {
        std::set<std::string> seen;
        for (const auto& v : vehicles) seen.insert(v.type);
        if (!seen.count(rule.vtype)) {
            std::string list;
            for (const auto& t : seen) list += (list.empty() ? "" : " ") + t;
            throw InputError("--av-type " + rule.vtype + ": no vehicle of this vType entered the network (vTypes seen: " +
                             (list.empty() ? "none" : list) + "; a vTypeDistribution's id is not a vType: name one of its vTypes)");
        }
    }
    std::string missing;
    for (const auto& id : rule.ids) {
        bool found = false;
        for (const auto& v : vehicles) found = found || v.id == id;
        if (!found) missing += (missing.empty() ? "" : ",") + id;
    }
    if (missing.empty()) return "";
    const bool any_av = std::any_of(vehicles.begin(), vehicles.end(), [](const VehicleInfo& v) { return v.role == Role::Av; });
    // The run's clock starts at 0 at the sumocfg's begin, and SUMO never inserts a vehicle departing
    // before it (a break-it review: "t = 200 s" of a run from 50 s to 250 s, and no word of begin).
    const double begin_s = scenario.sumo.begin_s;
    const std::string before_begin =
        begin_s != 0.0 ? "; a vehicle departing before the sumocfg's begin, " + format_number(begin_s) + " s, never enters" : "";
    if (all_departed) throw InputError("--av-ids: no vehicle with id " + missing + " entered the network" + before_begin);
    if (!any_av)
        throw InputError("--av-ids: no vehicle with id " + missing + " entered the network before the run's end (t = " +
                         format_number(end_s) + " s" +
                         (begin_s != 0.0 ? " after begin, SUMO time " + format_number(begin_s + end_s) + " s" : std::string()) +
                         before_begin + "; more vehicles were due to depart)");
    return missing;
}

/// A --penetration that drew no AV on a SUMO road gives a run of humans alone labelled with it (a
/// break-it review: 0.05 among 6 vehicles, exit 0 without a word): said on stderr.
void warn_if_no_av_drawn(const ScenarioSpec& scenario, const VehicleTable& vehicles) {
    const AvRule& rule = scenario.av_rule;
    if (!scenario.on_sumo_road() || !rule.ids.empty() || !(rule.penetration > 0.0)) return;
    if (std::any_of(vehicles.begin(), vehicles.end(), [](const VehicleInfo& v) { return v.role == Role::Av; })) return;
    const auto among = std::count_if(vehicles.begin(), vehicles.end(),
                                     [&](const VehicleInfo& v) { return rule.draws_among(v.type, v.vclass); });
    std::cerr << "learn2drive run: --penetration " << format_number(rule.penetration) << " drew no AV among " << among
              << " vehicle(s)" << (rule.vtype.empty() ? " it draws from (no emergency, two-wheeled or rail vehicles)" : " of vType " + rule.vtype)
              << ": the run has humans only\n";
}

void print_outcome(const RunResult& r, const std::string& out_dir) {
    if (r.summary.size() <= 60) {
        std::cout << format_summary_table(r.summary);
    } else {
        long long avs = 0;
        for (const auto& v : r.summary) avs += v.role == Role::Av;
        std::cout << r.summary.size() << " vehicles (" << avs << " AVs); per-vehicle figures in summary.csv\n";
    }
    if (!out_dir.empty()) std::cout << "outputs: " << out_dir << "\n";
    std::cout.flush();  // in a sweep point's log even if the process dies on its way out
}


/// The engine's options for this run: its work folder, and SUMO output files into the stage.
EngineOptions engine_options(const RunSpec& spec, const std::string& stage, const std::string& scratch) {
    EngineOptions eopt = spec.engine_options;
    if (eopt.work_dir.empty()) eopt.work_dir = scratch;
    if (spec.fcd) eopt.fcd_output = stage + "/fcd.xml";
    const bool user_cfg = !spec.scenario.sumo.sumocfg.empty() && !stage.empty();
    if (!spec.sumo_outputs.empty() || user_cfg) fs::create_directories(stage + "/sumo");
    const auto file_of = [&](const std::string& name) { return stage + "/sumo/" + sumo_output_file(name); };
    // SUMO's outputs that a switch alone turns on write by default into the working folder
    // (ssm_<vehicle>.xml per SSM device, state_<time>.xml.gz for save-state.times): into the stage
    // instead, unless the sumocfg names them (redirected below). sumo/ goes again when empty.
    if (!stage.empty() && spec.engine != "euler") {
        fs::create_directories(stage + "/sumo");
        for (const char* name : {"device.ssm.file", "save-state.prefix"}) {
            const auto& set = spec.scenario.sumo.sumocfg_outputs;
            if (std::find(set.begin(), set.end(), name) == set.end())
                eopt.extra_args.insert(eopt.extra_args.end(), {std::string("--") + name, file_of(name)});
        }
    }
    for (const auto& name : spec.sumo_outputs) {
        eopt.extra_args.push_back("--" + name);
        eopt.extra_args.push_back(file_of(name));
        if (name == "tripinfo-output") eopt.extra_args.insert(eopt.extra_args.end(), {"--tripinfo-output.write-unfinished", "true"});
    }
    if (user_cfg) {
        // The sumocfg's own outputs, into the stage (SUMO's command line overrides its configuration).
        for (const auto& name : spec.scenario.sumo.sumocfg_outputs) {
            const bool given = std::find(spec.sumo_outputs.begin(), spec.sumo_outputs.end(), name) != spec.sumo_outputs.end();
            if (given || (name == "fcd-output" && spec.fcd)) continue;
            eopt.extra_args.insert(eopt.extra_args.end(), {"--" + name, file_of(name)});
        }
        eopt.error_log = stage + "/" + kSumoWarningsFile;
        // A sumocfg's output-prefix renamed every output and SUMO's log (a break-it review: no
        // sumo/tripinfo.xml, and the warnings were neither counted nor said): the files keep their names.
        eopt.extra_args.insert(eopt.extra_args.end(), {"--output-prefix", ""});
        // A sumocfg's random=true seeded SUMO from the clock, so that the same run with the seed in
        // its manifest gave other results (a break-it review): the run's seed holds.
        eopt.extra_args.insert(eopt.extra_args.end(), {"--random", "false"});
        // The outputs its additional files declare (detectors, meanData), into the stage too:
        // rewritten copies in the scratch folder replace them on SUMO's command line.
        const auto& files = spec.scenario.sumo.sumocfg_files;
        const std::size_t first_additional = std::min(files.size(), 1 + spec.scenario.sumo.sumocfg_route_count);
        std::vector<std::string> additional;
        OutputNames names;
        bool redirected = false;
        for (std::size_t k = first_additional; k < files.size(); ++k) {
            const std::string copy = scratch + "/additional-" + std::to_string(k) + "-" + fs::path(files[k]).filename().string();
            additional.push_back(redirect_additional_outputs(files[k], stage + "/sumo", copy, names));
            redirected = redirected || additional.back() != files[k];
        }
        if (redirected) eopt.extra_args.insert(eopt.extra_args.end(), {"--additional-files", sumo_file_list(additional)});
    }
    return eopt;
}

void print_start(const RunSpec& spec, const Engine& engine) {
    const double dt = engine.dt_s();
    std::cout << "learn2drive run: " << spec.scenario.name;
    if (!spec.scenario.on_sumo_road()) std::cout << " with " << spec.scenario.size() << " vehicles";
    std::cout << ", engine " << engine.name() << ", dt = " << dt << " s";
    if (spec.scenario.duration_s > 0) std::cout << ", " << std::llround(spec.scenario.duration_s / dt) << " ticks";
    // A sumocfg without an end runs as SUMO does, until its network is empty: forever if a vehicle
    // never leaves (parked, a stop without end); said, with what bounds it.
    else std::cout << ", until the network is empty (no end; --duration bounds it)";
    std::cout << std::endl;  // flushed: a log or a pipe shows the run has started
}

/// The run's sinks: the summary always, the file writers when there is a stage, the caller's own.
struct RunSinks {
    RunSinks(const RunSpec& spec, const CoSimulation& sim, const Engine& engine, const std::string& stage)
        : summary(sim.vehicles(), engine.dt_s(), engine.has_fuel_model(), spec.loop.metrics_from_s) {
        const double dt = engine.dt_s();
        const bool lanes = engine.max_lanes() > 1 || spec.scenario.on_sumo_road();
        all.push_back(&summary);
        if (!stage.empty() && spec.timeseries)
            all.push_back(&timeseries.emplace(stage + "/timeseries.csv", sim.vehicles(), lanes, spec.timeseries_every_s));
        if (spec.platoon_metrics) all.push_back(&platoon.emplace(spec.scenario, dt, engine.has_fuel_model()));
        if (!stage.empty() && spec.timespace_every_s > 0)
            all.push_back(&timespace.emplace(stage + "/timespace.csv", sim.vehicles(), spec.scenario, lanes,
                                             spec.timespace_every_s));
        if (spec.extra_sinks)
            for (MetricsSink* s : spec.extra_sinks(sim.vehicles(), dt)) all.push_back(s);
        if (spec.print && isatty(STDERR_FILENO)) all.push_back(&progress.emplace(std::cerr, spec.scenario.duration_s));
    }
    SummaryAccumulator summary;
    std::optional<ProgressSink> progress;
    std::optional<TimeseriesWriter> timeseries;
    std::optional<PlatoonMetricsSink> platoon;
    std::optional<TimeSpaceSink> timespace;
    std::vector<MetricsSink*> all;
};

/// OUT/run.sumocfg over the road files kept in OUT/network/ (names relative to the run folder).
/// A user's road too large to keep (keep_road) is named where it is, by absolute path: the run's
/// result is kept either way.
void write_run_sumocfg(const std::string& path, KeptRoad kept, const ScenarioSpec& scenario, double dt_s,
                       unsigned long long seed) {
    if (kept.empty()) kept = road_by_role(scenario.sumo.sumocfg_files, scenario.sumo.sumocfg_route_count);
    if (kept.empty()) throw OutputError("--save-sumocfg: the run's network could not be kept beside its outputs");
    // The run's own begin (a user's .sumocfg may start later than 0: the same vehicles depart then).
    const double begin_s = scenario.sumo.begin_s;
    write_sumocfg(path, kept.net, kept.routes, kept.additional, begin_s, begin_s + scenario.duration_s, dt_s,
                  {{"seed", std::to_string(seed)}});
}

/// The checksum lines of the run's input files (bridge/run.h's inputs.sum), taken before the
/// engine reads them; a file that cannot be read is left out (its line empty).
std::vector<std::string> input_checksum_lines(const std::vector<std::string>& files) {
    std::vector<std::string> lines(files.size());
    for (std::size_t k = 0; k < files.size(); ++k)
        if (!checksum_line_of(files[k], files[k], lines[k])) lines[k].clear();
    return lines;
}

/// The input files whose checksum differs now from `at_start` (input_checksum_lines), comma-separated.
/// A break-it review edited a sweep point's route file while the point ran: inputs.sum, taken at the
/// run's end, recorded the new file while the results were those of the old one, and the resume and
/// --merge took the point as up to date.
std::string inputs_changed_during_run(const std::vector<std::string>& files, const std::vector<std::string>& at_start) {
    std::string changed;
    const std::vector<std::string> now = input_checksum_lines(files);
    for (std::size_t k = 0; k < files.size(); ++k)
        if (now[k] != at_start[k]) changed += (changed.empty() ? "" : ",") + files[k];
    return changed;
}

/// stage/inputs.sum (bridge/run.h): the checksums of the run's input files as the run read them
/// (at its start; one changed during the run then reads as changed to a sweep, which re-runs it).
void write_inputs_record(const std::string& path, const std::vector<std::string>& lines) {
    std::string text = std::string(kRunInputsMagic) + "\n";
    for (const auto& line : lines)
        if (!line.empty()) text += line + "\n";
    write_file_atomically(path, text);
}

/// Every output file but the manifest, into the stage.
void write_outputs(const RunSpec& spec, const RunResult& result, RunSinks& sinks, const std::string& stage,
                   const KeptRoad& kept, unsigned long long seed, const std::vector<std::string>& inputs_at_start) {
    if (sinks.timeseries) sinks.timeseries->commit();
    if (sinks.timespace) sinks.timespace->commit();
    if (sinks.platoon) write_platoon_metrics_csv(stage + "/platoon_metrics.csv", *result.platoon);
    write_summary_csv(stage + "/summary.csv", result.summary);
    if (spec.save_sumocfg) write_run_sumocfg(stage + "/run.sumocfg", kept, spec.scenario, result.dt_s, seed);
    if (!spec.input_files.empty()) write_inputs_record(stage + "/inputs.sum", inputs_at_start);
}

/// What run() itself records in the manifest, after the command's own options and fields.
void add_run_fields(Manifest& m, const RunSpec& spec, const RunResult& result, const std::string& started) {
    // The build's commit, for every caller (an in-process run had none): after the command's
    // "program" field where it has one.
    const bool has_program = !m.fields.empty() && m.fields.front().first == "program";
    m.fields.insert(m.fields.begin() + (has_program ? 1 : 0), {"git_commit", build_git_commit()});
    m.fields.insert(m.fields.end(), {{"engine", result.engine_name},
                                     {"engine_version", result.engine_version},
                                     {"scenario", spec.scenario.name},
                                     {"sumocfg", spec.scenario.sumo.sumocfg},
                                     {"controller", spec.controller},
                                     {"av_controller_params", av_controller_params_text(spec)},
                                     {"start_time", started},
                                     {"end_time", utc_now_iso8601()},
                                     {"outcome", result.outcome}});
    long long avs = 0;
    for (const auto& v : result.vehicles) avs += v.role == Role::Av;
    const double dt = result.dt_s;
    m.numbers.insert(m.numbers.end(), {{"dt_s", dt},
                                       {"seed", static_cast<double>(spec.loop.seed)},
                                       {"phi_rad", spec.controller_config.phi_rad},
                                       // To the nanosecond: 2889 ticks of 0.1 s read 288.90000000000003 (a break-it review).
                                       {"duration_s", std::round(static_cast<double>(result.loop.ticks) * dt * 1e9) / 1e9},
                                       {"metrics_from_s", spec.loop.metrics_from_s},
                                       {"ticks", static_cast<double>(result.loop.ticks)},
                                       {"vehicles", static_cast<double>(result.vehicles.size())},
                                       {"avs", static_cast<double>(avs)},
                                       {"av_leader_changes", static_cast<double>(result.loop.leader_changes)},
                                       {"collisions", static_cast<double>(result.loop.total_collisions())}});
}

}  // namespace

std::vector<std::string> write_scenario_sources(const ScenarioSpec& scenario, const std::string& dir) {
    if (!scenario.sumo.sumocfg.empty())
        throw InputError("--write-sumo-sources: the scenario is the user's own SUMO configuration; nothing to write");
    // Made after that check (a break-it review: the refused case left an empty DIR behind).
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw OutputError("--write-sumo-sources: cannot create " + dir + ": " + ec.message());
    SumoFiles files;
    if (scenario.on_sumo_road()) {
        files = write_sumo_road_sources(scenario, dir);
    } else {
        files = write_network_sources(scenario, dir);
        write_routes(scenario, files);
    }
    std::vector<std::string> written{files.nodes, files.edges, files.routes};
    if (!files.connections.empty()) written.push_back(files.connections);
    return written;
}

ControllerConfig av_controller_config(const std::string& controller, const ControllerConfig& config,
                                      const IdmParams* human) {
    if (human == nullptr) return config;
    auto human_params = ControllerRegistry::instance().human_params(controller, *human);
    if (!human_params) return config;
    ControllerConfig human_av = config;
    human_av.params = std::move(*human_params);
    for (const auto& [key, value] : config.params) human_av.params[key] = value;  // the explicit ones win
    return human_av;
}

namespace {
RunResult run_staged(RunSpec& spec, const AvControllerMaker& maker, StagedDir* staged);
}  // namespace

std::string default_av_controller(const ScenarioSpec& scenario) {
    return scenario.on_sumo_road() ? "idm_sumo" : "idm";
}

std::vector<std::string> default_av_controllers() { return {"idm", "idm_sumo"}; }

void check_run(RunSpec spec) {
    if (spec.controller.empty()) spec.controller = default_av_controller(spec.scenario);
    check_spec(spec);
    (void)controller_maker(spec);
    (void)temp_folder();  // where run_staged makes its scratch folder
}

RunResult run(RunSpec spec) {
    if (spec.controller.empty()) spec.controller = default_av_controller(spec.scenario);
    // SIGINT, SIGTERM, SIGHUP: the loop throws Interrupted at its next tick; the staging and
    // scratch folders (and SUMO) are cleaned up as the exception unwinds; exit 128 + signal.
    const InterruptScope interrupts;
    check_spec(spec);
    const AvControllerMaker maker = controller_maker(spec);
    std::optional<StagedDir> staged;
    if (!spec.out_dir.empty()) staged.emplace(spec.out_dir);
    try {
        return run_staged(spec, maker, staged ? &*staged : nullptr);
    } catch (const OutputError& e) {
        if (!staged) throw;
        // Name the user's --out, not the private staging folder the file was being written in.
        std::string message = e.what();
        for (auto at = message.find(staged->path()); at != std::string::npos;
             at = message.find(staged->path(), at + spec.out_dir.size()))
            message.replace(at, staged->path().size(), spec.out_dir);
        throw OutputError(message);
    }
}

namespace {

RunResult run_staged(RunSpec& spec, const AvControllerMaker& maker, StagedDir* staged) {
    const std::string stage = staged ? staged->path() : "";
    // Scratch folder for generated files (SUMO networks), removed with everything in it; the ones
    // killed runs left behind go first (make_scratch_dir).
    const TempPath scratch(make_scratch_dir(temp_folder(), "l2d-run-"));
    const EngineOptions eopt = engine_options(spec, stage, scratch.path().string());
    std::unique_ptr<Engine> engine = EngineRegistry::instance().create(spec.engine, eopt);
    CoSimulation sim(spec.scenario, *engine, maker, spec.loop);
    const std::string started = utc_now_iso8601();
    const std::vector<std::string> inputs_at_start = staged ? input_checksum_lines(spec.input_files) : std::vector<std::string>{};
    sim.load();
    // The road files as the engine read them (copied now, not at the end: an edit during the run).
    KeptRoad kept;
    if (staged) kept = keep_road(spec.scenario, *engine, stage);
    const double dt = engine->dt_s();
    if (spec.print) print_start(spec, *engine);
    RunSinks sinks(spec, sim, *engine, staged ? stage : "");

    RunResult result;
    result.loop = sim.run(sinks.all);
    const double end_s = std::round(engine->time_s() * 10.0) / 10.0;  // to 0.1 s for the messages (9.999 at dt 0.033 s)
    result.av_ids_not_seen = check_av_rule_matched(spec.scenario, sim.vehicles(), end_s, !engine->departures_due());
    if (!result.av_ids_not_seen.empty()) {
        spec.manifest.fields.emplace_back("av_ids_not_seen", result.av_ids_not_seen);
        if (spec.print)
            std::cerr << "learn2drive run: --av-ids: " << result.av_ids_not_seen << " did not enter the network before "
                      << "the run's end (t = " << format_number(end_s) << " s); the run is kept with the AVs that did\n";
    }
    if (spec.print) warn_if_no_av_drawn(spec.scenario, sim.vehicles());
    result.dt_s = dt;
    result.engine_name = engine->name();
    result.engine_version = engine->version();
    engine->close();
    result.vehicles = sim.vehicles();
    result.summary = sinks.summary.finish(result.loop.window_interventions, result.loop.collisions);
    if (sinks.platoon) result.platoon = sinks.platoon->finish(result.loop.interventions, result.loop.collisions);
    const long long collisions = result.loop.total_collisions();
    result.outcome = collisions ? "collision" : "ok";
    result.exit_code = collisions ? kExitCollision : kExitOk;

    if (!eopt.error_log.empty()) result.sumo_warnings = count_sumo_warnings(eopt.error_log);
    if (staged) {
        std::error_code ec;
        fs::remove(stage + "/sumo", ec);  // only if empty: no output and no warnings
    }
    if (staged) {
        // An input edited while the run ran: its outputs may mix both versions (SUMO reads route
        // files as it goes). Said, and recorded; inputs.sum keeps the version at the start.
        if (const std::string changed = inputs_changed_during_run(spec.input_files, inputs_at_start); !changed.empty()) {
            spec.manifest.fields.emplace_back("inputs_changed_during_run", changed);
            if (spec.print)
                std::cerr << "learn2drive run: " << changed << " changed while the run ran: its outputs may mix both "
                          << "versions (inputs.sum records the input as it was at the start, so a sweep re-runs it)\n";
        }
        write_outputs(spec, result, sinks, stage, kept, eopt.seed, inputs_at_start);
        add_run_fields(spec.manifest, spec, result, started);
        write_manifest(stage + "/manifest.json", spec.manifest);
        staged->commit();
    }
    if (spec.print) print_outcome(result, spec.final_out_dir.empty() ? spec.out_dir : spec.final_out_dir);
    return result;
}

}  // namespace

}  // namespace l2d
