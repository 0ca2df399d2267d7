// `learn2drive ring-benchmark`: the SVO AV against FollowerStopper, PI with saturation and a human
// driver on the stop-and-go rings (see tools/ring/ring_benchmark.h). Writes to --out DIR:
//   ring_benchmark_runs.csv   one row per ring, engine, controller and seed
//   ring_benchmark.csv / .md  mean and standard deviation over the seeds
//   timespace/*.csv, *.png    time-space diagrams (--plot-format) (first seed) on one speed colour scale, drawn by
//                             tools/plot/l2d_plot.py time-space
// all at once when the benchmark has finished (a staging folder made DIR: common/staged_dir.h).
#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/data_path.h"
#include "common/format.h"
#include "common/error.h"
#include "common/process.h"
#include "common/signals.h"
#include "common/staged_dir.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/options_text.h"
#include "tools/learn2drive/plot_tool.h"
#include "tools/ring/ring_benchmark.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace l2d::cli {
namespace {

struct Stat {
    double mean = 0, std = 0;
};

Stat stat(const std::vector<double>& xs) {
    Stat s;
    if (xs.empty()) return s;
    for (double x : xs) s.mean += x;
    s.mean /= static_cast<double>(xs.size());
    for (double x : xs) s.std += (x - s.mean) * (x - s.mean);
    s.std = xs.size() > 1 ? std::sqrt(s.std / static_cast<double>(xs.size() - 1)) : 0.0;
    return s;
}

/// Mean and std of figures that may have no value (fuel in Euler): none when any run has none.
std::optional<Stat> stat(const std::vector<std::optional<double>>& xs) {
    std::vector<double> values;
    for (const auto& x : xs) {
        if (!x) return std::nullopt;
        values.push_back(*x);
    }
    return stat(values);
}

/// Fixed-point cell (NaN is "nan"); no value (no fuel model in Euler) is an empty cell.
std::string fmt(double x, int precision = 3) { return format_fixed(x, precision); }
std::string fmt(std::optional<double> x, int precision = 3) { return x ? format_fixed(*x, precision) : std::string(); }

std::string slug(std::string s) {
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

/// The benchmark's cases for the comma-separated `controllers`: its own (ring_cases: the human
/// IDM, FollowerStopper with r from the ring's uniform-flow speed, PI, the LSTM at three phi) for
/// the names it has, and any other registered controller with its defaults and the safety filter
/// on, as a case of its own (labelled by its name).
std::vector<RingCase> requested_cases(const RingBenchmarkConfig& cfg, double v_uniform, const std::string& controllers) {
    const std::vector<std::string> names = cli::parse_list<std::string>(controllers, "controllers");
    std::vector<RingCase> cases;
    std::set<std::string> seen;  // the built-in names, then each other name once
    for (const auto& c : ring_cases(cfg, v_uniform)) {
        seen.insert(c.controller);
        if (std::find(names.begin(), names.end(), c.controller) != names.end()) cases.push_back(c);
    }
    for (const std::string& name : names)
        if (seen.insert(name).second) cases.push_back(RingCase{name, name, {}, true});
    return cases;
}

/// Every name in the comma-separated `controllers` must be a registered controller (refused
/// rather than silently left out of the tables). The LSTM rows' controller is built once here, so
/// that a bad --model fails before any run.
void check_controllers(const RingBenchmarkConfig& cfg, const std::string& controllers) {
    bool reads_model = false;
    const std::vector<std::string> names = cli::parse_list<std::string>(controllers, "controllers");
    for (const std::string& name : names) {
        if (!ControllerRegistry::instance().contains(name))
            throw InputError("--controllers: unknown controller '" + name + "' (see learn2drive run --list-controllers)");
        reads_model = reads_model || ControllerRegistry::instance().reads_model_file(name);
    }
    // As platoon-benchmark: a --model no row reads was silently ignored (a break-it review).
    if (!cfg.model_path.empty() && !reads_model)
        throw InputError("--model: none of --controllers reads a model file (" + controllers + ")");
    for (const auto& c : ring_cases(cfg, 1.0))
        if (c.controller == "lstm" && std::find(names.begin(), names.end(), "lstm") != names.end()) {
            try {
                ControllerRegistry::instance().create(c.controller, c.config);
            } catch (const std::exception& e) {
                throw InputError(std::string("--model: ") + e.what());
            }
            break;
        }
}

/// Every ring x engine x controller x seed; the first seed of each writes a time-space CSV
/// (diagrams: its path and title).
std::vector<RingRunResult> run_all(const RingBenchmarkConfig& cfg, const std::string& out, const std::string& controllers,
                                   std::vector<std::pair<std::string, std::string>>& diagrams) {
    std::vector<RingRunResult> results;
    for (double length : cfg.ring_lengths_m) {
        const double v_uniform = ring_uniform_flow_speed_mps(length, cfg.vehicles);
        const std::vector<RingCase> cases = requested_cases(cfg, v_uniform, controllers);
        if (cases.empty()) throw InputError("--controllers: none of '" + controllers + "' is available");
        for (const auto& engine : cfg.engines)
            for (const auto& c : cases)
                for (std::size_t k = 0; k < cfg.seeds.size(); ++k) {
                    std::string ts;
                    if (k == 0) {
                        ts = (fs::path(out) / "timespace" /
                              (slug(fmt(length, 0) + "m_" + engine + "_" + c.label) + ".csv")).string();
                        diagrams.emplace_back(ts, fmt(length, 0) + " m ring, " + std::to_string(cfg.vehicles) +
                                                      " vehicles, " + engine + ": AV = " + c.label);
                    }
                    const RingRunResult r = run_ring_case(cfg, length, engine, c, cfg.seeds[k], ts);
                    std::cout << "ring " << format_number(length) << " m, " << engine << ", " << c.label << ", seed " << r.seed
                              << ": space-mean speed " << fmt(r.metrics.space_mean_speed_mps) << " m/s, speed std "
                              << fmt(r.metrics.speed_std_mps) << " m/s" << std::endl;  // flushed: progress in a log or pipe
                    results.push_back(r);
                }
    }
    return results;
}

/// ring_benchmark_runs.csv: one row per run.
void write_runs_csv(const std::string& out, const RingBenchmarkConfig& cfg, const std::vector<RingRunResult>& results) {
    AtomicFile f((fs::path(out) / "ring_benchmark_runs.csv").string());
    f.stream() << "ring_length_m,vehicles,engine,controller,seed,dt_s,uniform_flow_speed_mps,space_mean_speed_mps,"
                  "speed_std_mps,fuel_g_per_km,braking_events_per_vehicle,av_energy_m2ps4,min_gap_m,"
                  "collisions,safety_filter_interventions\n";
    for (const auto& r : results)
        f.stream() << fmt(r.ring_length_m, 1) << ',' << cfg.vehicles << ',' << r.engine << ',' << r.label << ','
                   << r.seed << ',' << r.dt_s << ',' << fmt(ring_uniform_flow_speed_mps(r.ring_length_m, cfg.vehicles), 4)
                   << ',' << fmt(r.metrics.space_mean_speed_mps, 4) << ',' << fmt(r.metrics.speed_std_mps, 4) << ','
                   << fmt(r.metrics.fuel_g_per_km, 2) << ',' << fmt(r.metrics.braking_events_per_vehicle, 2) << ','
                   << fmt(r.metrics.av_energy_m2ps4, 5) << ',' << fmt(r.metrics.min_gap_m, 3) << ','
                   << r.collisions << ',' << r.interventions << '\n';
    f.commit();
}

/// ring_benchmark.csv and ring_benchmark.md: mean and sample standard deviation over the seeds of
/// each ring x engine x controller (consecutive in `results`). Returns the Markdown.
std::string write_aggregates(const std::string& out, const RingBenchmarkConfig& cfg, const std::string& seeds,
                             const std::vector<RingRunResult>& results, double wall_s) {
    std::ostringstream md;
    md << "# Ring-road benchmark\n\n" << cfg.vehicles << " vehicles (one AV, v1), seeds "
       << seeds << ", " << cfg.duration_s << " s per run; the AV drives as an IDM human until " << cfg.av_start_s
       << " s; metrics over [" << cfg.window_start_s << ", " << cfg.duration_s
       << "] s. Initial positions perturbed by uniform(-" << cfg.perturbation_m
       << ", " << cfg.perturbation_m << ") m. Mean +- standard deviation over the seeds. Braking event: a < "
       << RingMetricsSink::kBrakingThreshold_mps2 << " m/s^2 entered. Wall time " << fmt(wall_s, 0) << " s.\n";
    AtomicFile csv((fs::path(out) / "ring_benchmark.csv").string());
    csv.stream() << "ring_length_m,engine,controller,seeds,uniform_flow_speed_mps,space_mean_speed_mps,space_mean_speed_std,"
                    "speed_std_mps,speed_std_std,fuel_g_per_km,fuel_g_per_km_std,braking_events_per_vehicle,"
                    "braking_events_std,av_energy_m2ps4,av_energy_std,min_gap_m,collisions,safety_filter_interventions\n";
    std::string current;
    for (std::size_t i = 0; i < results.size();) {
        const auto& first = results[i];
        std::vector<double> smean, sstd, brake;
        std::vector<std::optional<double>> fuel, energy;
        double min_gap = INFINITY;
        long long coll = 0, inter = 0;
        std::size_t j = i;
        for (; j < results.size() && results[j].ring_length_m == first.ring_length_m &&
               results[j].engine == first.engine && results[j].label == first.label;
             ++j) {
            const auto& m = results[j].metrics;
            smean.push_back(m.space_mean_speed_mps);
            sstd.push_back(m.speed_std_mps);
            fuel.push_back(m.fuel_g_per_km);
            brake.push_back(m.braking_events_per_vehicle);
            energy.push_back(m.av_energy_m2ps4);
            min_gap = std::min(min_gap, m.min_gap_m);
            coll += results[j].collisions;
            inter += results[j].interventions;
        }
        const double v_uniform = ring_uniform_flow_speed_mps(first.ring_length_m, cfg.vehicles);
        const std::string section = fmt(first.ring_length_m, 0) + " m ring, " + first.engine;
        if (section != current) {
            current = section;
            md << "\n## " << section << " (uniform-flow speed " << fmt(v_uniform, 2) << " m/s)\n\n"
               << "| AV controller | space-mean speed (m/s) | speed std (m/s) | fuel (g/km) | braking events / vehicle "
                  "| AV energy (m^2/s^4) | min gap (m) | collisions | filter interventions |\n"
               << "|---|---|---|---|---|---|---|---|---|\n";
        }
        const Stat a = stat(smean), b = stat(sstd), br = stat(brake);
        const std::optional<Stat> f = stat(fuel), en = stat(energy);
        const auto mean = [](const std::optional<Stat>& s) { return s ? std::optional(s->mean) : std::nullopt; };
        const auto sd = [](const std::optional<Stat>& s) { return s ? std::optional(s->std) : std::nullopt; };
        const auto pm = [&](const std::optional<Stat>& s, int d) {
            return s ? fmt(s->mean, d) + " +- " + fmt(s->std, d) : std::string("-");
        };
        md << "| " << first.label << " | " << fmt(a.mean, 2) << " +- " << fmt(a.std, 2) << " | " << fmt(b.mean, 2)
           << " +- " << fmt(b.std, 2) << " | " << pm(f, 1)
           << " | " << fmt(br.mean, 1) << " +- " << fmt(br.std, 1) << " | " << pm(en, 4) << " | " << fmt(min_gap, 2) << " | " << coll << " | " << inter << " |\n";
        csv.stream() << fmt(first.ring_length_m, 1) << ',' << first.engine << ',' << first.label << ',' << (j - i) << ','
                     << fmt(v_uniform, 4) << ',' << fmt(a.mean, 4) << ',' << fmt(a.std, 4) << ',' << fmt(b.mean, 4) << ','
                     << fmt(b.std, 4) << ',' << fmt(mean(f), 2) << ',' << fmt(sd(f), 2) << ',' << fmt(br.mean, 2) << ','
                     << fmt(br.std, 2) << ',' << fmt(mean(en), 5) << ',' << fmt(sd(en), 5) << ',' << fmt(min_gap, 3) << ','
                     << coll << ',' << inter << '\n';
        i = j;
    }
    csv.commit();
    write_file_atomically((fs::path(out) / "ring_benchmark.md").string(), md.str());
    return md.str();
}

/// The numeric options' ranges, run's limits (issue 13 point 2), before any ring runs.
void check_ranges(const RingBenchmarkConfig& cfg) {
    for (double ring_m : cfg.ring_lengths_m) {
        if (!(ring_m > 0)) throw InputError("--rings: " + format_number(ring_m) + " m is not a length > 0");
        check_at_most(ring_m, kMaxRingLength_m, "--rings", "m");
    }
    if (cfg.vehicles < 2) throw InputError("--vehicles: must be >= 2");
    check_at_most(cfg.vehicles, kMaxVehicles, "--vehicles", "vehicles");
    for (const auto& [value, option] : {std::pair{cfg.duration_s, "--duration"}, {cfg.av_start_s, "--av-start"},
                                        {cfg.window_start_s, "--window-start"}}) {
        if (!(value >= 0)) throw InputError(std::string(option) + ": must be >= 0");
        check_at_most(value, kMaxDuration_s, option, "s");
    }
    if (!(cfg.perturbation_m >= 0)) throw InputError("--perturbation: must be >= 0");
    check_at_most(cfg.perturbation_m, 1000.0, "--perturbation", "m");
    if (!(cfg.follower_stopper_ratio > 0)) throw InputError("--fs-ratio: must be > 0");
    check_at_most(cfg.follower_stopper_ratio, 2.0, "--fs-ratio", "(fraction)");
}

/// Runs every ring and writes DIR (plots: format and dpi of the diagrams, none without). Written
/// into a staging folder that becomes DIR when everything is there (common/staged_dir.h): an
/// interrupted or failed benchmark leaves DIR as it was (a break-it review: SIGINT left .work/ and
/// half the diagrams' CSVs). Not resumable: a rerun starts again.
int run_benchmark(RingBenchmarkConfig cfg, const std::string& out, const std::string& controllers,
                  const std::string& seeds, const std::optional<std::pair<std::string, std::string>>& plots) {
    StagedDir staged(out);
    const std::string stage = staged.path();
    fs::create_directories(fs::path(stage) / "timespace");
    const fs::path work = fs::path(stage) / ".work";
    fs::create_directories(work);
    cfg.work_dir = work.string();
    const auto started = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, std::string>> diagrams;  // csv, title
    const std::vector<RingRunResult> results = run_all(cfg, stage, controllers, diagrams);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    write_runs_csv(stage, cfg, results);
    std::cout << write_aggregates(stage, cfg, seeds, results, wall_s);
    fs::remove_all(work);

    int status = kExitOk;
    if (plots) {
        const auto& [plot_format, plot_dpi] = *plots;
        // One colour scale, 0 to the top speed of all the diagrams; the AV is v1 (ring_benchmark.h).
        std::vector<std::string> cmd =
            plot_command({"time-space", "--vmin", "0", "--av-ids", "v1", "--format", plot_format, "--dpi", plot_dpi});
        for (const auto& [path, title] : diagrams)
            cmd.insert(cmd.end(), {"--plot", path, fs::path(path).replace_extension("." + plot_format).string(), title});
        const std::string log = (fs::path(stage) / "timespace" / "plot.log").string();
        if (run_process({cmd, log, /*append_log=*/true}) != 0) {
            throw_if_interrupted();  // the plotter was stopped with the command: nothing is committed
            // The tables are finished: they are kept, and the log beside the diagrams says why.
            std::cerr << "learn2drive ring-benchmark: plotting failed: " << first_error_line(log) << " (log: "
                      << (fs::path(out) / "timespace" / "plot.log").string() << ")\n";
            status = kExitInternalError;
        } else {
            fs::remove(log);
        }
    }
    throw_if_interrupted();
    staged.commit();
    return status;
}

int ring_benchmark_main(const std::vector<std::string>& args) {
    const InterruptScope interrupts;  // SIGINT/SIGTERM/SIGHUP: the staging folder is removed, 128 + signal
    RingBenchmarkConfig cfg;
    std::string out, rings = "230,260", seeds = "1,2,3", engines = "sumo,euler", controllers = "idm,follower_stopper,pi_saturation,lstm";
    bool no_plots = false;
    std::string plot_format, plot_dpi;
    po::options_description desc("learn2drive ring-benchmark options");
    // clang-format off
    desc.add_options()
        ("help,h", "show this help")
        ("out", po::value(&out), "output directory (required)")
        ("rings", po::value(&rings)->default_value(rings), "ring circumferences [m], comma separated")
        ("vehicles", po::value(&cfg.vehicles)->default_value(cfg.vehicles), "vehicles per ring, the AV included")
        ("seeds", po::value(&seeds)->default_value(seeds), "seeds (each one a perturbation), comma separated")
        ("engines", po::value(&engines)->default_value(engines), "engines, comma separated: sumo, euler")
        ("controllers", po::value(&controllers)->default_value(controllers), "AV controllers to compare (registry names; lstm runs at phi 0, pi/4, pi/2; one not built in runs with its defaults and the safety filter)")
        ("duration", value_with_default(&cfg.duration_s, cfg.duration_s), "simulated time per run [s]")
        ("av-start", value_with_default(&cfg.av_start_s, cfg.av_start_s), "time [s] the AV controller takes over from the AV's human driver")
        ("window-start", value_with_default(&cfg.window_start_s, cfg.window_start_s), "start [s] of the measurement window (warm-up before it)")
        ("perturbation", value_with_default(&cfg.perturbation_m, cfg.perturbation_m), "initial position perturbation, uniform in [-P, P] [m]")
        ("fs-ratio", value_with_default(&cfg.follower_stopper_ratio, cfg.follower_stopper_ratio), "FollowerStopper desired speed r as a fraction of the uniform-flow speed")
        ("model", po::value(&cfg.model_path)->default_value(""), "LSTM model file (default: the shipped one)")
        ("no-plots", po::bool_switch(&no_plots), "skip the time-space diagrams")
        ("plot-format", po::value(&plot_format)->default_value("png"), "format of the diagrams: png | svg | pdf")
        ("plot-dpi", po::value(&plot_dpi)->default_value("150"), "resolution of the diagrams [dots per inch, 10-1200]");
    // clang-format on
    po::variables_map vm;
    {
        if (!parse_subcommand_options(args, desc, "usage: learn2drive ring-benchmark --out DIR [options]", vm)) return kExitOk;
        if (out.empty()) throw InputError("--out: required");
        if (fs::exists(out) && !fs::is_directory(out)) throw InputError("--out: " + out + " exists and is not a directory");
        check_plot_options(plot_format, plot_dpi, "--plot-format", "--plot-dpi");
        cfg.ring_lengths_m = cli::parse_list<double>(rings, "rings");
        cfg.seeds = cli::parse_list<unsigned long long>(seeds, "seeds");
        for (unsigned long long seed : cfg.seeds) check_seed(seed, "--seeds");
        cfg.engines = cli::parse_list<std::string>(engines, "engines");
        for (const std::string& e : cfg.engines)
            if (e != "sumo" && e != "euler") throw InputError("--engines: '" + e + "' is not sumo or euler");
        check_ranges(cfg);
        check_controllers(cfg, controllers);
        // Every run's ring before the first runs and before DIR is made (a break-it review: a
        // layout the ring refuses failed after DIR/.work/ had been created).
        for (double length : cfg.ring_lengths_m)
            for (unsigned long long seed : cfg.seeds) (void)ring_scenario(cfg, length, seed);
        if (!(cfg.window_start_s < cfg.duration_s)) throw InputError("--window-start: must be before --duration");
        if (cfg.av_start_s > cfg.window_start_s) throw InputError("--av-start: must not be after --window-start");
    }

    return run_benchmark(cfg, out, controllers, seeds, no_plots ? std::nullopt : std::optional(std::pair{plot_format, plot_dpi}));
}

const CommandRegistrar registrar("ring-benchmark", "stop-and-go ring: AV controllers against a human driver",
                                 ring_benchmark_main);

}  // namespace
}  // namespace l2d::cli
